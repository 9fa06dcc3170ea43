// SerialArm kinematics and dynamics (compute_frames, compute_kinematics, compute_jacobian_partials,
// compute_dynamics, inverse_dynamics) on the shipped Panda and iiwa 14 and on random chains with
// general axes, against references that do not use the class:
//   - the test's own frames, composed with Eigen's Isometry3d and AngleAxis, and its own kinetic and
//     potential energies (spatial_test_support.hpp): FK, J as the derivative of the tool pose,
//     M as the Hessian of T, N from Lagrange's equations, energy conservation under RK4;
//   - PlanarArm, for a planar 4R written as a spatial chain;
//   - central differences of J, for dJ/dq_k and Jdot dq;
//   - the Cauchy-Binet formula, for the minors on a spatial J;
//   - the double-precision arm, for the float one.
// (The KDL cross-check is serial_arm_kdl_test.cpp.)
//
// Tolerances (relative to the largest entry of the reference unless said otherwise):
//   FK, the planar arm, MDH vs URDF: 1e-13..1e-14 (a few rounding steps per joint on ~1 m).
//   Central differences with h = 1e-6 (J, dJ, Jdot dq): truncation h^2 |x'''| ~ 1e-12, rounding
//   eps |x| / h ~ 2e-10; asserted 1e-8.
//   M as the Hessian of T: exact up to rounding, 1e-12. N by Lagrange with h = 1e-5 on M ~ 1 kg m^2:
//   rounding 1e-16 / 1e-5 ~ 1e-11 relative, truncation h^2 ~ 1e-10; asserted 1e-7.
#include "minorctl/core/spatial/serial_arm.hpp"
#include "minorctl/arms/compiled_arms.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <random>

#include "core_test_support.hpp"
#include "minorctl/core/minors.hpp"
#include "minorctl/core/planar_arm.hpp"
#include "minorctl/core/rk4.hpp"
#include "minorctl/models/iiwa14.hpp"
#include "minorctl/models/panda.hpp"
#include "spatial_test_support.hpp"

namespace minorctl::test {
namespace {

constexpr int kTrials = 32;

// The orientation change from Ra to Rb as a rotation vector, by Eigen's AngleAxis (not rotation.hpp).
Eigen::Vector3d ref_log(const Eigen::Matrix3d& Rb_Ra_T) {
  const Eigen::AngleAxisd aa(Rb_Ra_T);
  return aa.angle() * aa.axis();
}

// The chains the kinematic tests run on: the two shipped arms and two random ones.
std::vector<std::pair<std::string, SerialChain<7, double>>> test_chains() {
  std::mt19937 rng(4242u);
  std::vector<std::pair<std::string, SerialChain<7, double>>> out;
  out.emplace_back("panda", models::panda_chain<double>());
  out.emplace_back("iiwa14", models::iiwa14_chain<double>());
  out.emplace_back("random0", random_chain<7>(rng));
  out.emplace_back("random1", random_chain<7>(rng));
  return out;
}

// ---- Kinematics ----

TEST(SerialArmKinematics, ForwardKinematicsMatchesAnIndependentComposition) {
  double worst = 0;
  for (const auto& [name, chain] : test_chains()) {
    const SerialArm<7, 6> arm(chain);
    std::mt19937 rng(1u);
    for (int t = 0; t < kTrials; ++t) {
      const Vec<double, 7> q = random_pose<7>(chain, rng);
      const RefFrames<7> ref = ref_frames<7>(chain, q);
      SerialArm<7, 6>::Data d;
      arm.compute_frames(d, q);
      for (int i = 0; i < 7; ++i) {
        EXPECT_TRUE(near_matrix(d.R[i], ref.R[i], 1e-14)) << name << " R" << i;
        EXPECT_TRUE(near_matrix(d.p[i], ref.p[i], 1e-14)) << name << " p" << i;
        EXPECT_TRUE(near_matrix(d.z[i], ref.z[i], 1e-14)) << name << " z" << i;
        EXPECT_TRUE(near_matrix(d.com[i], ref.com[i], 1e-14)) << name << " com" << i;
      }
      EXPECT_TRUE(near_matrix(d.p_tool, ref.p_tool, 1e-14)) << name;
      EXPECT_TRUE(near_matrix(d.R_tool, ref.R_tool, 1e-14)) << name;
      // x = (p, r) with R_tool = exp([r]x), |r| <= pi.
      EXPECT_TRUE(near_matrix(d.x.head<3>(), ref.p_tool, 1e-14)) << name;
      const Eigen::Vector3d r = d.x.tail<3>();
      EXPECT_LE(r.norm(), M_PI + 1e-12);
      const Eigen::Matrix3d R_of_r =
          r.norm() > 0 ? Eigen::Matrix3d(Eigen::AngleAxisd(r.norm(), r.normalized()))
                       : Eigen::Matrix3d::Identity();
      EXPECT_TRUE(near_matrix(R_of_r, ref.R_tool, 1e-13)) << name;
      worst = std::max(worst, max_abs(Eigen::Vector3d(d.p_tool - ref.p_tool)));
      // The position task's x is the same point.
      EXPECT_TRUE(near_matrix(SerialArm<7, 3>(chain).forward_kinematics(q), ref.p_tool, 1e-14))
          << name;
    }
  }
  RecordProperty("max_abs_error_tool_position_m", sci(worst));
}

// Linear rows: d p_t / d theta_k; angular rows: the angular velocity of the tool for a unit
// dtheta_k, log(R(q + h e_k) R(q - h e_k)^T) / 2h. Both from the reference frames.
TEST(SerialArmKinematics, JacobianIsTheDerivativeOfTheToolPose) {
  const double h = 1e-6;
  double worst = 0;
  for (const auto& [name, chain] : test_chains()) {
    const SerialArm<7, 6> arm(chain);
    std::mt19937 rng(2u);
    for (int t = 0; t < kTrials; ++t) {
      const Vec<double, 7> q = random_pose<7>(chain, rng);
      Eigen::MatrixXd ref(6, 7);
      for (int k = 0; k < 7; ++k) {
        const Vec<double, 7> e = h * Vec<double, 7>::Unit(k);
        const RefFrames<7> fp = ref_frames<7>(chain, q + e), fm = ref_frames<7>(chain, q - e);
        ref.col(k).head<3>() = (fp.p_tool - fm.p_tool) / (2 * h);
        ref.col(k).tail<3>() = ref_log(fp.R_tool * fm.R_tool.transpose()) / (2 * h);
      }
      const Mat<double, 6, 7> J = arm.jacobian(q);
      EXPECT_TRUE(near_matrix(J, ref, 1e-8, max_abs(ref))) << name;
      worst = std::max(worst, relative_error(J, ref));
      EXPECT_TRUE(near_matrix(SerialArm<7, 3>(chain).jacobian(q), J.topRows<3>(), 0.0)) << name;
    }
  }
  RecordProperty("max_relative_error", sci(worst));
}

template <int M>
double check_partials_and_jdot(const SerialChain<7, double>& chain, const std::string& name,
                               unsigned seed) {
  const SerialArm<7, M> arm(chain);
  const double h = 1e-6;
  std::mt19937 rng(seed);
  double worst = 0;
  for (int t = 0; t < kTrials; ++t) {
    const Vec<double, 7> q = random_pose<7>(chain, rng);
    const Vec<double, 7> dq = random_vector<7>(rng, -2.0, 2.0);
    const auto dJ = arm.jacobian_partials(q);
    Eigen::MatrixXd jdot_ref = Eigen::MatrixXd::Zero(M, 7);
    for (int k = 0; k < 7; ++k) {
      const Vec<double, 7> e = h * Vec<double, 7>::Unit(k);
      const Eigen::MatrixXd ref = (arm.jacobian(q + e) - arm.jacobian(q - e)) / (2 * h);
      const double scale = std::max(1.0, max_abs(ref));
      EXPECT_TRUE(near_matrix(dJ[k], ref, 1e-8, scale)) << name << " M=" << M << " dJ/dq" << k;
      worst = std::max(worst, max_abs(Eigen::MatrixXd(dJ[k] - ref)) / scale);
    }
    // Jdot dq = d/dt J(q + t dq) dq at t = 0.
    const Eigen::VectorXd jdot_dq =
        (arm.jacobian(Vec<double, 7>(q + h * dq)) - arm.jacobian(Vec<double, 7>(q - h * dq))) *
        Eigen::VectorXd(dq) / (2 * h);
    const Vec<double, M> got = arm.jacobian_dot_qdot(q, dq);
    EXPECT_TRUE(near_matrix(got, jdot_dq, 1e-8, max_abs(jdot_dq)))
        << name << " M=" << M << " Jdot dq";
    worst = std::max(worst, relative_error(got, jdot_dq));
    // ... and it is sum_k dJ/dq_k dq_k.
    Mat<double, M, 7> Jdot = Mat<double, M, 7>::Zero();
    for (int k = 0; k < 7; ++k) Jdot += dJ[k] * dq[k];
    EXPECT_TRUE(near_matrix(got, Jdot * dq, 1e-12, max_abs(got))) << name << " M=" << M;
  }
  return worst;
}

TEST(SerialArmKinematics, JacobianPartialsAndJdotQdotMatchCentralDifferences) {
  double worst = 0;
  unsigned seed = 10;
  for (const auto& [name, chain] : test_chains()) {
    worst = std::max(worst, check_partials_and_jdot<3>(chain, name, ++seed));
    worst = std::max(worst, check_partials_and_jdot<6>(chain, name, ++seed));
  }
  RecordProperty("max_relative_error", sci(worst));
}

// ---- The planar 4R as a spatial chain ----

// Joints about z, origins along x by the previous link's length, the tool at the last link's tip,
// the link's planar centre of mass and its inertia about z (Ixx, Iyy of a thin rod: Ixx ~ 0,
// Iyy = Izz; they do not enter planar motion), gravity in the plane.
template <int N>
SerialChain<N, double> spatial_from_planar(const PlanarArm<N, double>& a) {
  SerialChain<N, double> c;
  for (int i = 0; i < N; ++i) {
    auto& j = c.joints[i];
    j.origin =
        Transform3<double>::from_xyz_rpy(i == 0 ? 0.0 : a.links[i - 1].length_m, 0, 0, 0, 0, 0);
    j.link.mass_kg = a.links[i].mass_kg;
    j.link.com_m = {a.links[i].com_m[0], a.links[i].com_m[1], 0.0};
    const double I = a.links[i].inertia_kgm2;
    j.link.inertia_kgm2 = {1e-4, I, I, 0, 0, 0};
  }
  c.tool = Transform3<double>::from_xyz_rpy(a.links[N - 1].length_m, 0, 0, 0, 0, 0);
  c.gravity_mps2 = {a.gravity_mps2[0], a.gravity_mps2[1], 0.0};
  return c;
}

TEST(SerialArmPlanar, Planar4RWrittenAsASerialArmEqualsPlanarArm) {
  std::mt19937 rng(5u);
  double worst = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const PlanarArm<4, double> planar =
        trial == 0 ? PlanarArm<4, double>::uniform_rods(0.8, 4.0, 9.81) : random_arm<4>(rng);
    const SerialArm<4, 3> spatial(spatial_from_planar<4>(planar));
    const Vec<double, 4> q = random_vector<4>(rng, -3.2, 3.2);
    const Vec<double, 4> dq = random_vector<4>(rng, -2.0, 2.0);
    const Vec<double, 4> ddq = random_vector<4>(rng, -5.0, 5.0);

    const Vec<double, 3> x = spatial.forward_kinematics(q);
    EXPECT_TRUE(near_matrix(x.head<2>(), planar.forward_kinematics(q), 1e-13));
    EXPECT_EQ(x.z(), 0.0);
    const Mat<double, 3, 4> J = spatial.jacobian(q);
    EXPECT_TRUE(near_matrix(J.topRows<2>(), planar.jacobian(q), 1e-13));
    EXPECT_TRUE(J.row(2).isZero(0.0));
    const Vec<double, 3> jdot = spatial.jacobian_dot_qdot(q, dq);
    EXPECT_TRUE(near_matrix(jdot.head<2>(), planar.jacobian_dot_qdot(q, dq), 1e-12, max_abs(jdot)));
    const auto dJs = spatial.jacobian_partials(q);
    const auto dJp = planar.jacobian_partials(q);
    for (int k = 0; k < 4; ++k)
      EXPECT_TRUE(near_matrix(dJs[k].topRows<2>(), dJp[k], 1e-13)) << "dJ/dq" << k;

    const Mat<double, 4, 4> Ms = spatial.mass_matrix(q), Mp = planar.mass_matrix(q);
    EXPECT_TRUE(near_matrix(Ms, Mp, 1e-13, max_abs(Mp)));
    const Vec<double, 4> Gs = spatial.gravity_torque(q), Gp = planar.gravity_torque(q);
    EXPECT_TRUE(near_matrix(Gs, Gp, 1e-13, max_abs(Gp)));
    const Vec<double, 4> Ns = spatial.bias_torque(q, dq), Np = planar.bias_torque(q, dq);
    EXPECT_TRUE(near_matrix(Ns, Np, 1e-13, max_abs(Np)));
    const Vec<double, 4> Ts = spatial.inverse_dynamics(q, dq, ddq),
                         Tp = planar.inverse_dynamics(q, dq, ddq);
    EXPECT_TRUE(near_matrix(Ts, Tp, 1e-13, max_abs(Tp)));
    worst = std::max({worst, relative_error(Ms, Mp), relative_error(Gs, Gp), relative_error(Ns, Np),
                      relative_error(Ts, Tp), relative_error(J.topRows<2>(), planar.jacobian(q))});
  }
  RecordProperty("max_relative_error", sci(worst));
}

// ---- Dynamics ----

TEST(SerialArmDynamics, MassMatrixIsSymmetricPositiveDefinite) {
  for (const auto& [name, chain] : test_chains()) {
    const SerialArm<7, 6> arm(chain);
    std::mt19937 rng(6u);
    for (int t = 0; t < kTrials; ++t) {
      const Mat<double, 7, 7> M = arm.mass_matrix(random_pose<7>(chain, rng));
      EXPECT_TRUE(near_matrix(M, M.transpose(), 0.0)) << name << ": not symmetric";
      const Eigen::SelfAdjointEigenSolver<Mat<double, 7, 7>> es(M);
      EXPECT_GT(es.eigenvalues()[0], 0.0) << name;
      const Eigen::LLT<Mat<double, 7, 7>> llt(M);
      EXPECT_EQ(llt.info(), Eigen::Success) << name;
    }
  }
}

TEST(SerialArmDynamics, MassMatrixIsTheHessianOfKineticEnergy) {
  double worst = 0;
  for (const auto& [name, chain] : test_chains()) {
    const SerialArm<7, 6> arm(chain);
    std::mt19937 rng(7u);
    for (int t = 0; t < kTrials; ++t) {
      const Vec<double, 7> q = random_pose<7>(chain, rng);
      const Eigen::MatrixXd ref = ref_mass<7>(chain, q);
      const Mat<double, 7, 7> M = arm.mass_matrix(q);
      EXPECT_TRUE(near_matrix(M, ref, 1e-12, max_abs(ref))) << name;
      worst = std::max(worst, relative_error(M, ref));
    }
  }
  RecordProperty("max_relative_error", sci(worst));
}

TEST(SerialArmDynamics, BiasAndGravityTorquesMatchLagrangeEquations) {
  const double h = 1e-5;
  double worst = 0;
  for (const auto& [name, chain] : test_chains()) {
    const SerialArm<7, 6> arm(chain);
    std::mt19937 rng(8u);
    for (int t = 0; t < kTrials / 2; ++t) {
      const Vec<double, 7> q = random_pose<7>(chain, rng);
      const Vec<double, 7> dq = random_vector<7>(rng, -2.0, 2.0);
      const Eigen::VectorXd ref = ref_bias<7>(chain, q, dq, h);
      const Vec<double, 7> bias = arm.bias_torque(q, dq);
      EXPECT_TRUE(near_matrix(bias, ref, 1e-7, max_abs(ref))) << name;
      worst = std::max(worst, relative_error(bias, ref));
      Eigen::VectorXd dV(7);
      for (int k = 0; k < 7; ++k) {
        const Vec<double, 7> e = h * Vec<double, 7>::Unit(k);
        dV[k] = (ref_potential_energy<7>(chain, q + e) - ref_potential_energy<7>(chain, q - e)) /
                (2 * h);
      }
      const Vec<double, 7> G = arm.gravity_torque(q);
      EXPECT_TRUE(near_matrix(G, dV, 1e-7, max_abs(dV))) << name;
      worst = std::max(worst, relative_error(G, dV));
    }
  }
  RecordProperty("max_relative_error", sci(worst));
}

// CRBA against RNEA: tau(q, 0, e_k) - G(q) is column k of M, and tau(q, dq, ddq) = M ddq + N.
TEST(SerialArmDynamics, CrbaColumnsEqualRneaWithUnitAccelerations) {
  double worst = 0;
  for (const auto& [name, chain] : test_chains()) {
    const SerialArm<7, 6> arm(chain);
    using V = Vec<double, 7>;
    std::mt19937 rng(9u);
    for (int t = 0; t < kTrials; ++t) {
      const V q = random_pose<7>(chain, rng);
      const V dq = random_vector<7>(rng, -2.0, 2.0), ddq = random_vector<7>(rng, -5.0, 5.0);
      const Mat<double, 7, 7> M = arm.mass_matrix(q);
      const V G = arm.gravity_torque(q);
      for (int k = 0; k < 7; ++k) {
        const V col = arm.inverse_dynamics(q, V::Zero(), V::Unit(k)) - G;
        const double scale = std::max(max_abs(M), max_abs(G));
        EXPECT_TRUE(near_matrix(col, M.col(k), 1e-13, scale)) << name << " column " << k;
        worst = std::max(worst, max_abs(V(col - M.col(k))) / scale);
      }
      const V tau = arm.inverse_dynamics(q, dq, ddq);
      const V crba = M * ddq + arm.bias_torque(q, dq);
      EXPECT_TRUE(near_matrix(tau, crba, 1e-13, max_abs(crba))) << name;
    }
  }
  RecordProperty("max_relative_error", sci(worst));
}

// The free Panda (tau = 0, no gravity) keeps its kinetic energy; the test's own T measures it.
// RK4's global error is O(dt^4). (1) Over 2 s from |dq| = 1 rad/s at dt = 1 ms the largest relative
// drift is small: measured 4e-15 .. 1.7e-13, asserted 1e-10 (a wrong Coriolis term drifts at 1e-3).
// (2) Fourth order: at dt = 1 ms the drift sits at the rounding floor (~1e-14, so halving dt from
// there gives ratios anywhere between 0.5 and 16), so the order is measured at dt = 8 -> 4 ms, where
// the truncation error dominates by 1e3: the drift shrinks by 15.6 .. 16.1 (asserted 12 .. 20; order 3
// would give 8, order 5 32). Halving from 1 ms is asserted too when the drift is well above rounding.
TEST(SerialArmDynamics, Rk4ConservesTheEnergyOfTheFreePandaToFourthOrder) {
  using Arm = SerialArm<7, 6>;
  SerialChain<7, double> chain = models::panda_chain<double>();
  chain.gravity_mps2 = {0.0, 0.0, 0.0};
  const Arm arm(chain);
  std::mt19937 rng(11u);
  for (int trial = 0; trial < 3; ++trial) {
    JointState<Arm> s0;
    s0.q_rad = random_pose<7>(chain, rng);
    s0.dq_radps = random_vector<7>(rng, -1.0, 1.0).normalized();
    const double E0 = ref_kinetic_energy<7>(chain, s0.q_rad, s0.dq_radps);
    const auto relative_drift = [&](int steps) {
      const double dt = 2.0 / steps;
      JointState<Arm> s = s0;
      Arm::Data data;
      double drift = 0;
      for (int i = 0; i < steps; ++i) {
        s = rk4_step(arm, data, s, Vec<double, 7>::Zero(), dt);
        drift = std::max(drift, std::abs(ref_kinetic_energy<7>(chain, s.q_rad, s.dq_radps) - E0));
      }
      return drift / E0;
    };
    const double d1 = relative_drift(2000), d_half = relative_drift(4000);
    const double d8 = relative_drift(250), d4 = relative_drift(500);
    std::printf(
        "free Panda, trial %d: E0 = %.4g J, relative drift %.2e (dt 1 ms), %.2e (0.5 ms); %.2e (8 "
        "ms) / "
        "%.2e (4 ms) = %.1f\n",
        trial, E0, d1, d_half, d8, d4, d8 / d4);
    RecordProperty("relative_drift_1ms_" + std::to_string(trial), sci(d1));
    RecordProperty("drift_ratio_8ms_4ms_" + std::to_string(trial), sci(d8 / d4));
    EXPECT_LE(d1, 1e-10) << "trial " << trial;
    EXPECT_GE(d8 / d4, 12.0) << "not fourth order, trial " << trial;
    EXPECT_LE(d8 / d4, 20.0) << "trial " << trial;
    if (d1 > 1e-12) {
      EXPECT_GE(d1 / d_half, 8.0) << "trial " << trial;
    }
  }
}

// ---- float against double ----

// The float arm against the double arm of the same (float-representable) parameters at the same
// (float-representable) states, so only the float arithmetic differs. The bound counts roundings,
// each at most u = eps_f / 2 = 6e-8 relative: a joint frame is reached through one trig pair and
// one 3x3 product per joint (about 4 roundings per joint on each entry), so frame N carries ~4N u;
// J adds one cross product, hence 4N u = 1.7e-6 relative to its largest entry. M and N sum N links
// of products of three such factors (the CRBA's composite sums, the RNEA's two passes): ~10N u =
// 4.2e-6 relative to the largest entry (on these arms the terms are not much larger than the
// largest result). Measured on the Panda and the iiwa over 256 states: J 1.7e-7, M 8.2e-7,
// N 7.1e-7, 5 to 10 times inside.
TEST(SerialArmFloat, FloatMatchesDoubleWithinTheRoundingBound) {
  const double u = std::numeric_limits<float>::epsilon() / 2;
  const double bound_J = 4 * 7 * u, bound_dyn = 10 * 7 * u;
  double worst_J = 0, worst_M = 0, worst_N = 0;
  const std::pair<std::string, SerialChain<7, double>> arms[] = {
      {"panda", models::panda_chain<double>()}, {"iiwa14", models::iiwa14_chain<double>()}};
  for (const auto& [name, chain_d] : arms) {
    const SerialChain<7, float> chain_f = chain_d.cast<float>();
    const SerialArm<7, 6, float> af(chain_f);
    const SerialArm<7, 6, double> ad(chain_f.cast<double>());
    std::mt19937 rng(12u);
    for (int t = 0; t < 256; ++t) {
      const Vec<float, 7> qf = random_pose<7>(chain_d, rng).cast<float>();
      const Vec<float, 7> dqf = random_vector<7>(rng, -2.0, 2.0).cast<float>();
      const Vec<double, 7> q = qf.cast<double>(), dq = dqf.cast<double>();
      const Mat<double, 6, 7> J = ad.jacobian(q);
      const Mat<double, 7, 7> M = ad.mass_matrix(q);
      const Vec<double, 7> N = ad.bias_torque(q, dq);
      EXPECT_TRUE(near_matrix(af.jacobian(qf), J, bound_J, max_abs(J))) << name;
      EXPECT_TRUE(near_matrix(af.mass_matrix(qf), M, bound_dyn, max_abs(M))) << name;
      EXPECT_TRUE(near_matrix(af.bias_torque(qf, dqf), N, bound_dyn, max_abs(N))) << name;
      worst_J = std::max(worst_J, relative_error(af.jacobian(qf), J));
      worst_M = std::max(worst_M, relative_error(af.mass_matrix(qf), M));
      worst_N = std::max(worst_N, relative_error(af.bias_torque(qf, dqf), N));
    }
  }
  std::printf(
      "float vs double, worst relative to the largest entry: J %.2e, M %.2e, N %.2e (u = %.2e)\n",
      worst_J, worst_M, worst_N, u);
  RecordProperty("max_relative_error_jacobian", sci(worst_J));
  RecordProperty("max_relative_error_mass", sci(worst_M));
  RecordProperty("max_relative_error_bias", sci(worst_N));
}

// ---- The minors on a spatial J ----

// Cauchy-Binet: sum over all C(N, M) subsets of det(J_s)^2 = det(J J^T) (every minor, no mask).
// det(J J^T) by Eigen's LU carries ~cond(J)^2 eps of relative error, hence the scaled tolerance.
template <int M>
double check_cauchy_binet(const SerialChain<7, double>& chain, unsigned seed) {
  const SerialArm<7, M> arm(chain);
  std::mt19937 rng(seed);
  double worst = 0;
  for (int t = 0; t < kTrials; ++t) {
    const Mat<double, M, 7> J = arm.jacobian(random_pose<7>(chain, rng));
    const auto d = minors<double, M, 7>(J);
    const double sum = d.squaredNorm();
    const double det = Mat<double, M, M>(J * J.transpose()).determinant();
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd{Eigen::MatrixXd(J)};
    const double cond = svd.singularValues()[0] / svd.singularValues()[M - 1];
    EXPECT_NEAR(sum, det, 64 * 2.2e-16 * cond * cond * det) << "M = " << M;
    EXPECT_GT(det, 0.0);
    worst = std::max(worst, std::abs(sum - det) / det);
  }
  return worst;
}

TEST(SerialArmMinors, SumOfSquaredMinorsIsDetOfJJTransposed) {
  double worst = 0;
  for (const auto& [name, chain] : test_chains()) {
    worst = std::max(worst, check_cauchy_binet<3>(chain, 13u));
    worst = std::max(worst, check_cauchy_binet<6>(chain, 14u));
  }
  RecordProperty("max_relative_error", sci(worst));
}

// ---- The two ways of writing a model ----

// The Panda from franka_description's URDF joint origins (xyz + rpy, panda_arm.xacro) equals the
// Panda from Franka's modified DH table (models/panda.hpp): same frames at every pose.
TEST(SerialArmModels, PandaFromMdhEqualsPandaFromUrdfXyzRpy) {
  constexpr double pi = constexpr_trig::kPi;
  struct Origin {
    double x, y, z, roll, pitch, yaw;
  };
  constexpr Origin urdf[7] = {{0, 0, 0.333, 0, 0, 0},
                              {0, 0, 0, -pi / 2, 0, 0},
                              {0, -0.316, 0, pi / 2, 0, 0},
                              {0.0825, 0, 0, pi / 2, 0, 0},
                              {-0.0825, 0.384, 0, -pi / 2, 0, 0},
                              {0, 0, 0, pi / 2, 0, 0},
                              {0.088, 0, 0, pi / 2, 0, 0}};
  const SerialChain<7, double> mdh = models::panda_chain<double>();
  SerialChain<7, double> xyz_rpy = mdh;
  for (int i = 0; i < 7; ++i) {
    const Origin& o = urdf[i];
    xyz_rpy.joints[i].origin =
        Transform3<double>::from_xyz_rpy(o.x, o.y, o.z, o.roll, o.pitch, o.yaw);
  }
  xyz_rpy.tool =
      Transform3<double>::from_xyz_rpy(0, 0, 0.107, 0, 0, 0);  // panda_joint8 (the flange)
  const SerialArm<7, 6> a(mdh), b(xyz_rpy);
  std::mt19937 rng(15u);
  double worst = 0;
  for (int t = 0; t < 256; ++t) {
    const Vec<double, 7> q = random_pose<7>(mdh, rng);
    SerialArm<7, 6>::Data da, db;
    a.compute_frames(da, q);
    b.compute_frames(db, q);
    for (int i = 0; i < 7; ++i) {
      EXPECT_TRUE(near_matrix(da.R[i], db.R[i], 1e-14)) << "R" << i;
      EXPECT_TRUE(near_matrix(da.p[i], db.p[i], 1e-14)) << "p" << i;
    }
    EXPECT_TRUE(near_matrix(da.R_tool, db.R_tool, 1e-14));
    EXPECT_TRUE(near_matrix(da.p_tool, db.p_tool, 1e-14));
    worst = std::max({worst, max_abs(Eigen::Vector3d(da.p_tool - db.p_tool)),
                      max_abs(Eigen::Matrix3d(da.R_tool - db.R_tool))});
  }
  RecordProperty("max_abs_error", sci(worst));
}

}  // namespace
}  // namespace minorctl::test
