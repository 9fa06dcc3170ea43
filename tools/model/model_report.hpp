#pragma once
// What minorctl-model prints about a model: its quantities at one state as JSON (--eval) and the
// table of its minors (--minors). Generic over ArmModel, so the planar 3R of the paper, the
// shipped spatial arms and a chain read from a URDF take the same path.
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "minorctl/core/arm_model.hpp"
#include "minorctl/core/combinatorics.hpp"
#include "minorctl/core/minors.hpp"
#include "minorctl/core/structural_zeros.hpp"
#include "minorctl/core/types.hpp"
#include "model_header.hpp"

namespace minorctl::tools {

template <typename Derived>
nlohmann::ordered_json json_vector(const Eigen::MatrixBase<Derived>& v) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(static_cast<double>(v[i]));
  return out;
}

template <typename Derived>
nlohmann::ordered_json json_matrix(const Eigen::MatrixBase<Derived>& m) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) out.push_back(json_vector(m.row(r).transpose()));
  return out;
}

// Tool position then its rotation, row-major: 12 numbers. A planar arm (M = 2) has z = 0 and the
// rotation of its last link about z.
template <ArmModel Arm>
Vec<double, 12> tool_pose12(const typename Arm::Data& d, const typename Arm::JointVector& q) {
  Vec<double, 12> out = Vec<double, 12>::Zero();
  Mat<double, 3, 3> R;
  if constexpr (Arm::kTaskDim == 2) {
    const double phi = q.sum();  // relative angles: the last link is at theta_1 + ... + theta_N
    out.head<2>() = d.x;
    R << std::cos(phi), -std::sin(phi), 0, std::sin(phi), std::cos(phi), 0, 0, 0, 1;
  } else {
    out.head<3>() = d.p_tool;
    R = d.R_tool;
  }
  for (int i = 0; i < 9; ++i) out[3 + i] = R(i / 3, i % 3);
  return out;
}

// The left-out subsets, 1-based.
template <int N, int M>
nlohmann::ordered_json masked_subsets(const MinorMask<N, M>& mask) {
  using S = Subsets<N, M>;
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (int c = 0; c < S::kCount; ++c) {
    if (mask.kept[c]) continue;
    nlohmann::ordered_json s = nlohmann::ordered_json::array();
    for (int j : S::kAll[c]) s.push_back(j + 1);
    out.push_back(s);
  }
  return out;
}

// --eval: one kinematics and dynamics pass at (q, dq) through the ArmModel interface.
template <ArmModel Arm>
nlohmann::ordered_json evaluate(const std::string& arm_name, const std::string& task,
                                const Arm& arm, const typename Arm::JointVector& q,
                                const typename Arm::JointVector& dq) {
  constexpr int N = Arm::kJoints;
  constexpr int M = Arm::kTaskDim;
  typename Arm::Data d;
  arm.compute_frames(d, q);
  arm.compute_kinematics(d, dq);
  arm.compute_dynamics(d, dq);
  const auto& mask = arm.minor_mask();
  const auto minor_values = minors(d.J, mask);
  nlohmann::ordered_json out;
  out["arm"] = arm_name;
  out["task"] = task;
  out["joints"] = N;
  out["task_dim"] = M;
  out["q"] = json_vector(q);
  out["dq"] = json_vector(dq);
  out["fk"] = json_vector(tool_pose12<Arm>(d, q));
  out["jacobian"] = json_matrix(d.J);
  out["mass_matrix"] = json_matrix(d.mass);
  out["bias_torque"] = json_vector(d.bias_Nm);
  out["gravity_torque"] = json_vector(arm.gravity_torque(d));
  out["minors"] = json_vector(minor_values);
  nlohmann::ordered_json subsets = nlohmann::ordered_json::array();
  for (const auto& s : Subsets<N, M>::kAll) {
    nlohmann::ordered_json one = nlohmann::ordered_json::array();
    for (int j : s) one.push_back(j + 1);
    subsets.push_back(one);
  }
  out["subsets"] = subsets;
  out["masked"] = masked_subsets(mask);
  out["measure"] = minor_measure<double, MinorMask<N, M>::kCount, N, M>(minor_values, mask);
  return out;
}

// --minors: every minor, whether the model keeps it, and its largest |minor| / L^M over the
// sampled poses of find_structural_zeros; a mark where the model's mask and the sampling disagree.
template <ArmModel Arm>
std::string minors_table(const std::string& arm_name, const std::string& task, const Arm& arm,
                         const StructuralZeroOptions& opt) {
  constexpr int N = Arm::kJoints;
  constexpr int M = Arm::kTaskDim;
  using S = Subsets<N, M>;
  const auto& mask = arm.minor_mask();
  const auto ratio = largest_minor_ratios(arm, opt);
  char line[400];
  std::string out;
  std::snprintf(line, sizeof line,
                "%s, task %s (M = %d): %d minors of order %d, %d kept, %d left out\n",
                arm_name.c_str(), task.c_str(), M, S::kCount, M, mask.kept_count(),
                S::kCount - mask.kept_count());
  out += line;
  std::snprintf(line, sizeof line,
                "largest |minor| / L^%d over %d poses, q uniform in [%g, %g] rad (L: largest "
                "column norm of J);\n"
                "structural zero: below %g at every pose\n",
                M, opt.poses, opt.q_lo_rad, opt.q_hi_rad, opt.ratio_threshold);
  out += line;
  std::snprintf(line, sizeof line, "%-*s  %-8s  %s\n", 3 * M + 2, "subset", "mask",
                "largest ratio");
  out += line;
  for (int c = 0; c < S::kCount; ++c) {
    const bool zero = !(ratio[c] > opt.ratio_threshold);
    const char* note = "";
    if (mask.kept[c] && zero) note = "  (kept, but zero at every sampled pose)";
    if (!mask.kept[c] && !zero) note = "  (left out, but non-zero at some sampled pose)";
    std::snprintf(line, sizeof line, "%-*s  %-8s  %.2e%s\n", 3 * M + 2,
                  subset_label(S::kAll[c]).c_str(), mask.kept[c] ? "kept" : "left out", ratio[c],
                  note);
    out += line;
  }
  return out;
}

}  // namespace minorctl::tools
