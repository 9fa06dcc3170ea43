#pragma once
// The scenario and gain flags shared by minorctl-sim and minorctl-ctrl (GNU style, CLI11).
// Defaults reproduce the paper's experiment (Sec. 4); on a spatial arm (minorctl-sim --arm) the
// start pose and the line default to the arm's scenario (models/scenarios.hpp) unless given; a
// --urdf arm has neither, so both must be given.
#include <CLI/CLI.hpp>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "minorctl/core/experiment.hpp"
#include "minorctl/core/limits/model_limits.hpp"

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
  double torque_limit_Nm = 0;   // 0: no limit
  double minor_epsilon = 1e-6;  // the guard of grad H, in the minors' unit (m^M)
  // The limit stage (docs/theory.md, "Limits inside the law"): model (the arm's own joint range,
  // speed, acceleration and torque limits as hard bounds in the law; the planar arm has none, so
  // the paper's experiment is unchanged) | off.
  std::string limits = "model";
  // ModelLimitOptions (core/limits/model_limits.hpp): the acceleration limit of a joint whose model
  // gives none, and how far inside each range the law keeps.
  double accel_limit_radps2 = ModelLimitOptions<double>{}.default_accel_radps2;
  double limit_margin_rad = ModelLimitOptions<double>{}.range_margin_rad;
  std::string null_space =
      "measure";  // the null-space form of Eq. (6): measure | log-measure | speed-scaled
  CLI::Option* q0_option = nullptr;
  CLI::Option* accel_option = nullptr;

  // with_dt = false leaves out --dt (minorctl-ctrl takes the period from --rate).
  void add_to(CLI::App& app, bool with_dt = true) {
    app.add_option("--gravity", gravity_mps2,
                   "gravity in m/s^2, along -y (planar) or -z (spatial arms); 0: none")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 100.0));
    app.add_option("--kappa", kappa, "null-space gain of Eq. (6)")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1e3));
    app.add_option("--kp", kp_per_s2, "position gain K_p = K'_p in s^-2")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1e6));
    app.add_option("--kv", kv_per_s, "velocity gain K_v = K'_v in s^-1")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1e4));
    if (with_dt)
      app.add_option("--dt", dt_s, "sampling period in s")
          ->capture_default_str()
          ->check(CLI::Range(1e-5, 0.1));
    app.add_option("--duration", duration_s, "trajectory duration T in s")
        ->capture_default_str()
        ->check(CLI::Range(1e-3, 3600.0));
    q0_option = app.add_option("--q0", q0_deg,
                               "initial joint angles in degrees, comma separated (one per joint)")
                    ->delimiter(',')
                    ->expected(1, 16)
                    ->capture_default_str();
    accel_option =
        app.add_option("--accel", accel_mps2,
                       "tool acceleration over the first half in m/s^2 (x,y planar; x,y,z spatial)")
            ->delimiter(',')
            ->expected(1, 16)
            ->capture_default_str();
    app.add_option(
           "--clik", clik_per_s,
           "closed-loop task correction gain of the proposed law in s^-1 (0: off, as the paper)")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1e4));
    app.add_option("--null-space", null_space,
                   "the null-space term of Eq. (6): measure (kappa P grad H, the paper) | "
                   "log-measure (kappa P grad "
                   "log H, kappa in 1/s) | speed-scaled (kappa |J+ dx_d| along P grad H, kappa "
                   "without unit)")
        ->capture_default_str()
        ->check(CLI::IsMember({"measure", "log-measure", "speed-scaled"}));
    app.add_option(
           "--minor-epsilon", minor_epsilon,
           "guard of the minor-measure gradient in the minors' unit (m^M): |Delta| is taken as "
           "sqrt(Delta^2 + eps^2) in the gradient")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1e3));
    app.add_option("--torque-limit", torque_limit_Nm,
                   "per-joint torque limit in N m (0: none, as the paper)")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1e6));
    app.add_option("--limits", limits,
                   "joint limits inside the law: model (the arm's range, speed, acceleration and "
                   "torque limits as hard bounds; the planar arm has none) | off")
        ->capture_default_str()
        ->check(CLI::IsMember({"model", "off"}));
    app.add_option("--accel-limit", accel_limit_radps2,
                   "with --limits model: the acceleration limit in rad/s^2 of a joint whose model "
                   "gives none")
        ->capture_default_str()
        ->check(CLI::Range(1e-3, 1e6));
    app.add_option("--limit-margin", limit_margin_rad,
                   "with --limits model: how far inside each joint's range the law keeps, in rad "
                   "(the supervisor watches the range itself)")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1.0));
  }

  // The scenario; false (with a message) on values the flags' own checks cannot catch. sc holds
  // the arm's default scenario on entry (paper_scenario for the planar arm).
  template <ArmModel Arm>
  bool build(Scenario<Arm>& sc, std::string& error) const {
    constexpr int N = Arm::kJoints;
    constexpr bool kPlanar = Arm::kTaskDim == 2;
    constexpr int kLine = kPlanar ? 2 : 3;  // the line's coordinates
    const std::pair<const char*, double> scalars[] = {{"--gravity", gravity_mps2},
                                                      {"--kappa", kappa},
                                                      {"--kp", kp_per_s2},
                                                      {"--kv", kv_per_s},
                                                      {"--dt", dt_s},
                                                      {"--duration", duration_s},
                                                      {"--clik", clik_per_s},
                                                      {"--torque-limit", torque_limit_Nm},
                                                      {"--minor-epsilon", minor_epsilon},
                                                      {"--accel-limit", accel_limit_radps2},
                                                      {"--limit-margin", limit_margin_rad}};
    for (const auto& [name, v] : scalars) {
      if (!std::isfinite(v)) {
        error = std::string(name) + ": value must be finite";
        return false;
      }
    }
    for (double v : q0_deg) {
      if (!std::isfinite(v)) {
        error = "--q0: angles must be finite";
        return false;
      }
    }
    for (double v : accel_mps2) {
      if (!std::isfinite(v)) {
        error = "--accel: values must be finite";
        return false;
      }
    }
    const bool q0_given = kPlanar || (q0_option != nullptr && q0_option->count() > 0);
    const bool accel_given = kPlanar || (accel_option != nullptr && accel_option->count() > 0);
    // An arm without a default start or line (NaN: a --urdf arm) needs them from the flags.
    const bool need_q0 = !q0_given && !sc.q0_rad.allFinite();
    const bool need_accel = !accel_given && !sc.accel_mps2.allFinite();
    if (need_q0 || need_accel) {
      error = std::string("the arm has no default ") +
              (need_q0 && need_accel ? "start pose and line: give --q0 and --accel"
               : need_q0             ? "start pose: give --q0"
                                     : "line: give --accel");
      return false;
    }
    if (q0_given && static_cast<int>(q0_deg.size()) != N) {
      error = "--q0: the arm has " + std::to_string(N) + " joints, got " +
              std::to_string(q0_deg.size()) + " angles";
      return false;
    }
    if (accel_given && static_cast<int>(accel_mps2.size()) != kLine) {
      error = "--accel: expected " + std::to_string(kLine) + " values, got " +
              std::to_string(accel_mps2.size());
      return false;
    }
    if constexpr (kPlanar) {
      sc.arm.gravity_mps2 = {0.0, -gravity_mps2};
    } else {
      sc.arm.chain.gravity_mps2 = {0.0, 0.0, -gravity_mps2};
    }
    const double deg = M_PI / 180.0;
    if (q0_given) {
      for (int j = 0; j < N; ++j) sc.q0_rad[j] = q0_deg[static_cast<std::size_t>(j)] * deg;
    }
    if (accel_given) {
      sc.accel_mps2.setZero();
      for (int a = 0; a < kLine; ++a) sc.accel_mps2[a] = accel_mps2[static_cast<std::size_t>(a)];
    }
    sc.duration_s = duration_s;
    sc.law.period_s = dt_s;
    sc.law.kappa = kappa;
    sc.law.null_space = null_space == "log-measure"    ? NullSpaceForm::kLogMeasure
                        : null_space == "speed-scaled" ? NullSpaceForm::kSpeedScaled
                                                       : NullSpaceForm::kMeasure;
    sc.law.task = {kp_per_s2, kv_per_s};
    sc.law.joint = {kp_per_s2, kv_per_s};
    sc.law.clik_gain_per_s = clik_per_s;
    sc.law.minor_epsilon = minor_epsilon;
    if (torque_limit_Nm > 0) {
      sc.law.limit_torque = true;
      sc.law.torque_limit_Nm.setConstant(torque_limit_Nm);
    }
    sc.law.limits = {};
    if constexpr (!kPlanar) {
      if (limits == "model") {
        ModelLimitOptions<double> opt;
        opt.default_accel_radps2 = accel_limit_radps2;
        opt.range_margin_rad = limit_margin_rad;
        sc.law.limits = model_limits(sc.arm.chain, opt);
      }
    }
    return true;
  }
};

}  // namespace minorctl::tools
