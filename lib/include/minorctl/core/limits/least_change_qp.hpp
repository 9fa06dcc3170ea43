#pragma once
// The smallest change to a preferred joint acceleration that meets the task and the bounds:
//
//   minimise  1/2 |x - x_pref|^2
//   subject to  J x = b                      (M task rows)
//               lo_j <= x_j <= hi_j          (N box rows: range, speed, acceleration)
//               t_lo_j <= T_j x <= t_hi_j    (N general rows: torque, T = M(q))
//
// solved by Goldfarb and Idnani's dual active-set method (Math. Programming 27, 1983) with the
// identity as Hessian: it starts from the unconstrained minimum x_pref, adds the most violated
// constraint at a time, drops one whose multiplier would change sign, and ends at the exact
// optimum or proves the constraints infeasible. The dual method needs no feasible start, which a
// primal one (and so SNS's greedy saturation) would. Each active normal is independent of the
// others by construction, so the active set never holds more than N rows and its QR (a column
// appended per add, re-orthogonalised once; rebuilt by modified Gram-Schmidt after a drop) always
// has a nonzero diagonal.
//
// Fixed size, no heap: the active set is an array of N indices.
#include <cmath>
#include <cstdint>
#include <limits>

#include "minorctl/core/types.hpp"

namespace minorctl {

enum class QpStatus : std::uint8_t {
  kSolved = 0,
  kInfeasible = 1,      // no x meets every row (the last violated row could not be added)
  kIterationLimit = 2,  // not converged within the cap (never seen; the caller must not use x)
};

// The right-hand sides and bounds; J and T are passed by reference (a step's own, not copied: the
// stage's stack on the board).
template <typename Scalar, int N, int M>
struct LeastChangeQp {
  Vec<Scalar, M> b = Vec<Scalar, M>::Zero();
  Vec<Scalar, N> lo = Vec<Scalar, N>::Constant(-std::numeric_limits<Scalar>::infinity());
  Vec<Scalar, N> hi = Vec<Scalar, N>::Constant(std::numeric_limits<Scalar>::infinity());
  Vec<Scalar, N> t_lo = Vec<Scalar, N>::Constant(-std::numeric_limits<Scalar>::infinity());
  Vec<Scalar, N> t_hi = Vec<Scalar, N>::Constant(std::numeric_limits<Scalar>::infinity());
};

template <typename Scalar, int N>
struct QpResult {
  Vec<Scalar, N> x = Vec<Scalar, N>::Zero();
  QpStatus status = QpStatus::kSolved;
  std::uint32_t box_active = 0;      // bit j: x_j at lo_j or hi_j
  std::uint32_t general_active = 0;  // bit j: T_j x at t_lo_j or t_hi_j
};

namespace detail {

// Constraint ids: -1 - i is task row i (equality); 4 r + 2 kind + side for the inequalities, with
// kind 0 the box row r, kind 1 the general row r, side 0 the lower and 1 the upper bound.
template <typename Scalar, int N, int M>
class LeastChangeSolver {
 public:
  LeastChangeSolver(const Mat<Scalar, M, N>& J, const Mat<Scalar, N, N>& T,
                    const LeastChangeQp<Scalar, N, M>& qp)
      : J_(J), T_(T), qp_(qp) {
    for (int r = 0; r < N; ++r) {
      const Scalar n = T.row(r).norm();
      general_scale_[r] = n > Scalar(0) ? Scalar(1) / n : Scalar(0);
    }
    for (int i = 0; i < M; ++i) {
      const Scalar n = J.row(i).norm();
      task_scale_[i] = n > Scalar(0) ? Scalar(1) / n : Scalar(0);
    }
  }

  QpResult<Scalar, N> solve(const Vec<Scalar, N>& x_pref) {
    QpResult<Scalar, N> res;
    x_ = x_pref;
    q_ = 0;
    // The task rows first, each as a full step (their multipliers have no sign and never leave).
    for (int i = 0; i < M; ++i) {
      const int id = -1 - i;
      Vec<Scalar, N> n;
      Scalar bound;
      normal(id, n, bound);
      if (!(n.squaredNorm() > Scalar(0))) {
        if (abs_(bound) > tolerance(bound)) return infeasible(res);
        continue;  // a zero row with a zero target: nothing to meet
      }
      const Vec<Scalar, N> z = null_part(n);
      const Scalar slack = n.dot(x_) - bound;
      if (q_ >= N || !(z.norm() > kDependent)) {
        if (abs_(slack) > tolerance(bound)) return infeasible(res);
        continue;  // a row the others already imply
      }
      const Vec<Scalar, N> r = multiplier_direction(n);
      // A row already met stays met to the bit: x_pref is returned unchanged when it is feasible.
      const Scalar t = abs_(slack) <= tolerance(bound) ? Scalar(0) : -slack / z.dot(n);
      x_ += t * z;
      for (int k = 0; k < q_; ++k) u_[k] -= t * r[k];
      append(id, n, z, t);
    }
    for (int it = 0; it < kMaxIterations; ++it) {
      int p = 0;
      Scalar worst = 0;
      if (!most_violated(p, worst)) return finish(res);
      Vec<Scalar, N> np;
      Scalar bp;
      normal(p, np, bp);
      Scalar up = 0;  // the multiplier of p while it is being added
      for (;;) {
        if (stale_) factorise();
        const Vec<Scalar, N> z = null_part(np);
        const Vec<Scalar, N> r = multiplier_direction(np);
        // Dual step: the first active inequality whose multiplier reaches zero.
        Scalar t1 = std::numeric_limits<Scalar>::infinity();
        int drop = -1;
        for (int k = 0; k < q_; ++k) {
          if (active_[k] < 0 || !(r[k] > Scalar(0))) continue;
          const Scalar tk = u_[k] / r[k];
          if (tk < t1) {
            t1 = tk;
            drop = k;
          }
        }
        const Scalar zn = z.dot(np);
        const bool primal = q_ < N && z.norm() > kDependent;
        const Scalar slack = np.dot(x_) - bp;
        const Scalar t2 = primal ? -slack / zn : std::numeric_limits<Scalar>::infinity();
        if (!primal && drop < 0) return infeasible(res);
        const Scalar t = t2 < t1 ? t2 : t1;
        if (primal) x_ += t * z;
        for (int k = 0; k < q_; ++k) u_[k] -= t * r[k];
        up += t;
        if (primal && t2 <= t1) {
          append(p, np, z, up);
          break;
        }
        remove(drop);
        if (++inner_ > kMaxIterations) {
          res.status = QpStatus::kIterationLimit;
          return res;
        }
      }
    }
    res.status = QpStatus::kIterationLimit;
    return res;
  }

 private:
  static constexpr int kMaxIterations = 8 * N + 4 * M + 8;
  static constexpr Scalar kEps = std::numeric_limits<Scalar>::epsilon();
  // A new normal closer than this to the span of the active ones counts as dependent on them
  // (about sqrt(eps): a nearly dependent row would make R ill-conditioned).
  static constexpr Scalar kDependent = sizeof(Scalar) >= 8 ? Scalar(1e-9) : Scalar(1e-4);

  static Scalar abs_(Scalar v) { return v < Scalar(0) ? -v : v; }
  static Scalar tolerance(Scalar bound) { return Scalar(64) * kEps * (Scalar(1) + abs_(bound)); }

  // The unit normal and bound of constraint id, in the form n . x >= bound (inequalities) or
  // n . x = bound (task rows).
  void normal(int id, Vec<Scalar, N>& n, Scalar& bound) const {
    if (id < 0) {
      const int i = -1 - id;
      n = J_.row(i).transpose() * task_scale_[i];
      bound = qp_.b[i] * task_scale_[i];
      return;
    }
    const int r = id / 4;
    const bool general = (id / 2) % 2 == 1;
    const bool upper = id % 2 == 1;
    if (general) {
      n = T_.row(r).transpose() * general_scale_[r];
      bound = (upper ? qp_.t_hi[r] : qp_.t_lo[r]) * general_scale_[r];
    } else {
      n = Vec<Scalar, N>::Unit(r);
      bound = upper ? qp_.hi[r] : qp_.lo[r];
    }
    if (upper) {
      n = -n;
      bound = -bound;
    }
  }

  bool is_active(int id) const {
    for (int k = 0; k < q_; ++k)
      if (active_[k] == id) return true;
    return false;
  }

  // The inequality violated the most (by distance, the normals being unit); false when none is.
  // The slacks of normal(id) . x - bound, without forming the normals: the box rows' are +-e_j,
  // the general rows' the rows of T x, scaled.
  bool most_violated(int& p, Scalar& worst) const {
    bool found = false;
    worst = Scalar(0);
    const Vec<Scalar, N> Tx = T_ * x_;
    for (int id = 0; id < 4 * N; ++id) {
      const int r = id / 4;
      const bool general = (id / 2) % 2 == 1;
      const bool upper = id % 2 == 1;
      Scalar bound, value;
      if (general) {
        if (!(general_scale_[r] > Scalar(0))) continue;
        bound = (upper ? -qp_.t_hi[r] : qp_.t_lo[r]) * general_scale_[r];
        value = (upper ? -Tx[r] : Tx[r]) * general_scale_[r];
      } else {
        bound = upper ? -qp_.hi[r] : qp_.lo[r];
        value = upper ? -x_[r] : x_[r];
      }
      if (!std::isfinite(bound) || is_active(id)) continue;
      const Scalar violation = bound - value - tolerance(bound);
      if (violation > worst) {
        worst = violation;
        p = id;
        found = true;
      }
    }
    return found;
  }

  // Adds constraint id, normal n, with z = (I - Q Q^T) n (nonzero) and multiplier u, to the active
  // set, and its column to the QR (one Gram-Schmidt step, re-orthogonalised once), instead of
  // rebuilding the factorisation.
  void append(int id, const Vec<Scalar, N>& n, const Vec<Scalar, N>& z, Scalar u) {
    if (stale_) factorise();
    Vec<Scalar, N> v = z;
    for (int j = 0; j < q_; ++j) {
      R_(j, q_) = Q_.col(j).dot(n);
      const Scalar again = Q_.col(j).dot(v);
      R_(j, q_) += again;
      v -= again * Q_.col(j);
    }
    R_(q_, q_) = v.norm();
    Q_.col(q_) = v / R_(q_, q_);
    active_[q_] = id;
    u_[q_] = u;
    ++q_;
  }

  // QR of the active normals by modified Gram-Schmidt: columns 0..q-1 of Q_, upper R_.
  void factorise() {
    for (int k = 0; k < q_; ++k) {
      Vec<Scalar, N> v;
      Scalar bound;
      normal(active_[k], v, bound);
      for (int j = 0; j < k; ++j) {
        R_(j, k) = Q_.col(j).dot(v);
        v -= R_(j, k) * Q_.col(j);
      }
      R_(k, k) = v.norm();
      Q_.col(k) = v / R_(k, k);
    }
    stale_ = false;
  }

  // z = (I - Q Q^T) n: the part of n outside the span of the active normals.
  Vec<Scalar, N> null_part(const Vec<Scalar, N>& n) const {
    Vec<Scalar, N> z = n;
    for (int k = 0; k < q_; ++k) z -= Q_.col(k).dot(n) * Q_.col(k);
    return z;
  }

  // r = R^-1 Q^T n: how the active multipliers change per unit of the new one.
  Vec<Scalar, N> multiplier_direction(const Vec<Scalar, N>& n) const {
    Vec<Scalar, N> r = Vec<Scalar, N>::Zero();
    for (int k = q_ - 1; k >= 0; --k) {
      Scalar v = Q_.col(k).dot(n);
      for (int j = k + 1; j < q_; ++j) v -= R_(k, j) * r[j];
      r[k] = v / R_(k, k);
    }
    return r;
  }

  void remove(int k) {
    for (int j = k; j + 1 < q_; ++j) {
      active_[j] = active_[j + 1];
      u_[j] = u_[j + 1];
    }
    --q_;
    stale_ = true;  // rebuilt before its next use (a drop is rarer than an add)
  }

  QpResult<Scalar, N>& finish(QpResult<Scalar, N>& res) const {
    res.x = x_;
    res.status = QpStatus::kSolved;
    for (int k = 0; k < q_; ++k) {
      if (active_[k] < 0) continue;
      const int r = active_[k] / 4;
      if ((active_[k] / 2) % 2 == 1)
        res.general_active |= 1u << r;
      else
        res.box_active |= 1u << r;
    }
    return res;
  }

  QpResult<Scalar, N>& infeasible(QpResult<Scalar, N>& res) const {
    res.x = x_;
    res.status = QpStatus::kInfeasible;
    return res;
  }

  const Mat<Scalar, M, N>& J_;
  const Mat<Scalar, N, N>& T_;
  const LeastChangeQp<Scalar, N, M>& qp_;
  Vec<Scalar, N> general_scale_;
  Vec<Scalar, M> task_scale_;
  Vec<Scalar, N> x_ = Vec<Scalar, N>::Zero();
  Mat<Scalar, N, N> Q_ = Mat<Scalar, N, N>::Zero();
  Mat<Scalar, N, N> R_ = Mat<Scalar, N, N>::Zero();
  int active_[N + M] = {};
  Scalar u_[N + M] = {};
  int q_ = 0;
  int inner_ = 0;
  bool stale_ = false;  // the QR no longer matches the active set (after a drop)
};

}  // namespace detail

// The exact minimiser, or kInfeasible. x_pref must be finite; rows with an infinite bound are
// never active.
template <typename Scalar, int N, int M>
QpResult<Scalar, N> solve_least_change(const Mat<Scalar, M, N>& J, const Mat<Scalar, N, N>& T,
                                       const LeastChangeQp<Scalar, N, M>& qp,
                                       const Vec<Scalar, N>& x_pref) {
  return detail::LeastChangeSolver<Scalar, N, M>(J, T, qp).solve(x_pref);
}

}  // namespace minorctl
