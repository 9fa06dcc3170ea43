// Unit conversion in float and double: exact values worked out by hand, rounding ties away from
// zero, saturation reported at both limits, round trips within half an increment.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "minorctl/canopen/units.hpp"

namespace minorctl::canopen {
namespace {

template <typename T>
class Units : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(Units, Scalars);

constexpr DriveScaling kScaling{1500, 1u << 20,
                                1};  // 1.5 N m rated, 2^20 increments per revolution

TYPED_TEST(Units, RoundSaturateTiesAwayFromZero) {
  using T = TypeParam;
  const struct {
    T x;
    std::int16_t v;
  } cases[] = {{T(0), 0},           {T(0.49), 0},          {T(0.5), 1},       {T(-0.5), -1},
               {T(1.5), 2},         {T(2.5), 3},           {T(-2.5), -3},     {T(-1.49), -1},
               {T(32766.5), 32767}, {T(-32767.5), -32768}, {T(32767), 32767}, {T(-32768), -32768},
               {T(-0.0), 0}};
  for (const auto& c : cases) {
    const Saturating<std::int16_t> r = round_saturate<std::int16_t>(c.x);
    EXPECT_EQ(r.value, c.v) << c.x;
    EXPECT_FALSE(r.saturated) << c.x;
  }
}

TYPED_TEST(Units, RoundSaturateReportsClamping) {
  using T = TypeParam;
  const T inf = std::numeric_limits<T>::infinity();
  for (T x : {T(32767.5), T(32768), T(1e9), inf}) {
    const auto r = round_saturate<std::int16_t>(x);
    EXPECT_EQ(r.value, 32767) << x;
    EXPECT_TRUE(r.saturated) << x;
  }
  for (T x : {T(-32768.5), T(-32769), T(-1e9), -inf}) {
    const auto r = round_saturate<std::int16_t>(x);
    EXPECT_EQ(r.value, -32768) << x;
    EXPECT_TRUE(r.saturated) << x;
  }
  EXPECT_TRUE(round_saturate<std::int32_t>(T(4e9)).saturated);
  EXPECT_EQ(round_saturate<std::int32_t>(T(4e9)).value, std::numeric_limits<std::int32_t>::max());
  EXPECT_TRUE(round_saturate<std::int32_t>(T(-4e9)).saturated);
  EXPECT_EQ(round_saturate<std::int32_t>(T(-4e9)).value, std::numeric_limits<std::int32_t>::min());
  EXPECT_FALSE(round_saturate<std::int32_t>(T(-2147483648.0)).saturated);
  EXPECT_EQ(round_saturate<std::int32_t>(T(-2147483648.0)).value,
            std::numeric_limits<std::int32_t>::min());
}

TEST(UnitsDouble, RoundSaturateInt32Edges) {
  EXPECT_EQ(round_saturate<std::int32_t>(2147483646.5).value, 2147483647);
  EXPECT_FALSE(round_saturate<std::int32_t>(2147483646.5).saturated);
  EXPECT_TRUE(round_saturate<std::int32_t>(2147483647.5).saturated);
  EXPECT_FALSE(round_saturate<std::int32_t>(-2147483648.25).saturated);  // rounds to the minimum
  EXPECT_TRUE(round_saturate<std::int32_t>(-2147483648.5).saturated);
}

TYPED_TEST(Units, TorqueToPermille) {
  using T = TypeParam;
  Saturating<std::int16_t> p{};
  // 0.75 N m of 1.5 N m rated = 500 per-mille.
  ASSERT_EQ(torque_Nm_to_permille(T(0.75), kScaling, p), Status::kOk);
  EXPECT_EQ(p, (Saturating<std::int16_t>{500, false}));
  ASSERT_EQ(torque_Nm_to_permille(T(-1.5), kScaling, p), Status::kOk);
  EXPECT_EQ(p, (Saturating<std::int16_t>{-1000, false}));
  // Exact ties (1000 N m rated: per-mille = N m): 0.5 -> 1, -0.5 -> -1, 2.5 -> 3 (away from zero).
  const DriveScaling big{1'000'000, 1, 1};
  ASSERT_EQ(torque_Nm_to_permille(T(0.5), big, p), Status::kOk);
  EXPECT_EQ(p.value, 1);
  ASSERT_EQ(torque_Nm_to_permille(T(-0.5), big, p), Status::kOk);
  EXPECT_EQ(p.value, -1);
  ASSERT_EQ(torque_Nm_to_permille(T(2.5), big, p), Status::kOk);
  EXPECT_EQ(p.value, 3);
  ASSERT_EQ(torque_Nm_to_permille(T(0.499), big, p), Status::kOk);
  EXPECT_EQ(p.value, 0);
  // 32767 per-mille = 49.1505 N m is the largest command; 50 N m saturates, and says so.
  ASSERT_EQ(torque_Nm_to_permille(T(49.1505), kScaling, p), Status::kOk);
  EXPECT_EQ(p, (Saturating<std::int16_t>{32767, false}));
  ASSERT_EQ(torque_Nm_to_permille(T(50), kScaling, p), Status::kOk);
  EXPECT_EQ(p, (Saturating<std::int16_t>{32767, true}));
  ASSERT_EQ(torque_Nm_to_permille(T(-50), kScaling, p), Status::kOk);
  EXPECT_EQ(p, (Saturating<std::int16_t>{-32768, true}));
}

TYPED_TEST(Units, PermilleToTorque) {
  using T = TypeParam;
  T tau = 0;
  ASSERT_EQ(permille_to_torque_Nm(std::int16_t{500}, kScaling, tau), Status::kOk);
  EXPECT_NEAR(tau, T(0.75), T(1e-6));
  ASSERT_EQ(permille_to_torque_Nm(std::int16_t{-32768}, kScaling, tau), Status::kOk);
  EXPECT_NEAR(tau, T(-49.152), T(1e-4));
}

TYPED_TEST(Units, TorqueRoundTripOverTheWholeRange) {
  using T = TypeParam;
  const DriveScaling s{2750, 1, 1};
  for (int v = -32768; v <= 32767; v += 7) {
    T tau = 0;
    ASSERT_EQ(permille_to_torque_Nm(static_cast<std::int16_t>(v), s, tau), Status::kOk);
    Saturating<std::int16_t> p{};
    ASSERT_EQ(torque_Nm_to_permille(tau, s, p), Status::kOk);
    EXPECT_EQ(p.value, v);
    EXPECT_FALSE(p.saturated);
  }
}

TYPED_TEST(Units, PositionAndVelocity) {
  using T = TypeParam;
  Saturating<std::int32_t> inc{};
  // pi/2 rad = a quarter revolution = 2^18 increments.
  ASSERT_EQ(rad_to_increments(std::numbers::pi_v<T> / 2, kScaling, inc), Status::kOk);
  EXPECT_EQ(inc, (Saturating<std::int32_t>{262144, false}));
  ASSERT_EQ(rad_to_increments(-std::numbers::pi_v<T>, kScaling, inc), Status::kOk);
  EXPECT_EQ(inc, (Saturating<std::int32_t>{-524288, false}));
  ASSERT_EQ(rad_per_s_to_increments_per_s(T(2) * std::numbers::pi_v<T>, kScaling, inc),
            Status::kOk);
  EXPECT_EQ(inc.value, 1048576);
  // 2^31 increments = 2048 revolutions: beyond it saturates.
  ASSERT_EQ(rad_to_increments(T(2) * std::numbers::pi_v<T> * T(2100), kScaling, inc), Status::kOk);
  EXPECT_EQ(inc, (Saturating<std::int32_t>{std::numeric_limits<std::int32_t>::max(), true}));
  ASSERT_EQ(rad_per_s_to_increments_per_s(-T(2) * std::numbers::pi_v<T> * T(2100), kScaling, inc),
            Status::kOk);
  EXPECT_EQ(inc, (Saturating<std::int32_t>{std::numeric_limits<std::int32_t>::min(), true}));

  T q = 0;
  ASSERT_EQ(increments_to_rad(262144, kScaling, q), Status::kOk);
  EXPECT_NEAR(q, std::numbers::pi_v<T> / 2, T(1e-6));
  ASSERT_EQ(increments_per_s_to_rad_per_s(-1048576, kScaling, q), Status::kOk);
  EXPECT_NEAR(q, -T(2) * std::numbers::pi_v<T>, T(1e-5));
  // 2 motor revolutions per 4096 increments: one increment = pi/1024 rad.
  const DriveScaling coarse{1, 4096, 2};
  ASSERT_EQ(increments_to_rad(1, coarse, q), Status::kOk);
  EXPECT_NEAR(q, std::numbers::pi_v<T> / 1024, T(1e-7));
}

TYPED_TEST(Units, PositionRoundTripWithinOneIncrement) {
  using T = TypeParam;
  // Double: exact over +-16 revolutions. Float: within 1 increment plus its 24-bit precision.
  for (std::int32_t v = -(1 << 24); v <= (1 << 24); v += 65521) {
    T q = 0;
    ASSERT_EQ(increments_to_rad(v, kScaling, q), Status::kOk);
    Saturating<std::int32_t> back{};
    ASSERT_EQ(rad_to_increments(q, kScaling, back), Status::kOk);
    const double tolerance = std::is_same_v<T, float> ? 1.0 + std::abs(v) * 4e-7 : 0.0;
    EXPECT_LE(std::abs(static_cast<double>(back.value) - v), tolerance) << v;
    EXPECT_FALSE(back.saturated);
  }
}

TYPED_TEST(Units, InvalidScalingAndNaNAreTypedErrorsAndLeaveTheOutput) {
  using T = TypeParam;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  Saturating<std::int16_t> p{123, true};
  Saturating<std::int32_t> i{456, true};
  T x = T(7);
  EXPECT_EQ(torque_Nm_to_permille(T(1), DriveScaling{0, 1, 1}, p), Status::kInvalidScaling);
  EXPECT_EQ(torque_Nm_to_permille(nan, kScaling, p), Status::kNotFinite);
  EXPECT_EQ(permille_to_torque_Nm(std::int16_t{1}, DriveScaling{0, 1, 1}, x),
            Status::kInvalidScaling);
  EXPECT_EQ(rad_to_increments(T(1), DriveScaling{1, 0, 1}, i), Status::kInvalidScaling);
  EXPECT_EQ(rad_to_increments(T(1), DriveScaling{1, 1, 0}, i), Status::kInvalidScaling);
  EXPECT_EQ(rad_to_increments(nan, kScaling, i), Status::kNotFinite);
  EXPECT_EQ(rad_per_s_to_increments_per_s(nan, kScaling, i), Status::kNotFinite);
  EXPECT_EQ(increments_to_rad(1, DriveScaling{1, 0, 1}, x), Status::kInvalidScaling);
  EXPECT_EQ(increments_per_s_to_rad_per_s(1, DriveScaling{1, 1, 0}, x), Status::kInvalidScaling);
  EXPECT_EQ(p, (Saturating<std::int16_t>{123, true}));
  EXPECT_EQ(i, (Saturating<std::int32_t>{456, true}));
  EXPECT_EQ(x, T(7));
  EXPECT_EQ(validate(DriveScaling{}), Status::kInvalidScaling);
  EXPECT_EQ(validate(kScaling), Status::kOk);
}

// The conversions are constexpr: usable in compile-time checks on the target.
static_assert(round_saturate<std::int16_t>(2.5).value == 3);
static_assert(round_saturate<std::int16_t>(-2.5f).value == -3);
static_assert(round_saturate<std::int16_t>(1e6).saturated);

}  // namespace
}  // namespace minorctl::canopen
