// Each control law against a direct evaluation of its equations in the test, in dynamic-size Eigen
// with JacobiSVD pseudoinverses and full inverses, at random states and targets; for N = 3 and 4 in
// double and N = 3 in float.
//
// The model terms (J, Jdot dtheta, M, N, x) come from the double PlanarArm, which
// planar_arm_*_test.cpp checks against independent references; everything the law does with them
// is recomputed here.
//
// Tolerances relative to ||tau||: double 1e-9 for the baselines, 1e-6 for the proposed law (its
// Eq. (9) divides by dt = 2 ms the difference of two Eq. (6) velocities, and the reference
// gradient of H is a central difference accurate to ~1e-9); float 2e-3 for the baselines and
// 2e-2 for the proposed law (float rounding of dtheta_d ~1e-7 rad/s divided by dt gives ~5e-5 rad/s^2
// against command accelerations of ~1e-2 .. 1 rad/s^2 at random states). A wrong sign, gain or index in
// any term changes the torque at order 1, far above these.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "core_test_support.hpp"
#include "minorctl/arms/compiled_arms.hpp"
#include "minorctl/core/any_law.hpp"
#include "minorctl/core/planar_arm.hpp"

namespace minorctl::test {
namespace {

template <int N>
struct Model {
  Eigen::MatrixXd J, M, Jp;
  Eigen::VectorXd bias, ddx_star;
  Eigen::Vector2d x;
};

// The baselines' task command of Eqs. (3) and (5): ddx* = ddx_d + K_v (dx_d - J dq) + K_p (x_d - x) - Jdot dq.
template <int N>
Model<N> model(const PlanarArm<N, double>& arm, const Vec<double, N>& q, const Vec<double, N>& dq,
               const TaskTarget<double, 2>& t, const Gains<double>& g) {
  Model<N> m;
  m.J = arm.jacobian(q);
  m.M = arm.mass_matrix(q);
  m.bias = arm.bias_torque(q, dq);
  m.x = arm.forward_kinematics(q);
  m.Jp = svd_pinv_rank(m.J, 2);
  const Eigen::Vector2d jdq = arm.jacobian_dot_qdot(q, dq);
  m.ddx_star = t.acceleration_mps2 + g.kv_per_s * (t.velocity_mps - m.J * Eigen::VectorXd(dq)) +
               g.kp_per_s2 * (t.position_m - m.x) - jdq;
  return m;
}

// H of Eq. (7) by nested loops over the 2x2 minors, and its central-difference gradient.
template <int N>
double H_of(const PlanarArm<N, double>& arm, const Vec<double, N>& q) {
  const Eigen::MatrixXd J = arm.jacobian(q);
  double log_sum = 0;
  int p = 0;
  for (int i = 0; i < N; ++i)
    for (int j = i + 1; j < N; ++j, ++p)
      log_sum += std::log(std::abs(J(0, i) * J(1, j) - J(0, j) * J(1, i)));
  return std::exp(log_sum / p);
}
template <int N>
Eigen::VectorXd grad_H(const PlanarArm<N, double>& arm, const Vec<double, N>& q) {
  Eigen::VectorXd g(N);
  const double h = 1e-6;
  for (int k = 0; k < N; ++k) {
    const Vec<double, N> e = h * Vec<double, N>::Unit(k);
    g[k] = (H_of<N>(arm, q + e) - H_of<N>(arm, q - e)) / (2 * h);
  }
  return g;
}

template <typename Case>
class LawEquations : public ::testing::Test {
 protected:
  static constexpr int kN = Case::N;
  using ScalarT = typename Case::Scalar;
  static constexpr bool kFloat = std::is_same_v<ScalarT, float>;
  std::mt19937 rng_{2024u + static_cast<unsigned>(kN)};

  struct State {
    PlanarArm<kN, double> arm_d;
    PlanarArm<kN, ScalarT> arm;
    Vec<double, kN> q, dq;
    TaskTarget<double, 2> target;
    StepInput<ScalarT, kN, 2> in;
  };
  // A random arm, state and target, away from singular J and zero minors (sigma_min >= 0.1 L,
  // |minor| >= 0.05 L^2), all values representable in ScalarT.
  State random_state() {
    for (;;) {
      State s;
      s.arm_d = representable<ScalarT>(random_arm<kN>(rng_));
      s.arm = cast_arm<ScalarT>(s.arm_d);
      s.q = representable<ScalarT>(random_vector<kN>(rng_, -3.2, 3.2));
      s.dq = representable<ScalarT>(random_vector<kN>(rng_, -1.0, 1.0));
      const Eigen::MatrixXd J = s.arm_d.jacobian(s.q);
      double L = 0;
      for (const auto& l : s.arm_d.links) L += l.length_m / kN;
      if (Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues()[1] < 0.1 * L) continue;
      bool small_minor = false;
      for (int i = 0; i < kN; ++i)
        for (int j = i + 1; j < kN; ++j)
          small_minor =
              small_minor || std::abs(J(0, i) * J(1, j) - J(0, j) * J(1, i)) < 0.05 * L * L;
      if (small_minor) continue;
      s.target.position_m = representable<ScalarT>(
          Vec<double, 2>(s.arm_d.forward_kinematics(s.q) + random_vector<2>(rng_, -0.05, 0.05)));
      s.target.velocity_mps = representable<ScalarT>(random_vector<2>(rng_, -0.5, 0.5));
      s.target.acceleration_mps2 = representable<ScalarT>(random_vector<2>(rng_, -1.0, 1.0));
      s.in.q_rad = s.q.template cast<ScalarT>();
      s.in.dq_radps = s.dq.template cast<ScalarT>();
      s.in.target.position_m = s.target.position_m.template cast<ScalarT>();
      s.in.target.velocity_mps = s.target.velocity_mps.template cast<ScalarT>();
      s.in.target.acceleration_mps2 = s.target.acceleration_mps2.template cast<ScalarT>();
      return s;
    }
  }
  static LawConfig<ScalarT, kN> config() {
    LawConfig<ScalarT, kN> cfg;
    cfg.task.kp_per_s2 = ScalarT(100);  // distinct gains so that a swapped gain is caught
    cfg.task.kv_per_s = ScalarT(20);
    cfg.joint.kp_per_s2 = ScalarT(400);
    cfg.joint.kv_per_s = ScalarT(40);
    return cfg;
  }
  static Gains<double> task_gains() { return {100.0, 20.0}; }
  static double base_tol() { return kFloat ? 2e-3 : 1e-9; }
};

using Cases = ::testing::Types<ArmCase<3, double>, ArmCase<4, double>, ArmCase<3, float>>;
TYPED_TEST_SUITE(LawEquations, Cases);

// Eqs. (2)-(3) and tau = M ddtheta_d + N.
TYPED_TEST(LawEquations, KhatibMatchesEquations2And3) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int N = TypeParam::N;
  for (int trial = 0; trial < 20; ++trial) {
    const auto s = this->random_state();
    const auto m = model<N>(s.arm_d, s.q, s.dq, s.target, this->task_gains());
    const Eigen::MatrixXd Minv = m.M.inverse();
    const Eigen::VectorXd ddq =
        Minv * m.J.transpose() * (m.J * Minv * m.J.transpose()).inverse() * m.ddx_star;
    const Eigen::VectorXd tau = m.M * ddq + m.bias;
    KhatibLaw<PlanarArm<N, Scalar>> law(s.arm, this->config());
    StepOutput<Scalar, N> out;
    EXPECT_EQ(law.step(s.in, out), StepStatus::kOk);
    EXPECT_TRUE(near_matrix(out.torque_Nm, tau, this->base_tol(), tau.norm()));
    EXPECT_TRUE(
        near_matrix(out.ddq_command_radps2, ddq, this->base_tol(), tau.norm() / m.M.norm()));
  }
}

// Eqs. (4)-(5), with a generic SVD pseudoinverse of M (I - J^+ J) cut at rank N - M.
// Why the cut: M (I - J^+ J) has exact rank N - M (J^+ J projects onto the M-dimensional row space),
// but in floating point its M zero singular values come out at ~1e-16 ||M|| instead of 0; a generic
// pseudoinverse treats them as nonzero and inverts them into ~1e16, so the "projection" removes an
// arbitrary large component. Keeping exactly N - M singular values is the mathematically exact rank.
TYPED_TEST(LawEquations, HollerbachSuhMatchesEquations4And5) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int N = TypeParam::N;
  double naive_worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const auto s = this->random_state();
    const auto m = model<N>(s.arm_d, s.q, s.dq, s.target, this->task_gains());
    const Eigen::VectorXd tau_hat = m.M * m.Jp * m.ddx_star + m.bias;  // Eq. (5)
    const Eigen::MatrixXd A = m.M * (Eigen::MatrixXd::Identity(N, N) - m.Jp * m.J);
    const Eigen::VectorXd tau = tau_hat - m.M * svd_pinv_rank(A, N - 2) * tau_hat;  // Eq. (4)
    HollerbachSuhLaw<PlanarArm<N, Scalar>> law(s.arm, this->config());
    StepOutput<Scalar, N> out;
    EXPECT_EQ(law.step(s.in, out), StepStatus::kOk);
    EXPECT_TRUE(near_matrix(out.torque_Nm, tau, this->base_tol(), tau.norm()));
    const Eigen::VectorXd t = out.torque_Nm.template cast<double>();

    // The torque is no larger than tau_hat, achieves the task acceleration
    // (J ddtheta + Jdot dtheta = ddx_d + K_v e' + K_p e, i.e. J ddtheta = ddx*, with
    // ddtheta = M^-1 (tau - N)), and is minimal among the torques that do: (M Z)^T tau = 0.
    EXPECT_LE(t.norm(), tau_hat.norm() * (1 + this->base_tol()));
    const Eigen::VectorXd ddq = m.M.ldlt().solve(t - m.bias);
    EXPECT_TRUE(near_matrix(m.J * ddq, m.ddx_star, this->base_tol() * 10, m.ddx_star.norm()));
    const Eigen::MatrixXd Z = m.J.fullPivLu().kernel();
    EXPECT_TRUE(near_matrix((m.M * Z).transpose() * t, Eigen::VectorXd::Zero(N - 2),
                            this->base_tol() * 10, (m.M * Z).norm() * t.norm()));
    // The law's reported acceleration is the one its torque produces.
    EXPECT_TRUE(near_matrix(m.M * out.ddq_command_radps2.template cast<double>() + m.bias, t,
                            this->base_tol(), t.norm()));

    // Observation, not an assertion: the same Eq. (4) with a pseudoinverse that keeps every
    // nonzero singular value (JacobiSVD with a 1e-300 relative threshold).
    const Eigen::VectorXd naive = tau_hat - m.M * svd_pinv_threshold(A, 1e-300) * tau_hat;
    naive_worst = std::max(naive_worst, (naive - tau).norm() / tau.norm());
  }
  this->RecordProperty("naive_pinv_max_relative_error", sci(naive_worst));
  std::printf(
      "[ observation ] Eq. (4) with an uncut SVD pseudoinverse: max relative torque error %.3g\n",
      naive_worst);
}

// RDC by brute force over the C(N, 2) subsets: the subset's joints solve J_s dds = ddx*, the others
// have zero acceleration (constant velocity over the sample), the smallest ||M ddq + N|| wins.
TYPED_TEST(LawEquations, RdcPicksTheSubsetOfSmallestTorque) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int N = TypeParam::N;
  int changes = 0, last = -1;
  for (int trial = 0; trial < 40; ++trial) {
    const auto s = this->random_state();
    const auto m = model<N>(s.arm_d, s.q, s.dq, s.target, this->task_gains());
    double best = 1e300, second = 1e300;
    int best_index = -1, index = 0;
    Eigen::VectorXd best_tau, best_ddq;
    for (int i = 0; i < N; ++i) {
      for (int j = i + 1; j < N; ++j, ++index) {
        Eigen::Matrix2d A;
        A << m.J.col(i), m.J.col(j);
        const Eigen::Vector2d dds = A.inverse() * m.ddx_star;
        Eigen::VectorXd ddq = Eigen::VectorXd::Zero(N);
        ddq[i] = dds[0];
        ddq[j] = dds[1];
        const Eigen::VectorXd tau = m.M * ddq + m.bias;
        if (tau.norm() < best) {
          second = best;
          best = tau.norm();
          best_index = index;
          best_tau = tau;
          best_ddq = ddq;
        } else {
          second = std::min(second, tau.norm());
        }
      }
    }
    if (second - best < 10 * this->base_tol() * best)
      continue;  // a near tie: either answer is right
    RdcLaw<PlanarArm<N, Scalar>> law(s.arm, this->config());
    StepOutput<Scalar, N> out;
    EXPECT_EQ(law.step(s.in, out), StepStatus::kOk);
    EXPECT_EQ(out.rdc_subset, best_index);
    EXPECT_TRUE(near_matrix(out.torque_Nm, best_tau, this->base_tol(), best));
    EXPECT_TRUE(near_matrix(out.ddq_command_radps2, best_ddq, this->base_tol(), best / m.M.norm()));
    changes += (best_index != last);
    last = best_index;
  }
  EXPECT_GT(changes, 3) << "the sample should exercise several winning subsets";
}

// The proposed law over two consecutive steps, with the reading documented in laws/proposed.hpp:
// step 0: theta_d^0 = theta^0, dtheta_d^0 = dtheta^0, ddtheta_d^0 = 0, so tau^0 = N(theta^0, dtheta^0);
//         dtheta_d^1 = J^+(theta^0) dx_d^0 + kappa (I - J^+ J)(theta^0) grad H(theta^0)     (6)
//         theta_d^1 = theta_d^0 + dtheta_d^0 dt                                              (8)
// step 1: dtheta_d^2 from Eq. (6) at theta^1, ddtheta_d^1 = (dtheta_d^2 - dtheta_d^1) / dt     (9)
//         tau^1 = M(theta^1) {ddtheta_d^1 + K'_v (dtheta_d^1 - dtheta^1) + K'_p (theta_d^1 - theta^1)} + N   (10)
// kappa = 0.5 (not the paper's 0.001) so that the null-space term weighs in the comparison; with
// and without the CLIK correction dx_d + K (x_d - x) in Eq. (6).
TYPED_TEST(LawEquations, ProposedMatchesEquations6To10OverTwoSteps) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int N = TypeParam::N;
  const double tol = this->kFloat ? 2e-2 : 1e-6;
  for (const double clik : {0.0, 10.0}) {
    for (int trial = 0; trial < 10; ++trial) {
      auto cfg = this->config();
      cfg.kappa = Scalar(0.5);
      cfg.clik_gain_per_s = Scalar(clik);
      const double dt = static_cast<double>(cfg.period_s);
      const double kappa = 0.5, kp = 400, kv = 40;
      const auto s0 = this->random_state();
      // The second measurement: near the first (as after one sample), same arm.
      auto s1 = s0;
      s1.q = representable<Scalar>(
          Vec<double, N>(s0.q + dt * s0.dq + random_vector<N>(this->rng_, -1e-3, 1e-3)));
      s1.dq =
          representable<Scalar>(Vec<double, N>(s0.dq + random_vector<N>(this->rng_, -0.05, 0.05)));
      s1.target.position_m =
          representable<Scalar>(Vec<double, 2>(s0.target.position_m + dt * s0.target.velocity_mps));
      s1.target.velocity_mps = representable<Scalar>(
          Vec<double, 2>(s0.target.velocity_mps + random_vector<2>(this->rng_, -0.01, 0.01)));
      s1.in.q_rad = s1.q.template cast<Scalar>();
      s1.in.dq_radps = s1.dq.template cast<Scalar>();
      s1.in.target.position_m = s1.target.position_m.template cast<Scalar>();
      s1.in.target.velocity_mps = s1.target.velocity_mps.template cast<Scalar>();

      const auto eq6 = [&](const decltype(s0)& s) {
        const Eigen::MatrixXd J = s.arm_d.jacobian(s.q);
        const Eigen::MatrixXd Jp = svd_pinv_rank(J, 2);
        const Eigen::Vector2d dx =
            s.target.velocity_mps + clik * (s.target.position_m - s.arm_d.forward_kinematics(s.q));
        return Eigen::VectorXd(Jp * dx + kappa * (Eigen::MatrixXd::Identity(N, N) - Jp * J) *
                                             grad_H<N>(s.arm_d, s.q));
      };
      const Eigen::VectorXd q0 = s0.q, dq0 = s0.dq, q1 = s1.q, dq1 = s1.dq;
      const Eigen::VectorXd tau0 = s0.arm_d.bias_torque(s0.q, s0.dq);
      const Eigen::VectorXd dqd1 = eq6(s0);
      const Eigen::VectorXd qd1 = q0 + dq0 * dt;
      const Eigen::VectorXd dqd2 = eq6(s1);
      const Eigen::VectorXd ddqd1 = (dqd2 - dqd1) / dt;
      const Eigen::MatrixXd M1 = s1.arm_d.mass_matrix(s1.q);
      const Eigen::VectorXd tau1 = M1 * (ddqd1 + kv * (dqd1 - dq1) + kp * (qd1 - q1)) +
                                   Eigen::VectorXd(s1.arm_d.bias_torque(s1.q, s1.dq));

      ProposedLaw<PlanarArm<N, Scalar>> law(s0.arm, cfg);
      StepOutput<Scalar, N> out;
      EXPECT_EQ(law.step(s0.in, out), StepStatus::kOk);
      EXPECT_TRUE(near_matrix(out.torque_Nm, tau0, this->base_tol(), tau0.norm())) << "step 0";
      EXPECT_TRUE(near_matrix(out.ddq_command_radps2, Eigen::VectorXd::Zero(N), 0.0))
          << "ddtheta_d^0 = 0";
      EXPECT_TRUE(near_matrix(law.desired_position_rad(), qd1, this->base_tol())) << "Eq. (8)";
      EXPECT_TRUE(near_matrix(law.desired_velocity_radps(), dqd1, tol * 1e-2, dqd1.norm()))
          << "Eq. (6)";

      EXPECT_EQ(law.step(s1.in, out), StepStatus::kOk);
      EXPECT_TRUE(near_matrix(out.ddq_command_radps2, ddqd1, tol, tau1.norm() / M1.norm()))
          << "Eq. (9)";
      EXPECT_TRUE(near_matrix(out.torque_Nm, tau1, tol, tau1.norm())) << "Eq. (10), clik " << clik;
      EXPECT_TRUE(near_matrix(law.desired_position_rad(), Eigen::VectorXd(qd1 + dqd1 * dt),
                              this->base_tol()));
      EXPECT_TRUE(near_matrix(law.desired_velocity_radps(), dqd2, tol * 1e-2, dqd2.norm()));
    }
  }
}

// reset() starts a new motion from the next measurement.
TYPED_TEST(LawEquations, ProposedResetRestartsFromTheMeasurement) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int N = TypeParam::N;
  const auto s0 = this->random_state();
  const auto s1 = this->random_state();
  ProposedLaw<PlanarArm<N, Scalar>> law(s0.arm, this->config());
  StepOutput<Scalar, N> out;
  law.step(s0.in, out);
  law.step(s0.in, out);
  law.reset();
  auto in = s0.in;
  in.q_rad = s1.in.q_rad;
  in.dq_radps = s1.in.dq_radps;
  law.step(in, out);
  const Eigen::VectorXd tau =
      s0.arm_d.bias_torque(s1.q, s1.dq);  // theta_d = theta, dtheta_d = dtheta, ddtheta_d = 0
  EXPECT_TRUE(near_matrix(out.torque_Nm, tau, this->base_tol(), tau.norm()));
}

// The scale-free null-space forms: an arm twice the size, commanded twice the task velocity, gets
// the same desired joint velocity of Eq. (6) with kappa P grad log H and with the speed-scaled
// form, while with the paper's kappa P grad H its null-space part grows by 2^M = 4 (H and its
// gradient scale with the minors, which scale with length^2). Checked against the 1 m arm's step.
TEST(ProposedNullSpaceForm, ScaleFreeFormsDoNotDependOnTheArmsSize) {
  using Arm = PlanarArm<3, double>;
  const Arm small = Arm::uniform_rods(1.0, 10.0, 9.81);
  const Arm large = Arm::uniform_rods(2.0, 10.0, 9.81);
  StepInput<double, 3, 2> in;
  in.q_rad = Vec<double, 3>(2.44, -0.87, -0.17);
  in.target.velocity_mps = Vec<double, 2>(0.3, -0.2);
  auto desired_velocity = [&](const Arm& arm, double size, NullSpaceForm form, double kappa) {
    LawConfig<double, 3> cfg;
    cfg.null_space = form;
    cfg.kappa = kappa;
    cfg.minor_epsilon = 0;
    ProposedLaw<Arm> law(arm, cfg);
    StepInput<double, 3, 2> scaled = in;
    scaled.target.position_m = arm.forward_kinematics(in.q_rad);
    scaled.target.velocity_mps *= size;
    StepOutput<double, 3> out;
    EXPECT_EQ(law.step(scaled, out), StepStatus::kOk);
    return Vec<double, 3>(law.desired_velocity_radps());
  };
  const Vec<double, 3> min_norm = desired_velocity(small, 1, NullSpaceForm::kMeasure, 0);
  EXPECT_TRUE(near_matrix(desired_velocity(large, 2, NullSpaceForm::kMeasure, 0), min_norm, 1e-12,
                          min_norm.norm()));
  for (double kappa : {0.1, 1.0}) {
    const Vec<double, 3> log_small = desired_velocity(small, 1, NullSpaceForm::kLogMeasure, kappa);
    const Vec<double, 3> log_large = desired_velocity(large, 2, NullSpaceForm::kLogMeasure, kappa);
    ASSERT_GT((log_small - min_norm).norm(), 1e-3 * kappa) << "the null-space term must act";
    EXPECT_TRUE(near_matrix(log_large, log_small, 1e-12, log_small.norm())) << "kappa " << kappa;
    const Vec<double, 3> paper_small = desired_velocity(small, 1, NullSpaceForm::kMeasure, kappa);
    const Vec<double, 3> paper_large = desired_velocity(large, 2, NullSpaceForm::kMeasure, kappa);
    const Vec<double, 3> expected_large = min_norm + 4.0 * (paper_small - min_norm);
    EXPECT_TRUE(near_matrix(paper_large, expected_large, 1e-12, expected_large.norm()))
        << "kappa " << kappa;
    // The speed-scaled form: the null-space part is kappa |J^+ dx_d| long, along the paper's
    // null-space part, and the same for both arms.
    const Vec<double, 3> speed_small =
        desired_velocity(small, 1, NullSpaceForm::kSpeedScaled, kappa);
    const Vec<double, 3> speed_large =
        desired_velocity(large, 2, NullSpaceForm::kSpeedScaled, kappa);
    const Vec<double, 3> null_part = speed_small - min_norm;
    EXPECT_NEAR(null_part.norm(), kappa * min_norm.norm(), 1e-12 * min_norm.norm())
        << "kappa " << kappa;
    const Vec<double, 3> paper_null = paper_small - min_norm;
    EXPECT_NEAR(null_part.dot(paper_null), null_part.norm() * paper_null.norm(),
                1e-9 * null_part.norm() * paper_null.norm());
    EXPECT_TRUE(near_matrix(speed_large, speed_small, 1e-12, speed_small.norm()))
        << "kappa " << kappa;
  }
}

// ---- Safety in the step ----

template <typename Scalar>
class StepSafety : public ::testing::Test {
 protected:
  using Arm = PlanarArm<3, Scalar>;
  using Input = StepInput<Scalar, 3, 2>;
  Arm arm_ = Arm::uniform_rods(Scalar(1), Scalar(10), Scalar(9.81));
  Input valid_input() const {
    Input in;
    in.q_rad = Vec<Scalar, 3>(Scalar(2.44), Scalar(-0.87), Scalar(-0.17));
    in.dq_radps = Vec<Scalar, 3>(Scalar(0.1), Scalar(-0.2), Scalar(0.3));
    in.target.position_m =
        arm_.forward_kinematics(in.q_rad) + Vec<Scalar, 2>(Scalar(0.01), Scalar(-0.02));
    in.target.velocity_mps = Vec<Scalar, 2>(Scalar(0.3), Scalar(-0.2));
    in.target.acceleration_mps2 = Vec<Scalar, 2>(Scalar(1.4), Scalar(-1.1));
    return in;
  }
};
using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(StepSafety, Scalars);

TYPED_TEST(StepSafety, NonFiniteInputGivesInvalidInputAndZeroTorqueForEveryLaw) {
  using Scalar = TypeParam;
  const Scalar bad_values[] = {std::numeric_limits<Scalar>::quiet_NaN(),
                               std::numeric_limits<Scalar>::infinity(),
                               -std::numeric_limits<Scalar>::infinity()};
  for (Method method : kAllMethods) {
    for (int field = 0; field < 5; ++field) {
      for (int coeff = 0; coeff < 2; ++coeff) {
        for (Scalar bad : bad_values) {
          AnyLaw<typename TestFixture::Arm> law(method, this->arm_, LawConfig<Scalar, 3>{});
          StepOutput<Scalar, 3> out;
          ASSERT_EQ(law.step(this->valid_input(), out), StepStatus::kOk)
              << to_string(method);  // warm
          auto in = this->valid_input();
          switch (field) {
            case 0: in.q_rad[coeff + 1] = bad; break;
            case 1: in.dq_radps[coeff] = bad; break;
            case 2: in.target.position_m[coeff] = bad; break;
            case 3: in.target.velocity_mps[coeff] = bad; break;
            default: in.target.acceleration_mps2[coeff] = bad; break;
          }
          out.torque_Nm.setConstant(Scalar(123));
          EXPECT_EQ(law.step(in, out), StepStatus::kInvalidInput)
              << to_string(method) << " field " << field;
          EXPECT_EQ(out.status, StepStatus::kInvalidInput);
          EXPECT_TRUE(is_fault(out.status));
          EXPECT_EQ(out.torque_Nm, (Vec<Scalar, 3>::Zero()))
              << to_string(method) << " field " << field;
          EXPECT_EQ(out.saturated_mask, 0u);
        }
      }
    }
  }
}

// An invalid sample in the middle of a motion leaves theta_d and dtheta_d where they were: the
// next valid sample gives the same torque as if the invalid one had never come. And an invalid first
// sample does not start the motion: theta_d^0 comes from the first valid measurement.
TYPED_TEST(StepSafety, InvalidInputDoesNotAdvanceTheProposedReference) {
  using Scalar = TypeParam;
  auto a = this->valid_input();
  auto b = a;
  b.q_rad += Vec<Scalar, 3>(Scalar(1e-3), Scalar(-2e-3), Scalar(5e-4));
  b.target.velocity_mps += Vec<Scalar, 2>(Scalar(0.01), Scalar(0));
  auto bad = a;
  bad.dq_radps[1] = std::numeric_limits<Scalar>::quiet_NaN();
  LawConfig<Scalar, 3> cfg;
  ProposedLaw<typename TestFixture::Arm> clean(this->arm_, cfg), faulted(this->arm_, cfg),
      late(this->arm_, cfg);
  StepOutput<Scalar, 3> oc, of, ol;
  clean.step(a, oc);
  faulted.step(a, of);
  const Vec<Scalar, 3> qd = faulted.desired_position_rad(), dqd = faulted.desired_velocity_radps();
  EXPECT_EQ(faulted.step(bad, of), StepStatus::kInvalidInput);
  EXPECT_EQ(faulted.desired_position_rad(), qd);
  EXPECT_EQ(faulted.desired_velocity_radps(), dqd);
  clean.step(b, oc);
  faulted.step(b, of);
  EXPECT_EQ(oc.torque_Nm, of.torque_Nm);

  EXPECT_EQ(late.step(bad, ol), StepStatus::kInvalidInput);
  late.step(a, ol);
  ProposedLaw<typename TestFixture::Arm> fresh(this->arm_, cfg);
  StepOutput<Scalar, 3> ofr;
  fresh.step(a, ofr);
  EXPECT_EQ(ol.torque_Nm, ofr.torque_Nm);
}

TYPED_TEST(StepSafety, TorqueLimitsClampEachJointAndReportSaturation) {
  using Scalar = TypeParam;
  for (Method method : kAllMethods) {
    LawConfig<Scalar, 3> off;
    AnyLaw<typename TestFixture::Arm> raw_law(method, this->arm_, off);
    StepOutput<Scalar, 3> raw;
    raw_law.step(this->valid_input(), raw);
    ASSERT_EQ(raw.status, StepStatus::kOk);
    ASSERT_EQ(raw.saturated_mask, 0u);
    ASSERT_GT(raw.torque_Nm.cwiseAbs().minCoeff(), Scalar(1e-3)) << to_string(method);

    LawConfig<Scalar, 3> on;
    on.limit_torque = true;
    on.torque_limit_Nm = Vec<Scalar, 3>(Scalar(0.5) * std::abs(raw.torque_Nm[0]),
                                        Scalar(2) * std::abs(raw.torque_Nm[1]),
                                        Scalar(0.25) * std::abs(raw.torque_Nm[2]));
    AnyLaw<typename TestFixture::Arm> law(method, this->arm_, on);
    StepOutput<Scalar, 3> out;
    EXPECT_EQ(law.step(this->valid_input(), out), StepStatus::kTorqueSaturated)
        << to_string(method);
    EXPECT_EQ(out.saturated_mask, 0b101u);
    EXPECT_EQ(out.torque_Nm[0], std::copysign(on.torque_limit_Nm[0], raw.torque_Nm[0]));
    EXPECT_EQ(out.torque_Nm[1], raw.torque_Nm[1]);
    EXPECT_EQ(out.torque_Nm[2], std::copysign(on.torque_limit_Nm[2], raw.torque_Nm[2]));
    EXPECT_FALSE(is_fault(out.status));
  }
}

TYPED_TEST(StepSafety, SingularConfigurationGivesNearSingularAndFiniteTorque) {
  using Scalar = TypeParam;
  for (const Scalar bend : {Scalar(0), Scalar(1e-6), Scalar(1e-4)}) {
    for (Method method : kAllMethods) {
      auto in = this->valid_input();
      in.q_rad = Vec<Scalar, 3>(Scalar(0.3), bend, bend);  // outstretched
      in.dq_radps = Vec<Scalar, 3>(Scalar(0.1), Scalar(0.1), Scalar(-0.1));
      in.target.position_m = this->arm_.forward_kinematics(in.q_rad);
      AnyLaw<typename TestFixture::Arm> law(method, this->arm_, LawConfig<Scalar, 3>{});
      StepOutput<Scalar, 3> out;
      for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(law.step(in, out), StepStatus::kNearSingular)
            << to_string(method) << " bend " << bend;
        EXPECT_TRUE(out.torque_Nm.allFinite()) << to_string(method);
        EXPECT_LT(out.sigma_min, (LawConfig<Scalar, 3>{}.damping.singular_value_threshold));
        // Bounded: damping holds the joint accelerations to ~|ddx*| / sigma_0, far below 1e12.
        EXPECT_LT(out.torque_Nm.cwiseAbs().maxCoeff(), Scalar(1e9)) << to_string(method);
      }
    }
  }
}

}  // namespace
}  // namespace minorctl::test
