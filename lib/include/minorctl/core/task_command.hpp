#pragma once
// The task-space acceleration command shared by the three baselines, Eqs. (3) and (5):
//   ddx* = ddx_d + K_v (dx_d - J dtheta) + K_p (x_d - x) - Jdot dtheta.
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

}  // namespace minorctl
