#pragma once
// What the host programs record of a closed-loop run: one CSV row per sample and the summary
// statistics (peak and RMS torque norm, minors, task error). Shared by minorctl-sim and
// minorctl-ctrl so both write the same columns.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "minorctl/core/combinatorics.hpp"
#include "minorctl/core/minors.hpp"
#include "minorctl/core/step_types.hpp"

namespace minorctl::tools {

// One sample of a run, in SI units.
template <int N>
struct RunRow {
  static constexpr int kMinors = binomial(N, 2);
  double t_s = 0;
  Vec<double, N> q_rad = Vec<double, N>::Zero();
  Vec<double, N> dq_radps = Vec<double, N>::Zero();
  Vec<double, N> tau_Nm = Vec<double, N>::Zero();
  Vec<double, kMinors> minors = Vec<double, kMinors>::Zero();
  double measure = 0;     // H of Eq. (7)
  double task_err_m = 0;  // |x_d - x|
  StepStatus status = StepStatus::kOk;
};

// Column names: t, q1..qN, dq1..dqN, tau1..tauN, tau_norm, minor_ij..., H, task_err, status.
template <int N>
std::string csv_header() {
  std::string h = "t";
  for (int j = 1; j <= N; ++j) h += ",q" + std::to_string(j);
  for (int j = 1; j <= N; ++j) h += ",dq" + std::to_string(j);
  for (int j = 1; j <= N; ++j) h += ",tau" + std::to_string(j);
  h += ",tau_norm";
  for (const auto& s : Subsets<N, 2>::kAll) h += ",minor_" + std::to_string(s[0] + 1) + std::to_string(s[1] + 1);
  h += ",H,task_err,status";
  return h;
}

template <int N>
std::string csv_row(const RunRow<N>& r) {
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
  for (int c = 0; c < RunRow<N>::kMinors; ++c) add(r.minors[c]);
  add(r.measure);
  add(r.task_err_m);
  line += ",";
  line += to_string(r.status);
  return line;
}

template <int N>
struct RunSummary {
  static constexpr int kMinors = binomial(N, 2);
  int samples = 0;
  double peak_tau_norm_Nm = 0;
  double sum_tau_norm2 = 0;
  Vec<double, kMinors> smallest_abs_minor = Vec<double, kMinors>::Constant(INFINITY);
  Vec<double, kMinors> first_minor = Vec<double, kMinors>::Zero();
  bool minor_sign_changed = false;
  double final_task_err_m = 0;
  double max_task_err_m = 0;
  StepStatus worst_status = StepStatus::kOk;

  void add(const RunRow<N>& r) {
    const double n = r.tau_Nm.norm();
    peak_tau_norm_Nm = std::fmax(peak_tau_norm_Nm, n);
    sum_tau_norm2 += n * n;
    if (samples == 0) first_minor = r.minors;
    for (int c = 0; c < kMinors; ++c) {
      smallest_abs_minor[c] = std::fmin(smallest_abs_minor[c], std::fabs(r.minors[c]));
      // A sign change: strictly opposite signs, or a minor that reached exactly zero.
      if (r.minors[c] * first_minor[c] <= 0) minor_sign_changed = true;
    }
    final_task_err_m = r.task_err_m;
    max_task_err_m = std::fmax(max_task_err_m, r.task_err_m);
    worst_status = worst(worst_status, r.status);
    ++samples;
  }
  double rms_tau_norm_Nm() const { return samples > 0 ? std::sqrt(sum_tau_norm2 / samples) : 0.0; }
};

// The summary table: one line per method.
template <int N>
std::string summary_table(const std::vector<std::pair<std::string, RunSummary<N>>>& runs) {
  std::string out;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-15s %10s %10s", "method", "peak|tau|", "rms|tau|");
  out += buf;
  for (const auto& s : Subsets<N, 2>::kAll) {
    std::snprintf(buf, sizeof buf, " %9s", ("min|d" + std::to_string(s[0] + 1) + std::to_string(s[1] + 1) + "|").c_str());
    out += buf;
  }
  std::snprintf(buf, sizeof buf, " %6s %11s %11s %s\n", "flip", "final_err", "max_err", "status");
  out += buf;
  for (const auto& [name, s] : runs) {
    std::snprintf(buf, sizeof buf, "%-15s %10.1f %10.1f", name.c_str(), s.peak_tau_norm_Nm, s.rms_tau_norm_Nm());
    out += buf;
    for (int c = 0; c < RunSummary<N>::kMinors; ++c) {
      std::snprintf(buf, sizeof buf, " %9.4f", s.smallest_abs_minor[c]);
      out += buf;
    }
    std::snprintf(buf, sizeof buf, " %6s %9.4f m %9.4f m %s\n", s.minor_sign_changed ? "yes" : "no",
                  s.final_task_err_m, s.max_task_err_m, to_string(s.worst_status));
    out += buf;
  }
  return out;
}

}  // namespace minorctl::tools
