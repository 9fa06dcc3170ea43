// minorctl-sim --study's report, for every arm type (study_report.hpp).
#include "study_report.hpp"

#include <algorithm>
#include <cstdio>

#include "minorctl/tools/quantile.hpp"

namespace minorctl::sim {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return tools::quantile_of_sorted(v, q);
}

int report_study(const StudyResults& r, const std::string& csv_path) {
  const int N = r.joints;
  const int M = r.task_dim;
  const int kLine = r.line_dim;
  const StudyConfig& cfg = r.cfg;
  const std::vector<Variant>& variants = r.variants;
  const std::vector<StudyTaskRow>& tasks = r.tasks;
  const std::vector<StudyOutcome>& out = r.outcomes;
  const char* arm_name = r.arm_name;
  const int V = static_cast<int>(variants.size());
  if (!csv_path.empty()) {
    std::FILE* f = std::fopen(csv_path.c_str(), "w");
    if (!f) {
      std::fprintf(stderr, "minorctl-sim: error: cannot write '%s'\n", csv_path.c_str());
      return 2;
    }
    std::fprintf(f, "task,variant");
    for (int j = 1; j <= N; ++j) std::fprintf(f, ",q0_%d", j);
    for (const char* a : {"dir_x", "dir_y", "dir_z"}) {
      if (a[4] != 'z' || kLine == 3) std::fprintf(f, ",%s", a);
    }
    std::fprintf(
        f,
        ",length_m,accel_mps2,fault,flip,left_range,over_torque,peak_tau,rms_tau,final_err,max_err,"
        "max_orient_err,smallest_minor,which,over_speed,smallest_task_scale\n");
    for (int k = 0; k < cfg.tasks; ++k) {
      const auto& t = tasks[k];
      for (int v = 0; v < V; ++v) {
        const StudyOutcome& o = out[k * V + v];
        std::fprintf(f, "%d,%s", k, variants[v].name.c_str());
        for (int j = 0; j < N; ++j) std::fprintf(f, ",%.9g", t.q0_rad[j]);
        for (int a = 0; a < kLine; ++a) std::fprintf(f, ",%.9g", t.direction[a]);
        std::fprintf(f, ",%.9g,%.9g,%d,%d,%d,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%s,%d,%.6g\n",
                     t.length_m, t.accel_mps2, o.fault, o.flip, o.left_joint_range,
                     o.over_torque_limit, o.peak_tau_Nm, o.rms_tau_Nm, o.final_err_m, o.max_err_m,
                     o.max_orient_err_rad, o.smallest_minor,
                     o.smallest_minor_index < 0
                         ? "-"
                         : r.minor_names[static_cast<std::size_t>(o.smallest_minor_index)].c_str(),
                     o.over_speed_limit, o.smallest_task_scale);
      }
    }
    std::fclose(f);
  }

  // The table: one line per variant, percentages of the tasks and quantiles over them.
  int rejected = 0;
  for (const auto& t : tasks) rejected += t.rejected_poses;
  std::printf(
      "study: %s, %d tasks, seed %llu, lines %.2f..%.2f m over T = %g s, dt = %g s (%d start poses "
      "or lines "
      "redrawn)\n",
      arm_name, cfg.tasks, static_cast<unsigned long long>(cfg.seed), cfg.min_length_m,
      cfg.max_length_m, r.duration_s, r.period_s, rejected);
  std::printf("%-16s %6s %6s", "variant", "fault%", "flip%");
  if (M != 2) std::printf(" %6s %6s %6s", "range%", "vel%", "torq%");
  std::printf(" %10s %10s %10s %10s %10s %10s %10s", "p50|tau|", "p90|tau|", "p50final", "p90final",
              "p50maxerr", "p90maxerr", "p10minor");
  // The limit stage's task scale s (spatial arms): p10 of each task's smallest s, and the share of
  // tasks on which s fell below 1.
  if (M != 2) std::printf(" %8s %7s", "p10scale", "scaled%");
  std::printf("\n");
  // A run that stopped on a fault counts as infinite torque and error and a zero minor.
  auto column = [&](int v, auto get, double if_fault) {
    std::vector<double> c;
    for (int k = 0; k < cfg.tasks; ++k) {
      const StudyOutcome& o = out[k * V + v];
      c.push_back(counted(o, get(o), if_fault));
    }
    return c;
  };
  const double percent = 100.0 / std::max(1, cfg.tasks);
  for (int v = 0; v < V; ++v) {
    int faults = 0, flips = 0, range = 0, speed = 0, torque = 0, scaled = 0;
    for (int k = 0; k < cfg.tasks; ++k) {
      const StudyOutcome& o = out[k * V + v];
      faults += o.fault;
      flips += o.flip;
      range += o.left_joint_range;
      speed += o.over_speed_limit;
      torque += o.over_torque_limit;
      scaled += o.smallest_task_scale < 1;
    }
    std::printf("%-16s %6.1f %6.1f", variants[v].name.c_str(), faults * percent, flips * percent);
    if (M != 2)
      std::printf(" %6.1f %6.1f %6.1f", range * percent, speed * percent, torque * percent);
    const auto tau = column(
        v, [](const StudyOutcome& o) { return o.peak_tau_Nm; }, INFINITY);
    const auto fin = column(
        v, [](const StudyOutcome& o) { return o.final_err_m; }, INFINITY);
    const auto mx = column(
        v, [](const StudyOutcome& o) { return o.max_err_m; }, INFINITY);
    const auto mn = column(
        v, [](const StudyOutcome& o) { return o.smallest_minor; }, 0.0);
    const double row[] = {quantile(tau, 0.5), quantile(tau, 0.9), quantile(fin, 0.5),
                          quantile(fin, 0.9), quantile(mx, 0.5),  quantile(mx, 0.9),
                          quantile(mn, 0.1)};
    for (double x : row) {
      if (std::isinf(x)) {
        std::printf(" %10s", "inf");
      } else {
        std::printf(std::fabs(x) < 1e5 && std::fabs(x) >= 1e-3 ? " %10.4f" : " %10.3e", x);
      }
    }
    if (M != 2) {
      const auto sc = column(
          v, [](const StudyOutcome& o) { return o.smallest_task_scale; }, 0.0);
      std::printf(" %8.3f %7.1f", quantile(sc, 0.1), scaled * percent);
    }
    std::printf("\n");
  }

  // Where the torque goes: the peak |tau| of the tasks whose aspect changed and of the others.
  std::printf("%-16s %14s %14s %14s %14s\n", "peak|tau| by", "p50 changed", "p90 changed",
              "p50 kept", "p90 kept");
  for (int v = 0; v < V; ++v) {
    std::vector<double> changed, kept;
    for (int k = 0; k < cfg.tasks; ++k) {
      const StudyOutcome& o = out[k * V + v];
      (o.flip ? changed : kept).push_back(counted(o, o.peak_tau_Nm, INFINITY));
    }
    std::printf("%-16s", variants[v].name.c_str());
    for (double x : {quantile(changed, 0.5), quantile(changed, 0.9), quantile(kept, 0.5),
                     quantile(kept, 0.9)}) {
      if (std::isnan(x) || std::isinf(x)) {
        std::printf(" %14s", std::isnan(x) ? "-" : "inf");
      } else {
        std::printf(x < 1e6 ? " %14.1f" : " %14.3e", x);
      }
    }
    std::printf("\n");
  }

  // Paired against kappa = 0 (the first variant when the kappas start with 0): on how many tasks a
  // variant keeps the aspect where the minimum-norm velocity alone changes it, and the reverse.
  if (!variants.empty() && variants[0].method == Method::kProposed && variants[0].kappa == 0) {
    std::printf(
        "paired with %s: tasks where a variant keeps the aspect that %s changes (kept), the "
        "reverse (lost)\n",
        variants[0].name.c_str(), variants[0].name.c_str());
    auto faults_of = [&](int v) {
      int n = 0;
      for (int k = 0; k < cfg.tasks; ++k) n += out[k * V + v].fault;
      return n;
    };
    auto p90_tau_of = [&](int v) {
      return quantile(column(
                          v, [](const StudyOutcome& o) { return o.peak_tau_Nm; }, INFINITY),
                      0.9);
    };
    const int faults0 = faults_of(0);
    const double p90_tau0 = p90_tau_of(0);
    int best = -1, best_net = 0;
    for (int v = 1; v < V; ++v) {
      int kept = 0, lost = 0;
      for (int k = 0; k < cfg.tasks; ++k) {
        const StudyOutcome& zero = out[k * V];
        const StudyOutcome& o = out[k * V + v];
        const bool zero_ok = !zero.fault && !zero.flip, ok = !o.fault && !o.flip;
        kept += zero.flip && ok;
        lost += zero_ok && o.flip;
      }
      const bool affordable = faults_of(v) <= faults0 && p90_tau_of(v) <= 2 * p90_tau0;
      std::printf("%-16s kept %4d lost %4d%s\n", variants[v].name.c_str(), kept, lost,
                  variants[v].method == Method::kProposed && !affordable
                      ? "  (more faults or over 2x p90|tau|)"
                      : "");
      // The best variant of the proposed law: the largest kept - lost among those with no more
      // faults than kappa = 0 and at most twice its 90th percentile of peak |tau|.
      if (variants[v].method == Method::kProposed && affordable && kept - lost > best_net) {
        best = v;
        best_net = kept - lost;
      }
    }
    if (best < 0) {
      std::printf(
          "best: none (no variant of the proposed law keeps more aspects than %s with no more "
          "faults and at "
          "most 2x its p90 peak|tau|)\n",
          variants[0].name.c_str());
      return 0;
    }
    std::printf("best: %s\n", variants[best].name.c_str());
    // The tasks where it helps most: kappa = 0 changes the aspect, the best variant keeps it;
    // ranked by the smallest kept minor the best variant reached (the widest margin).
    std::vector<int> helped;
    for (int k = 0; k < cfg.tasks; ++k) {
      const StudyOutcome &zero = out[k * V], &o = out[k * V + best];
      if (zero.flip && !o.fault && !o.flip) helped.push_back(k);
    }
    std::stable_sort(helped.begin(), helped.end(), [&](int a, int b) {
      return out[a * V + best].smallest_minor > out[b * V + best].smallest_minor;
    });
    for (std::size_t i = 0; i < helped.size() && i < 3; ++i) {
      const int k = helped[i];
      const auto& t = tasks[k];
      std::string q0, accel;
      char buf[32];
      for (int j = 0; j < N; ++j) {
        std::snprintf(buf, sizeof buf, "%s%.6f", j ? "," : "", t.q0_rad[j] * 180.0 / M_PI);
        q0 += buf;
      }
      for (int a = 0; a < kLine; ++a) {
        std::snprintf(buf, sizeof buf, "%s%.6f", a ? "," : "", t.accel_mps2 * t.direction[a]);
        accel += buf;
      }
      std::printf(
          "helped: task %d --q0 %s --accel %s (smallest kept minor %.3g with %s, %.3g with %s)\n",
          k, q0.c_str(), accel.c_str(), out[k * V + best].smallest_minor,
          variants[best].name.c_str(), out[k * V].smallest_minor, variants[0].name.c_str());
    }
  }
  return 0;
}

}  // namespace minorctl::sim
