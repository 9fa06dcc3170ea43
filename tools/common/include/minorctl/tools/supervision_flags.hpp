#pragma once
// The supervision flags of minorctl-ctrl (GNU style, CLI11) and the summary line they report. The
// bounds and their defaults are supervision/supervision_bounds.hpp's, which the firmware uses too.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "minorctl/supervision/supervision_bounds.hpp"
#include "minorctl/supervision/supervisor.hpp"

namespace minorctl::tools {

struct SupervisionFlags : SupervisionBounds {
  bool enabled = true;
  std::vector<double> joint_min_deg;  // empty: no range
  std::vector<double> joint_max_deg;

  void add_to(CLI::App& app) {
    app.add_flag("!--no-supervision", enabled,
                 "do not enforce the bounds below: the run is not stopped at them, its status "
                 "reads `unsupervised` and "
                 "its summary names every bound it crossed (exit 4 if one was)");
    app.add_option("--max-task-error", task_error_max_m, "safe stop when |x_d - x| exceeds this, m")
        ->capture_default_str()
        ->check(CLI::Range(1e-9, 1e3));
    app.add_option("--max-orientation-error", orientation_error_max_rad,
                   "pose task (--task pose): safe stop when the orientation error |log(R_d R^T)| "
                   "exceeds this, rad")
        ->capture_default_str()
        ->check(CLI::Range(1e-9, 4.0));
    app.add_option("--max-joint-torque", joint_torque_max_Nm,
                   "safe stop when a commanded |tau_j| exceeds this, N m")
        ->capture_default_str()
        ->check(CLI::Range(1e-9, 1e9));
    app.add_option("--max-joint-velocity", joint_velocity_max_radps,
                   "safe stop when a measured |dq_j| exceeds this, rad/s")
        ->capture_default_str()
        ->check(CLI::Range(1e-9, 1e6));
    app.add_option("--joint-min", joint_min_deg,
                   "lower joint limits in degrees, one per joint (default: none)")
        ->delimiter(',')
        ->expected(1, 16);
    app.add_option("--joint-max", joint_max_deg,
                   "upper joint limits in degrees, one per joint (default: none)")
        ->delimiter(',')
        ->expected(1, 16);
    app.add_option(
           "--max-position-rate", position_rate_max_radps,
           "safe stop when a joint's position changes faster than this between two cycles, rad/s "
           "(0: twice --max-joint-velocity; catches encoder jumps and another node's feedback)")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1e3));
    app.add_option("--max-near-singular", near_singular_max_s,
                   "safe stop when the law damps for longer than this, s")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1e6));
    app.add_option("--max-saturated", saturated_max_s,
                   "safe stop when the law clamps torque for longer than this, s")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1e6));
  }

  // The limits for N joints at the control period; false (with a message) on inconsistent values.
  template <int N>
  bool build(double period_s, SupervisionLimits<double, N>& limits, std::string& error) const {
    // Built with supervision off too: an unsupervised run is measured against them (BoundTally).
    limits = SupervisionLimits<double, N>{};
    for (double v : {task_error_max_m, orientation_error_max_rad, joint_torque_max_Nm,
                     joint_velocity_max_radps, position_rate_max_radps, near_singular_max_s,
                     saturated_max_s}) {
      if (!std::isfinite(v)) {
        error = "supervision bounds must be finite";
        return false;
      }
    }
    const auto range = [&](const std::vector<double>& v, const char* name) {
      if (!v.empty() && static_cast<int>(v.size()) != N) {
        error = std::string(name) + ": the arm has " + std::to_string(N) + " joints, got " +
                std::to_string(v.size()) + " values";
        return false;
      }
      for (double x : v) {
        if (!std::isfinite(x)) {
          error = std::string(name) + ": values must be finite";
          return false;
        }
      }
      return true;
    };
    if (!range(joint_min_deg, "--joint-min") || !range(joint_max_deg, "--joint-max")) return false;
    limits = SupervisionBounds::limits<N>(period_s);
    constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;
    for (int j = 0; j < N; ++j) {
      auto& lim = limits.joints[static_cast<std::size_t>(j)];
      if (!joint_min_deg.empty())
        lim.q_min_rad = joint_min_deg[static_cast<std::size_t>(j)] * kRadPerDeg;
      if (!joint_max_deg.empty())
        lim.q_max_rad = joint_max_deg[static_cast<std::size_t>(j)] * kRadPerDeg;
      if (!(lim.q_min_rad < lim.q_max_rad)) {
        error = "--joint-min/--joint-max: joint " + std::to_string(j + 1) + " has an empty range";
        return false;
      }
    }
    return true;
  }
};

// "joint 2: value 12.3 > bound 10" style text of a breach; t_s is the time of its cycle.
template <typename Scalar>
std::string describe_breach(const BreachInfo<Scalar>& b, double t_s) {
  char buf[200];
  if (b.what == Breach::kNonFinite || b.what == Breach::kLawFault) {
    std::snprintf(buf, sizeof buf, "%s at t = %.3f s", to_string(b.what), t_s);
  } else if (b.joint >= 0) {
    std::snprintf(buf, sizeof buf, "%s: joint %d, %.6g against the bound %.6g, at t = %.3f s",
                  to_string(b.what), b.joint + 1, static_cast<double>(b.value),
                  static_cast<double>(b.bound), t_s);
  } else {
    std::snprintf(buf, sizeof buf, "%s: %.6g against the bound %.6g, at t = %.3f s",
                  to_string(b.what), static_cast<double>(b.value), static_cast<double>(b.bound),
                  t_s);
  }
  return buf;
}

// The summary line: whether every bound held over the whole run, and what the law reported on the
// way. A run cut short by another fault (stopped) is not called a success here either. With
// supervision off, `crossed` names the bounds the run crossed unchecked (BoundTally::crossed()).
template <typename Scalar, int N>
std::string supervision_summary(const Supervisor<Scalar, N>& s, bool enabled, bool stopped,
                                double period_s, const std::string& crossed = "") {
  char buf[400];
  char clamped[64] = "";
  if (s.clamped_cycles() > 0) {
    std::snprintf(clamped, sizeof clamped, ", drive-clamped %lld",
                  static_cast<long long>(s.clamped_cycles()));
  }
  char orientation[64] = "";
  if (s.watched_orientation()) {
    std::snprintf(orientation, sizeof orientation, ", peak orientation error %.4g rad",
                  static_cast<double>(s.peak_orientation_error_rad()));
  }
  const std::string off = crossed.empty() ? "off (bounds not enforced), no bound crossed"
                                          : "off (bounds not enforced), BOUNDS CROSSED";
  const char* verdict = !enabled       ? off.c_str()
                        : s.breached() ? "BOUND CROSSED"
                        : stopped      ? "no bound crossed before the safe stop (see its cause)"
                                       : "every bound held";
  std::snprintf(
      buf, sizeof buf,
      "supervision: %s; %lld cycles checked, near-singular %lld, torque-saturated %lld%s, peak "
      "task error %.4g m%s%s%s\n",
      verdict, static_cast<long long>(s.cycles()), static_cast<long long>(s.near_singular_cycles()),
      static_cast<long long>(s.saturated_cycles()), clamped,
      static_cast<double>(s.peak_task_error_m()), orientation, enabled && s.breached() ? "; " : "",
      enabled && s.breached()
          ? describe_breach(s.breach(), static_cast<double>(s.breach().cycle) * period_s).c_str()
          : "");
  std::string line = buf;
  if (!enabled && !crossed.empty())
    line.insert(line.size() - 1, "; crossed, each at its first time: " + crossed);
  return line;
}

}  // namespace minorctl::tools
