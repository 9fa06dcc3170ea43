// PlanarArm kinematics against central finite differences: J of forward_kinematics, each
// dJ/dtheta_k of jacobian, and Jdot dtheta of d/dh J(theta + h dtheta) dtheta, for N = 3, 4, 7, random
// link parameters (with lateral centre-of-mass offsets), random states, in double and float.
//
// The references are always computed in double (from the double instantiation, or from the
// test's own kinematics), on parameters and states rounded to the scalar under test, so the float
// case measures only the float evaluation error.
// Tolerances: double central differences with h = 1e-6 have truncation h^2 |f'''| / 6 ~ 1e-12 L and
// rounding ~ 1e-16 L / h = 1e-10 L (L the reach), hence 1e-8 L. Float evaluates the absolute angles
// phi_i (up to ~20 rad for N = 7) with an absolute error of a few ulp(20) ~ 4e-6 and sums N terms,
// so coefficients of size L carry errors of a few 1e-7 L: hence 5e-6 L (measured: below 2e-7 L;
// the double figures are measured at ~3e-10 L).
#include <gtest/gtest.h>

#include <random>

#include "core_test_support.hpp"
#include "minorctl/core/planar_arm.hpp"

namespace minorctl::test {
namespace {

template <typename Case>
class PlanarArmKinematics : public ::testing::Test {
 protected:
  static constexpr int kN = Case::N;
  using ScalarT = typename Case::Scalar;
  using ArmT = PlanarArm<kN, ScalarT>;
  using ArmD = PlanarArm<kN, double>;
  using VecD = Vec<double, kN>;

  static double tolerance() { return std::is_same_v<ScalarT, float> ? 5e-6 : 1e-8; }

  static double reach(const ArmD& arm) {
    double L = 0;
    for (const auto& l : arm.links) L += l.length_m;
    return L;
  }

  std::mt19937 rng_{20260517u + static_cast<unsigned>(kN)};
};

using Cases = ::testing::Types<ArmCase<3, double>, ArmCase<4, double>, ArmCase<7, double>,
                               ArmCase<3, float>, ArmCase<4, float>, ArmCase<7, float>>;
TYPED_TEST_SUITE(PlanarArmKinematics, Cases);

TYPED_TEST(PlanarArmKinematics, ForwardKinematicsIsTheLastJointPosition) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int N = TypeParam::N;
  for (int trial = 0; trial < 20; ++trial) {
    const auto arm_d = representable<Scalar>(random_arm<N>(this->rng_));
    const auto arm = cast_arm<Scalar>(arm_d);
    const Vec<double, N> q = representable<Scalar>(random_vector<N>(this->rng_, -3.2, 3.2));
    const Eigen::Vector2d ref = joint_positions<N>(arm_d, q)[N];
    EXPECT_TRUE(near_matrix(arm.forward_kinematics(q.template cast<Scalar>()), ref,
                            this->tolerance(), this->reach(arm_d)));
  }
}

TYPED_TEST(PlanarArmKinematics, JacobianMatchesFiniteDifferencesOfForwardKinematics) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int N = TypeParam::N;
  const double h = 1e-6;
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const auto arm_d = representable<Scalar>(random_arm<N>(this->rng_));
    const auto arm = cast_arm<Scalar>(arm_d);
    const Vec<double, N> q = representable<Scalar>(random_vector<N>(this->rng_, -3.2, 3.2));
    Eigen::MatrixXd fd(2, N);
    for (int k = 0; k < N; ++k) {
      const Vec<double, N> e = h * Vec<double, N>::Unit(k);
      fd.col(k) = (arm_d.forward_kinematics(q + e) - arm_d.forward_kinematics(q - e)) / (2 * h);
    }
    const auto J = arm.jacobian(q.template cast<Scalar>());
    EXPECT_TRUE(near_matrix(J, fd, this->tolerance(), this->reach(arm_d)));
    worst = std::max(worst, max_abs(J.template cast<double>() - fd) / this->reach(arm_d));
  }
  this->RecordProperty("max_relative_error", sci(worst));
}

TYPED_TEST(PlanarArmKinematics, JacobianPartialsMatchFiniteDifferencesOfJacobian) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int N = TypeParam::N;
  const double h = 1e-6;
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const auto arm_d = representable<Scalar>(random_arm<N>(this->rng_));
    const auto arm = cast_arm<Scalar>(arm_d);
    const Vec<double, N> q = representable<Scalar>(random_vector<N>(this->rng_, -3.2, 3.2));
    const auto dJ = arm.jacobian_partials(q.template cast<Scalar>());
    for (int k = 0; k < N; ++k) {
      const Vec<double, N> e = h * Vec<double, N>::Unit(k);
      const Eigen::MatrixXd fd = (arm_d.jacobian(q + e) - arm_d.jacobian(q - e)) / (2 * h);
      EXPECT_TRUE(near_matrix(dJ[k], fd, this->tolerance(), this->reach(arm_d))) << "k = " << k;
      worst = std::max(worst, max_abs(dJ[k].template cast<double>() - fd) / this->reach(arm_d));
    }
  }
  this->RecordProperty("max_relative_error", sci(worst));
}

TYPED_TEST(PlanarArmKinematics, JacobianDotTimesVelocityMatchesDerivativeAlongTheMotion) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int N = TypeParam::N;
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const auto arm_d = representable<Scalar>(random_arm<N>(this->rng_));
    const auto arm = cast_arm<Scalar>(arm_d);
    const Vec<double, N> q = representable<Scalar>(random_vector<N>(this->rng_, -3.2, 3.2));
    const Vec<double, N> dq = representable<Scalar>(random_vector<N>(this->rng_, -2.0, 2.0));
    // d/dh [J(theta + h dtheta) dtheta] at h = 0 = sum_k dJ/dtheta_k dtheta_k dtheta = Jdot dtheta.
    const Eigen::Vector2d fd =
        (arm_d.jacobian(q + h * dq) * dq - arm_d.jacobian(q - h * dq) * dq) / (2 * h);
    const auto a = arm.jacobian_dot_qdot(q.template cast<Scalar>(), dq.template cast<Scalar>());
    EXPECT_TRUE(near_matrix(a, fd, this->tolerance(), this->reach(arm_d) * dq.squaredNorm()));
    // Second route: the end-effector acceleration with zero joint acceleration is the second
    // derivative of x(theta + s dtheta) in s.
    const double h2 = 1e-4;
    const Eigen::Vector2d fd2 =
        (arm_d.forward_kinematics(q + h2 * dq) - 2 * arm_d.forward_kinematics(q) +
         arm_d.forward_kinematics(q - h2 * dq)) /
        (h2 * h2);
    EXPECT_TRUE(near_matrix(a, fd2, std::max(this->tolerance(), 1e-6),
                            this->reach(arm_d) * dq.squaredNorm()));
  }
}

}  // namespace
}  // namespace minorctl::test
