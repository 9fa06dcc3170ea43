#pragma once
// The task-space acceleration command shared by the three baselines, Eqs. (3) and (5):
//   ddx* = ddx_d + K_v (dx_d - J dtheta) + K_p (x_d - x) - Jdot dtheta.
#include "minorctl/core/arm_model.hpp"
#include "minorctl/core/step_types.hpp"

namespace minorctl {

template <typename Scalar, int N, int M>
Vec<Scalar, M> task_acceleration_command(const TaskTarget<Scalar, M>& target, const Vec<Scalar, M>& x,
                                         const Mat<Scalar, M, N>& J, const Vec<Scalar, N>& dq,
                                         const Vec<Scalar, M>& jdot_qdot, const Gains<Scalar>& gains) {
  const Vec<Scalar, M> e = target.position_m - x;
  const Vec<Scalar, M> de = target.velocity_mps - J * dq;
  return target.acceleration_mps2 + gains.kv_per_s * de + gains.kp_per_s2 * e - jdot_qdot;
}

// What the three baselines evaluate at the measured state before they resolve the redundancy.
template <ArmModel Arm>
struct BaselineTerms {
  typename Arm::Jacobian J;
  typename Arm::JointMatrix mass;                     // M(theta)
  typename Arm::JointVector bias_Nm;                  // N(theta, dtheta)
  Vec<typename Arm::Scalar, Arm::kTaskDim> ddx_cmd;  // ddx* of Eqs. (3), (5)
};

template <ArmModel Arm>
BaselineTerms<Arm> baseline_terms(const Arm& arm, const StepInput<typename Arm::Scalar, Arm::kJoints, Arm::kTaskDim>& in,
                                  const Gains<typename Arm::Scalar>& task_gains) {
  BaselineTerms<Arm> t;
  t.J = arm.jacobian(in.q_rad);
  t.mass = arm.mass_matrix(in.q_rad);
  t.bias_Nm = arm.bias_torque(in.q_rad, in.dq_radps);
  t.ddx_cmd = task_acceleration_command<typename Arm::Scalar, Arm::kJoints, Arm::kTaskDim>(
      in.target, arm.forward_kinematics(in.q_rad), t.J, in.dq_radps, arm.jacobian_dot_qdot(in.q_rad, in.dq_radps),
      task_gains);
  return t;
}

}  // namespace minorctl
