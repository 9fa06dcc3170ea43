#pragma once
// The arm with some joints held by their brakes: a braked joint has zero velocity and zero
// acceleration, the free joints move under the constrained dynamics M_ff ddq_f = tau_f - N_f.
// Written as one N x N system: the braked rows and columns of M become identity, their
// right-hand side zero, so the free subsystem is solved exactly and no allocation is needed.
// Used by minorctl-plant and by the firmware experiment image (the plant it simulates on the target).
#include <Eigen/Cholesky>

#include "minorctl/core/rk4.hpp"

namespace minorctl {

template <ArmModel Arm>
typename Arm::JointVector braked_forward_dynamics(const Arm& arm, const typename Arm::JointVector& q,
                                                  const typename Arm::JointVector& dq,
                                                  const typename Arm::JointVector& tau_Nm, unsigned braked_mask) {
  typename Arm::JointMatrix M = arm.mass_matrix(q);
  typename Arm::JointVector rhs = tau_Nm - arm.bias_torque(q, dq);
  for (int j = 0; j < Arm::kJoints; ++j) {
    if ((braked_mask >> j) & 1u) {
      M.row(j).setZero();
      M.col(j).setZero();
      M(j, j) = 1;
      rhs[j] = 0;
    }
  }
  return Eigen::LDLT<typename Arm::JointMatrix>(M).solve(rhs);
}

template <ArmModel Arm>
JointState<Arm> braked_rk4_step(const Arm& arm, JointState<Arm> s, const typename Arm::JointVector& tau_Nm,
                                unsigned braked_mask, typename Arm::Scalar dt_s) {
  if (braked_mask == 0) return rk4_step(arm, s, tau_Nm, dt_s);
  using V = typename Arm::JointVector;
  using S = typename Arm::Scalar;
  for (int j = 0; j < Arm::kJoints; ++j) {
    if ((braked_mask >> j) & 1u) s.dq_radps[j] = 0;
  }
  auto f = [&](const V& q, const V& dq) { return braked_forward_dynamics(arm, q, dq, tau_Nm, braked_mask); };
  const V k1q = s.dq_radps, k1v = f(s.q_rad, s.dq_radps);
  const V k2q = s.dq_radps + S(0.5) * dt_s * k1v, k2v = f(s.q_rad + S(0.5) * dt_s * k1q, k2q);
  const V k3q = s.dq_radps + S(0.5) * dt_s * k2v, k3v = f(s.q_rad + S(0.5) * dt_s * k2q, k3q);
  const V k4q = s.dq_radps + dt_s * k3v, k4v = f(s.q_rad + dt_s * k3q, k4q);
  JointState<Arm> next;
  next.q_rad = s.q_rad + (dt_s / S(6)) * (k1q + S(2) * k2q + S(2) * k3q + k4q);
  next.dq_radps = s.dq_radps + (dt_s / S(6)) * (k1v + S(2) * k2v + S(2) * k3v + k4v);
  return next;
}

}  // namespace minorctl
