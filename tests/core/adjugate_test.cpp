// det_adj / lu_det_adj / cofactor_det_adj (adjugate.hpp) against the test's own recursive Laplace
// (cofactor) expansion, at full rank, at rank M - 1 (where adj is non-zero and Jacobi's formula
// still holds) and at rank M - 2 (adj = 0); and minor_measure_with_gradient (minors.hpp) on the
// Panda and the iiwa against central differences of the test's own H of Eq. (7).
//
// Tolerances: the adjugate is compared relative to the Hadamard bound of its entries,
// prod of the M - 1 largest column norms of A (|cofactor| <= that product). Full-pivoting LU is
// backward stable, so its adj and det are accurate to ~M^2 eps times the condition of A; random
// Gaussian matrices of size <= 6 have cond ~ 10..1e3, hence 1e-11 (double) and 1e-3 (float), with
// the condition number in the scale for the rank-deficient cases.
#include "minorctl/core/adjugate.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cstdio>
#include <random>

#include "core_test_support.hpp"
#include "minorctl/core/minors.hpp"
#include "minorctl/models/iiwa14.hpp"
#include "minorctl/models/panda.hpp"
#include "spatial_test_support.hpp"

namespace minorctl::test {
namespace {

// ---- The reference: Laplace expansion along the first row, in long double ----

long double laplace_det(const Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>& A) {
  const Eigen::Index n = A.rows();
  if (n == 0) return 1.0L;
  if (n == 1) return A(0, 0);
  long double det = 0;
  for (Eigen::Index j = 0; j < n; ++j) {
    Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic> minor(n - 1, n - 1);
    for (Eigen::Index r = 1; r < n; ++r)
      for (Eigen::Index c = 0, cc = 0; c < n; ++c)
        if (c != j) minor(r - 1, cc++) = A(r, c);
    det += ((j % 2 == 0) ? 1.0L : -1.0L) * A(0, j) * laplace_det(minor);
  }
  return det;
}

// adj(A)_ji = (-1)^(i+j) det(A without row i and column j).
Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic> laplace_adj(
    const Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>& A) {
  const Eigen::Index n = A.rows();
  Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic> adj(n, n);
  if (n == 1) {
    adj(0, 0) = 1;
    return adj;
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic> minor(n - 1, n - 1);
      for (Eigen::Index r = 0, rr = 0; r < n; ++r) {
        if (r == i) continue;
        for (Eigen::Index c = 0, cc = 0; c < n; ++c)
          if (c != j) minor(rr, cc++) = A(r, c);
        ++rr;
      }
      adj(j, i) = (((i + j) % 2 == 0) ? 1.0L : -1.0L) * laplace_det(minor);
    }
  }
  return adj;
}

template <typename Scalar, int M>
Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic> as_long(const Mat<Scalar, M, M>& A) {
  return A.template cast<long double>();
}

// prod of the M - 1 largest column norms: a bound on every cofactor (Hadamard).
template <typename Scalar, int M>
double cofactor_bound(const Mat<Scalar, M, M>& A) {
  std::array<double, M> n{};
  for (int j = 0; j < M; ++j) n[j] = static_cast<double>(A.col(j).norm());
  std::sort(n.begin(), n.end());
  double p = 1;
  for (int j = 1; j < M; ++j) p *= n[j];
  return p;
}

template <typename Scalar, int M>
Mat<Scalar, M, M> random_matrix(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Mat<Scalar, M, M> A;
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < M; ++j) A(i, j) = static_cast<Scalar>(g(rng));
  return A;
}

// A random orthogonal matrix (Q of the QR of a Gaussian matrix).
template <int M>
Mat<double, M, M> random_orthogonal(std::mt19937& rng) {
  const Mat<double, M, M> G = random_matrix<double, M>(rng);
  return Eigen::HouseholderQR<Mat<double, M, M>>(G).householderQ();
}

template <typename Case>
class Adjugate : public ::testing::Test {};

template <typename Scalar_, int M_>
struct AdjCase {
  using Scalar = Scalar_;
  static constexpr int M = M_;
};
using AdjCases = ::testing::Types<AdjCase<double, 4>, AdjCase<double, 5>, AdjCase<double, 6>,
                                  AdjCase<float, 4>, AdjCase<float, 5>, AdjCase<float, 6>>;
TYPED_TEST_SUITE(Adjugate, AdjCases);

template <typename Scalar>
double tolerance() {
  return std::is_same_v<Scalar, float> ? 1e-4 : 1e-12;
}

// The condition number of A (2-norm), from the SVD in double.
template <typename Scalar, int M>
double condition(const Mat<Scalar, M, M>& A) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd{Eigen::MatrixXd(A.template cast<double>())};
  const auto& s = svd.singularValues();
  return s[M - 1] > 0 ? s[0] / s[M - 1] : std::numeric_limits<double>::infinity();
}

TYPED_TEST(Adjugate, LuMatchesTheCofactorExpansionAtFullRank) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int M = TypeParam::M;
  std::mt19937 rng(100u + M);
  double worst_adj = 0, worst_det = 0;
  for (int t = 0; t < 50; ++t) {
    const Mat<Scalar, M, M> A = random_matrix<Scalar, M>(rng);
    const DetAdj<Scalar, M> got = lu_det_adj<Scalar, M>(A);
    const auto adj_ref = laplace_adj(as_long<Scalar, M>(A));
    const double det_ref = static_cast<double>(laplace_det(as_long<Scalar, M>(A)));
    const double bound = cofactor_bound<Scalar, M>(A);
    const double cond = condition<Scalar, M>(A);
    const Eigen::MatrixXd ref = adj_ref.template cast<double>();
    const double tol = tolerance<Scalar>() * std::max(1.0, cond / 100);
    EXPECT_TRUE(near_matrix(got.adj, ref, tol, bound)) << "cond " << cond;
    EXPECT_NEAR(static_cast<double>(got.det), det_ref, tol * bound * A.col(0).norm() * 4)
        << "cond " << cond;
    worst_adj = std::max(worst_adj,
                         max_abs(Eigen::MatrixXd(got.adj.template cast<double>() - ref)) / bound);
    worst_det =
        std::max(worst_det, std::abs(static_cast<double>(got.det) - det_ref) / std::abs(det_ref));
    // A adj(A) = adj(A) A = det(A) I.
    const Mat<double, M, M> Ad = A.template cast<double>();
    const Mat<double, M, M> I_det = det_ref * Mat<double, M, M>::Identity();
    const double scale = bound * Ad.cwiseAbs().maxCoeff() * M;
    EXPECT_TRUE(
        near_matrix(Mat<double, M, M>(Ad * got.adj.template cast<double>()), I_det, tol, scale));
    EXPECT_TRUE(
        near_matrix(Mat<double, M, M>(got.adj.template cast<double>() * Ad), I_det, tol, scale));
    // det_adj dispatches to the LU for M >= 4.
    EXPECT_TRUE(near_matrix(det_adj<Scalar, M>(A).adj, got.adj, 0.0));
  }
  this->RecordProperty("max_adj_error_over_hadamard_bound", sci(worst_adj));
  this->RecordProperty("max_relative_det_error", sci(worst_det));
}

// Rank M - 1: A = U diag(s_1..s_{M-1}, 0) V^T, so adj(A) = det(U) det(V) (s_1 ... s_{M-1}) v_M u_M^T
// (non-zero, rank one), and A adj(A) = 0. Also exactly singular integer matrices (a column the sum of
// two others), where the cofactor expansion is exact.
TYPED_TEST(Adjugate, IsNonZeroAndMatchesTheCofactorsAtRankMMinusOne) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int M = TypeParam::M;
  std::mt19937 rng(200u + M);
  std::uniform_real_distribution<double> u(0.5, 2.0);
  double worst = 0;
  for (int t = 0; t < 30; ++t) {
    const Mat<double, M, M> U = random_orthogonal<M>(rng), V = random_orthogonal<M>(rng);
    Vec<double, M> s;
    for (int i = 0; i < M; ++i) s[i] = u(rng);
    s[M - 1] = 0;
    const Mat<Scalar, M, M> A = (U * s.asDiagonal() * V.transpose()).template cast<Scalar>();
    double prod = 1;
    for (int i = 0; i < M - 1; ++i) prod *= s[i];
    const Mat<double, M, M> analytic =
        U.determinant() * V.determinant() * prod * V.col(M - 1) * U.col(M - 1).transpose();
    const DetAdj<Scalar, M> got = lu_det_adj<Scalar, M>(A);
    const Eigen::MatrixXd ref = laplace_adj(as_long<Scalar, M>(A)).template cast<double>();
    const double bound = cofactor_bound<Scalar, M>(A);
    EXPECT_TRUE(near_matrix(got.adj, ref, 10 * tolerance<Scalar>(), bound));
    EXPECT_TRUE(near_matrix(got.adj, analytic, 10 * tolerance<Scalar>(), bound));
    EXPECT_GT(max_abs(got.adj), 0.01 * bound) << "adj must not vanish at rank M - 1";
    EXPECT_LE(std::abs(static_cast<double>(got.det)), 10 * tolerance<Scalar>() * bound * M);
    worst =
        std::max(worst, max_abs(Eigen::MatrixXd(got.adj.template cast<double>() - ref)) / bound);
  }
  std::uniform_int_distribution<int> small(-5, 5);
  for (int t = 0; t < 30; ++t) {
    Mat<Scalar, M, M> A;
    for (int i = 0; i < M; ++i)
      for (int j = 0; j < M; ++j) A(i, j) = static_cast<Scalar>(small(rng));
    A.col(M - 1) = A.col(0) + A.col(1);  // exact in both types
    const auto adj_ref = laplace_adj(as_long<Scalar, M>(A));
    const Eigen::MatrixXd ref = adj_ref.template cast<double>();
    if (max_abs(ref) == 0) continue;  // the other M - 1 columns happened to be dependent too
    const DetAdj<Scalar, M> got = lu_det_adj<Scalar, M>(A);
    const double bound = cofactor_bound<Scalar, M>(A);
    const double cond =
        condition<Scalar, M>(Mat<Scalar, M, M>(A + Mat<Scalar, M, M>::Identity() * Scalar(1e-3)));
    EXPECT_TRUE(near_matrix(got.adj, ref, tolerance<Scalar>() * std::max(1.0, cond / 100), bound));
    EXPECT_EQ(laplace_det(as_long<Scalar, M>(A)), 0.0L);
    worst =
        std::max(worst, max_abs(Eigen::MatrixXd(got.adj.template cast<double>() - ref)) / bound);
  }
  this->RecordProperty("max_adj_error_over_hadamard_bound", sci(worst));
}

// Rank M - 2: every (M-1) x (M-1) minor vanishes, so adj(A) = 0. Exactly (the LU's rank test) when
// two rows are zero; to rounding when two columns are combinations of the others.
TYPED_TEST(Adjugate, IsZeroAtRankMMinusTwo) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int M = TypeParam::M;
  std::mt19937 rng(300u + M);
  double worst = 0;
  for (int t = 0; t < 30; ++t) {
    Mat<Scalar, M, M> A = random_matrix<Scalar, M>(rng);
    A.row(1).setZero();
    A.row(M - 1).setZero();
    const DetAdj<Scalar, M> exact = lu_det_adj<Scalar, M>(A);
    EXPECT_TRUE(exact.adj.isZero(0)) << exact.adj;
    EXPECT_EQ(exact.det, Scalar(0));

    Mat<Scalar, M, M> B = random_matrix<Scalar, M>(rng);
    B.col(M - 1) = B.col(0) + B.col(1);
    B.col(M - 2) = B.col(0) - Scalar(0.5) * B.col(1);
    const DetAdj<Scalar, M> got = lu_det_adj<Scalar, M>(B);
    // B itself is rank M - 2 only to the rounding of its combined columns in Scalar.
    EXPECT_TRUE(
        laplace_adj(as_long<Scalar, M>(B))
            .isZero(static_cast<long double>(tolerance<Scalar>() * cofactor_bound<Scalar, M>(B))));
    const double bound = cofactor_bound<Scalar, M>(B);
    EXPECT_TRUE(near_matrix(got.adj, Mat<Scalar, M, M>::Zero(), 10 * tolerance<Scalar>(), bound));
    worst = std::max(worst, max_abs(got.adj) / bound);
  }
  this->RecordProperty("max_adj_over_hadamard_bound", sci(worst));
}

// Jacobi's formula: d det(A + t B)/dt at t = 0 is tr(adj(A) B), at full rank and at rank M - 1,
// against central differences of the reference determinant (in long double, h = 1e-4: truncation
// h^2 |d^3 det| ~ 1e-8 relative, well inside the float tolerance and 1e-7 in double).
TYPED_TEST(Adjugate, SatisfiesJacobisFormula) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int M = TypeParam::M;
  std::mt19937 rng(400u + M);
  const long double h = 1e-4L;
  double worst = 0;
  for (int t = 0; t < 30; ++t) {
    Mat<Scalar, M, M> A = random_matrix<Scalar, M>(rng);
    if (t % 2 == 1) A.col(M - 1) = A.col(0) - A.col(2);  // rank M - 1 (to the rounding of the sum)
    const Mat<Scalar, M, M> B = random_matrix<Scalar, M>(rng);
    const auto Al = as_long<Scalar, M>(A), Bl = as_long<Scalar, M>(B);
    const double fd =
        static_cast<double>((laplace_det(Al + h * Bl) - laplace_det(Al - h * Bl)) / (2 * h));
    const DetAdj<Scalar, M> got = lu_det_adj<Scalar, M>(A);
    const double jacobi =
        static_cast<double>((got.adj.template cast<double>() * B.template cast<double>()).trace());
    const double scale = cofactor_bound<Scalar, M>(A) * B.norm() * M;
    EXPECT_NEAR(jacobi, fd, (std::is_same_v<Scalar, float> ? 1e-4 : 1e-7) * scale) << "trial " << t;
    if (t % 2 == 1) {
      EXPECT_GT(std::abs(fd), 1e-6 * scale) << "the derivative is non-zero at a zero determinant";
    }
    worst = std::max(worst, std::abs(jacobi - fd) / scale);
  }
  this->RecordProperty("max_error_over_scale", sci(worst));
}

// The closed forms (M <= 3) against the same reference.
// lu_det_adj pivots by rows and hands a zero pivot before the last column to the full-pivoting
// version: a second column that is a multiple of the first gives exactly that (below, exact in both
// types), with the adjugate non-zero (rank M - 1); without the fallback it would be inf or NaN. Both versions against the cofactors, and
// lu_determinant against the Laplace determinant.
TYPED_TEST(Adjugate, BothPivotingsAndTheDeterminantMatchTheCofactors) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int M = TypeParam::M;
  std::mt19937 rng(500u + M);
  std::uniform_int_distribution<int> small(-5, 5);
  int nonzero = 0;
  for (int t = 0; t < 30; ++t) {
    Mat<Scalar, M, M> A;
    for (int i = 0; i < M; ++i)
      for (int j = 0; j < M; ++j) A(i, j) = static_cast<Scalar>(small(rng));
    // Column 0 in [-4, 4] with a 4 on top: the pivot is +-4, every multiplier a_i / 4 is exact, so
    // with column 1 = 2 column 0 the second pivot column is exactly zero after the first step.
    std::uniform_int_distribution<int> quarter(-4, 4);
    for (int i = 0; i < M; ++i) A(i, 0) = static_cast<Scalar>(quarter(rng));
    A(0, 0) = Scalar(4);
    A.col(1) = Scalar(2) * A.col(0);
    const Eigen::MatrixXd ref = laplace_adj(as_long<Scalar, M>(A)).template cast<double>();
    const double bound = cofactor_bound<Scalar, M>(A);
    const double cond =
        condition<Scalar, M>(Mat<Scalar, M, M>(A + Mat<Scalar, M, M>::Identity() * Scalar(1e-3)));
    const double tol = tolerance<Scalar>() * std::max(1.0, cond / 100);
    EXPECT_TRUE(near_matrix(lu_det_adj<Scalar, M>(A).adj, ref, tol, bound));
    EXPECT_TRUE(near_matrix(full_pivot_det_adj<Scalar, M>(A).adj, ref, tol, bound));
    EXPECT_EQ((lu_det_adj<Scalar, M>(A).det), Scalar(0));
    EXPECT_EQ((lu_determinant<Scalar, M>(A)), Scalar(0));
    if (max_abs(ref) > 0) ++nonzero;
  }
  EXPECT_GT(nonzero, 10) << "too few rank M - 1 cases";
  for (int t = 0; t < 30; ++t) {
    const Mat<Scalar, M, M> A = random_matrix<Scalar, M>(rng);
    const double det_ref = static_cast<double>(laplace_det(as_long<Scalar, M>(A)));
    const double tol = tolerance<Scalar>() * std::max(1.0, condition<Scalar, M>(A) / 100);
    const double scale = cofactor_bound<Scalar, M>(A) * A.col(0).norm() * 4;
    EXPECT_NEAR(static_cast<double>(lu_determinant<Scalar, M>(A)), det_ref, tol * scale);
    EXPECT_TRUE(near_matrix(full_pivot_det_adj<Scalar, M>(A).adj, lu_det_adj<Scalar, M>(A).adj, tol,
                            cofactor_bound<Scalar, M>(A)));
  }
}

TEST(AdjugateClosedForm, MatchesTheCofactorExpansionForOneTwoAndThree) {
  std::mt19937 rng(500u);
  for (int t = 0; t < 50; ++t) {
    const Mat<double, 2, 2> A2 = random_matrix<double, 2>(rng);
    const Mat<double, 3, 3> A3 = random_matrix<double, 3>(rng);
    const auto r2 = cofactor_det_adj<double, 2>(A2);
    const auto r3 = cofactor_det_adj<double, 3>(A3);
    EXPECT_TRUE(near_matrix(r2.adj, laplace_adj(as_long<double, 2>(A2)).cast<double>(), 1e-15, 4));
    EXPECT_TRUE(near_matrix(r3.adj, laplace_adj(as_long<double, 3>(A3)).cast<double>(), 1e-14, 4));
    EXPECT_NEAR(r3.det, static_cast<double>(laplace_det(as_long<double, 3>(A3))), 1e-13);
    EXPECT_NEAR(r2.det, A2.determinant(), 1e-14);
  }
  Mat<double, 1, 1> a;
  a << 3.0;
  EXPECT_EQ((cofactor_det_adj<double, 1>(a).det), 3.0);
  EXPECT_EQ((cofactor_det_adj<double, 1>(a).adj(0, 0)), 1.0);
}

// ---- The gradient of the minor measure on the spatial arms ----

// H of Eq. (7) over the kept minors, from the test's own determinants (Eigen's LU on each sub-matrix).
template <int M>
double ref_measure(const Mat<double, M, 7>& J, const MinorMask<7, M>& mask) {
  using S = Subsets<7, M>;
  double log_sum = 0;
  int p = 0;
  for (int c = 0; c < S::kCount; ++c) {
    if (!mask.kept[c]) continue;
    Mat<double, M, M> A;
    for (int i = 0; i < M; ++i) A.col(i) = J.col(S::kAll[c][i]);
    log_sum += std::log(std::abs(A.determinant()));
    ++p;
  }
  return std::exp(log_sum / p);
}

// The gradient with eps = 0 (the exact gradient) against central differences of ref_measure, h = 1e-6
// (truncation h^2 H''' / H ~ 1e-10; rounding of log-sums eps / h ~ 1e-10). At random poses within
// the limits, the smallest kept minor can come close to zero, where H is not smooth: such poses
// (smallest |minor| below 1e-4 of its Hadamard bound L^M) are skipped and counted.
template <int M>
double check_measure_gradient(const SerialArm<7, M>& arm, unsigned seed, const char* name) {
  std::mt19937 rng(seed);
  const double h = 1e-6;
  double worst = 0;
  int checked = 0;
  for (int t = 0; t < 128; ++t) {
    const Vec<double, 7> q = random_pose<7>(arm.chain, rng);
    typename SerialArm<7, M>::Data d;
    arm.compute_frames(d, q);
    arm.compute_kinematics(d, Vec<double, 7>::Zero());
    arm.compute_jacobian_partials(d);
    const auto got = minor_measure_with_gradient<double, M, 7>(d.J, d.dJ, 0.0, arm.minor_mask());
    double L = 0;
    for (int j = 0; j < 7; ++j) L = std::max(L, d.J.col(j).norm());
    if (got.smallest_abs_minor < 1e-4 * std::pow(L, M)) continue;
    ++checked;
    EXPECT_NEAR(got.measure, ref_measure<M>(d.J, arm.minor_mask()), 1e-12 * got.measure) << name;
    Vec<double, 7> fd;
    for (int k = 0; k < 7; ++k) {
      const Vec<double, 7> e = h * Vec<double, 7>::Unit(k);
      fd[k] = (ref_measure<M>(arm.jacobian(q + e), arm.minor_mask()) -
               ref_measure<M>(arm.jacobian(q - e), arm.minor_mask())) /
              (2 * h);
    }
    EXPECT_TRUE(near_matrix(got.gradient, fd, 1e-6, max_abs(fd)))
        << name << " M = " << M << " trial " << t;
    worst = std::max(worst, relative_error(got.gradient, fd));
    // With the guard eps of the laws (1e-6 m^M): the gradient changes by (eps / min |minor|)^2 only.
    const auto guarded =
        minor_measure_with_gradient<double, M, 7>(d.J, d.dJ, 1e-6, arm.minor_mask());
    const double r = 1e-6 / got.smallest_abs_minor;
    EXPECT_TRUE(near_matrix(guarded.gradient, got.gradient,
                            4 * r * r * static_cast<double>(got.minors.size()),
                            max_abs(got.gradient)));
  }
  EXPECT_GE(checked, 32) << name << ": too many near-singular poses skipped";
  std::printf("grad H, %s M = %d: %d of 128 poses checked, worst relative error %.2e\n", name, M,
              checked, worst);
  return worst;
}

TEST(MinorMeasureGradientSpatial, MatchesCentralDifferencesOnThePandaAndTheIiwa) {
  double worst = 0;
  worst = std::max(worst, check_measure_gradient<6>(models::panda<6>(), 600u, "panda"));
  worst = std::max(worst, check_measure_gradient<3>(models::panda<3>(), 601u, "panda"));
  worst = std::max(worst, check_measure_gradient<3>(models::iiwa14<3>(), 602u, "iiwa14"));
  worst = std::max(worst, check_measure_gradient<6>(models::iiwa14<6>(), 603u, "iiwa14"));
  RecordProperty("max_relative_error", sci(worst));
}

}  // namespace
}  // namespace minorctl::test
