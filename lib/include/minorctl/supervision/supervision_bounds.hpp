#pragma once
// The supervisor's bounds in the units a user gives them (seconds, not cycles), with the defaults of
// minorctl-ctrl and the firmware's CAN master. They suit the paper's arm (1 m, 10 kg rods): 0.05 m
// of task error, 10 rad/s and 1000 N m per joint, no position range; the proposed law's run stays
// well inside them (peak |dq_j| 1.6 rad/s, peak |tau_j| 407 N m, largest task error 0.013 m,
// docs/hil.md). tools/supervision_flags.hpp turns the flags into these; limits() turns these into
// the supervisor's SupervisionLimits at a control period; within_joint_limits() tightens them to a
// model's own joint limits (a spatial arm's position range, speed and torque).
#include <array>
#include <cstdint>

#include "minorctl/supervision/supervisor.hpp"

namespace minorctl {

struct SupervisionBounds {
  double task_error_max_m = 0.05;
  double orientation_error_max_rad = 0.1;  // pose tasks only
  double joint_torque_max_Nm = 1000;
  double joint_velocity_max_radps = 10;
  double position_rate_max_radps = 0;  // 0: twice the velocity limit
  double near_singular_max_s = 0.5;
  double saturated_max_s = 0.1;

  // The same bound for every joint, no position range (the caller adds one where it has one).
  template <int N>
  SupervisionLimits<double, N> limits(double period_s) const {
    SupervisionLimits<double, N> l{};
    for (auto& j : l.joints) {
      j.torque_max_Nm = joint_torque_max_Nm;
      j.dq_max_radps = joint_velocity_max_radps;
    }
    l.task_error_max_m = task_error_max_m;
    l.orientation_error_max_rad = orientation_error_max_rad;
    l.position_rate_max_radps =
        position_rate_max_radps > 0 ? position_rate_max_radps : 2 * joint_velocity_max_radps;
    l.near_singular_max_cycles = static_cast<std::int32_t>(near_singular_max_s / period_s + 0.5);
    l.saturated_max_cycles = static_cast<std::int32_t>(saturated_max_s / period_s + 0.5);
    return l;
  }
};

// Each joint's bound the tighter of the two: the supervisor's and the model's own limit (a joint
// beyond its model's range, speed or torque is off any path the model can follow).
template <typename Scalar, int N>
void within_joint_limits(
    SupervisionLimits<Scalar, N>& l,
    const std::array<JointLimits<Scalar>, static_cast<std::size_t>(N)>& model) {
  for (std::size_t j = 0; j < static_cast<std::size_t>(N); ++j) {
    JointLimits<Scalar>& b = l.joints[j];
    const JointLimits<Scalar>& m = model[j];
    b.q_min_rad = b.q_min_rad > m.q_min_rad ? b.q_min_rad : m.q_min_rad;
    b.q_max_rad = b.q_max_rad < m.q_max_rad ? b.q_max_rad : m.q_max_rad;
    b.dq_max_radps = b.dq_max_radps < m.dq_max_radps ? b.dq_max_radps : m.dq_max_radps;
    b.torque_max_Nm = b.torque_max_Nm < m.torque_max_Nm ? b.torque_max_Nm : m.torque_max_Nm;
  }
}

}  // namespace minorctl
