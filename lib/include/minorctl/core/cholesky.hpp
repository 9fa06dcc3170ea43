#pragma once
// The Cholesky factor of a small fixed-size symmetric positive definite matrix and the inverse of a
// lower triangle, in plain loops (Eigen's LLT is slower at 6 x 6): the pseudoinverse's bound on
// sigma_min and the right inverse of the minors' one-redundancy path share them.
#include <cmath>

#include "minorctl/core/types.hpp"

namespace minorctl {

// G = L L^T for a symmetric positive definite G; false (L unspecified) if a pivot is not positive.
template <typename Scalar, int M>
bool cholesky(const Mat<Scalar, M, M>& G, Mat<Scalar, M, M>& L) {
  using std::sqrt;
  for (int j = 0; j < M; ++j) {
    Scalar d = G(j, j);
    for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (!(d > Scalar(0))) return false;  // also NaN
    const Scalar l = sqrt(d);
    const Scalar inv = Scalar(1) / l;
    L(j, j) = l;
    for (int i = j + 1; i < M; ++i) {
      Scalar s = G(i, j);
      for (int k = 0; k < j; ++k) s -= L(i, k) * L(j, k);
      L(i, j) = s * inv;
    }
    for (int i = 0; i < j; ++i) L(i, j) = Scalar(0);
  }
  return true;
}

// L^-1 of a lower-triangular L with a non-zero diagonal, column by column.
template <typename Scalar, int M>
Mat<Scalar, M, M> lower_triangular_inverse(const Mat<Scalar, M, M>& L) {
  Mat<Scalar, M, M> X;
  Vec<Scalar, M> inv_diag;
  for (int i = 0; i < M; ++i) inv_diag[i] = Scalar(1) / L(i, i);
  for (int j = 0; j < M; ++j) {
    for (int i = 0; i < j; ++i) X(i, j) = Scalar(0);
    X(j, j) = inv_diag[j];
    for (int i = j + 1; i < M; ++i) {
      Scalar s = 0;
      for (int k = j; k < i; ++k) s -= L(i, k) * X(k, j);
      X(i, j) = s * inv_diag[i];
    }
  }
  return X;
}

}  // namespace minorctl
