#pragma once
// The limit stage: between a law's joint acceleration (Eq. (9) for the proposed law, Eqs. (3)-(5)
// and RDC's for the baselines) and the torque of Eq. (10), the smallest change to that acceleration
// that keeps every joint inside its bounds while the task is still met (docs/theory.md, "Limits
// inside the law"):
//
//   ddq = argmin |ddq - ddq_law|^2   s.t.  J ddq = s J ddq_law,
//                                          ddq_lo(q, dq) <= ddq <= ddq_hi(q, dq),
//                                          -tau_max <= M ddq + tau_0 <= tau_max,
//
// with s = 1 when that is feasible and otherwise the largest s in [0, 1) that is: the task's
// direction kept, its size scaled (Flacco, De Luca and Khatib's task scale). The law's null-space
// preference is kept as far as the bounds allow, because ddq_law already holds it. The box comes
// from the position range (a joint must be able to stop inside it at its deceleration limit), the
// speed and the acceleration limit, as SNS writes them (Flacco et al., IEEE T-RO 31(3) 2015,
// Eqs. (18)-(19)); the torque rows are exact for the torque the step commands, which is
// M ddq + tau_0 at the measured state.
#include <array>
#include <cmath>
#include <cstdint>

#include "minorctl/core/joint_limits.hpp"
#include "minorctl/core/limits/least_change_qp.hpp"
#include "minorctl/core/types.hpp"

namespace minorctl {

enum class LimitStatus : std::uint8_t {
  kOff = 0,            // the stage is not configured
  kInactive = 1,       // no bound touched: the law's acceleration, to the bit
  kActive = 2,         // bounds shaped the acceleration; the whole task is met (s = 1)
  kTaskScaled = 3,     // the task could be met only scaled by s < 1
  kInfeasible = 4,     // the bounds cannot all be met even with the task stopped: box-clamped
  kInvalidBounds = 5,  // a NaN, negative or inverted bound: the step must fail
};

// The statuses whose acceleration is not the law's: the law recomputes its torque from it.
constexpr bool changes_acceleration(LimitStatus s) {
  return s == LimitStatus::kActive || s == LimitStatus::kTaskScaled ||
         s == LimitStatus::kInfeasible;
}

constexpr const char* to_string(LimitStatus s) {
  switch (s) {
    case LimitStatus::kOff: return "off";
    case LimitStatus::kInactive: return "inactive";
    case LimitStatus::kActive: return "active";
    case LimitStatus::kTaskScaled: return "task-scaled";
    case LimitStatus::kInfeasible: return "infeasible";
    case LimitStatus::kInvalidBounds: return "invalid-bounds";
  }
  return "unknown";
}

template <typename Scalar, int N>
struct LimitConfig {
  bool enabled = false;  // off by default: the paper's experiment has no limits
  std::array<JointLimits<Scalar>, static_cast<std::size_t>(N)> joints{};  // infinite: no bound
};

template <typename Scalar, int N>
struct LimitResult {
  LimitStatus status = LimitStatus::kOff;
  Scalar task_scale = Scalar(1);   // s
  std::uint32_t limited_mask = 0;  // bit j: joint j at a bound of its box or of its torque
};

// False for a NaN, a negative speed/acceleration/torque limit or q_min > q_max.
template <typename Scalar, int N>
bool valid_bounds(const LimitConfig<Scalar, N>& cfg) {
  for (const JointLimits<Scalar>& l : cfg.joints) {
    if (std::isnan(l.q_min_rad) || std::isnan(l.q_max_rad) || std::isnan(l.dq_max_radps) ||
        std::isnan(l.ddq_max_radps2) || std::isnan(l.torque_max_Nm))
      return false;
    if (!(l.q_min_rad <= l.q_max_rad) || l.dq_max_radps < Scalar(0) ||
        l.ddq_max_radps2 < Scalar(0) || l.torque_max_Nm < Scalar(0))
      return false;
  }
  return true;
}

// The largest speed y at the end of a period from which a joint still stops inside `room` (the
// distance to its bound at the start of the period) at its acceleration limit A, when it moves at
// v and accelerates uniformly over the period T: y^2 <= 2 A (room - (v + y) T / 2), the exact
// braking condition of a zero-order-hold acceleration (docs/theory.md). Never below 0: stopping
// is always allowed; whether the joint can stop in time is the position bound's question.
template <typename Scalar>
Scalar braking_speed(Scalar room, Scalar v, Scalar A, Scalar T) {
  using std::sqrt;
  const Scalar radicand = A * A * T * T + Scalar(4) * A * (Scalar(2) * room - v * T);
  if (!(radicand > Scalar(0))) return Scalar(0);
  const Scalar y = Scalar(0.5) * (sqrt(radicand) - A * T);
  return y > Scalar(0) ? y : Scalar(0);
}

// The acceleration box of one joint over one period T at position q and speed dq, after SNS
// (Flacco et al., T-RO 2015, Eqs. (18)-(19)): the speed at the end of the period within the speed
// limit and, with an acceleration limit A, within the speed from which the joint still stops in
// its range (braking_speed; without one, SNS's (q_max - q) / T); the position at the end of the
// period inside the range; and |ddq| <= A. Where the bounds disagree (a joint already too fast to
// stop in its range), the acceleration limit wins: the box becomes the point nearest to both,
// clamped to [-A, A]. Returns true on such a conflict.
template <typename Scalar>
bool acceleration_box(const JointLimits<Scalar>& l, Scalar q, Scalar dq, Scalar T, Scalar& lo,
                      Scalar& hi) {
  const Scalar inf = std::numeric_limits<Scalar>::infinity();
  const Scalar A = l.ddq_max_radps2;
  Scalar v_hi = l.dq_max_radps;
  Scalar v_lo = -l.dq_max_radps;
  hi = A;
  lo = -A;
  if (l.q_max_rad < inf) {
    const Scalar room = l.q_max_rad - q;
    v_hi = std::fmin(v_hi, A < inf ? braking_speed(room, dq, A, T) : room / T);
    hi = std::fmin(hi, Scalar(2) * (room - dq * T) / (T * T));
  }
  if (l.q_min_rad > -inf) {
    const Scalar room = q - l.q_min_rad;
    v_lo = std::fmax(v_lo, A < inf ? -braking_speed(room, -dq, A, T) : -room / T);
    lo = std::fmax(lo, Scalar(-2) * (room + dq * T) / (T * T));
  }
  hi = std::fmin(hi, (v_hi - dq) / T);
  lo = std::fmax(lo, (v_lo - dq) / T);
  if (lo <= hi) return false;
  const Scalar mid = std::fmin(A, std::fmax(-A, Scalar(0.5) * (lo + hi)));
  lo = hi = mid;
  return true;
}

namespace detail {

// The solve of limit_acceleration, out of line: a step whose bounds all hold (and a law without
// the stage) never reserves its frame, the QP's and the solver's storage (docs/embedded.md).
template <typename Scalar, int N, int M>
// qp: the bounds, whose right-hand side b this sets (the caller's own, not a copy: stack).
[[gnu::noinline]] void solve_limits(LeastChangeQp<Scalar, N, M>& qp, const Mat<Scalar, M, N>& J,
                                    const Mat<Scalar, N, N>& mass, Vec<Scalar, N>& ddq,
                                    LimitResult<Scalar, N>& res) {
  // One factorisation of the task rows for every solve below; ddq is the preference of each
  // and is written only at the end.
  LeastChangeSolver<Scalar, N, M> solver(J, mass);
  const Vec<Scalar, M> task = J * ddq;
  qp.b = task;
  QpResult<Scalar, N> sol = solver.solve(qp, ddq);
  if (sol.status == QpStatus::kSolved) {
    res.status = LimitStatus::kActive;
  } else {
    qp.b.setZero();
    sol = solver.solve(qp, ddq);
    if (sol.status != QpStatus::kSolved) {
      // Not even a stopped task meets the bounds: the box alone, joint by joint.
      for (int j = 0; j < N; ++j) ddq[j] = std::fmin(qp.hi[j], std::fmax(qp.lo[j], ddq[j]));
      res.status = LimitStatus::kInfeasible;
      res.task_scale = Scalar(0);
      res.limited_mask = (1u << N) - 1u;
      return;
    }
    // Feasibility is monotone in s (the feasible set is convex and holds s = 0), so bisection
    // finds the largest feasible s to 2^-kSteps (2^-24 in float, 2^-32 ~ 2e-10 in double).
    constexpr int kSteps =
        std::numeric_limits<Scalar>::digits < 32 ? std::numeric_limits<Scalar>::digits : 32;
    Scalar s_lo = 0, s_hi = 1;
    for (int k = 0; k < kSteps; ++k) {
      const Scalar s = Scalar(0.5) * (s_lo + s_hi);
      qp.b = s * task;
      const QpResult<Scalar, N> trial = solver.solve(qp, ddq);
      if (trial.status == QpStatus::kSolved) {
        s_lo = s;
        sol = trial;
      } else {
        s_hi = s;
      }
    }
    res.status = LimitStatus::kTaskScaled;
    res.task_scale = s_lo;
  }
  ddq = sol.x;
  res.limited_mask = sol.box_active | sol.general_active;
}

}  // namespace detail

// Applies the stage to ddq in place. q, dq: the state the bounds are for (the measured one, or
// the proposed law's reference); tau_0: the torque at ddq = 0, so that tau = M ddq + tau_0.
template <typename Scalar, int N, int M>
LimitResult<Scalar, N> limit_acceleration(const LimitConfig<Scalar, N>& cfg, Scalar period_s,
                                          const Vec<Scalar, N>& q, const Vec<Scalar, N>& dq,
                                          const Mat<Scalar, M, N>& J, const Mat<Scalar, N, N>& mass,
                                          const Vec<Scalar, N>& tau_0, Vec<Scalar, N>& ddq) {
  LimitResult<Scalar, N> res;
  if (!cfg.enabled) return res;
  if (!valid_bounds(cfg) || !(period_s > Scalar(0))) {
    res.status = LimitStatus::kInvalidBounds;
    return res;
  }
  LeastChangeQp<Scalar, N, M> bounds;
  bool inside = true;
  for (int j = 0; j < N; ++j) {
    const JointLimits<Scalar>& l = cfg.joints[static_cast<std::size_t>(j)];
    acceleration_box(l, q[j], dq[j], period_s, bounds.lo[j], bounds.hi[j]);
    bounds.t_lo[j] = -l.torque_max_Nm - tau_0[j];
    bounds.t_hi[j] = l.torque_max_Nm - tau_0[j];
    const Scalar tau = mass.row(j).dot(ddq);
    inside = inside && ddq[j] >= bounds.lo[j] && ddq[j] <= bounds.hi[j] && tau >= bounds.t_lo[j] &&
             tau <= bounds.t_hi[j];
  }
  res.status = LimitStatus::kInactive;
  if (!inside) detail::solve_limits(bounds, J, mass, ddq, res);
  return res;
}

}  // namespace minorctl
