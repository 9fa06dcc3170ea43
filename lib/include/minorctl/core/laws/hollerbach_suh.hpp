#pragma once
// Hollerbach and Suh's local torque minimisation, Eqs. (4)-(5):
//   tau_hat = M J^+ ddx* + N                                   (5)
//   tau     = tau_hat - M [M (I - J^+ J)]^+ tau_hat            (4)
// I - J^+ J = Z Z^T for an orthonormal null-space basis Z of J, and with B = M Z (full column
// rank) [M Z Z^T]^+ = Z (B^T B)^-1 B^T, so M [M (I - J^+ J)]^+ tau_hat = B (B^T B)^-1 B^T tau_hat:
// tau is tau_hat minus its projection on range(M Z). The rank is N - M by construction, so no
// spurious 1e-15 singular value is ever inverted.
#include <Eigen/Cholesky>

#include "minorctl/core/arm_model.hpp"
#include "minorctl/core/laws/law.hpp"
#include "minorctl/core/pseudoinverse.hpp"
#include "minorctl/core/step_guard.hpp"
#include "minorctl/core/task_command.hpp"

namespace minorctl {

template <ArmModel Arm>
struct HollerbachSuhStep {
  using Scalar = typename Arm::Scalar;
  static constexpr int N = Arm::kJoints;
  static constexpr int M = Arm::kTaskDim;
  static constexpr int R = N - M;

  void reset() {}

  // Defined below the class, so that an `extern template` of the class (minorctl/arms/) keeps
  // callers from compiling it again.
  StepStatus step(const Arm& model, const LawConfig<Scalar, N>& cfg, typename Arm::Data& data,
                  const StepInput<Scalar, N, M>& in, StepOutput<Scalar, N>& out);
};

template <ArmModel Arm>
StepStatus HollerbachSuhStep<Arm>::step(const Arm& model, const LawConfig<Scalar, N>& cfg,
                                        typename Arm::Data& data, const StepInput<Scalar, N, M>& in,
                                        StepOutput<Scalar, N>& out) {
  if (!begin_step(in, out)) return out.status;
  const Vec<Scalar, M> ddx = baseline_terms(model, data, in, cfg.task);
  const auto& J = data.J;
  const auto& mass = data.mass;
  const auto pinv = pseudo_inverse(J, cfg.damping);
  out.sigma_min = pinv.sigma_min;
  out.status = pinv.damped ? StepStatus::kNearSingular : StepStatus::kOk;
  const Vec<Scalar, N> ddq_hat = pinv.matrix * ddx;
  const Vec<Scalar, N> tau_hat = mass * ddq_hat + data.bias_Nm;  // Eq. (5)

  const Mat<Scalar, N, R> Z = null_space_basis(J);
  const Mat<Scalar, N, R> B = mass * Z;
  const Eigen::LDLT<Mat<Scalar, R, R>> btb(B.transpose() * B);
  const Vec<Scalar, R> coeff = btb.solve(Vec<Scalar, R>(B.transpose() * tau_hat));
  Vec<Scalar, N> tau = tau_hat - B * coeff;  // Eq. (4)
  // The acceleration this torque produces: ddq_hat minus the removed self-motion Z coeff.
  out.ddq_command_radps2 = ddq_hat - Z * coeff;
  if (!limit_step(cfg, in.q_rad, in.dq_radps, J, mass, data.bias_Nm, out)) return out.status;
  if (changes_acceleration(out.limit_status)) tau = mass * out.ddq_command_radps2 + data.bias_Nm;
  finish_step(cfg, tau, out);
  return out.status;
}

template <ArmModel Arm>
using HollerbachSuhLaw = Law<Arm, HollerbachSuhStep>;

}  // namespace minorctl
