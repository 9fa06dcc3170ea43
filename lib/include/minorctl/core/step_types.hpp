#pragma once
// The one step interface every control law offers: measured joint state and desired task state
// in, joint torque and diagnostics out, a status value instead of exceptions.
#include <cstdint>
#include <limits>

#include "minorctl/core/limits/limit_stage.hpp"
#include "minorctl/core/pseudoinverse.hpp"
#include "minorctl/core/types.hpp"

namespace minorctl {

// Ordered by severity: a step reports the most severe condition it met.
enum class StepStatus : std::uint8_t {
  kOk = 0,
  kNearSingular = 1,      // sigma_min(J) below the threshold: damped pseudoinverse used
  kTorqueSaturated = 2,   // at least one joint clamped to its torque limit (see saturated_mask)
  kNumericalFailure = 3,  // the law produced a non-finite value: torque is zero
  kInvalidInput = 4,      // NaN/Inf in the measured or desired state: torque is zero
};

// A fault means the torque is a safe default (zero), not the law's: the caller must stop.
constexpr bool is_fault(StepStatus s) { return s >= StepStatus::kNumericalFailure; }

constexpr const char* to_string(StepStatus s) {
  switch (s) {
    case StepStatus::kOk: return "ok";
    case StepStatus::kNearSingular: return "near-singular";
    case StepStatus::kTorqueSaturated: return "torque-saturated";
    case StepStatus::kNumericalFailure: return "numerical-failure";
    case StepStatus::kInvalidInput: return "invalid-input";
  }
  return "unknown";
}

constexpr StepStatus worst(StepStatus a, StepStatus b) { return a > b ? a : b; }

template <typename Scalar, int M>
struct TaskTarget {
  Vec<Scalar, M> position_m = Vec<Scalar, M>::Zero();
  Vec<Scalar, M> velocity_mps = Vec<Scalar, M>::Zero();
  Vec<Scalar, M> acceleration_mps2 = Vec<Scalar, M>::Zero();
};

template <typename Scalar, int N, int M>
struct StepInput {
  Vec<Scalar, N> q_rad = Vec<Scalar, N>::Zero();     // measured theta^i
  Vec<Scalar, N> dq_radps = Vec<Scalar, N>::Zero();  // measured dtheta^i
  TaskTarget<Scalar, M> target{};                    // x_d, dx_d, ddx_d at t_i
};

template <typename Scalar, int N>
struct StepOutput {
  Vec<Scalar, N> torque_Nm = Vec<Scalar, N>::Zero();
  StepStatus status = StepStatus::kOk;
  // Diagnostics.
  Vec<Scalar, N> ddq_command_radps2 = Vec<Scalar, N>::Zero();  // the commanded joint acceleration
  Scalar sigma_min = 0;  // smallest singular value of J at the measured state (for M >= 4 above
                         // the threshold possibly a lower bound, pseudoinverse.hpp)
  std::uint32_t saturated_mask = 0;  // bit j set: joint j was clamped
  int rdc_subset = -1;               // RDC only: index of the winning joint subset
  // The limit stage (LawConfig::limits; core/limits/limit_stage.hpp).
  LimitStatus limit_status = LimitStatus::kOff;
  Scalar task_scale = Scalar(1);   // s: the share of the task's acceleration met
  std::uint32_t limited_mask = 0;  // bit j set: joint j at a bound of the stage
};

// Diagonal PD gains, the same for every coordinate.
template <typename Scalar>
struct Gains {
  Scalar kp_per_s2 = Scalar(400);
  Scalar kv_per_s = Scalar(40);
};

// What the null-space term of Eq. (6) adds to J^+ dx_d. The paper's kappa P grad H (P = I - J^+ J)
// has kappa in rad^2 s^-1 m^-M: its effect grows with the arm's size to the power M and depends on
// the task's units (a pose task mixes m and rad). The other two forms do not change when a task
// row is rescaled (docs/results.md, "Beyond the paper's line").
enum class NullSpaceForm : std::uint8_t {
  kMeasure = 0,  // kappa P grad H, Eq. (6) as the paper writes it (the default)
  kLogMeasure =
      1,  // kappa P grad log H, kappa in 1/s; grows as a minor nears zero (up to the guard)
  kSpeedScaled =
      2,  // kappa |J^+ dx_d| P grad H / |P grad H|: a null-space speed of kappa times the
          // minimum-norm joint speed along the ascent of H; kappa without unit
};

template <typename Scalar, int N>
struct LawConfig {
  Scalar period_s = Scalar(0.002);  // Delta t of Eqs. (8) and (9)
  Scalar kappa = Scalar(0.001);     // null-space gain of Eq. (6)
  NullSpaceForm null_space = NullSpaceForm::kMeasure;
  Gains<Scalar> task{};   // K_p, K_v of Eqs. (3) and (5)
  Gains<Scalar> joint{};  // K'_p, K'_v of Eq. (10)
  // Closed-loop (CLIK) task correction added to dx_d in Eq. (6): dx_d + clik_gain (x_d - x).
  // Off (0) by default: the paper's Eq. (6) is open loop.
  Scalar clik_gain_per_s = Scalar(0);
  // Guard of the minor-measure gradient (see minor_measure_with_gradient), in m^M.
  Scalar minor_epsilon = Scalar(1e-6);
  DampingConfig<Scalar> damping{};
  // Per-joint torque limits; off by default so the paper's experiment is unchanged.
  bool limit_torque = false;
  Vec<Scalar, N> torque_limit_Nm =
      Vec<Scalar, N>::Constant(std::numeric_limits<Scalar>::infinity());
  // Joint range, speed, acceleration and torque as hard bounds inside the law, between its joint
  // acceleration and Eq. (10); off by default so the paper's experiment is unchanged.
  LimitConfig<Scalar, N> limits{};
};

}  // namespace minorctl
