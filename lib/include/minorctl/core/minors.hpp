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
#include <limits>

#include "minorctl/core/adjugate.hpp"
#include "minorctl/core/cholesky.hpp"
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
    return lu_determinant<Scalar, M>(A);
  }
}

// All C(N, M) minors of J, lexicographic; the masked ones are 0.
template <typename Scalar, int M, int N>
Vec<Scalar, binomial(N, M)> minors(const Mat<Scalar, M, N>& J,
                                   const MinorMask<N, M>& mask = MinorMask<N, M>::all()) {
  using S = Subsets<N, M>;
  Vec<Scalar, S::kCount> d;
  for (int c = 0; c < S::kCount; ++c) {
    d[c] = mask.kept[c] ? minor_determinant<Scalar, M>(sub_jacobian(J, S::kAll[c])) : Scalar(0);
  }
  return d;
}

// A product of many factors kept as mantissa x 2^exponent, so that the product of 35 small minors
// neither underflows nor overflows in float; its logarithm costs one log instead of one per factor.
template <typename Scalar>
class ScaledProduct {
 public:
  void multiply(Scalar f) {
    using std::abs;
    mantissa_ *= f;
    const Scalar a = abs(mantissa_);
    if (a < kLow || a > kHigh) {  // rare: renormalise to [0.5, 1)
      int e = 0;
      mantissa_ = std::frexp(mantissa_, &e);
      exponent_ += e;
    }
  }
  bool is_zero() const { return mantissa_ == Scalar(0); }
  // |this| / other^2, for a nonzero other.
  Scalar ratio_to_square_of(const ScaledProduct& other) const {
    using std::abs;
    const Scalar r = abs(mantissa_) / (other.mantissa_ * other.mantissa_);
    const int e = exponent_ - 2 * other.exponent_;
    return e == 0 ? r : std::ldexp(r, e);
  }
  // log |product|; -inf for a zero product.
  Scalar log_abs() const {
    using std::abs;
    using std::log;
    return log(abs(mantissa_)) + Scalar(exponent_) * Scalar(0.69314718055994530942);
  }

 private:
  static constexpr Scalar kLow = Scalar(1.0 / 1152921504606846976.0);  // 2^-60
  static constexpr Scalar kHigh = Scalar(1152921504606846976.0);       // 2^60
  Scalar mantissa_ = Scalar(1);
  int exponent_ = 0;
};

// Eq. (7): H = |prod Delta|^(1/p) from the product of the p kept minors (0 if one is 0).
template <typename Scalar>
Scalar minor_measure_of(const ScaledProduct<Scalar>& product, int p) {
  using std::exp;
  return (p == 0 || product.is_zero()) ? Scalar(0) : exp(product.log_abs() / Scalar(p));
}

// Eq. (7) over the minors the mask keeps.
template <typename Scalar, int P, int N, int M>
Scalar minor_measure(const Vec<Scalar, P>& d, const MinorMask<N, M>& mask) {
  static_assert(P == MinorMask<N, M>::kCount);
  ScaledProduct<Scalar> product;
  int p = 0;
  for (int i = 0; i < P; ++i) {
    if (!mask.kept[i]) continue;
    product.multiply(d[i]);
    ++p;
  }
  return minor_measure_of(product, p);
}

// Eq. (7) with every minor kept.
template <typename Scalar, int P>
Scalar minor_measure(const Vec<Scalar, P>& d) {
  ScaledProduct<Scalar> product;
  for (int i = 0; i < P; ++i) product.multiply(d[i]);
  return minor_measure_of(product, P);
}

template <typename Scalar, int N, int P>
struct MinorMeasure {
  Vec<Scalar, P> minors;    // Delta_c, lexicographic subsets; masked ones 0
  Scalar measure = 0;       // H of Eq. (7) over the kept minors
  Vec<Scalar, N> gradient;  // dH/dtheta (guarded, see minor_measure_with_gradient)
  // d log H / d theta (guarded the same way): (1/p) sum_c Delta_c grad Delta_c / (Delta_c^2 + eps^2).
  // Unlike dH/dtheta it does not change when a task row of J is rescaled (a unit, the arm's size):
  // that multiplies every minor by the same factor, which log H turns into a constant.
  Vec<Scalar, N> log_gradient;
  Scalar smallest_abs_minor = 0;  // over the kept minors
};

// A right inverse of J that the caller already has (J R = I to rounding: an undamped J^+) and the
// condition estimate it was found at, kappa = ||J||_F / sigma with sigma <= sigma_min(J). The
// proposed law computes J^+ anyway; passing it spares the minors a second Cholesky factor.
template <typename Scalar, int M, int N>
struct KnownRightInverse {
  const Mat<Scalar, N, M>* matrix = nullptr;
  Scalar kappa = 0;
};

// R = J^T (J J^T)^-1 through the Cholesky factor L of J J^T, and kappa^2 = ||J||_F^2 ||L^-1||_F^2;
// false if J J^T is not positive definite. Its own call, so that its temporaries are not on the
// stack when the caller already has a right inverse.
template <typename Scalar, int M, int N>
[[gnu::noinline]] bool cholesky_right_inverse(const Mat<Scalar, M, N>& J, Mat<Scalar, N, M>& R,
                                              Scalar& kappa2) {
  Mat<Scalar, M, M> L;
  if (!cholesky<Scalar, M>(Mat<Scalar, M, M>(J * J.transpose()), L)) return false;
  const Mat<Scalar, M, M> L_inv = lower_triangular_inverse<Scalar, M>(L);
  kappa2 = J.squaredNorm() * L_inv.squaredNorm();
  const Mat<Scalar, M, N> Y = L_inv * J;
  R = Y.transpose() * L_inv;
  return true;
}

// The weighted adjugate sum W of minor_measure_with_gradient for one degree of redundancy
// (N = M + 1), from one right inverse instead of one adjugate per minor. With Delta_o the minor
// without column o, n_o = (-1)^o Delta_o is a null vector of J (the generalised cross product),
// and for any R with J R = I the matrix R - n R.row(o) / n_o is a right inverse whose row o is
// zero, so A_o^-1 is it without row o and
//   adj(A_o) = Delta_o R_{-o} - (-1)^o n_{-o} R.row(o),
// with no division by Delta_o. Summed with the weights w_o (a_o = w_o Delta_o, b_o = w_o (-1)^o)
// over the kept minors, the terms of row i's own minor cancel (n_i b_i = a_i), leaving
//   W^T = (sum_o a_o) R - n (sum_o b_o R.row(o)).
// R is the caller's (KnownRightInverse) or J^T (J J^T)^-1 by Cholesky; either way its relative
// error grows like kappa^2 eps, so the path is taken only for kappa <= eps^-1/4 (about 8e3 in
// double, 50 in float), kappa = ||J||_F ||L^-1||_F >= ||J||_F / sigma_min here; otherwise, and at
// rank-deficient J, false, and the caller takes one adjugate per minor.
template <typename Scalar, int M, int N>
bool one_redundancy_weights(const Mat<Scalar, M, N>& J, const Vec<Scalar, N>& omitted_minor,
                            const Vec<Scalar, N>& weight, const MinorMask<N, M>& mask,
                            const KnownRightInverse<Scalar, M, N>& known, Mat<Scalar, M, N>& W) {
  static_assert(N == M + 1);
  const Scalar eps_machine = Eigen::NumTraits<Scalar>::epsilon();
  Mat<Scalar, N, M> own;  // J^T (J J^T)^-1 when the caller has none
  const Mat<Scalar, N, M>* right_inverse = known.matrix;
  Scalar kappa2 = known.kappa * known.kappa;
  if (right_inverse == nullptr) {
    if (!cholesky_right_inverse<Scalar, M, N>(J, own, kappa2)) return false;
    right_inverse = &own;
  }
  if (!(kappa2 * kappa2 * eps_machine <= Scalar(1))) return false;  // kappa^4 eps <= 1, also NaN
  const Mat<Scalar, N, M>& R = *right_inverse;
  Vec<Scalar, N> n;
  Scalar a_sum = 0;
  Eigen::Matrix<Scalar, 1, M> b_sum = Eigen::Matrix<Scalar, 1, M>::Zero();
  for (int o = 0; o < N; ++o) {
    const Scalar parity = (o % 2 == 0) ? Scalar(1) : Scalar(-1);
    n[o] = parity * omitted_minor[o];
    // Subset c of Subsets<N, N - 1> (lexicographic) leaves out column N - 1 - c.
    if (!mask.kept[N - 1 - o]) continue;
    a_sum += weight[o] * omitted_minor[o];
    b_sum += (weight[o] * parity) * R.row(o);
  }
  W = (a_sum * R - n * b_sum).transpose();
  return true;
}

// The per-minor route to W: each kept minor's determinant (into minors) and adjugate, weighted.
// Its own call, so that its adjugate temporaries are not on the stack of the one-redundancy route.
template <typename Scalar, int M, int N>
[[gnu::noinline]] void per_minor_weights(const Mat<Scalar, M, N>& J, Scalar eps2,
                                         const MinorMask<N, M>& mask,
                                         Vec<Scalar, binomial(N, M)>& minors,
                                         Mat<Scalar, M, N>& W) {
  using S = Subsets<N, M>;
  W.setZero();
  for (int c = 0; c < S::kCount; ++c) {
    if (!mask.kept[c]) continue;
    const auto& s = S::kAll[c];
    const DetAdj<Scalar, M> da = det_adj<Scalar, M>(sub_jacobian(J, s));
    minors[c] = da.det;
    const Scalar weight = da.det / (da.det * da.det + eps2);  // d log sqrt(det^2 + eps^2) / d det
    // tr(adj(A) dA) = sum_j adj(A).row(j) . dA.col(j), dA.col(j) = dJ_k.col(s_j).
    for (int j = 0; j < M; ++j) W.col(s[j]) += weight * da.adj.row(j).transpose();
  }
}

// The factor prod(Delta_c^2 + eps^2)^(1/(2p)) / p of the guarded gradient, from the products of
// |Delta_c| and of Delta_c^2 + eps^2 and H = |prod Delta_c|^(1/p). It is H q^(1/(2p)) / p with
// q = prod(1 + eps^2 / Delta_c^2). Where q - 1 = u is below 2^-(digits/3) (every minor far from
// eps, the usual case), (1 + u)^a with a = 1/(2p) is taken to second order, whose error
// a(1-a)(2-a)/6 u^3 <= u^3/16 is below the rounding unit; this spares a log and an exp per step.
template <typename Scalar>
Scalar guarded_gradient_scale(const ScaledProduct<Scalar>& product,
                              const ScaledProduct<Scalar>& product_reg, Scalar measure, int p) {
  using std::exp;
  constexpr Scalar kSeriesLimit =
      Scalar(1) / Scalar(1ull << (std::numeric_limits<Scalar>::digits / 3));
  if (!product.is_zero()) {
    const Scalar u = product_reg.ratio_to_square_of(product) - Scalar(1);
    if (u <= kSeriesLimit) {  // false for NaN
      const Scalar a = Scalar(1) / Scalar(2 * p);
      return measure * (Scalar(1) + a * u * (Scalar(1) + Scalar(0.5) * (a - Scalar(1)) * u)) /
             Scalar(p);
    }
  }
  return exp(product_reg.log_abs() / Scalar(2 * p)) / Scalar(p);
}

// H and its gradient. d Delta_c / d theta_k = tr(adj(A_c) dA_c/dtheta_k) (Jacobi's formula), so
// dH/dtheta = H/p * sum_c (d Delta_c/d theta) / Delta_c over the kept minors.
// Guard: near a zero minor 1/Delta_c diverges. Each |Delta_c| is replaced by
// sqrt(Delta_c^2 + eps^2) in the gradient, which equals the exact gradient to relative order
// (eps/Delta_c)^2 and stays bounded (|Delta/(Delta^2+eps^2)| <= 1/(2 eps)) with its sign kept,
// so the null-space term still pushes the minor away from zero. eps has the unit of a minor
// (m^M for a positioning arm).
// Cost: the sum over minors is taken once, as the M x N matrix W whose column s_j collects
// w_c adj(A_c)^T e_j with w_c = Delta_c / (Delta_c^2 + eps^2); then dH/dtheta_k is the Frobenius
// product <W, dJ/dtheta_k> (N M^2 operations in all instead of N p M^2).
template <typename Scalar, int M, int N>
MinorMeasure<Scalar, N, binomial(N, M)> minor_measure_with_gradient(
    const Mat<Scalar, M, N>& J,
    const std::array<Mat<Scalar, M, N>, static_cast<std::size_t>(N)>& dJ, Scalar eps,
    const MinorMask<N, M>& mask = MinorMask<N, M>::all(),
    const KnownRightInverse<Scalar, M, N>& known = {}) {
  using std::abs;
  using S = Subsets<N, M>;
  constexpr int P = S::kCount;
  MinorMeasure<Scalar, N, P> out;
  out.minors.setZero();
  const Scalar eps2 = eps * eps;
  Mat<Scalar, M, N> W;
  bool have_w = false;
  if constexpr (M >= 4 && N == M + 1) {
    // Every minor's determinant (masked ones too: n needs them), then W from one right inverse.
    Vec<Scalar, N> omitted, weight;  // by omitted column o = N - 1 - c
    for (int c = 0; c < P; ++c) {
      const Scalar det = lu_determinant<Scalar, M>(sub_jacobian(J, S::kAll[c]));
      omitted[N - 1 - c] = det;
      weight[N - 1 - c] = det / (det * det + eps2);
    }
    have_w = one_redundancy_weights<Scalar, M, N>(J, omitted, weight, mask, known, W);
    if (have_w) {
      for (int c = 0; c < P; ++c) out.minors[c] = mask.kept[c] ? omitted[N - 1 - c] : Scalar(0);
    }
  }
  if (!have_w) per_minor_weights<Scalar, M, N>(J, eps2, mask, out.minors, W);
  ScaledProduct<Scalar> product, product_reg;  // prod |Delta_c| and prod (Delta_c^2 + eps^2)
  int p = 0;
  for (int c = 0; c < P; ++c) {
    if (!mask.kept[c]) continue;
    const Scalar det = out.minors[c];
    product.multiply(det);
    product_reg.multiply(det * det + eps2);
    out.smallest_abs_minor =
        (p == 0 || abs(det) < out.smallest_abs_minor) ? abs(det) : out.smallest_abs_minor;
    ++p;
  }
  if (p == 0) {
    out.gradient.setZero();
    out.log_gradient.setZero();
    return out;
  }
  out.measure = minor_measure_of(product, p);  // Eq. (7)
  const Scalar scale = guarded_gradient_scale(product, product_reg, out.measure, p);
  const Scalar inv_p = Scalar(1) / Scalar(p);
  for (int k = 0; k < N; ++k) {
    const Scalar w_dot_dJ = W.cwiseProduct(dJ[k]).sum();
    out.gradient[k] = scale * w_dot_dJ;
    out.log_gradient[k] = inv_p * w_dot_dJ;
  }
  return out;
}

}  // namespace minorctl
