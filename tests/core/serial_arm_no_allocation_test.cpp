// No allocation in the spatial control step: 10^6 steps of the proposed law (AnyLaw) on the Panda's
// pose task (the first 2 s segment in closed loop with the RK4 plant, then its inputs replayed), thousands of steps of
// the three other laws, the same on the iiwa's position task with its minor mask, and the float Panda; including the
// fault path (non-finite input), the near-singular fallback (a singular pose) and torque saturation. None may call
// operator new or reach Eigen's heap. The probe (allocation_probe.hpp) replaces the global operator new, hence this
// binary of its own.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <limits>
#include <vector>

#include "allocation_probe.hpp"  // first: it defines EIGEN_RUNTIME_NO_MALLOC and eigen_assert
#include "core_test_support.hpp"
#include "minorctl/arms/compiled_arms.hpp"
#include "minorctl/core/experiment.hpp"
#include "minorctl/core/spatial/serial_arm.hpp"
#include "minorctl/models/iiwa14.hpp"
#include "minorctl/models/panda.hpp"

namespace minorctl::test {
namespace {

struct LoopFigures {
  long new_calls = 0;
  long eigen_heap = 0;
  int faults = 0;  // of the regular steps (the NaN steps are meant to fault)
  int steps = 0;
  double seconds = 0;
  bool finite = true;
};

// `steps` cycles of: the law on the plant state (plus, every 10th cycle, a torque-limited law and a
// law at a singular pose on the same input; every 100th cycle a NaN input), then one RK4 step of the
// plant. The motion (the straight line of the scenario) restarts every `segment` cycles, with the law
// reset. With `replay`, only the first segment runs the plant and the later ones feed the law the
// recorded inputs of the first (the law sees the same sequence as in closed loop, deterministic), so
// that 10^6 steps fit in the test's time: the plant's RK4 costs four forward dynamics per cycle.
template <typename Arm>
LoopFigures closed_loop(const Scenario<Arm>& sc, const typename Arm::JointVector& singular_q,
                        Method method, int steps, int segment, bool replay = false) {
  using Scalar = typename Arm::Scalar;
  constexpr int N = Arm::kJoints;
  constexpr int M = Arm::kTaskDim;
  LawConfig<Scalar, N> limited = sc.law;
  limited.limit_torque = true;
  limited.torque_limit_Nm.setConstant(Scalar(2));
  AnyLaw<Arm> law(method, sc.arm, sc.law), law_limited(method, sc.arm, limited),
      law_singular(method, sc.arm, sc.law);
  const auto path = sc.path();
  typename Arm::Data plant;
  JointState<Arm> s;
  StepInput<Scalar, N, M> in, singular, bad;
  StepOutput<Scalar, N> out, aux;
  singular.q_rad = singular_q;
  std::vector<StepInput<Scalar, N, M>> recorded(replay ? static_cast<std::size_t>(segment) : 0u);
  LoopFigures f;
  const auto cycle = [&](int i) {
    const int k = i % segment;
    if (k == 0) {
      s.q_rad = sc.q0_rad;
      s.dq_radps.setZero();
      law.reset();
      law_limited.reset();
    }
    const bool plant_runs = !replay || i < segment;
    if (plant_runs) {
      in.q_rad = s.q_rad;
      in.dq_radps = s.dq_radps;
      in.target = path.at(Scalar(k) * sc.law.period_s);
      if (replay) recorded[static_cast<std::size_t>(k)] = in;
    } else {
      in = recorded[static_cast<std::size_t>(k)];
    }
    law.step(in, out);
    if (i % 10 == 0) {
      law_limited.step(in, aux);
      singular.target = in.target;
      law_singular.step(singular, aux);
    }
    if (i % 100 == 50) {
      bad = in;
      bad.dq_radps[0] = std::numeric_limits<Scalar>::quiet_NaN();
      law_limited.step(bad, aux);
    }
    if (is_fault(out.status)) {
      ++f.faults;
    } else if (plant_runs) {
      s = rk4_step(sc.arm, plant, s, out.torque_Nm, sc.law.period_s);
    }
  };
  for (int i = 0; i < 20; ++i) cycle(i);  // warm-up
  const auto t0 = std::chrono::steady_clock::now();
  {
    AllocationProbe probe;
    for (int i = 20; i < 20 + steps; ++i) cycle(i);
    probe.stop();
    f.new_calls = probe.new_calls();
    f.eigen_heap = probe.eigen_heap();
  }
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  f.steps = steps;
  f.finite = s.q_rad.allFinite() && s.dq_radps.allFinite();
  return f;
}

template <typename Scalar>
Scenario<SerialArm<7, 6, Scalar>> panda_pose_scenario() {
  Scenario<SerialArm<7, 6, Scalar>> sc;
  sc.arm = models::panda<6, Scalar>();
  sc.q0_rad << Scalar(0), Scalar(-0.3), Scalar(0), Scalar(-2.2), Scalar(0), Scalar(2.0),
      Scalar(0.8);
  sc.accel_mps2 << Scalar(0), Scalar(0.3), Scalar(0), Scalar(0), Scalar(0), Scalar(0);
  sc.duration_s = Scalar(2);
  return sc;
}

Scenario<SerialArm<7, 3, double>> iiwa_position_scenario() {
  Scenario<SerialArm<7, 3, double>> sc;
  sc.arm = models::iiwa14<3>();
  sc.q0_rad << 0.2, 0.6, -0.3, -1.2, 0.4, 0.9, 0.0;
  sc.accel_mps2 << 0.2, -0.1, 0.1;
  sc.duration_s = 2.0;
  return sc;
}

void expect_clean(const LoopFigures& f, Method m, const char* what) {
  EXPECT_EQ(f.new_calls, 0) << what << " " << to_string(m);
  EXPECT_EQ(f.eigen_heap, 0) << what << " " << to_string(m);
  EXPECT_EQ(f.faults, 0) << what << " " << to_string(m) << ": the probe must watch regular steps";
  EXPECT_TRUE(f.finite) << what << " " << to_string(m);
  std::printf("%s %-15s %8d steps: %ld operator new, %ld Eigen heap, %.2f s (%.2f us per cycle)\n",
              what, to_string(m), f.steps, f.new_calls, f.eigen_heap, f.seconds,
              1e6 * f.seconds / f.steps);
}

// The Panda at q = 0 has axes 1, 3, 5 aligned: J loses rank (the damped fallback runs).
Vec<double, 7> panda_singular_pose() { return Vec<double, 7>::Zero(); }

TEST(SerialArmNoAllocation, AMillionProposedStepsOnThePandaPoseTask) {
  const auto sc = panda_pose_scenario<double>();
  const auto f =
      closed_loop(sc, panda_singular_pose(), Method::kProposed, 1'000'000, 1000, /*replay=*/true);
  expect_clean(f, Method::kProposed, "panda pose");
  RecordProperty("steps", f.steps);
  RecordProperty("seconds", sci(f.seconds));
}

// Hollerbach-Suh's local torque minimisation lets the self-motion grow on 7-joint arms (see
// no_allocation_test.cpp), so its segments are short enough for the probe to watch regular steps.
TEST(SerialArmNoAllocation, TheOtherLawsOnThePandaPoseTask) {
  const auto sc = panda_pose_scenario<double>();
  for (Method m : {Method::kKhatib, Method::kHollerbachSuh, Method::kRdc}) {
    expect_clean(
        closed_loop(sc, panda_singular_pose(), m, 5000, m == Method::kHollerbachSuh ? 200 : 1000),
        m, "panda pose");
  }
}

// On the iiwa's position task (redundancy 4) Hollerbach-Suh's self-motion overflows after ~170 samples
// and RDC's after ~370 (the joints outside the chosen subset keep their velocity; nothing damps the
// self-motion), so their segments are shorter.
TEST(SerialArmNoAllocation, EveryLawOnTheIiwaPositionTaskWithItsMask) {
  const auto sc = iiwa_position_scenario();
  ASSERT_EQ(sc.arm.minor_mask().kept_count(), 18);
  for (Method m : kAllMethods) {
    const int segment = m == Method::kHollerbachSuh ? 100 : m == Method::kRdc ? 250 : 1000;
    expect_clean(closed_loop(sc, Vec<double, 7>::Zero(), m, 5000, segment), m, "iiwa position");
  }
}

TEST(SerialArmNoAllocation, EveryLawOnTheFloatPandaPoseTask) {
  const auto sc = panda_pose_scenario<float>();
  for (Method m : kAllMethods) {
    expect_clean(
        closed_loop(sc, Vec<float, 7>::Zero(), m, 3000, m == Method::kHollerbachSuh ? 200 : 1000),
        m, "float panda pose");
  }
}

// The probe itself sees a heap allocation in this binary.
TEST(SerialArmNoAllocation, ProbeDetectsOperatorNewAndEigenHeap) {
  AllocationProbe probe;
  int* volatile p = new int(3);
  Eigen::MatrixXd m(20, 20);
  m.setZero();
  probe.stop();
  delete p;
  EXPECT_GE(probe.new_calls(), 1);
  EXPECT_GE(probe.eigen_heap(), 1);
}

}  // namespace
}  // namespace minorctl::test
