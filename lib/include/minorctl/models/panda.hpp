#pragma once
// Franka Emika Panda, without the hand, the flange as the tool (docs/theory.md, "Spatial arms"; docs/models.md).
// Kinematics: Franka's modified DH table (franka_description's joint origins are these frames).
// Dynamics: identified by Gaz, Cognetti, Oliva, Robuffo Giordano and De Luca (IEEE RA-L 2019),
// as franka_description/robots/common/inertial.yaml gives them: centre of mass in the MDH link
// frame, inertia about it. Limits: franka_description/robots/panda/joint_limits.yaml; the
// acceleration limits from Franka's "Robot and interface specifications" (control_parameters).
// Gravity 9.81 m/s^2 along -z of the base.
#include "minorctl/core/spatial/serial_arm.hpp"

namespace minorctl::models {

template <typename Scalar = double>
constexpr SerialChain<7, Scalar> panda_chain() {
  constexpr double pi = constexpr_trig::kPi;
  struct Row {
    double a, d, alpha;                   // a_{i-1}, d_i, alpha_{i-1}
    double m, cx, cy, cz;                 // mass, centre of mass
    double ixx, iyy, izz, ixy, ixz, iyz;  // inertia about the centre of mass
    double qmin, qmax, dqmax, taumax;     // limits
    double ddqmax;                        // acceleration limit
  };
  constexpr Row rows[7] = {
      {0, 0.333, 0, 4.970684, 0.003875, 0.002081, -0.04762, 0.70337, 0.70661, 0.009117, -0.000139,
       0.006772, 0.019169, -2.8973, 2.8973, 2.175, 87, 15},
      {0, 0, -pi / 2, 0.646926, -0.003141, -0.02872, 0.003495, 0.007962, 0.02811, 0.025995,
       -0.003925, 0.010254, 0.000704, -1.7628, 1.7628, 2.175, 87, 7.5},
      {0, 0.316, pi / 2, 3.228604, 0.027518, 0.039252, -0.066502, 0.037242, 0.036155, 0.01083,
       -0.004761, -0.011396, -0.012805, -2.8973, 2.8973, 2.175, 87, 10},
      {0.0825, 0, pi / 2, 3.587895, -0.05317, 0.104419, 0.027454, 0.025853, 0.019552, 0.028323,
       0.007796, -0.001332, 0.008641, -3.0718, -0.0698, 2.175, 87, 12.5},
      {-0.0825, 0.384, -pi / 2, 1.225946, -0.011953, 0.041065, -0.038437, 0.035549, 0.029474,
       0.008627, -0.002117, -0.004037, 0.000229, -2.8973, 2.8973, 2.61, 12, 15},
      {0, 0, pi / 2, 1.666555, 0.060149, -0.014117, -0.010517, 0.001964, 0.004354, 0.005433,
       0.000109, -0.001158, 0.000341, -0.0175, 3.7525, 2.61, 12, 20},
      {0.088, 0, pi / 2, 0.735522, 0.010517, -0.004252, 0.061597, 0.012516, 0.010027, 0.004815,
       -0.000428, -0.001196, -0.000741, -2.8973, 2.8973, 2.61, 12, 20},
  };
  SerialChain<7, Scalar> c;
  for (int i = 0; i < 7; ++i) {
    const Row& r = rows[i];
    auto& j = c.joints[i];
    j.origin = Transform3<Scalar>::from_mdh(r.a, r.alpha, r.d);
    j.link.mass_kg = Scalar(r.m);
    j.link.com_m = {Scalar(r.cx), Scalar(r.cy), Scalar(r.cz)};
    j.link.inertia_kgm2 = {Scalar(r.ixx), Scalar(r.iyy), Scalar(r.izz),
                           Scalar(r.ixy), Scalar(r.ixz), Scalar(r.iyz)};
    j.limits = {Scalar(r.qmin), Scalar(r.qmax), Scalar(r.dqmax), Scalar(r.taumax),
                Scalar(r.ddqmax)};
  }
  c.tool = Transform3<Scalar>::from_xyz_rpy(0, 0, 0.107, 0, 0, 0);  // the flange
  return c;
}

// The minors that are zero at every pose (found by minorctl-model --arm panda, checked by a test):
// M = 6: none. M = 3: the spherical shoulder {1, 2, 3}, and every subset with joint 7, whose axis
// passes through the flange point (16 of 35).
template <int M>
constexpr MinorMask<7, M> panda_minor_mask() {
  if constexpr (M == 6) {
    return MinorMask<7, 6>::all();
  } else {
    return MinorMask<7, 3>::all().leave_out({0, 1, 2}).leave_out_containing(6);
  }
}

template <int M, typename Scalar = double>
constexpr SerialArm<7, M, Scalar> panda() {
  return SerialArm<7, M, Scalar>(panda_chain<Scalar>(), panda_minor_mask<M>());
}

// Franka's "ready" pose: the arm is planar there, and three 6 x 6 minors vanish.
template <typename Scalar = double>
Vec<Scalar, 7> panda_ready_pose() {
  const Scalar pi = Scalar(constexpr_trig::kPi);
  Vec<Scalar, 7> q;
  q << 0, -pi / 4, 0, -3 * pi / 4, 0, pi / 2, pi / 4;
  return q;
}

}  // namespace minorctl::models
