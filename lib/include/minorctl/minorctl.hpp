#pragma once
// Everything of the control core in one include.
#include "minorctl/core/any_law.hpp"
#include "minorctl/core/arm_model.hpp"
#include "minorctl/core/combinatorics.hpp"
#include "minorctl/core/experiment.hpp"
#include "minorctl/core/minors.hpp"
#include "minorctl/core/planar_arm.hpp"
#include "minorctl/core/pseudoinverse.hpp"
#include "minorctl/core/rk4.hpp"
#include "minorctl/core/step_types.hpp"
#include "minorctl/core/trajectory.hpp"
