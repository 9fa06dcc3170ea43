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

// The full-pivoting LU adjugate described above; lu_det_adj's fallback.
template <typename Scalar, int M>
[[gnu::noinline]] DetAdj<Scalar, M> full_pivot_det_adj(const Mat<Scalar, M, M>& A) {
  using std::abs;
  Mat<Scalar, M, M> lu = A;
  std::array<int, M> row{},
      col{};  // P A Q = LU: row i of LU is row row[i] of A, column j is col[j]
  for (int i = 0; i < M; ++i) row[i] = col[i] = i;
  bool odd = false;
  int rank = M;
  for (int k = 0; k < M; ++k) {
    int pr = k, pc = k;
    Scalar best = Scalar(-1);
    for (int j = k; j < M; ++j) {  // column by column: contiguous in Eigen's column-major storage
      for (int i = k; i < M; ++i) {
        const Scalar a = abs(lu(i, j));
        if (a > best) {
          best = a;
          pr = i;
          pc = j;
        }
      }
    }
    if (!(best > Scalar(0))) {  // the rest is zero (or NaN): rank k
      rank = k;
      break;
    }
    if (pr != k) {
      lu.row(k).swap(lu.row(pr));
      std::swap(row[k], row[pr]);
      odd = !odd;
    }
    if (pc != k) {
      lu.col(k).swap(lu.col(pc));
      std::swap(col[k], col[pc]);
      odd = !odd;
    }
    const Scalar inv = Scalar(1) / lu(k, k);
    for (int i = k + 1; i < M; ++i) lu(i, k) *= inv;
    for (int j = k + 1; j < M; ++j) {
      const Scalar u = lu(k, j);
      for (int i = k + 1; i < M; ++i) lu(i, j) -= lu(i, k) * u;
    }
  }
  DetAdj<Scalar, M> out;
  if (rank < M - 1) {  // det = 0 and adj = 0
    out.adj.setZero();
    return out;
  }
  const Scalar sign = odd ? Scalar(-1) : Scalar(1);
  // adj(D) = diag(prod_{j != i} d_j) from prefix and suffix products, without division.
  Vec<Scalar, M> adj_d;
  Scalar prefix = Scalar(1);
  for (int i = 0; i < M; ++i) {
    adj_d[i] = prefix;
    prefix *= lu(i, i);
  }
  out.det = sign * prefix;
  Scalar suffix = Scalar(1);
  for (int i = M - 1; i >= 0; --i) {
    adj_d[i] *= suffix;
    suffix *= lu(i, i);
  }
  // X = adj(D) L^-1 (lower triangular), L^-1 column by column by forward substitution.
  Mat<Scalar, M, M> X;
  for (int j = 0; j < M; ++j) {
    for (int i = 0; i < j; ++i) X(i, j) = Scalar(0);
    X(j, j) = Scalar(1);
    for (int i = j + 1; i < M; ++i) {
      Scalar s = -lu(i, j);
      for (int k = j + 1; k < i; ++k) s -= lu(i, k) * X(k, j);
      X(i, j) = s;
    }
    for (int i = j; i < M; ++i) X(i, j) *= adj_d[i];
  }
  // X <- U1^-1 X by back substitution with U1 = D^-1 U (unit diagonal): rows above the last divide
  // by their own pivot, which is non-zero whenever rank >= M - 1.
  Mat<Scalar, M, M> U1;
  for (int i = 0; i + 1 < M; ++i) {
    const Scalar inv = Scalar(1) / lu(i, i);
    for (int k = i + 1; k < M; ++k) U1(i, k) = lu(i, k) * inv;
  }
  for (int j = 0; j < M; ++j) {
    for (int i = M - 2; i >= 0; --i) {
      Scalar s = X(i, j);
      for (int k = i + 1; k < M; ++k) s -= U1(i, k) * X(k, j);
      X(i, j) = s;
    }
  }
  // adj(A) = sign Q X P: entry (col[i], row[j]) of adj(A) is X(i, j).
  for (int j = 0; j < M; ++j) {
    for (int i = 0; i < M; ++i) out.adj(col[i], row[j]) = sign * X(i, j);
  }
  return out;
}

// The row at or below k whose entry in column k is largest in magnitude, and that magnitude (NaN
// if the diagonal entry is NaN).
template <typename Scalar>
struct Pivot {
  int row;
  Scalar magnitude;
};

template <typename Scalar, int M>
[[gnu::always_inline]] inline Pivot<Scalar> partial_pivot(const Mat<Scalar, M, M>& lu, int k) {
  using std::abs;
  Pivot<Scalar> p{k, abs(lu(k, k))};
  for (int i = k + 1; i < M; ++i) {
    const Scalar a = abs(lu(i, k));
    if (a > p.magnitude) p = {i, a};
  }
  return p;
}

// Partial (row) pivoting, P A = L U, written as rank-one updates of whole fixed-size matrices
// with zero-padded vectors, which the compiler unrolls and vectorises by columns. The adjugate is
// sign U1^-1 adj(D) L^-1 P as above. A zero pivot before the last column (rank M - 1 with a
// dependent leading column, or lower rank) would need the division the formula avoids: that case,
// rare outside constructed examples, goes to full_pivot_det_adj. A tiny non-zero pivot needs no
// fallback: the triangular solves are componentwise backward stable, so the product of the pivots
// cancels the 1 / d_k they introduce.
// Writes det and adj into out; false (out unspecified) at a zero pivot before the last column.
template <typename Scalar, int M>
[[gnu::noinline]] bool row_pivot_det_adj(const Mat<Scalar, M, M>& A, DetAdj<Scalar, M>& out) {
  using Matrix = Mat<Scalar, M, M>;
  using Col = Vec<Scalar, M>;
  using Row = Eigen::Matrix<Scalar, 1, M>;
  Matrix lu = A;             // U on and above the diagonal, the multipliers of L below it
  std::array<int, M> row{};  // row i of P A is row row[i] of A
  for (int i = 0; i < M; ++i) row[i] = i;
  bool odd = false;
  for (int k = 0; k < M; ++k) {
    const auto [pr, best] = partial_pivot<Scalar, M>(lu, k);
    if (!(best > Scalar(0))) {
      if (k + 1 < M) return false;  // zero (or NaN) pivot before the last
      break;                        // d_M = 0: rank M - 1, no division needed
    }
    if (pr != k) {
      lu.row(k).swap(lu.row(pr));
      std::swap(row[k], row[pr]);
      odd = !odd;
    }
    Col l = lu.col(k) * (Scalar(1) / lu(k, k));
    Row u = lu.row(k);
    for (int i = 0; i <= k; ++i) {
      l[i] = Scalar(0);
      u[i] = Scalar(0);
    }
    // The trailing block only: l is zero above row k + 1, u left of column k + 1, so columns <= k,
    // where the multipliers go, are untouched.
    lu.noalias() -= l * u;
    for (int i = k + 1; i < M; ++i) lu(i, k) = l[i];
  }
  const Scalar sign = odd ? Scalar(-1) : Scalar(1);
  Col adj_d;  // prod_{j != i} d_j, with the sign of P folded in
  Scalar prefix = Scalar(1);
  for (int i = 0; i < M; ++i) {
    adj_d[i] = prefix;
    prefix *= lu(i, i);
  }
  out.det = sign * prefix;
  Scalar suffix = sign;
  for (int i = M - 1; i >= 0; --i) {
    adj_d[i] *= suffix;
    suffix *= lu(i, i);
  }
  // X = L^-1 by forward elimination of I: row k is final once rows above it are subtracted.
  Matrix X = Matrix::Identity();
  for (int k = 0; k + 1 < M; ++k) {
    Col c = lu.col(k);  // the multipliers of column k, below the diagonal
    for (int i = 0; i <= k; ++i) c[i] = Scalar(0);
    const Row r = X.row(k);
    X.noalias() -= c * r;
  }
  for (int i = 0; i < M; ++i) X.row(i) *= adj_d[i];  // sign adj(D) L^-1
  // X <- U1^-1 X with U1 = D^-1 U by back substitution, bottom row up; column k of U1 above the
  // diagonal is column k of U divided row-wise by the pivots above the last (non-zero at rank >= M - 1).
  Col inv_d = Col::Zero();
  for (int i = 0; i + 1 < M; ++i) inv_d[i] = Scalar(1) / lu(i, i);
  for (int k = M - 1; k > 0; --k) {
    Col c = lu.col(k).cwiseProduct(inv_d);
    for (int i = k; i < M; ++i) c[i] = Scalar(0);
    const Row r = X.row(k);
    X.noalias() -= c * r;
  }
  // adj(A) = X P: column row[i] of adj(A) is column i of X.
  for (int i = 0; i < M; ++i) out.adj.col(row[i]) = X.col(i);
  return true;
}

// Row pivoting, with full pivoting where it stops (the two are separate calls, not nested, so the
// stack holds one of their frames at a time).
template <typename Scalar, int M>
DetAdj<Scalar, M> lu_det_adj(const Mat<Scalar, M, M>& A) {
  DetAdj<Scalar, M> out;
  if (!row_pivot_det_adj<Scalar, M>(A, out)) out = full_pivot_det_adj<Scalar, M>(A);
  return out;
}

// det(A) alone by partially pivoted elimination (no adjugate): M^3 / 3 operations.
template <typename Scalar, int M>
Scalar lu_determinant(const Mat<Scalar, M, M>& A) {
  Mat<Scalar, M, M> lu = A;
  Scalar det = Scalar(1);
  for (int k = 0; k < M; ++k) {
    const auto [pr, best] = partial_pivot<Scalar, M>(lu, k);
    if (!(best > Scalar(0))) return best == Scalar(0) ? Scalar(0) : best;  // singular, or NaN
    if (pr != k) {
      for (int j = k; j < M; ++j) std::swap(lu(k, j), lu(pr, j));
      det = -det;
    }
    det *= lu(k, k);
    const Scalar inv = Scalar(1) / lu(k, k);
    for (int j = k + 1; j < M; ++j) {
      const Scalar u = lu(k, j) * inv;
      for (int i = k + 1; i < M; ++i) lu(i, j) -= lu(i, k) * u;
    }
  }
  return det;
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
