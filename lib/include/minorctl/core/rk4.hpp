#pragma once
// The simulated plant: ddtheta = M^-1 (tau - N) of Eq. (1), integrated by fourth-order Runge-Kutta
// with tau held constant over the sample (a zero-order hold, as a drive applies its command).
#include <Eigen/Cholesky>

#include "minorctl/core/arm_model.hpp"

namespace minorctl {

template <ArmModel Arm>
struct JointState {
  typename Arm::JointVector q_rad = Arm::JointVector::Zero();
  typename Arm::JointVector dq_radps = Arm::JointVector::Zero();
};

template <ArmModel Arm>
typename Arm::JointVector forward_dynamics(const Arm& arm, const typename Arm::JointVector& q,
                                           const typename Arm::JointVector& dq,
                                           const typename Arm::JointVector& tau_Nm) {
  const Eigen::LDLT<typename Arm::JointMatrix> ldlt(arm.mass_matrix(q));
  return ldlt.solve(typename Arm::JointVector(tau_Nm - arm.bias_torque(q, dq)));
}

template <ArmModel Arm>
JointState<Arm> rk4_step(const Arm& arm, const JointState<Arm>& s, const typename Arm::JointVector& tau_Nm,
                         typename Arm::Scalar dt_s) {
  using V = typename Arm::JointVector;
  using S = typename Arm::Scalar;
  const V k1q = s.dq_radps;
  const V k1v = forward_dynamics(arm, s.q_rad, s.dq_radps, tau_Nm);
  const V k2q = s.dq_radps + S(0.5) * dt_s * k1v;
  const V k2v = forward_dynamics(arm, V(s.q_rad + S(0.5) * dt_s * k1q), k2q, tau_Nm);
  const V k3q = s.dq_radps + S(0.5) * dt_s * k2v;
  const V k3v = forward_dynamics(arm, V(s.q_rad + S(0.5) * dt_s * k2q), k3q, tau_Nm);
  const V k4q = s.dq_radps + dt_s * k3v;
  const V k4v = forward_dynamics(arm, V(s.q_rad + dt_s * k3q), k4q, tau_Nm);
  JointState<Arm> next;
  next.q_rad = s.q_rad + (dt_s / S(6)) * (k1q + S(2) * k2q + S(2) * k3q + k4q);
  next.dq_radps = s.dq_radps + (dt_s / S(6)) * (k1v + S(2) * k2v + S(2) * k3v + k4v);
  return next;
}

}  // namespace minorctl
