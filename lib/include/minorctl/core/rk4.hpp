#pragma once
// The simulated plant: ddtheta = M^-1 (tau - N) of Eq. (1), integrated by fourth-order Runge-Kutta
// with tau held constant over the sample (a zero-order hold, as a drive applies its command).
//
// Joints can be held by their brakes (braked_mask, bit j for joint j): a braked joint has zero
// velocity and zero acceleration, the free joints move under the constrained dynamics
// M_ff ddq_f = tau_f - N_f. Written as one N x N system: the braked rows and columns of M become
// identity, their right-hand side zero, so the free subsystem is solved exactly and no allocation
// is needed. minorctl-plant and the firmware's simulated arm use the brakes.
#include <Eigen/Cholesky>
#include <cmath>

#include "minorctl/core/arm_model.hpp"

namespace minorctl {

template <ArmModel Arm>
struct JointState {
  typename Arm::JointVector q_rad = Arm::JointVector::Zero();
  typename Arm::JointVector dq_radps = Arm::JointVector::Zero();
};

// What a real joint adds and the control model leaves out, for a plant whose model is wrong on
// purpose (tools/engine): rotor inertia (armature) on the diagonal of M, viscous friction b dq and
// Coulomb friction c sign(dq), the sign smoothed to tanh(dq / coulomb_speed_radps) so that RK4
// integrates a continuous right-hand side. All zero: the model's own dynamics.
template <ArmModel Arm>
struct JointTerms {
  using Scalar = typename Arm::Scalar;
  typename Arm::JointVector armature_kgm2 = Arm::JointVector::Zero();
  typename Arm::JointVector viscous_Nmsprad = Arm::JointVector::Zero();
  typename Arm::JointVector coulomb_Nm = Arm::JointVector::Zero();
  Scalar coulomb_speed_radps = Scalar(0.01);
};

// ddtheta at (theta, dtheta) under tau, with the braked joints held. data is the workspace.
template <ArmModel Arm>
typename Arm::JointVector forward_dynamics(const Arm& model, typename Arm::Data& data,
                                           const typename Arm::JointVector& q,
                                           const typename Arm::JointVector& dq,
                                           const typename Arm::JointVector& tau_Nm,
                                           unsigned braked_mask = 0,
                                           const JointTerms<Arm>* terms = nullptr) {
  model.compute_frames(data, q);
  model.compute_dynamics(data, dq);
  typename Arm::JointVector rhs = tau_Nm - data.bias_Nm;
  if (terms) {
    data.mass.diagonal() += terms->armature_kgm2;
    for (int j = 0; j < Arm::kJoints; ++j) {
      rhs[j] -= terms->viscous_Nmsprad[j] * dq[j] +
                terms->coulomb_Nm[j] * std::tanh(dq[j] / terms->coulomb_speed_radps);
    }
  }
  if (braked_mask == 0) return Eigen::LDLT<typename Arm::JointMatrix>(data.mass).solve(rhs);
  typename Arm::JointMatrix Mb = data.mass;
  for (int j = 0; j < Arm::kJoints; ++j) {
    if ((braked_mask >> j) & 1u) {
      Mb.row(j).setZero();
      Mb.col(j).setZero();
      Mb(j, j) = 1;
      rhs[j] = 0;
    }
  }
  return Eigen::LDLT<typename Arm::JointMatrix>(Mb).solve(rhs);
}

// The same with a workspace of its own, for one-off calls.
template <ArmModel Arm>
typename Arm::JointVector forward_dynamics(const Arm& model, const typename Arm::JointVector& q,
                                           const typename Arm::JointVector& dq,
                                           const typename Arm::JointVector& tau_Nm,
                                           unsigned braked_mask = 0,
                                           const JointTerms<Arm>* terms = nullptr) {
  typename Arm::Data data;
  return forward_dynamics(model, data, q, dq, tau_Nm, braked_mask, terms);
}

// One RK4 step of dt_s; the braked joints start (and stay) at zero velocity.
template <ArmModel Arm>
JointState<Arm> rk4_step(const Arm& model, typename Arm::Data& data, JointState<Arm> s,
                         const typename Arm::JointVector& tau_Nm, typename Arm::Scalar dt_s,
                         unsigned braked_mask = 0, const JointTerms<Arm>* terms = nullptr) {
  using V = typename Arm::JointVector;
  using S = typename Arm::Scalar;
  for (int j = 0; j < Arm::kJoints; ++j) {
    if ((braked_mask >> j) & 1u) s.dq_radps[j] = 0;
  }
  auto f = [&](const V& q, const V& dq) {
    return forward_dynamics(model, data, q, dq, tau_Nm, braked_mask, terms);
  };
  const V k1q = s.dq_radps;
  const V k1v = f(s.q_rad, s.dq_radps);
  const V k2q = s.dq_radps + S(0.5) * dt_s * k1v;
  const V k2v = f(V(s.q_rad + S(0.5) * dt_s * k1q), k2q);
  const V k3q = s.dq_radps + S(0.5) * dt_s * k2v;
  const V k3v = f(V(s.q_rad + S(0.5) * dt_s * k2q), k3q);
  const V k4q = s.dq_radps + dt_s * k3v;
  const V k4v = f(V(s.q_rad + dt_s * k3q), k4q);
  JointState<Arm> next;
  next.q_rad = s.q_rad + (dt_s / S(6)) * (k1q + S(2) * k2q + S(2) * k3q + k4q);
  next.dq_radps = s.dq_radps + (dt_s / S(6)) * (k1v + S(2) * k2v + S(2) * k3v + k4v);
  return next;
}

// The same with a workspace of its own, for one-off calls.
template <ArmModel Arm>
JointState<Arm> rk4_step(const Arm& model, const JointState<Arm>& s,
                         const typename Arm::JointVector& tau_Nm, typename Arm::Scalar dt_s,
                         unsigned braked_mask = 0, const JointTerms<Arm>* terms = nullptr) {
  typename Arm::Data data;
  return rk4_step(model, data, s, tau_Nm, dt_s, braked_mask, terms);
}

}  // namespace minorctl
