#pragma once
// The counting loop of the instruction-counting images (tools/scripts/embedded-costs), one place for
// the 3R arm (stepcount_main.cpp) and the Panda (stepcount_panda_main.cpp). For each law it runs the
// scenario's closed loop (law + RK4 plant, no bus) up to sample `first`, keeps kSteps consecutive
// inputs, then on copies of the law taken at sample `first` calls
//   minorctl_mark(); for each input: step(); minorctl_mark();        kSteps step intervals
//   minorctl_mark(); for each input: null_step(); minorctl_mark();   kSteps overhead intervals
// Under qemu-system-arm -singlestep -d exec,nochain each executed instruction is one log line; the
// script counts the lines between the marker's hits: instructions of step k = interval(step k) -
// interval(null step k), which removes the loop, the marker and the call overhead. Both step
// functions live in a translation unit of their own, out of line, and take their inputs from memory.
// Optionally a last pass (after the counted intervals) paints the stack around each step and prints
// the deepest stack one step used.
#include <array>
#include <cstddef>
#include <cstdint>

#include "minorctl/board/board.hpp"
#include "minorctl/core/experiment.hpp"
#include "stack_probe.hpp"

// The marker: defined once per image (stepcount_*_main.cpp), never inlined; the script looks it up by name.
extern "C" void minorctl_mark();

namespace minorctl::firmware {

// Counts the steps of AnyLaw<Arm> (the law type of both control_step functions).
template <ArmModel Arm, int kSteps>
class StepCounter {
 public:
  static_assert(kSteps > 0, "count at least one step");
  using LawT = AnyLaw<Arm>;
  using In = typename LawT::Input;
  using Out = typename LawT::Output;
  using StepFn = StepStatus (*)(LawT&, const In&, Out&);

  StepCounter(StepFn step, StepFn null_step) : step_(step), null_step_(null_step) {}

  // Prints "stepcount_law = <law>", then the counted intervals run; prints the torque of the last
  // counted step and, with measure_stack, "<law>.step_stack_peak_bytes".
  // label names the pass instead of the law (the Panda image's "proposed+limits").
  void count(const Scenario<Arm>& sc, Method m, int first, bool measure_stack,
             const char* label = nullptr) {
    const char* name_of_pass = label != nullptr ? label : to_string(m);
    LawT law(m, sc.arm, sc.law);
    LawT at_first(m, sc.arm, sc.law);  // not a copy of `law` before its first step (its data unset)
    closed_loop(sc, law, first + kSteps, [&](int i, const In& in, const Out&) {
      if (i == first) at_first = law;
      if (i >= first) inputs_[static_cast<std::size_t>(i - first)] = in;
      return true;
    });
    board::print("stepcount_law = ");
    board::print(name_of_pass);
    board::print("\n");
    LawT counted = at_first;
    run_interval(counted, step_);
    LawT overhead = at_first;
    run_interval(overhead, null_step_);
    // The counted steps must be the law's own: same torque as the warm-up loop computed.
    board::print_line("last_torque_0", out_.torque_Nm[0]);
    board::print_line("last_status", static_cast<std::int64_t>(out_.status));
    if (measure_stack) {
      LawT probe = at_first;
      std::uint32_t peak = 0;
      for (const In& x : inputs_) {
        board::stack_repaint();
        const std::uintptr_t sp = current_sp();
        (void)step_(probe, x, out_);
        const std::uint32_t used = stack_used_below(sp);
        peak = used > peak ? used : peak;
      }
      board::TextBuffer<64> name;
      name.put(name_of_pass).put(".step_stack_peak_bytes");
      board::print_line(name.c_str(), static_cast<std::int64_t>(peak));
    }
  }

  // The first sample before `limit` whose step reports the limit stage's `status`, or -1.
  static int first_sample_with(const Scenario<Arm>& sc, Method m, LimitStatus status, int limit) {
    LawT law(m, sc.arm, sc.law);
    int found = -1;
    closed_loop(sc, law, limit, [&](int i, const In&, const Out& before) {
      if (i > 0 && before.limit_status == status) found = i - 1;  // the step of sample i - 1
      return found < 0;
    });
    return found;
  }

 private:
  // The scenario's closed loop (law + RK4 plant, no bus) for n samples. visit(i, input, output) is
  // called before sample i's step with the output of the step before (the law as it is then) and
  // returns false to stop.
  template <typename Visit>
  static void closed_loop(const Scenario<Arm>& sc, LawT& law, int n, Visit visit) {
    JointState<Arm> state;
    state.q_rad = sc.q0_rad;
    state.dq_radps = sc.dq0_radps;
    typename Arm::Data plant{};
    const auto path = sc.path();
    In in;
    Out out;
    for (int i = 0; i < n; ++i) {
      in.q_rad = state.q_rad;
      in.dq_radps = state.dq_radps;
      in.target = path.at(typename Arm::Scalar(i) * sc.law.period_s);
      if (!visit(i, in, out)) return;
      (void)law.step(in, out);
      state = rk4_step(sc.arm, plant, state, out.torque_Nm, sc.law.period_s);
    }
  }

  // Counted: kept out of line and fed from memory, so nothing of it is folded into the caller.
  [[gnu::noinline]] void run_interval(LawT& law, StepFn fn) {
    minorctl_mark();
    for (const In& x : inputs_) {
      (void)fn(law, x, out_);
      minorctl_mark();
    }
  }

  StepFn step_;
  StepFn null_step_;
  std::array<In, kSteps> inputs_{};
  Out out_{};
};

}  // namespace minorctl::firmware
