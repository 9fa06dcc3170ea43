#pragma once
// The task-space acceleration command shared by the three baselines, Eqs. (3) and (5):
//   ddx* = ddx_d + K_v (dx_d - J dtheta) + K_p e - Jdot dtheta,  e = x_d - x in the task's sense.
#include "minorctl/core/arm_model.hpp"
#include "minorctl/core/step_types.hpp"

namespace minorctl {

template <typename Scalar, int N, int M>
Vec<Scalar, M> task_acceleration_command(const TaskTarget<Scalar, M>& target,
                                         const Vec<Scalar, M>& error, const Mat<Scalar, M, N>& J,
                                         const Vec<Scalar, N>& dq, const Vec<Scalar, M>& jdot_qdot,
                                         const Gains<Scalar>& gains) {
  const Vec<Scalar, M> de = target.velocity_mps - J * dq;
  return target.acceleration_mps2 + gains.kv_per_s * de + gains.kp_per_s2 * error - jdot_qdot;
}

// What the three baselines evaluate at the measured state before they resolve the redundancy:
// fills the frames, J, Jdot dtheta, M and N of data, and returns ddx* of Eqs. (3), (5).
template <ArmModel Arm>
Vec<typename Arm::Scalar, Arm::kTaskDim> baseline_terms(
    const Arm& model, typename Arm::Data& data,
    const StepInput<typename Arm::Scalar, Arm::kJoints, Arm::kTaskDim>& in,
    const Gains<typename Arm::Scalar>& task_gains) {
  model.compute_frames(data, in.q_rad);
  model.compute_kinematics(data, in.dq_radps);
  model.compute_dynamics(data, in.dq_radps);
  return task_acceleration_command<typename Arm::Scalar, Arm::kJoints, Arm::kTaskDim>(
      in.target, model.task_error(data, in.target.position_m), data.J, in.dq_radps, data.jdot_qdot,
      task_gains);
}

}  // namespace minorctl
