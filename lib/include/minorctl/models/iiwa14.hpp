#pragma once
// KUKA LBR iiwa 14 R820, the flange as the tool, with drake's values
// (manipulation/models/iiwa_description/urdf/iiwa14_no_collision.urdf): joint origins as URDF
// xyz + rpy, every axis the joint frame's z; masses, centres of mass and principal inertias from
// the same file (CAD-like estimates, not identified values; drake's iiwa14_no_collision.urdf, as
// shared/ARMS.md copies it; some derived drake files, e.g. planar_iiwa14_no_collision.urdf, swap
// iyy and izz of links 2 and 4). Gravity 9.81 m/s^2 along -z.
#include "minorctl/core/spatial/serial_arm.hpp"

namespace minorctl::models {

template <typename Scalar = double>
constexpr SerialChain<7, Scalar> iiwa14_chain() {
  constexpr double pi = constexpr_trig::kPi;
  struct Row {
    double x, y, z, roll, pitch, yaw;  // joint origin
    double m, cx, cy, cz, ixx, iyy, izz;
    double qmax, dqmax, taumax;  // symmetric limits
  };
  constexpr Row rows[7] = {
      {0, 0, 0.1575, 0, 0, 0, 5.76, 0, -0.03, 0.12, 0.033, 0.0333, 0.0123, 2.967, 1.484, 320},
      {0, 0, 0.2025, pi / 2, 0, pi, 6.35, 0.0003, 0.059, 0.042, 0.0305, 0.0304, 0.011, 2.094, 1.484,
       320},
      {0, 0.2045, 0, pi / 2, 0, pi, 3.5, 0, 0.03, 0.13, 0.025, 0.0238, 0.0076, 2.967, 1.745, 176},
      {0, 0, 0.2155, pi / 2, 0, 0, 3.5, 0, 0.067, 0.034, 0.017, 0.0164, 0.006, 2.094, 1.309, 176},
      {0, 0.1845, 0, -pi / 2, pi, 0, 3.5, 0.0001, 0.021, 0.076, 0.01, 0.0087, 0.00449, 2.967, 2.269,
       110},
      {0, 0, 0.2155, pi / 2, 0, 0, 1.8, 0, 0.0006, 0.0004, 0.0049, 0.0047, 0.0036, 2.094, 2.356,
       40},
      {0, 0.081, 0, -pi / 2, pi, 0, 1.2, 0, 0, 0.02, 0.001, 0.001, 0.001, 3.054, 2.356, 40},
  };
  SerialChain<7, Scalar> c;
  for (int i = 0; i < 7; ++i) {
    const Row& r = rows[i];
    auto& j = c.joints[i];
    j.origin = Transform3<Scalar>::from_xyz_rpy(r.x, r.y, r.z, r.roll, r.pitch, r.yaw);
    j.link.mass_kg = Scalar(r.m);
    j.link.com_m = {Scalar(r.cx), Scalar(r.cy), Scalar(r.cz)};
    j.link.inertia_kgm2 = {Scalar(r.ixx), Scalar(r.iyy), Scalar(r.izz),
                           Scalar(0),     Scalar(0),     Scalar(0)};
    j.limits = {Scalar(-r.qmax), Scalar(r.qmax), Scalar(r.dqmax), Scalar(r.taumax)};
  }
  c.tool = Transform3<Scalar>::from_xyz_rpy(0, 0, 0.045, 0, 0, 0);  // the flange
  return c;
}

// The minors that are zero at every pose (found by minorctl-model --arm iiwa14, checked by a
// test): M = 6: the one without joint 4 (with the elbow locked the two spherical groups cannot
// change the shoulder-wrist distance), so Eq. (7)'s plain product is zero at every pose. M = 3:
// the spherical shoulder {1, 2, 3}, the spherical-wrist-like {3, 4, 5}, and every subset with
// joint 7 (17 of 35).
template <int M>
constexpr MinorMask<7, M> iiwa14_minor_mask() {
  if constexpr (M == 6) {
    return MinorMask<7, 6>::all().leave_out({0, 1, 2, 4, 5, 6});
  } else {
    return MinorMask<7, 3>::all().leave_out({0, 1, 2}).leave_out({2, 3, 4}).leave_out_containing(6);
  }
}

template <int M, typename Scalar = double>
constexpr SerialArm<7, M, Scalar> iiwa14() {
  return SerialArm<7, M, Scalar>(iiwa14_chain<Scalar>(), iiwa14_minor_mask<M>());
}

}  // namespace minorctl::models
