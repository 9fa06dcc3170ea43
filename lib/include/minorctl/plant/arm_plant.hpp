#pragma once
// The simulated arm of every plant (minorctl-plant, the firmware's closed loop, the tests): one
// RK4 period (core/rk4.hpp) with the torque the drives apply, the joints whose brake holds kept
// still. A step that diverges (a NaN or an infinity) keeps the last finite state with zero speed
// and returns false: a diverged arm cannot be reported, so the caller faults its drives.
#include <cstdint>

#include "minorctl/core/rk4.hpp"

namespace minorctl::plant {

// kJointTerms: the plant adds armature and friction (set_joint_terms; a host plant whose model is
// wrong on purpose, tools/engine). Off, the image's plant compiles without them.
template <typename Arm, bool kJointTerms = false>
class ArmPlant {
 public:
  using Scalar = typename Arm::Scalar;
  using JointVector = typename Arm::JointVector;

  // arm must outlive the plant.
  ArmPlant(const Arm& arm, const JointState<Arm>& initial) : arm_(arm), state_(initial) {}

  const Arm& arm() const { return arm_; }
  const JointState<Arm>& state() const { return state_; }
  std::uint64_t steps() const { return steps_; }
  std::uint32_t divergences() const { return divergences_; }

  // Armature and friction the model leaves out (core/rk4.hpp); none until set.
  void set_joint_terms(const JointTerms<Arm>& terms) requires kJointTerms { terms_ = terms; }

  // One period; braked_mask bit j: joint j's brake holds it.
  bool step(const JointVector& torque_Nm, unsigned braked_mask, Scalar period_s) {
    ++steps_;
    const JointState<Arm> next = rk4_step(arm_, data_, state_, torque_Nm, period_s, braked_mask,
                                          kJointTerms ? &terms_ : nullptr);
    if (next.q_rad.allFinite() && next.dq_radps.allFinite()) {
      state_ = next;
      return true;
    }
    state_.dq_radps.setZero();
    ++divergences_;
    return false;
  }

 private:
  const Arm& arm_;             // the model, shared: the caller keeps it
  typename Arm::Data data_{};  // the integrator's workspace
  JointState<Arm> state_;
  JointTerms<Arm> terms_{};  // zero: the model's own dynamics
  std::uint64_t steps_ = 0;
  std::uint32_t divergences_ = 0;
};

}  // namespace minorctl::plant
