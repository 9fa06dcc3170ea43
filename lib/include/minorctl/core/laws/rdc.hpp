#pragma once
// Hirose and Ma's redundancy decomposition control (Sec. 2): for each of the C(N, M) joint
// subsets, the other N - M joints keep their velocity over the sample (zero acceleration) and
// the subset's accelerations solve J_s ddtheta_s = ddx* with its M x M sub-Jacobian; the torque
// tau = M ddtheta + N (Eq. (1)) of smallest norm wins. Subsets whose minor is masked out (zero by
// structure) are never candidates.
#include <Eigen/LU>

#include "minorctl/core/arm_model.hpp"
#include "minorctl/core/combinatorics.hpp"
#include "minorctl/core/laws/law.hpp"
#include "minorctl/core/minors.hpp"
#include "minorctl/core/pseudoinverse.hpp"
#include "minorctl/core/step_guard.hpp"
#include "minorctl/core/task_command.hpp"

namespace minorctl {

template <ArmModel Arm>
struct RdcStep {
  using Scalar = typename Arm::Scalar;
  static constexpr int N = Arm::kJoints;
  static constexpr int M = Arm::kTaskDim;

  void reset() {}

  // Defined below the class, so that an `extern template` of the class (minorctl/arms/) keeps
  // callers from compiling it again.
  StepStatus step(const Arm& model, const LawConfig<Scalar, N>& cfg, typename Arm::Data& data,
                  const StepInput<Scalar, N, M>& in, StepOutput<Scalar, N>& out);

 private:
  static Scalar smallest_singular_value(const Mat<Scalar, M, N>& J) {
    using std::sqrt;
    const Scalar ev = smallest_eigenvalue<Scalar, M>(Mat<Scalar, M, M>(J * J.transpose()));
    return ev > Scalar(0) ? sqrt(ev) : Scalar(0);
  }
};

template <ArmModel Arm>
StepStatus RdcStep<Arm>::step(const Arm& model, const LawConfig<Scalar, N>& cfg,
                              typename Arm::Data& data, const StepInput<Scalar, N, M>& in,
                              StepOutput<Scalar, N>& out) {
  using Sets = Subsets<N, M>;
  if (!begin_step(in, out)) return out.status;
  const Vec<Scalar, M> ddx = baseline_terms(model, data, in, cfg.task);
  const auto& J = data.J;
  const auto& mass = data.mass;
  const auto& bias = data.bias_Nm;
  const auto& mask = model.minor_mask();
  const Scalar s0 = cfg.damping.singular_value_threshold;
  // A subset whose minor is below sigma_0^M is treated as singular and skipped.
  Scalar det_tolerance = Scalar(1);
  for (int i = 0; i < M; ++i) det_tolerance *= s0;
  out.sigma_min = smallest_singular_value(J);
  out.status = StepStatus::kOk;

  Scalar best_norm = Scalar(0);
  Vec<Scalar, N> best_tau = Vec<Scalar, N>::Zero();
  for (int c = 0; c < Sets::kCount; ++c) {
    if (!mask.kept[c]) continue;
    const Mat<Scalar, M, M> A = sub_jacobian(J, Sets::kAll[c]);
    const Eigen::PartialPivLU<Mat<Scalar, M, M>> lu(A);
    const Scalar det = lu.determinant();
    if (!(det > det_tolerance || det < -det_tolerance)) continue;
    const Vec<Scalar, M> dds = lu.solve(ddx);
    Vec<Scalar, N> ddq = Vec<Scalar, N>::Zero();
    for (int i = 0; i < M; ++i) ddq[Sets::kAll[c][i]] = dds[i];
    const Vec<Scalar, N> tau = mass * ddq + bias;
    const Scalar norm = tau.norm();
    if (out.rdc_subset < 0 || norm < best_norm) {
      best_norm = norm;
      best_tau = tau;
      out.rdc_subset = c;
      out.ddq_command_radps2 = ddq;
    }
  }
  if (out.rdc_subset < 0) {
    // Every subset singular: fall back to the damped pseudoinverse of the whole J.
    const auto pinv = pseudo_inverse(J, cfg.damping);
    out.ddq_command_radps2 = pinv.matrix * ddx;
    best_tau = mass * out.ddq_command_radps2 + bias;
    out.status = StepStatus::kNearSingular;
  } else if (out.sigma_min < s0) {
    out.status = StepStatus::kNearSingular;
  }
  if (!limit_step(cfg, in.q_rad, in.dq_radps, J, mass, bias, out)) return out.status;
  if (changes_acceleration(out.limit_status)) best_tau = mass * out.ddq_command_radps2 + bias;
  finish_step(cfg, best_tau, out);
  return out.status;
}

template <ArmModel Arm>
using RdcLaw = Law<Arm, RdcStep>;

}  // namespace minorctl
