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
#include "minorctl/core/pseudoinverse.hpp"
#include "minorctl/core/step_guard.hpp"
#include "minorctl/core/task_command.hpp"

namespace minorctl {

template <ArmModel Arm>
class HollerbachSuhLaw {
 public:
  using Scalar = typename Arm::Scalar;
  static constexpr int N = Arm::kJoints;
  static constexpr int M = Arm::kTaskDim;
  static constexpr int R = N - M;
  using Input = StepInput<Scalar, N, M>;
  using Output = StepOutput<Scalar, N>;
  using Config = LawConfig<Scalar, N>;

  HollerbachSuhLaw(const Arm& arm, const Config& cfg) : arm_(arm), cfg_(cfg) {}
  void reset() {}

  StepStatus step(const Input& in, Output& out) {
    if (!begin_step(in, out)) return out.status;
    const BaselineTerms<Arm> terms = baseline_terms(arm_, in, cfg_.task);
    const auto& J = terms.J;
    const auto& mass = terms.mass;
    const auto& bias = terms.bias_Nm;
    const auto& ddx = terms.ddx_cmd;
    const auto pinv = pseudo_inverse(J, cfg_.damping);
    out.sigma_min = pinv.sigma_min;
    out.status = pinv.damped ? StepStatus::kNearSingular : StepStatus::kOk;
    const Vec<Scalar, N> ddq_hat = pinv.matrix * ddx;
    const Vec<Scalar, N> tau_hat = mass * ddq_hat + bias;  // Eq. (5)

    const Mat<Scalar, N, R> Z = null_space_basis(J);
    const Mat<Scalar, N, R> B = mass * Z;
    const Eigen::LDLT<Mat<Scalar, R, R>> btb(B.transpose() * B);
    const Vec<Scalar, R> coeff = btb.solve(Vec<Scalar, R>(B.transpose() * tau_hat));
    const Vec<Scalar, N> tau = tau_hat - B * coeff;  // Eq. (4)
    // The acceleration this torque produces: ddq_hat minus the removed self-motion Z coeff.
    out.ddq_command_radps2 = ddq_hat - Z * coeff;
    finish_step(cfg_, tau, out);
    return out.status;
  }

 private:
  Arm arm_;
  Config cfg_;
};

}  // namespace minorctl
