#pragma once
// The torque of one controller cycle, for the duty bus::ControllerSequence hands out
// (controller_sequence.hpp):
//   kHold     the hold of core/hold_torque.hpp: the drives enable, the arm stays where it was;
//   kRun      the law at the path's target for t = run_index x period, then the supervisor's
//             check of the measured state and of the law's output, before the torque goes out;
//   kSequence nothing: the sequence makes this cycle's torque (ramp, disable).
// Written once for minorctl-ctrl and the firmware's CAN master, so both compute, check and record a
// cycle the same way. The sequence keeps the order; this keeps the arithmetic. No heap, no I/O.
#include <cstdint>

#include "minorctl/bus/controller_sequence.hpp"
#include "minorctl/core/any_law.hpp"
#include "minorctl/core/arm_model.hpp"
#include "minorctl/core/hold_torque.hpp"
#include "minorctl/core/run_summary.hpp"
#include "minorctl/supervision/supervisor.hpp"

namespace minorctl::bus {

enum class CycleVerdict : std::uint8_t {
  kTorque,        // tau holds the torque to command
  kNoTorque,      // kSequence: the sequence makes the torque
  kLawFault,      // the law returned a fault status (law_status()): safe stop
  kBoundCrossed,  // the supervisor latched a breach (supervisor().breach()): safe stop
};

template <ArmModel Arm, typename Path>
class CycleTorque {
 public:
  using Scalar = typename Arm::Scalar;
  static constexpr int N = Arm::kJoints;
  static constexpr int M = Arm::kTaskDim;
  using JointVector = typename Arm::JointVector;
  using Row = RunRow<N, M, Scalar>;

  // supervise = false: the supervisor still counts and measures (for the summary) but a breach does
  // not stop the run.
  CycleTorque(const Arm& arm, Method method, const LawConfig<Scalar, N>& law, const Path& path,
              Scalar period_s, const SupervisionLimits<Scalar, N>& limits, bool supervise)
      : arm_(arm),
        law_(method, arm, law),
        joint_gains_(law.joint),
        path_(path),
        period_s_(period_s),
        supervisor_(limits),
        supervise_(supervise) {}

  // elapsed_s: the time since the previous cycle (one period in lockstep; the clock's in real time,
  // so a late cycle's larger position change is not taken for a jump).
  CycleVerdict compute(Duty duty, int run_index, const JointVector& hold_q_rad,
                       const JointVector& q_rad, const JointVector& dq_radps, Scalar elapsed_s,
                       JointVector& tau_Nm) {
    if (duty == Duty::kHold) {
      tau_Nm = hold_torque(arm_, q_rad, dq_radps, hold_q_rad, joint_gains_);
      return CycleVerdict::kTorque;
    }
    if (duty != Duty::kRun) return CycleVerdict::kNoTorque;
    t_s_ = Scalar(run_index) * period_s_;
    in_.q_rad = q_rad;
    in_.dq_radps = dq_radps;
    in_.target = path_.at(t_s_);
    law_status_ = law_.step(in_, out_);
    if (is_fault(law_status_)) return CycleVerdict::kLawFault;
    row_ = make_row(arm_, data_, t_s_, q_rad, dq_radps, out_.torque_Nm, in_.target.position_m,
                    law_status_);
    bool held;
    if constexpr (M == 6) {
      held = supervisor_.check(q_rad, dq_radps, Scalar(row_.task_err_m),
                               Scalar(row_.orient_err_rad), out_, elapsed_s);
    } else {
      held = supervisor_.check(q_rad, dq_radps, Scalar(row_.task_err_m), out_, elapsed_s);
    }
    if (!held && supervise_) {
      return CycleVerdict::
          kBoundCrossed;  // before the torque goes out: the safe stop sends zero instead
    }
    tau_Nm = out_.torque_Nm;
    return CycleVerdict::kTorque;
  }

  // After a kRun cycle's torque went out: the joints whose command the bus clamped
  // (ControllerSequence::command()'s mask). kBoundCrossed when they were clamped for longer than
  // the saturation bound (and supervised): the arm is not getting the law's torque.
  CycleVerdict commanded(std::uint32_t clamped_mask) {
    if (!supervisor_.note_clamped(clamped_mask) && supervise_) return CycleVerdict::kBoundCrossed;
    return CycleVerdict::kTorque;
  }

  // Of the last kRun cycle.
  const Row& row() const { return row_; }
  StepStatus law_status() const { return law_status_; }
  Scalar t_s() const { return t_s_; }
  const StepOutput<Scalar, N>& law_output() const { return out_; }

  const Supervisor<Scalar, N>& supervisor() const { return supervisor_; }

 private:
  const Arm& arm_;
  AnyLaw<Arm> law_;
  Gains<Scalar> joint_gains_;
  Path path_;
  Scalar period_s_;
  Supervisor<Scalar, N> supervisor_;
  bool supervise_;
  typename AnyLaw<Arm>::Input in_{};
  StepOutput<Scalar, N> out_{};
  typename Arm::Data data_{};
  Row row_{};
  StepStatus law_status_ = StepStatus::kOk;
  Scalar t_s_ = 0;
};

}  // namespace minorctl::bus
