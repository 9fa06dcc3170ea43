#pragma once
// det(A) and adj(A) of a small fixed-size matrix, defined also where A is singular (unlike
// det(A) A^-1): Jacobi's formula d det(A) = tr(adj(A) dA) needs the adjugate at a zero minor.
//
// M <= 3: closed-form cofactors. M >= 4: full-pivoting LU, P A Q = L U, with U = D U1 (D the
// pivots, U1 unit upper triangular). Then adj(A) = det(P) det(Q) Q U1^-1 adj(D) L^-1 P, where
// adj(D) = diag(prod_{j != i} d_j) needs no division, and U1 = D^-1 U divides only by the
// pivots above the last one. Full pivoting puts the smallest pivot last, so at rank N - 1 only
// d_N is zero and every division is by a non-zero pivot; at rank N - 2 or less the adjugate is
// exactly zero. About 2 M^3 operations instead of the M^2 (M-1)-size determinants of the
// cofactor expansion.
#include <array>
#include <cmath>

#include "minorctl/core/types.hpp"

namespace minorctl {

template <typename Scalar, int M>
struct DetAdj {
  Scalar det = 0;
  Mat<Scalar, M, M> adj;
};

template <typename Scalar, int M>
DetAdj<Scalar, M> cofactor_det_adj(const Mat<Scalar, M, M>& A) {
  static_assert(M <= 3, "the closed form is for M <= 3");
  DetAdj<Scalar, M> out;
  auto& adj = out.adj;
  if constexpr (M == 1) {
    adj(0, 0) = Scalar(1);
    out.det = A(0, 0);
  } else if constexpr (M == 2) {
    adj << A(1, 1), -A(0, 1), -A(1, 0), A(0, 0);
    out.det = A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0);
  } else {
    adj(0, 0) = A(1, 1) * A(2, 2) - A(1, 2) * A(2, 1);
    adj(0, 1) = A(0, 2) * A(2, 1) - A(0, 1) * A(2, 2);
    adj(0, 2) = A(0, 1) * A(1, 2) - A(0, 2) * A(1, 1);
    adj(1, 0) = A(1, 2) * A(2, 0) - A(1, 0) * A(2, 2);
    adj(1, 1) = A(0, 0) * A(2, 2) - A(0, 2) * A(2, 0);
    adj(1, 2) = A(0, 2) * A(1, 0) - A(0, 0) * A(1, 2);
    adj(2, 0) = A(1, 0) * A(2, 1) - A(1, 1) * A(2, 0);
    adj(2, 1) = A(0, 1) * A(2, 0) - A(0, 0) * A(2, 1);
    adj(2, 2) = A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0);
    out.det = A(0, 0) * adj(0, 0) + A(0, 1) * adj(1, 0) + A(0, 2) * adj(2, 0);
  }
  return out;
}

template <typename Scalar, int M>
DetAdj<Scalar, M> lu_det_adj(const Mat<Scalar, M, M>& A) {
  using std::abs;
  Mat<Scalar, M, M> lu = A;
  std::array<int, M> row{}, col{};  // P A Q = LU: row i of LU is row row[i] of A, column j is col[j]
  for (int i = 0; i < M; ++i) row[i] = col[i] = i;
  int swaps = 0;
  int rank = M;
  for (int k = 0; k < M; ++k) {
    int pr = k, pc = k;
    Scalar best = Scalar(-1);
    for (int i = k; i < M; ++i) {
      for (int j = k; j < M; ++j) {
        if (abs(lu(i, j)) > best) {
          best = abs(lu(i, j));
          pr = i;
          pc = j;
        }
      }
    }
    if (pr != k) {
      lu.row(k).swap(lu.row(pr));
      std::swap(row[k], row[pr]);
      ++swaps;
    }
    if (pc != k) {
      lu.col(k).swap(lu.col(pc));
      std::swap(col[k], col[pc]);
      ++swaps;
    }
    if (!(best > Scalar(0))) {  // the rest is zero (or NaN): rank k
      rank = k;
      break;
    }
    for (int i = k + 1; i < M; ++i) {
      lu(i, k) /= lu(k, k);
      for (int j = k + 1; j < M; ++j) lu(i, j) -= lu(i, k) * lu(k, j);
    }
  }
  DetAdj<Scalar, M> out;
  out.adj.setZero();
  if (rank < M - 1) return out;  // det = 0 and adj = 0
  const Scalar sign = (swaps % 2 == 0) ? Scalar(1) : Scalar(-1);
  Scalar det = sign;
  for (int i = 0; i < M; ++i) det *= lu(i, i);
  out.det = det;
  // adj(D) = diag(prod_{j != i} d_j), without division.
  Vec<Scalar, M> adj_d;
  for (int i = 0; i < M; ++i) {
    Scalar p = Scalar(1);
    for (int j = 0; j < M; ++j) {
      if (j != i) p *= lu(j, j);
    }
    adj_d[i] = p;
  }
  // X = U1^-1 adj(D) L^-1, built as U1^-1 (adj(D) L^-1).
  Mat<Scalar, M, M> X = Mat<Scalar, M, M>::Zero();  // first adj(D) L^-1, lower triangular
  for (int j = 0; j < M; ++j) {
    // Column j of L^-1 by forward substitution with the unit lower triangle.
    Vec<Scalar, M> y = Vec<Scalar, M>::Zero();
    y[j] = Scalar(1);
    for (int i = j + 1; i < M; ++i) {
      Scalar s = 0;
      for (int k = j; k < i; ++k) s += lu(i, k) * y[k];
      y[i] = -s;
    }
    for (int i = j; i < M; ++i) X(i, j) = adj_d[i] * y[i];
  }
  // U1^-1 X by back substitution with U1 = D^-1 U (unit diagonal): rows above the last divide by
  // their own pivot, which is non-zero whenever rank >= M - 1.
  for (int i = M - 2; i >= 0; --i) {
    const Scalar inv = Scalar(1) / lu(i, i);
    for (int k = i + 1; k < M; ++k) X.row(i) -= (lu(i, k) * inv) * X.row(k);
  }
  // adj(A) = sign Q X P: entry (col[i], row[j]) of adj(A) is X(i, j).
  for (int i = 0; i < M; ++i) {
    for (int j = 0; j < M; ++j) out.adj(col[i], row[j]) = sign * X(i, j);
  }
  return out;
}

// det(A) and adj(A): closed form up to 3 x 3, LU above.
template <typename Scalar, int M>
DetAdj<Scalar, M> det_adj(const Mat<Scalar, M, M>& A) {
  if constexpr (M <= 3) {
    return cofactor_det_adj<Scalar, M>(A);
  } else {
    return lu_det_adj<Scalar, M>(A);
  }
}

// adj(A) alone.
template <typename Scalar, int M>
Mat<Scalar, M, M> adjugate(const Mat<Scalar, M, M>& A) {
  return det_adj<Scalar, M>(A).adj;
}

}  // namespace minorctl
