#pragma once
// The parts of one control step on the Data path, called as the laws call them (arm_model.hpp), for
// any model: the Google Benchmark suite registers them as Part/<part>/<scalar>/<arm> and the callgrind
// driver counts them (`minorctl-bench-steps part:<part> ...`), so the docs can say where a step's time
// goes. Summed, Kinematics + Partials + MinorGradient + Pseudoinverse + Dynamics is the proposed step
// but for its glue (the null-space projector, Eqs. (6), (8)-(10) on the results, the guards).
//   Frames         compute_frames(data, q): the trigonometry, the joint frames and x(theta)
//   Kinematics     compute_frames + compute_kinematics(data, dq): also J and Jdot dtheta (every law's first pass)
//   Partials       compute_jacobian_partials(data): dJ/dtheta_k from the kinematics
//   MinorGradient  minor_measure_with_gradient(J, dJ, eps, mask): the kept minors, H (Eq. 7) and grad H
//   Pseudoinverse  pseudo_inverse(J, damping): J^+ and sigma_min
//   Dynamics       compute_dynamics(data, dq): M by CRBA and N = C dtheta + G by RNEA
//   RNEA           inverse_dynamics(data, dq, 0): N alone, so CRBA = Dynamics - RNEA
// Frames and Kinematics run on the states themselves; the other parts on workspaces filled beforehand
// at every `stride`-th state (their inputs are the kinematics' results), each part writing only what it
// computes, so repeating it is idempotent.
#include <array>
#include <cstddef>
#include <string_view>
#include <vector>

#include "minorctl/core/arm_model.hpp"
#include "minorctl/core/minors.hpp"
#include "minorctl/core/pseudoinverse.hpp"
#include "minorctl/core/step_types.hpp"

namespace minorctl::bench {

enum class Part {
  kFrames,
  kKinematics,
  kPartials,
  kMinorGradient,
  kPseudoinverse,
  kDynamics,
  kRnea
};

inline constexpr std::array<Part, 7> kAllParts = {
    Part::kFrames,        Part::kKinematics, Part::kPartials, Part::kMinorGradient,
    Part::kPseudoinverse, Part::kDynamics,   Part::kRnea};

constexpr const char* part_name(Part p) {
  switch (p) {
    case Part::kFrames: return "Frames";
    case Part::kKinematics: return "Kinematics";
    case Part::kPartials: return "Partials";
    case Part::kMinorGradient: return "MinorGradient";
    case Part::kPseudoinverse: return "Pseudoinverse";
    case Part::kDynamics: return "Dynamics";
    case Part::kRnea: return "RNEA";
  }
  return "unknown";
}

inline bool parse_part(std::string_view name, Part& out) {
  for (Part p : kAllParts) {
    if (name == part_name(p)) {
      out = p;
      return true;
    }
  }
  return false;
}

// Keeps a result in memory: the compiler must assume the pointee is read.
inline void escape(const void* p) { asm volatile("" : : "r"(p) : "memory"); }

template <ArmModel Arm>
class PartRunner {
 public:
  using Scalar = typename Arm::Scalar;
  static constexpr int N = Arm::kJoints;
  static constexpr int M = Arm::kTaskDim;
  using Input = StepInput<Scalar, N, M>;
  using Data = typename Arm::Data;

  PartRunner(const Arm& arm, const std::vector<Input>& states, std::size_t stride)
      : arm_(arm), states_(states), stride_(stride) {
    for (std::size_t i = 0; i < states.size(); i += stride) {
      Data d;
      arm.compute_frames(d, states[i].q_rad);
      arm.compute_kinematics(d, states[i].dq_radps);
      arm.compute_jacobian_partials(d);
      arm.compute_dynamics(d, states[i].dq_radps);
      data_.push_back(d);
    }
  }

  // How many different inputs part p cycles through.
  std::size_t count(Part p) const {
    return p == Part::kFrames || p == Part::kKinematics ? states_.size() : data_.size();
  }

  // One call of part p on its input i (i < count(p)).
  void run(Part p, std::size_t i) {
    switch (p) {
      case Part::kFrames:
        arm_.compute_frames(work_, states_[i].q_rad);
        escape(&work_);
        return;
      case Part::kKinematics:
        arm_.compute_frames(work_, states_[i].q_rad);
        arm_.compute_kinematics(work_, states_[i].dq_radps);
        escape(&work_);
        return;
      case Part::kPartials:
        arm_.compute_jacobian_partials(data_[i]);
        escape(&data_[i]);
        return;
      case Part::kMinorGradient:
        measure_ = minor_measure_with_gradient(data_[i].J, data_[i].dJ, cfg_.minor_epsilon,
                                               arm_.minor_mask());
        escape(&measure_);
        return;
      case Part::kPseudoinverse:
        pinv_ = pseudo_inverse(data_[i].J, cfg_.damping);
        escape(&pinv_);
        return;
      case Part::kDynamics:
        arm_.compute_dynamics(data_[i], states_[i * stride_].dq_radps);
        escape(&data_[i]);
        return;
      case Part::kRnea:
        tau_ = arm_.inverse_dynamics(data_[i], states_[i * stride_].dq_radps,
                                     Arm::JointVector::Zero());
        escape(&tau_);
        return;
    }
  }

  // A number that depends on the last results (the driver prints it).
  double checksum() const {
    return static_cast<double>(work_.x[0] + measure_.measure + pinv_.sigma_min + tau_[0] +
                               data_.front().mass(0, 0));
  }

 private:
  const Arm& arm_;
  const std::vector<Input>& states_;
  std::size_t stride_;
  const LawConfig<Scalar, N> cfg_{};
  std::vector<Data> data_;
  Data work_{};
  MinorMeasure<Scalar, N, binomial(N, M)> measure_{};
  PseudoInverse<Scalar, M, N> pinv_{};
  typename Arm::JointVector tau_ = Arm::JointVector::Zero();
};

}  // namespace minorctl::bench
