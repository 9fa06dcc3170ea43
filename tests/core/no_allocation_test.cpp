// No allocation in the control step: thousands of steps of each law (after warm-up), the RK4 plant
// and the trajectory, for double and float and N = 3 and 7, including the fault paths (non-finite
// input), the near-singular fallbacks and torque saturation, must not call operator new and must not
// reach Eigen's heap.
//
// The probe (allocation_probe.hpp, shared with serial_arm_no_allocation_test.cpp) replaces the
// global operator new, hence this binary of its own.
#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>
#include <new>

#include "allocation_probe.hpp"  // first: it defines EIGEN_RUNTIME_NO_MALLOC and eigen_assert
#include "minorctl/arms/compiled_arms.hpp"
#include "minorctl/core/experiment.hpp"

namespace minorctl::test {
namespace {

// The probes themselves: a test that must see allocations does.
TEST(NoAllocation, ProbesDetectOperatorNewAndEigenHeap) {
  AllocationProbe probe;
  int* volatile p = new int(3);
  Eigen::MatrixXd m(20, 20);  // dynamic size: Eigen's heap
  m.setZero();
  probe.stop();
  delete p;
  EXPECT_GE(probe.new_calls(), 1);
  EXPECT_GE(probe.eigen_heap(), 1);
}

template <typename Scalar, int N>
void expect_no_allocation_in_closed_loop(Method method) {
  using Arm = PlanarArm<N, Scalar>;
  PlanarScenario<Scalar, N> sc;
  if constexpr (N == 3) {
    sc = paper_scenario<Scalar>(Scalar(9.81));
  } else {
    sc.arm = Arm::uniform_rods(Scalar(0.5), Scalar(3), Scalar(9.81));
    for (int i = 0; i < N; ++i) sc.q0_rad[i] = Scalar(0.3) + Scalar(0.1) * Scalar(i);
    sc.accel_mps2 = Vec<Scalar, 2>(Scalar(0.2), Scalar(-0.1));
  }
  // A second law with torque limits (saturation path) and a third at a singular configuration.
  LawConfig<Scalar, N> limited = sc.law;
  limited.limit_torque = true;
  limited.torque_limit_Nm.setConstant(Scalar(5));
  AnyLaw<Arm> law(method, sc.arm, sc.law), law_limited(method, sc.arm, limited),
      law_singular(method, sc.arm, sc.law);
  const StraightLineTrajectory<Scalar, 2> path(sc.arm.forward_kinematics(sc.q0_rad), sc.accel_mps2,
                                               sc.duration_s);
  JointState<Arm> s;
  s.q_rad = sc.q0_rad;
  s.dq_radps = sc.dq0_radps;
  StepInput<Scalar, N, 2> in;
  StepOutput<Scalar, N> out, aux;
  StepInput<Scalar, N, 2> singular;
  singular.q_rad.setZero();
  singular.q_rad[0] = Scalar(0.3);

  // The motion restarts every `segment` cycles. For N = 7 it is kept short: Hollerbach-Suh's
  // instantaneous torque minimisation is unstable on this 7-joint chain (its self-motion grows until
  // the torque overflows, after ~260 samples of 2 ms), and the probe must watch regular steps.
  const int segment = N == 3 ? 1500 : 200;
  int faults = 0;
  const auto cycle = [&](int i) {
    const Scalar t = Scalar(i % segment) * sc.law.period_s;
    if (i % segment == 0) {
      s.q_rad = sc.q0_rad;
      s.dq_radps.setZero();
      law.reset();
    }
    in.q_rad = s.q_rad;
    in.dq_radps = s.dq_radps;
    in.target = path.at(t);
    law.step(in, out);
    law_limited.step(in, aux);
    law_singular.step(singular, aux);
    if (i % 100 == 50) {
      StepInput<Scalar, N, 2> bad = in;
      bad.dq_radps[0] = std::numeric_limits<Scalar>::quiet_NaN();
      law.step(bad, aux);
    }
    if (is_fault(out.status)) {
      ++faults;
    } else {
      s = rk4_step(sc.arm, s, out.torque_Nm, sc.law.period_s);
    }
  };
  for (int i = 0; i < 20; ++i) cycle(i);  // warm-up
  AllocationProbe probe;
  for (int i = 20; i < 5020; ++i) cycle(i);
  probe.stop();
  EXPECT_EQ(probe.new_calls(), 0) << to_string(method);
  EXPECT_EQ(probe.eigen_heap(), 0) << to_string(method);
  EXPECT_EQ(faults, 0) << to_string(method) << ": the probe must watch regular steps";
  EXPECT_TRUE(s.q_rad.allFinite()) << to_string(method);
}

TEST(NoAllocation, EveryLawStepAndRk4InDoubleForThreeJoints) {
  for (Method m : kAllMethods) expect_no_allocation_in_closed_loop<double, 3>(m);
}
TEST(NoAllocation, EveryLawStepAndRk4InFloatForThreeJoints) {
  for (Method m : kAllMethods) expect_no_allocation_in_closed_loop<float, 3>(m);
}
TEST(NoAllocation, EveryLawStepAndRk4InDoubleForSevenJoints) {
  for (Method m : kAllMethods) expect_no_allocation_in_closed_loop<double, 7>(m);
}

// simulate() as a whole (the loop minorctl-sim and the firmware share), with a sink that does nothing.
TEST(NoAllocation, SimulateTheWholePaperExperiment) {
  const auto sc = paper_scenario<double>(9.81);
  for (Method m : kAllMethods) {
    AllocationProbe probe;
    int samples = 0;
    simulate(sc, m, [&](const auto&) { return ++samples > 0; });
    probe.stop();
    EXPECT_EQ(samples, 1501);
    EXPECT_EQ(probe.new_calls(), 0) << to_string(m);
    EXPECT_EQ(probe.eigen_heap(), 0) << to_string(m);
  }
}

}  // namespace
}  // namespace minorctl::test
