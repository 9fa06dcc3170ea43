#pragma once
// Shared helpers of the core tests: random arms and states, a scalar-type cast of an arm, and an
// independent planar kinematics of the centres of mass written from scratch here (it does not call
// PlanarArm), used as the reference for the dynamics tests.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <random>
#include <sstream>
#include <string>

#include "minorctl/core/planar_arm.hpp"

namespace minorctl::test {

// One (N, Scalar) combination of a typed test.
template <int N_, typename Scalar_>
struct ArmCase {
  static constexpr int N = N_;
  using Scalar = Scalar_;
};

// Relative-and-absolute comparison: |a - b| <= tol * max(1, scale) for every coefficient, with the
// worst coefficient reported.
template <typename A, typename B>
::testing::AssertionResult near_matrix(const A& a, const B& b, double tol, double scale = 1.0) {
  const Eigen::MatrixXd da = a.template cast<double>();
  const Eigen::MatrixXd db = b.template cast<double>();
  if (da.rows() != db.rows() || da.cols() != db.cols())
    return ::testing::AssertionFailure() << "size mismatch";
  const double err = (da - db).cwiseAbs().maxCoeff();
  const double bound = tol * std::max(1.0, scale);
  if (err <= bound && std::isfinite(err)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "max |a - b| = " << err << " > " << bound << "\na =\n"
                                       << da << "\nb =\n"
                                       << db;
}

// A measured figure for RecordProperty (shown in the XML report), in scientific notation.
inline std::string sci(double v) {
  std::ostringstream os;
  os.precision(3);
  os << std::scientific << v;
  return os.str();
}

template <typename M>
double max_abs(const M& m) {
  return m.template cast<double>().cwiseAbs().maxCoeff();
}

// Random link parameters, including a lateral centre-of-mass offset and a gravity vector that is
// not along an axis, generated in double.
template <int N>
PlanarArm<N, double> random_arm(std::mt19937& rng, double gravity_scale = 9.81) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PlanarArm<N, double> arm;
  for (auto& l : arm.links) {
    l.length_m = 0.3 + 1.2 * u(rng);
    l.mass_kg = 0.5 + 4.5 * u(rng);
    l.com_m = {(0.1 + 0.8 * u(rng)) * l.length_m, (u(rng) - 0.5) * 0.4 * l.length_m};
    l.inertia_kgm2 = 0.01 + 0.5 * u(rng);
  }
  const double ang = -1.57 + 0.4 * (u(rng) - 0.5);
  arm.gravity_mps2 = {gravity_scale * std::cos(ang), gravity_scale * std::sin(ang)};
  return arm;
}

template <typename To, int N, typename From>
PlanarArm<N, To> cast_arm(const PlanarArm<N, From>& a) {
  PlanarArm<N, To> b;
  for (int i = 0; i < N; ++i) {
    b.links[i].length_m = static_cast<To>(a.links[i].length_m);
    b.links[i].mass_kg = static_cast<To>(a.links[i].mass_kg);
    b.links[i].com_m = {static_cast<To>(a.links[i].com_m[0]), static_cast<To>(a.links[i].com_m[1])};
    b.links[i].inertia_kgm2 = static_cast<To>(a.links[i].inertia_kgm2);
  }
  b.gravity_mps2 = {static_cast<To>(a.gravity_mps2[0]), static_cast<To>(a.gravity_mps2[1])};
  return b;
}

// Rounds an arm's parameters to Scalar and back, so that the double reference and the Scalar
// code under test describe exactly the same arm.
template <typename Scalar, int N>
PlanarArm<N, double> representable(const PlanarArm<N, double>& a) {
  return cast_arm<double>(cast_arm<Scalar>(a));
}

template <int N>
Vec<double, N> random_vector(std::mt19937& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  Vec<double, N> v;
  for (int i = 0; i < N; ++i) v[i] = u(rng);
  return v;
}

template <typename Scalar, int N>
Vec<double, N> representable(const Vec<double, N>& v) {
  return v.template cast<Scalar>().template cast<double>();
}

// ---- Independent planar kinematics (does not use PlanarArm's functions) ----

// Absolute link angles phi_i = theta_1 + ... + theta_i.
template <int N>
std::array<double, N> link_angles(const Vec<double, N>& q) {
  std::array<double, N> phi{};
  double acc = 0;
  for (int i = 0; i < N; ++i) phi[i] = (acc += q[i]);
  return phi;
}

// Position of joint i (i = 0 the base, i = N the end effector).
template <int N>
std::array<Eigen::Vector2d, N + 1> joint_positions(const PlanarArm<N, double>& arm,
                                                   const Vec<double, N>& q) {
  const auto phi = link_angles<N>(q);
  std::array<Eigen::Vector2d, N + 1> p{};
  p[0].setZero();
  for (int i = 0; i < N; ++i)
    p[i + 1] = p[i] + arm.links[i].length_m * Eigen::Vector2d(std::cos(phi[i]), std::sin(phi[i]));
  return p;
}

template <int N>
std::array<Eigen::Vector2d, N> com_positions(const PlanarArm<N, double>& arm,
                                             const Vec<double, N>& q) {
  const auto phi = link_angles<N>(q);
  const auto p = joint_positions<N>(arm, q);
  std::array<Eigen::Vector2d, N> c{};
  for (int i = 0; i < N; ++i) {
    const Eigen::Rotation2Dd R(phi[i]);
    c[i] = p[i] + R * Eigen::Vector2d(arm.links[i].com_m[0], arm.links[i].com_m[1]);
  }
  return c;
}

// Velocity of the centre of mass of link i: the sum over joints k <= i of
// dtheta_k * z x (c_i - p_k), the rigid-body velocity field of each joint's rotation.
template <int N>
std::array<Eigen::Vector2d, N> com_velocities(const PlanarArm<N, double>& arm,
                                              const Vec<double, N>& q, const Vec<double, N>& dq) {
  const auto p = joint_positions<N>(arm, q);
  const auto c = com_positions<N>(arm, q);
  std::array<Eigen::Vector2d, N> v{};
  for (int i = 0; i < N; ++i) {
    v[i].setZero();
    for (int k = 0; k <= i; ++k) {
      const Eigen::Vector2d r = c[i] - p[k];
      v[i] += dq[k] * Eigen::Vector2d(-r.y(), r.x());
    }
  }
  return v;
}

// T = sum_i 1/2 m_i |v_ci|^2 + 1/2 I_i dphi_i^2.
template <int N>
double kinetic_energy(const PlanarArm<N, double>& arm, const Vec<double, N>& q,
                      const Vec<double, N>& dq) {
  const auto v = com_velocities<N>(arm, q, dq);
  double T = 0;
  double dphi = 0;
  for (int i = 0; i < N; ++i) {
    dphi += dq[i];
    T += 0.5 * arm.links[i].mass_kg * v[i].squaredNorm() +
         0.5 * arm.links[i].inertia_kgm2 * dphi * dphi;
  }
  return T;
}

// V = -sum_i m_i g . c_i (g the gravitational acceleration vector).
template <int N>
double potential_energy(const PlanarArm<N, double>& arm, const Vec<double, N>& q) {
  const auto c = com_positions<N>(arm, q);
  const Eigen::Vector2d g(arm.gravity_mps2[0], arm.gravity_mps2[1]);
  double V = 0;
  for (int i = 0; i < N; ++i) V -= arm.links[i].mass_kg * g.dot(c[i]);
  return V;
}

// M as the Hessian of T in dtheta. T is exactly quadratic in dtheta, so the central second
// difference with unit steps is exact up to rounding:
// T(e_j + e_k) - T(e_j - e_k) - T(-e_j + e_k) + T(-e_j - e_k) = 4 M_jk.
template <int N>
Eigen::MatrixXd kinetic_energy_hessian(const PlanarArm<N, double>& arm, const Vec<double, N>& q) {
  Eigen::MatrixXd M(N, N);
  for (int j = 0; j < N; ++j) {
    for (int k = 0; k < N; ++k) {
      const Vec<double, N> ej = Vec<double, N>::Unit(j);
      const Vec<double, N> ek = Vec<double, N>::Unit(k);
      M(j, k) = (kinetic_energy<N>(arm, q, ej + ek) - kinetic_energy<N>(arm, q, ej - ek) -
                 kinetic_energy<N>(arm, q, -ej + ek) + kinetic_energy<N>(arm, q, -ej - ek)) /
                4.0;
    }
  }
  return M;
}

// Moore-Penrose pseudoinverse of a dynamic matrix by SVD, keeping exactly the `rank` largest
// singular values.
inline Eigen::MatrixXd svd_pinv_rank(const Eigen::MatrixXd& A, int rank) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd& s = svd.singularValues();
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(A.cols(), A.rows());
  for (int i = 0; i < rank; ++i) S(i, i) = 1.0 / s[i];
  return svd.matrixV() * S * svd.matrixU().transpose();
}

// The same, with the rank decided by a relative threshold on the singular values.
inline Eigen::MatrixXd svd_pinv_threshold(const Eigen::MatrixXd& A, double relative_threshold) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd& s = svd.singularValues();
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(A.cols(), A.rows());
  for (int i = 0; i < s.size(); ++i)
    if (s[i] > relative_threshold * s[0]) S(i, i) = 1.0 / s[i];
  return svd.matrixV() * S * svd.matrixU().transpose();
}

}  // namespace minorctl::test
