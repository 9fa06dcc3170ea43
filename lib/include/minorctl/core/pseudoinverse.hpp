#pragma once
// Right pseudoinverses of a full-row-rank Jacobian, the null-space projector and an orthonormal
// null-space basis, with a damped fallback near singular J J^T.
//
// Damping (damped least squares): with sigma_min the smallest singular value of J and sigma_0
// the configured threshold, J^+ = J^T (J J^T + lambda^2 I)^-1 where
// lambda^2 = max(0, sigma_0^2 - sigma_min^2). Above the threshold this is exactly J^T (J J^T)^-1;
// below it the smallest eigenvalue of J J^T + lambda^2 I is held at sigma_0^2, so joint
// velocities stay bounded at a singularity at the price of a task-space error along the
// singular direction. The result reports whether damping was applied.
//
// sigma_min for M >= 4: an eigenvalue solver on J J^T costs more than the rest of J^+ together, and
// only matters where sigma_min may be below sigma_0. The Cholesky factor J J^T = L L^T gives
// tr((J J^T)^-1) = ||L^-1||_F^2 >= 1 / sigma_min^2, so sigma_min >= 1 / ||L^-1||_F. Where that
// bound is at least sigma_0 there is no damping, J^+ = (L^-1 J)^T L^-1 from the same factor, and the
// bound is what is reported (within a factor sqrt(M) of sigma_min); elsewhere sigma_min is exact.
#include <Eigen/Cholesky>
#include <cmath>

#include "minorctl/core/cholesky.hpp"
#include "minorctl/core/combinatorics.hpp"
#include "minorctl/core/symmetric_eigen.hpp"
#include "minorctl/core/types.hpp"

namespace minorctl {

template <typename Scalar>
struct DampingConfig {
  // sigma_0 in the unit of J (m/rad for a positioning arm).
  Scalar singular_value_threshold = Scalar(1e-3);
};

// Smallest eigenvalue of a symmetric positive semi-definite M x M matrix.
template <typename Scalar, int M>
Scalar smallest_eigenvalue(const Mat<Scalar, M, M>& G) {
  using std::sqrt;
  if constexpr (M == 1) {
    return G(0, 0);
  } else if constexpr (M == 2) {
    const Scalar mean = (G(0, 0) + G(1, 1)) / Scalar(2);
    const Scalar half_diff = (G(0, 0) - G(1, 1)) / Scalar(2);
    return mean - sqrt(half_diff * half_diff + G(0, 1) * G(0, 1));
  } else {
    FixedSelfAdjointEigenSolver<Mat<Scalar, M, M>> es;  // Eigen's solver without its heap path
    if constexpr (M == 3) {
      es.computeDirect(G, Eigen::EigenvaluesOnly);
    } else {
      es.compute(G, Eigen::EigenvaluesOnly);
    }
    return es.eigenvalues()[0];
  }
}

template <typename Scalar, int M, int N>
struct PseudoInverse {
  Mat<Scalar, N, M> matrix;
  // Smallest singular value of J: exact below sigma_0 (and always for M <= 3); for M >= 4 above
  // sigma_0 possibly the lower bound 1 / ||L^-1||_F (see the top of this file).
  Scalar sigma_min = 0;
  bool damped = false;
};

// For M >= 4: L^-1 of G = J J^T = L L^T when the bound 1 / ||L^-1||_F shows sigma_min(J) >= s0, so
// that J^+ needs no damping and no eigenvalue solver.
template <typename Scalar, int M>
struct GramBound {
  bool above = false;  // sigma_min >= bound >= s0; L_inv is valid
  Scalar bound = 0;    // 1 / ||L^-1||_F <= sigma_min
  Mat<Scalar, M, M> L_inv;
};

template <typename Scalar, int M>
GramBound<Scalar, M> gram_bound(const Mat<Scalar, M, M>& G, Scalar s0) {
  using std::sqrt;
  GramBound<Scalar, M> out;
  Mat<Scalar, M, M> L;
  if (!cholesky<Scalar, M>(G, L)) return out;
  out.L_inv = lower_triangular_inverse<Scalar, M>(L);
  const Scalar trace_inv = out.L_inv.squaredNorm();  // tr(G^-1) >= 1 / sigma_min^2
  out.above = trace_inv * s0 * s0 <= Scalar(1);
  out.bound = Scalar(1) / sqrt(trace_inv);
  return out;
}

// J^+ = J^T (J J^T)^-1, damped below the threshold.
template <typename Scalar, int M, int N>
PseudoInverse<Scalar, M, N> pseudo_inverse(const Mat<Scalar, M, N>& J,
                                           const DampingConfig<Scalar>& cfg = {}) {
  using std::sqrt;
  PseudoInverse<Scalar, M, N> out;
  Mat<Scalar, M, M> G = J * J.transpose();
  if constexpr (M >= 4) {
    const GramBound<Scalar, M> b = gram_bound<Scalar, M>(G, cfg.singular_value_threshold);
    if (b.above) {
      out.sigma_min = b.bound;
      // Dense fixed-size products: Eigen's triangular kernels are slower at this size.
      const Mat<Scalar, M, N> Y = b.L_inv * J;  // L^-1 J
      out.matrix = Y.transpose() * b.L_inv;     // J^T L^-T L^-1 = J^T G^-1
      return out;
    }
  }
  const Scalar ev = smallest_eigenvalue<Scalar, M>(G);
  out.sigma_min = ev > Scalar(0) ? sqrt(ev) : Scalar(0);
  const Scalar s0 = cfg.singular_value_threshold;
  if (out.sigma_min < s0) {
    G.diagonal().array() += s0 * s0 - out.sigma_min * out.sigma_min;
    out.damped = true;
  }
  if constexpr (M == 2) {  // the planar task: G^-1 = adj(G) / det(G), det >= sigma_0^4 > 0 here
    const Scalar inv_det = Scalar(1) / (G(0, 0) * G(1, 1) - G(0, 1) * G(1, 0));
    Mat<Scalar, 2, 2> G_inv;
    G_inv << G(1, 1) * inv_det, -G(0, 1) * inv_det, -G(1, 0) * inv_det, G(0, 0) * inv_det;
    out.matrix = J.transpose() * G_inv;  // J^T G^-1
    return out;
  }
  const Eigen::LDLT<Mat<Scalar, M, M>> ldlt(G);
  // Solved column by column: LDLT::solve with a matrix right-hand side can reach a heap path.
  Mat<Scalar, M, N> X;
  for (int j = 0; j < N; ++j) X.col(j) = ldlt.solve(J.col(j));  // X = (J J^T)^-1 J
  out.matrix = X.transpose();
  return out;
}

// Eq. (2): J_M^+ = M^-1 J^T (J M^-1 J^T)^-1, the inertia-weighted pseudoinverse. Near a
// singularity (sigma_min(J) below the threshold) J M^-1 J^T is damped by the same relative
// amount as J J^T in pseudo_inverse, scaled by tr(J M^-1 J^T) / tr(J J^T) to keep its unit.
template <typename Scalar, int M, int N>
PseudoInverse<Scalar, M, N> inertia_weighted_pseudo_inverse(const Mat<Scalar, M, N>& J,
                                                            const Mat<Scalar, N, N>& mass,
                                                            const DampingConfig<Scalar>& cfg = {}) {
  using std::sqrt;
  PseudoInverse<Scalar, M, N> out;
  const Eigen::LDLT<Mat<Scalar, N, N>> mass_ldlt(mass);
  Mat<Scalar, N, M> Y;  // M^-1 J^T
  for (int i = 0; i < M; ++i) Y.col(i) = mass_ldlt.solve(J.row(i).transpose());
  Mat<Scalar, M, M> G = J * Y;
  const Mat<Scalar, M, M> JJt = J * J.transpose();
  const Scalar s0 = cfg.singular_value_threshold;
  bool above = false;
  if constexpr (M >= 4) {
    const GramBound<Scalar, M> b = gram_bound<Scalar, M>(JJt, s0);
    above = b.above;
    out.sigma_min = b.bound;
  }
  if (!above) {
    const Scalar ev = smallest_eigenvalue<Scalar, M>(JJt);
    out.sigma_min = ev > Scalar(0) ? sqrt(ev) : Scalar(0);
  }
  if (out.sigma_min < s0) {
    G.diagonal().array() += (s0 * s0 - out.sigma_min * out.sigma_min) * G.trace() / JJt.trace();
    out.damped = true;
  }
  const Eigen::LDLT<Mat<Scalar, M, M>> ldlt(G);
  Mat<Scalar, M, M> Ginv;
  for (int i = 0; i < M; ++i) Ginv.col(i) = ldlt.solve(Mat<Scalar, M, M>::Identity().col(i));
  out.matrix = Y * Ginv;
  return out;
}

// I - J^+ J: projects joint velocities onto the self-motion of the arm.
template <typename Scalar, int M, int N>
Mat<Scalar, N, N> null_space_projector(const Mat<Scalar, M, N>& J, const Mat<Scalar, N, M>& pinv) {
  return Mat<Scalar, N, N>::Identity() - pinv * J;
}

// (I - J^+ J) v without forming the N x N projector.
template <typename Scalar, int M, int N>
Vec<Scalar, N> project_onto_null_space(const Mat<Scalar, M, N>& J, const Mat<Scalar, N, M>& pinv,
                                       const Vec<Scalar, N>& v) {
  const Vec<Scalar, M> Jv = J * v;
  return v - pinv * Jv;
}

// An orthonormal basis Z (N x (N-M)) of the null space of J, of exactly rank N - M so that
// algorithms built on it never invert a spurious 1e-15 singular value. For one degree of
// redundancy it is the generalised cross product of the rows of J, whose components are the
// signed minors (d23, -d13, d12 for the 3R arm); otherwise the eigenvectors of J^T J with the
// N - M smallest eigenvalues.
template <typename Scalar, int M, int N>
Mat<Scalar, N, N - M> null_space_basis(const Mat<Scalar, M, N>& J) {
  constexpr int R = N - M;
  if constexpr (R == 1) {
    Vec<Scalar, N> n;
    for (int k = 0; k < N; ++k) {
      Mat<Scalar, M, M> A;
      for (int j = 0, jj = 0; j < N; ++j) {
        if (j != k) A.col(jj++) = J.col(j);
      }
      n[k] = (k % 2 == 0 ? Scalar(1) : Scalar(-1)) * A.determinant();
    }
    const Scalar norm = n.norm();
    if (norm > Scalar(0) && std::isfinite(norm)) return n / norm;
  }
  // Rank-deficient J (cross product zero) or more than one degree of redundancy.
  FixedSelfAdjointEigenSolver<Mat<Scalar, N, N>> es(J.transpose() * J);
  return es.eigenvectors().template leftCols<R>();
}

}  // namespace minorctl
