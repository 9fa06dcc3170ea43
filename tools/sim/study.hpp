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
#include "run.hpp"
#include "study_report.hpp"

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
  o.fault = r.faulted || r.diverged;  // a diverged plant is the run's fault too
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
      if (r.max_abs_dq_radps[j] > l.dq_max_radps) o.over_speed_limit = true;
    }
    o.smallest_task_scale = r.min_task_scale;
  }
  return o;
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

  // The tables and the CSV over plain numbers (study_report.cpp, compiled once for every arm).
  StudyResults r;
  r.arm_name = arm_name;
  r.joints = N;
  r.task_dim = M;
  r.line_dim = kLine;
  r.cfg = cfg;
  r.duration_s = base.duration_s;
  r.period_s = base.law.period_s;
  r.variants = variants;
  r.outcomes = std::move(out);
  for (int c = 0; c < binomial(N, M); ++c) r.minor_names.push_back(tools::minor_name<N, M>(c));
  r.tasks.reserve(tasks.size());
  for (const auto& t : tasks) {
    StudyTaskRow row;
    row.q0_rad.assign(t.q0_rad.data(), t.q0_rad.data() + N);
    row.direction.assign(t.direction.data(), t.direction.data() + kLine);
    row.length_m = t.length_m;
    row.accel_mps2 = t.accel_mps2;
    row.rejected_poses = t.rejected_poses;
    r.tasks.push_back(std::move(row));
  }
  return report_study(r, csv_path);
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
