// PlanarArm dynamics (CRBA mass_matrix, RNEA inverse_dynamics / bias_torque / gravity_torque) and the
// RK4 plant, against references that do not use the class: the test's own centre-of-mass kinematics
// (core_test_support.hpp), the kinetic energy T = sum 1/2 m_i |v_ci|^2 + 1/2 I_i dphi_i^2 and the
// potential V = -sum m_i g . c_i, differentiated numerically (Lagrange's equations).
//
// Tolerances, relative to the largest coefficient of the reference: double 1e-7 (Lagrangian central
// differences with h = 1e-5 of energies ~1e2 J: rounding 1e-16 * 1e2 / 1e-5 ~ 1e-9 relative,
// truncation h^2 ~ 1e-10; measured below 4e-10, M itself to 4e-16); float 1e-5 (M and N are sums of
// ~N^2 products of float trig values of absolute angles up to ~20 rad; measured below 7e-7).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "core_test_support.hpp"
#include "minorctl/arms/compiled_arms.hpp"
#include "minorctl/core/planar_arm.hpp"
#include "minorctl/core/rk4.hpp"

namespace minorctl::test {
namespace {

template <int N>
Eigen::MatrixXd ref_mass(const PlanarArm<N, double>& arm, const Vec<double, N>& q) {
  return kinetic_energy_hessian<N>(arm, q);
}

// N(theta, dtheta) = Mdot dtheta - dT/dtheta + dV/dtheta from Lagrange's equations
// d/dt dT/d(dtheta) - dT/dtheta + dV/dtheta = tau with dT/d(dtheta) = M dtheta, evaluated with the
// test's own T and V and central differences.
template <int N>
Eigen::VectorXd ref_bias(const PlanarArm<N, double>& arm, const Vec<double, N>& q,
                         const Vec<double, N>& dq) {
  const double h = 1e-5;
  const Eigen::VectorXd dqx = dq;
  const Eigen::VectorXd Mdot_dq = (ref_mass<N>(arm, Vec<double, N>(q + h * dq)) -
                                   ref_mass<N>(arm, Vec<double, N>(q - h * dq))) *
                                  dqx / (2 * h);
  Eigen::VectorXd out(N);
  for (int k = 0; k < N; ++k) {
    const Vec<double, N> e = h * Vec<double, N>::Unit(k);
    const double dT =
        (kinetic_energy<N>(arm, q + e, dq) - kinetic_energy<N>(arm, q - e, dq)) / (2 * h);
    const double dV = (potential_energy<N>(arm, q + e) - potential_energy<N>(arm, q - e)) / (2 * h);
    out[k] = Mdot_dq[k] - dT + dV;
  }
  return out;
}

template <int N>
Eigen::VectorXd ref_gravity(const PlanarArm<N, double>& arm, const Vec<double, N>& q) {
  const double h = 1e-5;
  Eigen::VectorXd out(N);
  for (int k = 0; k < N; ++k) {
    const Vec<double, N> e = h * Vec<double, N>::Unit(k);
    out[k] = (potential_energy<N>(arm, q + e) - potential_energy<N>(arm, q - e)) / (2 * h);
  }
  return out;
}

template <typename Case>
class PlanarArmDynamics : public ::testing::Test {
 protected:
  static constexpr int kN = Case::N;
  using ScalarT = typename Case::Scalar;
  static double tolerance() { return std::is_same_v<ScalarT, float> ? 1e-5 : 1e-7; }
  std::mt19937 rng_{777u + static_cast<unsigned>(kN)};

  struct State {
    PlanarArm<kN, double> arm_d;
    PlanarArm<kN, ScalarT> arm;
    Vec<double, kN> q, dq, ddq;
  };
  State random_state() {
    State s;
    s.arm_d = representable<ScalarT>(random_arm<kN>(rng_));
    s.arm = cast_arm<ScalarT>(s.arm_d);
    s.q = representable<ScalarT>(random_vector<kN>(rng_, -3.2, 3.2));
    s.dq = representable<ScalarT>(random_vector<kN>(rng_, -2.0, 2.0));
    s.ddq = representable<ScalarT>(random_vector<kN>(rng_, -5.0, 5.0));
    return s;
  }
  static Vec<ScalarT, kN> as_scalar(const Vec<double, kN>& v) { return v.template cast<ScalarT>(); }
};

using Cases = ::testing::Types<ArmCase<3, double>, ArmCase<4, double>, ArmCase<7, double>,
                               ArmCase<3, float>, ArmCase<4, float>, ArmCase<7, float>>;
TYPED_TEST_SUITE(PlanarArmDynamics, Cases);

TYPED_TEST(PlanarArmDynamics, MassMatrixIsSymmetricPositiveDefinite) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int N = TypeParam::N;
  for (int trial = 0; trial < 20; ++trial) {
    const auto s = this->random_state();
    const Mat<Scalar, N, N> M = s.arm.mass_matrix(this->as_scalar(s.q));
    EXPECT_TRUE(near_matrix(M, M.transpose(), 0.0)) << "not symmetric";
    const Eigen::MatrixXd Md = M.template cast<double>();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Md);
    EXPECT_GT(es.eigenvalues()[0], 0.0);
    Eigen::LLT<Mat<Scalar, N, N>> llt(M);
    EXPECT_EQ(llt.info(), Eigen::Success);
  }
}

TYPED_TEST(PlanarArmDynamics, MassMatrixIsTheHessianOfKineticEnergy) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int N = TypeParam::N;
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const auto s = this->random_state();
    const Eigen::MatrixXd ref = ref_mass<N>(s.arm_d, s.q);
    const Mat<Scalar, N, N> M = s.arm.mass_matrix(this->as_scalar(s.q));
    EXPECT_TRUE(near_matrix(M, ref, this->tolerance(), max_abs(ref)));
    worst = std::max(worst, max_abs(M.template cast<double>() - ref) / max_abs(ref));
  }
  this->RecordProperty("max_relative_error", sci(worst));
}

TYPED_TEST(PlanarArmDynamics, BiasTorqueMatchesLagrangeEquations) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int N = TypeParam::N;
  double worst = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const auto s = this->random_state();
    const Eigen::VectorXd ref = ref_bias<N>(s.arm_d, s.q, s.dq);
    const Vec<Scalar, N> bias = s.arm.bias_torque(this->as_scalar(s.q), this->as_scalar(s.dq));
    EXPECT_TRUE(near_matrix(bias, ref, this->tolerance(), max_abs(ref)));
    worst = std::max(worst, max_abs(bias.template cast<double>() - ref) / max_abs(ref));
  }
  this->RecordProperty("max_relative_error", sci(worst));
}

TYPED_TEST(PlanarArmDynamics, BiasTorqueWithoutGravityMatchesLagrangeEquations) {
  constexpr int N = TypeParam::N;
  for (int trial = 0; trial < 10; ++trial) {
    auto s = this->random_state();
    s.arm_d.gravity_mps2 = {0.0, 0.0};
    s.arm.gravity_mps2 = {typename TypeParam::Scalar(0), typename TypeParam::Scalar(0)};
    const Eigen::VectorXd ref = ref_bias<N>(s.arm_d, s.q, s.dq);
    EXPECT_TRUE(near_matrix(s.arm.bias_torque(this->as_scalar(s.q), this->as_scalar(s.dq)), ref,
                            this->tolerance(), max_abs(ref)));
  }
}

TYPED_TEST(PlanarArmDynamics, InverseDynamicsEqualsMassMatrixTimesAccelerationPlusBias) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int N = TypeParam::N;
  using V = Vec<Scalar, N>;
  for (int trial = 0; trial < 20; ++trial) {
    const auto s = this->random_state();
    const V q = this->as_scalar(s.q), dq = this->as_scalar(s.dq), ddq = this->as_scalar(s.ddq);
    const Mat<Scalar, N, N> M = s.arm.mass_matrix(q);
    const V tau = s.arm.inverse_dynamics(q, dq, ddq);
    const V crba = M * ddq + s.arm.bias_torque(q, dq);
    // Two float algorithms agree to a few float eps of the largest term they sum (M ddq, N).
    const double terms = std::max(max_abs(V(M * ddq)), max_abs(s.arm.bias_torque(q, dq)));
    EXPECT_TRUE(near_matrix(tau, crba, this->tolerance(), terms));
    // RNEA columns: tau(q, 0, e_k) - g(q) is column k of the CRBA mass matrix (the difference
    // cancels the gravity torque, so the rounding scales with |g(q)| as well as with |M|).
    const V g = s.arm.gravity_torque(q);
    for (int k = 0; k < N; ++k) {
      const V col = s.arm.inverse_dynamics(q, V::Zero(), V::Unit(k)) - g;
      EXPECT_TRUE(near_matrix(col, M.col(k), this->tolerance(), std::max(max_abs(M), max_abs(g))))
          << "column " << k;
    }
  }
}

// C_kj = sum_i Gamma_ijk dtheta_i with the Christoffel symbols
// Gamma_ijk = 1/2 (dM_kj/dtheta_i + dM_ki/dtheta_j - dM_ij/dtheta_k) of central differences of the
// double CRBA. Then Mdot - 2C must be skew-symmetric and C dtheta + g must be the RNEA bias torque.
TYPED_TEST(PlanarArmDynamics, MassMatrixDerivativeMinusTwiceChristoffelCoriolisIsSkewSymmetric) {
  constexpr int N = TypeParam::N;
  const double h = 1e-5;
  for (int trial = 0; trial < 10; ++trial) {
    const auto s = this->random_state();
    std::array<Eigen::MatrixXd, N> dM;
    for (int i = 0; i < N; ++i) {
      const Vec<double, N> e = h * Vec<double, N>::Unit(i);
      dM[i] = (s.arm_d.mass_matrix(s.q + e) - s.arm_d.mass_matrix(s.q - e)) / (2 * h);
    }
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(N, N);
    Eigen::MatrixXd Mdot = Eigen::MatrixXd::Zero(N, N);
    for (int i = 0; i < N; ++i) {
      Mdot += dM[i] * s.dq[i];
      for (int j = 0; j < N; ++j)
        for (int k = 0; k < N; ++k)
          C(k, j) += 0.5 * (dM[i](k, j) + dM[j](k, i) - dM[k](i, j)) * s.dq[i];
    }
    const Eigen::MatrixXd S = Mdot - 2 * C;
    EXPECT_TRUE(near_matrix(S, -S.transpose(), 1e-7, max_abs(Mdot)));
    // The skew-symmetry is no property of an arbitrary C: Mdot - 2 Mdot would not pass.
    ASSERT_GT(max_abs(Mdot), 1e-3);

    const Eigen::VectorXd ref = C * Eigen::VectorXd(s.dq) + s.arm_d.gravity_torque(s.q);
    EXPECT_TRUE(near_matrix(s.arm.bias_torque(this->as_scalar(s.q), this->as_scalar(s.dq)), ref,
                            this->tolerance(), max_abs(ref)));
  }
}

TYPED_TEST(PlanarArmDynamics, GravityTorqueHoldsTheArm) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int N = TypeParam::N;
  using V = Vec<Scalar, N>;
  for (int trial = 0; trial < 20; ++trial) {
    const auto s = this->random_state();
    const V q = this->as_scalar(s.q);
    const V g = s.arm.gravity_torque(q);
    const Eigen::VectorXd ref = ref_gravity<N>(s.arm_d, s.q);  // dV/dtheta
    EXPECT_TRUE(near_matrix(g, ref, this->tolerance(), max_abs(ref)));
    const V ddq = forward_dynamics(s.arm, q, V::Zero(), g);
    // Zero up to the rounding of M^-1 (g - g): relative to the acceleration gravity alone gives.
    const V fall = forward_dynamics(s.arm, q, V::Zero(), V::Zero());
    EXPECT_TRUE(near_matrix(ddq, V::Zero(), this->tolerance() * 0.1, max_abs(fall)));
    ASSERT_GT(max_abs(fall), 0.1);  // gravity does pull the arm
  }
}

// Forward dynamics is the inverse of inverse dynamics.
TYPED_TEST(PlanarArmDynamics, ForwardDynamicsInvertsInverseDynamics) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int N = TypeParam::N;
  using V = Vec<Scalar, N>;
  for (int trial = 0; trial < 20; ++trial) {
    const auto s = this->random_state();
    const V q = this->as_scalar(s.q), dq = this->as_scalar(s.dq), ddq = this->as_scalar(s.ddq);
    const V tau = s.arm.inverse_dynamics(q, dq, ddq);
    // M may be moderately ill-conditioned for random links; scale by its condition number.
    const Eigen::MatrixXd Md = s.arm_d.mass_matrix(s.q);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Md);
    const double cond = es.eigenvalues()[N - 1] / es.eigenvalues()[0];
    EXPECT_TRUE(near_matrix(forward_dynamics(s.arm, q, dq, tau), ddq,
                            this->tolerance() * 0.01 * cond, 5.0));
  }
}

// ---- RK4: energy conservation of the free arm (zero torque, no damping) ----

template <typename Case>
class Rk4Energy : public PlanarArmDynamics<Case> {};
TYPED_TEST_SUITE(Rk4Energy, Cases);

// RK4's global error is O(dt^4). The energy of the free arm (the test's own T + V, not the class's) is
// checked two ways: (1) its drift over 3 s at dt = 1 ms is small: 1e-5 of the largest kinetic energy
// in double (measured: 1e-11 to 2e-6; random 7-link chains falling under gravity whip up to ~70
// rad/s, which is what takes the drift to 1e-6), 2e-4 in float (rounding of q, dq over 3000 steps,
// measured below 2e-5); (2) in double, halving dt divides the drift by about 16 (>= 8 asserted) when
// it is above the rounding floor. A wrong sign in the Coriolis terms breaks (1) by orders of
// magnitude, an Euler-like or mis-weighted step breaks (2) (first or second order: ratio 2 or 4).
TYPED_TEST(Rk4Energy, ConservesTotalEnergyWithZeroTorqueToFourthOrder) {
  using Scalar = typename TypeParam::Scalar;
  constexpr int N = TypeParam::N;
  using Arm = PlanarArm<N, Scalar>;
  constexpr bool kFloat = std::is_same_v<Scalar, float>;
  const double tol = kFloat ? 2e-4 : 1e-5;
  for (const double gravity : {0.0, 9.81}) {
    for (int trial = 0; trial < 3; ++trial) {
      const auto arm_d = representable<Scalar>(random_arm<N>(this->rng_, gravity));
      const Arm arm = cast_arm<Scalar>(arm_d);
      JointState<Arm> s0;
      s0.q_rad = random_vector<N>(this->rng_, -3.2, 3.2).template cast<Scalar>();
      s0.dq_radps = random_vector<N>(this->rng_, -1.5, 1.5).template cast<Scalar>();
      const auto energy = [&](const JointState<Arm>& x) {
        const Vec<double, N> q = x.q_rad.template cast<double>(),
                             dq = x.dq_radps.template cast<double>();
        return kinetic_energy<N>(arm_d, q, dq) + potential_energy<N>(arm_d, q);
      };
      const auto relative_drift = [&](int steps) {
        const double dt = 3.0 / steps;
        JointState<Arm> s = s0;
        const double E0 = energy(s);
        double scale = 1.0, drift = 0.0;
        for (int i = 0; i < steps; ++i) {
          s = rk4_step(arm, s, Vec<Scalar, N>::Zero(), static_cast<Scalar>(dt));
          const Vec<double, N> q = s.q_rad.template cast<double>(),
                               dq = s.dq_radps.template cast<double>();
          scale = std::max(scale, kinetic_energy<N>(arm_d, q, dq));
          drift = std::max(drift, std::abs(energy(s) - E0));
        }
        return drift / scale;
      };
      const double d1 = relative_drift(3000);
      EXPECT_LE(d1, tol) << "gravity " << gravity << " trial " << trial;
      this->RecordProperty(
          "relative_drift_g" + std::to_string(int(gravity)) + "_" + std::to_string(trial), sci(d1));
      if (!kFloat && d1 > 1e-10) {
        const double d2 = relative_drift(6000);
        EXPECT_GE(d1 / d2, 8.0) << "not fourth order: gravity " << gravity << " trial " << trial
                                << " drift " << d1 << " -> " << d2;
      }
    }
  }
}

}  // namespace
}  // namespace minorctl::test
