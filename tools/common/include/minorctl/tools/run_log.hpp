#pragma once
// What the host programs write of a closed-loop run (core/run_summary.hpp holds the rows and the
// statistics, which the firmware keeps too): the CSV columns and the summary table. Shared by
// minorctl-sim and minorctl-ctrl so both write the same columns. N joints, M task coordinates
// (2: the planar arm; 3: a spatial arm's tool position; 6: its pose).
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "minorctl/core/combinatorics.hpp"
#include "minorctl/core/run_summary.hpp"

namespace minorctl::tools {

using minorctl::RunRow;
using minorctl::RunSummary;

// "12", "123456": the 1-based joints of minor c.
template <int N, int M>
std::string minor_name(int c) {
  std::string s;
  for (int j : Subsets<N, M>::kAll[c]) s += std::to_string(j + 1);
  return s;
}

// Column names: t, q1..qN, dq1..dqN, tau1..tauN, tau_norm, minor_<joints>..., H, task_err,
// [orient_err], [tool_x..z, j<i>_x..z], status.
template <int N, int M = 2>
std::string csv_header() {
  std::string h = "t";
  for (int j = 1; j <= N; ++j) h += ",q" + std::to_string(j);
  for (int j = 1; j <= N; ++j) h += ",dq" + std::to_string(j);
  for (int j = 1; j <= N; ++j) h += ",tau" + std::to_string(j);
  h += ",tau_norm";
  for (int c = 0; c < binomial(N, M); ++c) h += ",minor_" + minor_name<N, M>(c);
  h += ",H,task_err";
  if constexpr (M == 6) h += ",orient_err";
  if constexpr (RunRow<N, M>::kSpatial) {
    h += ",tool_x,tool_y,tool_z";
    for (int j = 1; j <= N; ++j) {
      for (const char* a : {"_x", "_y", "_z"}) h += ",j" + std::to_string(j) + a;
    }
  }
  h += ",status";
  return h;
}

template <int N, int M>
std::string csv_row(const RunRow<N, M>& r) {
  std::string line;
  char buf[48];
  auto add = [&](double v) {
    std::snprintf(buf, sizeof buf, line.empty() ? "%.9g" : ",%.9g", v);
    line += buf;
  };
  add(r.t_s);
  for (int j = 0; j < N; ++j) add(r.q_rad[j]);
  for (int j = 0; j < N; ++j) add(r.dq_radps[j]);
  for (int j = 0; j < N; ++j) add(r.tau_Nm[j]);
  add(r.tau_Nm.norm());
  for (int c = 0; c < RunRow<N, M>::kMinors; ++c) add(r.minors[c]);
  add(r.measure);
  add(r.task_err_m);
  if constexpr (M == 6) add(r.orient_err_rad);
  if constexpr (RunRow<N, M>::kSpatial) {
    for (int a = 0; a < 3; ++a) add(r.tool_m[a]);
    for (int j = 0; j < N; ++j) {
      for (int a = 0; a < 3; ++a) add(r.joint_m[j][a]);
    }
  }
  line += ",";
  line += to_string(r.status);
  return line;
}

// The status column: `stopped` for a run cut short; `unsupervised` for a controller run whose
// bounds were not enforced (minorctl-ctrl --no-supervision: nothing stopped it off its path, so it
// is never `ok`; its supervision line names the bounds it crossed); else the law's worst status.
template <int N, int M>
std::string run_status(const RunSummary<N, M>& s, bool supervised = true) {
  if (s.stopped) return "stopped";
  if (!supervised) return "unsupervised";
  return to_string(s.worst_status);
}

// The summary table: one line per method. Up to 7 kept minors get a column each; with more, one
// column gives the smallest kept minor reached and which it was. supervised = false: the runs'
// bounds were not enforced (run_status).
template <int N, int M = 2>
std::string summary_table(const std::vector<std::pair<std::string, RunSummary<N, M>>>& runs,
                          bool supervised = true) {
  std::string out;
  char buf[256];
  const MinorMask<N, M> mask = runs.empty() ? MinorMask<N, M>::all() : runs.front().second.mask;
  const bool per_minor = mask.kept_count() <= 7;
  std::snprintf(buf, sizeof buf, "%-15s %10s %10s", "method", "peak|tau|", "rms|tau|");
  out += buf;
  if (per_minor) {
    for (int c = 0; c < binomial(N, M); ++c) {
      if (!mask.kept[c]) continue;
      std::snprintf(buf, sizeof buf, " %9s", ("min|d" + minor_name<N, M>(c) + "|").c_str());
      out += buf;
    }
  } else {
    std::snprintf(buf, sizeof buf, " %10s %7s", "min|kept|", "minor");
    out += buf;
  }
  std::snprintf(buf, sizeof buf, " %6s %11s %11s", "flip", "final_err", "max_err");
  out += buf;
  if constexpr (M == 6) {
    std::snprintf(buf, sizeof buf, " %12s", "max_orient");
    out += buf;
  }
  out += " status\n";
  for (const auto& [name, s] : runs) {
    // A diverging run's torques reach 1e50 and beyond: those in scientific notation.
    std::snprintf(buf, sizeof buf,
                  s.peak_tau_norm_Nm < 1e6 ? "%-15s %10.1f %10.1f" : "%-15s %10.2e %10.2e",
                  name.c_str(), s.peak_tau_norm_Nm, s.rms_tau_norm_Nm());
    out += buf;
    if (per_minor) {
      for (int c = 0; c < RunSummary<N, M>::kMinors; ++c) {
        if (!mask.kept[c]) continue;
        // Spatial minors can be small numbers (m^3, m^3 rad^3): scientific notation there.
        std::snprintf(buf, sizeof buf,
                      (M != 2 && s.smallest_abs_minor[c] < 1e-3) ? " %9.2e" : " %9.4f",
                      s.smallest_abs_minor[c]);
        out += buf;
      }
    } else {
      double v = 0;
      const int c = s.smallest_kept_minor(v);
      std::snprintf(buf, sizeof buf, " %10.3e %7s", v, c < 0 ? "-" : minor_name<N, M>(c).c_str());
      out += buf;
    }
    std::snprintf(buf, sizeof buf, " %6s %9.4f m %9.4f m", s.minor_sign_changed ? "yes" : "no",
                  s.final_task_err_m, s.max_task_err_m);
    out += buf;
    if constexpr (M == 6) {
      std::snprintf(buf, sizeof buf, " %8.4f rad", s.max_orient_err_rad);
      out += buf;
    }
    out += " ";
    out += run_status(s, supervised);
    out += "\n";
  }
  return out;
}

}  // namespace minorctl::tools
