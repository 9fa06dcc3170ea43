#pragma once
// The arms the host programs know by name, so minorctl-sim, minorctl-ctrl, minorctl-plant and the
// HIL tools pick the same model and the same default scenario from the same flags:
//   --arm planar3   the paper's 3R arm (Sec. 4), task of dimension 2
//   --arm panda     Franka Panda (models/panda.hpp)
//   --arm iiwa14    KUKA LBR iiwa 14 R820 (models/iiwa14.hpp)
//   --task position the tool point (M = 3 on a spatial arm; the planar arm's only task)
//   --task pose     position and orientation (M = 6; spatial arms only)
//   --urdf FILE --base LINK --tip LINK   in place of --arm: a 7-joint arm read when the program
//                   starts (minorctl/urdf/read_arm.hpp), run as the same SerialArm<7, M> types
#include <limits>
#include <string>

#include "minorctl/core/experiment.hpp"
#include "minorctl/models/scenarios.hpp"

namespace minorctl::tools {

enum class ArmKind { kPlanar3, kSerial7Position, kSerial7Pose };

struct ArmChoice {
  std::string arm = "planar3";
  std::string task = "position";
  std::string urdf, base, tip;  // --urdf FILE --base LINK --tip LINK
  bool arm_given = false;       // --arm was on the command line (it and --urdf exclude each other)
  ArmKind kind = ArmKind::kPlanar3;
  // The URDF's arm once read (read_urdf_arm): the chain with its limits, the minors zero by its
  // structure for each task, and the file's text for MuJoCo.
  SerialChain<7, double> chain{};
  MinorMask<7, 3> position_mask = MinorMask<7, 3>::all();
  MinorMask<7, 6> pose_mask = MinorMask<7, 6>::all();
  std::string urdf_text;

  // Checks the flags; false with a message on an unknown arm or task, a pose on the planar arm,
  // or an incomplete --urdf.
  bool build(std::string& error) {
    if (task != "position" && task != "pose") {
      error = "--task: unknown task '" + task + "' (position|pose)";
      return false;
    }
    if (!urdf.empty() || !base.empty() || !tip.empty()) {
      if (urdf.empty()) {
        error = "--base and --tip go with --urdf FILE";
        return false;
      }
      if (arm_given) {
        error = "--arm and --urdf: choose one arm";
        return false;
      }
      if (base.empty() || tip.empty()) {
        error = std::string("--urdf needs ") + (base.empty() ? "--base LINK" : "") +
                (base.empty() && tip.empty() ? " and " : "") + (tip.empty() ? "--tip LINK" : "");
        return false;
      }
      kind = task == "pose" ? ArmKind::kSerial7Pose : ArmKind::kSerial7Position;
      return true;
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
  bool from_urdf() const { return !urdf.empty(); }
  // What messages and summaries call the arm: its --arm name or the URDF's path.
  const std::string& name() const { return from_urdf() ? urdf : arm; }
};

// The default scenario of a 7-joint arm by name: the Panda's unless `arm` is "iiwa14".
template <int M>
Scenario<SerialArm<7, M, double>> serial7_scenario(const std::string& arm) {
  return arm == "iiwa14" ? models::iiwa14_scenario<M>() : models::panda_scenario<M>();
}

// The scenario of the chosen 7-joint arm. A URDF's arm has no default start pose or line: they are
// NaN, so ScenarioFlags::build asks for --q0 and --accel (and minorctl-plant for --q0).
template <int M>
Scenario<SerialArm<7, M, double>> serial7_scenario(const ArmChoice& choice) {
  if (!choice.from_urdf()) return serial7_scenario<M>(choice.arm);
  Scenario<SerialArm<7, M, double>> s;
  if constexpr (M == 3) {
    s.arm = SerialArm<7, 3, double>(choice.chain, choice.position_mask);
  } else {
    s.arm = SerialArm<7, 6, double>(choice.chain, choice.pose_mask);
  }
  s.q0_rad.setConstant(std::numeric_limits<double>::quiet_NaN());
  s.accel_mps2.setConstant(std::numeric_limits<double>::quiet_NaN());
  return s;
}

}  // namespace minorctl::tools
