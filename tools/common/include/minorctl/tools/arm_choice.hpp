#pragma once
// The arms the host programs know by name, so minorctl-sim, minorctl-ctrl, minorctl-plant and the
// HIL tools pick the same model and the same default scenario from the same flags:
//   --arm planar3   the paper's 3R arm (Sec. 4), task of dimension 2
//   --arm panda     Franka Panda (models/panda.hpp)
//   --arm iiwa14    KUKA LBR iiwa 14 R820 (models/iiwa14.hpp)
//   --task position the tool point (M = 3 on a spatial arm; the planar arm's only task)
//   --task pose     position and orientation (M = 6; spatial arms only)
#include <string>

#include "minorctl/core/experiment.hpp"
#include "minorctl/models/scenarios.hpp"

namespace minorctl::tools {

enum class ArmKind { kPlanar3, kSerial7Position, kSerial7Pose };

struct ArmChoice {
  std::string arm = "planar3";
  std::string task = "position";
  ArmKind kind = ArmKind::kPlanar3;

  // Checks the pair; false with a message on an unknown arm or task, or a pose on the planar arm.
  bool build(std::string& error) {
    if (task != "position" && task != "pose") {
      error = "--task: unknown task '" + task + "' (position|pose)";
      return false;
    }
    if (arm == "planar3") {
      if (task == "pose") {
        error = "--task pose needs a spatial arm (panda|iiwa14)";
        return false;
      }
      kind = ArmKind::kPlanar3;
      return true;
    }
    if (arm != "panda" && arm != "iiwa14") {
      error = "--arm: unknown arm '" + arm + "' (planar3|panda|iiwa14)";
      return false;
    }
    kind = task == "pose" ? ArmKind::kSerial7Pose : ArmKind::kSerial7Position;
    return true;
  }
  int joints() const { return kind == ArmKind::kPlanar3 ? 3 : 7; }
};

// The default scenario of a 7-joint arm by name: the Panda's unless `arm` is "iiwa14".
template <int M>
Scenario<SerialArm<7, M, double>> serial7_scenario(const std::string& arm) {
  return arm == "iiwa14" ? models::iiwa14_scenario<M>() : models::panda_scenario<M>();
}

}  // namespace minorctl::tools
