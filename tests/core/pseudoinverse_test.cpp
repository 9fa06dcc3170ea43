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

using Cases = ::testing::Types<ArmCase<3, double>, ArmCase<4, double>, ArmCase<6, double>,
                               ArmCase<3, float>, ArmCase<4, float>, ArmCase<6, float>>;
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
    EXPECT_TRUE(
        near_matrix(J * p.matrix, Eigen::Matrix2d::Identity(), this->tolerance()));  // J J^+ = I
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
    EXPECT_TRUE(
        near_matrix(p.matrix, ref, this->tolerance() * std::max(1.0, cond / 100), max_abs(ref)));
    EXPECT_TRUE(near_matrix(J * p.matrix, Eigen::Matrix2d::Identity(),
                            this->tolerance() * std::max(1.0, cond / 100)));
    // It minimises the kinetic energy among the solutions of J dq = dx: M J_M^+ is orthogonal to
    // the null space of J.
    const Eigen::MatrixXd Z = s.J.fullPivLu().kernel();
    EXPECT_TRUE(near_matrix(
        Z.transpose() * Md * p.matrix.template cast<double>(), Eigen::MatrixXd::Zero(N - 2, 2),
        this->tolerance() * std::max(1.0, cond / 10), max_abs(Md) * max_abs(ref)));
  }
}

TYPED_TEST(PseudoInverseTest, NullSpaceBasisIsOrthonormalAndAnnihilatedByJacobian) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int N = TypeParam::N;
  for (int trial = 0; trial < 20; ++trial) {
    const auto s = this->random_state();
    const auto J = s.arm.jacobian(s.q.template cast<Scalar>());
    const Mat<Scalar, N, N - 2> Z = null_space_basis(J);
    EXPECT_TRUE(
        near_matrix(Z.transpose() * Z, Eigen::MatrixXd::Identity(N - 2, N - 2), this->tolerance()));
    EXPECT_TRUE(
        near_matrix(J * Z, Eigen::MatrixXd::Zero(2, N - 2), this->tolerance(), max_abs(s.J)));
    // Z Z^T is the projector I - J^+ J.
    EXPECT_TRUE(near_matrix(Z * Z.transpose(), null_space_projector(J, pseudo_inverse(J).matrix),
                            this->tolerance()));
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
    const Vec<double, N> q = representable<Scalar>(
        Vec<double, N>(Vec<double, N>::Constant(bend) + Vec<double, N>::Unit(0)));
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
  EXPECT_TRUE(
      near_matrix(Z.transpose() * Z, Eigen::MatrixXd::Identity(N - 2, N - 2), this->tolerance()));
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
    const double d12 = l1 * l2 * S2 + l1 * l3 * S23, d13 = l1 * l3 * S23 + l2 * l3 * S3,
                 d23 = l2 * l3 * S3;
    const Eigen::Vector3d v(d23, -d13, d12);
    if (v.norm() < 1e-3) continue;
    const auto J = arm.jacobian(q);
    EXPECT_TRUE(near_matrix(J * v, Eigen::Vector2d::Zero(), 1e-12,
                            v.norm()));  // independent of the class's basis
    const Vec<double, 3> z = null_space_basis(J).col(0);
    EXPECT_TRUE(near_matrix(z, v.normalized(), 1e-12)) << "direction and sign";
  }
}

// ---- M >= 4: the Cholesky bound in place of the eigenvalue solver ----

// A random M x N matrix U diag(sigma) V^T with the given singular values, in double.
template <int M, int N>
Eigen::MatrixXd with_singular_values(std::mt19937& rng, const Eigen::VectorXd& sigma) {
  std::normal_distribution<double> n01;
  Eigen::MatrixXd a(M, M), b(N, N);
  for (int i = 0; i < a.size(); ++i) a.data()[i] = n01(rng);
  for (int i = 0; i < b.size(); ++i) b.data()[i] = n01(rng);
  const Eigen::MatrixXd U = Eigen::HouseholderQR<Eigen::MatrixXd>(a).householderQ();
  const Eigen::MatrixXd V = Eigen::HouseholderQR<Eigen::MatrixXd>(b).householderQ();
  return U * sigma.asDiagonal() * V.leftCols(M).transpose();
}

template <typename Case>
class WidePseudoInverse : public ::testing::Test {
 protected:
  using ScalarT = typename Case::Scalar;
  static constexpr int kN = Case::N;
  static constexpr int kM = Case::N - 1;
  static double tolerance() { return std::is_same_v<ScalarT, float> ? 2e-4 : 1e-11; }
  std::mt19937 rng_{77u + static_cast<unsigned>(kN)};
  // Singular values 1, ..., with the smallest one given.
  Eigen::VectorXd sigmas(double smallest) {
    std::uniform_real_distribution<double> u(0.3, 2.0);
    Eigen::VectorXd s(kM);
    for (int i = 0; i < kM - 1; ++i) s[i] = u(rng_);
    s[kM - 1] = smallest;
    return s;
  }
  Mat<ScalarT, kM, kN> jacobian(double smallest) {
    return with_singular_values<kM, kN>(rng_, sigmas(smallest)).template cast<ScalarT>();
  }
  // Every singular value in [smallest, 1.3 smallest]: tr((J J^T)^-1) >= (1 + (M - 1) / 1.69) / smallest^2,
  // so the bound 1 / sqrt(tr) is at most smallest / 1.67 (M >= 4).
  Mat<ScalarT, kM, kN> clustered_jacobian(double smallest) {
    std::uniform_real_distribution<double> u(1.0, 1.3);
    Eigen::VectorXd s(kM);
    for (int i = 0; i < kM - 1; ++i) s[i] = smallest * u(rng_);
    s[kM - 1] = smallest;
    return with_singular_values<kM, kN>(rng_, s).template cast<ScalarT>();
  }
};
// (M, N) = (4, 5) and (6, 7) (the Panda's pose task), double and float.
using WideCases =
    ::testing::Types<ArmCase<5, double>, ArmCase<7, double>, ArmCase<5, float>, ArmCase<7, float>>;
TYPED_TEST_SUITE(WidePseudoInverse, WideCases);

// Well away from sigma_0: the undamped J^T (J J^T)^-1, equal to the SVD pseudoinverse, and a
// reported sigma_min that bounds the true one from below within sqrt(M).
TYPED_TEST(WidePseudoInverse, AboveTheThresholdIsTheSvdPseudoInverseWithABoundedSigmaMin) {
  constexpr int M = TestFixture::kM;
  for (int trial = 0; trial < 50; ++trial) {
    const auto J = this->jacobian(0.05 + 0.2 * (trial % 5));
    const Eigen::MatrixXd Jd = J.template cast<double>();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jd, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const double true_min = svd.singularValues()[M - 1];
    const auto p = pseudo_inverse(J);
    EXPECT_FALSE(p.damped);
    EXPECT_TRUE(near_matrix(p.matrix, svd_pinv_rank(Jd, M), this->tolerance(), 1.0 / true_min));
    EXPECT_LE(static_cast<double>(p.sigma_min), true_min * (1 + this->tolerance()));
    EXPECT_GE(static_cast<double>(p.sigma_min),
              true_min / std::sqrt(double(M)) * (1 - this->tolerance()));
  }
}

// Below sigma_0 and just above it (where the bound is below sigma_0 but sigma_min is not: clustered
// singular values, bound <= sigma_min / 1.67 < 0.05) the exact sigma_min is reported, and damping is
// applied exactly when it is below sigma_0.
TYPED_TEST(WidePseudoInverse, NearTheThresholdSigmaMinIsExactAndDecidesTheDamping) {
  using S = typename TestFixture::ScalarT;
  constexpr int M = TestFixture::kM;
  const DampingConfig<S> cfg{S(0.05)};
  for (double smallest : {0.01, 0.04, 0.055, 0.07}) {
    for (int trial = 0; trial < 10; ++trial) {
      const auto J = this->clustered_jacobian(smallest);
      const Eigen::MatrixXd Jd = J.template cast<double>();
      const double true_min = Eigen::JacobiSVD<Eigen::MatrixXd>(Jd).singularValues()[M - 1];
      const auto p = pseudo_inverse(J, cfg);
      EXPECT_NEAR(static_cast<double>(p.sigma_min), true_min, this->tolerance() * 10) << smallest;
      EXPECT_EQ(p.damped, true_min < 0.05) << smallest;
      const double lambda2 = std::max(0.0, 0.05 * 0.05 - true_min * true_min);
      const Eigen::MatrixXd G = Jd * Jd.transpose() + lambda2 * Eigen::MatrixXd::Identity(M, M);
      EXPECT_TRUE(
          near_matrix(p.matrix, Jd.transpose() * G.inverse(), this->tolerance() * 10, 1.0 / 0.05))
          << smallest;
    }
  }
}

// Eq. (2) for M >= 4, with the bound deciding that no damping is needed.
TYPED_TEST(WidePseudoInverse, InertiaWeightedInverseMatchesEquation2) {
  using S = typename TestFixture::ScalarT;
  constexpr int N = TestFixture::kN;
  for (int trial = 0; trial < 20; ++trial) {
    const auto J = this->jacobian(0.3);
    const Eigen::MatrixXd Jd = J.template cast<double>();
    const Eigen::MatrixXd B =
        with_singular_values<N, N>(this->rng_, this->sigmas(0.5).homogeneous());
    const Eigen::MatrixXd mass = B * B.transpose() + 0.5 * Eigen::MatrixXd::Identity(N, N);
    const Mat<S, N, N> mass_s = mass.template cast<S>();
    const auto p = inertia_weighted_pseudo_inverse(J, mass_s);
    EXPECT_FALSE(p.damped);
    // The mass rounded to S, so that float compares with the matrix it was given.
    const Eigen::MatrixXd Mi = mass_s.template cast<double>().inverse();
    const Eigen::MatrixXd expected = Mi * Jd.transpose() * (Jd * Mi * Jd.transpose()).inverse();
    EXPECT_TRUE(
        near_matrix(p.matrix, expected, this->tolerance() * 10, expected.cwiseAbs().maxCoeff()));
  }
}

TEST(Cholesky, FactorsAndInvertsAndRejectsWhatIsNotPositiveDefinite) {
  std::mt19937 rng(9u);
  const Eigen::MatrixXd B =
      with_singular_values<6, 6>(rng, Eigen::VectorXd::LinSpaced(6, 0.2, 2.0));
  const Mat<double, 6, 6> G = B * B.transpose();
  Mat<double, 6, 6> L;
  ASSERT_TRUE((cholesky<double, 6>(G, L)));
  EXPECT_TRUE(near_matrix(
      L, Eigen::LLT<Eigen::MatrixXd>(Eigen::MatrixXd(G)).matrixL().toDenseMatrix(), 1e-12));
  EXPECT_TRUE(near_matrix(lower_triangular_inverse<double, 6>(L) * L,
                          Eigen::MatrixXd::Identity(6, 6), 1e-12));
  Mat<double, 6, 6> indefinite = G;
  indefinite(3, 3) = -1.0;
  EXPECT_FALSE((cholesky<double, 6>(indefinite, L)));
  Mat<double, 6, 6> nan = G;
  nan(0, 0) = std::nan("");
  EXPECT_FALSE((cholesky<double, 6>(nan, L)));
  // A NaN Jacobian: no bound is claimed, the exact path runs and reports no finite clearance.
  Mat<double, 6, 7> J = Mat<double, 6, 7>::Identity();
  J(2, 2) = std::nan("");
  EXPECT_FALSE((gram_bound<double, 6>(J * J.transpose(), 1e-3).above));
}

}  // namespace
}  // namespace minorctl::test
