#pragma once
// The description of a spatial serial arm of N revolute joints, as constexpr data: for each joint
// the fixed transform from the previous joint's frame (the base for joint 1) to its own frame at
// theta = 0 (URDF's joint <origin>, or one modified DH step), its axis in that frame, the child
// link's inertia and the joint's limits; a tool frame on the last link; gravity in the base frame.
// The task (position or pose) and the minor mask are added by SerialArm.
#include <array>

#include "minorctl/core/joint_limits.hpp"
#include "minorctl/core/spatial/transform.hpp"
#include "minorctl/core/types.hpp"

namespace minorctl {

template <typename Scalar>
struct LinkInertia {
  Scalar mass_kg = 0;
  std::array<Scalar, 3> com_m{};  // centre of mass in the link (joint) frame
  // Inertia about the centre of mass, axes parallel to the link frame:
  // Ixx, Iyy, Izz, Ixy, Ixz, Iyz (kg m^2; the products as URDF writes them, I = [[xx xy xz] ...]).
  std::array<Scalar, 6> inertia_kgm2{};

  Mat<Scalar, 3, 3> inertia_matrix() const {
    Mat<Scalar, 3, 3> I;
    const auto& v = inertia_kgm2;
    I << v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2];
    return I;
  }
};

template <typename Scalar>
struct RevoluteJoint {
  Transform3<Scalar> origin{};  // parent joint frame -> this frame at theta = 0
  std::array<Scalar, 3> axis{Scalar(0), Scalar(0), Scalar(1)};  // unit, in this frame
  LinkInertia<Scalar> link{};                                   // the child link, in this frame
  JointLimits<Scalar> limits{};
};

template <int N, typename Scalar = double>
struct SerialChain {
  std::array<RevoluteJoint<Scalar>, N> joints{};
  Transform3<Scalar> tool{};  // last joint frame -> tool frame; the task point is its origin
  std::array<Scalar, 3> gravity_mps2{Scalar(0), Scalar(0), Scalar(-9.81)};  // base frame

  // The same chain in another scalar type.
  template <typename To>
  constexpr SerialChain<N, To> cast() const {
    SerialChain<N, To> c;
    auto tr = [](const Transform3<Scalar>& t) {
      Transform3<To> o;
      for (int i = 0; i < 9; ++i) o.R[i] = static_cast<To>(t.R[i]);
      for (int i = 0; i < 3; ++i) o.p[i] = static_cast<To>(t.p[i]);
      return o;
    };
    for (int j = 0; j < N; ++j) {
      const auto& a = joints[j];
      auto& b = c.joints[j];
      b.origin = tr(a.origin);
      for (int i = 0; i < 3; ++i) {
        b.axis[i] = static_cast<To>(a.axis[i]);
        b.link.com_m[i] = static_cast<To>(a.link.com_m[i]);
      }
      for (int i = 0; i < 6; ++i) b.link.inertia_kgm2[i] = static_cast<To>(a.link.inertia_kgm2[i]);
      b.link.mass_kg = static_cast<To>(a.link.mass_kg);
      b.limits = {static_cast<To>(a.limits.q_min_rad), static_cast<To>(a.limits.q_max_rad),
                  static_cast<To>(a.limits.dq_max_radps), static_cast<To>(a.limits.torque_max_Nm)};
    }
    c.tool = tr(tool);
    for (int i = 0; i < 3; ++i) c.gravity_mps2[i] = static_cast<To>(gravity_mps2[i]);
    return c;
  }
};

}  // namespace minorctl
