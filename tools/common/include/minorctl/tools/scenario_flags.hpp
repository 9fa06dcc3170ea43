#pragma once
// The scenario and gain flags shared by minorctl-sim and minorctl-ctrl (GNU style, CLI11).
// Defaults reproduce the paper's experiment (Sec. 4).
#include <CLI/CLI.hpp>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "minorctl/core/experiment.hpp"

namespace minorctl::tools {

struct ScenarioFlags {
  double gravity_mps2 = 9.81;
  double kappa = 0.001;
  double kp_per_s2 = 400;
  double kv_per_s = 40;
  double dt_s = 0.002;
  double duration_s = 3.0;
  std::vector<double> q0_deg{140, -50, -10};
  std::vector<double> accel_mps2{1.4, -1.1};
  double clik_per_s = 0;
  double torque_limit_Nm = 0;  // 0: no limit

  // with_dt = false leaves out --dt (minorctl-ctrl takes the period from --rate).
  void add_to(CLI::App& app, bool with_dt = true) {
    app.add_option("--gravity", gravity_mps2, "gravity along -y in m/s^2 (0: horizontal arm)")
        ->capture_default_str()->check(CLI::Range(0.0, 100.0));
    app.add_option("--kappa", kappa, "null-space gain of Eq. (6)")->capture_default_str()->check(CLI::Range(0.0, 1e3));
    app.add_option("--kp", kp_per_s2, "position gain K_p = K'_p in s^-2")->capture_default_str()->check(CLI::Range(0.0, 1e6));
    app.add_option("--kv", kv_per_s, "velocity gain K_v = K'_v in s^-1")->capture_default_str()->check(CLI::Range(0.0, 1e4));
    if (with_dt) app.add_option("--dt", dt_s, "sampling period in s")->capture_default_str()->check(CLI::Range(1e-5, 0.1));
    app.add_option("--duration", duration_s, "trajectory duration T in s")->capture_default_str()->check(CLI::Range(1e-3, 3600.0));
    app.add_option("--q0", q0_deg, "initial joint angles in degrees, comma separated (3 values)")
        ->delimiter(',')->expected(3)->capture_default_str();
    app.add_option("--accel", accel_mps2, "tangential acceleration over the first half in m/s^2 (x,y)")
        ->delimiter(',')->expected(2)->capture_default_str();
    app.add_option("--clik", clik_per_s, "closed-loop task correction gain of the proposed law in s^-1 (0: off, as the paper)")
        ->capture_default_str()->check(CLI::Range(0.0, 1e4));
    app.add_option("--torque-limit", torque_limit_Nm, "per-joint torque limit in N m (0: none, as the paper)")
        ->capture_default_str()->check(CLI::Range(0.0, 1e6));
  }

  // The scenario; false (with a message) on values the flags' own checks cannot catch.
  bool build(Scenario<double, 3>& sc, std::string& error) const {
    const std::pair<const char*, double> scalars[] = {
        {"--gravity", gravity_mps2}, {"--kappa", kappa}, {"--kp", kp_per_s2}, {"--kv", kv_per_s},
        {"--dt", dt_s}, {"--duration", duration_s}, {"--clik", clik_per_s}, {"--torque-limit", torque_limit_Nm}};
    for (const auto& [name, v] : scalars) {
      if (!std::isfinite(v)) { error = std::string(name) + ": value must be finite"; return false; }
    }
    for (double v : q0_deg) {
      if (!std::isfinite(v)) { error = "--q0: angles must be finite"; return false; }
    }
    for (double v : accel_mps2) {
      if (!std::isfinite(v)) { error = "--accel: values must be finite"; return false; }
    }
    sc = paper_scenario<double>(gravity_mps2);
    const double deg = M_PI / 180.0;
    sc.q0_rad = Vec<double, 3>(q0_deg[0] * deg, q0_deg[1] * deg, q0_deg[2] * deg);
    sc.accel_mps2 = Vec<double, 2>(accel_mps2[0], accel_mps2[1]);
    sc.duration_s = duration_s;
    sc.law.period_s = dt_s;
    sc.law.kappa = kappa;
    sc.law.task = {kp_per_s2, kv_per_s};
    sc.law.joint = {kp_per_s2, kv_per_s};
    sc.law.clik_gain_per_s = clik_per_s;
    if (torque_limit_Nm > 0) {
      sc.law.limit_torque = true;
      sc.law.torque_limit_Nm.setConstant(torque_limit_Nm);
    }
    return true;
  }
};

}  // namespace minorctl::tools
