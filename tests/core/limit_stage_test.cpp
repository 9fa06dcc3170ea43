// The limit stage (core/limits/) against independent solutions of the same problems, in dynamic-size
// double Eigen:
// - the least-change QP against an exhaustive search over active sets (every row free, at its
//   lower or at its upper bound: 3^(2N) candidates, each an equality-constrained least-squares
//   problem solved by a complete orthogonal decomposition; the best feasible one is the optimum);
// - the task scale against a linear programme solved by enumerating the vertices of
//   {(x, s): J x = s a, bounds, 0 <= s <= 1};
// - the bounds over an ensemble of steps of a double integrator, never exceeded.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstring>
#include <random>
#include <vector>

#include "minorctl/core/limits/limit_stage.hpp"

namespace minorctl::test {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// One problem in dynamic double form: rows 0..N-1 the box, N..2N-1 the general (torque) rows.
struct DenseProblem {
  Eigen::MatrixXd J;
  Eigen::VectorXd b;
  Eigen::MatrixXd C;  // 2N x N: [I; T]
  Eigen::VectorXd lo, hi;
};

// A problem of the solver: its matrices (passed by reference to it) and its bounds.
template <typename Scalar, int N, int M>
struct Problem {
  Mat<Scalar, M, N> J = Mat<Scalar, M, N>::Zero();
  Mat<Scalar, N, N> T = Mat<Scalar, N, N>::Zero();
  LeastChangeQp<Scalar, N, M> bounds;
  QpResult<Scalar, N> solve(const Vec<Scalar, N>& pref) const {
    return solve_least_change(J, T, bounds, pref);
  }
};

template <typename Scalar, int N, int M>
DenseProblem dense(const Problem<Scalar, N, M>& p) {
  const LeastChangeQp<Scalar, N, M>& qp = p.bounds;
  DenseProblem d;
  d.J = p.J.template cast<double>();
  d.b = qp.b.template cast<double>();
  d.C.resize(2 * N, N);
  d.C << Eigen::MatrixXd::Identity(N, N), p.T.template cast<double>();
  d.lo.resize(2 * N);
  d.hi.resize(2 * N);
  d.lo << qp.lo.template cast<double>(), qp.t_lo.template cast<double>();
  d.hi << qp.hi.template cast<double>(), qp.t_hi.template cast<double>();
  return d;
}

bool feasible_point(const DenseProblem& d, const Eigen::VectorXd& x, double tol) {
  if ((d.J * x - d.b).cwiseAbs().maxCoeff() > tol * (1 + d.b.cwiseAbs().maxCoeff())) return false;
  const Eigen::VectorXd c = d.C * x;
  for (int r = 0; r < c.size(); ++r) {
    if (c[r] < d.lo[r] - tol * (1 + std::abs(d.lo[r]))) return false;
    if (c[r] > d.hi[r] + tol * (1 + std::abs(d.hi[r]))) return false;
  }
  return true;
}

// The exhaustive oracle: false when no candidate is feasible (the problem is infeasible).
bool exhaustive_optimum(const DenseProblem& d, const Eigen::VectorXd& pref, Eigen::VectorXd& best) {
  const int rows = static_cast<int>(d.C.rows());
  int combos = 1;
  for (int r = 0; r < rows; ++r) combos *= 3;
  double best_cost = kInf;
  for (int code = 0; code < combos; ++code) {
    std::vector<int> act;
    std::vector<double> val;
    int c = code;
    bool usable = true;
    for (int r = 0; r < rows; ++r, c /= 3) {
      const int side = c % 3;
      if (side == 0) continue;
      const double v = side == 1 ? d.lo[r] : d.hi[r];
      if (!std::isfinite(v)) {
        usable = false;
        break;
      }
      act.push_back(r);
      val.push_back(v);
    }
    if (!usable) continue;
    const int k = static_cast<int>(act.size());
    Eigen::MatrixXd A(d.J.rows() + k, d.J.cols());
    Eigen::VectorXd rhs(d.J.rows() + k);
    A.topRows(d.J.rows()) = d.J;
    rhs.head(d.J.rows()) = d.b;
    for (int i = 0; i < k; ++i) {
      A.row(d.J.rows() + i) = d.C.row(act[static_cast<std::size_t>(i)]);
      rhs[d.J.rows() + i] = val[static_cast<std::size_t>(i)];
    }
    const Eigen::VectorXd x =
        pref + A.completeOrthogonalDecomposition().pseudoInverse() * (rhs - A * pref);
    if ((A * x - rhs).cwiseAbs().maxCoeff() > 1e-9 * (1 + rhs.cwiseAbs().maxCoeff())) continue;
    if (!feasible_point(d, x, 1e-10)) continue;
    const double cost = (x - pref).squaredNorm();
    if (cost < best_cost) {
      best_cost = cost;
      best = x;
    }
  }
  return best_cost < kInf;
}

// The largest s in [0, 1] with {x: J x = s a, bounds} not empty, by the vertices of the LP in
// (x, s); -1 when even s = 0 is infeasible. The box must be finite (a pointed polytope).
double lp_largest_scale(const DenseProblem& d, const Eigen::VectorXd& a) {
  const int n = static_cast<int>(d.J.cols());
  const int m = static_cast<int>(d.J.rows());
  const int rows = static_cast<int>(d.C.rows());
  // One-sided candidates: 2 per row, then s = 0 and s = 1.
  const int cands = 2 * rows + 2;
  const int need = n + 1 - m;
  double best = -1;
  std::vector<int> pick(static_cast<std::size_t>(need));
  // Every need-subset of the candidates, in lexicographic order.
  for (int i = 0; i < need; ++i) pick[static_cast<std::size_t>(i)] = i;
  for (;;) {
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + 1, n + 1);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + 1);
    A.topLeftCorner(m, n) = d.J;
    A.block(0, n, m, 1) = -a;
    for (int i = 0; i < need; ++i) {
      const int c = pick[static_cast<std::size_t>(i)];
      if (c < 2 * rows) {
        const int r = c / 2;
        A.block(m + i, 0, 1, n) = d.C.row(r);
        rhs[m + i] = c % 2 == 0 ? d.lo[r] : d.hi[r];
      } else {
        A(m + i, n) = 1;
        rhs[m + i] = c == 2 * rows ? 0 : 1;
      }
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
    if (lu.rank() == n + 1) {
      const Eigen::VectorXd y = lu.solve(rhs);
      const double s = y[n];
      DenseProblem ds = d;
      ds.b = s * a;
      if (s >= -1e-12 && s <= 1 + 1e-12 && feasible_point(ds, y.head(n), 1e-10))
        best = std::max(best, s);
    }
    int i = need - 1;
    while (i >= 0 && pick[static_cast<std::size_t>(i)] == cands - need + i) --i;
    if (i < 0) break;
    ++pick[static_cast<std::size_t>(i)];
    for (int j = i + 1; j < need; ++j)
      pick[static_cast<std::size_t>(j)] = pick[static_cast<std::size_t>(j - 1)] + 1;
  }
  return std::min(best, 1.0);
}

template <int N>
Eigen::Matrix<double, N, N> random_spd(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::Matrix<double, N, N> B;
  for (int i = 0; i < N * N; ++i) B.data()[i] = u(rng);
  return B * B.transpose() + 0.2 * Eigen::Matrix<double, N, N>::Identity();
}

// A random problem: J with entries in [-1, 1], a preferred x of size ~3, box and torque bounds
// around zero that cut it often, and the task J x_pref (what the stage asks).
template <typename Scalar, int N, int M>
Problem<Scalar, N, M> random_problem(std::mt19937& rng, Vec<Scalar, N>& pref) {
  std::uniform_real_distribution<double> u(-1, 1);
  Problem<Scalar, N, M> p;
  LeastChangeQp<Scalar, N, M>& qp = p.bounds;
  for (int i = 0; i < M * N; ++i) p.J.data()[i] = static_cast<Scalar>(u(rng));
  p.T = random_spd<N>(rng).template cast<Scalar>();
  for (int j = 0; j < N; ++j) {
    pref[j] = static_cast<Scalar>(3 * u(rng));
    const double c = 0.5 * u(rng);
    const double w = 0.5 + 2.5 * std::abs(u(rng));
    qp.lo[j] = static_cast<Scalar>(c - w);
    qp.hi[j] = static_cast<Scalar>(c + w);
    const double tc = 0.5 * u(rng);
    const double tw = 1 + 4 * std::abs(u(rng));
    qp.t_lo[j] = static_cast<Scalar>(tc - tw);
    qp.t_hi[j] = static_cast<Scalar>(tc + tw);
  }
  qp.b = p.J * pref;
  return p;
}

template <typename Scalar, int N, int M>
void check_against_exhaustive(unsigned seed, int trials, double tol, int& solved, int& infeasible) {
  std::mt19937 rng(seed);
  for (int t = 0; t < trials; ++t) {
    Vec<Scalar, N> pref;
    const auto problem = random_problem<Scalar, N, M>(rng, pref);
    const DenseProblem d = dense(problem);
    Eigen::VectorXd ref;
    const bool feasible = exhaustive_optimum(d, pref.template cast<double>(), ref);
    const QpResult<Scalar, N> got = problem.solve(pref);
    if (!feasible) {
      EXPECT_EQ(got.status, QpStatus::kInfeasible) << "trial " << t;
      ++infeasible;
      continue;
    }
    ASSERT_EQ(got.status, QpStatus::kSolved) << "trial " << t;
    ++solved;
    const Eigen::VectorXd x = got.x.template cast<double>();
    EXPECT_LE((x - ref).cwiseAbs().maxCoeff(), tol * (1 + ref.cwiseAbs().maxCoeff()))
        << "trial " << t << "\n got " << x.transpose() << "\n ref " << ref.transpose();
  }
}

TEST(LeastChangeQp, MatchesTheExhaustiveActiveSetSearchInDouble) {
  int solved = 0, infeasible = 0;
  check_against_exhaustive<double, 3, 2>(11u, 300, 1e-9, solved, infeasible);
  check_against_exhaustive<double, 4, 2>(12u, 150, 1e-9, solved, infeasible);
  check_against_exhaustive<double, 4, 3>(13u, 150, 1e-9, solved, infeasible);
  // The ensemble holds both outcomes in number, so that neither branch goes untested.
  EXPECT_GT(solved, 150);
  EXPECT_GT(infeasible, 30);
}

TEST(LeastChangeQp, MatchesTheExhaustiveActiveSetSearchInFloat) {
  int solved = 0, infeasible = 0;
  check_against_exhaustive<float, 4, 2>(14u, 150, 2e-4, solved, infeasible);
  EXPECT_GT(solved, 50);
}

TEST(LeastChangeQp, AFeasiblePreferenceIsReturnedUnchanged) {
  Problem<double, 3, 2> p;
  p.J << 1, 2, 3, -1, 0, 1;
  const Vec<double, 3> pref(0.1, -0.2, 0.3);
  p.bounds.b = p.J * pref;
  p.bounds.lo.setConstant(-1);
  p.bounds.hi.setConstant(1);
  const auto got = p.solve(pref);
  ASSERT_EQ(got.status, QpStatus::kSolved);
  EXPECT_EQ(got.box_active, 0u);
  EXPECT_EQ((got.x - pref).cwiseAbs().maxCoeff(), 0.0);
}

// Task rows the others imply (a sum of two rows, a zero row): the solver keeps them when their
// targets agree, against the same exhaustive search, and reports the problem infeasible when they
// do not; a zero row is met only by a zero target.
TEST(LeastChangeQp, DependentAndZeroTaskRowsAreKeptOrReportedInfeasible) {
  std::mt19937 rng(31u);
  int compared = 0;
  for (int t = 0; t < 100; ++t) {
    Vec<double, 4> pref;
    auto p = random_problem<double, 4, 3>(rng, pref);
    if (t % 2 == 0) {
      p.J.row(2) = p.J.row(0) + 0.5 * p.J.row(1);  // implied, consistent target below
    } else {
      p.J.row(1).setZero();
    }
    // A target the preference does not meet, so that the task rows move it.
    p.bounds.b = p.J * (0.5 * pref);
    const DenseProblem d = dense(p);
    Eigen::VectorXd ref;
    const auto got = p.solve(pref);
    if (exhaustive_optimum(d, pref, ref)) {
      ASSERT_EQ(got.status, QpStatus::kSolved) << "trial " << t;
      EXPECT_LE((got.x - ref).cwiseAbs().maxCoeff(), 1e-9 * (1 + ref.cwiseAbs().maxCoeff()))
          << "trial " << t;
      ++compared;
    } else {
      EXPECT_EQ(got.status, QpStatus::kInfeasible) << "trial " << t;
    }
    // The implied row's target off by 1e-3, or the zero row's target nonzero: nothing meets it.
    if (t % 2 == 0)
      p.bounds.b[2] += 1e-3;
    else
      p.bounds.b[1] = 1e-3;
    EXPECT_EQ(p.solve(pref).status, QpStatus::kInfeasible) << "trial " << t;
  }
  EXPECT_GT(compared, 30);
}

template <typename Scalar, int N, int M>
LimitConfig<Scalar, N> limits_of(const Problem<Scalar, N, M>& p) {
  const LeastChangeQp<Scalar, N, M>& qp = p.bounds;
  LimitConfig<Scalar, N> cfg;
  cfg.enabled = true;
  for (int j = 0; j < N; ++j) {
    // A box [lo, hi] as an acceleration limit needs a symmetric one: used with zero-centred boxes.
    cfg.joints[static_cast<std::size_t>(j)].ddq_max_radps2 = qp.hi[j];
    cfg.joints[static_cast<std::size_t>(j)].torque_max_Nm = qp.t_hi[j];
  }
  return cfg;
}

// The stage on symmetric acceleration and torque limits (no range, no speed limit), so that its
// box and torque rows are exactly the LP's: s against the vertex enumeration, ddq against the
// exhaustive QP at that s, and s = 1 whenever the unscaled problem is feasible.
TEST(LimitStage, TaskScaleIsTheLargestFeasibleAndOneWhenTheTaskFits) {
  std::mt19937 rng(21u);
  std::uniform_real_distribution<double> u(-1, 1);
  int scaled = 0, whole = 0, untouched = 0;
  for (int t = 0; t < 300; ++t) {
    Vec<double, 4> pref;
    auto problem = random_problem<double, 4, 2>(rng, pref);
    auto& qp = problem.bounds;
    for (int j = 0; j < 4; ++j) {
      qp.lo[j] = -qp.hi[j] * 0.5 - 0.3;
      qp.hi[j] = -qp.lo[j];
      qp.t_lo[j] = -qp.t_hi[j] * 0.5 - 0.5;
      qp.t_hi[j] = -qp.t_lo[j];
    }
    const LimitConfig<double, 4> cfg = limits_of(problem);
    const Vec<double, 4> zero = Vec<double, 4>::Zero();
    Vec<double, 4> ddq = pref;
    const auto res =
        limit_acceleration<double, 4, 2>(cfg, 0.002, zero, zero, problem.J, problem.T, zero, ddq);
    const DenseProblem d = dense(problem);
    const Eigen::VectorXd a = problem.J * pref;
    const double s_ref = lp_largest_scale(d, a);
    ASSERT_GE(s_ref, 0.0) << "zero-centred bounds always hold ddq = 0";
    EXPECT_NEAR(res.task_scale, s_ref, 1e-9) << "trial " << t;
    if (res.status == LimitStatus::kInactive) {
      ++untouched;
      EXPECT_EQ(ddq, pref);
      continue;
    }
    if (s_ref > 1 - 1e-9) {
      EXPECT_EQ(res.status, LimitStatus::kActive);
      EXPECT_EQ(res.task_scale, 1.0);
      ++whole;
    } else {
      EXPECT_EQ(res.status, LimitStatus::kTaskScaled);
      ++scaled;
    }
    DenseProblem ds = d;
    ds.b = res.task_scale * a;
    Eigen::VectorXd ref;
    ASSERT_TRUE(exhaustive_optimum(ds, pref, ref));
    EXPECT_LE((ddq - ref).cwiseAbs().maxCoeff(), 1e-8 * (1 + ref.cwiseAbs().maxCoeff()))
        << "trial " << t;
    // The direction is kept: J ddq = s J ddq_law.
    EXPECT_LE((problem.J * ddq - res.task_scale * a).cwiseAbs().maxCoeff(), 1e-9 * (1 + a.norm()));
  }
  EXPECT_GT(scaled, 20);
  EXPECT_GT(whole, 20);
  (void)untouched;  // the untouched path: FarBoundsLeaveTheAccelerationUnchangedToTheBit
}

// A double integrator per joint (q'' = ddq over each period, zero-order hold) driven by random
// preferred accelerations through the stage: the range, the speed and the acceleration limit are
// never exceeded, and the torque rows hold.
TEST(LimitStage, BoundsAreNeverExceededOverAnEnsembleOfSteps) {
  constexpr int N = 4;
  const double T = 0.002;
  std::mt19937 rng(31u);
  std::uniform_real_distribution<double> u(-1, 1);
  LimitConfig<double, N> cfg;
  cfg.enabled = true;
  for (auto& l : cfg.joints) {
    l.q_min_rad = -1.0 - 0.5 * std::abs(u(rng));
    l.q_max_rad = 1.0 + 0.5 * std::abs(u(rng));
    l.dq_max_radps = 1.0 + std::abs(u(rng));
    l.ddq_max_radps2 = 20 + 20 * std::abs(u(rng));
  }
  Eigen::Matrix<double, 2, N> J;
  for (int i = 0; i < 2 * N; ++i) J.data()[i] = u(rng);
  const Eigen::Matrix<double, N, N> mass = random_spd<N>(rng);
  // Torque limits that bind (below the torque of every joint at its acceleration limit) but leave
  // each joint's braking feasible: a joint that must brake at A always can.
  for (int j = 0; j < N; ++j) {
    double full = 2.0;
    for (int k = 0; k < N; ++k)
      full += std::abs(mass(j, k)) * cfg.joints[static_cast<std::size_t>(k)].ddq_max_radps2;
    cfg.joints[static_cast<std::size_t>(j)].torque_max_Nm = 0.7 * full;
  }
  int torque_active = 0;
  Vec<double, N> q = Vec<double, N>::Zero(), dq = Vec<double, N>::Zero();
  int active = 0;
  for (int step = 0; step < 20000; ++step) {
    Vec<double, N> ddq;
    for (int j = 0; j < N; ++j) ddq[j] = 80 * u(rng) - 40 * q[j];  // pushes into the limits
    const Vec<double, N> tau0 = Vec<double, N>::Constant(2.0);
    const auto res = limit_acceleration<double, N, 2>(cfg, T, q, dq, J, mass, tau0, ddq);
    ASSERT_NE(res.status, LimitStatus::kInvalidBounds);
    ASSERT_NE(res.status, LimitStatus::kInfeasible) << "step " << step;
    active += res.status != LimitStatus::kInactive;
    const Vec<double, N> tau = mass * ddq + tau0;
    for (int j = 0; j < N; ++j)
      torque_active +=
          std::abs(tau[j]) > cfg.joints[static_cast<std::size_t>(j)].torque_max_Nm * (1 - 1e-9);
    for (int j = 0; j < N; ++j) {
      const auto& l = cfg.joints[static_cast<std::size_t>(j)];
      ASSERT_LE(std::abs(ddq[j]), l.ddq_max_radps2 * (1 + 1e-12)) << "step " << step;
      ASSERT_LE(std::abs(tau[j]), l.torque_max_Nm * (1 + 1e-12)) << "step " << step;
    }
    q += dq * T + 0.5 * ddq * T * T;
    dq += ddq * T;
    for (int j = 0; j < N; ++j) {
      const auto& l = cfg.joints[static_cast<std::size_t>(j)];
      ASSERT_LE(q[j], l.q_max_rad + 1e-12) << "joint " << j << " step " << step;
      ASSERT_GE(q[j], l.q_min_rad - 1e-12) << "joint " << j << " step " << step;
      ASSERT_LE(std::abs(dq[j]), l.dq_max_radps + 1e-12) << "joint " << j << " step " << step;
    }
  }
  EXPECT_GT(active, 1000);
  EXPECT_GT(torque_active, 100);
}

TEST(LimitStage, FarBoundsLeaveTheAccelerationUnchangedToTheBit) {
  std::mt19937 rng(41u);
  LimitConfig<float, 4> cfg;
  cfg.enabled = true;
  for (auto& l : cfg.joints) {
    l.q_min_rad = -1e3f;
    l.q_max_rad = 1e3f;
    l.dq_max_radps = 1e3f;
    l.ddq_max_radps2 = 1e6f;
    l.torque_max_Nm = 1e6f;
  }
  for (int t = 0; t < 100; ++t) {
    Vec<float, 4> pref;
    const auto problem = random_problem<float, 4, 2>(rng, pref);
    Vec<float, 4> ddq = pref;
    const Vec<float, 4> q = pref * 0.1f;
    const auto res = limit_acceleration<float, 4, 2>(cfg, 0.002f, q, q, problem.J, problem.T,
                                                     Vec<float, 4>::Ones(), ddq);
    EXPECT_EQ(res.status, LimitStatus::kInactive);
    EXPECT_FALSE(changes_acceleration(res.status));
    EXPECT_EQ(std::memcmp(ddq.data(), pref.data(), sizeof(ddq)), 0);
  }
}

TEST(LimitStage, NanOrInvertedBoundsAreReportedNotUsed) {
  const Mat<double, 2, 3> J = Mat<double, 2, 3>::Ones();
  const Mat<double, 3, 3> mass = Mat<double, 3, 3>::Identity();
  const Vec<double, 3> zero = Vec<double, 3>::Zero();
  const auto check = [&](auto mutate) {
    LimitConfig<double, 3> cfg;
    cfg.enabled = true;
    mutate(cfg.joints[1]);
    Vec<double, 3> ddq(1, 2, 3);
    const auto res = limit_acceleration<double, 3, 2>(cfg, 0.002, zero, zero, J, mass, zero, ddq);
    EXPECT_EQ(res.status, LimitStatus::kInvalidBounds);
    EXPECT_EQ(ddq, (Vec<double, 3>(1, 2, 3)));
  };
  check([](JointLimits<double>& l) { l.q_min_rad = std::nan(""); });
  check([](JointLimits<double>& l) { l.torque_max_Nm = std::nan(""); });
  check([](JointLimits<double>& l) {
    l.q_min_rad = 1;
    l.q_max_rad = -1;
  });
  check([](JointLimits<double>& l) { l.dq_max_radps = -1; });
  check([](JointLimits<double>& l) { l.ddq_max_radps2 = -1; });
}

// A joint beyond its range, moving away from it: the box brakes at the acceleration limit.
TEST(LimitStage, AJointTooFastToStopInRangeBrakesAtItsAccelerationLimit) {
  JointLimits<double> l;
  l.q_max_rad = 1;
  l.ddq_max_radps2 = 10;
  double lo = 0, hi = 0;
  EXPECT_TRUE(acceleration_box(l, 1.01, 2.0, 0.002, lo, hi));
  EXPECT_EQ(lo, -10);
  EXPECT_EQ(hi, -10);
  // Inside its range and slow: the box is [-A, the range's bound], no conflict.
  EXPECT_FALSE(acceleration_box(l, 0.0, 0.0, 0.002, lo, hi));
  EXPECT_EQ(lo, -10);
  EXPECT_EQ(hi, 10);
}

}  // namespace
}  // namespace minorctl::test
