// minorctl-model: the URDF route to a model (issue 9). Three modes:
//   --header OUT   a URDF chain -> a model header like lib/include/minorctl/models/*.hpp, with the
//                  minors that are zero by structure left out (find_structural_zeros);
//   --eval         a model's FK, J, M, N, G and minors at one state, as JSON;
//   --minors       the table of a model's minors: kept or left out, largest ratio seen.
// The model is a shipped one (--arm) or a URDF chain (--urdf --base --tip). A SerialArm's N is a
// compile-time dimension, so a URDF chain is dispatched at run time over N = 4..8.
// Exit status: 0 done, 2 bad flags, values or input files (one line on stderr).
#include <CLI/CLI.hpp>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>

#include "minorctl/core/planar_arm.hpp"
#include "minorctl/core/spatial/serial_arm.hpp"
#include "minorctl/core/structural_zeros.hpp"
#include "minorctl/models/iiwa14.hpp"
#include "minorctl/models/panda.hpp"
#include "minorctl/tools/command_line.hpp"
#include "minorctl/urdf/urdf_chain.hpp"
#include "model_header.hpp"
#include "model_report.hpp"

namespace {

using namespace minorctl;
using tools::FlatChain;

constexpr int kMinJoints = 4;  // the instantiated chain lengths
constexpr int kMaxJoints = 8;

int fail(const std::string& message) {
  std::fprintf(stderr, "minorctl-model: error: %s\n", message.c_str());
  return 2;
}

// "a,b,c" -> exactly N finite numbers.
template <int N>
bool parse_joint_values(const std::string& flag, const std::string& text, Vec<double, N>& out,
                        std::string& error) {
  int k = 0;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(',', start);
    const std::string item =
        text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    const char* begin = item.c_str();
    char* stop = nullptr;
    const double v = std::strtod(begin, &stop);
    while (stop && *stop == ' ') ++stop;
    if (item.empty() || stop == begin || *stop != '\0' || !std::isfinite(v)) {
      error = flag + ": '" + item + "' is not a finite number";
      return false;
    }
    if (k < N) out[k] = v;
    ++k;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  if (k != N) {
    error = flag + ": the arm has " + std::to_string(N) + " joints, got " + std::to_string(k) +
            " values";
    return false;
  }
  return true;
}

bool is_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char ch : s) {
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_')) return false;
  }
  return true;
}

// f(std::integral_constant<int, N>{}) for the chain's N.
template <typename F>
int with_joint_count(int n, F&& f) {
  switch (n) {
    case 4: return f(std::integral_constant<int, 4>{});
    case 5: return f(std::integral_constant<int, 5>{});
    case 6: return f(std::integral_constant<int, 6>{});
    case 7: return f(std::integral_constant<int, 7>{});
    case 8: return f(std::integral_constant<int, 8>{});
    default: return fail("unsupported joint count " + std::to_string(n));
  }
}

struct Flags {
  std::string urdf, base, tip, name, header, arm, task = "position", q, dq;
  bool eval = false;
  bool minors = false;
};

// --header: the URDF chain's model header.
template <int N>
int write_header(const Flags& flags, const FlatChain& flat) {
  const SerialChain<N, double> chain = tools::to_serial_chain<N>(flat);
  const StructuralZeroOptions opt{};
  const SerialArm<N, 3> position_arm(chain);
  const auto position_mask = find_structural_zeros(position_arm, opt);
  const tools::MaskCode position =
      tools::mask_code<N, 3>(position_mask, largest_minor_ratios(position_arm, opt));
  std::optional<tools::MaskCode> pose;
  std::string summary =
      "M = 3: " + std::to_string(position_mask.kCount - position_mask.kept_count()) + " of " +
      std::to_string(position_mask.kCount) + " minors left out";
  if constexpr (N > 6) {
    const SerialArm<N, 6> pose_arm(chain);
    const auto pose_mask = find_structural_zeros(pose_arm, opt);
    pose = tools::mask_code<N, 6>(pose_mask, largest_minor_ratios(pose_arm, opt));
    summary += ", M = 6: " + std::to_string(pose_mask.kCount - pose_mask.kept_count()) + " of " +
               std::to_string(pose_mask.kCount);
  }
  tools::HeaderSource src;
  src.name = flags.name;
  src.urdf_file =
      std::filesystem::path(flags.urdf).filename().string();  // no directories of this machine
  src.base = flags.base;
  src.tip = flags.tip;
  for (const auto& j : flat.joints) {
    src.joint_names.push_back(j.name);
    src.child_links.push_back(j.child_link);
  }
  src.folded = flat.folded;
  src.tool_joints = flat.tool_joints;
  src.merged_links = flat.merged_links;
  src.base_links = flat.base_links;
  src.poses = opt.poses;
  src.q_lo_rad = opt.q_lo_rad;
  src.q_hi_rad = opt.q_hi_rad;
  src.threshold = opt.ratio_threshold;
  const std::string text = tools::model_header<N>(src, chain, position, pose);
  std::FILE* out = std::fopen(flags.header.c_str(), "w");
  if (!out) return fail("--header " + flags.header + ": cannot write");
  const bool written = std::fwrite(text.data(), 1, text.size(), out) == text.size();
  if (std::fclose(out) != 0 || !written) return fail("--header " + flags.header + ": cannot write");
  std::printf("minorctl-model: wrote %s: %d joints, %s\n", flags.header.c_str(), N,
              summary.c_str());
  return 0;
}

// --eval or --minors on one model.
template <ArmModel Arm>
int report(const Flags& flags, const std::string& arm_name, const Arm& arm) {
  using JointVector = typename Arm::JointVector;
  if (flags.minors) {
    std::printf("%s",
                tools::minors_table(arm_name, flags.task, arm, StructuralZeroOptions{}).c_str());
    return 0;
  }
  std::string error;
  JointVector q = JointVector::Zero(), dq = JointVector::Zero();
  if (!parse_joint_values<Arm::kJoints>("--q", flags.q, q, error)) return fail(error);
  if (!flags.dq.empty() && !parse_joint_values<Arm::kJoints>("--dq", flags.dq, dq, error))
    return fail(error);
  // One key a line, each value compact: readable, and still one JSON object.
  const auto out = tools::evaluate(arm_name, flags.task, arm, q, dq);
  std::string text = "{";
  for (auto it = out.begin(); it != out.end(); ++it) {
    text += (it == out.begin() ? "\n  " : ",\n  ") + nlohmann::ordered_json(it.key()).dump() +
            ": " + it.value().dump();
  }
  std::printf("%s\n}\n", text.c_str());
  return 0;
}

int report_shipped(const Flags& flags) {
  const bool pose = flags.task == "pose";
  if (flags.arm == "planar3") {
    if (pose) return fail("--arm planar3 has only --task position (M = 2)");
    return report(flags, flags.arm,
                  PlanarArm<3>::uniform_rods(1.0, 10.0, 9.81));  // the paper's arm, Sec. 4
  }
  if (flags.arm == "panda") {
    return pose ? report(flags, flags.arm, models::panda<6>())
                : report(flags, flags.arm, models::panda<3>());
  }
  if (flags.arm == "iiwa14") {
    return pose ? report(flags, flags.arm, models::iiwa14<6>())
                : report(flags, flags.arm, models::iiwa14<3>());
  }
  return fail("--arm " + flags.arm + ": unknown arm (planar3, panda, iiwa14)");
}

// A URDF chain, its mask found at run time.
template <int N>
int report_urdf(const Flags& flags, const FlatChain& flat) {
  const SerialChain<N, double> chain = tools::to_serial_chain<N>(flat);
  const std::string name = std::filesystem::path(flags.urdf).filename().string();
  if (flags.task == "pose") {
    if constexpr (N > 6) {
      const SerialArm<N, 6> arm(chain);
      return report(flags, name, SerialArm<N, 6>(chain, find_structural_zeros(arm)));
    } else {
      return fail("--task pose needs more than 6 joints (the chain has " + std::to_string(N) + ")");
    }
  }
  const SerialArm<N, 3> arm(chain);
  return report(flags, name, SerialArm<N, 3>(chain, find_structural_zeros(arm)));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "minorctl-model: model headers from URDF, and a model's kinematics, dynamics and minors",
      "minorctl-model"};
  Flags flags;
  app.add_option("--urdf", flags.urdf, "URDF file (plain URDF: no xacro)");
  app.add_option("--base", flags.base, "base link of the chain (with --urdf)");
  app.add_option("--tip", flags.tip, "tip link: its frame is the tool (with --urdf)");
  app.add_option("--name", flags.name,
                 "C++ name of the generated model: NAME_chain, NAME_minor_mask, NAME");
  app.add_option("--header", flags.header,
                 "write the model header OUT.hpp (needs --urdf --base --tip --name)");
  app.add_option("--arm", flags.arm, "a shipped model: planar3 (the paper's 3R), panda, iiwa14");
  app.add_option("--task", flags.task, "position (M = 3; M = 2 for planar3) or pose (M = 6)")
      ->capture_default_str();
  app.add_flag("--eval", flags.eval,
               "print fk, jacobian, mass_matrix, bias_torque, gravity_torque, minors, "
               "masked and measure at --q [--dq] as JSON");
  app.add_option("--q", flags.q, "joint angles in rad, comma separated (with --eval)");
  app.add_option("--dq", flags.dq,
                 "joint velocities in rad/s, comma separated (with --eval; default 0)");
  app.add_flag("--minors", flags.minors,
               "print every minor: subset (1-based), kept or left out, largest ratio");
  app.footer(
      "Modes (exactly one):\n"
      "  minorctl-model --urdf FILE --base LINK --tip LINK --name NAME --header OUT.hpp\n"
      "  minorctl-model (--arm NAME | --urdf FILE --base LINK --tip LINK) [--task position|pose] "
      "--eval --q a,b,...\n"
      "                 [--dq a,b,...]\n"
      "  minorctl-model (--arm NAME | --urdf FILE --base LINK --tip LINK) [--task position|pose] "
      "--minors\n"
      "A URDF chain has 4 to 8 revolute or continuous joints; fixed joints are folded into the "
      "next joint's\n"
      "origin or the tool frame; prismatic joints are not supported. Gravity: 9.81 m/s^2 along -z "
      "of the base.\n"
      "Exit status: 0 done, 2 bad flags, values or input.");
  if (const auto status = tools::parse_command_line(app, argc, argv, "minorctl-model"))
    return *status;

  const bool header = !flags.header.empty();
  if (int(header) + int(flags.eval) + int(flags.minors) != 1) {
    return fail("choose one of --header OUT, --eval, --minors");
  }
  if (flags.arm.empty() == flags.urdf.empty()) return fail("choose one of --arm NAME, --urdf FILE");
  if (flags.task != "position" && flags.task != "pose")
    return fail("--task " + flags.task + ": position or pose");
  if (flags.eval && flags.q.empty()) return fail("--eval needs --q");
  if (!flags.eval && (!flags.q.empty() || !flags.dq.empty()))
    return fail("--q and --dq go with --eval");
  if (!flags.arm.empty()) {
    if (header) return fail("--header needs --urdf (the shipped models are headers already)");
    if (!flags.base.empty() || !flags.tip.empty() || !flags.name.empty()) {
      return fail("--base, --tip and --name go with --urdf");
    }
    return report_shipped(flags);
  }

  if (flags.base.empty() || flags.tip.empty())
    return fail("--urdf needs --base LINK and --tip LINK");
  if (header && !is_identifier(flags.name)) return fail("--header needs --name, a C++ identifier");
  if (!header && !flags.name.empty()) return fail("--name goes with --header");
  FlatChain flat;
  std::string error;
  if (!tools::read_urdf_chain(flags.urdf, flags.base, flags.tip, flat, error)) return fail(error);
  const int n = static_cast<int>(flat.joints.size());
  if (n < kMinJoints || n > kMaxJoints) {
    return fail(flags.base + " -> " + flags.tip + " has " + std::to_string(n) +
                " revolute joints; minorctl-model builds " + std::to_string(kMinJoints) + " to " +
                std::to_string(kMaxJoints));
  }
  return with_joint_count(n, [&](auto joints) {
    constexpr int N = decltype(joints)::value;
    return header ? write_header<N>(flags, flat) : report_urdf<N>(flags, flat);
  });
}
