// The minors of J, the minor measure H of Eq. (7) and its guarded analytic gradient, and the
// compile-time joint subsets, against independent references: the paper's closed forms of Eq. (11)
// for the 3R arm, a bit-mask enumeration of subsets, dynamic-size Eigen determinants over the test's
// own nested loops, and central finite differences of H.
//
// Eq. (11) with l_i the link lengths, S2 = sin t2, S3 = sin t3, S23 = sin(t2 + t3):
//   d12 = det[J1 J2] = l1 l2 S2 + l1 l3 S23,  d23 = det[J2 J3] = l2 l3 S3,
//   d13 = det[J1 J3] = l1 l3 S23 + l2 l3 S3,  and the paper's det[J3 J1] = -d13,
// so the paper's product det[J1 J2] det[J2 J3] det[J3 J1] = -(d12 d13 d23): the same |product|
// and H, the opposite sign of the raw product.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <bit>
#include <random>
#include <vector>

#include "core_test_support.hpp"
#include "minorctl/core/combinatorics.hpp"
#include "minorctl/core/minors.hpp"
#include "minorctl/core/planar_arm.hpp"
#include "minorctl/core/pseudoinverse.hpp"

namespace minorctl::test {
namespace {

struct ClosedForm3R {
  double d12, d13, d23;
};

ClosedForm3R eq11(const PlanarArm<3, double>& arm, const Vec<double, 3>& q) {
  const double l1 = arm.links[0].length_m, l2 = arm.links[1].length_m, l3 = arm.links[2].length_m;
  const double S2 = std::sin(q[1]), S3 = std::sin(q[2]), S23 = std::sin(q[1] + q[2]);
  return {l1 * l2 * S2 + l1 * l3 * S23, l1 * l3 * S23 + l2 * l3 * S3, l2 * l3 * S3};
}

// The paper's product of Eq. (11), literally.
double eq11_product(const PlanarArm<3, double>& arm, const Vec<double, 3>& q) {
  const double l1 = arm.links[0].length_m, l2 = arm.links[1].length_m, l3 = arm.links[2].length_m;
  const double S2 = std::sin(q[1]), S3 = std::sin(q[2]), S23 = std::sin(q[1] + q[2]);
  return (l1 * l2 * S2 + l1 * l3 * S23) * l2 * l3 * S3 * (-l2 * l3 * S3 - l1 * l3 * S23);
}

// All 2x2 minors of J by the test's own nested loops (lexicographic by construction).
template <int N>
std::vector<double> ref_minors(const Eigen::MatrixXd& J) {
  std::vector<double> d;
  for (int i = 0; i < N; ++i)
    for (int j = i + 1; j < N; ++j) d.push_back(J(0, i) * J(1, j) - J(0, j) * J(1, i));
  return d;
}

// Eq. (7) evaluated directly: |prod d|^(1/p).
inline double ref_measure(const std::vector<double>& d) {
  double prod = 1;
  for (double x : d) prod *= x;
  return std::pow(std::abs(prod), 1.0 / static_cast<double>(d.size()));
}

template <int N>
double ref_H(const PlanarArm<N, double>& arm, const Vec<double, N>& q) {
  return ref_measure(ref_minors<N>(arm.jacobian(q)));
}

// ---- Subsets<N, M> ----

// Pascal's triangle, independent of binomial().
int pascal(int n, int k) {
  std::vector<std::vector<int>> t(n + 1);
  for (int i = 0; i <= n; ++i) {
    t[i].assign(i + 1, 1);
    for (int j = 1; j < i; ++j) t[i][j] = t[i - 1][j - 1] + t[i - 1][j];
  }
  return (k < 0 || k > n) ? 0 : t[n][k];
}

template <int N, int M>
void expect_subsets_match_bitmask_enumeration() {
  using S = Subsets<N, M>;
  std::vector<std::vector<int>> ref;
  for (unsigned mask = 0; mask < (1u << N); ++mask) {
    if (std::popcount(mask) != M) continue;
    std::vector<int> s;
    for (int j = 0; j < N; ++j)
      if (mask & (1u << j)) s.push_back(j);
    ref.push_back(s);
  }
  std::sort(ref.begin(), ref.end());  // lexicographic
  ASSERT_EQ(S::kCount, pascal(N, M)) << "N = " << N << ", M = " << M;
  ASSERT_EQ(static_cast<int>(ref.size()), S::kCount);
  for (int c = 0; c < S::kCount; ++c) {
    const std::vector<int> got(S::kAll[c].begin(), S::kAll[c].end());
    EXPECT_EQ(got, ref[c]) << "subset " << c << " of C(" << N << ", " << M << ")";
    if constexpr (N > M) {
      const auto comp = S::complement(c);
      std::vector<int> all(got);
      all.insert(all.end(), comp.begin(), comp.end());
      std::sort(all.begin(), all.end());
      for (int j = 0; j < N; ++j)
        EXPECT_EQ(all[j], j) << "subset and complement must partition the joints";
      EXPECT_TRUE(std::is_sorted(comp.begin(), comp.end()));
    }
  }
}

TEST(Subsets, EnumerateAllCombinationsInLexicographicOrder) {
  expect_subsets_match_bitmask_enumeration<3, 2>();
  expect_subsets_match_bitmask_enumeration<4, 2>();
  expect_subsets_match_bitmask_enumeration<5, 2>();
  expect_subsets_match_bitmask_enumeration<6, 3>();
  expect_subsets_match_bitmask_enumeration<7, 2>();
  expect_subsets_match_bitmask_enumeration<7, 4>();
  expect_subsets_match_bitmask_enumeration<5, 1>();
  expect_subsets_match_bitmask_enumeration<4, 4>();
}

TEST(Subsets, AreComputedAtCompileTime) {
  static_assert(Subsets<3, 2>::kCount == 3);
  static_assert(Subsets<3, 2>::kAll[0] == std::array<int, 2>{0, 1});
  static_assert(Subsets<3, 2>::kAll[1] == std::array<int, 2>{0, 2});
  static_assert(Subsets<3, 2>::kAll[2] == std::array<int, 2>{1, 2});
  static_assert(Subsets<3, 2>::complement(1) == std::array<int, 1>{1});
  static_assert(Subsets<7, 2>::kCount == 21 && binomial(7, 3) == 35 && binomial(10, 5) == 252);
  SUCCEED();
}

// ---- Minors and H ----

template <typename Scalar>
class Minors3R : public ::testing::Test {
 protected:
  // Float: minors are differences of products of O(1) float values; 1e-5 absolute (measured 1e-6).
  static double tolerance() { return std::is_same_v<Scalar, float> ? 1e-5 : 1e-13; }
  std::mt19937 rng_{1234u};
};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(Minors3R, Scalars);

TYPED_TEST(Minors3R, MatchTheClosedFormsOfEquation11InLexicographicOrder) {
  using Scalar = TypeParam;
  for (int trial = 0; trial < 50; ++trial) {
    const auto arm_d = representable<Scalar>(random_arm<3>(this->rng_));
    const auto arm = cast_arm<Scalar>(arm_d);
    const Vec<double, 3> q = representable<Scalar>(random_vector<3>(this->rng_, -3.2, 3.2));
    const auto cf = eq11(arm_d, q);
    const auto J = arm.jacobian(q.template cast<Scalar>());
    const Vec<Scalar, 3> d = minors(J);
    EXPECT_TRUE(near_matrix(d, Eigen::Vector3d(cf.d12, cf.d13, cf.d23), this->tolerance(), 1.0));
    // The paper's det[J3 J1], columns in that order, is -d13.
    Mat<Scalar, 2, 2> J31;
    J31 << J.col(2), J.col(0);
    EXPECT_NEAR(static_cast<double>(J31.determinant()), -cf.d13, this->tolerance());
  }
}

TYPED_TEST(Minors3R, MeasureIsTheCubeRootOfThePaperProduct) {
  using Scalar = TypeParam;
  int positive = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const auto arm_d = representable<Scalar>(random_arm<3>(this->rng_));
    const auto arm = cast_arm<Scalar>(arm_d);
    const Vec<double, 3> q = representable<Scalar>(random_vector<3>(this->rng_, -3.2, 3.2));
    const double paper = eq11_product(arm_d, q);
    const Vec<Scalar, 3> d = minors(arm.jacobian(q.template cast<Scalar>()));
    const double H = static_cast<double>(minor_measure<Scalar, 3>(d));
    const double ref = std::cbrt(std::abs(paper));
    EXPECT_NEAR(H, ref, 1e3 * this->tolerance() * std::max(ref, 1e-3));
    // The sign convention: the lexicographic product is minus the paper's.
    const double lex =
        static_cast<double>(d[0]) * static_cast<double>(d[1]) * static_cast<double>(d[2]);
    if (std::abs(paper) > 1e-3) {
      EXPECT_LT(lex * paper, 0.0) << "lexicographic product must be -paper's";
    }
    if (paper > 0) {
      ++positive;
      EXPECT_NEAR(H, std::cbrt(paper), 1e3 * this->tolerance() * ref);  // the paper's { }^(1/3)
    }
  }
  EXPECT_GT(positive, 20) << "the sample should cover the paper's positive-product aspects";
}

TYPED_TEST(Minors3R, MeasureIsZeroWhenAMinorIsZero) {
  using Scalar = TypeParam;
  // Outstretched third link: t3 = 0 makes d23 = l2 l3 sin t3 exactly zero.
  const auto arm = PlanarArm<3, Scalar>::uniform_rods(Scalar(1), Scalar(10), Scalar(0));
  const Vec<Scalar, 3> q(Scalar(0.3), Scalar(0.8), Scalar(0));
  const Vec<Scalar, 3> d = minors(arm.jacobian(q));
  EXPECT_EQ(d[2], Scalar(0));
  EXPECT_EQ((minor_measure<Scalar, 3>(d)), Scalar(0));
}

// minors() for N > 3 against the test's own nested-loop enumeration.
TEST(Minors, FollowLexicographicSubsetsForSevenJoints) {
  std::mt19937 rng(99u);
  const auto arm = random_arm<7>(rng);
  const Vec<double, 7> q = random_vector<7>(rng, -3.2, 3.2);
  const auto J = arm.jacobian(q);
  const Vec<double, 21> d = minors(J);
  const auto ref = ref_minors<7>(J);
  for (int c = 0; c < 21; ++c) EXPECT_NEAR(d[c], ref[c], 1e-12) << "minor " << c;
}

// ---- Gradient of H ----

template <typename Case>
class MinorMeasureGradient : public ::testing::Test {
 protected:
  static constexpr int kN = Case::N;
  std::mt19937 rng_{4242u + static_cast<unsigned>(kN)};
};
using GradientCases = ::testing::Types<ArmCase<3, double>, ArmCase<4, double>, ArmCase<5, double>,
                                       ArmCase<3, float>, ArmCase<4, float>, ArmCase<5, float>>;
TYPED_TEST_SUITE(MinorMeasureGradient, GradientCases);

// Away from zero minors (every |minor| >= 0.05 L^2 with L the mean link length) the guard
// changes the gradient by a relative (eps / minor)^2 <= 4e-10 with eps = 1e-6. Central differences
// of H in double with h = 1e-6 are accurate to ~1e-9 relative. Float: the analytic gradient
// divides by minors >= 0.05 L^2, so float rounding is amplified ~20x: 1e-3 relative asserted.
TYPED_TEST(MinorMeasureGradient, MatchesFiniteDifferencesOfTheMeasure) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int N = TypeParam::N;
  constexpr int P = binomial(N, 2);
  const double tol = std::is_same_v<Scalar, float> ? 1e-3 : 1e-6;
  const double h = 1e-6;
  double worst = 0;
  int tested = 0;
  for (int attempt = 0; attempt < 5000 && tested < 20; ++attempt) {
    const auto arm_d = representable<Scalar>(random_arm<N>(this->rng_));
    const Vec<double, N> q = representable<Scalar>(random_vector<N>(this->rng_, -3.2, 3.2));
    double Lm = 0;
    for (const auto& l : arm_d.links) Lm += l.length_m / N;
    const auto d = ref_minors<N>(arm_d.jacobian(q));
    if (std::any_of(d.begin(), d.end(), [&](double x) { return std::abs(x) < 0.05 * Lm * Lm; }))
      continue;
    ++tested;
    const auto arm = cast_arm<Scalar>(arm_d);
    const Vec<Scalar, N> qs = q.template cast<Scalar>();
    const auto m =
        minor_measure_with_gradient(arm.jacobian(qs), arm.jacobian_partials(qs), Scalar(1e-6));
    Eigen::VectorXd fd(N);
    for (int k = 0; k < N; ++k) {
      const Vec<double, N> e = h * Vec<double, N>::Unit(k);
      fd[k] = (ref_H<N>(arm_d, q + e) - ref_H<N>(arm_d, q - e)) / (2 * h);
    }
    EXPECT_TRUE(near_matrix(m.gradient, fd, tol, fd.norm()));
    EXPECT_NEAR(static_cast<double>(m.measure), ref_measure(d), tol * ref_measure(d));
    double smallest = 1e300;
    for (int c = 0; c < P; ++c) {
      EXPECT_NEAR(static_cast<double>(m.minors[c]), d[c], tol * Lm * Lm);
      smallest = std::min(smallest, std::abs(d[c]));
    }
    EXPECT_NEAR(static_cast<double>(m.smallest_abs_minor), smallest, tol * Lm * Lm);
    worst = std::max(worst, max_abs(m.gradient.template cast<double>() - fd) / fd.norm());
  }
  EXPECT_EQ(tested, 20) << "not enough configurations away from zero minors";
  this->RecordProperty("max_relative_error", sci(worst));
}

// grad log H against central differences of the guarded log measure
// (1/p) sum_c log sqrt(Delta_c^2 + eps^2), minors by the test's own loops. eps = 0.05 L^2, so the
// guard is exercised: configurations are drawn without excluding small minors.
TYPED_TEST(MinorMeasureGradient, LogGradientMatchesFiniteDifferencesOfTheGuardedLogMeasure) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int N = TypeParam::N;
  constexpr int P = binomial(N, 2);
  const double tol = std::is_same_v<Scalar, float> ? 2e-3 : 1e-6;
  const double h = 1e-6;
  for (int t = 0; t < 20; ++t) {
    const auto arm_d = representable<Scalar>(random_arm<N>(this->rng_));
    const Vec<double, N> q = representable<Scalar>(random_vector<N>(this->rng_, -3.2, 3.2));
    double Lm = 0;
    for (const auto& l : arm_d.links) Lm += l.length_m / N;
    const double eps = static_cast<double>(static_cast<Scalar>(0.05 * Lm * Lm));
    auto log_h = [&](const Vec<double, N>& x) {
      double sum = 0;
      for (double d : ref_minors<N>(arm_d.jacobian(x))) sum += 0.5 * std::log(d * d + eps * eps);
      return sum / P;
    };
    Eigen::VectorXd fd(N);
    for (int k = 0; k < N; ++k) {
      const Vec<double, N> e = h * Vec<double, N>::Unit(k);
      fd[k] = (log_h(q + e) - log_h(q - e)) / (2 * h);
    }
    const auto arm = cast_arm<Scalar>(arm_d);
    const Vec<Scalar, N> qs = q.template cast<Scalar>();
    const auto m = minor_measure_with_gradient(arm.jacobian(qs), arm.jacobian_partials(qs),
                                               static_cast<Scalar>(eps));
    EXPECT_TRUE(near_matrix(m.log_gradient, fd, tol, fd.norm())) << "trial " << t;
  }
}

// Rescaling the task rows of J by s_1 .. s_M (another unit, a larger arm) multiplies every M x M
// minor by s_1 ... s_M, and so H and grad H: grad log H does not change. Both routes to W (one
// adjugate per minor, M = 2; one right inverse, M = 6 with N = 7).
template <int M, int N>
void expect_log_gradient_invariant_under_row_scaling(std::mt19937& rng) {
  for (int t = 0; t < 10; ++t) {
    const Mat<double, M, N> J = Mat<double, M, N>::Random();
    std::array<Mat<double, M, N>, static_cast<std::size_t>(N)> dJ;
    for (auto& d : dJ) d = Mat<double, M, N>::Random();
    Vec<double, M> s;
    for (int i = 0; i < M; ++i) s[i] = std::uniform_real_distribution<double>(0.2, 5.0)(rng);
    std::array<Mat<double, M, N>, static_cast<std::size_t>(N)> dJs;
    for (int k = 0; k < N; ++k) dJs[k] = s.asDiagonal() * dJ[k];
    const double eps = 1e-12;  // far below every minor of a random J: the guard is negligible
    const auto a = minor_measure_with_gradient<double, M, N>(J, dJ, eps);
    const auto b =
        minor_measure_with_gradient<double, M, N>(Mat<double, M, N>(s.asDiagonal() * J), dJs, eps);
    EXPECT_TRUE(near_matrix(b.log_gradient, a.log_gradient, 1e-9, a.log_gradient.norm()))
        << "M = " << M << " trial " << t;
    const double factor = s.prod();
    EXPECT_TRUE(
        near_matrix(b.gradient, (factor * a.gradient).eval(), 1e-9, factor * a.gradient.norm()))
        << "M = " << M << " trial " << t;
    EXPECT_NEAR(b.measure, factor * a.measure, 1e-9 * factor * a.measure);
    // And grad log H is grad H / H there.
    EXPECT_TRUE(
        near_matrix(a.log_gradient, (a.gradient / a.measure).eval(), 1e-9, a.log_gradient.norm()));
  }
}

TEST(MinorLogGradient, DoesNotChangeWhenATaskRowIsRescaled) {
  std::mt19937 rng(2026u);
  expect_log_gradient_invariant_under_row_scaling<2, 3>(rng);
  expect_log_gradient_invariant_under_row_scaling<2, 5>(rng);
  expect_log_gradient_invariant_under_row_scaling<6, 7>(rng);
}

// ---- The eps guard ----

template <typename Scalar>
class MinorGuard : public ::testing::Test {};
TYPED_TEST_SUITE(MinorGuard, Scalars);

// Near a zero minor the gradient is finite, bounded by the documented bound
// H_reg / (2 eps) * max_c |grad Delta_c| (each guarded weight |Delta/(Delta^2 + eps^2)| <= 1/(2 eps)),
// with H_reg = prod_c (Delta_c^2 + eps^2)^(1/2p), and it points away from zero: the guarded minor's
// magnitude grows along it (sign(Delta_c) grad Delta_c . grad H > 0). Each of the three minors of the
// 3R paper arm is brought near zero on either side, through its zero locus (Eq. (11), unit links):
// d23 = S3 at t3 = 0, d12 = S2 + S23 at t2 = -t3 / 2, d13 = S23 + S3 at t2 = -2 t3.
TYPED_TEST(MinorGuard, KeepsTheGradientBoundedAndPointingAwayFromAZeroMinor) {
  using Scalar = TypeParam;
  const auto arm_d = PlanarArm<3, double>::uniform_rods(1.0, 10.0, 0.0);
  const auto arm = cast_arm<Scalar>(arm_d);
  const double eps = 1e-3;
  struct Locus {
    int minor;  // lexicographic index: 0 = d12, 1 = d13, 2 = d23
    Vec<double, 3> q0;
    Vec<double, 3> direction;  // moving along it crosses the zero locus
  };
  const Locus loci[] = {
      {2, Vec<double, 3>(0.4, 1.1, 0.0), Vec<double, 3>(0, 0, 1)},
      {0, Vec<double, 3>(0.4, -0.35, 0.7), Vec<double, 3>(0, 1, 0)},
      {1, Vec<double, 3>(0.4, -1.4, 0.7), Vec<double, 3>(0, 1, 0)},
  };
  const auto closed = [&](const Vec<double, 3>& q) {
    const auto c = eq11(arm_d, q);
    return Eigen::Vector3d(c.d12, c.d13, c.d23);
  };
  for (const auto& locus : loci) {
    ASSERT_NEAR(closed(locus.q0)[locus.minor], 0.0, 1e-12);
    for (const double offset : {-5.0, -1.0, -0.3, -1e-3, 0.0, 1e-3, 0.3, 1.0, 5.0}) {
      const Vec<double, 3> q =
          representable<Scalar>(Vec<double, 3>(locus.q0 + offset * eps * locus.direction));
      const Vec<Scalar, 3> qs = q.template cast<Scalar>();
      const auto m =
          minor_measure_with_gradient(arm.jacobian(qs), arm.jacobian_partials(qs), Scalar(eps));
      const Eigen::Vector3d g = m.gradient.template cast<double>();
      ASSERT_TRUE(g.allFinite()) << "offset " << offset;

      const Eigen::Vector3d d = closed(q);
      std::array<Eigen::Vector3d, 3> grad_d{};  // central differences of the closed forms
      for (int k = 0; k < 3; ++k) {
        const Vec<double, 3> e = 1e-7 * Vec<double, 3>::Unit(k);
        const Eigen::Vector3d diff = (closed(q + e) - closed(q - e)) / 2e-7;
        for (int c = 0; c < 3; ++c) grad_d[c][k] = diff[c];
      }
      double log_reg = 0, max_grad = 0;
      for (int c = 0; c < 3; ++c) {
        log_reg += std::log(d[c] * d[c] + eps * eps);
        max_grad = std::max(max_grad, grad_d[c].norm());
      }
      const double bound = std::exp(log_reg / 6.0) / (2 * eps) * max_grad;
      EXPECT_LE(g.norm(), bound * (1 + 1e-3)) << "minor " << locus.minor << " offset " << offset;
      // The unguarded gradient H/p * sum grad(d)/d grows without bound as the minor goes to zero;
      // the guarded one stays below 1/eps^(2/3) here (H_reg ~ eps^(1/3)).
      EXPECT_LE(g.norm(), 10.0 * std::pow(eps, -2.0 / 3.0));

      const double dc = d[locus.minor];
      // Direction: checked where the guarded minor's own term dominates, |Delta_c| >= 0.1 eps. Its weight
      // Delta/(Delta^2 + eps^2) vanishes at Delta = 0, so within |Delta_c| < ~eps^2 / min|Delta_j| of
      // the locus (here 1e-6; 1e-12 with the default eps = 1e-6) the other minors' terms decide.
      if (std::abs(dc) >= 0.1 * eps) {
        const double rate = (dc > 0 ? 1.0 : -1.0) * grad_d[locus.minor].dot(g);
        EXPECT_GT(rate, 0.0) << "minor " << locus.minor << " offset " << offset << ": gradient "
                             << g.transpose() << " does not push |minor| = " << std::abs(dc)
                             << " up";
      }
    }
  }
}

// ---- Products of many minors ----

TEST(ScaledProduct, NeitherUnderflowsNorOverflowsInFloat) {
  ScaledProduct<float> small, large, with_zero;
  double log_small = 0, log_large = 0;
  for (int i = 0; i < 60; ++i) {
    const float a = 1e-3f * (1.0f + 0.01f * static_cast<float>(i));  // the plain product is 1e-180
    const float b = -7e3f;
    small.multiply(a);
    large.multiply(b);
    with_zero.multiply(i == 30 ? 0.0f : a);
    log_small += std::log(static_cast<double>(a));
    log_large += std::log(7e3);
  }
  EXPECT_NEAR(small.log_abs(), log_small, 1e-5 * std::abs(log_small));
  EXPECT_NEAR(large.log_abs(), log_large, 1e-5 * log_large);
  EXPECT_FALSE(small.is_zero());
  EXPECT_TRUE(with_zero.is_zero());
}

// The guard's factor prod(Delta^2 + eps^2)^(1/(2p)) / p, by its series where every minor is far
// from eps and by logarithms elsewhere, against the same product in long double: both routes, and
// the switch between them (eps swept across it), within a few rounding units.
template <typename Scalar>
void check_guarded_gradient_scale(double tolerance) {
  std::mt19937 rng(321u);
  std::uniform_real_distribution<double> minor(0.05, 2.0), sign(-1.0, 1.0);
  for (int p : {1, 3, 7, 35}) {
    for (double eps : {1e-12, 1e-6, 1e-4, 1e-3, 3e-3, 1e-2, 3e-2, 0.1, 1.0}) {
      ScaledProduct<Scalar> product, product_reg;
      long double log_reg = 0, log_abs = 0;
      for (int c = 0; c < p; ++c) {
        const Scalar d = static_cast<Scalar>((sign(rng) < 0 ? -1.0 : 1.0) * minor(rng));
        const Scalar e = static_cast<Scalar>(eps);
        product.multiply(d);
        product_reg.multiply(d * d + e * e);
        log_reg += std::log(static_cast<long double>(d) * d + static_cast<long double>(e) * e);
        log_abs += std::log(std::abs(static_cast<long double>(d)));
      }
      const Scalar measure = static_cast<Scalar>(std::exp(log_abs / p));
      const long double expected = std::exp(log_reg / (2 * p)) / p;
      const Scalar scale = guarded_gradient_scale(product, product_reg, measure, p);
      EXPECT_NEAR(static_cast<double>(static_cast<long double>(scale) / expected), 1.0, tolerance)
          << "p " << p << " eps " << eps;
    }
  }
}

TEST(MinorGuard, GradientScaleMatchesTheProductOnBothRoutesDouble) {
  check_guarded_gradient_scale<double>(2e-15);
}
TEST(MinorGuard, GradientScaleMatchesTheProductOnBothRoutesFloat) {
  check_guarded_gradient_scale<float>(2e-6);
}

// 66 minors of about 1e-2 each: their plain product (1e-132) is far below float's range; H and its
// gradient in float agree with double.
TEST(MinorMeasureGradient, ManySmallMinorsInFloatMatchDouble) {
  std::mt19937 rng(123u);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  Mat<double, 2, 12> J;
  std::array<Mat<double, 2, 12>, 12> dJ;
  for (int i = 0; i < J.size(); ++i) J.data()[i] = u(rng) + (i % 2 == 0 ? 0.12 * (i / 2 % 3) : 0.0);
  for (auto& d : dJ) {
    for (int i = 0; i < d.size(); ++i) d.data()[i] = u(rng);
  }
  const Mat<float, 2, 12> Jf = J.cast<float>();
  std::array<Mat<float, 2, 12>, 12> dJf;
  for (int k = 0; k < 12; ++k) dJf[k] = dJ[k].cast<float>();
  const auto md = minor_measure_with_gradient(
      Mat<double, 2, 12>(Jf.cast<double>()),
      [&] {
        std::array<Mat<double, 2, 12>, 12> r;
        for (int k = 0; k < 12; ++k) r[k] = dJf[k].cast<double>();
        return r;
      }(),
      1e-9);
  const auto mf = minor_measure_with_gradient(Jf, dJf, 1e-9f);
  ASSERT_GT(md.measure, 1e-4);
  ASSERT_LT(md.smallest_abs_minor, 1e-2);
  EXPECT_NEAR(mf.measure, md.measure, 1e-4 * md.measure);
  EXPECT_TRUE(near_matrix(mf.gradient, md.gradient, 1e-3 * md.gradient.norm()));
}

// ---- One degree of redundancy: W from one right inverse ----

// The minor measure's gradient for N = M + 1 (M >= 4) takes every adjugate from one right inverse;
// here it is compared with the sum over minors of Jacobi's formula with each minor's own
// full-pivoting adjugate (a second algorithm), with every minor kept and with one masked out, on
// random J and on a J whose condition number sends it to the per-minor fallback.
template <int M, int N>
Vec<double, N> per_minor_gradient(const Mat<double, M, N>& J,
                                  const std::array<Mat<double, M, N>, N>& dJ, double eps,
                                  const MinorMask<N, M>& mask) {
  using S = Subsets<N, M>;
  Vec<double, N> g = Vec<double, N>::Zero();
  double log_reg = 0;
  int p = 0;
  for (int c = 0; c < S::kCount; ++c) {
    if (!mask.kept[c]) continue;
    const auto& s = S::kAll[c];
    const auto da = full_pivot_det_adj<double, M>(sub_jacobian(J, s));
    const double reg = da.det * da.det + eps * eps;
    log_reg += std::log(reg);
    ++p;
    for (int k = 0; k < N; ++k) {
      double tr = 0;
      for (int j = 0; j < M; ++j) tr += da.adj.row(j).dot(dJ[k].col(s[j]));
      g[k] += da.det / reg * tr;
    }
  }
  return g * std::exp(log_reg / (2 * p)) / p;
}

template <int M>
void check_one_redundancy(unsigned seed) {
  constexpr int N = M + 1;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01;
  auto mask_one_out = MinorMask<N, M>::all();
  mask_one_out.kept[2] = false;
  double worst = 0;
  for (int t = 0; t < 40; ++t) {
    Mat<double, M, N> J;
    std::array<Mat<double, M, N>, N> dJ;
    for (int i = 0; i < J.size(); ++i) J.data()[i] = n01(rng);
    if (t % 4 == 3) J.row(0) *= 1e-5;  // kappa ~ 1e5 > 8e3: the per-minor fallback
    for (auto& d : dJ)
      for (int i = 0; i < d.size(); ++i) d.data()[i] = n01(rng);
    for (const auto& mask : {MinorMask<N, M>::all(), mask_one_out}) {
      for (double eps : {1e-6, 0.5}) {
        const auto got = minor_measure_with_gradient(J, dJ, eps, mask);
        const Vec<double, N> ref = per_minor_gradient<M, N>(J, dJ, eps, mask);
        EXPECT_TRUE(near_matrix(got.gradient, ref, 1e-10 * ref.norm()))
            << "trial " << t << " eps " << eps;
        worst = std::max(worst, (got.gradient - ref).norm() / ref.norm());
        // With the caller's J^+ as the right inverse (what the proposed law passes).
        // (A threshold below every sigma_min here, so that the ill-conditioned J is not damped either:
        // its kappa, not damping, must send it to the per-minor route.)
        const auto pinv = pseudo_inverse(J, DampingConfig<double>{1e-12});
        ASSERT_FALSE(pinv.damped);
        const KnownRightInverse<double, M, N> known{&pinv.matrix, J.norm() / pinv.sigma_min};
        const auto shared = minor_measure_with_gradient(J, dJ, eps, mask, known);
        EXPECT_TRUE(near_matrix(shared.gradient, ref, 1e-10 * ref.norm()))
            << "trial " << t << " eps " << eps;
        EXPECT_EQ(shared.measure, got.measure);
      }
    }
  }
  ::testing::Test::RecordProperty("max_relative_error", sci(worst));
}

TEST(MinorMeasureGradient, OneRedundancyMatchesPerMinorAdjugatesFourByFive) {
  check_one_redundancy<4>(61u);
}
TEST(MinorMeasureGradient, OneRedundancyMatchesPerMinorAdjugatesSixBySeven) {
  check_one_redundancy<6>(62u);
}

}  // namespace
}  // namespace minorctl::test
