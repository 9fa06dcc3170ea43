#pragma once
// A spatial serial arm of N revolute joints with a task of dimension M: M = 3 is the tool point's
// position, M = 6 its position and orientation (rows: linear, then angular). Model and data as in
// arm_model.hpp: SerialArm holds the chain and the minor mask, SerialArm::Data the joint frames of
// one state, computed once by compute_frames.
//
// Every vector of Data is in the base frame. Spatial vectors are Featherstone's, about the base
// origin: a motion (omega, v_O), a force (n_O, f), the motion subspace of joint i
// S_i = (z_i, p_i x z_i), a link's inertia (m, h = m c, I_O) with I_O = I_c + m ([c]x)^T [c]x its
// rotational inertia about the origin. The geometric Jacobian at the tool point p_t has the
// columns J_i = (z_i x (p_t - p_i), z_i).
#include <array>
#include <cmath>

#include "minorctl/core/arm_model.hpp"
#include "minorctl/core/arm_queries.hpp"
#include "minorctl/core/spatial/rotation.hpp"
#include "minorctl/core/spatial/serial_chain.hpp"

namespace minorctl {

template <int N, int M, typename ScalarT = double>
class SerialArm : public ArmTypes<ScalarT, N, M>, public ArmQueries<SerialArm<N, M, ScalarT>> {
 public:
  static_assert(M == 3 || M == 6, "the task is the tool position (M = 3) or its pose (M = 6)");
  static_assert(N > M, "a redundant arm has more joints than task coordinates");
  using Types = ArmTypes<ScalarT, N, M>;
  using typename Types::JointVector;
  using typename Types::Scalar;
  using typename Types::TaskVector;
  using Chain = SerialChain<N, Scalar>;
  using V3 = Vec<Scalar, 3>;
  using M3 = Mat<Scalar, 3, 3>;
  using ArmQueries<SerialArm>::gravity_torque;
  using ArmQueries<SerialArm>::inverse_dynamics;
  using ArmQueries<SerialArm>::task_error;

  struct Data : ArmData<Scalar, N, M> {
    std::array<M3, N> R{};    // orientation of joint frame i
    std::array<V3, N> p{};    // origin of joint frame i
    std::array<V3, N> z{};    // axis of joint i
    std::array<V3, N> com{};  // centre of mass of link i
    std::array<V3, N> v{};    // linear part of J_i: z_i x (p_t - p_i)
    M3 R_tool = M3::Identity();
    V3 p_tool = V3::Zero();
  };

  Chain chain{};
  MinorMask<N, M> mask = MinorMask<N, M>::all();

  constexpr SerialArm() = default;
  constexpr explicit SerialArm(const Chain& c, const MinorMask<N, M>& m = MinorMask<N, M>::all())
      : chain(c), mask(m) {}

  const MinorMask<N, M>& minor_mask() const { return mask; }

  // The per-joint torque limits of the chain, in the form LawConfig takes.
  JointVector torque_limits_Nm() const {
    JointVector t;
    for (int j = 0; j < N; ++j) t[j] = chain.joints[j].limits.torque_max_Nm;
    return t;
  }

  void compute_frames(Data& d, const JointVector& q) const {
    using std::cos;
    using std::sin;
    M3 R = M3::Identity();
    V3 p = V3::Zero();
    for (int i = 0; i < N; ++i) {
      const auto& jt = chain.joints[i];
      p += R * jt.origin.translation();
      const M3 Ro = R * jt.origin.rotation();
      const V3 axis(jt.axis[0], jt.axis[1], jt.axis[2]);
      const Scalar c = cos(q[i]), s = sin(q[i]);
      if (jt.axis[0] == Scalar(0) && jt.axis[1] == Scalar(0) && jt.axis[2] == Scalar(1)) {
        R.col(0) = c * Ro.col(0) + s * Ro.col(1);  // Ro Rot_z(theta)
        R.col(1) = c * Ro.col(1) - s * Ro.col(0);
        R.col(2) = Ro.col(2);
      } else {
        // Rodrigues: Rot(a, theta) = I + s [a]x + (1 - c) [a]x^2.
        M3 K;
        K << Scalar(0), -axis.z(), axis.y(), axis.z(), Scalar(0), -axis.x(), -axis.y(), axis.x(),
            Scalar(0);
        R = Ro * (M3::Identity() + s * K + (Scalar(1) - c) * (K * K));
      }
      d.R[i] = R;
      d.p[i] = p;
      d.z[i] = Ro * axis;
      d.com[i] = p + R * V3(jt.link.com_m[0], jt.link.com_m[1], jt.link.com_m[2]);
    }
    d.p_tool = p + R * chain.tool.translation();
    d.R_tool = R * chain.tool.rotation();
    d.x.template head<3>() = d.p_tool;
    if constexpr (M == 6) d.x.template tail<3>() = rotation_vector<Scalar>(d.R_tool);
  }

  // J, and Jdot dtheta from the spatial velocity recursion with ddtheta = 0: the tool's classical
  // acceleration is a_O + alpha x p_t + omega x v_t, with (alpha, a_O) the spatial acceleration of
  // the last link and v_t the tool point's velocity.
  void compute_kinematics(Data& d, const JointVector& dq) const {
    V3 w = V3::Zero(), vo = V3::Zero(), aw = V3::Zero(), ao = V3::Zero();
    for (int i = 0; i < N; ++i) {
      d.v[i] = d.z[i].cross(d.p_tool - d.p[i]);
      d.J.col(i).template head<3>() = d.v[i];
      if constexpr (M == 6) d.J.col(i).template tail<3>() = d.z[i];
      const V3 sw = dq[i] * d.z[i];
      const V3 sv = d.p[i].cross(sw);
      w += sw;
      vo += sv;
      aw += w.cross(sw);                 // (v x_m S dtheta), angular part
      ao += w.cross(sv) + vo.cross(sw);  // linear part
    }
    const V3 vt = vo + w.cross(d.p_tool);
    d.jdot_qdot.template head<3>() = ao + aw.cross(d.p_tool) + w.cross(vt);
    if constexpr (M == 6) d.jdot_qdot.template tail<3>() = aw;
  }

  // dJ_i/dtheta_k in closed form (z_i and p_i depend only on the joints before i, p_t on all):
  //   k < i:  (z_k x v_i, z_k x z_i)        k >= i:  (z_i x v_k, 0)
  // with v_i = z_i x (p_t - p_i) the linear part of J_i. Needs compute_kinematics first.
  void compute_jacobian_partials(Data& d) const {
    for (int k = 0; k < N; ++k) {
      for (int i = 0; i < N; ++i) {
        if (k < i) {
          d.dJ[k].col(i).template head<3>() = d.z[k].cross(d.v[i]);
          if constexpr (M == 6) d.dJ[k].col(i).template tail<3>() = d.z[k].cross(d.z[i]);
        } else {
          d.dJ[k].col(i).template head<3>() = d.z[i].cross(d.v[k]);
          if constexpr (M == 6) d.dJ[k].col(i).template tail<3>().setZero();
        }
      }
    }
  }

  // M(theta) by the composite rigid body algorithm: H_ij = S_i^T Ic_max(i,j) S_j, the composite
  // inertias Ic_k of links k..N summed in the base frame. N(theta, dtheta) by inverse_dynamics.
  void compute_dynamics(Data& d, const JointVector& dq) const {
    std::array<Inertia, N> links;  // each link's inertia once, for CRBA and RNEA
    std::array<Motion, N> S;
    for (int i = 0; i < N; ++i) {
      links[i] = link_inertia(d, i);
      S[i] = subspace(d, i);
    }
    Inertia ic = Inertia::zero();
    std::array<Inertia, N> composite;
    for (int i = N - 1; i >= 0; --i) {
      ic.m += links[i].m;
      ic.h += links[i].h;
      ic.I += links[i].I;
      composite[i] = ic;
    }
    for (int j = 0; j < N; ++j) {
      const Force F = composite[j].apply(S[j]);
      for (int i = 0; i <= j; ++i) {
        d.mass(i, j) = S[i].w.dot(F.n) + S[i].v.dot(F.f);
        d.mass(j, i) = d.mass(i, j);
      }
    }
    d.bias_Nm = rnea(d, links, dq, JointVector::Zero());
  }

  // tau = M ddtheta + N by the recursive Newton-Euler algorithm on spatial vectors in the base
  // frame: v_i = v_{i-1} + S_i dtheta_i, a_i = a_{i-1} + S_i ddtheta_i + v_i x S_i dtheta_i, gravity
  // as the base's acceleration a_0 = (0, -g); f_i = I_i a_i + v_i x* I_i v_i; tau_i = S_i^T sum_{k>=i} f_k.
  JointVector inverse_dynamics(const Data& d, const JointVector& dq, const JointVector& ddq) const {
    std::array<Inertia, N> links;
    for (int i = 0; i < N; ++i) links[i] = link_inertia(d, i);
    return rnea(d, links, dq, ddq);
  }

  JointVector gravity_torque(const Data& d) const {
    return inverse_dynamics(d, JointVector::Zero(), JointVector::Zero());
  }

  // Position: x_d - p_t. Pose: (p_d - p_t, log(R_d R_t^T)) with R_d = exp([r_d]x) (rotation.hpp).
  TaskVector task_error(const Data& d, const TaskVector& x_d) const {
    TaskVector e;
    e.template head<3>() = x_d.template head<3>() - d.p_tool;
    if constexpr (M == 6) {
      e.template tail<3>() = orientation_error<Scalar>(
          rotation_from_vector<Scalar>(V3(x_d.template tail<3>())), d.R_tool);
    }
    return e;
  }

 private:
  // No default member initialisers: the step's arrays of them are filled before they are read, and
  // zeroing them first is a measurable share of the step on the board. zero() where a sum starts.
  struct Motion {
    V3 w;
    V3 v;
    static Motion zero() { return {V3::Zero(), V3::Zero()}; }
  };
  struct Force {
    V3 n;
    V3 f;
    static Force zero() { return {V3::Zero(), V3::Zero()}; }
  };
  // A spatial inertia about the base origin in compact form.
  struct Inertia {
    Scalar m;
    V3 h;  // m c
    M3 I;  // rotational inertia about the origin
    static Inertia zero() { return {Scalar(0), V3::Zero(), M3::Zero()}; }
    // I (w, v) = (I w + h x v, m v - h x w).
    Force apply(const Motion& s) const { return {I * s.w + h.cross(s.v), m * s.v - h.cross(s.w)}; }
  };

  static Motion subspace(const Data& d, int i) { return {d.z[i], d.p[i].cross(d.z[i])}; }

  Inertia link_inertia(const Data& d, int i) const {
    const auto& link = chain.joints[i].link;
    Inertia li;
    li.m = link.mass_kg;
    const V3& c = d.com[i];
    li.h = li.m * c;
    const M3 Ic = d.R[i] * link.inertia_matrix() * d.R[i].transpose();
    li.I = Ic + li.m * (c.squaredNorm() * M3::Identity() - c * c.transpose());
    return li;
  }

  JointVector rnea(const Data& d, const std::array<Inertia, N>& links, const JointVector& dq,
                   const JointVector& ddq) const {
    Motion v = Motion::zero(), a = Motion::zero();
    a.v = -V3(chain.gravity_mps2[0], chain.gravity_mps2[1], chain.gravity_mps2[2]);
    std::array<Force, N> f;
    for (int i = 0; i < N; ++i) {
      const Motion s = subspace(d, i);
      const Motion sdq{dq[i] * s.w, dq[i] * s.v};
      v.w += sdq.w;
      v.v += sdq.v;
      a.w += ddq[i] * s.w + v.w.cross(sdq.w);
      a.v += ddq[i] * s.v + v.w.cross(sdq.v) + v.v.cross(sdq.w);
      const Inertia& I = links[i];
      const Force Ia = I.apply(a);
      const Force Iv = I.apply(v);
      f[i].n = Ia.n + v.w.cross(Iv.n) + v.v.cross(Iv.f);
      f[i].f = Ia.f + v.w.cross(Iv.f);
    }
    JointVector tau;
    Force acc = Force::zero();
    for (int i = N - 1; i >= 0; --i) {
      acc.n += f[i].n;
      acc.f += f[i].f;
      tau[i] = d.z[i].dot(acc.n) + d.p[i].cross(d.z[i]).dot(acc.f);
    }
    return tau;
  }
};

static_assert(ArmModel<SerialArm<7, 6, double>>);
static_assert(ArmModel<SerialArm<7, 3, float>>);

}  // namespace minorctl
