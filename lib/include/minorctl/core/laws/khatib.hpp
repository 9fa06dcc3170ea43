#pragma once
// Khatib's inertia-weighted pseudoinverse, Eqs. (2)-(3), with tau = M ddtheta_d + N (Eq. (1)).
#include "minorctl/core/arm_model.hpp"
#include "minorctl/core/laws/law.hpp"
#include "minorctl/core/pseudoinverse.hpp"
#include "minorctl/core/step_guard.hpp"
#include "minorctl/core/task_command.hpp"

namespace minorctl {

template <ArmModel Arm>
struct KhatibStep {
  using Scalar = typename Arm::Scalar;
  static constexpr int N = Arm::kJoints;
  static constexpr int M = Arm::kTaskDim;

  void reset() {}

  // Defined below the class, so that an `extern template` of the class (minorctl/arms/) keeps
  // callers from compiling it again.
  StepStatus step(const Arm& model, const LawConfig<Scalar, N>& cfg, typename Arm::Data& data,
                  const StepInput<Scalar, N, M>& in, StepOutput<Scalar, N>& out);
};

template <ArmModel Arm>
StepStatus KhatibStep<Arm>::step(const Arm& model, const LawConfig<Scalar, N>& cfg,
                                 typename Arm::Data& data, const StepInput<Scalar, N, M>& in,
                                 StepOutput<Scalar, N>& out) {
  if (!begin_step(in, out)) return out.status;
  const Vec<Scalar, M> ddx = baseline_terms(model, data, in, cfg.task);
  const auto pinv = inertia_weighted_pseudo_inverse(data.J, data.mass, cfg.damping);  // Eq. (2)
  out.sigma_min = pinv.sigma_min;
  out.status = pinv.damped ? StepStatus::kNearSingular : StepStatus::kOk;
  out.ddq_command_radps2 = pinv.matrix * ddx;  // Eq. (3)
  if (!limit_step(cfg, in.q_rad, in.dq_radps, data.J, data.mass, data.bias_Nm, out))
    return out.status;
  finish_step(cfg, Vec<Scalar, N>(data.mass * out.ddq_command_radps2 + data.bias_Nm), out);
  return out.status;
}

template <ArmModel Arm>
using KhatibLaw = Law<Arm, KhatibStep>;

}  // namespace minorctl
