#pragma once
// The chain base -> tip of a URDF as plain run-time data, before it becomes a SerialChain<N>
// (whose N is a compile-time dimension, chosen by the caller from joints.size()). Only
// urdf_chain.cpp sees urdfdom.
//
// How a URDF maps onto a SerialChain: the joint frame of a revolute joint is its child link's
// frame, so the link's inertial goes with the joint; fixed joints before a revolute joint are
// folded into its origin, fixed joints after the last one make the tool frame, and the inertia of
// a link hung on a fixed joint is added to the moving link it is welded to (dropped when it is
// welded to the base). Every link on the path is checked as the file gives it: a NaN or negative
// mass, or, for a link with mass, an inertia that is not positive semi-definite is an error naming
// the link (zero moments pass: thin rods, point masses); a massless link's inertia is ignored.
#include <string>
#include <vector>

#include "minorctl/core/spatial/serial_chain.hpp"
#include "minorctl/core/types.hpp"

namespace minorctl::tools {

struct RigidPose {
  Mat<double, 3, 3> R = Mat<double, 3, 3>::Identity();
  Vec<double, 3> p = Vec<double, 3>::Zero();
  // This pose followed by b (b expressed in this pose's frame).
  RigidPose then(const RigidPose& b) const { return {R * b.R, p + R * b.p}; }
};

struct FlatJoint {
  std::string name;        // the URDF joint
  std::string child_link;  // the URDF link it moves
  RigidPose origin;        // previous joint frame (or the base) -> this joint frame at theta = 0
  Vec<double, 3> axis = Vec<double, 3>::UnitZ();  // unit, in this frame
  double mass_kg = 0;                             // the link, with the links welded to it
  Vec<double, 3> com_m = Vec<double, 3>::Zero();  // in this frame
  Mat<double, 3, 3> inertia_kgm2 = Mat<double, 3, 3>::Zero();  // about the com, axes of this frame
  JointLimits<double> limits{};  // a continuous joint has no position limits (infinite)
  bool continuous = false;
};

struct FlatChain {
  std::vector<FlatJoint> joints;         // the revolute and continuous joints, base to tip
  RigidPose tool;                        // last joint frame -> the tip link's frame
  std::vector<std::string> folded;       // fixed joints folded into the next joint's origin
  std::vector<std::string> tool_joints;  // fixed joints after the last revolute joint
  std::vector<std::string>
      merged_links;  // links on fixed joints whose inertia was added to a moving link
  std::vector<std::string> base_links;  // links welded to the base: their inertia plays no part
};

// Reads the chain from base to tip; false with a one-line message in error (missing file, not a
// URDF, unknown link, tip not below base, a joint minorctl cannot model).
bool read_urdf_chain(const std::string& path, const std::string& base, const std::string& tip,
                     FlatChain& out, std::string& error);
// The same from the URDF's text; label names it in messages.
bool read_urdf_chain_text(const std::string& text, const std::string& label,
                          const std::string& base, const std::string& tip, FlatChain& out,
                          std::string& error);
// The file's text; false with a message when it is missing or unreadable.
bool read_urdf_text(const std::string& path, std::string& text, std::string& error);

// The chain as the library's constexpr description (the caller checks joints.size() == N).
template <int N>
SerialChain<N, double> to_serial_chain(const FlatChain& flat) {
  SerialChain<N, double> c;
  auto transform = [](const RigidPose& pose) {
    Transform3<double> t;
    for (int r = 0; r < 3; ++r) {
      for (int k = 0; k < 3; ++k) t.R[3 * r + k] = pose.R(r, k);
      t.p[r] = pose.p[r];
    }
    return t;
  };
  for (int i = 0; i < N; ++i) {
    const FlatJoint& f = flat.joints[i];
    auto& j = c.joints[i];
    j.origin = transform(f.origin);
    j.axis = {f.axis.x(), f.axis.y(), f.axis.z()};
    j.link.mass_kg = f.mass_kg;
    j.link.com_m = {f.com_m.x(), f.com_m.y(), f.com_m.z()};
    const auto& I = f.inertia_kgm2;
    j.link.inertia_kgm2 = {I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)};
    j.limits = f.limits;
  }
  c.tool = transform(flat.tool);
  return c;  // gravity: the library's default, 9.81 m/s^2 along -z of the base (URDF has none)
}

}  // namespace minorctl::tools
