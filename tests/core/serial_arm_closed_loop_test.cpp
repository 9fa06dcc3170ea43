// The four laws in closed loop on the Panda's pose task (M = 6): a smoke test of the spatial core as
// the laws use it (SerialArm's frames, J, dJ, Jdot dq, M, N, the pose task error, the minor measure
// over the model's mask, RK4 on the same model). The task: a straight 0.3 m line along the base's y
// axis in 2 s (the paper's bang-bang acceleration profile, a = 0.3 m/s^2), orientation held, from the
// non-singular start q0 = (0, -0.3, 0, -2.2, 0, 2.0, 0.8), period 2 ms, the default gains.
// The figures measured are printed and recorded; the bounds asserted are in the test.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "core_test_support.hpp"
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
  double smallest_minor = 1e300;  // over the run, of the kept 6 x 6 minors
};

Scenario<PandaPose> panda_line_scenario() {
  Scenario<PandaPose> sc;
  sc.arm = models::panda<6>();
  sc.q0_rad << 0, -0.3, 0, -2.2, 0, 2.0, 0.8;
  sc.accel_mps2 << 0, 0.3, 0, 0, 0, 0;  // 0.3 m in 2 s: a T^2 / 4 = 0.3
  sc.duration_s = 2.0;
  return sc;
}

RunFigures run(const Scenario<PandaPose>& sc, Method m) {
  RunFigures f;
  PandaPose::Data d;
  f.worst = simulate(sc, m, [&](const Sample<PandaPose>& s) {
    ++f.samples;
    sc.arm.compute_frames(d, s.state.q_rad);
    const Vec<double, 6> e = sc.arm.task_error(d, s.input.target.position_m);
    f.max_position_error_m = std::max(f.max_position_error_m, e.head<3>().norm());
    f.max_orientation_error_rad = std::max(f.max_orientation_error_rad, e.tail<3>().norm());
    f.final_position_error_m = e.head<3>().norm();
    if (!is_fault(s.output.status)) f.peak_torque_Nm = std::max(f.peak_torque_Nm, s.output.torque_Nm.norm());
    sc.arm.compute_kinematics(d, s.state.dq_radps);
    const auto minor = minors<double, 6, 7>(d.J, sc.arm.minor_mask());
    for (int c = 0; c < 7; ++c) f.smallest_minor = std::min(f.smallest_minor, std::abs(minor[c]));
    return true;
  });
  std::printf("%-15s status %-17s samples %4d  max |e_p| %.3e m  max |e_o| %.3e rad  final |e_p| %.3e m  "
              "peak |tau| %.3g N m  smallest minor %.2e\n",
              to_string(m), to_string(f.worst), f.samples, f.max_position_error_m, f.max_orientation_error_rad,
              f.final_position_error_m, f.peak_torque_Nm, f.smallest_minor);
  const std::string p = to_string(m);
  ::testing::Test::RecordProperty(p + "_status", to_string(f.worst));
  ::testing::Test::RecordProperty(p + "_max_position_error_m", sci(f.max_position_error_m));
  ::testing::Test::RecordProperty(p + "_max_orientation_error_rad", sci(f.max_orientation_error_rad));
  ::testing::Test::RecordProperty(p + "_peak_torque_Nm", sci(f.peak_torque_Nm));
  return f;
}

TEST(SerialArmClosedLoop, StartPoseIsNotSingular) {
  const auto sc = panda_line_scenario();
  const Mat<double, 6, 7> J = sc.arm.jacobian(sc.q0_rad);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd{Eigen::MatrixXd(J)};
  EXPECT_GT(svd.singularValues()[5], 0.05);
  const auto d = minors<double, 6, 7>(J, sc.arm.minor_mask());
  for (int c = 0; c < 7; ++c) EXPECT_GT(std::abs(d[c]), 1e-5) << c;
  // The whole line stays within reach: the end point is 0.3 m from the start.
  EXPECT_NEAR((sc.path().end_m() - sc.path().at(0).position_m).norm(), 0.3, 1e-12);
}

// The proposed law resolves the motion at the velocity level, open loop in the task (Eq. (6) has no
// task feedback; theta_d is the Euler integral of Eq. (8)), and the joint servo of Eq. (10) keeps the
// arm on theta_d. Its task error is the drift of that integral: O(dt) per unit of path.
TEST(SerialArmClosedLoop, ProposedLawTracksTheLineWithoutFault) {
  const auto f = run(panda_line_scenario(), Method::kProposed);
  EXPECT_FALSE(is_fault(f.worst)) << to_string(f.worst);
  EXPECT_EQ(f.samples, 1001);
  EXPECT_LT(f.max_position_error_m, 5e-3);
  EXPECT_LT(f.max_orientation_error_rad, 2e-2);
}

// Khatib, Hollerbach-Suh and RDC close the loop in the task (K_p e, K_v de). What each does here is
// recorded; the bounds are the observed behaviour with a margin (see the report of the test run).
TEST(SerialArmClosedLoop, BaselinesRunOnThePoseTask) {
  const auto sc = panda_line_scenario();
  for (Method m : {Method::kKhatib, Method::kHollerbachSuh, Method::kRdc}) {
    const auto f = run(sc, m);
    EXPECT_FALSE(is_fault(f.worst)) << to_string(m) << ": " << to_string(f.worst);
    EXPECT_LT(f.max_position_error_m, 5e-3) << to_string(m);
  }
}

}  // namespace
}  // namespace minorctl::test
