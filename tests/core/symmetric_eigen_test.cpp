// FixedSelfAdjointEigenSolver (core/symmetric_eigen.hpp) against Eigen::SelfAdjointEigenSolver: the
// same bits (memcmp) for eigenvalues, eigenvectors and the convergence flag, sizes 2..8, float and
// double, eigenvalues only and with eigenvectors, on inputs as the core passes them (an evaluated
// J J^T as smallest_eigenvalue gets it, the expression J^T J as null_space_basis gives it), on random
// symmetric matrices with coefficient bounds from 1e-3 to 7e3, and on the cases with their own
// branches (zero matrix, diagonal, repeated eigenvalues, a zero subdiagonal). Exact equality is the
// requirement: the laws' outputs must not change by one bit (issue 24, item 8).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstring>
#include <string>
#include <utility>

#include "minorctl/core/splitmix64.hpp"
#include "minorctl/core/symmetric_eigen.hpp"
#include "minorctl/core/types.hpp"

namespace minorctl::test {
namespace {

constexpr int kSamplesPerKind = 200;

template <typename A, typename B>
bool same_bytes(const A& a, const B& b) {
  static_assert(sizeof(typename A::Scalar) == sizeof(typename B::Scalar));
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(typename A::Scalar) * a.size()) == 0;
}

template <typename Scalar>
Scalar uniform(SplitMix64& rng, double lo, double hi) {
  return static_cast<Scalar>(lo + (hi - lo) * rng.uniform01());
}

template <typename Scalar, int R, int C>
Mat<Scalar, R, C> random_matrix(SplitMix64& rng, double magnitude) {
  Mat<Scalar, R, C> m;
  for (int j = 0; j < C; ++j)
    for (int i = 0; i < R; ++i) m(i, j) = uniform<Scalar>(rng, -magnitude, magnitude);
  return m;
}

// Solves `input` with both solvers and compares every output bit; returns a failure naming the case.
template <typename Scalar, int N, typename Input>
::testing::AssertionResult same_solution(const Input& input, int options, const std::string& what) {
  Eigen::SelfAdjointEigenSolver<Mat<Scalar, N, N>> reference;
  FixedSelfAdjointEigenSolver<Mat<Scalar, N, N>> fixed;
  reference.compute(input, options);
  fixed.compute(input, options);
  const bool vectors = options == Eigen::ComputeEigenvectors;
  const char* mode = vectors ? "with eigenvectors" : "eigenvalues only";
  if (reference.info() != fixed.info())
    return ::testing::AssertionFailure() << what << ", " << mode << ": info differs";
  if (!same_bytes(reference.eigenvalues(), fixed.eigenvalues()))
    return ::testing::AssertionFailure()
           << what << ", " << mode << ": eigenvalues differ\nEigen "
           << reference.eigenvalues().transpose() << "\nfixed " << fixed.eigenvalues().transpose();
  if (vectors && !same_bytes(reference.eigenvectors(), fixed.eigenvectors()))
    return ::testing::AssertionFailure() << what << ", " << mode << ": eigenvectors differ\nEigen\n"
                                         << reference.eigenvectors() << "\nfixed\n"
                                         << fixed.eigenvectors();
  return ::testing::AssertionSuccess();
}

template <typename Scalar, int N, typename Input>
void expect_same(const Input& input, const std::string& what) {
  EXPECT_TRUE((same_solution<Scalar, N>(input, Eigen::EigenvaluesOnly, what)));
  EXPECT_TRUE((same_solution<Scalar, N>(input, Eigen::ComputeEigenvectors, what)));
}

template <typename Scalar, int N>
void check_size(SplitMix64& rng) {
  const std::string size = std::to_string(N) + "x" + std::to_string(N) + " ";
  for (int s = 0; s < kSamplesPerKind; ++s) {
    const std::string sample = " #" + std::to_string(s);
    // Random symmetric, magnitudes 1e-3 .. 7e3 (the solver scales by the largest coefficient).
    const double magnitude = 1e-3 * static_cast<double>(1 + s % 7) *
                             (s % 3 == 0   ? 1.0
                              : s % 3 == 1 ? 1e3
                                           : 1e6);
    const Mat<Scalar, N, N> B = random_matrix<Scalar, N, N>(rng, magnitude);
    const Mat<Scalar, N, N> A = B + B.transpose();
    expect_same<Scalar, N>(A, size + "random symmetric" + sample);
    // Only the lower triangle is read: an upper triangle of noise must not matter to either.
    expect_same<Scalar, N>(Mat<Scalar, N, N>(B),
                           size + "lower triangle of a non-symmetric B" + sample);
    // Gram matrices of a wide J (M = N - 1 .. 1 rows): positive semi-definite, rank M < N, as
    // null_space_basis passes J^T J (an expression) and smallest_eigenvalue an evaluated J J^T.
    const int rows = 1 + s % (N - 1 > 0 ? N - 1 : 1);
    Mat<Scalar, N, N> J = Mat<Scalar, N, N>::Zero();
    J.topRows(rows) = random_matrix<Scalar, N, N>(rng, 1.0).topRows(rows);
    expect_same<Scalar, N>(J.transpose() * J,
                           size + "J^T J expression, rank " + std::to_string(rows) + sample);
    const Mat<Scalar, N, N> G = J * J.transpose();
    expect_same<Scalar, N>(G, size + "evaluated J J^T" + sample);
  }
  // The branches random inputs do not reach: zero (scale 0), diagonal and repeated eigenvalues
  // (zero subdiagonal throughout), two decoupled blocks (one zero subdiagonal inside).
  expect_same<Scalar, N>(Mat<Scalar, N, N>(Mat<Scalar, N, N>::Zero()), size + "zero");
  expect_same<Scalar, N>(Mat<Scalar, N, N>(Mat<Scalar, N, N>::Identity()), size + "identity");
  Mat<Scalar, N, N> D = Mat<Scalar, N, N>::Zero();
  for (int i = 0; i < N; ++i) D(i, i) = static_cast<Scalar>(N - i);
  expect_same<Scalar, N>(D, size + "diagonal, descending");
  Mat<Scalar, N, N> blocks = random_matrix<Scalar, N, N>(rng, 1.0);
  blocks = (blocks + blocks.transpose()).eval();
  blocks.block(N / 2, 0, N - N / 2, N / 2).setZero();
  blocks.block(0, N / 2, N / 2, N - N / 2).setZero();
  expect_same<Scalar, N>(blocks, size + "two diagonal blocks");
}

template <typename Scalar, int... Sizes>
void check_sizes(std::integer_sequence<int, Sizes...>) {
  SplitMix64 rng(24);
  (check_size<Scalar, Sizes + 2>(rng), ...);
}

TEST(FixedSelfAdjointEigenSolver, BitIdenticalToEigenDouble) {
  check_sizes<double>(std::make_integer_sequence<int, 7>{});  // 2 .. 8
}

TEST(FixedSelfAdjointEigenSolver, BitIdenticalToEigenFloat) {
  check_sizes<float>(std::make_integer_sequence<int, 7>{});
}

}  // namespace
}  // namespace minorctl::test
