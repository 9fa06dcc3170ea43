// Reads a URDF chain with urdfdom (urdf_chain.hpp) and writes it for MuJoCo (mjcf.hpp).
#include "minorctl/urdf/urdf_chain.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "minorctl/tools/body_inertia.hpp"
#include "minorctl/urdf/mjcf.hpp"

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

using BodyInertia = tools::BodyInertia;

// The link's inertial in the link frame: URDF gives the com frame's pose; a rotated com frame
// turns the inertia into the link axes, I_link = R I R^T.
BodyInertia link_inertia(const urdf::Link& link) {
  BodyInertia b;
  // A massless link carries no inertia (check_link): MuJoCo's model gets no inertial for it.
  if (!link.inertial || !(link.inertial->mass > 0)) return b;
  const urdf::Inertial& in = *link.inertial;
  const RigidPose o = pose_of(in.origin);
  M3 I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  b.mass_kg = in.mass;
  b.com_m = o.p;
  b.inertia_kgm2 = o.R * I * o.R.transpose();
  return b;
}

// A link's inertial as the file gives it, before any folding, so the message names the link the
// user wrote: a mass that is NaN or negative, an inertia that is not finite or, for a link with
// mass, not positive semi-definite. Zero principal moments pass (a thin rod about its own axis, a
// point mass: the paper's links are such rods); a massless link's inertia is ignored (link_inertia).
bool check_link(const urdf::Link& link, std::string& error) {
  if (!link.inertial) return true;
  const urdf::Inertial& in = *link.inertial;
  if (!std::isfinite(in.mass) || in.mass < 0) {
    error = "link " + link.name + ": mass " + std::to_string(in.mass) +
            " kg is not a finite value of at least 0";
    return false;
  }
  M3 I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!I.allFinite()) {
    error = "link " + link.name + ": the inertia has a number that is not finite";
    return false;
  }
  if (!(in.mass > 0)) return true;
  const V3 moments = Eigen::SelfAdjointEigenSolver<M3>(I, Eigen::EigenvaluesOnly).eigenvalues();
  // Rounding in the file's digits may leave a zero moment slightly below 0.
  if (moments.minCoeff() < -1e-9 * std::max(moments.cwiseAbs().maxCoeff(), 1e-300)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%.6g, %.6g, %.6g", moments[0], moments[1], moments[2]);
    error = "link " + link.name +
            ": the inertia is not positive semi-definite (principal moments " + buf + " kg m^2)";
    return false;
  }
  return true;
}

BodyInertia combined(const BodyInertia& a, const BodyInertia& b_local, const RigidPose& pose) {
  return tools::combined(a, b_local, pose.R, pose.p);
}

const char* type_name(int type) {
  switch (type) {
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    default: return "of unknown type";
  }
}

// urdfdom rejects a mass or an inertia that is not a number (a NaN, an inf) without naming the
// link; this names the first link whose inertial has one, or returns "".
std::string link_with_bad_number(const std::string& text) {
  TiXmlDocument doc;
  doc.Parse(text.c_str());
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) return "";
  auto is_number = [](const char* v) {
    if (!v) return true;  // absent: urdfdom says so itself
    char* end = nullptr;
    const double x = std::strtod(v, &end);
    return end != v && *end == '\0' && std::isfinite(x);
  };
  for (const TiXmlElement* link = robot->FirstChildElement("link"); link;
       link = link->NextSiblingElement("link")) {
    const TiXmlElement* in = link->FirstChildElement("inertial");
    if (!in) continue;
    const char* name = link->Attribute("name") ? link->Attribute("name") : "?";
    if (const TiXmlElement* m = in->FirstChildElement("mass");
        m && !is_number(m->Attribute("value")))
      return std::string("link ") + name + ": mass '" + m->Attribute("value") + "' is not a number";
    if (const TiXmlElement* i = in->FirstChildElement("inertia")) {
      for (const char* a : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}) {
        if (!is_number(i->Attribute(a)))
          return std::string("link ") + name + ": inertia " + a + " '" + i->Attribute(a) +
                 "' is not a number";
      }
    }
  }
  return "";
}

// The URDF's tree; false with a one-line message. urdfdom goes on past some errors (an
// unparsable inertial is dropped): any error is fatal here.
bool parse_model(const std::string& text, const std::string& label,
                 urdf::ModelInterfaceSharedPtr& model, std::string& error) {
  FirstError log;
  try {
    model = urdf::parseURDF(text);
  } catch (const std::exception& e) {
    log.first = e.what();
    model.reset();
  }
  if (!model || !log.first.empty()) {
    error = link_with_bad_number(text);
    if (!error.empty()) return false;
    error = "--urdf " + label + ": not a valid URDF" +
            (log.first.empty() ? "" : " (" + log.first + ")");
    std::replace(error.begin(), error.end(), '\n', ' ');
    return false;
  }
  return true;
}

// The joints from base to tip, in that order.
bool path_joints(const urdf::ModelInterface& model, const std::string& label,
                 const std::string& base, const std::string& tip,
                 std::vector<urdf::JointConstSharedPtr>& chain, std::string& error) {
  if (!model.getLink(base)) {
    error = "--base " + base + ": no such link in " + label;
    return false;
  }
  urdf::LinkConstSharedPtr link = model.getLink(tip);
  if (!link) {
    error = "--tip " + tip + ": no such link in " + label;
    return false;
  }
  // Walk up from the tip: a tree has one path to the root.
  chain.clear();
  while (link->name != base) {
    if (!link->parent_joint) {
      error = "--tip " + tip + " is not below --base " + base + " in " + label;
      return false;
    }
    chain.push_back(link->parent_joint);
    link = model.getLink(link->parent_joint->parent_link_name);
  }
  if (chain.empty()) {
    error = "--tip " + tip + " is --base: the chain has no joints";
    return false;
  }
  std::reverse(chain.begin(), chain.end());
  return true;
}

bool flatten(const urdf::ModelInterface& model, const std::vector<urdf::JointConstSharedPtr>& chain,
             FlatChain& out, std::string& error);

}  // namespace

bool read_urdf_text(const std::string& path, std::string& text, std::string& error) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    error = "--urdf " + path + ": no such file";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream all;
  all << in.rdbuf();
  if (!in) {
    error = "--urdf " + path + ": cannot read it";
    return false;
  }
  text = all.str();
  return true;
}

bool read_urdf_chain(const std::string& path, const std::string& base, const std::string& tip,
                     FlatChain& out, std::string& error) {
  std::string text;
  return read_urdf_text(path, text, error) &&
         read_urdf_chain_text(text, path, base, tip, out, error);
}

bool read_urdf_chain_text(const std::string& text, const std::string& label,
                          const std::string& base, const std::string& tip, FlatChain& out,
                          std::string& error) {
  urdf::ModelInterfaceSharedPtr model;
  std::vector<urdf::JointConstSharedPtr> chain;
  return parse_model(text, label, model, error) &&
         path_joints(*model, label, base, tip, chain, error) && flatten(*model, chain, out, error);
}

namespace {

bool flatten(const urdf::ModelInterface& model_ref,
             const std::vector<urdf::JointConstSharedPtr>& chain, FlatChain& out,
             std::string& error) {
  const urdf::ModelInterface* model = &model_ref;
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
    if (!check_link(*child, error)) return false;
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

}  // namespace

namespace {

// Shortest round-trip text of a double: MuJoCo's own writer keeps 6 digits, too few for the 1e-12
// agreement of M(q) (docs/engines.md).
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string vec3(double x, double y, double z) { return num(x) + " " + num(y) + " " + num(z); }

// An inertial for MuJoCo: principal moments and the rotation to them. Given a full tensor,
// MuJoCo's compiler diagonalises it iteratively and loses up to 5e-7 kg m^2 on the Panda.
std::string inertial_element(const BodyInertia& b) {
  const Eigen::SelfAdjointEigenSolver<M3> eig(b.inertia_kgm2);
  M3 V = eig.eigenvectors();
  if (V.determinant() < 0) V.col(2) = -V.col(2);
  const Eigen::Quaterniond q(V);
  // MuJoCo rejects a moving body with a zero principal moment (a thin rod about its own axis, as
  // the paper's links): such a moment becomes 1e-9 of the body's largest, which changes M(q) by no
  // more than that, and not at all where that axis never turns (the planar arm's rods).
  const V3 d = eig.eigenvalues().cwiseMax(1e-9 * eig.eigenvalues().maxCoeff());
  return "<inertial pos=\"" + vec3(b.com_m.x(), b.com_m.y(), b.com_m.z()) + "\" quat=\"" +
         num(q.w()) + " " + vec3(q.x(), q.y(), q.z()) + "\" mass=\"" + num(b.mass_kg) +
         "\" diaginertia=\"" + vec3(d.x(), d.y(), d.z()) + "\"/>";
}

}  // namespace

bool write_mjcf(const std::string& text, const std::string& label, const std::string& base,
                const std::string& tip, const MjcfOptions& o, std::string& mjcf,
                std::vector<std::string>& joint_names, std::string& error) {
  urdf::ModelInterfaceSharedPtr model;
  std::vector<urdf::JointConstSharedPtr> chain;
  FlatChain flat;  // the same checks as the project's own model of the chain
  if (!parse_model(text, label, model, error) ||
      !path_joints(*model, label, base, tip, chain, error) || !flatten(*model, chain, flat, error))
    return false;
  if (o.joints > 0 && static_cast<int>(flat.joints.size()) != o.joints) {
    error = label + ": " + std::to_string(flat.joints.size()) + " moving joints from " + base +
            " to " + tip + ", the arm has " + std::to_string(o.joints);
    return false;
  }
  joint_names.clear();
  for (const FlatJoint& j : flat.joints) joint_names.push_back(j.name);
  if (!o.mass_scale.empty() && o.mass_scale.size() != flat.joints.size()) {
    error = "the mass scales: one per moving joint (" + std::to_string(flat.joints.size()) +
            "), got " + std::to_string(o.mass_scale.size());
    return false;
  }
  std::ostringstream x;
  x << "<mujoco model=\"minorctl\">\n"
    << "  <compiler angle=\"radian\" inertiafromgeom=\"false\" balanceinertia=\"false\"/>\n"
    << "  <option timestep=\"" << num(o.timestep_s) << "\" integrator=\"RK4\" gravity=\""
    << vec3(o.gravity_mps2[0], o.gravity_mps2[1], o.gravity_mps2[2]) << "\"/>\n"
    << "  <worldbody>\n";
  // One body per link of the path, each inside its parent: the base is the world frame; fixed
  // joints make bodies without a joint (MuJoCo welds them itself, not this project's folding).
  int moving = -1;  // the moving joint the current link is welded to (-1: the base)
  std::string indent = "    ";
  for (const auto& joint : chain) {
    const urdf::LinkConstSharedPtr child = model->getLink(joint->child_link_name);
    const RigidPose origin = pose_of(joint->parent_to_joint_origin_transform);
    const Eigen::Quaterniond q(origin.R);
    x << indent << "<body name=\"" << child->name << "\" pos=\""
      << vec3(origin.p.x(), origin.p.y(), origin.p.z()) << "\" quat=\"" << num(q.w()) << " "
      << vec3(q.x(), q.y(), q.z()) << "\">\n";
    if (joint->type != urdf::Joint::FIXED) {
      ++moving;
      const V3 axis = V3(joint->axis.x, joint->axis.y, joint->axis.z).normalized();
      x << indent << "  <joint name=\"" << joint->name << "\" type=\"hinge\" axis=\""
        << vec3(axis.x(), axis.y(), axis.z()) << "\" limited=\"false\"/>\n";
    }
    BodyInertia b = link_inertia(*child);
    if (moving >= 0 && !o.mass_scale.empty()) {
      b.mass_kg *= o.mass_scale[static_cast<std::size_t>(moving)];
      b.inertia_kgm2 *= o.mass_scale[static_cast<std::size_t>(moving)];
    }
    if (b.mass_kg > 0) x << indent << "  " << inertial_element(b) << "\n";
    indent += "  ";
  }
  if (o.payload_kg > 0) {
    BodyInertia p;
    p.mass_kg = o.payload_kg;
    x << indent << "<body name=\"minorctl_payload\" pos=\""
      << vec3(o.payload_offset_m[0], o.payload_offset_m[1], o.payload_offset_m[2]) << "\">\n"
      << indent << "  " << inertial_element(p) << "\n"
      << indent << "</body>\n";
  }
  for (std::size_t i = chain.size(); i-- > 0;) {
    indent.resize(indent.size() - 2);
    x << indent << "</body>\n";
  }
  x << "  </worldbody>\n</mujoco>\n";
  mjcf = x.str();
  return true;
}

}  // namespace minorctl::tools
