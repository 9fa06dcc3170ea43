// minorctl-sim: runs the control laws against the simulated arm offline and writes the results.
// Defaults reproduce the paper's experiment (Sec. 4). Exit status: 0 done, 1 a run stopped on a
// fault (diverged), 2 bad flags or values.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "minorctl/minorctl.hpp"
#include "minorctl/tools/run_log.hpp"
#include "minorctl/tools/scenario_flags.hpp"

namespace {

using namespace minorctl;
using tools::RunRow;
using tools::RunSummary;

constexpr int kN = 3;

struct RunResult {
  RunSummary<kN> summary;
  bool faulted = false;
  double fault_t_s = 0;
  StepStatus fault_status = StepStatus::kOk;
};

RunResult run_one(const Scenario<double, kN>& sc, Method method, std::FILE* csv) {
  RunResult res;
  if (csv) std::fprintf(csv, "%s\n", tools::csv_header<kN>().c_str());
  simulate(sc, method, [&](const Sample<double, kN>& s) {
    RunRow<kN> row;
    row.t_s = s.t_s;
    row.q_rad = s.state.q_rad;
    row.dq_radps = s.state.dq_radps;
    row.tau_Nm = s.output.torque_Nm;
    const auto J = sc.arm.jacobian(s.state.q_rad);
    row.minors = minors(J);
    row.measure = minor_measure<double, RunRow<kN>::kMinors>(row.minors);
    row.task_err_m = (s.input.target.position_m - sc.arm.forward_kinematics(s.state.q_rad)).norm();
    row.status = s.output.status;
    res.summary.add(row);
    if (csv) std::fprintf(csv, "%s\n", tools::csv_row(row).c_str());
    if (is_fault(s.output.status)) {
      res.faulted = true;
      res.fault_t_s = s.t_s;
      res.fault_status = s.output.status;
    }
    return true;
  });
  return res;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"minorctl-sim: the paper's experiment offline (Sec. 4 of the paper)", "minorctl-sim"};
  std::string method_name = "all";
  std::string csv_dir;
  bool summary = false;
  tools::ScenarioFlags flags;
  app.add_option("--method", method_name, "proposed|khatib|hollerbach-suh|rdc|all")->capture_default_str();
  flags.add_to(app);
  app.add_option("--csv", csv_dir, "write DIR/<method>.csv");
  app.add_flag("--summary", summary, "print the summary table on stdout");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::printf("%s", app.help().c_str());
    return 0;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "minorctl-sim: error: %s (see --help)\n", e.what());
    return 2;
  }

  std::vector<Method> methods;
  if (method_name == "all") {
    methods.assign(std::begin(kAllMethods), std::end(kAllMethods));
  } else {
    Method m;
    if (!parse_method(method_name, m)) {
      std::fprintf(stderr, "minorctl-sim: error: --method: unknown method '%s' (proposed|khatib|hollerbach-suh|rdc|all)\n",
                   method_name.c_str());
      return 2;
    }
    methods.push_back(m);
  }
  Scenario<double, kN> sc;
  std::string error;
  if (!flags.build(sc, error)) {
    std::fprintf(stderr, "minorctl-sim: error: %s\n", error.c_str());
    return 2;
  }
  if (!csv_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(csv_dir, ec);
    if (ec) {
      std::fprintf(stderr, "minorctl-sim: error: --csv: cannot create '%s': %s\n", csv_dir.c_str(), ec.message().c_str());
      return 2;
    }
  }

  int exit_status = 0;
  std::vector<std::pair<std::string, RunSummary<kN>>> table;
  for (Method m : methods) {
    std::FILE* csv = nullptr;
    std::string path;
    if (!csv_dir.empty()) {
      path = (std::filesystem::path(csv_dir) / (std::string(to_string(m)) + ".csv")).string();
      csv = std::fopen(path.c_str(), "w");
      if (!csv) {
        std::fprintf(stderr, "minorctl-sim: error: cannot write '%s'\n", path.c_str());
        return 2;
      }
    }
    const RunResult r = run_one(sc, m, csv);
    if (csv) std::fclose(csv);
    if (r.faulted) {
      std::fprintf(stderr, "minorctl-sim: %s: stopped at t = %.3f s: %s (the torque diverged); %d samples written\n",
                   to_string(m), r.fault_t_s, to_string(r.fault_status), r.summary.samples);
      exit_status = 1;
    }
    table.emplace_back(to_string(m), r.summary);
  }
  if (summary) std::printf("%s", tools::summary_table<kN>(table).c_str());
  return exit_status;
}
