#pragma once
// What a closed-loop run keeps of itself, on the host and on the board alike: one row per sample
// (joint state, torque, minors, task error) and the summary statistics over the rows (peak and RMS
// torque norm, the smallest minors and whether one changed sign, the task error, the worst status).
// minorctl-sim and minorctl-ctrl write the rows as CSV and the summary as a table
// (tools/run_log.hpp); the firmware prints the same statistics. No heap, no I/O. N joints, M task
// coordinates (2: the planar arm; 3: a spatial arm's tool position; 6: its pose), in the arm's
// scalar (double on the host; float on a Cortex-M without a double FPU, which then computes no double).
#include <array>
#include <cmath>
#include <limits>

#include "minorctl/core/arm_model.hpp"
#include "minorctl/core/combinatorics.hpp"
#include "minorctl/core/minor_mask.hpp"
#include "minorctl/core/minors.hpp"
#include "minorctl/core/step_types.hpp"

namespace minorctl {

// One sample of a run, in SI units.
template <int N, int M = 2, typename Scalar = double>
struct RunRow {
  static constexpr int kMinors = binomial(N, M);
  static constexpr bool kSpatial = M != 2;
  Scalar t_s = 0;
  Vec<Scalar, N> q_rad = Vec<Scalar, N>::Zero();
  Vec<Scalar, N> dq_radps = Vec<Scalar, N>::Zero();
  Vec<Scalar, N> tau_Nm = Vec<Scalar, N>::Zero();
  Vec<Scalar, kMinors> minors = Vec<Scalar, kMinors>::Zero();  // masked ones 0
  Scalar measure = 0;                                          // H of Eq. (7) over the kept minors
  Scalar task_err_m = 0;                                       // |p_d - p|
  Scalar orient_err_rad = 0;                                   // |log(R_d R^T)| (pose task only)
  // Spatial arms: the joint origins and the tool point, base frame (for the plots).
  std::array<Vec<Scalar, 3>, N> joint_m{};
  Vec<Scalar, 3> tool_m = Vec<Scalar, 3>::Zero();
  StepStatus status = StepStatus::kOk;
};

// The row of one sample: the arm's frames at q give the minors, H (Eq. 7) over the kept minors and
// the task error against the target position x_d.
template <ArmModel Arm>
RunRow<Arm::kJoints, Arm::kTaskDim, typename Arm::Scalar> make_row(
    const Arm& arm, typename Arm::Data& d, typename Arm::Scalar t_s,
    const typename Arm::JointVector& q_rad, const typename Arm::JointVector& dq_radps,
    const typename Arm::JointVector& tau_Nm, const typename Arm::TaskVector& x_d,
    StepStatus status) {
  using Scalar = typename Arm::Scalar;
  constexpr int N = Arm::kJoints;
  constexpr int M = Arm::kTaskDim;
  using Row = RunRow<N, M, Scalar>;
  Row row;
  row.t_s = t_s;
  row.q_rad = q_rad;
  row.dq_radps = dq_radps;
  row.tau_Nm = tau_Nm;
  arm.compute_frames(d, q_rad);
  arm.compute_kinematics(d, dq_radps);
  row.minors = minors(d.J, arm.minor_mask());
  row.measure = minor_measure<Scalar, Row::kMinors, N, M>(row.minors, arm.minor_mask());
  const auto e = arm.task_error(d, x_d);
  row.task_err_m = e.template head<(M == 2 ? 2 : 3)>().norm();
  if constexpr (M == 6) row.orient_err_rad = e.template tail<3>().norm();
  if constexpr (M != 2) {
    for (int j = 0; j < N; ++j) row.joint_m[j] = d.p[j];
    row.tool_m = d.p_tool;
  }
  row.status = status;
  return row;
}

template <int N, int M = 2, typename Scalar = double>
struct RunSummary {
  static constexpr int kMinors = binomial(N, M);
  MinorMask<N, M> mask =
      MinorMask<N, M>::all();  // the minors watched (a masked one is 0 throughout)
  int samples = 0;
  Scalar peak_tau_norm_Nm = 0;
  Scalar sum_tau_norm_Nm = 0;  // of |tau| (the firmware prints it), as sum_tau_norm2 of |tau|^2
  Scalar sum_tau_norm2 = 0;
  Vec<Scalar, kMinors> smallest_abs_minor =
      Vec<Scalar, kMinors>::Constant(std::numeric_limits<Scalar>::infinity());
  Vec<Scalar, kMinors> first_minor = Vec<Scalar, kMinors>::Zero();
  bool minor_sign_changed = false;
  Scalar final_task_err_m = 0;
  Scalar max_task_err_m = 0;
  Scalar max_orient_err_rad = 0;
  Vec<Scalar, N> peak_abs_tau_Nm = Vec<Scalar, N>::Zero();
  StepStatus worst_status = StepStatus::kOk;
  // The run was cut short by a safe stop (a fault or a crossed bound): the status column says
  // "stopped" whatever the law reported, since the run did not succeed.
  bool stopped = false;

  void add(const RunRow<N, M, Scalar>& r) {
    using std::fabs;
    using std::fmax;
    using std::fmin;
    const Scalar n = r.tau_Nm.norm();
    peak_tau_norm_Nm = fmax(peak_tau_norm_Nm, n);
    sum_tau_norm_Nm += n;
    sum_tau_norm2 += n * n;
    peak_abs_tau_Nm = peak_abs_tau_Nm.cwiseMax(r.tau_Nm.cwiseAbs());
    if (samples == 0) first_minor = r.minors;
    for (int c = 0; c < kMinors; ++c) {
      if (!mask.kept[c]) continue;
      smallest_abs_minor[c] = fmin(smallest_abs_minor[c], fabs(r.minors[c]));
      // A sign change: strictly opposite signs, or a minor that reached exactly zero.
      if (r.minors[c] * first_minor[c] <= Scalar(0)) minor_sign_changed = true;
    }
    final_task_err_m = r.task_err_m;
    max_task_err_m = fmax(max_task_err_m, r.task_err_m);
    max_orient_err_rad = fmax(max_orient_err_rad, r.orient_err_rad);
    worst_status = worst(worst_status, r.status);
    ++samples;
  }
  Scalar rms_tau_norm_Nm() const {
    using std::sqrt;
    return samples > 0 ? sqrt(sum_tau_norm2 / static_cast<Scalar>(samples)) : Scalar(0);
  }
  // The smallest |minor| reached over the kept minors, and which (-1 if none is kept).
  int smallest_kept_minor(Scalar& value) const {
    int best = -1;
    value = std::numeric_limits<Scalar>::infinity();
    for (int c = 0; c < kMinors; ++c) {
      if (mask.kept[c] && smallest_abs_minor[c] < value) {
        value = smallest_abs_minor[c];
        best = c;
      }
    }
    return best;
  }
};

}  // namespace minorctl
