#pragma once
// A URDF chain as a MuJoCo model (MJCF text), for the plant's second engine (engine/mujoco_arm.hpp).
// Only the links from base to tip, each a body inside its parent, fixed joints as bodies without a
// joint: MuJoCo welds and sums them by its own algorithms, not by this project's folding
// (urdf_chain.hpp). Inertias are written as principal moments with their rotation and every number
// with 17 digits (docs/engines.md says why). No geometry: meshes and collision shapes
// are left out, so a URDF whose meshes are not on this machine loads.
#include <array>
#include <string>
#include <vector>

namespace minorctl::tools {

struct MjcfOptions {
  int joints = 0;  // the moving joints the chain must have (0: any)
  std::array<double, 3> gravity_mps2{0, 0, -9.81};  // in the base frame
  double timestep_s = 0.001;
  // Model error on purpose (engine/model_error.hpp): one scale per moving joint's link (and the
  // links welded to it), empty for none; a point mass at the tip, offset in the tip link's frame.
  std::vector<double> mass_scale;
  double payload_kg = 0;
  std::array<double, 3> payload_offset_m{0, 0, 0};
};

// false with a one-line message (the same as read_urdf_chain_text's for a bad URDF or chain).
// joint_names: the moving joints base to tip, as MuJoCo's model names them.
bool write_mjcf(const std::string& urdf_text, const std::string& label, const std::string& base,
                const std::string& tip, const MjcfOptions& options, std::string& mjcf,
                std::vector<std::string>& joint_names, std::string& error);

}  // namespace minorctl::tools
