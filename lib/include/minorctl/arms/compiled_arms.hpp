#pragma once
// The arm types the host programs share, compiled once: the four laws' steps, the plant's RK4 step
// and a run's row for PlanarArm<3> and SerialArm<7, M> (double) are explicitly instantiated in the
// minorctl::arms library (lib/arms/, one source per arm type and scalar), and declared `extern
// template` here, so a program or test that includes this header and links minorctl::arms does
// not compile them again. Only bodies written outside their class are skipped by `extern
// template` (an in-class member is inline and is compiled wherever it is used): that is why the
// laws' steps are defined below their classes.
//
// Header-only use is unchanged: without this header every template is instantiated where it is
// used, as a firmware image or a user's own arm does. tools/scripts/check-instantiations fails the
// build's tests when a 7-joint law's step is compiled in more than one object file. The float arms
// are not here: on the host only one test uses one (the float Panda of
// serial_arm_no_allocation_test), so a unit of its own would compile it once either way, and at -O2.
#include "minorctl/core/any_law.hpp"
#include "minorctl/core/planar_arm.hpp"
#include "minorctl/core/rk4.hpp"
#include "minorctl/core/run_summary.hpp"
#include "minorctl/core/spatial/serial_arm.hpp"

namespace minorctl::arms {

using Planar3 = PlanarArm<3, double>;
using Serial7Position = SerialArm<7, 3, double>;  // the Panda's and the iiwa's tool point
using Serial7Pose = SerialArm<7, 6, double>;      // ... and its orientation

}  // namespace minorctl::arms

// The templates compiled per arm type, written once for the declarations below and the
// definitions in lib/arms/ (EXTERN is `extern` or empty).
#define MINORCTL_ARM_LAWS(EXTERN, Arm)                                              \
  EXTERN template class ::minorctl::ProposedStep<Arm>;                              \
  EXTERN template struct ::minorctl::KhatibStep<Arm>;                               \
  EXTERN template struct ::minorctl::HollerbachSuhStep<Arm>;                        \
  EXTERN template struct ::minorctl::RdcStep<Arm>;                                  \
  EXTERN template typename Arm::JointVector minorctl::forward_dynamics<Arm>(        \
      const Arm&, typename Arm::Data&, const typename Arm::JointVector&,            \
      const typename Arm::JointVector&, const typename Arm::JointVector&, unsigned, \
      const ::minorctl::JointTerms<Arm>*);                                          \
  EXTERN template ::minorctl::JointState<Arm> minorctl::rk4_step<Arm>(              \
      const Arm&, typename Arm::Data&, ::minorctl::JointState<Arm>,                 \
      const typename Arm::JointVector&, typename Arm::Scalar, unsigned,             \
      const ::minorctl::JointTerms<Arm>*)
// A run's row (in the arm's scalar: double for these).
#define MINORCTL_ARM_ROW(EXTERN, Arm)                                                      \
  EXTERN template ::minorctl::RunRow<Arm::kJoints, Arm::kTaskDim> minorctl::make_row<Arm>( \
      const Arm&, typename Arm::Data&, double, const typename Arm::JointVector&,           \
      const typename Arm::JointVector&, const typename Arm::JointVector&,                  \
      const typename Arm::TaskVector&, ::minorctl::StepStatus)

MINORCTL_ARM_LAWS(extern, ::minorctl::arms::Planar3);
MINORCTL_ARM_ROW(extern, ::minorctl::arms::Planar3);
MINORCTL_ARM_LAWS(extern, ::minorctl::arms::Serial7Position);
MINORCTL_ARM_ROW(extern, ::minorctl::arms::Serial7Position);
MINORCTL_ARM_LAWS(extern, ::minorctl::arms::Serial7Pose);
MINORCTL_ARM_ROW(extern, ::minorctl::arms::Serial7Pose);
