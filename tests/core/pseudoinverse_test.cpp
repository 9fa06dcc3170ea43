// Pseudoinverses, the null-space projector and the null-space basis, against dynamic-size Eigen
// (JacobiSVD, full inverses) and the defining identities, for N = 3, 4, 6 in double and float.
//
// Float tolerances: the random states keep sigma_min(J) >= 0.1 L, so cond(J) <= ~50 and the identities
// hold to cond * a few float eps ~ 1e-5; 1e-4 asserted (relative to the size of the quantity).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "core_test_support.hpp"
#include "minorctl/core/minors.hpp"
#include "minorctl/core/planar_arm.hpp"
#include "minorctl/core/pseudoinverse.hpp"

namespace minorctl::test {
namespace {

template <typename Case>
class PseudoInverseTest : public ::testing::Test {
 protected:
  static constexpr int kN = Case::N;
  using ScalarT = typename Case::Scalar;
  static double tolerance() { return std::is_same_v<ScalarT, float> ? 1e-4 : 1e-11; }
  std::mt19937 rng_{31u + static_cast<unsigned>(kN)};

  struct State {
    PlanarArm<kN, double> arm_d;
    PlanarArm<kN, ScalarT> arm;
    Vec<double, kN> q;
    Eigen::MatrixXd J;  // double, from the double instantiation
  };
  // A random arm and state with sigma_min(J) >= 0.1 L (L the mean link length).
  State random_state() {
    for (;;) {
      State s;
      s.arm_d = representable<ScalarT>(random_arm<kN>(rng_));
      s.arm = cast_arm<ScalarT>(s.arm_d);
      s.q = representable<ScalarT>(random_vector<kN>(rng_, -3.2, 3.2));
      s.J = s.arm_d.jacobian(s.q);
      double L = 0;
      for (const auto& l : s.arm_d.links) L += l.length_m / kN;
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(s.J);
      if (svd.singularValues()[1] >= 0.1 * L) return s;
    }
  }
};

using Cases = ::testing::Types<ArmCase<3, double>, ArmCase<4, double>, ArmCase<6, double>, ArmCase<3, float>,
                               ArmCase<4, float>, ArmCase<6, float>>;
TYPED_TEST_SUITE(PseudoInverseTest, Cases);

TYPED_TEST(PseudoInverseTest, RightInverseMatchesSvdPseudoInverse) {
  using Scalar = typename TypeParam::Scalar;
  for (int trial = 0; trial < 20; ++trial) {
    const auto s = this->random_state();
    const auto J = s.arm.jacobian(s.q.template cast<Scalar>());
    const auto p = pseudo_inverse(J);
    EXPECT_FALSE(p.damped);
    const Eigen::MatrixXd ref = s.J.completeOrthogonalDecomposition().pseudoInverse();
    EXPECT_TRUE(near_matrix(p.matrix, ref, this->tolerance(), max_abs(ref)));
    EXPECT_TRUE(near_matrix(J * p.matrix, Eigen::Matrix2d::Identity(), this->tolerance()));  // J J^+ = I
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(s.J);
    EXPECT_NEAR(static_cast<double>(p.sigma_min), svd.singularValues()[1], this->tolerance() * 10);
  }
}

TYPED_TEST(PseudoInverseTest, ProjectorIsIdempotentSymmetricAndAnnihilatedByJacobian) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int N = TypeParam::N;
  for (int trial = 0; trial < 20; ++trial) {
    const auto s = this->random_state();
    const auto J = s.arm.jacobian(s.q.template cast<Scalar>());
    const Mat<Scalar, N, N> P = null_space_projector(J, pseudo_inverse(J).matrix);
    EXPECT_TRUE(near_matrix(P * P, P, this->tolerance()));
    EXPECT_TRUE(near_matrix(P, P.transpose(), this->tolerance()));
    EXPECT_TRUE(near_matrix(J * P, Eigen::MatrixXd::Zero(2, N), this->tolerance(), max_abs(s.J)));
    // Rank N - M: the trace of an orthogonal projector is its rank.
    EXPECT_NEAR(static_cast<double>(P.trace()), N - 2, this->tolerance() * N);
  }
}

// Eq. (2) directly, in dynamic size: M^-1 J^T (J M^-1 J^T)^-1.
TYPED_TEST(PseudoInverseTest, InertiaWeightedInverseMatchesEquation2) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int N = TypeParam::N;
  for (int trial = 0; trial < 20; ++trial) {
    const auto s = this->random_state();
    const Vec<Scalar, N> q = s.q.template cast<Scalar>();
    const auto J = s.arm.jacobian(q);
    const auto mass = s.arm.mass_matrix(q);
    const auto p = inertia_weighted_pseudo_inverse(J, mass);
    EXPECT_FALSE(p.damped);
    const Eigen::MatrixXd Md = s.arm_d.mass_matrix(s.q);
    const Eigen::MatrixXd Minv = Md.inverse();
    const Eigen::MatrixXd ref = Minv * s.J.transpose() * (s.J * Minv * s.J.transpose()).inverse();
    // M can be ill-conditioned for random links; relative to the size of the result.
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Md);
    const double cond = es.eigenvalues()[N - 1] / es.eigenvalues()[0];
    EXPECT_TRUE(near_matrix(p.matrix, ref, this->tolerance() * std::max(1.0, cond / 100), max_abs(ref)));
    EXPECT_TRUE(near_matrix(J * p.matrix, Eigen::Matrix2d::Identity(), this->tolerance() * std::max(1.0, cond / 100)));
    // It minimises the kinetic energy among the solutions of J dq = dx: M J_M^+ is orthogonal to
    // the null space of J.
    const Eigen::MatrixXd Z = s.J.fullPivLu().kernel();
    EXPECT_TRUE(near_matrix(Z.transpose() * Md * p.matrix.template cast<double>(),
                            Eigen::MatrixXd::Zero(N - 2, 2), this->tolerance() * std::max(1.0, cond / 10), max_abs(Md) * max_abs(ref)));
  }
}

TYPED_TEST(PseudoInverseTest, NullSpaceBasisIsOrthonormalAndAnnihilatedByJacobian) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int N = TypeParam::N;
  for (int trial = 0; trial < 20; ++trial) {
    const auto s = this->random_state();
    const auto J = s.arm.jacobian(s.q.template cast<Scalar>());
    const Mat<Scalar, N, N - 2> Z = null_space_basis(J);
    EXPECT_TRUE(near_matrix(Z.transpose() * Z, Eigen::MatrixXd::Identity(N - 2, N - 2), this->tolerance()));
    EXPECT_TRUE(near_matrix(J * Z, Eigen::MatrixXd::Zero(2, N - 2), this->tolerance(), max_abs(s.J)));
    // Z Z^T is the projector I - J^+ J.
    EXPECT_TRUE(near_matrix(Z * Z.transpose(), null_space_projector(J, pseudo_inverse(J).matrix), this->tolerance()));
  }
}

// The damped fallback at and near the outstretched (singular) arm: finite, bounded output, reported.
// Damped least squares J^T (J J^T + lambda^2 I)^-1 has singular values sigma / (sigma^2 + lambda^2),
// and with lambda^2 = sigma_0^2 - sigma_min^2 each is <= 1 / sigma_0, so ||J^+||_2 <= 1 / sigma_0;
// the undamped inverse would be 1 / sigma_min (infinite at the singularity).
TYPED_TEST(PseudoInverseTest, DampedFallbackNearSingularityIsFiniteBoundedAndReported) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int N = TypeParam::N;
  const auto arm_d = representable<Scalar>(random_arm<N>(this->rng_));
  const auto arm = cast_arm<Scalar>(arm_d);
  DampingConfig<Scalar> cfg;
  cfg.singular_value_threshold = Scalar(1e-2);
  for (const double bend : {0.0, 1e-7, 1e-5, 1e-4}) {
    const Vec<double, N> q = representable<Scalar>(Vec<double, N>(Vec<double, N>::Constant(bend) + Vec<double, N>::Unit(0)));
    const Vec<Scalar, N> qs = q.template cast<Scalar>();
    const auto J = arm.jacobian(qs);
    const auto p = pseudo_inverse(J, cfg);
    ASSERT_TRUE(p.matrix.allFinite()) << "bend " << bend;
    EXPECT_TRUE(p.damped) << "bend " << bend;
    EXPECT_LT(p.sigma_min, cfg.singular_value_threshold);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(p.matrix.template cast<double>());
    EXPECT_LE(svd.singularValues()[0], (1 + 1e-3) / 1e-2) << "bend " << bend;

    const auto mass = arm.mass_matrix(qs);
    const auto pm = inertia_weighted_pseudo_inverse(J, mass, cfg);
    ASSERT_TRUE(pm.matrix.allFinite()) << "bend " << bend;
    EXPECT_TRUE(pm.damped);
    const Eigen::MatrixXd Md = arm_d.mass_matrix(q);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Md);
    const double cond = es.eigenvalues()[N - 1] / es.eigenvalues()[0];
    Eigen::JacobiSVD<Eigen::MatrixXd> svdm(pm.matrix.template cast<double>());
    EXPECT_LE(svdm.singularValues()[0], cond / 1e-2) << "bend " << bend;

    // The projector stays a bounded self-motion projector: J (I - J^+ J) is small (the damped
    // inverse leaves a task error along the singular direction only).
    const Mat<Scalar, N, N> P = null_space_projector(J, p.matrix);
    EXPECT_TRUE(P.allFinite());
    EXPECT_LE(max_abs(P), 1.0 + 1e-3);
  }
  // Far from singular nothing is damped.
  const Vec<Scalar, N> bent = Vec<Scalar, N>::Constant(Scalar(0.7));
  EXPECT_FALSE(pseudo_inverse(arm.jacobian(bent), cfg).damped);
}

// The null-space basis stays orthonormal and in the null space at the singular outstretched arm
// (where the 3R cross product of the rows vanishes and the eigen-decomposition fallback runs).
TYPED_TEST(PseudoInverseTest, NullSpaceBasisAtTheOutstretchedArmIsStillANullSpaceBasis) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int N = TypeParam::N;
  const auto arm = cast_arm<Scalar>(random_arm<N>(this->rng_));
  const Vec<Scalar, N> q = Vec<Scalar, N>::Unit(0) * Scalar(0.4);  // all links aligned
  const auto J = arm.jacobian(q);
  const Mat<Scalar, N, N - 2> Z = null_space_basis(J);
  ASSERT_TRUE(Z.allFinite());
  EXPECT_TRUE(near_matrix(Z.transpose() * Z, Eigen::MatrixXd::Identity(N - 2, N - 2), this->tolerance()));
  EXPECT_TRUE(near_matrix(J * Z, Eigen::MatrixXd::Zero(2, N - 2), this->tolerance(), 10.0));
}

// For one degree of redundancy the null vector of J is (d23, -d13, d12) (Eq. (11)'s minors) up to
// scale, and null_space_basis returns exactly that direction and sign, normalised.
TEST(NullSpace3R, NullVectorIsTheSignedMinors) {
  std::mt19937 rng(5u);
  for (int trial = 0; trial < 50; ++trial) {
    const auto arm = random_arm<3>(rng);
    const Vec<double, 3> q = random_vector<3>(rng, -3.2, 3.2);
    const double l1 = arm.links[0].length_m, l2 = arm.links[1].length_m, l3 = arm.links[2].length_m;
    const double S2 = std::sin(q[1]), S3 = std::sin(q[2]), S23 = std::sin(q[1] + q[2]);
    const double d12 = l1 * l2 * S2 + l1 * l3 * S23, d13 = l1 * l3 * S23 + l2 * l3 * S3, d23 = l2 * l3 * S3;
    const Eigen::Vector3d v(d23, -d13, d12);
    if (v.norm() < 1e-3) continue;
    const auto J = arm.jacobian(q);
    EXPECT_TRUE(near_matrix(J * v, Eigen::Vector2d::Zero(), 1e-12, v.norm()));  // independent of the class's basis
    const Vec<double, 3> z = null_space_basis(J).col(0);
    EXPECT_TRUE(near_matrix(z, v.normalized(), 1e-12)) << "direction and sign";
  }
}

}  // namespace
}  // namespace minorctl::test
