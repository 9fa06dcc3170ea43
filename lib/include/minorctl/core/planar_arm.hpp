#pragma once
// A planar serial chain of N revolute joints: the arm of the paper's experiment (Sec. 4, Fig. 1)
// for N = 3, and the chains of the scaling benchmarks for larger N. Task space is the
// end-effector position (M = 2). Angles are relative joint angles; phi_i = theta_1 + ... + theta_i
// is the absolute angle of link i.
#include <array>

#include "minorctl/core/arm_model.hpp"
#include "minorctl/core/types.hpp"

namespace minorctl {

template <typename Scalar>
struct PlanarLink {
  Scalar length_m = Scalar(1);
  Scalar mass_kg = Scalar(1);
  // Centre of mass in the link frame (x along the link, y to its left), from the joint.
  Vec<Scalar, 2> com_m = Vec<Scalar, 2>(Scalar(0.5), Scalar(0));
  // Rotational inertia about the centre of mass (the z axis).
  Scalar inertia_kgm2 = Scalar(1) / Scalar(12);
};

template <int N, typename ScalarT = double>
class PlanarArm {
 public:
  static_assert(N >= 3, "a planar positioning arm is redundant from N = 3 joints on");
  using Scalar = ScalarT;
  static constexpr int kJoints = N;
  static constexpr int kTaskDim = 2;
  using JointVector = Vec<Scalar, N>;
  using JointMatrix = Mat<Scalar, N, N>;
  using TaskVector = Vec<Scalar, 2>;
  using Jacobian = Mat<Scalar, 2, N>;
  using Link = PlanarLink<Scalar>;

  std::array<Link, N> links{};
  // Gravitational acceleration in the base frame; (0, -9.81) hangs the arm in a vertical plane.
  Vec<Scalar, 2> gravity_mps2 = Vec<Scalar, 2>(Scalar(0), Scalar(-9.81));

  // Identical uniform thin rods (inertia m l^2 / 12 about the centre), the paper's model.
  static PlanarArm uniform_rods(Scalar length_m, Scalar mass_kg, Scalar gravity_mps2_down) {
    PlanarArm arm;
    for (auto& link : arm.links) {
      link.length_m = length_m;
      link.mass_kg = mass_kg;
      link.com_m = Vec<Scalar, 2>(length_m / Scalar(2), Scalar(0));
      link.inertia_kgm2 = mass_kg * length_m * length_m / Scalar(12);
    }
    arm.gravity_mps2 = Vec<Scalar, 2>(Scalar(0), -gravity_mps2_down);
    return arm;
  }

  TaskVector forward_kinematics(const JointVector& q) const {
    const Trig t = trig(q);
    TaskVector x = TaskVector::Zero();
    for (int i = 0; i < N; ++i) x += links[i].length_m * TaskVector(t.c[i], t.s[i]);
    return x;
  }

  // Column k: sum over links i >= k of l_i (-sin phi_i, cos phi_i).
  Jacobian jacobian(const JointVector& q) const {
    const Trig t = trig(q);
    Jacobian J;
    TaskVector tail = TaskVector::Zero();
    for (int k = N - 1; k >= 0; --k) {
      tail += links[k].length_m * TaskVector(-t.s[k], t.c[k]);
      J.col(k) = tail;
    }
    return J;
  }

  // dJ/dtheta_k, column j: sum over links i >= max(j, k) of l_i (-cos phi_i, -sin phi_i).
  std::array<Jacobian, N> jacobian_partials(const JointVector& q) const {
    const Trig t = trig(q);
    std::array<TaskVector, N> tail{};
    TaskVector acc = TaskVector::Zero();
    for (int i = N - 1; i >= 0; --i) {
      acc += links[i].length_m * TaskVector(-t.c[i], -t.s[i]);
      tail[i] = acc;
    }
    std::array<Jacobian, N> dJ{};
    for (int k = 0; k < N; ++k) {
      for (int j = 0; j < N; ++j) dJ[k].col(j) = tail[j > k ? j : k];
    }
    return dJ;
  }

  // Jdot * dtheta = sum_i l_i (-cos phi_i, -sin phi_i) dphi_i^2: the end-effector acceleration
  // when every joint acceleration is zero.
  TaskVector jacobian_dot_qdot(const JointVector& q, const JointVector& dq) const {
    const Trig t = trig(q);
    TaskVector a = TaskVector::Zero();
    Scalar dphi = 0;
    for (int i = 0; i < N; ++i) {
      dphi += dq[i];
      a -= links[i].length_m * dphi * dphi * TaskVector(t.c[i], t.s[i]);
    }
    return a;
  }

  // M(theta) of Eq. (1) by the composite rigid body algorithm in planar spatial algebra: motion
  // vectors (omega, v_O) and inertias are expressed in the base frame about the base origin, the
  // motion subspace of joint i is S_i = (1, p_iy, -p_ix), and H_ij = S_i^T Ic_max(i,j) S_j with
  // Ic_k the composite inertia of links k..N.
  JointMatrix mass_matrix(const JointVector& q) const {
    const Trig t = trig(q);
    std::array<Vec<Scalar, 3>, N> S{};
    std::array<Mat<Scalar, 3, 3>, N> Ic{};
    Vec<Scalar, 2> p = Vec<Scalar, 2>::Zero();
    for (int i = 0; i < N; ++i) {
      S[i] = Vec<Scalar, 3>(Scalar(1), p.y(), -p.x());
      const Vec<Scalar, 2> c = p + rotate(t, i, links[i].com_m);
      const Scalar m = links[i].mass_kg;
      Mat<Scalar, 3, 3> I;
      I << links[i].inertia_kgm2 + m * c.squaredNorm(), -m * c.y(), m * c.x(),  //
          -m * c.y(), m, Scalar(0),                                            //
          m * c.x(), Scalar(0), m;
      Ic[i] = I;
      p += links[i].length_m * Vec<Scalar, 2>(t.c[i], t.s[i]);
    }
    for (int i = N - 2; i >= 0; --i) Ic[i] += Ic[i + 1];
    JointMatrix H;
    for (int j = 0; j < N; ++j) {
      const Vec<Scalar, 3> F = Ic[j] * S[j];
      for (int i = 0; i <= j; ++i) {
        H(i, j) = S[i].dot(F);
        H(j, i) = H(i, j);
      }
    }
    return H;
  }

  // tau = M(theta) ddtheta + N(theta, dtheta) by the recursive Newton-Euler algorithm in the base
  // frame. Gravity enters as an upward acceleration -g of the base.
  JointVector inverse_dynamics(const JointVector& q, const JointVector& dq,
                               const JointVector& ddq) const {
    const Trig t = trig(q);
    std::array<Vec<Scalar, 2>, N> r{};   // joint i -> centre of mass i
    std::array<Vec<Scalar, 2>, N> L{};   // joint i -> joint i+1
    std::array<Vec<Scalar, 2>, N> ac{};  // acceleration of centre of mass i
    std::array<Scalar, N> alpha{};       // angular acceleration of link i
    Vec<Scalar, 2> a = -gravity_mps2;    // acceleration of joint i
    Scalar omega = 0;
    Scalar dot_omega = 0;
    for (int i = 0; i < N; ++i) {
      omega += dq[i];
      dot_omega += ddq[i];
      r[i] = rotate(t, i, links[i].com_m);
      L[i] = links[i].length_m * Vec<Scalar, 2>(t.c[i], t.s[i]);
      ac[i] = a + dot_omega * perp(r[i]) - omega * omega * r[i];
      a += dot_omega * perp(L[i]) - omega * omega * L[i];
      alpha[i] = dot_omega;
    }
    JointVector tau;
    Vec<Scalar, 2> f_next = Vec<Scalar, 2>::Zero();
    Scalar n_next = 0;
    for (int i = N - 1; i >= 0; --i) {
      const Vec<Scalar, 2> ma = links[i].mass_kg * ac[i];
      const Scalar n = links[i].inertia_kgm2 * alpha[i] + cross(r[i], ma) + cross(L[i], f_next) + n_next;
      f_next = ma + f_next;
      n_next = n;
      tau[i] = n;
    }
    return tau;
  }

  // N(theta, dtheta) of Eq. (1).
  JointVector bias_torque(const JointVector& q, const JointVector& dq) const {
    return inverse_dynamics(q, dq, JointVector::Zero());
  }

  // The torque that holds the arm still at q.
  JointVector gravity_torque(const JointVector& q) const {
    return inverse_dynamics(q, JointVector::Zero(), JointVector::Zero());
  }

 private:
  struct Trig {
    std::array<Scalar, N> c{};
    std::array<Scalar, N> s{};
  };
  static Trig trig(const JointVector& q) {
    using std::cos;
    using std::sin;
    Trig t;
    Scalar phi = 0;
    for (int i = 0; i < N; ++i) {
      phi += q[i];
      t.c[i] = cos(phi);
      t.s[i] = sin(phi);
    }
    return t;
  }
  static Vec<Scalar, 2> rotate(const Trig& t, int i, const Vec<Scalar, 2>& v) {
    return Vec<Scalar, 2>(t.c[i] * v.x() - t.s[i] * v.y(), t.s[i] * v.x() + t.c[i] * v.y());
  }
  static Vec<Scalar, 2> perp(const Vec<Scalar, 2>& v) { return Vec<Scalar, 2>(-v.y(), v.x()); }
  static Scalar cross(const Vec<Scalar, 2>& a, const Vec<Scalar, 2>& b) {
    return a.x() * b.y() - a.y() * b.x();
  }
};

static_assert(ArmModel<PlanarArm<3, double>>);
static_assert(ArmModel<PlanarArm<3, float>>);

}  // namespace minorctl
