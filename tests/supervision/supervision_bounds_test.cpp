// SupervisionBounds (minorctl/supervision/supervision_bounds.hpp): the flags' bounds at a control
// period, and within_joint_limits(), which tightens them to a model's own joint limits.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "minorctl/supervision/supervision_bounds.hpp"

namespace {

using namespace minorctl;
constexpr int kN = 3;
constexpr double kDt = 0.002;  // s
using V = Vec<double, kN>;

StepOutput<double, kN> law_output(V tau) {
  StepOutput<double, kN> o;
  o.torque_Nm = tau;
  return o;
}

TEST(SupervisionBounds, LimitsAreTheBoundsInCyclesAndPerJoint) {
  SupervisionBounds b;
  b.task_error_max_m = 0.07;
  b.joint_torque_max_Nm = 12;
  b.joint_velocity_max_radps = 3;
  b.near_singular_max_s = 0.5;
  b.saturated_max_s = 0.1;
  const SupervisionLimits<double, 3> l = b.limits<3>(0.002);
  EXPECT_EQ(l.task_error_max_m, 0.07);
  EXPECT_EQ(l.orientation_error_max_rad, b.orientation_error_max_rad);
  for (const auto& j : l.joints) {
    EXPECT_EQ(j.torque_max_Nm, 12);
    EXPECT_EQ(j.dq_max_radps, 3);
    EXPECT_TRUE(std::isinf(j.q_min_rad) && j.q_min_rad < 0);
    EXPECT_TRUE(std::isinf(j.q_max_rad) && j.q_max_rad > 0);
  }
  EXPECT_EQ(l.position_rate_max_radps, 6) << "0 means twice the velocity bound";
  EXPECT_EQ(l.near_singular_max_cycles, 250);  // 0.5 s / 2 ms
  EXPECT_EQ(l.saturated_max_cycles, 50);
  b.position_rate_max_radps = 4;
  EXPECT_EQ(b.limits<3>(0.002).position_rate_max_radps, 4);
}

TEST(SupervisionBounds, WithinJointLimitsTakesTheTighterOfEachBound) {
  SupervisionLimits<double, kN> l =
      SupervisionBounds{}.limits<kN>(kDt);  // 1000 N m, 10 rad/s, no range
  l.joints[1].q_min_rad = -0.5;             // a user's range, tighter than the model's on this side
  std::array<JointLimits<double>, kN> model{};
  model[0] = {-2.9, 2.9, 2.175, 87};
  model[1] = {-1.7, 1.7, 20.0, 2000};  // looser than the supervisor's speed and torque
  within_joint_limits(l, model);
  EXPECT_EQ(l.joints[0].q_min_rad, -2.9);
  EXPECT_EQ(l.joints[0].q_max_rad, 2.9);
  EXPECT_EQ(l.joints[0].dq_max_radps, 2.175);
  EXPECT_EQ(l.joints[0].torque_max_Nm, 87);
  EXPECT_EQ(l.joints[1].q_min_rad, -0.5);
  EXPECT_EQ(l.joints[1].q_max_rad, 1.7);
  EXPECT_EQ(l.joints[1].dq_max_radps, 10);
  EXPECT_EQ(l.joints[1].torque_max_Nm, 1000);
  EXPECT_TRUE(
      std::isinf(l.joints[2].q_max_rad));  // a model limit left infinite keeps the supervisor's
  EXPECT_EQ(l.joints[2].torque_max_Nm, 1000);
  // The tightened bound is the one the supervisor stops on.
  Supervisor<double, kN> s(l);
  EXPECT_TRUE(s.check(V(0, 0, 0), V(2.17, 0, 0), 0, law_output(V(86.9, 0, 0)), kDt));
  EXPECT_FALSE(s.check(V(0, 0, 0), V(2.18, 0, 0), 0, law_output(V(86.9, 0, 0)), kDt));
  EXPECT_EQ(s.breach().what, Breach::kVelocityLimit);
  EXPECT_EQ(s.breach().joint, 0);
}

}  // namespace
