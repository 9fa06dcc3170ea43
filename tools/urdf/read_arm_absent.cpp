// read_arm.hpp in a build without urdfdom: --urdf says what is missing.
#include "minorctl/urdf/read_arm.hpp"

namespace minorctl::tools {

bool read_urdf_arm(ArmChoice& choice, std::string& error) {
  if (!choice.from_urdf()) return true;
  error = "--urdf: this build reads no URDF (it needs liburdfdom-dev: tools/scripts/deps.sh)";
  return false;
}

}  // namespace minorctl::tools
