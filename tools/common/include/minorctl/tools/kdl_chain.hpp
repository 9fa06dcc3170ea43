#pragma once
// A KDL::Chain (Debian's liborocos-kdl-dev 1.5) built from the same constexpr description as the
// core's SerialArm (minorctl/core/spatial/serial_chain.hpp), for the KDL peer of the benchmarks and
// the cross-check tests. Host-only: it needs KDL and the heap, so it lives in tools/, never in lib/.
//
// SerialChain: the frame of joint i at theta is
//   T_i(theta) = T_{i-1}(theta) * origin_i * Rot(axis_i, theta_i),   T_0 = base,
// link i's inertia is given in frame i (centre of mass c_i, inertia I_ci about it, axes of frame i),
// and the tool is T_tool = T_N * tool.
//
// KDL: a segment is a joint at the segment's root followed by a fixed tip frame,
// pose_k(theta) = joint_k(theta_k) * f_tip_k, and the segment's RigidBodyInertia is expressed in
// its *tip* frame (ChainIdSolver_RNE and ChainDynParam use the tip frame as the link frame).
// So the chain is
//   segment 0:     fixed joint,                     tip = origin_1                (no inertia)
//   segment i:     joint i (RotZ, or RotAxis(axis_i)), tip = origin_{i+1}, i < N
//   segment N:     joint N,                         tip = tool
// and segment i's tip frame is frame i moved by origin_{i+1} (R, p): a point y of frame i is
// R^T (y - p) in the tip frame, so link i's centre of mass is R^T (c_i - p) there and its
// inertia about the centre of mass R^T I_ci R. The chain's tip is the tool point, so
// ChainJntToJacSolver's Jacobian (base frame, reference point at the chain's tip, rows linear
// then angular) is the geometric Jacobian of SerialArm at the tool, J_i = (z_i x (p_t - p_i), z_i),
// without a change of reference point.
//
// The chain is returned by value; KDL's solvers (ChainDynParam, ChainJntToJacSolver) keep a
// reference to the chain they were built from, so keep the chain alive (and in place) while they exist.
#include <array>
#include <cmath>
#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/joint.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/rotationalinertia.hpp>
#include <kdl/segment.hpp>
#include <string>

#include "minorctl/core/spatial/serial_chain.hpp"

namespace minorctl::tools {

// The rigid transform of a Transform3 (row-major R, p) as a KDL::Frame.
inline KDL::Frame kdl_frame(const Transform3<double>& t) {
  const auto& R = t.R;
  return KDL::Frame(KDL::Rotation(R[0], R[1], R[2], R[3], R[4], R[5], R[6], R[7], R[8]),
                    KDL::Vector(t.p[0], t.p[1], t.p[2]));
}

// The joint of one segment: KDL's RotZ when the axis is the frame's z (what every URDF or
// modified-DH arm has), otherwise a rotation about the normalised axis through the segment root.
inline KDL::Joint kdl_revolute_joint(const std::array<double, 3>& axis, const std::string& name) {
  if (axis[0] == 0.0 && axis[1] == 0.0 && axis[2] == 1.0) return KDL::Joint(name, KDL::Joint::RotZ);
  const double n = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  return KDL::Joint(name, KDL::Vector::Zero(), KDL::Vector(axis[0] / n, axis[1] / n, axis[2] / n),
                    KDL::Joint::RotAxis);
}

// A link's inertia (given in its joint frame) expressed in the frame reached from the joint frame by
// `tip` (the segment's tip frame): centre of mass R^T (c - p), inertia about it R^T I_c R.
inline KDL::RigidBodyInertia kdl_inertia_in_tip_frame(const LinkInertia<double>& link,
                                                      const Transform3<double>& tip) {
  const KDL::Frame to_tip = kdl_frame(tip).Inverse();  // joint frame -> tip frame coordinates
  const KDL::Vector com = to_tip * KDL::Vector(link.com_m[0], link.com_m[1], link.com_m[2]);
  const auto& v = link.inertia_kgm2;   // Ixx, Iyy, Izz, Ixy, Ixz, Iyz (KDL's order too)
  const KDL::Rotation& Rt = to_tip.M;  // R^T
  // I_tip = R^T I_c R, entry by entry (KDL::RotationalInertia has no rotation operator).
  const double I[3][3] = {{v[0], v[3], v[4]}, {v[3], v[1], v[5]}, {v[4], v[5], v[2]}};
  double It[3][3] = {};
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) It[a][b] += Rt(a, k) * I[k][l] * Rt(b, l);
  return KDL::RigidBodyInertia(
      link.mass_kg, com,
      KDL::RotationalInertia(It[0][0], It[1][1], It[2][2], It[0][1], It[0][2], It[1][2]));
}

// The KDL chain of a SerialChain: N + 1 segments (a fixed one to joint 1's frame, then one per joint),
// N joints, the tool as the chain's tip. See the comment at the top for the frames.
template <int N>
KDL::Chain kdl_chain(const SerialChain<N, double>& chain) {
  KDL::Chain out;
  out.addSegment(KDL::Segment("base", KDL::Joint("base_fixed", KDL::Joint::Fixed),
                              kdl_frame(chain.joints[0].origin)));
  for (int i = 0; i < N; ++i) {
    const Transform3<double>& tip = i + 1 < N ? chain.joints[i + 1].origin : chain.tool;
    const std::string name = "link" + std::to_string(i + 1);
    out.addSegment(KDL::Segment(
        name, kdl_revolute_joint(chain.joints[i].axis, "joint" + std::to_string(i + 1)),
        kdl_frame(tip), kdl_inertia_in_tip_frame(chain.joints[i].link, tip)));
  }
  return out;
}

// The chain's gravity as ChainDynParam takes it (the gravitational acceleration in the base frame).
template <int N>
KDL::Vector kdl_gravity(const SerialChain<N, double>& chain) {
  return KDL::Vector(chain.gravity_mps2[0], chain.gravity_mps2[1], chain.gravity_mps2[2]);
}

}  // namespace minorctl::tools
