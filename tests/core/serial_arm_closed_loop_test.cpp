// The four laws in closed loop on the Panda's pose task (M = 6): a smoke test of the spatial core as
// the laws use it (SerialArm's frames, J, dJ, Jdot dq, M, N, the pose task error, the minor measure
// over the model's mask, RK4 on the same model). The task: a straight 0.3 m line along the base's y
// axis in 2 s (the paper's bang-bang acceleration profile, a = 0.3 m/s^2), orientation held, from the
// non-singular start q0 = (0, -0.3, 0, -2.2, 0, 2.0, 0.8), period 2 ms, the default gains.
// The figures measured are printed and recorded; the bounds asserted are in the test.
//
// Observed (RelWithDebInfo, GCC 12): every law runs the 1001 samples with status ok. The proposed
// law's largest position error is 8.7e-4 m (orientation 3.6e-4 rad), the baselines' 1.1e-5 m;
// peak |tau| 30..32 N m. q0 is planar (q1 = q3 = q5 = 0): J has full rank there (sigma_min 0.09)
// but the three 6 x 6 minors without joints 2, 4, 6 are ~1e-18 at the start, as at the ready pose.
// A second, non-planar start (q1 = q3 = q5 = 0.2) has all seven minors away from zero.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "core_test_support.hpp"
#include "minorctl/arms/compiled_arms.hpp"
#include "minorctl/core/experiment.hpp"
#include "minorctl/core/spatial/serial_arm.hpp"
#include "minorctl/models/panda.hpp"

namespace minorctl::test {
namespace {

using PandaPose = SerialArm<7, 6, double>;

struct RunFigures {
  StepStatus worst = StepStatus::kOk;
  int samples = 0;
  double max_position_error_m = 0;
  double max_orientation_error_rad = 0;
  double final_position_error_m = 0;
  double peak_torque_Nm = 0;
  double smallest_minor = 1e300;    // over the run, of the kept 6 x 6 minors
  double smallest_final_minor = 0;  // at the last sample
  int sign_changes = 0;  // kept minors whose sign differs between the first and the last sample
};

Scenario<PandaPose> panda_line_scenario(double q135 = 0.0) {
  Scenario<PandaPose> sc;
  sc.arm = models::panda<6>();
  sc.q0_rad << q135, -0.3, q135, -2.2, q135, 2.0, 0.8;
  sc.accel_mps2 << 0, 0.3, 0, 0, 0, 0;  // 0.3 m in 2 s: a T^2 / 4 = 0.3
  sc.duration_s = 2.0;
  return sc;
}

RunFigures run(const Scenario<PandaPose>& sc, Method m, const std::string& start) {
  RunFigures f;
  PandaPose::Data d;
  Vec<double, 7> first_minors = Vec<double, 7>::Zero(), last_minors = Vec<double, 7>::Zero();
  f.worst = simulate(sc, m, [&](const Sample<PandaPose>& s) {
    ++f.samples;
    sc.arm.compute_frames(d, s.state.q_rad);
    const Vec<double, 6> e = sc.arm.task_error(d, s.input.target.position_m);
    f.max_position_error_m = std::max(f.max_position_error_m, e.head<3>().norm());
    f.max_orientation_error_rad = std::max(f.max_orientation_error_rad, e.tail<3>().norm());
    f.final_position_error_m = e.head<3>().norm();
    if (!is_fault(s.output.status))
      f.peak_torque_Nm = std::max(f.peak_torque_Nm, s.output.torque_Nm.norm());
    sc.arm.compute_kinematics(d, s.state.dq_radps);
    const auto minor = minors<double, 6, 7>(d.J, sc.arm.minor_mask());
    if (s.index == 0) first_minors = minor;
    last_minors = minor;
    f.smallest_final_minor = 1e300;
    for (int c = 0; c < 7; ++c) {
      f.smallest_minor = std::min(f.smallest_minor, std::abs(minor[c]));
      f.smallest_final_minor = std::min(f.smallest_final_minor, std::abs(minor[c]));
    }
    return true;
  });
  for (int c = 0; c < 7; ++c) f.sign_changes += (first_minors[c] * last_minors[c] < 0) ? 1 : 0;
  std::printf(
      "%-7s %-15s status %-17s samples %4d  max |e_p| %.3e m  max |e_o| %.3e rad  final |e_p| %.3e "
      "m  "
      "peak |tau| %.3g N m  smallest minor %.2e (at the end %.2e), %d sign changes\n",
      start.c_str(), to_string(m), to_string(f.worst), f.samples, f.max_position_error_m,
      f.max_orientation_error_rad, f.final_position_error_m, f.peak_torque_Nm, f.smallest_minor,
      f.smallest_final_minor, f.sign_changes);
  const std::string p = start + "_" + to_string(m);
  ::testing::Test::RecordProperty(p + "_status", to_string(f.worst));
  ::testing::Test::RecordProperty(p + "_max_position_error_m", sci(f.max_position_error_m));
  ::testing::Test::RecordProperty(p + "_max_orientation_error_rad",
                                  sci(f.max_orientation_error_rad));
  ::testing::Test::RecordProperty(p + "_peak_torque_Nm", sci(f.peak_torque_Nm));
  ::testing::Test::RecordProperty(p + "_smallest_minor", sci(f.smallest_minor));
  ::testing::Test::RecordProperty(p + "_sign_changes", f.sign_changes);
  return f;
}

// The start is not singular: J has full rank. It is planar, though (q1 = q3 = q5 = 0), so three of
// the seven kept minors are zero there; the non-planar start has none.
TEST(SerialArmClosedLoop, StartPoseIsNotSingular) {
  for (const double q135 : {0.0, 0.2}) {
    const auto sc = panda_line_scenario(q135);
    const Mat<double, 6, 7> J = sc.arm.jacobian(sc.q0_rad);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd{Eigen::MatrixXd(J)};
    EXPECT_GT(svd.singularValues()[5], 0.05) << q135;
    const auto d = minors<double, 6, 7>(J, sc.arm.minor_mask());
    for (int c = 0; c < 7; ++c) {
      if (q135 == 0.0 && c % 2 == 1) {
        EXPECT_LT(std::abs(d[c]), 1e-15)
            << "minor without joint " << 7 - c << " at the planar start";
      } else {
        EXPECT_GT(std::abs(d[c]), 1e-5) << "minor without joint " << 7 - c << ", q135 = " << q135;
      }
    }
    // The line's end point is 0.3 m from the start.
    EXPECT_NEAR((sc.path().end_m() - sc.path().at(0).position_m).norm(), 0.3, 1e-12);
  }
}

// The proposed law resolves the motion at the velocity level, open loop in the task (Eq. (6) has no
// task feedback; theta_d is the Euler integral of Eq. (8)), and the joint servo of Eq. (10) keeps the
// arm on theta_d. Its task error is that integral's lag, about one sample of the path velocity:
// v_max dt = 0.3 m/s * 2 ms = 6e-4 m at mid-path (measured 8.7e-4 m with the servo's lag). Asserted:
// 2e-3 m and 2e-3 rad (the orientation is held: only the lag's coupling turns it).
// Not asserted, observed: from the generic start three of the seven minors change sign on this line
// (smallest |minor| 5e-7), as they do under Khatib's law, and with kappa from 1e-3 up to 1e3 (tried
// off-line; at 1e3 the tracking error grows to 3e-2 m): with one degree of redundancy this path
// crosses the minors' zeros whatever the null-space term does.
TEST(SerialArmClosedLoop, ProposedLawTracksTheLineWithoutFault) {
  for (const double q135 : {0.0, 0.2}) {
    const auto f =
        run(panda_line_scenario(q135), Method::kProposed, q135 == 0.0 ? "planar" : "generic");
    EXPECT_FALSE(is_fault(f.worst)) << to_string(f.worst);
    EXPECT_EQ(f.samples, 1001);
    EXPECT_LT(f.max_position_error_m, 2e-3) << q135;
    EXPECT_LT(f.max_orientation_error_rad, 2e-3) << q135;
  }
}

// Khatib, Hollerbach-Suh and RDC close the loop in the task (K_p = 400 s^-2, K_v = 40 s^-1 on e and
// de). Observed: from the planar start all three track to 1.1e-5 m; from the generic start Khatib
// tracks to 1.5e-5 m, while Hollerbach-Suh (1.8e-3 m, 8.6e-3 rad, peak |tau| 279 N m) and RDC
// (1.6e-3 m, 6.9e-3 rad, peak |tau| 543 N m, above the Panda's 87 N m limits, which are off by
// default) track a hundred times worse where the path crosses minor zeros (the smallest minor reaches
// ~1e-7, four and five minors change sign). None diverges on this 2 s line and none faults. Asserted:
// what was observed, with a margin of about 3.
TEST(SerialArmClosedLoop, BaselinesTrackTheLineWithoutFault) {
  for (const double q135 : {0.0, 0.2}) {
    const auto sc = panda_line_scenario(q135);
    for (Method m : {Method::kKhatib, Method::kHollerbachSuh, Method::kRdc}) {
      const auto f = run(sc, m, q135 == 0.0 ? "planar" : "generic");
      EXPECT_FALSE(is_fault(f.worst)) << to_string(m) << ": " << to_string(f.worst);
      EXPECT_EQ(f.samples, 1001) << to_string(m);
      const bool loose = q135 != 0.0 && m != Method::kKhatib;
      EXPECT_LT(f.max_position_error_m, loose ? 5e-3 : 5e-5) << to_string(m) << " q135 = " << q135;
      EXPECT_LT(f.max_orientation_error_rad, loose ? 3e-2 : 1e-4)
          << to_string(m) << " q135 = " << q135;
      EXPECT_LT(f.peak_torque_Nm, loose ? 2e3 : 1e2) << to_string(m) << " q135 = " << q135;
    }
  }
}

}  // namespace
}  // namespace minorctl::test
