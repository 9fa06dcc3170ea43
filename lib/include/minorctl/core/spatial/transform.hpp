#pragma once
// A rigid transform as constexpr data (Eigen types are not literal types): a point y of the
// child frame is p + R y in the parent frame. Built from URDF's xyz + rpy or from one step of
// modified Denavit-Hartenberg parameters.
#include <array>

#include "minorctl/core/spatial/constexpr_trig.hpp"
#include "minorctl/core/types.hpp"

namespace minorctl {

template <typename Scalar>
struct Transform3 {
  std::array<Scalar, 9> R{Scalar(1), Scalar(0), Scalar(0), Scalar(0), Scalar(1),
                          Scalar(0), Scalar(0), Scalar(0), Scalar(1)};  // row-major
  std::array<Scalar, 3> p{};                                            // m

  // URDF <origin xyz rpy>: R = Rz(yaw) Ry(pitch) Rx(roll), fixed-axis roll, pitch, yaw.
  static constexpr Transform3 from_xyz_rpy(double x, double y, double z, double roll, double pitch,
                                           double yaw) {
    const auto r = constexpr_trig::sin_cos(roll);
    const auto p = constexpr_trig::sin_cos(pitch);
    const auto w = constexpr_trig::sin_cos(yaw);
    Transform3 t;
    const double m[9] = {w.c * p.c,
                         w.c * p.s * r.s - w.s * r.c,
                         w.c * p.s * r.c + w.s * r.s,  //
                         w.s * p.c,
                         w.s * p.s * r.s + w.c * r.c,
                         w.s * p.s * r.c - w.c * r.s,  //
                         -p.s,
                         p.c * r.s,
                         p.c * r.c};
    for (int i = 0; i < 9; ++i) t.R[i] = static_cast<Scalar>(m[i]);
    t.p = {static_cast<Scalar>(x), static_cast<Scalar>(y), static_cast<Scalar>(z)};
    return t;
  }

  // Modified DH (Craig): Rot_x(alpha_{i-1}) Trans_x(a_{i-1}) then, after the joint's Rot_z(theta_i),
  // Trans_z(d_i). Trans_z commutes with Rot_z, so the fixed part is Rot_x(alpha) Trans_x(a) Trans_z(d):
  // R = Rot_x(alpha), p = (a, -sin(alpha) d, cos(alpha) d), and the joint turns about z.
  static constexpr Transform3 from_mdh(double a_m, double alpha_rad, double d_m) {
    const auto al = constexpr_trig::sin_cos(alpha_rad);
    Transform3 t;
    const double m[9] = {1, 0, 0, 0, al.c, -al.s, 0, al.s, al.c};
    for (int i = 0; i < 9; ++i) t.R[i] = static_cast<Scalar>(m[i]);
    t.p = {static_cast<Scalar>(a_m), static_cast<Scalar>(-al.s * d_m),
           static_cast<Scalar>(al.c * d_m)};
    return t;
  }

  Mat<Scalar, 3, 3> rotation() const {
    Mat<Scalar, 3, 3> m;
    m << R[0], R[1], R[2], R[3], R[4], R[5], R[6], R[7], R[8];
    return m;
  }
  Vec<Scalar, 3> translation() const { return Vec<Scalar, 3>(p[0], p[1], p[2]); }
};

}  // namespace minorctl
