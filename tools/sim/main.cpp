// minorctl-sim: runs the control laws against the simulated arm offline and writes the results.
// Defaults reproduce the paper's experiment (Sec. 4); --arm panda|iiwa14 with --task position|pose
// runs the spatial arms' default scenarios (models/scenarios.hpp); --urdf FILE --base LINK --tip LINK
// runs a 7-joint arm read from a URDF instead (with --q0 and --accel); --study runs the laws over a
// seeded ensemble of tasks instead (study.hpp). --engine mujoco and the model-error flags change
// the plant, never the law's model (docs/engines.md). Exit status: 0 done, 1 a run stopped on a fault
// (diverged; not in a study, where faults are a result), 2 bad flags or values.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "minorctl/tools/arm_choice.hpp"
#include "minorctl/tools/command_line.hpp"
#include "minorctl/urdf/read_arm.hpp"
#include "study.hpp"

int main(int argc, char** argv) {
  using namespace minorctl;
  CLI::App app{
      "minorctl-sim: the paper's experiment offline (Sec. 4 of the paper), and the spatial arms",
      "minorctl-sim"};
  std::string method_name = "all";
  std::string arm_name = "planar3";
  std::string task_name = "position";
  std::string csv_dir;
  bool summary = false;
  tools::ScenarioFlags flags;
  engine::EngineFlags plant;
  app.add_option("--method", method_name, "proposed|khatib|hollerbach-suh|rdc|all")
      ->capture_default_str();
  app.add_option("--arm", arm_name, "planar3 (the paper's 3R) | panda | iiwa14")
      ->capture_default_str();
  app.add_option("--task", task_name,
                 "position (tool point) | pose (position and orientation; spatial arms)")
      ->capture_default_str();
  tools::ArmChoice choice;
  app.add_option(
      "--urdf", choice.urdf,
      "a 7-joint arm from this URDF instead of --arm (with --base, --tip, --q0, --accel)");
  app.add_option("--base", choice.base, "with --urdf: the chain's base link");
  app.add_option("--tip", choice.tip, "with --urdf: the chain's tip link, its frame the tool");
  flags.add_to(app);
  plant.add_to(app);
  app.add_option("--csv", csv_dir, "write DIR/<method>.csv");
  app.add_flag("--summary", summary, "print the summary table on stdout");
  bool bounds = false;
  app.add_flag("--bounds", bounds,
               "check every run against minorctl-ctrl's default supervision bounds (and the arm's "
               "joint limits), print a line per run with the bounds it crossed; exit 4 if one was");
  bool study = false;
  sim::StudyRequest request;
  request.jobs = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  request.kappas = {0, 0.001, 0.01, 0.1, 1};
  request.log_kappas = {0.01, 0.1, 1};
  request.speed_kappas = {0.1, 0.3, 1};
  app.add_flag("--study", study,
               "run the proposed law at every --kappas, --log-kappas and --speed-kappas and the "
               "baselines over a "
               "seeded ensemble of "
               "line tasks; print the tables (and write DIR/study.csv with --csv); --q0, --accel, "
               "--kappa and "
               "--null-space do not apply");
  app.add_option("--tasks", request.tasks,
                 "study: number of tasks (0: the arm's default, 1000 planar, 200 spatial)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  app.add_option("--seed", request.seed, "study: seed of the ensemble")->capture_default_str();
  app.add_option("--jobs", request.jobs, "study: worker threads (the result does not depend on it)")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  app.add_option("--kappas", request.kappas,
                 "study: kappa of the paper's form, comma separated (the first 0: the pairing)")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e3));
  app.add_option("--log-kappas", request.log_kappas,
                 "study: kappa of the log-measure form in 1/s, comma separated")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e3));
  app.add_option("--speed-kappas", request.speed_kappas,
                 "study: kappa of the speed-scaled form, comma separated")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e3));
  if (const auto status = tools::parse_command_line(app, argc, argv, "minorctl-sim"))
    return *status;

  std::vector<Method> methods;
  if (method_name == "all") {
    methods.assign(std::begin(kAllMethods), std::end(kAllMethods));
  } else {
    Method m;
    if (!parse_method(method_name, m)) {
      std::fprintf(stderr,
                   "minorctl-sim: error: --method: unknown method '%s' "
                   "(proposed|khatib|hollerbach-suh|rdc|all)\n",
                   method_name.c_str());
      return 2;
    }
    methods.push_back(m);
  }
  choice.arm = arm_name;
  choice.task = task_name;
  choice.arm_given = app.count("--arm") > 0;
  std::string error;
  if (!choice.build(error) || !tools::read_urdf_arm(choice, error)) {
    std::fprintf(stderr, "minorctl-sim: error: %s\n", error.c_str());
    return 2;
  }
  if (!csv_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(csv_dir, ec);
    if (ec) {
      std::fprintf(stderr, "minorctl-sim: error: --csv: cannot create '%s': %s\n", csv_dir.c_str(),
                   ec.message().c_str());
      return 2;
    }
  }
  if (choice.from_urdf()) {
    if (study) {
      std::fprintf(stderr,
                   "minorctl-sim: error: --study draws its tasks for the shipped arms "
                   "(--arm): not with --urdf\n");
      return 2;
    }
    plant.urdf = {choice.urdf_text, choice.urdf, choice.base, choice.tip};  // for --engine mujoco
  }
  if (study) {
    if (plant.changes_plant()) {
      std::fprintf(stderr,
                   "minorctl-sim: error: --study runs the project's own engine with the nominal "
                   "model: --engine and the model-error flags do not apply\n");
      return 2;
    }
    if (!csv_dir.empty())
      request.csv_path = (std::filesystem::path(csv_dir) / "study.csv").string();
    switch (choice.kind) {
      case tools::ArmKind::kPlanar3: return sim::study_planar3(flags, request);
      case tools::ArmKind::kSerial7Position: return sim::study_serial7<3>(arm_name, flags, request);
      case tools::ArmKind::kSerial7Pose: return sim::study_serial7<6>(arm_name, flags, request);
    }
  }
  const sim::RunOutputs outputs{csv_dir, summary, bounds};
  switch (choice.kind) {
    case tools::ArmKind::kPlanar3: return sim::run_planar3(flags, plant, methods, outputs);
    case tools::ArmKind::kSerial7Position:
      return sim::run_serial7<3>(choice, flags, plant, methods, outputs);
    case tools::ArmKind::kSerial7Pose:
      return sim::run_serial7<6>(choice, flags, plant, methods, outputs);
  }
  return 2;
}
