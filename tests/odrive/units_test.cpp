// odrive/units.hpp: closed forms written out in the test, round trips, and every refusal.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "minorctl/odrive/units.hpp"

namespace {

using namespace minorctl::odrive;

constexpr double kPi = 3.14159265358979323846;

TEST(OdriveUnits, OneMotorTurnThroughNineToOneIsANinthOfAJointTurn) {
  const Gearing<double> g{9.0, 1};
  double rad = 0;
  ASSERT_EQ(motor_turns_to_joint_rad(1.0, g, rad), Status::kOk);
  EXPECT_NEAR(rad, 2 * kPi / 9, 1e-15);
  ASSERT_EQ(motor_turns_to_joint_rad(9.0, g, rad), Status::kOk);
  EXPECT_NEAR(rad, 2 * kPi, 1e-14);
  double radps = 0;
  ASSERT_EQ(motor_turnps_to_joint_radps(4.5, g, radps),
            Status::kOk);  // half a joint turn per second
  EXPECT_NEAR(radps, kPi, 1e-14);
}

TEST(OdriveUnits, TorqueIsMultipliedByTheRatio) {
  const Gearing<double> g{9.0, 1};
  double joint = 0;
  ASSERT_EQ(motor_Nm_to_joint_Nm(0.5, g, joint), Status::kOk);
  EXPECT_DOUBLE_EQ(joint, 4.5);
  double motor = 0;
  ASSERT_EQ(joint_Nm_to_motor_Nm(18.0, g, motor), Status::kOk);
  EXPECT_DOUBLE_EQ(motor, 2.0);
}

TEST(OdriveUnits, ANegativeSignReversesEveryQuantity) {
  const Gearing<double> g{6.0, -1};
  double v = 0;
  ASSERT_EQ(motor_turns_to_joint_rad(3.0, g, v), Status::kOk);
  EXPECT_NEAR(v, -kPi, 1e-15);
  ASSERT_EQ(joint_rad_to_motor_turns(kPi, g, v), Status::kOk);
  EXPECT_NEAR(v, -3.0, 1e-14);
  ASSERT_EQ(motor_turnps_to_joint_radps(-3.0, g, v), Status::kOk);
  EXPECT_NEAR(v, kPi, 1e-15);
  ASSERT_EQ(motor_Nm_to_joint_Nm(1.0, g, v), Status::kOk);
  EXPECT_DOUBLE_EQ(v, -6.0);
  ASSERT_EQ(joint_Nm_to_motor_Nm(-12.0, g, v), Status::kOk);
  EXPECT_DOUBLE_EQ(v, 2.0);
}

TEST(OdriveUnits, ConversionsRoundTrip) {
  for (const Gearing<double> g : {Gearing<double>{1.0, 1}, Gearing<double>{9.0, -1},
                                  Gearing<double>{101.5, 1}, Gearing<double>{0.25, -1}}) {
    for (const double x : {-1000.0, -1.25, 0.0, 1e-9, 3.0, 12345.678}) {
      double y = 0, back = 0;
      ASSERT_EQ(motor_turns_to_joint_rad(x, g, y), Status::kOk);
      ASSERT_EQ(joint_rad_to_motor_turns(y, g, back), Status::kOk);
      EXPECT_NEAR(back, x, 1e-12 * (1 + std::abs(x)));
      ASSERT_EQ(joint_radps_to_motor_turnps(x, g, y), Status::kOk);
      ASSERT_EQ(motor_turnps_to_joint_radps(y, g, back), Status::kOk);
      EXPECT_NEAR(back, x, 1e-12 * (1 + std::abs(x)));
      ASSERT_EQ(joint_Nm_to_motor_Nm(x, g, y), Status::kOk);
      ASSERT_EQ(motor_Nm_to_joint_Nm(y, g, back), Status::kOk);
      EXPECT_NEAR(back, x, 1e-12 * (1 + std::abs(x)));
    }
  }
}

TEST(OdriveUnits, WorksInFloat) {
  const Gearing<float> g{9.0f, 1};
  float rad = 0;
  ASSERT_EQ(motor_turns_to_joint_rad(9.0f, g, rad), Status::kOk);
  EXPECT_NEAR(rad, 2 * std::numbers::pi_v<float>, 1e-6f);
}

TEST(OdriveUnits, RefusesAZeroOrNonFiniteRatioOrABadSignAndWritesNothing) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const Gearing<double> g :
       {Gearing<double>{0.0, 1}, Gearing<double>{-0.0, 1}, Gearing<double>{nan, 1},
        Gearing<double>{inf, 1}, Gearing<double>{-inf, -1}, Gearing<double>{9.0, 0},
        Gearing<double>{9.0, 2}}) {
    EXPECT_EQ(validate(g), Status::kInvalidGearing);
    double out = 42;
    EXPECT_EQ(motor_turns_to_joint_rad(1.0, g, out), Status::kInvalidGearing);
    EXPECT_EQ(joint_rad_to_motor_turns(1.0, g, out), Status::kInvalidGearing);
    EXPECT_EQ(motor_turnps_to_joint_radps(1.0, g, out), Status::kInvalidGearing);
    EXPECT_EQ(joint_radps_to_motor_turnps(1.0, g, out), Status::kInvalidGearing);
    EXPECT_EQ(motor_Nm_to_joint_Nm(1.0, g, out), Status::kInvalidGearing);
    EXPECT_EQ(joint_Nm_to_motor_Nm(1.0, g, out), Status::kInvalidGearing);
    EXPECT_EQ(out, 42);
  }
  EXPECT_EQ(validate(Gearing<double>{-9.0, 1}),
            Status::kOk);  // a negative ratio is a valid (if odd) gearing
}

TEST(OdriveUnits, RefusesANonFiniteValueOrResultAndWritesNothing) {
  const Gearing<double> g{9.0, 1};
  double out = 42;
  EXPECT_EQ(motor_turns_to_joint_rad(std::numeric_limits<double>::quiet_NaN(), g, out),
            Status::kNotFinite);
  EXPECT_EQ(joint_Nm_to_motor_Nm(std::numeric_limits<double>::infinity(), g, out),
            Status::kNotFinite);
  EXPECT_EQ(motor_Nm_to_joint_Nm(std::numeric_limits<double>::max(), g, out),
            Status::kNotFinite);  // overflows
  EXPECT_EQ(out, 42);
}

}  // namespace
