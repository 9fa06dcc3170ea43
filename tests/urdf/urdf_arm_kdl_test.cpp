// The run-time URDF route (minorctl/urdf/read_arm.hpp) against KDL read from the same file by
// kdl_parser (Debian's libkdl-parser-dev), which shares no code with this project's reading: its
// own URDF parse, its own segments (one per URDF joint, fixed ones included, each with its child
// link's inertia), where read_urdf_arm folds fixed joints into the moving ones and merges the
// welded links' inertias. On tests/urdf/arm7.urdf (continuous joints, rotated inertial frames, fixed
// joints in the middle and after the last moving joint, package:// meshes, a branch off the path),
// for 256 random states:
//   tool pose  ChainFkSolverPos_recursive                    vs compute_frames' tool pose
//   J          ChainJntToJacSolver (base frame, at the tip)  vs jacobian(q), M = 6 and M = 3
//   M          ChainDynParam::JntToMass                      vs mass_matrix(q)
//   bias       JntToCoriolis + JntToGravity                  vs bias_torque(q, dq)
// each to 1e-10 relative to the largest entry of the KDL quantity (the pose in m and rad).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <kdl/chain.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <memory>
#include <random>
#include <string>

#include "minorctl/urdf/read_arm.hpp"
#include "support/kdl_solvers.hpp"

namespace minorctl::test {
namespace {

constexpr int kStates = 256;
constexpr double kTolerance = 1e-10;

const std::string kUrdf = MINORCTL_TEST_URDF;  // tests/urdf/arm7.urdf
const char* const kBase = "world";
const char* const kTip = "tool_frame";

tools::ArmChoice read_test_arm() {
  tools::ArmChoice choice;
  choice.urdf = kUrdf;
  choice.base = kBase;
  choice.tip = kTip;
  std::string error;
  EXPECT_TRUE(choice.build(error)) << error;
  EXPECT_TRUE(tools::read_urdf_arm(choice, error)) << error;
  return choice;
}

template <typename A, typename B>
double relative_error(const A& a, const B& b) {
  const double scale = std::max(b.cwiseAbs().maxCoeff(), 1e-300);
  return (a - b).cwiseAbs().maxCoeff() / scale;
}

TEST(UrdfArmKdl, ReadsSevenMovingJointsWithTheFilesLimits) {
  const tools::ArmChoice arm = read_test_arm();
  const auto& j = arm.chain.joints;
  // Continuous joints 1, 3, 5, 7: no position limits, the file's effort and velocity.
  for (int i : {0, 2, 4, 6}) {
    EXPECT_TRUE(std::isinf(j[i].limits.q_min_rad) && j[i].limits.q_min_rad < 0) << i;
    EXPECT_TRUE(std::isinf(j[i].limits.q_max_rad) && j[i].limits.q_max_rad > 0) << i;
  }
  EXPECT_EQ(j[1].limits.q_min_rad, -2.41);
  EXPECT_EQ(j[3].limits.q_max_rad, 2.66);
  EXPECT_EQ(j[5].limits.q_max_rad, 2.23);
  EXPECT_EQ(j[0].limits.torque_max_Nm, 39);
  EXPECT_EQ(j[6].limits.torque_max_Nm, 9);
  EXPECT_EQ(j[6].limits.dq_max_radps, 1.22);
  // Every link that moves, the welded adapter and tool included; not the base, not the camera.
  double mass_kg = 0;
  for (const auto& joint : j) mass_kg += joint.link.mass_kg;
  EXPECT_NEAR(mass_kg, 1.3773 + 1.1636 + 1.1636 + 0.25 + 0.9302 + 0.6781 + 0.6781 + 0.5006 + 0.45,
              1e-12);
  // The tool point lies on joint 7's axis: each position minor with joint 7 is zero by structure.
  int left_out = 0;
  for (bool kept : arm.position_mask.kept) left_out += kept ? 0 : 1;
  EXPECT_EQ(left_out, 15);
}

TEST(UrdfArmKdl, KinematicsAndDynamicsMatchKdlParserAtRandomStates) {
  const tools::ArmChoice arm = read_test_arm();
  KDL::Tree tree;
  ASSERT_TRUE(kdl_parser::treeFromFile(kUrdf, tree));
  KDL::Chain chain;
  ASSERT_TRUE(tree.getChain(kBase, kTip, chain));
  ASSERT_EQ(chain.getNrOfJoints(), 7u);
  ASSERT_EQ(chain.getNrOfSegments(), 12u);  // 7 moving joints and 5 fixed ones on the path
  KdlSolvers<7> kdl(chain, KDL::Vector(0, 0, -9.81));
  SerialChain<7, double> c = arm.chain;
  c.gravity_mps2 = {0.0, 0.0, -9.81};
  const SerialArm<7, 6, double> pose(c, arm.pose_mask);
  const SerialArm<7, 3, double> position(c, arm.position_mask);

  std::mt19937 rng(2026u);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), speed(-2.0, 2.0);
  double worst_pose = 0, worst_j = 0, worst_m = 0, worst_bias = 0;
  for (int s = 0; s < kStates; ++s) {
    Vec<double, 7> q, dq;
    for (int i = 0; i < 7; ++i) {
      q[i] = angle(rng);
      dq[i] = speed(rng);
    }
    typename SerialArm<7, 6, double>::Data d;
    pose.compute_frames(d, q);
    Eigen::Matrix<double, 3, 4> T;
    T << d.R_tool, d.p_tool;
    const Eigen::Matrix<double, 3, 4> T_kdl = kdl.tool_pose(q);
    const double e_pose = (T - T_kdl).cwiseAbs().maxCoeff();
    EXPECT_LT(e_pose, kTolerance) << "tool pose, state " << s;
    EXPECT_LT((position.forward_kinematics(q) - T_kdl.col(3)).cwiseAbs().maxCoeff(), kTolerance);

    const Eigen::MatrixXd J_kdl = kdl.jacobian(q);
    const Mat<double, 6, 7> J6 = pose.jacobian(q);
    const Mat<double, 3, 7> J3 = position.jacobian(q);
    const double e_j =
        std::max(relative_error(J6, J_kdl), relative_error(J3, Eigen::MatrixXd(J_kdl.topRows(3))));
    EXPECT_LT(e_j, kTolerance) << "J, state " << s;

    const Eigen::MatrixXd M_kdl = kdl.mass(q);
    const double e_m = relative_error(pose.mass_matrix(q), M_kdl);
    EXPECT_LT(e_m, kTolerance) << "M, state " << s;

    const Eigen::VectorXd b_kdl = kdl.bias(q, dq);
    const double e_bias = relative_error(pose.bias_torque(q, dq), b_kdl);
    EXPECT_LT(e_bias, kTolerance) << "bias, state " << s;

    worst_pose = std::max(worst_pose, e_pose);
    worst_j = std::max(worst_j, e_j);
    worst_m = std::max(worst_m, e_m);
    worst_bias = std::max(worst_bias, e_bias);
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2e", worst_m);
  ::testing::Test::RecordProperty("max_relative_error_mass", buf);
  std::snprintf(buf, sizeof buf, "%.2e", worst_bias);
  ::testing::Test::RecordProperty("max_relative_error_bias", buf);
  std::printf(
      "worst errors against kdl_parser's KDL: tool pose %.2e, J %.2e, M %.2e, bias %.2e (relative "
      "but the pose)\n",
      worst_pose, worst_j, worst_m, worst_bias);
}

}  // namespace
}  // namespace minorctl::test
