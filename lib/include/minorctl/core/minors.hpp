#pragma once
// The m-th order minors of J and the minor measure H of Eq. (7) with its analytic gradient.
//
// Minor c is Delta_c = det J[:, s_c] for the c-th subset s_c of Subsets<N, M> (lexicographic).
// For the 3R arm that gives (d12, d13, d23). The paper's Eq. (11) writes the product as
// det[J1 J2] det[J2 J3] det[J3 J1] = -d12 d13 d23: the same |product|, hence the same H from
// Eq. (7), but the opposite sign of the raw product (see docs/theory.md).
//
// A MinorMask leaves out the minors that are zero by the arm's structure: they are reported as
// 0, and H is the product over the p kept ones, p = mask.kept_count().
#include <array>
#include <cmath>
#include <cstddef>

#include "minorctl/core/adjugate.hpp"
#include "minorctl/core/combinatorics.hpp"
#include "minorctl/core/minor_mask.hpp"
#include "minorctl/core/types.hpp"

namespace minorctl {

// The M x M matrix of the columns of J that the subset names.
template <typename Scalar, int M, int N, typename Subset>
Mat<Scalar, M, M> sub_jacobian(const Mat<Scalar, M, N>& J, const Subset& subset) {
  static_assert(std::tuple_size_v<Subset> == static_cast<std::size_t>(M));
  Mat<Scalar, M, M> A;
  for (int i = 0; i < M; ++i) A.col(i) = J.col(subset[i]);
  return A;
}

template <typename Scalar, int M>
Scalar minor_determinant(const Mat<Scalar, M, M>& A) {
  if constexpr (M <= 4) {
    return A.determinant();  // Eigen's closed form
  } else {
    return lu_det_adj<Scalar, M>(A).det;
  }
}

// All C(N, M) minors of J, lexicographic; the masked ones are 0.
template <typename Scalar, int M, int N>
Vec<Scalar, binomial(N, M)> minors(const Mat<Scalar, M, N>& J, const MinorMask<N, M>& mask = MinorMask<N, M>::all()) {
  using S = Subsets<N, M>;
  Vec<Scalar, S::kCount> d;
  for (int c = 0; c < S::kCount; ++c) {
    d[c] = mask.kept[c] ? minor_determinant<Scalar, M>(sub_jacobian(J, S::kAll[c])) : Scalar(0);
  }
  return d;
}

// Eq. (7): H = |prod_i Delta_i|^(1/p) over the kept minors. Summed in logarithms so that a product
// of many small minors does not underflow in float.
template <typename Scalar, int P, int N, int M>
Scalar minor_measure(const Vec<Scalar, P>& d, const MinorMask<N, M>& mask) {
  static_assert(P == MinorMask<N, M>::kCount);
  using std::abs;
  using std::exp;
  using std::log;
  Scalar log_sum = 0;
  int p = 0;
  for (int i = 0; i < P; ++i) {
    if (!mask.kept[i]) continue;
    if (d[i] == Scalar(0)) return Scalar(0);
    log_sum += log(abs(d[i]));
    ++p;
  }
  return p == 0 ? Scalar(0) : exp(log_sum / Scalar(p));
}

// Eq. (7) with every minor kept.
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
  Vec<Scalar, P> minors;        // Delta_c, lexicographic subsets; masked ones 0
  Scalar measure = 0;           // H of Eq. (7) over the kept minors
  Vec<Scalar, N> gradient;      // dH/dtheta (guarded, see minor_measure_with_gradient)
  Scalar smallest_abs_minor = 0;  // over the kept minors
};

// H and its gradient. d Delta_c / d theta_k = tr(adj(A_c) dA_c/dtheta_k) (Jacobi's formula), so
// dH/dtheta = H/p * sum_c (d Delta_c/d theta) / Delta_c over the kept minors.
// Guard: near a zero minor 1/Delta_c diverges. Each |Delta_c| is replaced by
// sqrt(Delta_c^2 + eps^2) in the gradient, which equals the exact gradient to relative order
// (eps/Delta_c)^2 and stays bounded (|Delta/(Delta^2+eps^2)| <= 1/(2 eps)) with its sign kept,
// so the null-space term still pushes the minor away from zero. eps has the unit of a minor
// (m^M for a positioning arm).
template <typename Scalar, int M, int N>
MinorMeasure<Scalar, N, binomial(N, M)> minor_measure_with_gradient(
    const Mat<Scalar, M, N>& J, const std::array<Mat<Scalar, M, N>, static_cast<std::size_t>(N)>& dJ,
    Scalar eps, const MinorMask<N, M>& mask = MinorMask<N, M>::all()) {
  using std::abs;
  using std::exp;
  using std::log;
  using S = Subsets<N, M>;
  constexpr int P = S::kCount;
  MinorMeasure<Scalar, N, P> out;
  out.gradient.setZero();
  out.minors.setZero();
  Scalar log_reg = 0;
  Scalar smallest = 0;
  bool first = true;
  int p = 0;
  const Scalar eps2 = eps * eps;
  for (int c = 0; c < P; ++c) {
    if (!mask.kept[c]) continue;
    const auto& s = S::kAll[c];
    const DetAdj<Scalar, M> da = det_adj<Scalar, M>(sub_jacobian(J, s));
    const Scalar det = da.det;
    out.minors[c] = det;
    const Scalar reg = det * det + eps2;
    log_reg += log(reg);
    const Scalar weight = det / reg;  // d log sqrt(det^2 + eps^2) / d det
    for (int k = 0; k < N; ++k) {
      // tr(adj(A) dA) = sum_j adj(A).row(j) . dA.col(j), dA.col(j) = dJ_k.col(s_j).
      Scalar tr = 0;
      for (int j = 0; j < M; ++j) tr += da.adj.row(j).dot(dJ[k].col(s[j]));
      out.gradient[k] += weight * tr;
    }
    smallest = (first || abs(det) < smallest) ? abs(det) : smallest;
    first = false;
    ++p;
  }
  out.measure = minor_measure<Scalar, P, N, M>(out.minors, mask);
  if (p > 0) out.gradient *= exp(log_reg / Scalar(2 * p)) / Scalar(p);
  out.smallest_abs_minor = smallest;
  return out;
}

}  // namespace minorctl
