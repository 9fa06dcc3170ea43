// The URDF route gives the shipped models back: the headers minorctl-model generates at build time
// from models/urdf/panda.urdf and iiwa14.urdf (panda_urdf.hpp, iiwa14_urdf.hpp in the build tree)
// against lib/include/minorctl/models/panda.hpp and iiwa14.hpp. Every field of the chains within
// 1e-12 (the URDF's rpy go through urdfdom's quaternion, the shipped ones through constexpr sin
// and cos), the masks exactly, and FK, J, M, N and G at random poses within 1e-12.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "minorctl/models/iiwa14.hpp"
#include "minorctl/models/iiwa14_urdf.hpp"
#include "minorctl/models/panda.hpp"
#include "minorctl/models/panda_urdf.hpp"

namespace minorctl::test {
namespace {

constexpr double kTol = 1e-12;

// The generated headers are constexpr like the shipped ones, in double and in float.
constexpr auto kPandaUrdf = models::panda_urdf_chain<double>();
constexpr auto kIiwaUrdf = models::iiwa14_urdf_chain<float>();
static_assert(kPandaUrdf.joints.size() == 7 && kIiwaUrdf.joints.size() == 7);
static_assert(models::panda_urdf_minor_mask<3>() == models::panda_minor_mask<3>());

template <std::size_t K>
void expect_near(const std::array<double, K>& generated, const std::array<double, K>& shipped,
                 const std::string& what) {
  for (std::size_t i = 0; i < K; ++i) {
    EXPECT_NEAR(generated[i], shipped[i], kTol) << what << "[" << i << "]";
  }
}

template <int N>
void expect_chains_equal(const SerialChain<N, double>& gen, const SerialChain<N, double>& ship) {
  for (int i = 0; i < N; ++i) {
    const std::string j = "joint " + std::to_string(i + 1) + " ";
    const auto& a = gen.joints[i];
    const auto& b = ship.joints[i];
    expect_near(a.origin.R, b.origin.R, j + "origin.R");
    expect_near(a.origin.p, b.origin.p, j + "origin.p");
    expect_near(a.axis, b.axis, j + "axis");
    EXPECT_NEAR(a.link.mass_kg, b.link.mass_kg, kTol) << j << "mass_kg";
    expect_near(a.link.com_m, b.link.com_m, j + "com_m");
    expect_near(a.link.inertia_kgm2, b.link.inertia_kgm2, j + "inertia_kgm2");
    EXPECT_NEAR(a.limits.q_min_rad, b.limits.q_min_rad, kTol) << j << "q_min_rad";
    EXPECT_NEAR(a.limits.q_max_rad, b.limits.q_max_rad, kTol) << j << "q_max_rad";
    EXPECT_NEAR(a.limits.dq_max_radps, b.limits.dq_max_radps, kTol) << j << "dq_max_radps";
    EXPECT_NEAR(a.limits.torque_max_Nm, b.limits.torque_max_Nm, kTol) << j << "torque_max_Nm";
  }
  expect_near(gen.tool.R, ship.tool.R, "tool.R");
  expect_near(gen.tool.p, ship.tool.p, "tool.p");
  expect_near(gen.gravity_mps2, ship.gravity_mps2, "gravity_mps2");
}

template <typename Derived1, typename Derived2>
void expect_matrix_near(const Eigen::MatrixBase<Derived1>& a, const Eigen::MatrixBase<Derived2>& b,
                        double tol, const std::string& what) {
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.cols(), b.cols());
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), tol) << what << "\ngenerated:\n"
                                                << a << "\nshipped:\n"
                                                << b;
}

// The same quantities at 50 random states within the shipped joint limits.
template <int N, int M>
void expect_same_arm(const SerialArm<N, M>& gen, const SerialArm<N, M>& ship, unsigned seed) {
  std::mt19937 rng(seed);
  for (int pose = 0; pose < 50; ++pose) {
    Vec<double, N> q, dq;
    for (int j = 0; j < N; ++j) {
      const auto& lim = ship.chain.joints[j].limits;
      q[j] = std::uniform_real_distribution<double>(lim.q_min_rad, lim.q_max_rad)(rng);
      dq[j] = std::uniform_real_distribution<double>(-lim.dq_max_radps, lim.dq_max_radps)(rng);
    }
    typename SerialArm<N, M>::Data a, b;
    gen.compute_frames(a, q);
    ship.compute_frames(b, q);
    gen.compute_kinematics(a, dq);
    ship.compute_kinematics(b, dq);
    gen.compute_dynamics(a, dq);
    ship.compute_dynamics(b, dq);
    const std::string at = " at pose " + std::to_string(pose);
    expect_matrix_near(a.p_tool, b.p_tool, kTol, "tool position" + at);
    expect_matrix_near(a.R_tool, b.R_tool, kTol, "tool rotation" + at);
    expect_matrix_near(a.J, b.J, kTol, "J" + at);
    expect_matrix_near(a.mass, b.mass, kTol, "M" + at);
    // N and G are torques of tens of N m: the same 1e-12 relative to their size.
    const double scale = std::max(1.0, b.bias_Nm.cwiseAbs().maxCoeff());
    expect_matrix_near(a.bias_Nm, b.bias_Nm, kTol * scale, "N" + at);
    expect_matrix_near(gen.gravity_torque(a), ship.gravity_torque(b), kTol * scale, "G" + at);
  }
}

TEST(GeneratedModelHeader, PandaChainEqualsShippedChain) {
  expect_chains_equal<7>(models::panda_urdf_chain(), models::panda_chain());
}

TEST(GeneratedModelHeader, IiwaChainEqualsShippedChain) {
  expect_chains_equal<7>(models::iiwa14_urdf_chain(), models::iiwa14_chain());
}

TEST(GeneratedModelHeader, PandaMasksEqualShippedMasks) {
  EXPECT_EQ(models::panda_urdf_minor_mask<3>(), models::panda_minor_mask<3>());
  EXPECT_EQ(models::panda_urdf_minor_mask<6>(), models::panda_minor_mask<6>());
  EXPECT_EQ(models::panda_urdf<3>().minor_mask(), models::panda<3>().minor_mask());
}

TEST(GeneratedModelHeader, IiwaMasksEqualShippedMasks) {
  EXPECT_EQ(models::iiwa14_urdf_minor_mask<3>(), models::iiwa14_minor_mask<3>());
  EXPECT_EQ(models::iiwa14_urdf_minor_mask<6>(), models::iiwa14_minor_mask<6>());
  EXPECT_EQ(models::iiwa14_urdf<6>().minor_mask(), models::iiwa14<6>().minor_mask());
}

TEST(GeneratedModelHeader, PandaKinematicsAndDynamicsEqualShippedModel) {
  expect_same_arm<7, 6>(models::panda_urdf<6>(), models::panda<6>(), 11);
  expect_same_arm<7, 3>(models::panda_urdf<3>(), models::panda<3>(), 12);
}

TEST(GeneratedModelHeader, IiwaKinematicsAndDynamicsEqualShippedModel) {
  expect_same_arm<7, 6>(models::iiwa14_urdf<6>(), models::iiwa14<6>(), 21);
  expect_same_arm<7, 3>(models::iiwa14_urdf<3>(), models::iiwa14<3>(), 22);
}

// The float instantiation of a generated header works as the shipped one does.
TEST(GeneratedModelHeader, FloatModelAgreesWithDouble) {
  const auto gen = models::iiwa14_urdf<6, float>();
  const auto ship = models::iiwa14<6, float>();
  Vec<float, 7> q;
  q << 0.3f, -0.7f, 1.1f, 1.2f, -0.4f, 0.9f, -1.3f;
  EXPECT_LE((gen.jacobian(q) - ship.jacobian(q)).cwiseAbs().maxCoeff(), 1e-4f);
  EXPECT_LE((gen.mass_matrix(q) - ship.mass_matrix(q)).cwiseAbs().maxCoeff(), 1e-4f);
}

}  // namespace
}  // namespace minorctl::test
