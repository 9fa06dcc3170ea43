// The limit stage inside the four laws, in closed loop with the RK4 plant on the paper's arm
// (simulate(), paper_scenario): far bounds change nothing to the bit, bad bounds fail the step,
// and a joint range the paper's run leaves is kept when the stage is on (and left when it is off,
// so that the test can fail).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <vector>

#include "minorctl/arms/compiled_arms.hpp"
#include "minorctl/core/experiment.hpp"

namespace minorctl::test {
namespace {

using Scenario3 = PlanarScenario<double, 3>;

struct ClosedLoop {
  std::vector<Vec<double, 3>> q, dq, tau;
  std::vector<StepOutput<double, 3>> out;
  StepStatus worst = StepStatus::kOk;
};

ClosedLoop run(const Scenario3& sc, Method method) {
  ClosedLoop r;
  r.worst = simulate(sc, method, [&](const auto& s) {
    r.q.push_back(s.state.q_rad);
    r.dq.push_back(s.state.dq_radps);
    r.tau.push_back(s.output.torque_Nm);
    r.out.push_back(s.output);
    return true;
  });
  return r;
}

TEST(LimitsInTheLaw, FarBoundsGiveEachLawsOwnRunToTheBit) {
  for (Method m : kAllMethods) {
    Scenario3 sc = paper_scenario<double>(9.81);
    const ClosedLoop off = run(sc, m);
    sc.law.limits.enabled = true;
    for (auto& l : sc.law.limits.joints) {
      l.q_min_rad = -100;
      l.q_max_rad = 100;
      l.dq_max_radps = 1e3;
      l.ddq_max_radps2 = 1e9;
      l.torque_max_Nm = 1e9;
    }
    const ClosedLoop on = run(sc, m);
    ASSERT_EQ(on.tau.size(), off.tau.size()) << to_string(m);
    for (std::size_t i = 0; i < on.tau.size(); ++i) {
      ASSERT_EQ(std::memcmp(on.tau[i].data(), off.tau[i].data(), sizeof(on.tau[i])), 0)
          << to_string(m) << " sample " << i;
      ASSERT_EQ(on.out[i].limit_status, LimitStatus::kInactive) << to_string(m) << " sample " << i;
      ASSERT_EQ(off.out[i].limit_status, LimitStatus::kOff);
    }
  }
}

TEST(LimitsInTheLaw, NanOrInvertedBoundsFailTheStepWithZeroTorque) {
  for (Method m : kAllMethods) {
    for (int kind = 0; kind < 2; ++kind) {
      Scenario3 sc = paper_scenario<double>(9.81);
      sc.law.limits.enabled = true;
      if (kind == 0) {
        sc.law.limits.joints[2].dq_max_radps = std::nan("");
      } else {
        sc.law.limits.joints[0].q_min_rad = 2;
        sc.law.limits.joints[0].q_max_rad = 1;
      }
      const ClosedLoop r = run(sc, m);
      ASSERT_EQ(r.out.size(), 1u) << "the run stops at the first fault";
      EXPECT_EQ(r.out[0].status, StepStatus::kInvalidInput) << to_string(m);
      EXPECT_EQ(r.out[0].limit_status, LimitStatus::kInvalidBounds) << to_string(m);
      EXPECT_EQ(r.tau[0], (Vec<double, 3>::Zero())) << to_string(m);
    }
  }
}

// Joint 1 (the elbow) sweeps about 0.6 rad over the paper's run with the proposed law. A range
// that cuts that sweep in half, a speed limit and an acceleration limit: with the stage the
// measured joint stays in the range (up to the servo's tracking of the bounded reference, 2 mrad
// asserted) and under the speed limit, the run ends without a fault and the task is met where the
// bounds allow; without it the same run leaves the range.
TEST(LimitsInTheLaw, ProposedKeepsAJointRangeThePaperRunLeaves) {
  Scenario3 sc = paper_scenario<double>(9.81);
  const ClosedLoop off = run(sc, Method::kProposed);
  double lo = 1e9, hi = -1e9;
  for (const auto& q : off.q) {
    lo = std::min(lo, q[1]);
    hi = std::max(hi, q[1]);
  }
  ASSERT_GT(hi - lo, 0.2) << "the elbow must move for the test to mean anything";
  const bool rising = off.q.back()[1] > off.q.front()[1];
  sc.law.limits.enabled = true;
  auto& elbow = sc.law.limits.joints[1];
  if (rising)
    elbow.q_max_rad = 0.5 * (lo + hi);
  else
    elbow.q_min_rad = 0.5 * (lo + hi);
  elbow.ddq_max_radps2 = 20;
  for (auto& l : sc.law.limits.joints) l.dq_max_radps = 1.5;
  const ClosedLoop on = run(sc, Method::kProposed);
  EXPECT_FALSE(is_fault(on.worst)) << to_string(on.worst);
  ASSERT_EQ(on.q.size(), off.q.size());
  int limited = 0;
  double smallest_scale = 1, on_lo = 1e9, on_hi = -1e9;
  for (std::size_t i = 0; i < on.q.size(); ++i) {
    smallest_scale = std::min(smallest_scale, on.out[i].task_scale);
    on_lo = std::min(on_lo, on.q[i][1]);
    on_hi = std::max(on_hi, on.q[i][1]);
    EXPECT_LE(on.q[i][1], elbow.q_max_rad + 2e-3) << "sample " << i;
    EXPECT_GE(on.q[i][1], elbow.q_min_rad - 2e-3) << "sample " << i;
    for (int j = 0; j < 3; ++j) EXPECT_LE(std::abs(on.dq[i][j]), 1.5 + 2e-2) << "sample " << i;
    limited += on.out[i].limit_status == LimitStatus::kActive ||
               on.out[i].limit_status == LimitStatus::kTaskScaled;
  }
  EXPECT_GT(limited, 10);
  std::printf(
      "[ figures    ] elbow off [%.4f, %.4f], bound %.4f, on [%.4f, %.4f] rad; %d of %zu "
      "samples limited, smallest task scale %.3f\n",
      lo, hi, rising ? elbow.q_max_rad : elbow.q_min_rad, on_lo, on_hi, limited, on.q.size(),
      smallest_scale);
  // Without the stage the elbow crosses the bound by far more than the tolerance.
  const double crossed = rising ? hi - elbow.q_max_rad : elbow.q_min_rad - lo;
  EXPECT_GT(crossed, 0.1);
}

}  // namespace
}  // namespace minorctl::test
