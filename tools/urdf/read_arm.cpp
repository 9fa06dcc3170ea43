// read_arm.hpp with urdfdom (urdf_chain.hpp).
#include "minorctl/urdf/read_arm.hpp"

#include "minorctl/core/structural_zeros.hpp"
#include "minorctl/urdf/urdf_chain.hpp"

namespace minorctl::tools {

bool read_urdf_arm(ArmChoice& choice, std::string& error) {
  if (!choice.from_urdf()) return true;
  std::string text;
  FlatChain flat;
  if (!read_urdf_text(choice.urdf, text, error) ||
      !read_urdf_chain_text(text, choice.urdf, choice.base, choice.tip, flat, error))
    return false;
  // The compiled arm types have 7 joints (arms/compiled_arms.hpp): another count is the user's
  // chain, named, not a program that would need a new instantiation.
  if (flat.joints.size() != 7) {
    std::string names;
    for (const FlatJoint& j : flat.joints) names += (names.empty() ? "" : ", ") + j.name;
    error = "--urdf " + choice.urdf + ": " + choice.base + " -> " + choice.tip + " has " +
            std::to_string(flat.joints.size()) + " moving joints" +
            (names.empty() ? "" : " (" + names + ")") +
            ", not 7 (the programs run 7-joint arms from a URDF)";
    return false;
  }
  for (const FlatJoint& j : flat.joints) {
    if (j.limits.q_min_rad > j.limits.q_max_rad) {
      error = "joint " + j.name + ": lower limit " + std::to_string(j.limits.q_min_rad) +
              " above upper " + std::to_string(j.limits.q_max_rad);
      return false;
    }
  }
  choice.chain = to_serial_chain<7>(flat);
  choice.position_mask = find_structural_zeros(SerialArm<7, 3, double>(choice.chain));
  choice.pose_mask = find_structural_zeros(SerialArm<7, 6, double>(choice.chain));
  choice.urdf_text = std::move(text);
  return true;
}

}  // namespace minorctl::tools
