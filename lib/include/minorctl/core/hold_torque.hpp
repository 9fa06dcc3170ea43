#pragma once
// The torque that holds the arm at a joint configuration while its drives enable, before the law
// takes over: gravity compensation plus a stiff joint PD through the mass matrix (the computed
// torque of Eq. (10) with the desired acceleration and speed zero). One-shot model queries: this
// runs a few hundred cycles at start-up, not in the control step.
#include "minorctl/core/step_types.hpp"

namespace minorctl {

template <typename Arm>
typename Arm::JointVector hold_torque(const Arm& arm, const typename Arm::JointVector& q_rad,
                                      const typename Arm::JointVector& dq_radps,
                                      const typename Arm::JointVector& q_hold_rad,
                                      const Gains<typename Arm::Scalar>& joint) {
  using V = typename Arm::JointVector;
  return arm.mass_matrix(q_rad) *
             V(joint.kp_per_s2 * (q_hold_rad - q_rad) - joint.kv_per_s * dq_radps) +
         arm.gravity_torque(q_rad);
}

}  // namespace minorctl
