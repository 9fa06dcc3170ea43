// The Supervisor (minorctl/supervision/supervisor.hpp): each bound is crossed on its own, just
// above its value, and not crossed just below it; the first breach is latched with the joint and
// the values; the law's near-singular and saturated runs are counted per consecutive cycle.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "minorctl/supervision/supervisor.hpp"

namespace {

using namespace minorctl;
constexpr int kN = 3;
constexpr double kDt = 0.002;  // s between two checks
using V = Vec<double, kN>;

SupervisionLimits<double, kN> limits() {
  SupervisionLimits<double, kN> l;
  for (auto& j : l.joints) {
    j.q_min_rad = -2.0;
    j.q_max_rad = 2.0;
    j.dq_max_radps = 5.0;
    j.torque_max_Nm = 100.0;
  }
  l.task_error_max_m = 0.01;
  l.orientation_error_max_rad = 0.05;
  l.position_rate_max_radps = 25.0;  // 0.05 rad per 2 ms
  l.near_singular_max_cycles = 3;
  l.saturated_max_cycles = 2;
  return l;
}

StepOutput<double, kN> law_output(V tau = V::Zero(), StepStatus status = StepStatus::kOk) {
  StepOutput<double, kN> o;
  o.torque_Nm = tau;
  o.status = status;
  return o;
}

TEST(Supervisor, QuietRunStaysWithinEveryBound) {
  Supervisor<double, kN> s(limits());
  for (int k = 0; k < 100; ++k) {
    const V q = V::Constant(0.01 * k);  // 0.01 rad per cycle, below the 0.05 rad step bound
    EXPECT_TRUE(s.check(q, V::Constant(4.9), 0.0099, law_output(V::Constant(99.0)), kDt));
  }
  EXPECT_FALSE(s.breached());
  EXPECT_EQ(s.breach().what, Breach::kNone);
  EXPECT_EQ(s.cycles(), 100);
  EXPECT_DOUBLE_EQ(s.peak_task_error_m(), 0.0099);
}

TEST(Supervisor, TaskErrorAboveItsBoundIsABreach) {
  Supervisor<double, kN> s(limits());
  EXPECT_TRUE(
      s.check(V::Zero(), V::Zero(), 0.0100, law_output(), kDt));  // at the bound: still inside
  EXPECT_FALSE(s.check(V::Zero(), V::Zero(), 0.0101, law_output(), kDt));
  EXPECT_EQ(s.breach().what, Breach::kTaskError);
  EXPECT_EQ(s.breach().joint, -1);
  EXPECT_DOUBLE_EQ(s.breach().value, 0.0101);
  EXPECT_DOUBLE_EQ(s.breach().bound, 0.01);
  EXPECT_EQ(s.breach().cycle, 1);
}

// Each per-joint bound, on joint 1 (the middle one), so that the reported joint is not a default.
struct JointCase {
  const char* name;
  V q, dq, tau;
  Breach expected;
  double value, bound;
};

TEST(Supervisor, EachJointBoundNamesTheJoint) {
  const V z = V::Zero();
  const JointCase cases[] = {
      {"below q_min", V(0, -2.01, 0), z, z, Breach::kPositionLimit, -2.01, -2.0},
      {"above q_max", V(0, 2.01, 0), z, z, Breach::kPositionLimit, 2.01, 2.0},
      {"too fast", z, V(0, -5.01, 0), z, Breach::kVelocityLimit, -5.01, 5.0},
      {"torque", z, z, V(0, 100.5, 0), Breach::kTorqueLimit, 100.5, 100.0},
  };
  for (const auto& c : cases) {
    Supervisor<double, kN> s(limits());
    EXPECT_FALSE(s.check(c.q, c.dq, 0.0, law_output(c.tau), kDt)) << c.name;
    EXPECT_EQ(s.breach().what, c.expected) << c.name;
    EXPECT_EQ(s.breach().joint, 1) << c.name;
    EXPECT_DOUBLE_EQ(s.breach().value, c.value) << c.name;
    EXPECT_DOUBLE_EQ(s.breach().bound, c.bound) << c.name;
  }
}

TEST(Supervisor, APositionJumpBetweenTwoCyclesIsABreachButTheFirstSampleIsNot) {
  Supervisor<double, kN> s(limits());
  EXPECT_TRUE(
      s.check(V(1.9, 0, 0), V::Zero(), 0, law_output(), kDt));  // far from 0: no previous sample
  EXPECT_TRUE(s.check(V(1.9, 0, 0.049), V::Zero(), 0, law_output(), kDt));
  // A late cycle (3 periods passed): 0.12 rad is 20 rad/s, within the bound.
  EXPECT_TRUE(s.check(V(1.9, 0, 0.049 - 0.12), V::Zero(), 0, law_output(), 3 * kDt));
  EXPECT_FALSE(
      s.check(V(1.9, 0, 0.049 - 0.12 + 0.06), V::Zero(), 0, law_output(), kDt));  // 30 rad/s
  EXPECT_EQ(s.breach().what, Breach::kPositionJump);
  EXPECT_EQ(s.breach().joint, 2);
  EXPECT_NEAR(s.breach().value, 30.0, 1e-9);
  EXPECT_DOUBLE_EQ(s.breach().bound, 25.0);
}

TEST(Supervisor, NearSingularAndSaturatedAreBreachesOnlyWhenTheyLastTooLong) {
  Supervisor<double, kN> s(limits());
  // Near-singular for 3 cycles (the bound), a normal cycle, 3 more: no breach, 6 counted.
  for (int run = 0; run < 2; ++run) {
    for (int k = 0; k < 3; ++k)
      EXPECT_TRUE(
          s.check(V::Zero(), V::Zero(), 0, law_output(V::Zero(), StepStatus::kNearSingular), kDt));
    EXPECT_TRUE(s.check(V::Zero(), V::Zero(), 0, law_output(), kDt));
  }
  EXPECT_EQ(s.near_singular_cycles(), 6);
  for (int k = 0; k < 2; ++k)
    EXPECT_TRUE(
        s.check(V::Zero(), V::Zero(), 0, law_output(V::Zero(), StepStatus::kTorqueSaturated), kDt));
  EXPECT_FALSE(
      s.check(V::Zero(), V::Zero(), 0, law_output(V::Zero(), StepStatus::kTorqueSaturated), kDt));
  EXPECT_EQ(s.breach().what, Breach::kTorqueSaturated);
  EXPECT_EQ(s.saturated_cycles(), 3);

  Supervisor<double, kN> t(limits());
  for (int k = 0; k < 3; ++k)
    EXPECT_TRUE(
        t.check(V::Zero(), V::Zero(), 0, law_output(V::Zero(), StepStatus::kNearSingular), kDt));
  EXPECT_FALSE(
      t.check(V::Zero(), V::Zero(), 0, law_output(V::Zero(), StepStatus::kNearSingular), kDt));
  EXPECT_EQ(t.breach().what, Breach::kNearSingular);
  EXPECT_EQ(t.breach().cycle, 3);
}

TEST(Supervisor, ALawFaultAndANonFiniteMeasurementAreBreaches) {
  Supervisor<double, kN> s(limits());
  EXPECT_FALSE(
      s.check(V::Zero(), V::Zero(), 0, law_output(V::Zero(), StepStatus::kNumericalFailure), kDt));
  EXPECT_EQ(s.breach().what, Breach::kLawFault);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Supervisor<double, kN> t(limits());
  EXPECT_FALSE(t.check(V(0, nan, 0), V::Zero(), 0, law_output(), kDt));
  EXPECT_EQ(t.breach().what, Breach::kNonFinite);
  Supervisor<double, kN> u(limits());
  EXPECT_FALSE(u.check(V::Zero(), V::Zero(), nan, law_output(), kDt));
  EXPECT_EQ(u.breach().what, Breach::kNonFinite);
  Supervisor<double, kN> w(limits());
  EXPECT_FALSE(
      w.check(V::Zero(), V::Zero(), 0, law_output(), 0.0));  // no time passed: no rate to judge
  EXPECT_EQ(w.breach().what, Breach::kNonFinite);
}

TEST(Supervisor, TheFirstBreachIsKeptAndResetStartsAnew) {
  Supervisor<double, kN> s(limits());
  EXPECT_FALSE(s.check(V::Zero(), V::Zero(), 0.5, law_output(), kDt));
  EXPECT_FALSE(s.check(V(3, 0, 0), V::Zero(), 0.0, law_output(V::Constant(1e3)), kDt));
  EXPECT_EQ(s.breach().what, Breach::kTaskError);  // not the later position or torque breach
  EXPECT_EQ(s.breach().cycle, 0);
  s.reset();
  EXPECT_FALSE(s.breached());
  EXPECT_EQ(s.cycles(), 0);
  // No previous sample after the reset: a large change from the last position is not a jump.
  EXPECT_TRUE(s.check(V(-1.9, 0, 0), V::Zero(), 0, law_output(), kDt));
}

TEST(Supervisor, DefaultLimitsWatchNothingButFaultsAndNonFiniteValues) {
  Supervisor<double, kN> s;
  EXPECT_TRUE(s.check(V::Constant(1e6), V::Constant(1e6), 1e6,
                      law_output(V::Constant(1e9), StepStatus::kNearSingular), kDt));
  EXPECT_TRUE(s.check(V::Constant(-1e6), V::Constant(1e6), 1e6,
                      law_output(V::Constant(1e9), StepStatus::kTorqueSaturated), kDt));
  EXPECT_FALSE(
      s.check(V::Zero(), V::Zero(), 0, law_output(V::Zero(), StepStatus::kInvalidInput), kDt));
}

TEST(Supervisor, OrientationErrorIsWatchedOnAPoseTaskOnly) {
  Supervisor<double, kN> s(limits());
  EXPECT_TRUE(
      s.check(V::Zero(), V::Zero(), 0.0, 0.0500, law_output(), kDt));  // at the bound: still inside
  EXPECT_TRUE(s.watched_orientation());
  EXPECT_FALSE(s.check(V::Zero(), V::Zero(), 0.0, 0.0501, law_output(), kDt));
  EXPECT_EQ(s.breach().what, Breach::kOrientationError);
  EXPECT_DOUBLE_EQ(s.breach().value, 0.0501);
  EXPECT_DOUBLE_EQ(s.breach().bound, 0.05);
  EXPECT_EQ(s.breach().joint, -1);
  EXPECT_DOUBLE_EQ(s.peak_orientation_error_rad(), 0.0501);
  // A position task passes no orientation error: the bound is not watched and none is reported.
  Supervisor<double, kN> p(limits());
  EXPECT_TRUE(p.check(V::Zero(), V::Zero(), 0.0, law_output(), kDt));
  EXPECT_FALSE(p.watched_orientation());
  Supervisor<double, kN> q(limits());
  EXPECT_FALSE(q.check(V::Zero(), V::Zero(), 0.0, std::numeric_limits<double>::quiet_NaN(),
                       law_output(), kDt));
  EXPECT_EQ(q.breach().what, Breach::kNonFinite);
}

TEST(Supervisor, CommandsTheBusClampsAreASaturationOfTheirOwn) {
  Supervisor<double, kN> s(limits());  // saturated_max_cycles = 2
  ASSERT_TRUE(s.check(V::Zero(), V::Zero(), 0, law_output(), kDt));
  EXPECT_TRUE(s.note_clamped(0b100));
  EXPECT_TRUE(s.note_clamped(0b110));
  EXPECT_TRUE(s.note_clamped(0));  // a cycle without a clamp ends the run of them
  EXPECT_TRUE(s.note_clamped(0b010));
  EXPECT_TRUE(s.note_clamped(0b010));
  EXPECT_EQ(s.clamped_cycles(), 4);
  EXPECT_FALSE(s.note_clamped(0b110));  // the third in a row
  EXPECT_EQ(s.breach().what, Breach::kDriveClamped);
  EXPECT_EQ(s.breach().joint, 1) << "the lowest clamped joint";
  EXPECT_EQ(s.breach().value, 3);
  EXPECT_EQ(s.breach().bound, 2);
}

}  // namespace
