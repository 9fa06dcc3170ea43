#pragma once
// The safety checks every law runs on its way in and out of a step.
#include "minorctl/core/step_types.hpp"

namespace minorctl {

template <typename Scalar, int N, int M>
bool inputs_finite(const StepInput<Scalar, N, M>& in) {
  return in.q_rad.allFinite() && in.dq_radps.allFinite() && in.target.position_m.allFinite() &&
         in.target.velocity_mps.allFinite() && in.target.acceleration_mps2.allFinite();
}

// Zero torque and the fault status: the defined output of a step that cannot be trusted.
template <typename Scalar, int N>
void fail_step(StepOutput<Scalar, N>& out, StepStatus status) {
  out.torque_Nm.setZero();
  out.ddq_command_radps2.setZero();
  out.saturated_mask = 0;
  out.status = status;
}

// The entry check of every law: clears the per-step diagnostics and rejects non-finite inputs
// (zero torque, kInvalidInput). Returns false when the step must end here.
template <typename Scalar, int N, int M>
bool begin_step(const StepInput<Scalar, N, M>& in, StepOutput<Scalar, N>& out) {
  out.rdc_subset = -1;
  if (inputs_finite(in)) return true;
  fail_step(out, StepStatus::kInvalidInput);
  return false;
}

// The limit stage on out.ddq_command_radps2 (limit_stage.hpp), its diagnostics in out. q, dq: the
// state the bounds are for; tau_0: the torque at zero acceleration. Returns false, with the step
// failed (zero torque, kInvalidInput), on bounds that are NaN, negative or inverted. Whether the
// law must recompute its torque from the new acceleration: changes_acceleration(out.limit_status).
template <typename Scalar, int N, int M>
bool limit_step(const LawConfig<Scalar, N>& cfg, const Vec<Scalar, N>& q, const Vec<Scalar, N>& dq,
                const Mat<Scalar, M, N>& J, const Mat<Scalar, N, N>& mass,
                const Vec<Scalar, N>& tau_0, StepOutput<Scalar, N>& out) {
  const LimitResult<Scalar, N> res = limit_acceleration<Scalar, N, M>(
      cfg.limits, cfg.period_s, q, dq, J, mass, tau_0, out.ddq_command_radps2);
  out.limit_status = res.status;
  out.task_scale = res.task_scale;
  out.limited_mask = res.limited_mask;
  if (res.status != LimitStatus::kInvalidBounds) return true;
  fail_step(out, StepStatus::kInvalidInput);
  return false;
}

// Checks the law's torque and applies the per-joint limits. Each joint is clamped on its own,
// as a drive's current limit would do, rather than the vector being scaled.
template <typename Scalar, int N>
void finish_step(const LawConfig<Scalar, N>& cfg, const Vec<Scalar, N>& torque_Nm,
                 StepOutput<Scalar, N>& out) {
  if (!torque_Nm.allFinite() || !out.ddq_command_radps2.allFinite()) {
    fail_step(out, StepStatus::kNumericalFailure);
    return;
  }
  out.torque_Nm = torque_Nm;
  out.saturated_mask = 0;
  if (cfg.limit_torque) {
    for (int j = 0; j < N; ++j) {
      const Scalar limit = cfg.torque_limit_Nm[j];
      if (out.torque_Nm[j] > limit || out.torque_Nm[j] < -limit) {
        out.torque_Nm[j] = out.torque_Nm[j] > Scalar(0) ? limit : -limit;
        out.saturated_mask |= (1u << j);
      }
    }
    if (out.saturated_mask != 0) out.status = worst(out.status, StepStatus::kTorqueSaturated);
  }
}

}  // namespace minorctl
