#pragma once
// minorctl-sim --study: the laws over a seeded ensemble of straight-line tasks (docs/results.md,
// "Beyond the paper's line"). Each task is a start pose drawn uniformly in the joint ranges (away
// from a singular J) and a line of random direction and length within the arm's reach, run with the
// paper's profile (+a over the first half of T, -a over the second, so |a| = 4 L / T^2), T and dt
// of the arm's scenario. Every variant (the proposed law at several kappa in both null-space forms,
// the three baselines) runs on the same tasks. Task k depends only on (seed, k): the result does
// not depend on the number of worker threads.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "minorctl/core/splitmix64.hpp"
#include "minorctl/tools/quantile.hpp"
#include "run.hpp"

namespace minorctl::sim {

// One SplitMix64 stream per task (the same on every platform, as the standard distributions are not).
class TaskRandom {
 public:
  TaskRandom(std::uint64_t seed, std::uint64_t task)
      : random_(seed * 0x9E3779B97F4A7C15ull + task * 0xD1B54A32D192ED03ull) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * random_.uniform01(); }
  // A unit vector uniform on the circle (D = 2) or the sphere (D = 3): a normalised Gaussian.
  template <int D>
  Vec<double, D> direction() {
    for (;;) {
      Vec<double, D> v;
      for (int i = 0; i < D; ++i) v[i] = gaussian();
      const double n = v.norm();
      if (n > 1e-6) return v / n;
    }
  }

 private:
  double gaussian() {  // Box-Muller
    const double u = uniform(0x1.0p-53, 1.0), w = uniform(0.0, 2.0 * M_PI);
    return std::sqrt(-2.0 * std::log(u)) * std::cos(w);
  }
  SplitMix64 random_;
};

struct StudyConfig {
  int tasks = 0;
  std::uint64_t seed = 1;
  int jobs = 2;
  // Rejected start poses: sigma_min(J) / sigma_max(J) below this.
  double min_inverse_condition = 0.05;
  double min_length_m = 0, max_length_m = 0;
  // The line's end, relative to the arm's reach r from its shoulder: within [inner, outer] r.
  double inner_reach = 0, outer_reach = 0.95;
};

// One variant of the study: a law and, for the proposed one, its kappa and null-space form.
struct Variant {
  std::string name;
  Method method = Method::kProposed;
  double kappa = 0;
  NullSpaceForm form = NullSpaceForm::kMeasure;
};

// The proposed law at each kappa of each null-space form (named kappa=K, log:kappa=K,
// speed:kappa=K), then the three baselines.
inline std::vector<Variant> study_variants(const std::vector<double>& kappas,
                                           const std::vector<double>& log_kappas,
                                           const std::vector<double>& speed_kappas) {
  std::vector<Variant> v;
  char buf[64];
  const std::pair<const char*, const std::vector<double>*> forms[] = {
      {"", &kappas}, {"log:", &log_kappas}, {"speed:", &speed_kappas}};
  const NullSpaceForm form_of[] = {NullSpaceForm::kMeasure, NullSpaceForm::kLogMeasure,
                                   NullSpaceForm::kSpeedScaled};
  for (int f = 0; f < 3; ++f) {
    for (double k : *forms[f].second) {
      std::snprintf(buf, sizeof buf, "%skappa=%g", forms[f].first, k);
      v.push_back({buf, Method::kProposed, k, form_of[f]});
    }
  }
  for (Method m : {Method::kKhatib, Method::kHollerbachSuh, Method::kRdc})
    v.push_back({to_string(m), m, 0, {}});
  return v;
}

template <ArmModel Arm>
struct StudyTask {
  static constexpr int M = Arm::kTaskDim;
  static constexpr int kLine = M == 2 ? 2 : 3;
  Vec<double, Arm::kJoints> q0_rad;
  Vec<double, kLine> direction;
  double length_m = 0;
  double accel_mps2 = 0;  // |a| = 4 L / T^2
  int rejected_poses = 0;
};

// What one variant did on one task.
struct StudyOutcome {
  bool fault = false;
  bool flip = false;               // a kept minor changed sign (an aspect change)
  bool left_joint_range = false;   // spatial arms: some joint left [q_min, q_max]
  bool over_torque_limit = false;  // spatial arms: some |tau_j| above its limit
  double peak_tau_Nm = 0, rms_tau_Nm = 0;
  double final_err_m = 0, max_err_m = 0, max_orient_err_rad = 0;
  double smallest_minor = 0;
  int smallest_minor_index = -1;
};

// The arm's joint ranges and reach, for drawing tasks.
template <ArmModel Arm>
struct TaskSpace {
  static constexpr int N = Arm::kJoints;
  static constexpr int M = Arm::kTaskDim;
  static constexpr int kLine = M == 2 ? 2 : 3;
  Vec<double, N> q_lo, q_hi;
  Vec<double, kLine> shoulder_m = Vec<double, kLine>::Zero();
  double reach_m = 0;

  explicit TaskSpace(const Arm& arm) {
    if constexpr (M == 2) {
      // The planar arm has no joint limits: every angle; the reach is the links' total length.
      q_lo.setConstant(-M_PI);
      q_hi.setConstant(M_PI);
      for (const auto& l : arm.links) reach_m += l.length_m;
    } else {
      // The joint ranges less 10 % at each end; the shoulder is joint 2's origin (on joint 1's
      // axis, so fixed), the reach the farthest tool distance from it over 4096 random poses.
      for (int j = 0; j < N; ++j) {
        const auto& l = arm.chain.joints[j].limits;
        const double margin = 0.1 * (l.q_max_rad - l.q_min_rad);
        q_lo[j] = l.q_min_rad + margin;
        q_hi[j] = l.q_max_rad - margin;
      }
      typename Arm::Data d;
      arm.compute_frames(d, Vec<double, N>::Zero());
      shoulder_m = d.p[1];
      TaskRandom rng(0, 0);
      for (int i = 0; i < 4096; ++i) {
        Vec<double, N> q;
        for (int j = 0; j < N; ++j)
          q[j] = rng.uniform(arm.chain.joints[j].limits.q_min_rad,
                             arm.chain.joints[j].limits.q_max_rad);
        arm.compute_frames(d, q);
        reach_m = std::max(reach_m, (d.p_tool - shoulder_m).norm());
      }
    }
  }
};

template <ArmModel Arm>
Vec<double, StudyTask<Arm>::kLine> tool_point(const Arm& arm, typename Arm::Data& d,
                                              const Vec<double, Arm::kJoints>& q) {
  arm.compute_frames(d, q);
  return d.x.template head<StudyTask<Arm>::kLine>();
}

// Task k of the study.
template <ArmModel Arm>
StudyTask<Arm> draw_task(const Arm& arm, const TaskSpace<Arm>& space, const StudyConfig& cfg,
                         double duration_s, int k) {
  constexpr int N = Arm::kJoints;
  StudyTask<Arm> t;
  TaskRandom rng(cfg.seed, static_cast<std::uint64_t>(k));
  typename Arm::Data d;
  for (;;) {
    for (int j = 0; j < N; ++j) t.q0_rad[j] = rng.uniform(space.q_lo[j], space.q_hi[j]);
    arm.compute_frames(d, t.q0_rad);
    arm.compute_kinematics(d, Vec<double, N>::Zero());
    const auto sv = Eigen::JacobiSVD<Mat<double, Arm::kTaskDim, N>>(d.J).singularValues();
    if (!(sv[sv.size() - 1] >= cfg.min_inverse_condition * sv[0])) {
      ++t.rejected_poses;
      continue;
    }
    const auto start = tool_point(arm, d, t.q0_rad);
    for (int attempt = 0; attempt < 100; ++attempt) {
      t.direction = rng.template direction<StudyTask<Arm>::kLine>();
      t.length_m = rng.uniform(cfg.min_length_m, cfg.max_length_m);
      const double r = (start + t.length_m * t.direction - space.shoulder_m).norm();
      // The reach region is a ball or a shell around the shoulder; a line whose ends are in the
      // ball stays in it (convex), and the shell's hole is small next to the lines.
      if (r <= cfg.outer_reach * space.reach_m && r >= cfg.inner_reach * space.reach_m) {
        t.accel_mps2 = 4.0 * t.length_m / (duration_s * duration_s);
        return t;
      }
    }
    ++t.rejected_poses;
  }
}

template <ArmModel Arm>
Scenario<Arm> task_scenario(const Scenario<Arm>& base, const StudyTask<Arm>& t, const Variant& v) {
  Scenario<Arm> sc = base;
  sc.q0_rad = t.q0_rad;
  sc.dq0_radps.setZero();
  sc.accel_mps2.setZero();
  sc.accel_mps2.template head<StudyTask<Arm>::kLine>() = t.accel_mps2 * t.direction;
  sc.law.kappa = v.kappa;
  sc.law.null_space = v.form;
  return sc;
}

template <ArmModel Arm>
StudyOutcome run_variant(const Scenario<Arm>& sc, const Variant& v) {
  constexpr int N = Arm::kJoints;
  const RunResult<Arm> r = run_one(sc, v.method, nullptr);
  StudyOutcome o;
  o.fault = r.faulted;
  o.flip = r.summary.minor_sign_changed;
  o.peak_tau_Nm = r.summary.peak_tau_norm_Nm;
  o.rms_tau_Nm = r.summary.rms_tau_norm_Nm();
  o.final_err_m = r.summary.final_task_err_m;
  o.max_err_m = r.summary.max_task_err_m;
  o.max_orient_err_rad = r.summary.max_orient_err_rad;
  o.smallest_minor_index = r.summary.smallest_kept_minor(o.smallest_minor);
  if constexpr (Arm::kTaskDim != 2) {
    for (int j = 0; j < N; ++j) {
      const auto& l = sc.arm.chain.joints[j].limits;
      if (r.min_q_rad[j] < l.q_min_rad || r.max_q_rad[j] > l.q_max_rad) o.left_joint_range = true;
      if (r.summary.peak_abs_tau_Nm[j] > l.torque_max_Nm) o.over_torque_limit = true;
    }
  }
  return o;
}

// Quantile q of the values (nearest rank); NaN if empty.
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return tools::quantile_of_sorted(v, q);
}

// A value for the quantiles: a run that stopped on a fault, or a NaN, counts as if_fault.
inline double counted(const StudyOutcome& o, double x, double if_fault) {
  return o.fault || std::isnan(x) ? if_fault : x;
}

// The study's tables, the per-task CSV and the tasks where the measure helps most. Returns the
// exit status (0; 2 on a file that cannot be written).
template <ArmModel Arm>
int run_study(const Scenario<Arm>& base, const StudyConfig& cfg,
              const std::vector<Variant>& variants, const std::string& csv_path,
              const char* arm_name) {
  constexpr int N = Arm::kJoints;
  constexpr int M = Arm::kTaskDim;
  constexpr int kLine = StudyTask<Arm>::kLine;
  const TaskSpace<Arm> space(base.arm);
  const int V = static_cast<int>(variants.size());
  std::vector<StudyTask<Arm>> tasks(static_cast<std::size_t>(cfg.tasks));
  std::vector<StudyOutcome> out(static_cast<std::size_t>(cfg.tasks * V));
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int k; (k = next.fetch_add(1)) < cfg.tasks;) {
      tasks[k] = draw_task(base.arm, space, cfg, base.duration_s, k);
      for (int v = 0; v < V; ++v)
        out[k * V + v] = run_variant(task_scenario(base, tasks[k], variants[v]), variants[v]);
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < cfg.jobs; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();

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
        "max_orient_err,smallest_minor,which\n");
    for (int k = 0; k < cfg.tasks; ++k) {
      const auto& t = tasks[k];
      for (int v = 0; v < V; ++v) {
        const StudyOutcome& o = out[k * V + v];
        std::fprintf(f, "%d,%s", k, variants[v].name.c_str());
        for (int j = 0; j < N; ++j) std::fprintf(f, ",%.9g", t.q0_rad[j]);
        for (int a = 0; a < kLine; ++a) std::fprintf(f, ",%.9g", t.direction[a]);
        std::fprintf(
            f, ",%.9g,%.9g,%d,%d,%d,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%s\n", t.length_m,
            t.accel_mps2, o.fault, o.flip, o.left_joint_range, o.over_torque_limit, o.peak_tau_Nm,
            o.rms_tau_Nm, o.final_err_m, o.max_err_m, o.max_orient_err_rad, o.smallest_minor,
            o.smallest_minor_index < 0 ? "-"
                                       : tools::minor_name<N, M>(o.smallest_minor_index).c_str());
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
      cfg.max_length_m, base.duration_s, base.law.period_s, rejected);
  std::printf("%-16s %6s %6s", "variant", "fault%", "flip%");
  if constexpr (M != 2) std::printf(" %6s %6s", "range%", "torq%");
  std::printf(" %10s %10s %10s %10s %10s %10s %10s\n", "p50|tau|", "p90|tau|", "p50final",
              "p90final", "p50maxerr", "p90maxerr", "p10minor");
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
    int faults = 0, flips = 0, range = 0, torque = 0;
    for (int k = 0; k < cfg.tasks; ++k) {
      const StudyOutcome& o = out[k * V + v];
      faults += o.fault;
      flips += o.flip;
      range += o.left_joint_range;
      torque += o.over_torque_limit;
    }
    std::printf("%-16s %6.1f %6.1f", variants[v].name.c_str(), faults * percent, flips * percent);
    if constexpr (M != 2) std::printf(" %6.1f %6.1f", range * percent, torque * percent);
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

// The spatial arms' tasks: lines of 0.2 to 0.8 m (the scenarios' are 0.5 m) ending between 30 % and
// 85 % of the reach from the shoulder.
inline StudyConfig spatial_study_config() {
  StudyConfig cfg;
  cfg.tasks = 200;
  cfg.min_length_m = 0.2;
  cfg.max_length_m = 0.8;
  cfg.inner_reach = 0.3;
  cfg.outer_reach = 0.85;
  return cfg;
}

// What --study asks, from minorctl-sim's flags.
struct StudyRequest {
  int tasks = 0;  // 0: the arm's default
  std::uint64_t seed = 1;
  int jobs = 2;
  std::vector<double> kappas, log_kappas, speed_kappas;
  std::string csv_path;  // empty: no CSV
};

// One arm's study: its scenario (after the shared flags) as the base of every task, the arm's
// defaults in cfg, the request over them.
template <ArmModel Arm>
int study_arm(Scenario<Arm> sc, const tools::ScenarioFlags& flags, const StudyRequest& req,
              StudyConfig cfg, const char* arm_name) {
  std::string error;
  if (!flags.build(sc, error)) {
    std::fprintf(stderr, "minorctl-sim: error: %s\n", error.c_str());
    return 2;
  }
  if (req.tasks > 0) cfg.tasks = req.tasks;
  cfg.seed = req.seed;
  cfg.jobs = req.jobs;
  return run_study(sc, cfg, study_variants(req.kappas, req.log_kappas, req.speed_kappas),
                   req.csv_path, arm_name);
}

}  // namespace minorctl::sim
