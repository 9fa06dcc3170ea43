// bus::CycleTorque against the pieces it is made of, each called directly: the hold of
// core/hold_torque.hpp, the law (AnyLaw) at the path's target, make_row, and the supervisor; a
// crossed bound or a law fault withholds the torque; without supervision a breach is only counted.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "minorctl/arms/compiled_arms.hpp"
#include "minorctl/bus/cycle_torque.hpp"
#include "minorctl/core/experiment.hpp"
#include "minorctl/models/scenarios.hpp"
#include "minorctl/supervision/supervision_bounds.hpp"

namespace {

using namespace minorctl;
using Arm = PlanarArm<3, double>;
using V = Vec<double, 3>;
using Path = StraightLineTrajectory<double, 2>;

struct Fixture {
  PlanarScenario<double, 3> sc = paper_scenario<double>();
  Path path{sc.arm.forward_kinematics(sc.q0_rad), sc.accel_mps2, sc.duration_s};
  SupervisionLimits<double, 3> limits = SupervisionBounds{}.limits<3>(sc.law.period_s);
};

TEST(CycleTorque, HoldIsTheHoldTorque) {
  Fixture f;
  bus::CycleTorque<Arm, Path> ct(f.sc.arm, Method::kProposed, f.sc.law, f.path, f.sc.law.period_s,
                                 f.limits, true);
  const V q(2.4, -0.9, -0.2), dq(0.1, -0.2, 0.3), hold(2.44, -0.87, -0.17);
  V tau = V::Zero();
  ASSERT_EQ(ct.compute(bus::Duty::kHold, 0, hold, q, dq, 0.002, tau), bus::CycleVerdict::kTorque);
  const V expected = hold_torque(f.sc.arm, q, dq, hold, f.sc.law.joint);
  for (int j = 0; j < 3; ++j) EXPECT_EQ(tau[j], expected[j]);
  EXPECT_EQ(ct.supervisor().cycles(), 0) << "a hold is not a law cycle";
}

TEST(CycleTorque, RunIsTheLawAtThePathsTargetAndItsRow) {
  Fixture f;
  bus::CycleTorque<Arm, Path> ct(f.sc.arm, Method::kProposed, f.sc.law, f.path, f.sc.law.period_s,
                                 f.limits, true);
  AnyLaw<Arm> law(Method::kProposed, f.sc.arm, f.sc.law);
  const V q = f.sc.q0_rad + V(0.001, -0.002, 0.003), dq(0.05, -0.02, 0.01);
  V tau = V::Zero();
  for (int k : {0, 7}) {  // the law keeps state: both see the same sequence of inputs
    ASSERT_EQ(ct.compute(bus::Duty::kRun, k, V::Zero(), q, dq, 0.002, tau),
              bus::CycleVerdict::kTorque);
    AnyLaw<Arm>::Input in;
    in.q_rad = q;
    in.dq_radps = dq;
    in.target = f.path.at(k * f.sc.law.period_s);
    AnyLaw<Arm>::Output out;
    ASSERT_EQ(law.step(in, out), ct.law_status());
    for (int j = 0; j < 3; ++j) EXPECT_EQ(tau[j], out.torque_Nm[j]);
    EXPECT_DOUBLE_EQ(ct.t_s(), k * 0.002);
    // The row's task error against the forward kinematics directly.
    EXPECT_NEAR(ct.row().task_err_m, (in.target.position_m - f.sc.arm.forward_kinematics(q)).norm(),
                1e-15);
    EXPECT_EQ(ct.row().tau_Nm, out.torque_Nm);
    const Vec<double, 3> d = minors(f.sc.arm.jacobian(q));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(ct.row().minors[c], d[c], 1e-15);
  }
  EXPECT_EQ(ct.supervisor().cycles(), 2);
}

TEST(CycleTorque, SequenceDutyLeavesTheTorqueAlone) {
  Fixture f;
  bus::CycleTorque<Arm, Path> ct(f.sc.arm, Method::kProposed, f.sc.law, f.path, f.sc.law.period_s,
                                 f.limits, true);
  V tau(1, 2, 3);
  EXPECT_EQ(ct.compute(bus::Duty::kSequence, 0, V::Zero(), f.sc.q0_rad, V::Zero(), 0.002, tau),
            bus::CycleVerdict::kNoTorque);
  EXPECT_EQ(tau, V(1, 2, 3));
}

TEST(CycleTorque, ACrossedBoundWithholdsTheTorqueUnlessUnsupervised) {
  Fixture f;
  f.limits.joints[1].dq_max_radps = 0.5;
  const V q = f.sc.q0_rad, dq(0.1, 0.7, 0.0);  // joint 2 too fast
  for (bool supervise : {true, false}) {
    bus::CycleTorque<Arm, Path> ct(f.sc.arm, Method::kProposed, f.sc.law, f.path, f.sc.law.period_s,
                                   f.limits, supervise);
    V tau(9, 9, 9);
    const bus::CycleVerdict v = ct.compute(bus::Duty::kRun, 0, V::Zero(), q, dq, 0.002, tau);
    EXPECT_TRUE(ct.supervisor().breached());
    EXPECT_EQ(ct.supervisor().breach().what, Breach::kVelocityLimit);
    EXPECT_EQ(ct.supervisor().breach().joint, 1);
    if (supervise) {
      EXPECT_EQ(v, bus::CycleVerdict::kBoundCrossed);
      EXPECT_EQ(tau, V(9, 9, 9)) << "no torque of a breached cycle goes out";
    } else {
      EXPECT_EQ(v, bus::CycleVerdict::kTorque);
      EXPECT_EQ(tau, ct.law_output().torque_Nm);
    }
  }
}

TEST(CycleTorque, ANonFiniteStateIsALawFault) {
  Fixture f;
  bus::CycleTorque<Arm, Path> ct(f.sc.arm, Method::kProposed, f.sc.law, f.path, f.sc.law.period_s,
                                 f.limits, true);
  const V q(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  V tau(9, 9, 9);
  EXPECT_EQ(ct.compute(bus::Duty::kRun, 0, V::Zero(), q, V::Zero(), 0.002, tau),
            bus::CycleVerdict::kLawFault);
  EXPECT_TRUE(is_fault(ct.law_status()));
  EXPECT_EQ(tau, V(9, 9, 9));
}

TEST(CycleTorque, APoseTasksOrientationErrorIsSupervised) {
  // The Panda's pose task at its start: joint 7 turned by 0.2 rad rotates the flange about its own
  // axis, so the tool keeps its point and its orientation is 0.2 rad off (the default bound is 0.1).
  using Arm7 = SerialArm<7, 6, double>;
  const Scenario<Arm7> sc = models::panda_scenario<6>();
  using Path6 = StraightLineTrajectory<double, 6>;
  const Path6 path = sc.path();
  const SupervisionLimits<double, 7> limits = SupervisionBounds{}.limits<7>(sc.law.period_s);
  Vec<double, 7> q = sc.q0_rad, tau = Vec<double, 7>::Zero();
  const Vec<double, 7> dq = Vec<double, 7>::Zero();
  bus::CycleTorque<Arm7, Path6> at_start(sc.arm, Method::kProposed, sc.law, path, sc.law.period_s,
                                         limits, true);
  ASSERT_EQ(at_start.compute(bus::Duty::kRun, 0, q, q, dq, sc.law.period_s, tau),
            bus::CycleVerdict::kTorque);
  EXPECT_LT(at_start.row().orient_err_rad, 1e-9);
  q[6] += 0.2;
  bus::CycleTorque<Arm7, Path6> turned(sc.arm, Method::kProposed, sc.law, path, sc.law.period_s,
                                       limits, true);
  tau.setConstant(7.0);
  ASSERT_EQ(turned.compute(bus::Duty::kRun, 0, q, q, dq, sc.law.period_s, tau),
            bus::CycleVerdict::kBoundCrossed);
  EXPECT_EQ(turned.supervisor().breach().what, Breach::kOrientationError);
  EXPECT_NEAR(turned.supervisor().breach().value, 0.2, 1e-9);
  EXPECT_LT(turned.row().task_err_m, 1e-9) << "the tool point stays where it was";
  EXPECT_TRUE((tau == Vec<double, 7>::Constant(7.0))) << "the torque is withheld";
}

TEST(CycleTorque, ClampsBeyondTheSaturationBoundStopUnlessUnsupervised) {
  Fixture f;
  f.limits.saturated_max_cycles = 1;
  for (const bool supervise : {true, false}) {
    bus::CycleTorque<Arm, Path> ct(f.sc.arm, Method::kProposed, f.sc.law, f.path, f.sc.law.period_s,
                                   f.limits, supervise);
    EXPECT_EQ(ct.commanded(0b001), bus::CycleVerdict::kTorque);
    EXPECT_EQ(ct.commanded(0b001),
              supervise ? bus::CycleVerdict::kBoundCrossed : bus::CycleVerdict::kTorque);
    EXPECT_EQ(ct.supervisor().breach().what, Breach::kDriveClamped) << "counted either way";
  }
}

}  // namespace
