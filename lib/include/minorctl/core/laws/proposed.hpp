#pragma once
// The proposed law (Sec. 3): resolved motion rate with the minor measure in the null space,
// Eq. (6), integrated by Eq. (8), differentiated by Eq. (9), then computed torque, Eq. (10).
//
// Reading of Eqs. (8)-(9) (docs/theory.md): at sample i, with the measured theta^i,
//   dtheta_d^{i+1} = J^+(theta^i) dx_d^i + kappa (I - J^+ J)(theta^i) grad H(theta^i)   (6)
//   ddtheta_d^i    = (dtheta_d^{i+1} - dtheta_d^i) / dt,  ddtheta_d^0 = 0               (9)
//   tau^i          = M {ddtheta_d^i + K'_v (dtheta_d^i - dtheta^i) + K'_p (theta_d^i - theta^i)} + N   (10)
//   theta_d^{i+1}  = theta_d^i + dtheta_d^i dt                                          (8)
// with theta_d^0 = theta^0 and dtheta_d^0 = dtheta^0 taken from the first measurement. H is the
// product over the minors the model keeps (model.minor_mask()).
#include "minorctl/core/arm_model.hpp"
#include "minorctl/core/laws/law.hpp"
#include "minorctl/core/minors.hpp"
#include "minorctl/core/pseudoinverse.hpp"
#include "minorctl/core/step_guard.hpp"

namespace minorctl {

template <ArmModel Arm>
class ProposedStep {
 public:
  using Scalar = typename Arm::Scalar;
  static constexpr int N = Arm::kJoints;
  static constexpr int M = Arm::kTaskDim;

  // Forgets theta_d and dtheta_d: the next step starts a new motion from its measurement.
  void reset() { started_ = false; }

  // Defined below the class, so that an `extern template` of the class (minorctl/arms/) keeps
  // callers from compiling it again.
  StepStatus step(const Arm& model, const LawConfig<Scalar, N>& cfg, typename Arm::Data& data,
                  const StepInput<Scalar, N, M>& in, StepOutput<Scalar, N>& out);

  const Vec<Scalar, N>& desired_position_rad() const { return q_d_; }
  const Vec<Scalar, N>& desired_velocity_radps() const { return dq_d_; }

 private:
  // Eq. (6): dtheta_d^{i+1} at the measured state, with out.sigma_min and out.status. Out of line,
  // so that its frame (the pseudoinverse, the minors) is gone before the limit stage's begins.
  [[gnu::noinline]] Vec<Scalar, N> reference_velocity(const Arm& model,
                                                      const LawConfig<Scalar, N>& cfg,
                                                      typename Arm::Data& data,
                                                      const StepInput<Scalar, N, M>& in,
                                                      StepOutput<Scalar, N>& out) const;

  // The limit stage on the reference (docs/theory.md, "Limits inside the law"), out of line so that
  // a step without it does not carry its frame. False when the bounds are invalid (step failed).
  [[gnu::noinline]] bool limit_reference(const LawConfig<Scalar, N>& cfg,
                                         const typename Arm::Data& data, bool first,
                                         const Vec<Scalar, N>& servo_pd,
                                         const Vec<Scalar, N>& ddq_d, Vec<Scalar, N>& tau,
                                         Vec<Scalar, N>& dq_d_next,
                                         StepOutput<Scalar, N>& out) const;

  bool started_ = false;
  Vec<Scalar, N> q_d_ = Vec<Scalar, N>::Zero();   // theta_d^i
  Vec<Scalar, N> dq_d_ = Vec<Scalar, N>::Zero();  // dtheta_d^i
};

template <ArmModel Arm>
StepStatus ProposedStep<Arm>::step(const Arm& model, const LawConfig<Scalar, N>& cfg,
                                   typename Arm::Data& data, const StepInput<Scalar, N, M>& in,
                                   StepOutput<Scalar, N>& out) {
  if (!begin_step(in, out)) return out.status;
  const bool first = !started_;
  if (first) {
    q_d_ = in.q_rad;
    dq_d_ = in.dq_radps;
  }
  Vec<Scalar, N> dq_d_next = reference_velocity(model, cfg, data, in, out);  // Eq. (6)
  const Vec<Scalar, N> ddq_d = first
                                   ? Vec<Scalar, N>::Zero()
                                   : Vec<Scalar, N>((dq_d_next - dq_d_) / cfg.period_s);  // Eq. (9)
  out.ddq_command_radps2 = ddq_d;
  const Vec<Scalar, N> servo =
      ddq_d + cfg.joint.kv_per_s * (dq_d_ - in.dq_radps) + cfg.joint.kp_per_s2 * (q_d_ - in.q_rad);
  model.compute_dynamics(data, in.dq_radps);
  Vec<Scalar, N> tau = data.mass * servo + data.bias_Nm;  // Eq. (10)
  if (cfg.limits.enabled &&
      !limit_reference(cfg, data, first, servo - ddq_d, ddq_d, tau, dq_d_next, out))
    return out.status;
  finish_step(cfg, tau, out);
  if (is_fault(out.status)) return out.status;  // keep the reference where it was

  q_d_ += dq_d_ * cfg.period_s;  // Eq. (8)
  dq_d_ = dq_d_next;
  started_ = true;
  return out.status;
}

template <ArmModel Arm>
auto ProposedStep<Arm>::reference_velocity(const Arm& model, const LawConfig<Scalar, N>& cfg,
                                           typename Arm::Data& data,
                                           const StepInput<Scalar, N, M>& in,
                                           StepOutput<Scalar, N>& out) const -> Vec<Scalar, N> {
  model.compute_frames(data, in.q_rad);
  model.compute_kinematics(data, in.dq_radps);
  model.compute_jacobian_partials(data);
  const auto& J = data.J;
  const auto pinv = pseudo_inverse(J, cfg.damping);
  // The undamped J^+ is a right inverse of J, which the minors' one-redundancy path can reuse.
  KnownRightInverse<Scalar, M, N> right_inverse;
  if (!pinv.damped && pinv.sigma_min > Scalar(0))
    right_inverse = {&pinv.matrix, J.norm() / pinv.sigma_min};
  const auto measure =
      minor_measure_with_gradient(J, data.dJ, cfg.minor_epsilon, model.minor_mask(), right_inverse);
  out.sigma_min = pinv.sigma_min;
  out.status = pinv.damped ? StepStatus::kNearSingular : StepStatus::kOk;

  Vec<Scalar, M> dx_cmd = in.target.velocity_mps;
  if (cfg.clik_gain_per_s != Scalar(0)) {
    dx_cmd += cfg.clik_gain_per_s * model.task_error(data, in.target.position_m);
  }
  const Vec<Scalar, N>& ascent =
      cfg.null_space == NullSpaceForm::kLogMeasure ? measure.log_gradient : measure.gradient;
  const Vec<Scalar, N> dq_min_norm = pinv.matrix * dx_cmd;
  Vec<Scalar, N> dq_null = project_onto_null_space(J, pinv.matrix, ascent);
  if (cfg.null_space == NullSpaceForm::kSpeedScaled) {
    const Scalar n = dq_null.norm();
    dq_null =
        n > Scalar(0) ? Vec<Scalar, N>(dq_null * (dq_min_norm.norm() / n)) : Vec<Scalar, N>::Zero();
  }
  return dq_min_norm + cfg.kappa * dq_null;  // Eq. (6)
}

template <ArmModel Arm>
bool ProposedStep<Arm>::limit_reference(const LawConfig<Scalar, N>& cfg,
                                        const typename Arm::Data& data, bool first,
                                        const Vec<Scalar, N>& servo_pd, const Vec<Scalar, N>& ddq_d,
                                        Vec<Scalar, N>& tau, Vec<Scalar, N>& dq_d_next,
                                        StepOutput<Scalar, N>& out) const {
  // The bounds hold the reference (theta_d, dtheta_d), which the servo makes the arm follow: its
  // position after this period is fixed by Eq. (8), its speed is dtheta_d + ddtheta_d dt. On the
  // first step the stage sees the jump of Eq. (6)'s velocity over dt (which Eq. (9)'s
  // ddtheta_d^0 = 0 leaves out), so that a limited reference starts within its bounds.
  const Vec<Scalar, N> q_next = q_d_ + dq_d_ * cfg.period_s;
  const Vec<Scalar, N> tau_0 = data.mass * servo_pd + data.bias_Nm;
  if (first) out.ddq_command_radps2 = (dq_d_next - dq_d_) / cfg.period_s;
  if (!limit_step(cfg, q_next, dq_d_, data.J, data.mass, tau_0, out)) return false;
  if (changes_acceleration(out.limit_status)) {
    tau = data.mass * out.ddq_command_radps2 + tau_0;
    dq_d_next = dq_d_ + out.ddq_command_radps2 * cfg.period_s;
  } else {
    out.ddq_command_radps2 = ddq_d;
  }
  return true;
}

template <ArmModel Arm>
using ProposedLaw = Law<Arm, ProposedStep>;

}  // namespace minorctl
