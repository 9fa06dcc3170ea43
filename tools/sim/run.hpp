#pragma once
// One arm's runs of minorctl-sim: every method over the arm's scenario, the CSVs and the summary.
// A template, instantiated once per arm type in its own translation unit (run_planar3.cpp,
// run_serial7_m3.cpp, run_serial7_m6.cpp), so that they compile in parallel and in bounded memory.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "minorctl/arms/compiled_arms.hpp"
#include "minorctl/engine/engine_flags.hpp"
#include "minorctl/minorctl.hpp"
#include "minorctl/models/scenarios.hpp"
#include "minorctl/supervision/supervision_bounds.hpp"
#include "minorctl/tools/arm_choice.hpp"
#include "minorctl/tools/bound_tally.hpp"
#include "minorctl/tools/run_log.hpp"
#include "minorctl/tools/scenario_flags.hpp"

namespace minorctl::sim {

template <ArmModel Arm>
struct RunResult {
  tools::RunSummary<Arm::kJoints, Arm::kTaskDim> summary;
  bool faulted = false;
  double fault_t_s = 0;
  StepStatus fault_status = StepStatus::kOk;
  // The joint range the run covered.
  Vec<double, Arm::kJoints> min_q_rad = Vec<double, Arm::kJoints>::Constant(INFINITY);
  Vec<double, Arm::kJoints> max_q_rad = Vec<double, Arm::kJoints>::Constant(-INFINITY);
  Vec<double, Arm::kJoints> max_abs_dq_radps = Vec<double, Arm::kJoints>::Zero();
  double min_task_scale = 1;  // the limit stage's smallest s (1: the task was always met whole)
  bool diverged = false;      // the plant's arm diverged (the run stopped there)
  std::string crossed;        // with bounds: what the run crossed (tools::BoundTally), "" none
};

// What a run writes: --csv DIR, --summary, --bounds (every run against minorctl-ctrl's default
// supervision bounds and the arm's joint limits, offline: the run goes on, the line says what it
// crossed and the exit status is 4, as an unsupervised minorctl-ctrl run's).
struct RunOutputs {
  std::string csv_dir;
  bool summary = false;
  bool bounds = false;
};

// minorctl-ctrl's default supervision bounds at the scenario's period, tightened to the arm's joint
// limits where the model has them (the spatial arms), as minorctl-ctrl builds them.
template <ArmModel Arm>
SupervisionLimits<double, Arm::kJoints> default_bounds(const Scenario<Arm>& sc) {
  constexpr int N = Arm::kJoints;
  SupervisionLimits<double, N> limits;
  std::string error;
  (void)tools::SupervisionFlags{}.build<N>(sc.law.period_s, limits, error);  // defaults: valid
  if constexpr (requires { sc.arm.chain.joints; }) {
    std::array<JointLimits<double>, static_cast<std::size_t>(N)> model{};
    for (int j = 0; j < N; ++j) model[static_cast<std::size_t>(j)] = sc.arm.chain.joints[j].limits;
    within_joint_limits(limits, model);
  }
  return limits;
}

// One law against `plant`, an engine at the scenario's start (engine::make_engine); the law keeps
// the scenario's nominal model whatever the plant's is.
template <ArmModel Arm>
RunResult<Arm> run_one(const Scenario<Arm>& sc, Method method,
                       engine::PlantEngine<Arm::kJoints>& plant, std::FILE* csv,
                       const SupervisionLimits<double, Arm::kJoints>* bounds = nullptr) {
  constexpr int N = Arm::kJoints;
  constexpr int M = Arm::kTaskDim;
  RunResult<Arm> res;
  res.summary.mask = sc.arm.minor_mask();
  if (csv) std::fprintf(csv, "%s\n", tools::csv_header<N, M>().c_str());
  typename Arm::Data d;
  std::optional<tools::BoundTally<N>> tally;
  if (bounds) tally.emplace(*bounds);
  const auto step_plant = [&](JointState<Arm>& state, const typename Arm::JointVector& torque_Nm) {
    res.diverged = !plant.step(torque_Nm, 0, sc.law.period_s);
    res.summary.stopped = res.summary.stopped || res.diverged;  // the table must not say ok
    state.q_rad = plant.q_rad();
    state.dq_radps = plant.dq_radps();
    return !res.diverged;
  };
  simulate_with(sc, method, step_plant, [&](const Sample<Arm>& s) {
    const tools::RunRow<N, M> row =
        make_row(sc.arm, d, s.t_s, s.state.q_rad, s.state.dq_radps, s.output.torque_Nm,
                 s.input.target.position_m, s.output.status);
    res.summary.add(row);
    res.min_q_rad = res.min_q_rad.cwiseMin(row.q_rad);
    res.max_q_rad = res.max_q_rad.cwiseMax(row.q_rad);
    res.max_abs_dq_radps = res.max_abs_dq_radps.cwiseMax(row.dq_radps.cwiseAbs());
    res.min_task_scale = std::min(res.min_task_scale, static_cast<double>(s.output.task_scale));
    if (tally) tally->check(row, s.output, sc.law.period_s);
    if (csv) std::fprintf(csv, "%s\n", tools::csv_row(row).c_str());
    res.fault_t_s = s.t_s;
    if (is_fault(s.output.status)) {
      res.faulted = true;
      res.fault_status = s.output.status;
    }
    return true;
  });
  if (tally) res.crossed = tally->crossed(sc.law.period_s);
  return res;
}

// The same against the project's own engine with the nominal model (the study's runs).
template <ArmModel Arm>
RunResult<Arm> run_one(const Scenario<Arm>& sc, Method method, std::FILE* csv) {
  JointState<Arm> start;
  start.q_rad = sc.q0_rad;
  start.dq_radps = sc.dq0_radps;
  engine::OwnEngine<Arm> plant(sc.arm, start, {});
  return run_one(sc, method, plant, csv);
}

// Runs every method on one arm's scenario; prints the summary; the exit status.
template <ArmModel Arm>
int run_all(Scenario<Arm> sc, const tools::ScenarioFlags& flags,
            const engine::EngineFlags& plant_flags, const std::vector<Method>& methods,
            const RunOutputs& outputs, const char* arm_name) {
  const std::string& csv_dir = outputs.csv_dir;
  const bool summary = outputs.summary;
  constexpr int N = Arm::kJoints;
  constexpr int M = Arm::kTaskDim;
  std::string error;
  if (!flags.build(sc, error)) {
    std::fprintf(stderr, "minorctl-sim: error: %s\n", error.c_str());
    return 2;
  }
  // The plant of every run: the scenario's arm and start, the flags' engine and model error.
  JointState<Arm> start;
  start.q_rad = sc.q0_rad;
  start.dq_radps = sc.dq0_radps;
  const auto make_plant = [&](std::string& why) {
    return engine::make_engine(plant_flags, arm_name, sc.arm, start, sc.law.period_s, why);
  };
  if (!make_plant(error)) {  // checked before any run or file
    std::fprintf(stderr, "minorctl-sim: error: %s\n", error.c_str());
    return 2;
  }
  if constexpr (M != 2) {
    // The arm's limits beside the runs, for the plots and tables (the model is their one source).
    if (!csv_dir.empty()) {
      const std::string path = (std::filesystem::path(csv_dir) / "limits.csv").string();
      std::FILE* f = std::fopen(path.c_str(), "w");
      if (!f) {
        std::fprintf(stderr, "minorctl-sim: error: cannot write '%s'\n", path.c_str());
        return 2;
      }
      std::fprintf(f, "joint,q_min,q_max,dq_max,tau_max\n");
      for (int j = 0; j < N; ++j) {
        const auto& l = sc.arm.chain.joints[j].limits;
        std::fprintf(f, "%d,%.9g,%.9g,%.9g,%.9g\n", j + 1, l.q_min_rad, l.q_max_rad, l.dq_max_radps,
                     l.torque_max_Nm);
      }
      std::fclose(f);
    }
  }
  int exit_status = 0;
  const SupervisionLimits<double, N> bounds = default_bounds(sc);  // --bounds
  std::vector<std::pair<std::string, tools::RunSummary<N, M>>> table;
  std::vector<std::pair<std::string, std::string>> crossed;  // --bounds
  for (Method m : methods) {
    std::FILE* csv = nullptr;
    if (!csv_dir.empty()) {
      const std::string path =
          (std::filesystem::path(csv_dir) / (std::string(to_string(m)) + ".csv")).string();
      csv = std::fopen(path.c_str(), "w");
      if (!csv) {
        std::fprintf(stderr, "minorctl-sim: error: cannot write '%s'\n", path.c_str());
        return 2;
      }
    }
    const auto plant = make_plant(error);
    const RunResult<Arm> r = run_one(sc, m, *plant, csv, outputs.bounds ? &bounds : nullptr);
    if (csv) std::fclose(csv);
    if (r.diverged) {
      std::fprintf(stderr,
                   "minorctl-sim: %s: stopped at t = %.3f s: the plant's arm diverged (%s engine); "
                   "%d samples written\n",
                   to_string(m), r.fault_t_s, plant->name(), r.summary.samples);
      exit_status = 1;
    } else if (r.faulted) {
      std::fprintf(
          stderr,
          "minorctl-sim: %s: stopped at t = %.3f s: %s (the torque diverged); %d samples written\n",
          to_string(m), r.fault_t_s, to_string(r.fault_status), r.summary.samples);
      exit_status = 1;
    }
    table.emplace_back(to_string(m), r.summary);
    if (outputs.bounds) crossed.emplace_back(to_string(m), r.crossed);
  }
  if (summary) {
    const auto& mask = sc.arm.minor_mask();
    if (mask.kept_count() < mask.kCount) {
      std::string left_out;
      for (int c = 0; c < mask.kCount; ++c) {
        if (!mask.kept[c]) left_out += (left_out.empty() ? "" : " ") + tools::minor_name<N, M>(c);
      }
      std::printf("%s: %d of %d minors left out (zero by structure): %s\n", arm_name,
                  mask.kCount - mask.kept_count(), mask.kCount, left_out.c_str());
    }
    std::printf("%s", tools::summary_table<N, M>(table).c_str());
    if constexpr (M != 2) {
      // Peak |tau_j| as a percentage of the joint's torque limit (the laws do not clamp unless
      // --torque-limit is given); above 100 the run asks more than the motor can give.
      std::printf("%-15s", "peak|tau_j|/limit [%]");
      for (int j = 1; j <= N; ++j) std::printf(" %7s", ("j" + std::to_string(j)).c_str());
      std::printf("\n");
      for (const auto& [name, s] : table) {
        std::printf("%-21s", name.c_str());
        for (int j = 0; j < N; ++j) {
          const double percent =
              100.0 * s.peak_abs_tau_Nm[j] / sc.arm.chain.joints[j].limits.torque_max_Nm;
          std::printf(percent < 1e6 ? " %7.0f" : " %7.0e", percent);
        }
        std::printf("\n");
      }
    }
  }
  for (const auto& [name, what] : crossed) {
    std::printf("bounds: %s: %s\n", name.c_str(), what.empty() ? "every bound held" : what.c_str());
    if (!what.empty() && exit_status == 0) exit_status = 4;
  }
  return exit_status;
}

struct StudyRequest;  // study.hpp: --study and its flags

// The entry points, one per arm type. The Panda and the iiwa 14 are both SerialArm<7, M>: one
// translation unit per task dimension (run_serial7_m3.cpp: M = 3 position, run_serial7_m6.cpp:
// M = 6 pose) instantiates the templates of run_serial7.hpp once for both, `arm` choosing the
// scenario (--arm panda or iiwa14, or a --urdf arm).
int run_planar3(const tools::ScenarioFlags& flags, const engine::EngineFlags& plant,
                const std::vector<Method>& methods, const RunOutputs& outputs);
template <int M>
int run_serial7(const tools::ArmChoice& arm, const tools::ScenarioFlags& flags,
                const engine::EngineFlags& plant, const std::vector<Method>& methods,
                const RunOutputs& outputs);
// minorctl-sim --study on each arm type (study.hpp).
int study_planar3(const tools::ScenarioFlags& flags, const StudyRequest& request);
template <int M>
int study_serial7(const std::string& arm, const tools::ScenarioFlags& flags,
                  const StudyRequest& request);
extern template int run_serial7<3>(const tools::ArmChoice&, const tools::ScenarioFlags&,
                                   const engine::EngineFlags&, const std::vector<Method>&,
                                   const RunOutputs&);
extern template int run_serial7<6>(const tools::ArmChoice&, const tools::ScenarioFlags&,
                                   const engine::EngineFlags&, const std::vector<Method>&,
                                   const RunOutputs&);
extern template int study_serial7<3>(const std::string&, const tools::ScenarioFlags&,
                                     const StudyRequest&);
extern template int study_serial7<6>(const std::string&, const tools::ScenarioFlags&,
                                     const StudyRequest&);

}  // namespace minorctl::sim
