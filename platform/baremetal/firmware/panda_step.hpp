#pragma once
// The control step of the Panda images: one call of AnyLaw::step for the Franka Emika Panda's pose
// task (SerialArm<7, 6>, models/panda.hpp), in a translation unit of its own (panda_step.cpp) so that
// its code size, its stack (-fstack-usage, -fcallgraph-info) and the instructions it executes can be
// measured apart from the rest of the image (docs/embedded.md), as control_step.hpp does for the 3R arm.
#include "minorctl/board/board.hpp"
#include "minorctl/core/any_law.hpp"
#include "minorctl/core/spatial/serial_arm.hpp"

namespace minorctl::firmware::panda {

inline constexpr int kJoints = 7;
inline constexpr int kTaskDim = 6;  // the pose task: position and orientation of the flange
using Scalar = board::Scalar;       // double on the Cortex-M7 and R5F, float on the Cortex-M4F
using Arm = SerialArm<kJoints, kTaskDim, Scalar>;
using Law = AnyLaw<Arm>;
using StepIn = Law::Input;
using StepOut = Law::Output;

// law.step(in, out), never inlined into the caller.
[[gnu::noinline]] StepStatus control_step(Law& law, const StepIn& in, StepOut& out);

// Does nothing, with control_step's signature (the counting image subtracts its loop and call overhead).
[[gnu::noinline]] StepStatus null_step(Law& law, const StepIn& in, StepOut& out);

}  // namespace minorctl::firmware::panda
