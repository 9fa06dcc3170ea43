// The paper's claims (Sec. 4) on the default scenario, paper_scenario<double>(9.81) and (0.0), run
// with simulate() (each law in closed loop with the RK4 plant, 3 s at dt = 2 ms):
//   - with the proposed law no minor changes sign (the arm stays in its initial aspect, Fig. 3),
//   - its peak ||tau|| is below that of each of the other three methods (Fig. 4),
//   - its final task error is below 2 cm without CLIK (Eq. (6) is open loop) and smaller with a CLIK
//     gain of 10 1/s.
// Measured (printed as "[ figures ]" lines): peak ||tau|| proposed 458 N m (g = 9.81) / 105 N m (g = 0)
// against Khatib 5689 / 6030, Hollerbach-Suh 216468 / 6800, RDC 5819 / 343; smallest |minor| of the
// proposed run 0.056 (d23); final task error 1.33 cm open loop, 0.53 mm with CLIK 10 1/s.
// The minors are evaluated here from the closed forms of Eq. (11) on the simulated joint angles, and
// the task error from the test's own forward kinematics, not from the library.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <tuple>

#include "core_test_support.hpp"
#include "minorctl/arms/compiled_arms.hpp"
#include "minorctl/core/experiment.hpp"

namespace minorctl::test {
namespace {

struct RunSummary {
  int samples = 0;
  StepStatus worst = StepStatus::kOk;
  double peak_tau = 0;
  double rms_tau = 0;
  std::array<double, 3> smallest_abs_minor{1e300, 1e300, 1e300};
  std::array<bool, 3> minor_changed_sign{false, false, false};
  double final_task_error = 0;
  double max_task_error = 0;
};

// The 3R minors (d12, d13, d23) of Eq. (11) for unit links.
std::array<double, 3> unit_link_minors(double t2, double t3) {
  return {std::sin(t2) + std::sin(t2 + t3), std::sin(t2 + t3) + std::sin(t3), std::sin(t3)};
}

template <typename Scalar>
RunSummary run(Scalar gravity, Method method, Scalar clik = Scalar(0)) {
  auto sc = paper_scenario<Scalar>(gravity);
  sc.law.clik_gain_per_s = clik;
  RunSummary r;
  std::array<double, 3> initial{};
  double sum_sq = 0;
  r.worst = simulate(sc, method, [&](const auto& s) {
    const double t1 = static_cast<double>(s.state.q_rad[0]),
                 t2 = static_cast<double>(s.state.q_rad[1]),
                 t3 = static_cast<double>(s.state.q_rad[2]);
    const auto d = unit_link_minors(t2, t3);
    if (s.index == 0) initial = d;
    for (int c = 0; c < 3; ++c) {
      r.smallest_abs_minor[c] = std::min(r.smallest_abs_minor[c], std::abs(d[c]));
      if (d[c] * initial[c] <= 0) r.minor_changed_sign[c] = true;
    }
    const double tau = s.output.torque_Nm.template cast<double>().norm();
    r.peak_tau = std::max(r.peak_tau, tau);
    sum_sq += tau * tau;
    // The test's own forward kinematics of unit links.
    const Eigen::Vector2d x(std::cos(t1) + std::cos(t1 + t2) + std::cos(t1 + t2 + t3),
                            std::sin(t1) + std::sin(t1 + t2) + std::sin(t1 + t2 + t3));
    const double err = (s.input.target.position_m.template cast<double>() - x).norm();
    r.max_task_error = std::max(r.max_task_error, err);
    r.final_task_error = err;
    ++r.samples;
    return true;
  });
  r.rms_tau = std::sqrt(sum_sq / std::max(1, r.samples));
  return r;
}

class PaperExperiment : public ::testing::TestWithParam<double> {
 protected:
  // Each run once per gravity, shared by the tests.
  static const RunSummary& result(double gravity, Method method, double clik = 0.0) {
    static std::map<std::tuple<double, int, double>, RunSummary> cache;
    const auto key = std::make_tuple(gravity, static_cast<int>(method), clik);
    auto it = cache.find(key);
    if (it == cache.end()) {
      it = cache.emplace(key, run<double>(gravity, method, clik)).first;
      const auto& r = it->second;
      std::printf(
          "[ figures    ] g = %4.2f %-14s clik %4.1f: peak |tau| %10.1f N m, rms %9.1f, min |d12| "
          "%.4f"
          " |d13| %.4f |d23| %.4f, sign change %d%d%d, task error final %.2e max %.2e m, %d "
          "samples\n",
          gravity, to_string(method), clik, r.peak_tau, r.rms_tau, r.smallest_abs_minor[0],
          r.smallest_abs_minor[1], r.smallest_abs_minor[2], r.minor_changed_sign[0],
          r.minor_changed_sign[1], r.minor_changed_sign[2], r.final_task_error, r.max_task_error,
          r.samples);
    }
    return it->second;
  }
};

INSTANTIATE_TEST_SUITE_P(Gravity, PaperExperiment, ::testing::Values(9.81, 0.0), [](const auto& p) {
  return p.param > 0 ? std::string("Vertical") : std::string("Horizontal");
});

TEST_P(PaperExperiment, EveryMethodRunsTheWholeTrajectoryWithoutFault) {
  const int expected = paper_scenario<double>(GetParam()).sample_count();
  EXPECT_EQ(expected, 1501);
  for (Method m : kAllMethods) {
    const auto& r = result(GetParam(), m);
    EXPECT_EQ(r.samples, expected) << to_string(m);
    EXPECT_FALSE(is_fault(r.worst)) << to_string(m) << ": " << to_string(r.worst);
  }
}

TEST_P(PaperExperiment, ProposedKeepsMinorsAwayFromZero) {
  const auto& r = result(GetParam(), Method::kProposed);
  for (int c = 0; c < 3; ++c) {
    EXPECT_FALSE(r.minor_changed_sign[c]) << "minor " << c;
    EXPECT_GT(r.smallest_abs_minor[c], 0.01) << "minor " << c;
  }
}

// The contrast the paper draws (Sec. 5): the local torque optimisations switch aspects. Measured on
// this scenario, each baseline changes the sign of all three minors, at both gravities.
TEST_P(PaperExperiment, BaselinesSwitchAspects) {
  for (Method m : {Method::kKhatib, Method::kHollerbachSuh, Method::kRdc}) {
    const auto& r = result(GetParam(), m);
    EXPECT_TRUE(r.minor_changed_sign[0] || r.minor_changed_sign[1] || r.minor_changed_sign[2])
        << to_string(m);
  }
}

TEST_P(PaperExperiment, ProposedPeakTorqueIsBelowEachOtherMethod) {
  const double proposed = result(GetParam(), Method::kProposed).peak_tau;
  for (Method m : {Method::kKhatib, Method::kHollerbachSuh, Method::kRdc}) {
    EXPECT_LT(proposed, result(GetParam(), m).peak_tau) << "proposed vs " << to_string(m);
  }
}

TEST_P(PaperExperiment, ProposedFinalTaskErrorIsBelowTwoCentimetresAndClikReducesIt) {
  const auto& open = result(GetParam(), Method::kProposed);
  const auto& closed = result(GetParam(), Method::kProposed, 10.0);
  EXPECT_LT(open.final_task_error, 0.02);
  EXPECT_LT(closed.final_task_error, open.final_task_error);
  EXPECT_LT(closed.max_task_error, open.max_task_error);
  // CLIK must not cost the aspect.
  for (int c = 0; c < 3; ++c) EXPECT_FALSE(closed.minor_changed_sign[c]) << "minor " << c;
}

// The same experiment with the core instantiated in float: the proposed law's claims still hold
// and its peak torque is within 1 % of the double run.
TEST_P(PaperExperiment, ProposedInFloatReproducesTheDoubleRun) {
  const RunSummary f = run<float>(static_cast<float>(GetParam()), Method::kProposed);
  const auto& d = result(GetParam(), Method::kProposed);
  EXPECT_EQ(f.samples, d.samples);
  for (int c = 0; c < 3; ++c) EXPECT_FALSE(f.minor_changed_sign[c]) << "minor " << c;
  EXPECT_NEAR(f.peak_tau, d.peak_tau, 0.01 * d.peak_tau);
  EXPECT_LT(f.final_task_error, 0.02);
  std::printf(
      "[ figures    ] float proposed g = %4.2f: peak |tau| %.1f N m, final task error %.2e m\n",
      GetParam(), f.peak_tau, f.final_task_error);
}

}  // namespace
}  // namespace minorctl::test
