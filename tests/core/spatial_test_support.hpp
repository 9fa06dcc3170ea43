#pragma once
// Shared helpers of the spatial-arm tests: an independent kinematics and energy of a SerialChain
// written from scratch here with Eigen's Isometry3d and AngleAxis (it does not call SerialArm),
// random states within the joint limits, and a random chain with general joint origins and axes.
//
// The reference frames follow serial_chain.hpp's definition literally:
//   T_i = T_{i-1} * origin_i * Rot(axis_i, theta_i),  tool = T_N * tool,
// and the energies are the textbook sums over the links,
//   T = sum_i 1/2 m_i |v_ci|^2 + 1/2 w_i^T (R_i I_ci R_i^T) w_i,   V = -sum_i m_i g . c_i,
// with w_i = sum_{k<=i} dtheta_k z_k and v_ci = sum_{k<=i} dtheta_k z_k x (c_i - p_k).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "core_test_support.hpp"
#include "minorctl/core/spatial/serial_chain.hpp"

namespace minorctl::test {

template <int N>
struct RefFrames {
  std::array<Eigen::Matrix3d, N> R{};    // frame i after its joint's rotation
  std::array<Eigen::Vector3d, N> p{};    // origin of frame i
  std::array<Eigen::Vector3d, N> z{};    // axis of joint i, base frame
  std::array<Eigen::Vector3d, N> com{};  // centre of mass of link i, base frame
  Eigen::Matrix3d R_tool = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_tool = Eigen::Vector3d::Zero();
};

inline Eigen::Isometry3d ref_isometry(const Transform3<double>& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(t.R.data());
  T.translation() = Eigen::Vector3d(t.p[0], t.p[1], t.p[2]);
  return T;
}

template <int N>
RefFrames<N> ref_frames(const SerialChain<N, double>& chain, const Vec<double, N>& q) {
  RefFrames<N> f;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < N; ++i) {
    const auto& jt = chain.joints[i];
    T = T * ref_isometry(jt.origin);
    const Eigen::Vector3d a = Eigen::Vector3d(jt.axis[0], jt.axis[1], jt.axis[2]).normalized();
    f.z[i] = T.linear() * a;
    f.p[i] = T.translation();
    T = T * Eigen::AngleAxisd(q[i], a);
    f.R[i] = T.linear();
    f.com[i] = T * Eigen::Vector3d(jt.link.com_m[0], jt.link.com_m[1], jt.link.com_m[2]);
  }
  T = T * ref_isometry(chain.tool);
  f.R_tool = T.linear();
  f.p_tool = T.translation();
  return f;
}

inline Eigen::Matrix3d ref_inertia(const LinkInertia<double>& l) {
  const auto& v = l.inertia_kgm2;
  Eigen::Matrix3d I;
  I << v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2];
  return I;
}

template <int N>
double ref_kinetic_energy(const SerialChain<N, double>& chain, const Vec<double, N>& q,
                          const Vec<double, N>& dq) {
  const RefFrames<N> f = ref_frames<N>(chain, q);
  double T = 0;
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  for (int i = 0; i < N; ++i) {
    w += dq[i] * f.z[i];
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    for (int k = 0; k <= i; ++k) v += dq[k] * f.z[k].cross(f.com[i] - f.p[k]);
    const auto& link = chain.joints[i].link;
    const Eigen::Matrix3d I = f.R[i] * ref_inertia(link) * f.R[i].transpose();
    T += 0.5 * link.mass_kg * v.squaredNorm() + 0.5 * w.dot(I * w);
  }
  return T;
}

template <int N>
double ref_potential_energy(const SerialChain<N, double>& chain, const Vec<double, N>& q) {
  const RefFrames<N> f = ref_frames<N>(chain, q);
  const Eigen::Vector3d g(chain.gravity_mps2[0], chain.gravity_mps2[1], chain.gravity_mps2[2]);
  double V = 0;
  for (int i = 0; i < N; ++i) V -= chain.joints[i].link.mass_kg * g.dot(f.com[i]);
  return V;
}

// M as the Hessian of T in dtheta: T is exactly quadratic in dtheta, so the second difference with
// unit steps is exact up to rounding (as kinetic_energy_hessian of core_test_support.hpp).
template <int N>
Eigen::MatrixXd ref_mass(const SerialChain<N, double>& chain, const Vec<double, N>& q) {
  Eigen::MatrixXd M(N, N);
  for (int j = 0; j < N; ++j) {
    for (int k = 0; k < N; ++k) {
      const Vec<double, N> ej = Vec<double, N>::Unit(j), ek = Vec<double, N>::Unit(k);
      M(j, k) =
          (ref_kinetic_energy<N>(chain, q, ej + ek) - ref_kinetic_energy<N>(chain, q, ej - ek) -
           ref_kinetic_energy<N>(chain, q, -ej + ek) + ref_kinetic_energy<N>(chain, q, -ej - ek)) /
          4.0;
    }
  }
  return M;
}

// N(theta, dtheta) = Mdot dtheta - dT/dtheta + dV/dtheta (Lagrange), central differences with step h.
template <int N>
Eigen::VectorXd ref_bias(const SerialChain<N, double>& chain, const Vec<double, N>& q,
                         const Vec<double, N>& dq, double h = 1e-5) {
  const Eigen::VectorXd dqx = dq;
  const Eigen::VectorXd Mdot_dq = (ref_mass<N>(chain, Vec<double, N>(q + h * dq)) -
                                   ref_mass<N>(chain, Vec<double, N>(q - h * dq))) *
                                  dqx / (2 * h);
  Eigen::VectorXd out(N);
  for (int k = 0; k < N; ++k) {
    const Vec<double, N> e = h * Vec<double, N>::Unit(k);
    const double dT =
        (ref_kinetic_energy<N>(chain, q + e, dq) - ref_kinetic_energy<N>(chain, q - e, dq)) /
        (2 * h);
    const double dV =
        (ref_potential_energy<N>(chain, q + e) - ref_potential_energy<N>(chain, q - e)) / (2 * h);
    out[k] = Mdot_dq[k] - dT + dV;
  }
  return out;
}

// A pose uniformly within the joint limits, clipped to [-pi, pi].
template <int N, typename Scalar>
Vec<double, N> random_pose(const SerialChain<N, Scalar>& chain, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Vec<double, N> q;
  for (int j = 0; j < N; ++j) {
    const double lo = std::max(static_cast<double>(chain.joints[j].limits.q_min_rad), -M_PI);
    const double hi = std::min(static_cast<double>(chain.joints[j].limits.q_max_rad), M_PI);
    q[j] = lo + (hi - lo) * u(rng);
  }
  return q;
}

// A random 7-joint chain with general joint origins (xyz + rpy), general unit axes, random links with
// products of inertia (a positive-definite inertia I = Q diag(d) Q^T), a random tool and gravity.
// It exercises what the shipped arms do not: non-z axes (SerialArm's Rodrigues branch) and rotated tools.
template <int N>
SerialChain<N, double> random_chain(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SerialChain<N, double> c;
  for (int i = 0; i < N; ++i) {
    auto& j = c.joints[i];
    j.origin = Transform3<double>::from_xyz_rpy(0.2 * u(rng), 0.2 * u(rng), 0.2 * u(rng),
                                                3 * u(rng), 1.5 * u(rng), 3 * u(rng));
    if (i % 2 == 1) {
      const Eigen::Vector3d a = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
      j.axis = {a.x(), a.y(), a.z()};
    }
    j.link.mass_kg = 1.0 + 0.9 * u(rng);
    j.link.com_m = {0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)};
    const Eigen::Matrix3d Q =
        Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    const Eigen::Vector3d d(0.02 + 0.01 * u(rng), 0.02 + 0.01 * u(rng), 0.01 + 0.005 * u(rng));
    const Eigen::Matrix3d I = Q * d.asDiagonal() * Q.transpose();
    j.link.inertia_kgm2 = {I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)};
  }
  c.tool =
      Transform3<double>::from_xyz_rpy(0.05 * u(rng), 0.05 * u(rng), 0.1, u(rng), u(rng), u(rng));
  const Eigen::Vector3d g = 9.81 * Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), -1.0).normalized();
  c.gravity_mps2 = {g.x(), g.y(), g.z()};
  return c;
}

// The largest |a - b| relative to the largest |b| (or 1 if b is zero).
template <typename A, typename B>
double relative_error(const A& a, const B& b) {
  const Eigen::MatrixXd da = a.template cast<double>();
  const Eigen::MatrixXd db = b.template cast<double>();
  const double scale = db.cwiseAbs().maxCoeff();
  return (da - db).cwiseAbs().maxCoeff() / (scale > 0 ? scale : 1.0);
}

}  // namespace minorctl::test
