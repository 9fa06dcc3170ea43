#pragma once
// Joint units from an ODrive's motor-side values, through the joint's gear ratio and sign:
//   joint angle    [rad]   = sign * 2 pi * motor turns         / gear_ratio
//   joint velocity [rad/s] = sign * 2 pi * motor turns per s   / gear_ratio
//   joint torque   [N m]   = sign * motor torque [N m]         * gear_ratio
// and the inverses (motor torque = sign * joint torque / gear_ratio). gear_ratio is motor turns
// per joint turn (a 9:1 reducer: 9); sign is -1 where the motor turns the joint the other way.
// The ODrive's own turn and turn/s are motor side (its encoder sits on the motor). Lossless
// gearing is assumed: friction and efficiency belong to the plant model, not to this conversion.
// Used by the host side (odrive_bus.hpp) and by the simulated axis's plant, so it exists once.
#include <cstdint>
#include <numbers>

#include "minorctl/odrive/status.hpp"

namespace minorctl::odrive {

template <typename Scalar>
struct Gearing {
  Scalar ratio = 1;      // motor turns per joint turn; neither zero nor non-finite
  std::int8_t sign = 1;  // +1 or -1
  constexpr bool operator==(const Gearing&) const = default;
};

namespace detail {
template <typename Scalar>
constexpr bool finite(Scalar x) {
  return (x - x) == (x - x);  // false for NaN and the infinities; constexpr without <cmath>
}
}  // namespace detail

template <typename Scalar>
constexpr Status validate(const Gearing<Scalar>& g) {
  if (!detail::finite(g.ratio) || g.ratio == Scalar(0)) return Status::kInvalidGearing;
  if (g.sign != 1 && g.sign != -1) return Status::kInvalidGearing;
  return Status::kOk;
}

namespace detail {
// sign * x * factor, refused for a bad gearing or a non-finite input or result.
template <typename Scalar>
constexpr Status scale(Scalar x, const Gearing<Scalar>& g, Scalar factor, Scalar& out) {
  if (const Status s = validate(g); s != Status::kOk) return s;
  if (!finite(x)) return Status::kNotFinite;
  const Scalar y = static_cast<Scalar>(g.sign) * x * factor;
  if (!finite(y)) return Status::kNotFinite;  // overflow of a huge input through a small ratio
  out = y;
  return Status::kOk;
}
template <typename Scalar>
inline constexpr Scalar kTwoPi = static_cast<Scalar>(2 * std::numbers::pi_v<long double>);
}  // namespace detail

template <typename Scalar>
constexpr Status motor_turns_to_joint_rad(Scalar turns, const Gearing<Scalar>& g, Scalar& rad) {
  if (validate(g) != Status::kOk) return Status::kInvalidGearing;
  return detail::scale(turns, g, detail::kTwoPi<Scalar> / g.ratio, rad);
}
template <typename Scalar>
constexpr Status joint_rad_to_motor_turns(Scalar rad, const Gearing<Scalar>& g, Scalar& turns) {
  if (validate(g) != Status::kOk) return Status::kInvalidGearing;
  return detail::scale(rad, g, g.ratio / detail::kTwoPi<Scalar>, turns);
}
// Velocities convert as the angles do (the same factor per second).
template <typename Scalar>
constexpr Status motor_turnps_to_joint_radps(Scalar turnps, const Gearing<Scalar>& g,
                                             Scalar& radps) {
  return motor_turns_to_joint_rad(turnps, g, radps);
}
template <typename Scalar>
constexpr Status joint_radps_to_motor_turnps(Scalar radps, const Gearing<Scalar>& g,
                                             Scalar& turnps) {
  return joint_rad_to_motor_turns(radps, g, turnps);
}
template <typename Scalar>
constexpr Status motor_Nm_to_joint_Nm(Scalar motor_Nm, const Gearing<Scalar>& g, Scalar& joint_Nm) {
  if (validate(g) != Status::kOk) return Status::kInvalidGearing;
  return detail::scale(motor_Nm, g, g.ratio, joint_Nm);
}
template <typename Scalar>
constexpr Status joint_Nm_to_motor_Nm(Scalar joint_Nm, const Gearing<Scalar>& g, Scalar& motor_Nm) {
  if (validate(g) != Status::kOk) return Status::kInvalidGearing;
  return detail::scale(joint_Nm, g, Scalar(1) / g.ratio, motor_Nm);
}

}  // namespace minorctl::odrive
