#pragma once
// Supervision of a running controller: the bounds a run must stay within, checked every cycle on
// what the controller measured and commanded. The first bound crossed is latched, with what and
// which joint, so that the caller can safe-stop and say why; a run whose supervisor has a breach
// must not report success.
//
// Watched, each only where its bound is finite:
//   - the task tracking error |x_d - x| (the caller's norm of model.task_error()'s position part)
//     and, on a pose task, the orientation error |log(R_d R^T)| (the norm of its rotation part);
//   - per joint: position range, |speed|, |commanded torque| (JointLimits);
//   - per joint: the rate of the position change between two checks, |q_k - q_{k-1}| / dt (beyond
//     what the joint can move, it is an encoder jump or another node's feedback, not motion; dt is
//     the time that really passed, so that a late cycle is not taken for a jump);
//   - the law's status: near-singular (damped) and torque-saturated for more consecutive cycles
//     than allowed, and any fault status;
//   - the drives' side of saturation: cycles in a row whose command the bus clamped (a torque
//     beyond what the protocol carries, such as an MIT motor's t_max), against the same bound as
//     the law's saturation (note_clamped()): the arm does not get the torque the law asked for.
// No OS, no heap: it runs in the firmware as in minorctl-ctrl.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "minorctl/core/joint_limits.hpp"
#include "minorctl/core/step_types.hpp"
#include "minorctl/core/types.hpp"

namespace minorctl {

enum class Breach : std::uint8_t {
  kNone = 0,
  kTaskError,         // |x_d - x| above its bound
  kOrientationError,  // the pose task's orientation error above its bound
  kPositionLimit,     // a joint outside [q_min, q_max]
  kVelocityLimit,     // a joint faster than dq_max
  kTorqueLimit,       // a commanded torque above torque_max
  kPositionJump,      // a joint's position changed faster than the joint can move
  kNearSingular,      // the law damped (kNearSingular) for too many consecutive cycles
  kTorqueSaturated,   // the law clamped torque (kTorqueSaturated) for too many consecutive cycles
  kDriveClamped,      // the bus clamped a joint's command for too many consecutive cycles
  kLawFault,          // the law returned a fault status
  kNonFinite,         // NaN or Inf in the measured state or the task error, or no time passed
};

constexpr const char* to_string(Breach b) {
  switch (b) {
    case Breach::kNone: return "none";
    case Breach::kTaskError: return "task error above its bound";
    case Breach::kOrientationError: return "orientation error above its bound";
    case Breach::kPositionLimit: return "joint position outside its limits";
    case Breach::kVelocityLimit: return "joint velocity above its limit";
    case Breach::kTorqueLimit: return "joint torque above its limit";
    case Breach::kPositionJump: return "joint position changed faster than the joint can move";
    case Breach::kNearSingular: return "near-singular for too long";
    case Breach::kTorqueSaturated: return "torque saturated for too long";
    case Breach::kDriveClamped: return "the drive's torque range clamped the command for too long";
    case Breach::kLawFault: return "the law reported a fault";
    case Breach::kNonFinite: return "non-finite measurement";
  }
  return "unknown";
}

template <typename Scalar, int N>
struct SupervisionLimits {
  static constexpr Scalar kUnbounded = std::numeric_limits<Scalar>::infinity();
  std::array<JointLimits<Scalar>, static_cast<std::size_t>(N)> joints{};  // infinite: not watched
  Scalar task_error_max_m = kUnbounded;
  Scalar orientation_error_max_rad = kUnbounded;  // pose tasks only
  Scalar position_rate_max_radps = kUnbounded;    // largest |q_k - q_{k-1}| / dt between two checks
  std::int32_t near_singular_max_cycles = std::numeric_limits<std::int32_t>::max();  // consecutive
  std::int32_t saturated_max_cycles = std::numeric_limits<std::int32_t>::max();      // consecutive
};

// What crossed which bound first: value against bound, at which cycle (counted from the first
// check) and for which joint (-1 where no joint is meant).
template <typename Scalar>
struct BreachInfo {
  Breach what = Breach::kNone;
  int joint = -1;
  Scalar value = 0;
  Scalar bound = 0;
  std::int64_t cycle = -1;
};

template <typename Scalar, int N>
class Supervisor {
 public:
  explicit Supervisor(const SupervisionLimits<Scalar, N>& limits = {}) : limits_(limits) {}

  // One cycle: the measured joint state, |x_d - x|, the law's output (its torque and status) and
  // the time since the previous check. Returns true while no bound has been crossed; the first
  // breach is latched until reset().
  bool check(const Vec<Scalar, N>& q_rad, const Vec<Scalar, N>& dq_radps, Scalar task_error_m,
             const StepOutput<Scalar, N>& law, Scalar elapsed_s) {
    return check_cycle(q_rad, dq_radps, task_error_m, nullptr, law, elapsed_s);
  }
  // The same on a pose task, with its orientation error in rad.
  bool check(const Vec<Scalar, N>& q_rad, const Vec<Scalar, N>& dq_radps, Scalar task_error_m,
             Scalar orientation_error_rad, const StepOutput<Scalar, N>& law, Scalar elapsed_s) {
    return check_cycle(q_rad, dq_radps, task_error_m, &orientation_error_rad, law, elapsed_s);
  }

  bool breached() const { return breach_.what != Breach::kNone; }
  const BreachInfo<Scalar>& breach() const { return breach_; }
  // Over every checked cycle: cycles the law reported near-singular / torque-saturated, and the
  // largest task error (and orientation error, where one was checked).
  std::int64_t near_singular_cycles() const { return near_singular_cycles_; }
  std::int64_t saturated_cycles() const { return saturated_cycles_; }
  Scalar peak_task_error_m() const { return peak_task_error_m_; }
  bool watched_orientation() const { return watched_orientation_; }
  Scalar peak_orientation_error_rad() const { return peak_orientation_error_rad_; }
  std::int64_t cycles() const { return cycles_; }
  const SupervisionLimits<Scalar, N>& limits() const { return limits_; }

  // After the cycle's torque went out: the joints whose command the bus clamped (bit j: joint j).
  // Returns true while no bound has been crossed.
  bool note_clamped(std::uint32_t joint_mask) {
    clamped_run_ = joint_mask != 0 ? clamped_run_ + 1 : 0;
    if (joint_mask != 0) ++clamped_cycles_;
    if (clamped_run_ > limits_.saturated_max_cycles) {
      int joint = 0;
      while (joint < 31 && ((joint_mask >> joint) & 1u) == 0) ++joint;
      latch(Breach::kDriveClamped, joint, Scalar(clamped_run_),
            Scalar(limits_.saturated_max_cycles), cycles_ - 1);
    }
    return !breached();
  }
  std::int64_t clamped_cycles() const { return clamped_cycles_; }

  // Forgets the breach, the counters and the previous position: a new run.
  void reset() { *this = Supervisor(limits_); }

 private:
  bool check_cycle(const Vec<Scalar, N>& q_rad, const Vec<Scalar, N>& dq_radps, Scalar task_error_m,
                   const Scalar* orientation_error_rad, const StepOutput<Scalar, N>& law,
                   Scalar elapsed_s) {
    using std::abs;
    const std::int64_t cycle = cycles_++;
    const bool orientation_finite =
        orientation_error_rad == nullptr || std::isfinite(*orientation_error_rad);
    if (!q_rad.allFinite() || !dq_radps.allFinite() || !std::isfinite(task_error_m) ||
        !orientation_finite || !(elapsed_s > Scalar(0))) {
      latch(Breach::kNonFinite, -1, Scalar(0), Scalar(0), cycle);
    }
    peak_task_error_m_ = task_error_m > peak_task_error_m_ ? task_error_m : peak_task_error_m_;
    if (task_error_m > limits_.task_error_max_m) {
      latch(Breach::kTaskError, -1, task_error_m, limits_.task_error_max_m, cycle);
    }
    if (orientation_error_rad != nullptr) {
      const Scalar e = *orientation_error_rad;
      watched_orientation_ = true;
      peak_orientation_error_rad_ =
          e > peak_orientation_error_rad_ ? e : peak_orientation_error_rad_;
      if (e > limits_.orientation_error_max_rad)
        latch(Breach::kOrientationError, -1, e, limits_.orientation_error_max_rad, cycle);
    }
    for (int j = 0; j < N; ++j) {
      const JointLimits<Scalar>& lim = limits_.joints[static_cast<std::size_t>(j)];
      if (q_rad[j] < lim.q_min_rad)
        latch(Breach::kPositionLimit, j, q_rad[j], lim.q_min_rad, cycle);
      if (q_rad[j] > lim.q_max_rad)
        latch(Breach::kPositionLimit, j, q_rad[j], lim.q_max_rad, cycle);
      if (abs(dq_radps[j]) > lim.dq_max_radps)
        latch(Breach::kVelocityLimit, j, dq_radps[j], lim.dq_max_radps, cycle);
      if (abs(law.torque_Nm[j]) > lim.torque_max_Nm) {
        latch(Breach::kTorqueLimit, j, law.torque_Nm[j], lim.torque_max_Nm, cycle);
      }
      if (have_previous_ &&
          abs(q_rad[j] - q_previous_[j]) > limits_.position_rate_max_radps * elapsed_s) {
        latch(Breach::kPositionJump, j, (q_rad[j] - q_previous_[j]) / elapsed_s,
              limits_.position_rate_max_radps, cycle);
      }
    }
    q_previous_ = q_rad;
    have_previous_ = true;

    near_singular_run_ = law.status == StepStatus::kNearSingular ? near_singular_run_ + 1 : 0;
    saturated_run_ = law.status == StepStatus::kTorqueSaturated ? saturated_run_ + 1 : 0;
    if (law.status == StepStatus::kNearSingular) ++near_singular_cycles_;
    if (law.status == StepStatus::kTorqueSaturated) ++saturated_cycles_;
    if (near_singular_run_ > limits_.near_singular_max_cycles) {
      latch(Breach::kNearSingular, -1, Scalar(near_singular_run_),
            Scalar(limits_.near_singular_max_cycles), cycle);
    }
    if (saturated_run_ > limits_.saturated_max_cycles) {
      latch(Breach::kTorqueSaturated, -1, Scalar(saturated_run_),
            Scalar(limits_.saturated_max_cycles), cycle);
    }
    if (is_fault(law.status))
      latch(Breach::kLawFault, -1, Scalar(static_cast<int>(law.status)), Scalar(0), cycle);
    return !breached();
  }

  void latch(Breach what, int joint, Scalar value, Scalar bound, std::int64_t cycle) {
    if (breached()) return;  // the first one is the cause; what follows is its consequence
    breach_ = {what, joint, value, bound, cycle};
  }

  SupervisionLimits<Scalar, N> limits_;
  BreachInfo<Scalar> breach_{};
  Vec<Scalar, N> q_previous_ = Vec<Scalar, N>::Zero();
  bool have_previous_ = false;
  std::int64_t cycles_ = 0;
  std::int32_t near_singular_run_ = 0;
  std::int32_t saturated_run_ = 0;
  std::int64_t near_singular_cycles_ = 0;
  std::int64_t saturated_cycles_ = 0;
  std::int32_t clamped_run_ = 0;
  std::int64_t clamped_cycles_ = 0;
  Scalar peak_task_error_m_ = 0;
  bool watched_orientation_ = false;
  Scalar peak_orientation_error_rad_ = 0;
};

}  // namespace minorctl
