#pragma once
// The smallest change to a preferred joint acceleration that meets the task and the bounds:
//
//   minimise  1/2 |x - x_pref|^2
//   subject to  J x = b                      (M task rows)
//               lo_j <= x_j <= hi_j          (N box rows: range, speed, acceleration)
//               t_lo_j <= T_j x <= t_hi_j    (N general rows: torque, T = M(q))
//
// The task rows are met first, once: a column-pivoted Householder QR of J^T gives the nearest
// point x_0 to x_pref on {J x = b} and an orthonormal basis Z of J's null space, so that every
// x = x_0 + Z y meets the task and |x - x_pref|^2 = |x_0 - x_pref|^2 + |y|^2. What is left is the
// projection of y = 0 onto the bounds' polytope in the D = N - rank(J) coordinates of the null
// space (D = 1 for the Panda's pose task), solved by Goldfarb and Idnani's dual active-set method
// (Math. Programming 27, 1983) with the identity as Hessian: it starts from the unconstrained
// minimum, adds the most violated bound at a time, drops one whose multiplier would change sign,
// and ends at the exact optimum or proves the bounds infeasible. The dual method needs no feasible
// start, which a primal one (and so SNS's greedy saturation) would. Each active normal is
// independent of the others by construction, so the active set never holds more than D rows and
// its QR (a column appended per add, re-orthogonalised once; rebuilt by modified Gram-Schmidt
// after a drop) always has a nonzero diagonal. The task scale's bisection (limit_stage.hpp)
// re-solves with other b on one factorisation.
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

// Constraint ids: 4 r + 2 kind + side, with kind 0 the box row r, kind 1 the general row r, side 0
// the lower and 1 the upper bound.
template <typename Scalar, int N, int M>
class LeastChangeSolver {
 public:
  // Factorises the task rows, each scaled to a unit normal: their matrix (N x M) = Q R with Q a
  // product of Householder reflectors, columns pivoted by the largest remaining norm. The rows
  // whose remaining norm falls below kDependent are implied by the others (rank_ counts the rest).
  LeastChangeSolver(const Mat<Scalar, M, N>& J, const Mat<Scalar, N, N>& T) : J_(J), T_(T) {
    static_assert(N <= 32, "the active masks hold one bit per joint");
    t_norm_ = T.cwiseAbs().rowwise().sum().maxCoeff();
    Scalar norm2[M];  // of each column's part below the rows already reflected (downdated)
    for (int i = 0; i < M; ++i) {
      const Scalar n = J.row(i).norm();
      task_scale_[i] = n > Scalar(0) ? Scalar(1) / n : Scalar(0);
      H_.col(i) = J.row(i).transpose() * task_scale_[i];
      norm2[i] = H_.col(i).squaredNorm();
      pivot_[i] = i;
    }
    for (int k = 0; k < M && k < N; ++k) {
      int p = k;
      for (int j = k + 1; j < M; ++j)
        if (norm2[j] > norm2[p]) p = j;
      // The downdated norm loses digits as it shrinks: recomputed before it decides the rank.
      if (norm2[p] < Scalar(0.01)) {
        for (int j = k; j < M; ++j) {
          norm2[j] = 0;
          for (int i = k; i < N; ++i) norm2[j] += H_(i, j) * H_(i, j);
          if (norm2[j] > norm2[p]) p = j;
        }
      }
      const Scalar best = norm2[p];
      if (!(best > kDependent * kDependent)) break;
      if (p != k) {
        H_.col(k).swap(H_.col(p));
        norm2[p] = norm2[k];
        const int t = pivot_[k];
        pivot_[k] = pivot_[p];
        pivot_[p] = t;
      }
      // The reflector I - beta v v^T maps H_(k.., k) onto alpha e_k; v is kept in H_(k.., k).
      const Scalar x0 = H_(k, k);
      const Scalar alpha = x0 > Scalar(0) ? -std::sqrt(best) : std::sqrt(best);
      H_(k, k) = x0 - alpha;
      beta_[k] = Scalar(1) / (alpha * (alpha - x0));
      rdiag_[k] = alpha;
      for (int j = k + 1; j < M; ++j) {
        Scalar s = 0;
        for (int i = k; i < N; ++i) s += H_(i, k) * H_(i, j);
        s *= beta_[k];
        for (int i = k; i < N; ++i) H_(i, j) -= s * H_(i, k);
        norm2[j] -= H_(k, j) * H_(k, j);
      }
      rank_ = k + 1;
    }
  }

  QpResult<Scalar, N> solve(const LeastChangeQp<Scalar, N, M>& qp, const Vec<Scalar, N>& x_pref) {
    QpResult<Scalar, N> res;
    qp_ = &qp;
    q_ = 0;
    inner_ = 0;
    stale_ = false;
    box_active_ = general_active_ = 0;
    scale_ = Scalar(1) + x_pref.cwiseAbs().maxCoeff();
    if (!meet_task(x_pref)) return infeasible(res);
    delta_.setZero();
    x_ = x_base_;
    for (int it = 0; it < kMaxIterations; ++it) {
      int p = 0;
      if (!most_violated(p)) return finish(res);
      Vec<Scalar, N> np;
      Scalar hp;
      normal(p, np, hp);
      Scalar up = 0;  // the multiplier of p while it is being added
      for (;;) {
        if (stale_) factorise();
        const Vec<Scalar, N> z = null_part(np);
        const Vec<Scalar, N> r = multiplier_direction(np);
        // Dual step: the first active bound whose multiplier reaches zero.
        Scalar t1 = std::numeric_limits<Scalar>::infinity();
        int drop = -1;
        for (int k = 0; k < q_; ++k) {
          if (!(r[k] > Scalar(0))) continue;
          const Scalar tk = u_[k] / r[k];
          if (tk < t1) {
            t1 = tk;
            drop = k;
          }
        }
        const bool primal = q_ < N - rank_ && z.norm() > kDependent;
        const Scalar slack = np.dot(delta_) - hp;
        const Scalar t2 = primal ? -slack / z.dot(np) : std::numeric_limits<Scalar>::infinity();
        if (!primal && drop < 0) return infeasible(res);
        const Scalar t = t2 < t1 ? t2 : t1;
        if (primal) delta_ += t * z;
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
      x_ = x_base_ + expand(delta_);
    }
    res.status = QpStatus::kIterationLimit;
    return res;
  }

 private:
  static constexpr int kMaxIterations = 8 * N + 8;
  static constexpr Scalar kEps = std::numeric_limits<Scalar>::epsilon();
  // A new normal closer than this to the span of the active ones (and of the task rows) counts as
  // dependent on them (about sqrt(eps): a nearly dependent row would make R ill-conditioned).
  static constexpr Scalar kDependent = sizeof(Scalar) >= 8 ? Scalar(1e-9) : Scalar(1e-4);

  static Scalar abs_(Scalar v) { return v < Scalar(0) ? -v : v; }
  // The rounding allowed a row of unit normal at bound: relative to the bound and to the size of
  // x (scale_ = 1 + |x_pref|_inf: x_0 and Q delta carry rounding of that size), so that a bound
  // at 0 is not violated by the last bits of a large acceleration.
  Scalar tolerance(Scalar bound) const { return Scalar(64) * kEps * (scale_ + abs_(bound)); }

  // v <- Q^T v, then its first rank_ coordinates (the task rows' span) dropped: the coordinates of
  // v's null-space part.
  Vec<Scalar, N> reduce(Vec<Scalar, N> v) const {
    for (int k = 0; k < rank_; ++k) reflect(k, v);
    for (int k = 0; k < rank_; ++k) v[k] = Scalar(0);
    return v;
  }
  // Q v: from coordinates back to joint space.
  Vec<Scalar, N> expand(Vec<Scalar, N> v) const {
    for (int k = rank_ - 1; k >= 0; --k) reflect(k, v);
    return v;
  }
  void reflect(int k, Vec<Scalar, N>& v) const {
    Scalar s = 0;
    for (int i = k; i < N; ++i) s += H_(i, k) * v[i];
    s *= beta_[k];
    for (int i = k; i < N; ++i) v[i] -= s * H_(i, k);
  }

  // x_base_: x_pref moved onto {J x = b} along J's row space (the nearest such point), or x_pref
  // itself, to the bit, when it already meets every row. False when the rows the others imply
  // contradict them, or a zero row has a nonzero target.
  bool meet_task(const Vec<Scalar, N>& x_pref) {
    Vec<Scalar, N> w = Vec<Scalar, N>::Zero();
    bool met = true;
    for (int k = 0; k < rank_; ++k) {
      const int i = pivot_[k];
      const Scalar c = qp_->b[i] * task_scale_[i];
      w[k] = c - J_.row(i).dot(x_pref) * task_scale_[i];
      met = met && abs_(w[k]) <= tolerance(c);
    }
    x_base_ = x_pref;
    if (!met) {
      // The row k of the pivoted rows is sum_{j <= k} R(j, k) (Q^T x)_j: R^T w = e, forward.
      for (int k = 0; k < rank_; ++k) {
        for (int j = 0; j < k; ++j) w[k] -= H_(j, k) * w[j];
        w[k] /= rdiag_[k];
      }
      x_base_ += expand(w);
    }
    for (int k = rank_; k < M; ++k) {
      const int i = pivot_[k];
      const Scalar b = qp_->b[i];
      const Scalar slack = task_scale_[i] > Scalar(0)
                               ? (J_.row(i).dot(x_base_) - b) * task_scale_[i]
                               : b;  // a zero row: only a zero target is met
      if (abs_(slack) > tolerance(b * task_scale_[i])) return false;
    }
    return true;
  }

  // The bound id as g . delta >= h in the null-space coordinates: g the coordinates of its unit
  // normal n (n . x >= bound in joint space), h = bound - n . x_base_. A zero torque row gives
  // g = 0: it is met by every x or by none.
  void normal(int id, Vec<Scalar, N>& g, Scalar& h) const {
    const int r = id / 4;
    const bool general = (id / 2) % 2 == 1;
    const bool upper = id % 2 == 1;
    Vec<Scalar, N> n;
    Scalar bound;
    if (general) {
      n = T_.row(r).transpose();
      const Scalar norm = n.norm();
      const Scalar scale = norm > Scalar(0) ? Scalar(1) / norm : Scalar(0);
      n *= scale;
      bound = (upper ? qp_->t_hi[r] : qp_->t_lo[r]) * scale;
    } else {
      n = Vec<Scalar, N>::Unit(r);
      bound = upper ? qp_->hi[r] : qp_->lo[r];
    }
    if (upper) {
      n = -n;
      bound = -bound;
    }
    h = bound - n.dot(x_base_);
    g = reduce(n);
  }

  // The bound violated the most at x_, by its excess in its own unit (rad/s^2 for the box, N m for
  // the torque rows: any violated row leads to the same optimum, the choice only orders the work);
  // false when none is. The rows of an active bound are skipped on both sides (x_ is on one).
  bool most_violated(int& p) const {
    bool found = false;
    Scalar worst = Scalar(0);
    // A torque row's value T_r x rounds to about |T_r|_1 |x| eps: its tolerance is scaled by t_norm_.
    const auto consider = [&](int id, Scalar excess, Scalar bound, Scalar row_norm) {
      // An infinite bound gives -inf: never violated.
      const Scalar violation = excess - Scalar(64) * kEps * (scale_ * row_norm + abs_(bound));
      if (violation > worst) {
        worst = violation;
        p = id;
        found = true;
      }
    };
    const Vec<Scalar, N> Tx = T_ * x_;
    for (int r = 0; r < N; ++r) {
      const std::uint32_t bit = 1u << r;
      if (!(box_active_ & bit)) {
        consider(4 * r, qp_->lo[r] - x_[r], qp_->lo[r], Scalar(1));
        consider(4 * r + 1, x_[r] - qp_->hi[r], qp_->hi[r], Scalar(1));
      }
      if (!(general_active_ & bit)) {
        consider(4 * r + 2, qp_->t_lo[r] - Tx[r], qp_->t_lo[r], t_norm_);
        consider(4 * r + 3, Tx[r] - qp_->t_hi[r], qp_->t_hi[r], t_norm_);
      }
    }
    return found;
  }

  void mark(int id, bool active) {
    std::uint32_t& mask = (id / 2) % 2 == 1 ? general_active_ : box_active_;
    const std::uint32_t bit = 1u << (id / 4);
    mask = active ? (mask | bit) : (mask & ~bit);
  }

  // Adds bound id, normal n, with z = (I - Q Q^T) n (nonzero) and multiplier u, to the active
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
    mark(id, true);
    ++q_;
  }

  // QR of the active normals by modified Gram-Schmidt: columns 0..q-1 of Q_, upper R_.
  void factorise() {
    for (int k = 0; k < q_; ++k) {
      Vec<Scalar, N> v;
      Scalar h;
      normal(active_[k], v, h);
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
    mark(active_[k], false);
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
    res.box_active = box_active_;
    res.general_active = general_active_;
    return res;
  }

  QpResult<Scalar, N>& infeasible(QpResult<Scalar, N>& res) const {
    res.x = x_;
    res.status = QpStatus::kInfeasible;
    return res;
  }

  // Storage is not initialised: each entry is written before it is read (the constructor fills
  // H_, beta_ and rdiag_ up to rank_; solve() sets the rest, append() and factorise() Q_ and R_ up
  // to q_), since clearing it would cost a step about a thousand instructions on the Cortex-M7.
  const Mat<Scalar, M, N>& J_;
  const Mat<Scalar, N, N>& T_;
  const LeastChangeQp<Scalar, N, M>* qp_ = nullptr;
  Vec<Scalar, M> task_scale_;
  // The task rows' factorisation: reflector k's v in H_(k.., k), R's strict upper part above it.
  Mat<Scalar, N, M> H_;
  Vec<Scalar, M> beta_;
  Vec<Scalar, M> rdiag_;
  int pivot_[M];
  int rank_ = 0;
  Scalar t_norm_ = 0;      // max_r |T_r|_1
  Scalar scale_ = 1;       // 1 + |x_pref|_inf
  Vec<Scalar, N> x_base_;  // the task met, nearest to x_pref
  Vec<Scalar, N> delta_;   // null-space coordinates (the first rank_ are 0)
  Vec<Scalar, N> x_;       // x_base_ + Q delta_
  // The active bounds' normals (null-space coordinates) = Q_ R_.
  Mat<Scalar, N, N> Q_;
  Mat<Scalar, N, N> R_;
  int active_[N];
  Scalar u_[N];
  std::uint32_t box_active_ = 0;      // bit r: a bound of box row r is active
  std::uint32_t general_active_ = 0;  // bit r: a bound of torque row r is active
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
  return detail::LeastChangeSolver<Scalar, N, M>(J, T).solve(qp, x_pref);
}

}  // namespace minorctl
