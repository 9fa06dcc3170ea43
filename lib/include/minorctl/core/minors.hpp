#pragma once
// The m-th order minors of J and the minor measure H of Eq. (7) with its analytic gradient.
//
// Minor c is Delta_c = det J[:, s_c] for the c-th subset s_c of Subsets<N, M> (lexicographic).
// For the 3R arm that gives (d12, d13, d23). The paper's Eq. (11) writes the product as
// det[J1 J2] det[J2 J3] det[J3 J1] = -d12 d13 d23: the same |product|, hence the same H from
// Eq. (7), but the opposite sign of the raw product (see docs/theory.md).
#include <array>
#include <cmath>
#include <cstddef>

#include "minorctl/core/combinatorics.hpp"
#include "minorctl/core/types.hpp"

namespace minorctl {

// adj(A), defined also where A is singular (unlike det(A) A^-1).
template <typename Scalar, int M>
Mat<Scalar, M, M> adjugate(const Mat<Scalar, M, M>& A) {
  Mat<Scalar, M, M> adj;
  if constexpr (M == 1) {
    adj(0, 0) = Scalar(1);
  } else if constexpr (M == 2) {
    adj << A(1, 1), -A(0, 1), -A(1, 0), A(0, 0);
  } else {
    for (int r = 0; r < M; ++r) {
      for (int c = 0; c < M; ++c) {
        Mat<Scalar, M - 1, M - 1> sub;
        for (int i = 0, ii = 0; i < M; ++i) {
          if (i == r) continue;
          for (int j = 0, jj = 0; j < M; ++j) {
            if (j == c) continue;
            sub(ii, jj++) = A(i, j);
          }
          ++ii;
        }
        const Scalar cof = ((r + c) % 2 == 0 ? Scalar(1) : Scalar(-1)) * sub.determinant();
        adj(c, r) = cof;  // adjugate = transpose of the cofactor matrix
      }
    }
  }
  return adj;
}

// The M x M matrix of the columns of J that the subset names.
template <typename Scalar, int M, int N, typename Subset>
Mat<Scalar, M, M> sub_jacobian(const Mat<Scalar, M, N>& J, const Subset& subset) {
  static_assert(std::tuple_size_v<Subset> == static_cast<std::size_t>(M));
  Mat<Scalar, M, M> A;
  for (int i = 0; i < M; ++i) A.col(i) = J.col(subset[i]);
  return A;
}

// All C(N, M) minors of J, lexicographic.
template <typename Scalar, int M, int N>
Vec<Scalar, binomial(N, M)> minors(const Mat<Scalar, M, N>& J) {
  using S = Subsets<N, M>;
  Vec<Scalar, S::kCount> d;
  for (int c = 0; c < S::kCount; ++c) d[c] = sub_jacobian(J, S::kAll[c]).determinant();
  return d;
}

// Eq. (7): H = |prod_i Delta_i|^(1/p), p = C(N, M). Summed in logarithms so that a product of
// many small minors does not underflow in float.
template <typename Scalar, int P>
Scalar minor_measure(const Vec<Scalar, P>& d) {
  using std::abs;
  using std::exp;
  using std::log;
  Scalar log_sum = 0;
  for (int i = 0; i < P; ++i) {
    if (d[i] == Scalar(0)) return Scalar(0);
    log_sum += log(abs(d[i]));
  }
  return exp(log_sum / Scalar(P));
}

template <typename Scalar, int N, int P>
struct MinorMeasure {
  Vec<Scalar, P> minors;        // Delta_c, lexicographic subsets
  Scalar measure = 0;           // H of Eq. (7)
  Vec<Scalar, N> gradient;      // dH/dtheta (guarded, see minor_measure_with_gradient)
  Scalar smallest_abs_minor = 0;
};

// H and its gradient. d Delta_c / d theta_k = tr(adj(A_c) dA_c/dtheta_k) (Jacobi's formula), so
// dH/dtheta = H/p * sum_c (d Delta_c/d theta) / Delta_c.
// Guard: near a zero minor 1/Delta_c diverges. Each |Delta_c| is replaced by
// sqrt(Delta_c^2 + eps^2) in the gradient, which equals the exact gradient to relative order
// (eps/Delta_c)^2 and stays bounded (|Delta/(Delta^2+eps^2)| <= 1/(2 eps)) with its sign kept,
// so the null-space term still pushes the minor away from zero. eps has the unit of a minor
// (m^M for a positioning arm).
template <typename Scalar, int M, int N>
MinorMeasure<Scalar, N, binomial(N, M)> minor_measure_with_gradient(
    const Mat<Scalar, M, N>& J, const std::array<Mat<Scalar, M, N>, static_cast<std::size_t>(N)>& dJ,
    Scalar eps) {
  using std::abs;
  using std::exp;
  using std::log;
  using S = Subsets<N, M>;
  constexpr int P = S::kCount;
  MinorMeasure<Scalar, N, P> out;
  out.gradient.setZero();
  Scalar log_reg = 0;
  Scalar smallest = 0;
  const Scalar eps2 = eps * eps;
  for (int c = 0; c < P; ++c) {
    const Mat<Scalar, M, M> A = sub_jacobian(J, S::kAll[c]);
    const Scalar det = A.determinant();
    const Mat<Scalar, M, M> adj = adjugate<Scalar, M>(A);
    out.minors[c] = det;
    const Scalar reg = det * det + eps2;
    log_reg += log(reg);
    const Scalar weight = det / reg;  // d log sqrt(det^2 + eps^2) / d det
    for (int k = 0; k < N; ++k) {
      const Mat<Scalar, M, M> dA = sub_jacobian(dJ[k], S::kAll[c]);
      out.gradient[k] += weight * (adj.transpose().cwiseProduct(dA)).sum();
    }
    smallest = (c == 0 || abs(det) < smallest) ? abs(det) : smallest;
  }
  out.measure = minor_measure<Scalar, P>(out.minors);
  out.gradient *= exp(log_reg / Scalar(2 * P)) / Scalar(P);
  out.smallest_abs_minor = smallest;
  return out;
}

}  // namespace minorctl
