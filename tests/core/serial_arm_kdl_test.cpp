// SerialArm against KDL (Debian's liborocos-kdl-dev 1.5), an independent implementation of the same
// rigid-body algorithms: the KDL::Chain is built from the same SerialChain parameters by
// tools/common's kdl_chain() (segments = joint at the joint frame, tip = the next joint's origin or
// the tool, inertia re-expressed in the tip frame), then for 256 random states per arm
//   M        ChainDynParam::JntToMass             vs SerialArm's CRBA (compute_dynamics)
//   C dq     ChainDynParam::JntToCoriolis         vs bias_torque(q, dq) - gravity_torque(q) (RNEA)
//   G        ChainDynParam::JntToGravity          vs gravity_torque(q)
//   J        ChainJntToJacSolver (base frame, reference point at the chain's tip = the tool point,
//            rows linear then angular)            vs jacobian(q) for M = 6 and its rows for M = 3
//   tool     ChainFkSolverPos_recursive           vs compute_frames' tool pose
// each to 1e-10 relative to the largest entry of the KDL quantity. Arms: the Panda, the iiwa 14 and a
// random chain with general (non-z) axes, rotated joint origins and tool, and products of inertia.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <kdl/chain.hpp>
#include <memory>
#include <random>
#include <string>

#include "minorctl/models/iiwa14.hpp"
#include "minorctl/models/panda.hpp"
#include "minorctl/tools/kdl_chain.hpp"
#include "spatial_test_support.hpp"
#include "support/kdl_solvers.hpp"

namespace minorctl::test {
namespace {

constexpr int kStates = 256;
constexpr double kTolerance = 1e-10;

// The KDL side: the chain built from the same SerialChain, and its solvers.
template <int N>
struct KdlArm : KdlSolvers<N> {
  explicit KdlArm(const SerialChain<N, double>& c)
      : KdlSolvers<N>(tools::kdl_chain<N>(c), tools::kdl_gravity<N>(c)) {}
};

struct Worst {
  double mass = 0, coriolis = 0, gravity = 0, jacobian6 = 0, jacobian3 = 0, tool = 0;
};

// Compares every quantity over kStates random states (q within the limits, dq in [-2, 2] rad/s).
template <int N>
Worst compare_with_kdl(const SerialChain<N, double>& chain, const MinorMask<N, 3>& mask3,
                       const MinorMask<N, 6>& mask6, unsigned seed) {
  const SerialArm<N, 6, double> pose(chain, mask6);
  const SerialArm<N, 3, double> position(chain, mask3);
  const auto kdl = std::make_unique<KdlArm<N>>(chain);
  EXPECT_EQ(kdl->joints(), static_cast<unsigned>(N));
  EXPECT_EQ(kdl->segments(), static_cast<unsigned>(N + 1));
  std::mt19937 rng(seed);
  Worst w;
  for (int s = 0; s < kStates; ++s) {
    const Vec<double, N> q = random_pose<N>(chain, rng);
    const Vec<double, N> dq = random_vector<N>(rng, -2.0, 2.0);

    const Eigen::MatrixXd M_kdl = kdl->mass(q);
    const Mat<double, N, N> M = pose.mass_matrix(q);
    EXPECT_TRUE(near_matrix(M, M_kdl, kTolerance, max_abs(M_kdl))) << "M, state " << s;
    w.mass = std::max(w.mass, relative_error(M, M_kdl));

    const Eigen::VectorXd G_kdl = kdl->gravity(q);
    const Vec<double, N> G = pose.gravity_torque(q);
    EXPECT_TRUE(near_matrix(G, G_kdl, kTolerance, max_abs(G_kdl))) << "G, state " << s;
    w.gravity = std::max(w.gravity, relative_error(G, G_kdl));

    // C dq = N(q, dq) - G(q); the difference cancels G, so its rounding also scales with |G|.
    const Eigen::VectorXd C_kdl = kdl->coriolis(q, dq);
    const Vec<double, N> C = pose.bias_torque(q, dq) - G;
    EXPECT_TRUE(near_matrix(C, C_kdl, kTolerance, std::max(max_abs(C_kdl), max_abs(G_kdl))))
        << "C dq, state " << s;
    w.coriolis = std::max(
        w.coriolis, max_abs(Eigen::VectorXd(C - C_kdl)) / std::max(max_abs(C_kdl), max_abs(G_kdl)));

    const Eigen::MatrixXd J_kdl = kdl->jacobian(q);
    const Mat<double, 6, N> J6 = pose.jacobian(q);
    EXPECT_TRUE(near_matrix(J6, J_kdl, kTolerance, max_abs(J_kdl))) << "J (M = 6), state " << s;
    w.jacobian6 = std::max(w.jacobian6, relative_error(J6, J_kdl));
    const Eigen::MatrixXd J_kdl3 = J_kdl.topRows(3);
    const Mat<double, 3, N> J3 = position.jacobian(q);
    EXPECT_TRUE(near_matrix(J3, J_kdl3, kTolerance, max_abs(J_kdl3))) << "J (M = 3), state " << s;
    w.jacobian3 = std::max(w.jacobian3, relative_error(J3, J_kdl3));

    typename SerialArm<N, 6, double>::Data d;
    pose.compute_frames(d, q);
    Eigen::Matrix<double, 3, 4> T;
    T << d.R_tool, d.p_tool;
    const Eigen::Matrix<double, 3, 4> T_kdl = kdl->tool_pose(q);
    EXPECT_TRUE(near_matrix(T, T_kdl, kTolerance)) << "tool pose, state " << s;
    w.tool = std::max(w.tool, max_abs(Eigen::Matrix<double, 3, 4>(T - T_kdl)));
    // The position task's coordinates are the tool point.
    EXPECT_TRUE(near_matrix(position.forward_kinematics(q), T_kdl.col(3), kTolerance))
        << "x (M = 3), state " << s;
  }
  return w;
}

void record(const Worst& w) {
  ::testing::Test::RecordProperty("max_relative_error_mass", sci(w.mass));
  ::testing::Test::RecordProperty("max_relative_error_coriolis", sci(w.coriolis));
  ::testing::Test::RecordProperty("max_relative_error_gravity", sci(w.gravity));
  ::testing::Test::RecordProperty("max_relative_error_jacobian_pose", sci(w.jacobian6));
  ::testing::Test::RecordProperty("max_relative_error_jacobian_position", sci(w.jacobian3));
  ::testing::Test::RecordProperty("max_abs_error_tool_pose", sci(w.tool));
  std::printf(
      "worst relative errors against KDL: M %.2e, C dq %.2e, G %.2e, J(6) %.2e, J(3) %.2e, tool "
      "%.2e\n",
      w.mass, w.coriolis, w.gravity, w.jacobian6, w.jacobian3, w.tool);
}

TEST(SerialArmKdl, PandaMatchesKdlMassCoriolisGravityAndJacobian) {
  record(compare_with_kdl<7>(models::panda_chain<double>(), models::panda_minor_mask<3>(),
                             models::panda_minor_mask<6>(), 2024u));
}

TEST(SerialArmKdl, Iiwa14MatchesKdlMassCoriolisGravityAndJacobian) {
  record(compare_with_kdl<7>(models::iiwa14_chain<double>(), models::iiwa14_minor_mask<3>(),
                             models::iiwa14_minor_mask<6>(), 2025u));
}

// General axes (SerialArm's Rodrigues branch, KDL's RotAxis joints), rotated origins and tool, full
// inertia tensors, gravity off the z axis: what the two shipped arms leave untested.
TEST(SerialArmKdl, RandomChainWithGeneralAxesMatchesKdl) {
  std::mt19937 rng(99u);
  Worst worst;
  for (int trial = 0; trial < 4; ++trial) {
    const SerialChain<7, double> chain = random_chain<7>(rng);
    const Worst w = compare_with_kdl<7>(chain, MinorMask<7, 3>::all(), MinorMask<7, 6>::all(),
                                        3000u + static_cast<unsigned>(trial));
    worst.mass = std::max(worst.mass, w.mass);
    worst.coriolis = std::max(worst.coriolis, w.coriolis);
    worst.gravity = std::max(worst.gravity, w.gravity);
    worst.jacobian6 = std::max(worst.jacobian6, w.jacobian6);
    worst.jacobian3 = std::max(worst.jacobian3, w.jacobian3);
    worst.tool = std::max(worst.tool, w.tool);
  }
  record(worst);
}

// The comparison can fail: KDL sees a change of one inertia parameter that SerialArm does not.
TEST(SerialArmKdl, DetectsAChangedInertiaParameter) {
  SerialChain<7, double> changed = models::panda_chain<double>();
  changed.joints[3].link.com_m[1] += 0.01;
  const auto arm = models::panda<6>();
  KdlArm<7> kdl(changed);
  const Vec<double, 7> q = models::panda_ready_pose<double>();
  const Eigen::MatrixXd M_kdl = kdl.mass(q);
  EXPECT_FALSE(near_matrix(arm.mass_matrix(q), M_kdl, kTolerance, max_abs(M_kdl)));
}

}  // namespace
}  // namespace minorctl::test
