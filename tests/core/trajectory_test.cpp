// The task's trajectories (minorctl/core/trajectory.hpp): the paper's line against its closed
// form and its own finite differences, and the line forth and back against two such lines.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "core_test_support.hpp"
#include "minorctl/core/trajectory.hpp"

namespace minorctl::test {
namespace {

TEST(StraightLineTrajectory, StartsAndEndsAtRestAlongAStraightLineWithBangBangAcceleration) {
  const Eigen::Vector2d start(-0.9, 1.2), a(1.4, -1.1);
  const double T = 3.0, half = T / 2;
  const StraightLineTrajectory<double, 2> path(start, a, T);
  const auto at = [&](double t) { return path.at(t); };
  EXPECT_EQ(at(0).position_m, start);
  EXPECT_EQ(at(0).velocity_mps, Eigen::Vector2d::Zero());
  EXPECT_EQ(at(-1).position_m, start);
  EXPECT_TRUE(
      near_matrix(at(T).position_m, start + a * T * T / 4, 1e-15, 10));  // end = start + a T^2 / 4
  EXPECT_TRUE(near_matrix(path.end_m(), start + a * T * T / 4, 1e-15, 10));
  EXPECT_EQ(at(T).velocity_mps, Eigen::Vector2d::Zero());
  EXPECT_EQ(at(T + 1).position_m, at(T).position_m);
  EXPECT_EQ(at(T + 1).velocity_mps, Eigen::Vector2d::Zero());
  // Continuity of position and velocity at the switch and at both ends.
  for (const double tc : {0.0, half, T}) {
    const double e = 1e-9;
    EXPECT_TRUE(near_matrix(at(tc - e).position_m, at(tc + e).position_m, 1e-8)) << "t = " << tc;
    EXPECT_TRUE(near_matrix(at(tc - e).velocity_mps, at(tc + e).velocity_mps, 1e-8))
        << "t = " << tc;
  }
  const Eigen::Vector2d u = a.normalized();
  for (int i = 1; i < 300; ++i) {
    const double t = i * 0.01;
    if (std::abs(t - half) < 1e-9) continue;
    const auto x = at(t);
    // Acceleration +a then -a; velocity and acceleration are the derivatives of the position.
    EXPECT_EQ(x.acceleration_mps2, t < half ? a : Eigen::Vector2d(-a)) << "t = " << t;
    const double h = 1e-5;
    EXPECT_TRUE(
        near_matrix((at(t + h).position_m - at(t - h).position_m) / (2 * h), x.velocity_mps, 1e-8));
    EXPECT_TRUE(near_matrix((at(t + h).velocity_mps - at(t - h).velocity_mps) / (2 * h),
                            x.acceleration_mps2, 1e-7));
    // Collinear: every point lies on the line through the start along a, moving forward.
    const Eigen::Vector2d d = x.position_m - start;
    EXPECT_NEAR(d.x() * u.y() - d.y() * u.x(), 0.0, 1e-12) << "t = " << t;
    EXPECT_GT(d.dot(u), 0.0);
    EXPECT_GE(x.velocity_mps.dot(u), 0.0);
  }
}

// Pass k of the back-and-forth path equals, at every sample, the paper's line from the start
// (k even) or from the end with the opposite acceleration (k odd), built independently here; it
// is at rest at every turn and holds the last end after the last pass.
TEST(BackAndForthTrajectory, EachPassIsTheLineForthOrBackAndItRestsAtEveryTurn) {
  const Eigen::Vector2d start(-0.9, 1.2), a(1.4, -1.1);
  const double T = 3.0;
  const StraightLineTrajectory<double, 2> forth(start, a, T);
  const StraightLineTrajectory<double, 2> back(start + a * T * T / 4, -a, T);
  constexpr int kPasses = 5;
  const BackAndForthTrajectory<double, 2> path(forth, kPasses);
  EXPECT_EQ(path.duration_s(), kPasses * T);
  for (int i = 0; i < kPasses * 300; ++i) {
    const double t = i * 0.01;
    const int k = static_cast<int>(t / T);
    const double local = t - k * T;
    const auto want = (k % 2 == 0 ? forth : back).at(local);
    const auto got = path.at(t);
    ASSERT_TRUE(near_matrix(got.position_m, want.position_m, 1e-12, 10)) << "t = " << t;
    ASSERT_TRUE(near_matrix(got.velocity_mps, want.velocity_mps, 1e-12, 10)) << "t = " << t;
  }
  for (int k = 0; k <= kPasses; ++k) {
    const auto turn = path.at(k * T);
    EXPECT_TRUE(near_matrix(turn.velocity_mps, Eigen::Vector2d::Zero(), 1e-12)) << "turn " << k;
    EXPECT_TRUE(near_matrix(turn.position_m, k % 2 == 0 ? start : forth.end_m(), 1e-12, 10))
        << "turn " << k;
  }
  // Odd passes: the end is reached after the last pass, and held.
  EXPECT_TRUE(near_matrix(path.at(kPasses * T + 7).position_m, forth.end_m(), 1e-12, 10));
  EXPECT_EQ(path.at(kPasses * T + 7).velocity_mps, Eigen::Vector2d::Zero());
  EXPECT_EQ(path.at(-1).position_m, start);
  // One pass is the line itself.
  const BackAndForthTrajectory<double, 2> once(forth, 1);
  for (const double t : {0.0, 0.7, 1.5, 2.9, 3.0, 9.0})
    EXPECT_EQ(once.at(t).position_m, forth.at(t).position_m) << t;
}

}  // namespace
}  // namespace minorctl::test
