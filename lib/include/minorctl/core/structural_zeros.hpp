#pragma once
// Finds the minors that are zero by the arm's structure: a minor whose sub-Jacobian is singular at
// every one of a set of sampled poses. Scale-free: each minor is divided by L^M with L the largest
// column norm of J at that pose, a bound by Hadamard's inequality (|det A| <= prod_j |a_j| <= L^M),
// so the ratio is in [0, 1] whatever the arm's size. (Dividing by the sub-matrix's own column
// norms would not do: a column that is zero by structure holds rounding noise, and the ratio of
// two rounding-level numbers is anything.) A structural zero sits at rounding level (1e-16 .. 1e-13 in double); a
// generic minor is far above the threshold at almost every pose. Run it in double on the model,
// then fix the result as the model's mask (minorctl-model writes it into the model header).
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "minorctl/core/arm_model.hpp"
#include "minorctl/core/minors.hpp"
#include "minorctl/core/splitmix64.hpp"

namespace minorctl {

struct StructuralZeroOptions {
  int poses = 64;
  double ratio_threshold = 1e-9;  // below it at every pose: structurally zero
  std::uint64_t seed = 0x5eed;
  // Poses are drawn uniformly in [lo, hi] for each joint.
  double q_lo_rad = -2.0;
  double q_hi_rad = 2.0;
};

// Largest |minor| / L^M of each minor over the sampled poses (every minor evaluated).
template <ArmModel Arm>
Vec<double, MinorMask<Arm::kJoints, Arm::kTaskDim>::kCount> largest_minor_ratios(
    const Arm& model, const StructuralZeroOptions& opt = {}) {
  constexpr int N = Arm::kJoints;
  constexpr int M = Arm::kTaskDim;
  using S = Subsets<N, M>;
  Vec<double, S::kCount> largest = Vec<double, S::kCount>::Zero();
  SplitMix64 random(opt.seed);  // deterministic on every platform, no <random> needed on a board
  auto uniform = [&random]() { return random.uniform01(); };
  typename Arm::Data data;
  for (int pose = 0; pose < opt.poses; ++pose) {
    typename Arm::JointVector q;
    for (int j = 0; j < N; ++j) {
      q[j] = static_cast<typename Arm::Scalar>(opt.q_lo_rad +
                                               (opt.q_hi_rad - opt.q_lo_rad) * uniform());
    }
    model.compute_frames(data, q);
    model.compute_kinematics(data, Arm::JointVector::Zero());
    double largest_column = 0.0;
    for (int j = 0; j < N; ++j)
      largest_column = std::max(largest_column, static_cast<double>(data.J.col(j).norm()));
    const double bound = std::pow(largest_column, M);
    for (int c = 0; c < S::kCount; ++c) {
      const auto A = sub_jacobian(data.J, S::kAll[c]);
      const double det = static_cast<double>(minor_determinant<typename Arm::Scalar, M>(A));
      const double ratio = bound > 0.0 ? std::abs(det) / bound : 0.0;
      if (ratio > largest[c]) largest[c] = ratio;
    }
  }
  return largest;
}

// The mask that keeps every minor except the structurally zero ones.
template <ArmModel Arm>
MinorMask<Arm::kJoints, Arm::kTaskDim> find_structural_zeros(
    const Arm& model, const StructuralZeroOptions& opt = {}) {
  const auto largest = largest_minor_ratios(model, opt);
  MinorMask<Arm::kJoints, Arm::kTaskDim> mask = MinorMask<Arm::kJoints, Arm::kTaskDim>::all();
  for (int c = 0; c < mask.kCount; ++c) mask.kept[c] = largest[c] > opt.ratio_threshold;
  return mask;
}

}  // namespace minorctl
