#pragma once
// An arm as a URDF chain: the text, what messages call it, the base and tip links. The shipped
// arms' URDFs (models/urdf) are compiled into the programs, so no path of the build machine is
// needed to find them (shipped_urdf.cpp.in).
#include <string>

namespace minorctl::engine {

struct UrdfArm {
  std::string text;
  std::string label;  // "models/urdf/panda.urdf", or the path given with --urdf
  std::string base, tip;
};

// The shipped arm by its --arm name (planar3, panda, iiwa14); false for another name.
bool shipped_urdf(const std::string& arm, UrdfArm& out);

}  // namespace minorctl::engine
