// plant::ArmPlant against the integrator it wraps (core/rk4.hpp, itself checked against closed
// forms in tests/core) and against the physics of a held joint: what the plant adds is the brake
// mask, the divergence rule and the bookkeeping.
#include "minorctl/plant/arm_plant.hpp"
#include "minorctl/arms/compiled_arms.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "minorctl/core/planar_arm.hpp"

namespace {

using namespace minorctl;
using Arm = PlanarArm<3, double>;
using V = Arm::JointVector;

JointState<Arm> start() {
  JointState<Arm> s;
  s.q_rad = V(2.44, -0.87, -0.17);
  s.dq_radps = V(0.1, -0.2, 0.3);
  return s;
}

TEST(ArmPlant, OneStepIsOneRk4StepOfTheModel) {
  const Arm arm = Arm::uniform_rods(1.0, 10.0, 9.81);
  plant::ArmPlant<Arm> p(arm, start());
  const V tau(50, -20, 5);
  ASSERT_TRUE(p.step(tau, 0, 0.002));
  const JointState<Arm> expected = rk4_step(arm, start(), tau, 0.002);
  EXPECT_EQ(p.state().q_rad, expected.q_rad);
  EXPECT_EQ(p.state().dq_radps, expected.dq_radps);
  EXPECT_EQ(p.steps(), 1u);
}

TEST(ArmPlant, ABrakedJointDoesNotMove) {
  const Arm arm = Arm::uniform_rods(1.0, 10.0, 9.81);
  plant::ArmPlant<Arm> p(arm, start());
  for (int k = 0; k < 50; ++k) ASSERT_TRUE(p.step(V(0, 0, 0), 0b010, 0.002));
  EXPECT_EQ(p.state().q_rad[1], start().q_rad[1]);  // held: not even the initial speed moves it
  EXPECT_EQ(p.state().dq_radps[1], 0.0);
  EXPECT_NE(p.state().q_rad[0], start().q_rad[0]);  // the others fall under gravity
}

TEST(ArmPlant, ADivergedStepKeepsTheLastFiniteStateWithZeroSpeed) {
  const Arm arm = Arm::uniform_rods(1.0, 10.0, 9.81);
  plant::ArmPlant<Arm> p(arm, start());
  ASSERT_TRUE(p.step(V(1, 1, 1), 0, 0.002));
  const V q_before = p.state().q_rad;
  EXPECT_FALSE(p.step(V(std::numeric_limits<double>::quiet_NaN(), 0, 0), 0, 0.002));
  EXPECT_EQ(p.state().q_rad, q_before);
  EXPECT_EQ(p.state().dq_radps, V::Zero());
  EXPECT_EQ(p.divergences(), 1u);
  EXPECT_FALSE(p.step(V(std::numeric_limits<double>::infinity(), 0, 0), 0, 0.002));
  EXPECT_EQ(p.divergences(), 2u);
  EXPECT_TRUE(p.step(V::Zero(), 0, 0.002));  // and it goes on from there
}

}  // namespace
