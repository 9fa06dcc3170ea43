#pragma once
// The control step of the firmware images: one call of the law (AnyLaw::step), in a translation unit
// of its own (control_step.cpp) so that its code size, its stack (-fstack-usage, -fcallgraph-info) and
// the instructions it executes can be measured apart from the rest of the image (docs/embedded.md).
// The experiment image and the instruction-counting image both call exactly this function.
#include "minorctl/board/board.hpp"
#include "minorctl/core/any_law.hpp"
#include "minorctl/core/planar_arm.hpp"

namespace minorctl::firmware {

inline constexpr int kJoints = 3;
using Scalar = board::Scalar;  // double on the Cortex-M7 and R5F, float on the Cortex-M4F
using Arm = PlanarArm<kJoints, Scalar>;
using Law = AnyLaw<Arm>;
using StepIn = Law::Input;
using StepOut = Law::Output;

// law.step(in, out), never inlined into the caller.
[[gnu::noinline]] StepStatus control_step(Law& law, const StepIn& in, StepOut& out);

// Does nothing, with control_step's signature: the instruction-counting image calls it in the same
// loop to measure (and subtract) the loop and call overhead.
[[gnu::noinline]] StepStatus null_step(Law& law, const StepIn& in, StepOut& out);

}  // namespace minorctl::firmware
