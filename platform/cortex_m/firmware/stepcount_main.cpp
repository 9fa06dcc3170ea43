// Instruction-counting image (tools/scripts/embedded-costs): for each law, runs the scenario's closed
// loop (law + RK4 plant, no bus) up to sample kFirst, keeps kSteps consecutive inputs, then calls
//   minorctl_mark(); for each input: control_step(); minorctl_mark();   kSteps step intervals
//   minorctl_mark(); for each input: null_step();    minorctl_mark();   kSteps overhead intervals
// on copies of the law taken at sample kFirst. Under qemu-system-arm -singlestep -d exec,nochain each
// executed instruction is one log line; the script counts the lines between the marker's hits:
// instructions of step k = interval(step k) - interval(null step k), which removes the loop, the
// marker and the call overhead. The image prints the order of the laws and the counts it expects.
#include <array>
#include <cstdint>

#include "control_step.hpp"
#include "minorctl/board/board.hpp"
#include "minorctl/core/experiment.hpp"

#ifndef MINORCTL_STEPCOUNT_STEPS
#define MINORCTL_STEPCOUNT_STEPS 10
#endif
#ifndef MINORCTL_STEPCOUNT_FIRST
#define MINORCTL_STEPCOUNT_FIRST 100  // mid-acceleration: every law is past its first step
#endif

extern "C" [[gnu::noinline]] void minorctl_mark() { asm volatile("" ::: "memory"); }

namespace {

using namespace minorctl;
using firmware::Law;
using firmware::Scalar;
using firmware::StepIn;
using firmware::StepOut;

constexpr int kSteps = MINORCTL_STEPCOUNT_STEPS;
constexpr int kFirst = MINORCTL_STEPCOUNT_FIRST;
static_assert(kSteps > 0 && kFirst >= 1, "count at least one step, after the first");

std::array<StepIn, kSteps> g_inputs{};
StepOut g_out{};

// Counted: kept out of line and fed from memory, so nothing of it is folded into the caller.
[[gnu::noinline]] void run_interval(Law& law, bool null) {
  minorctl_mark();
  for (int i = 0; i < kSteps; ++i) {
    if (null) {
      (void)firmware::null_step(law, g_inputs[static_cast<std::size_t>(i)], g_out);
    } else {
      (void)firmware::control_step(law, g_inputs[static_cast<std::size_t>(i)], g_out);
    }
    minorctl_mark();
  }
}

}  // namespace

int main() {
  using board::print_line;
  const Scenario<Scalar, firmware::kJoints> sc = paper_scenario<Scalar>(Scalar(9.81));
  print_line("stepcount_steps", static_cast<std::int64_t>(kSteps));
  print_line("stepcount_first_sample", static_cast<std::int64_t>(kFirst));
  const StraightLineTrajectory<Scalar, 2> path(sc.arm.forward_kinematics(sc.q0_rad), sc.accel_mps2, sc.duration_s);
  for (Method m : kAllMethods) {
    Law law(m, sc.arm, sc.law);
    JointState<firmware::Arm> state;
    state.q_rad = sc.q0_rad;
    state.dq_radps = sc.dq0_radps;
    StepIn in;
    StepOut out;
    Law at_first = law;
    for (int i = 0; i < kFirst + kSteps; ++i) {
      if (i == kFirst) at_first = law;
      in.q_rad = state.q_rad;
      in.dq_radps = state.dq_radps;
      in.target = path.at(Scalar(i) * sc.law.period_s);
      if (i >= kFirst) g_inputs[static_cast<std::size_t>(i - kFirst)] = in;
      (void)law.step(in, out);
      state = rk4_step(sc.arm, state, out.torque_Nm, sc.law.period_s);
    }
    board::print("stepcount_law = ");
    board::print(to_string(m));
    board::print("\n");
    Law counted = at_first;
    run_interval(counted, false);
    Law overhead = at_first;
    run_interval(overhead, true);
    // The counted steps must be the law's own: same torque as the warm-up loop computed.
    print_line("last_torque_0", g_out.torque_Nm[0]);
  }
  board::print("STEPCOUNT DONE\n");
  return 0;
}
