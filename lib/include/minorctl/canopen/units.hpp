#pragma once
// Unit conversion between the controller's SI values and the drive's integer objects.
//   torque:   permille = torque_Nm * 1e6 / rated_torque_mNm           (0x6071 / 0x6077 against 0x6076)
//   position: inc      = angle_rad * increments / (2 pi * revolutions) (0x6064 against 0x608F:01 / :02)
//   velocity: inc/s    = (rad/s)   * increments / (2 pi * revolutions) (0x606C)
// The gear ratio is 1 (the encoder sits on the joint side as far as 0x608F tells); increment 0 is
// joint angle 0 and positive increments are positive joint angles.
//
// Rounding: to nearest, ties away from zero (2.5 -> 3, -2.5 -> -3), computed exactly for the
// scalar given. Saturation: a value whose rounded result does not fit the integer type is clamped
// to the type's limit and reported with saturated = true (infinities saturate; NaN is kNotFinite).
// Templated on the scalar so that a Cortex-M4F build runs in float. A float carries 24 significant
// bits: beyond about 2^22 increments (4 revolutions at 2^20 per revolution) a float angle no longer
// resolves single increments; that is the scalar's precision, not the conversion's.
#include <concepts>
#include <cstdint>
#include <limits>
#include <numbers>

#include "minorctl/canopen/status.hpp"

namespace minorctl::canopen {

inline constexpr std::uint32_t kDefaultEncoderIncrements =
    1u << 20;  // per motor revolution, a common default
inline constexpr std::uint32_t kDefaultMotorRevolutions = 1;

// The scaling of one drive, read by SDO at start-up (0x6076, 0x608F:01, 0x608F:02). Never defaulted
// for a real drive: zero-initialised so that an unread scaling is rejected.
struct DriveScaling {
  std::uint32_t rated_torque_mNm = 0;
  std::uint32_t encoder_increments = 0;
  std::uint32_t motor_revolutions = 0;

  constexpr bool operator==(const DriveScaling&) const = default;
};

constexpr Status validate(const DriveScaling& s) {
  if (s.rated_torque_mNm == 0 || s.encoder_increments == 0 || s.motor_revolutions == 0)
    return Status::kInvalidScaling;
  return Status::kOk;
}

template <std::signed_integral I>
struct Saturating {
  I value = 0;
  bool saturated = false;  // the exact rounded value did not fit I; value is the nearest limit

  constexpr bool operator==(const Saturating&) const = default;
};

template <typename T>
constexpr bool is_nan(T x) {
  return x != x;  // NOLINT: portable constexpr NaN test without <cmath>
}

// Rounds x to nearest, ties away from zero, clamping to I's range (saturated reports the clamp).
// x must not be NaN.
template <std::signed_integral I, std::floating_point T>
constexpr Saturating<I> round_saturate(T x) {
  static_assert(sizeof(I) <= 4, "round_saturate computes through int64");
  constexpr T lo =
      static_cast<T>(std::numeric_limits<I>::min());  // -2^(b-1): exact in float and double
  constexpr T hi = -lo;                               // 2^(b-1), one above the maximum
  if (x >= hi) return Saturating<I>{std::numeric_limits<I>::max(), true};
  if (x < lo) {
    // Values in (lo - 0.5, lo) round to lo; in float no such value exists for 32-bit I.
    if (x > lo - static_cast<T>(0.5)) return Saturating<I>{std::numeric_limits<I>::min(), false};
    return Saturating<I>{std::numeric_limits<I>::min(), true};
  }
  std::int64_t t = static_cast<I>(x);    // truncation toward zero: fits I since lo <= x < hi
  const T frac = x - static_cast<T>(t);  // exact: the fractional part of x
  if (frac >= static_cast<T>(0.5)) ++t;
  if (frac <= static_cast<T>(-0.5)) --t;
  if (t > static_cast<std::int64_t>(std::numeric_limits<I>::max()))
    return Saturating<I>{std::numeric_limits<I>::max(), true};
  if (t < static_cast<std::int64_t>(std::numeric_limits<I>::min()))
    return Saturating<I>{std::numeric_limits<I>::min(), true};
  return Saturating<I>{static_cast<I>(t), false};
}

namespace units_detail {
template <std::floating_point T>
constexpr T increments_per_rad(const DriveScaling& s) {
  return static_cast<T>(s.encoder_increments) /
         (static_cast<T>(2) * std::numbers::pi_v<T> * static_cast<T>(s.motor_revolutions));
}
template <std::floating_point T>
constexpr T rad_per_increment(const DriveScaling& s) {
  return (static_cast<T>(2) * std::numbers::pi_v<T> * static_cast<T>(s.motor_revolutions)) /
         static_cast<T>(s.encoder_increments);
}
}  // namespace units_detail

// Torque command: N m -> per-mille of the rated torque (0x6071).
template <std::floating_point T>
constexpr Status torque_Nm_to_permille(T torque_Nm, const DriveScaling& s,
                                       Saturating<std::int16_t>& out) {
  if (s.rated_torque_mNm == 0) return Status::kInvalidScaling;
  if (is_nan(torque_Nm)) return Status::kNotFinite;
  out = round_saturate<std::int16_t>(torque_Nm * static_cast<T>(1'000'000) /
                                     static_cast<T>(s.rated_torque_mNm));
  return Status::kOk;
}

// Torque actual: per-mille of the rated torque (0x6077) -> N m. Exact up to the scalar's rounding.
template <std::floating_point T>
constexpr Status permille_to_torque_Nm(std::int16_t permille, const DriveScaling& s, T& torque_Nm) {
  if (s.rated_torque_mNm == 0) return Status::kInvalidScaling;
  torque_Nm =
      static_cast<T>(permille) * static_cast<T>(s.rated_torque_mNm) / static_cast<T>(1'000'000);
  return Status::kOk;
}

template <std::floating_point T>
constexpr Status rad_to_increments(T angle_rad, const DriveScaling& s,
                                   Saturating<std::int32_t>& out) {
  if (s.encoder_increments == 0 || s.motor_revolutions == 0) return Status::kInvalidScaling;
  if (is_nan(angle_rad)) return Status::kNotFinite;
  out = round_saturate<std::int32_t>(angle_rad * units_detail::increments_per_rad<T>(s));
  return Status::kOk;
}

template <std::floating_point T>
constexpr Status increments_to_rad(std::int32_t inc, const DriveScaling& s, T& angle_rad) {
  if (s.encoder_increments == 0 || s.motor_revolutions == 0) return Status::kInvalidScaling;
  angle_rad = static_cast<T>(inc) * units_detail::rad_per_increment<T>(s);
  return Status::kOk;
}

template <std::floating_point T>
constexpr Status rad_per_s_to_increments_per_s(T velocity_rad_per_s, const DriveScaling& s,
                                               Saturating<std::int32_t>& out) {
  return rad_to_increments(velocity_rad_per_s, s, out);  // same factor, per second
}

template <std::floating_point T>
constexpr Status increments_per_s_to_rad_per_s(std::int32_t inc_per_s, const DriveScaling& s,
                                               T& velocity_rad_per_s) {
  return increments_to_rad(inc_per_s, s, velocity_rad_per_s);
}

}  // namespace minorctl::canopen
