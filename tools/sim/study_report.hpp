#pragma once
// minorctl-sim --study's results as plain numbers, and their report (the tables, the per-task CSV,
// the tasks where the measure helps most). Not a template: study.hpp runs the tasks for each arm
// type and hands the outcomes here, so the reporting is compiled once (study_report.cpp).
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "minorctl/core/any_law.hpp"
#include "minorctl/core/step_types.hpp"

namespace minorctl::sim {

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

// What one variant did on one task.
struct StudyOutcome {
  bool fault = false;
  bool flip = false;               // a kept minor changed sign (an aspect change)
  bool left_joint_range = false;   // spatial arms: some joint left [q_min, q_max]
  bool over_torque_limit = false;  // spatial arms: some |tau_j| above its limit
  bool over_speed_limit = false;   // spatial arms: some |dq_j| above its limit
  double smallest_task_scale = 1;  // the limit stage's smallest s over the run
  double peak_tau_Nm = 0, rms_tau_Nm = 0;
  double final_err_m = 0, max_err_m = 0, max_orient_err_rad = 0;
  double smallest_minor = 0;
  int smallest_minor_index = -1;
};

// A task as the report prints it.
struct StudyTaskRow {
  std::vector<double> q0_rad;     // one per joint
  std::vector<double> direction;  // the line's unit direction (2 or 3 components)
  double length_m = 0;
  double accel_mps2 = 0;
  int rejected_poses = 0;
};

// Everything the report reads: outcomes[k * variants.size() + v] is variant v on task k.
struct StudyResults {
  const char* arm_name = "";
  int joints = 0, task_dim = 0, line_dim = 0;
  StudyConfig cfg;
  double duration_s = 0, period_s = 0;
  std::vector<Variant> variants;
  std::vector<StudyTaskRow> tasks;
  std::vector<StudyOutcome> outcomes;
  std::vector<std::string> minor_names;  // of each minor index ("12", "13", ...)
};

// Quantile q of the values (nearest rank); NaN if empty.
double quantile(std::vector<double> v, double q);
// A value for the quantiles: a run that stopped on a fault, or a NaN, counts as if_fault.
inline double counted(const StudyOutcome& o, double x, double if_fault) {
  return o.fault || std::isnan(x) ? if_fault : x;
}

// Prints the tables and writes the CSV (csv_path, unless empty). Returns the exit status (0; 2 on
// a file that cannot be written).
int report_study(const StudyResults& r, const std::string& csv_path);

}  // namespace minorctl::sim
