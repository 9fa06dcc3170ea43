// Reads a URDF chain with urdfdom (urdf_chain.hpp).
#include "urdf_chain.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <limits>

namespace minorctl::tools {
namespace {

using M3 = Mat<double, 3, 3>;
using V3 = Vec<double, 3>;

// urdfdom reports through console_bridge, several lines per failure; keep the first error so the
// tool can say it in its own one-line message, and print nothing meanwhile.
class FirstError : public console_bridge::OutputHandler {
 public:
  FirstError() : previous_(console_bridge::getOutputHandler()) {
    console_bridge::useOutputHandler(this);
  }
  ~FirstError() override { console_bridge::useOutputHandler(previous_); }
  FirstError(const FirstError&) = delete;
  FirstError& operator=(const FirstError&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first.empty()) first = text;
  }
  std::string first;

 private:
  console_bridge::OutputHandler* previous_;
};

RigidPose pose_of(const urdf::Pose& pose) {
  RigidPose out;
  const auto& q = pose.rotation;
  out.R = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
  out.p = V3(pose.position.x, pose.position.y, pose.position.z);
  return out;
}

struct BodyInertia {
  double mass_kg = 0;
  V3 com_m = V3::Zero();
  M3 inertia_kgm2 = M3::Zero();  // about the com
};

// The link's inertial in the link frame: URDF gives the com frame's pose; a rotated com frame
// turns the inertia into the link axes, I_link = R I R^T.
BodyInertia link_inertia(const urdf::Link& link) {
  BodyInertia b;
  if (!link.inertial) return b;
  const urdf::Inertial& in = *link.inertial;
  const RigidPose o = pose_of(in.origin);
  M3 I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  b.mass_kg = in.mass;
  b.com_m = o.p;
  b.inertia_kgm2 = o.R * I * o.R.transpose();
  return b;
}

// b, given in a frame reached from a's frame by pose, added to a (parallel-axis theorem about
// the common centre of mass).
BodyInertia combined(const BodyInertia& a, const BodyInertia& b_local, const RigidPose& pose) {
  BodyInertia b;
  b.mass_kg = b_local.mass_kg;
  b.com_m = pose.p + pose.R * b_local.com_m;
  b.inertia_kgm2 = pose.R * b_local.inertia_kgm2 * pose.R.transpose();
  const double m = a.mass_kg + b.mass_kg;
  if (!(m > 0)) return a;
  BodyInertia out;
  out.mass_kg = m;
  out.com_m = (a.mass_kg * a.com_m + b.mass_kg * b.com_m) / m;
  auto shifted = [&out](const BodyInertia& x) {
    const V3 d = x.com_m - out.com_m;
    return M3(x.inertia_kgm2 + x.mass_kg * (d.squaredNorm() * M3::Identity() - d * d.transpose()));
  };
  out.inertia_kgm2 = shifted(a) + shifted(b);
  return out;
}

const char* type_name(int type) {
  switch (type) {
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    default: return "of unknown type";
  }
}

}  // namespace

bool read_urdf_chain(const std::string& path, const std::string& base, const std::string& tip,
                     FlatChain& out, std::string& error) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    error = "--urdf " + path + ": no such file";
    return false;
  }
  urdf::ModelInterfaceSharedPtr model;
  {
    FirstError log;
    try {
      model = urdf::parseURDFFile(path);
    } catch (const std::exception& e) {
      log.first = e.what();
      model.reset();
    }
    // urdfdom goes on past some errors (an unparsable inertial is dropped): any error is fatal here.
    if (!model || !log.first.empty()) {
      error = "--urdf " + path + ": not a valid URDF" +
              (log.first.empty() ? "" : " (" + log.first + ")");
      std::replace(error.begin(), error.end(), '\n', ' ');
      return false;
    }
  }
  if (!model->getLink(base)) {
    error = "--base " + base + ": no such link in " + path;
    return false;
  }
  urdf::LinkConstSharedPtr link = model->getLink(tip);
  if (!link) {
    error = "--tip " + tip + ": no such link in " + path;
    return false;
  }
  // Walk up from the tip: a tree has one path to the root.
  std::vector<urdf::JointConstSharedPtr> chain;
  while (link->name != base) {
    if (!link->parent_joint) {
      error = "--tip " + tip + " is not below --base " + base + " in " + path;
      return false;
    }
    chain.push_back(link->parent_joint);
    link = model->getLink(link->parent_joint->parent_link_name);
  }
  if (chain.empty()) {
    error = "--tip " + tip + " is --base: the chain has no joints";
    return false;
  }
  std::reverse(chain.begin(), chain.end());

  out = FlatChain{};
  RigidPose since_moving;   // last joint frame (or the base) -> the current link's frame
  BodyInertia moving_link;  // the last joint's link, with the links welded to it
  auto store_link = [&out, &moving_link]() {
    if (out.joints.empty()) return;
    FlatJoint& j = out.joints.back();
    j.mass_kg = moving_link.mass_kg;
    j.com_m = moving_link.com_m;
    j.inertia_kgm2 = moving_link.inertia_kgm2;
  };
  for (const auto& joint : chain) {
    const RigidPose origin = pose_of(joint->parent_to_joint_origin_transform);
    const urdf::LinkConstSharedPtr child = model->getLink(joint->child_link_name);
    const BodyInertia child_inertia = link_inertia(*child);
    if (joint->type == urdf::Joint::FIXED) {
      since_moving = since_moving.then(origin);
      if (out.joints.empty()) {
        out.base_links.push_back(child->name);
      } else {
        if (child_inertia.mass_kg > 0) {
          moving_link = combined(moving_link, child_inertia, since_moving);
          out.merged_links.push_back(child->name);
        }
      }
      out.tool_joints.push_back(joint->name);  // moved to folded if a revolute joint follows
      continue;
    }
    if (joint->type != urdf::Joint::REVOLUTE && joint->type != urdf::Joint::CONTINUOUS) {
      error = "joint " + joint->name + " is " + type_name(joint->type) +
              ": minorctl models revolute and continuous joints only";
      return false;
    }
    const V3 axis(joint->axis.x, joint->axis.y, joint->axis.z);
    if (!(axis.norm() > 0) || !axis.allFinite()) {
      error = "joint " + joint->name + " has a zero axis";
      return false;
    }
    store_link();
    out.folded.insert(out.folded.end(), out.tool_joints.begin(), out.tool_joints.end());
    out.tool_joints.clear();
    FlatJoint j;
    j.name = joint->name;
    j.child_link = child->name;
    j.origin = since_moving.then(origin);
    j.axis = axis.normalized();
    j.continuous = joint->type == urdf::Joint::CONTINUOUS;
    const double inf = std::numeric_limits<double>::infinity();
    if (joint->limits) {
      const urdf::JointLimits& l = *joint->limits;
      // URDF's continuous joints ignore lower/upper; 0 effort or velocity there means "not given".
      j.limits.q_min_rad = j.continuous ? -inf : l.lower;
      j.limits.q_max_rad = j.continuous ? inf : l.upper;
      j.limits.dq_max_radps = (j.continuous && !(l.velocity > 0)) ? inf : l.velocity;
      j.limits.torque_max_Nm = (j.continuous && !(l.effort > 0)) ? inf : l.effort;
    }
    out.joints.push_back(j);
    since_moving = RigidPose{};
    moving_link = child_inertia;
  }
  store_link();
  out.tool = since_moving;
  // A NaN or a negative mass would reach the generated header; say where it is instead.
  for (const FlatJoint& j : out.joints) {
    const bool finite = j.origin.R.allFinite() && j.origin.p.allFinite() && j.com_m.allFinite() &&
                        j.inertia_kgm2.allFinite() && std::isfinite(j.mass_kg);
    const auto& l = j.limits;
    if (!finite || std::isnan(l.q_min_rad) || std::isnan(l.q_max_rad) ||
        std::isnan(l.dq_max_radps) || std::isnan(l.torque_max_Nm)) {
      error = "joint " + j.name + " or link " + j.child_link + ": a number is not finite";
      return false;
    }
    if (j.mass_kg < 0) {
      error = "link " + j.child_link + ": negative mass";
      return false;
    }
  }
  if (!out.tool.R.allFinite() || !out.tool.p.allFinite()) {
    error = "the fixed joints after " + out.joints.back().name + ": a number is not finite";
    return false;
  }
  return true;
}

}  // namespace minorctl::tools
