#pragma once
// Khatib's inertia-weighted pseudoinverse, Eqs. (2)-(3), with tau = M ddtheta_d + N (Eq. (1)).
#include "minorctl/core/arm_model.hpp"
#include "minorctl/core/pseudoinverse.hpp"
#include "minorctl/core/step_guard.hpp"
#include "minorctl/core/task_command.hpp"

namespace minorctl {

template <ArmModel Arm>
class KhatibLaw {
 public:
  using Scalar = typename Arm::Scalar;
  static constexpr int N = Arm::kJoints;
  static constexpr int M = Arm::kTaskDim;
  using Input = StepInput<Scalar, N, M>;
  using Output = StepOutput<Scalar, N>;
  using Config = LawConfig<Scalar, N>;

  KhatibLaw(const Arm& arm, const Config& cfg) : arm_(arm), cfg_(cfg) {}
  void reset() {}

  StepStatus step(const Input& in, Output& out) {
    if (!begin_step(in, out)) return out.status;
    const BaselineTerms<Arm> terms = baseline_terms(arm_, in, cfg_.task);
    const auto& J = terms.J;
    const auto& mass = terms.mass;
    const auto& bias = terms.bias_Nm;
    const auto& ddx = terms.ddx_cmd;
    const auto pinv = inertia_weighted_pseudo_inverse(J, mass, cfg_.damping);  // Eq. (2)
    out.sigma_min = pinv.sigma_min;
    out.status = pinv.damped ? StepStatus::kNearSingular : StepStatus::kOk;
    out.ddq_command_radps2 = pinv.matrix * ddx;  // Eq. (3)
    finish_step(cfg_, Vec<Scalar, N>(mass * out.ddq_command_radps2 + bias), out);
    return out.status;
  }

 private:
  Arm arm_;
  Config cfg_;
};

}  // namespace minorctl
