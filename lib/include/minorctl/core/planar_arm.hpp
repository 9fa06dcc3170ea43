#pragma once
// A planar serial chain of N revolute joints: the arm of the paper's experiment (Sec. 4, Fig. 1)
// for N = 3, and the chains of the scaling benchmarks for larger N. Task space is the
// end-effector position (M = 2). Angles are relative joint angles; phi_i = theta_1 + ... + theta_i
// is the absolute angle of link i.
//
// Model and data (arm_model.hpp): PlanarArm holds the parameters only; PlanarArm::Data holds the
// trigonometry and the link vectors of one state, computed once by compute_frames.
#include <array>
#include <cmath>

#include "minorctl/core/arm_model.hpp"
#include "minorctl/core/arm_queries.hpp"
#include "minorctl/core/types.hpp"

namespace minorctl {

template <typename Scalar>
struct PlanarLink {
  Scalar length_m = Scalar(1);
  Scalar mass_kg = Scalar(1);
  // Centre of mass in the link frame (x along the link, y to its left), from the joint.
  std::array<Scalar, 2> com_m{Scalar(0.5), Scalar(0)};
  // Rotational inertia about the centre of mass (the z axis).
  Scalar inertia_kgm2 = Scalar(1) / Scalar(12);
};

template <int N, typename ScalarT = double>
class PlanarArm : public ArmTypes<ScalarT, N, 2>, public ArmQueries<PlanarArm<N, ScalarT>> {
 public:
  static_assert(N >= 3, "a planar positioning arm is redundant from N = 3 joints on");
  using Types = ArmTypes<ScalarT, N, 2>;
  using typename Types::JointVector;
  using typename Types::Scalar;
  using typename Types::TaskVector;
  using Link = PlanarLink<Scalar>;
  using V2 = Vec<Scalar, 2>;
  using ArmQueries<PlanarArm>::gravity_torque;
  using ArmQueries<PlanarArm>::inverse_dynamics;
  using ArmQueries<PlanarArm>::task_error;

  struct Data : ArmData<Scalar, N, 2> {
    std::array<Scalar, N> c{}, s{};  // cos, sin of phi_i
    std::array<V2, N> L{};           // joint i -> joint i+1, base frame
    std::array<V2, N> r{};           // joint i -> centre of mass i, base frame
    std::array<V2, N> p{};           // joint i, base frame
  };

  std::array<Link, N> links{};
  // Gravitational acceleration in the base frame; (0, -9.81) hangs the arm in a vertical plane.
  std::array<Scalar, 2> gravity_mps2{Scalar(0), Scalar(-9.81)};

  // Identical uniform thin rods (inertia m l^2 / 12 about the centre), the paper's model.
  static constexpr PlanarArm uniform_rods(Scalar length_m, Scalar mass_kg,
                                          Scalar gravity_mps2_down) {
    PlanarArm arm;
    for (auto& link : arm.links) {
      link.length_m = length_m;
      link.mass_kg = mass_kg;
      link.com_m = {length_m / Scalar(2), Scalar(0)};
      link.inertia_kgm2 = mass_kg * length_m * length_m / Scalar(12);
    }
    arm.gravity_mps2 = {Scalar(0), -gravity_mps2_down};
    return arm;
  }

  // Every minor of a planar chain can be non-zero: none is left out.
  const MinorMask<N, 2>& minor_mask() const { return kAllMinors; }

  void compute_frames(Data& d, const JointVector& q) const {
    using std::cos;
    using std::sin;
    Scalar phi = 0;
    V2 p = V2::Zero();
    for (int i = 0; i < N; ++i) {
      phi += q[i];
      d.c[i] = cos(phi);
      d.s[i] = sin(phi);
      const auto& com = links[i].com_m;
      d.p[i] = p;
      d.L[i] = links[i].length_m * V2(d.c[i], d.s[i]);
      d.r[i] = V2(d.c[i] * com[0] - d.s[i] * com[1], d.s[i] * com[0] + d.c[i] * com[1]);
      p += d.L[i];
    }
    d.x = p;
  }

  // Column k of J: sum over links i >= k of l_i (-sin phi_i, cos phi_i).
  // Jdot dtheta = sum_i l_i (-cos phi_i, -sin phi_i) dphi_i^2: the end-effector acceleration when
  // every joint acceleration is zero.
  void compute_kinematics(Data& d, const JointVector& dq) const {
    V2 tail = V2::Zero();
    for (int k = N - 1; k >= 0; --k) {
      tail += perp(d.L[k]);
      d.J.col(k) = tail;
    }
    V2 a = V2::Zero();
    Scalar dphi = 0;
    for (int i = 0; i < N; ++i) {
      dphi += dq[i];
      a -= dphi * dphi * d.L[i];
    }
    d.jdot_qdot = a;
  }

  // dJ/dtheta_k, column j: sum over links i >= max(j, k) of l_i (-cos phi_i, -sin phi_i).
  void compute_jacobian_partials(Data& d) const {
    std::array<V2, N> tail{};
    V2 acc = V2::Zero();
    for (int i = N - 1; i >= 0; --i) {
      acc -= d.L[i];
      tail[i] = acc;
    }
    for (int k = 0; k < N; ++k) {
      for (int j = 0; j < N; ++j) d.dJ[k].col(j) = tail[j > k ? j : k];
    }
  }

  // M(theta) of Eq. (1) by the composite rigid body algorithm in planar spatial algebra: motion
  // vectors (omega, v_O) and inertias are expressed in the base frame about the base origin, the
  // motion subspace of joint i is S_i = (1, p_iy, -p_ix), and H_ij = S_i^T Ic_max(i,j) S_j with
  // Ic_k the composite inertia of links k..N. N(theta, dtheta) by inverse_dynamics.
  void compute_dynamics(Data& d, const JointVector& dq) const {
    std::array<Vec<Scalar, 3>, N> S;  // every entry written below
    std::array<Mat<Scalar, 3, 3>, N> Ic;
    for (int i = 0; i < N; ++i) {
      const V2& p = d.p[i];
      S[i] = Vec<Scalar, 3>(Scalar(1), p.y(), -p.x());
      const V2 c = p + d.r[i];
      const Scalar m = links[i].mass_kg;
      Mat<Scalar, 3, 3> I;
      I << links[i].inertia_kgm2 + m * c.squaredNorm(), -m * c.y(), m * c.x(),  //
          -m * c.y(), m, Scalar(0),                                             //
          m * c.x(), Scalar(0), m;
      Ic[i] = I;
    }
    for (int i = N - 2; i >= 0; --i) Ic[i] += Ic[i + 1];
    for (int j = 0; j < N; ++j) {
      const Vec<Scalar, 3> F = Ic[j] * S[j];
      for (int i = 0; i <= j; ++i) {
        d.mass(i, j) = S[i].dot(F);
        d.mass(j, i) = d.mass(i, j);
      }
    }
    d.bias_Nm = inverse_dynamics(d, dq, JointVector::Zero());
  }

  // tau = M(theta) ddtheta + N(theta, dtheta) by the recursive Newton-Euler algorithm in the base
  // frame. Gravity enters as an upward acceleration -g of the base.
  JointVector inverse_dynamics(const Data& d, const JointVector& dq, const JointVector& ddq) const {
    std::array<V2, N> ac;                      // acceleration of centre of mass i
    std::array<Scalar, N> alpha;               // angular acceleration of link i
    V2 a(-gravity_mps2[0], -gravity_mps2[1]);  // acceleration of joint i
    Scalar omega = 0;
    Scalar dot_omega = 0;
    for (int i = 0; i < N; ++i) {
      omega += dq[i];
      dot_omega += ddq[i];
      ac[i] = a + dot_omega * perp(d.r[i]) - omega * omega * d.r[i];
      a += dot_omega * perp(d.L[i]) - omega * omega * d.L[i];
      alpha[i] = dot_omega;
    }
    JointVector tau;
    V2 f_next = V2::Zero();
    Scalar n_next = 0;
    for (int i = N - 1; i >= 0; --i) {
      const V2 ma = links[i].mass_kg * ac[i];
      const Scalar n =
          links[i].inertia_kgm2 * alpha[i] + cross(d.r[i], ma) + cross(d.L[i], f_next) + n_next;
      f_next = ma + f_next;
      n_next = n;
      tau[i] = n;
    }
    return tau;
  }

  JointVector gravity_torque(const Data& d) const {
    return inverse_dynamics(d, JointVector::Zero(), JointVector::Zero());
  }

  TaskVector task_error(const Data& d, const TaskVector& x_d) const { return x_d - d.x; }

 private:
  static constexpr MinorMask<N, 2> kAllMinors = MinorMask<N, 2>::all();
  static V2 perp(const V2& v) { return V2(-v.y(), v.x()); }
  static Scalar cross(const V2& a, const V2& b) { return a.x() * b.y() - a.y() * b.x(); }
};

static_assert(ArmModel<PlanarArm<3, double>>);
static_assert(ArmModel<PlanarArm<3, float>>);

}  // namespace minorctl
