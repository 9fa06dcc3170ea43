#pragma once
// The proposed law (Sec. 3): resolved motion rate with the minor measure in the null space,
// Eq. (6), integrated by Eq. (8), differentiated by Eq. (9), then computed torque, Eq. (10).
//
// Reading of Eqs. (8)-(9) (docs/theory.md): at sample i, with the measured theta^i,
//   dtheta_d^{i+1} = J^+(theta^i) dx_d^i + kappa (I - J^+ J)(theta^i) grad H(theta^i)   (6)
//   ddtheta_d^i    = (dtheta_d^{i+1} - dtheta_d^i) / dt,  ddtheta_d^0 = 0               (9)
//   tau^i          = M {ddtheta_d^i + K'_v (dtheta_d^i - dtheta^i) + K'_p (theta_d^i - theta^i)} + N   (10)
//   theta_d^{i+1}  = theta_d^i + dtheta_d^i dt                                          (8)
// with theta_d^0 = theta^0 and dtheta_d^0 = dtheta^0 taken from the first measurement.
#include "minorctl/core/arm_model.hpp"
#include "minorctl/core/minors.hpp"
#include "minorctl/core/pseudoinverse.hpp"
#include "minorctl/core/step_guard.hpp"

namespace minorctl {

template <ArmModel Arm>
class ProposedLaw {
 public:
  using Scalar = typename Arm::Scalar;
  static constexpr int N = Arm::kJoints;
  static constexpr int M = Arm::kTaskDim;
  using Input = StepInput<Scalar, N, M>;
  using Output = StepOutput<Scalar, N>;
  using Config = LawConfig<Scalar, N>;

  ProposedLaw(const Arm& arm, const Config& cfg) : arm_(arm), cfg_(cfg) {}

  // Forgets theta_d and dtheta_d: the next step starts a new motion from its measurement.
  void reset() { started_ = false; }

  StepStatus step(const Input& in, Output& out) {
    if (!begin_step(in, out)) return out.status;
    const bool first = !started_;
    if (first) {
      q_d_ = in.q_rad;
      dq_d_ = in.dq_radps;
    }
    const auto J = arm_.jacobian(in.q_rad);
    const auto measure = minor_measure_with_gradient(J, arm_.jacobian_partials(in.q_rad), cfg_.minor_epsilon);
    const auto pinv = pseudo_inverse(J, cfg_.damping);
    out.sigma_min = pinv.sigma_min;
    out.status = pinv.damped ? StepStatus::kNearSingular : StepStatus::kOk;

    Vec<Scalar, M> dx_cmd = in.target.velocity_mps;
    if (cfg_.clik_gain_per_s != Scalar(0)) {
      dx_cmd += cfg_.clik_gain_per_s * (in.target.position_m - arm_.forward_kinematics(in.q_rad));
    }
    const Vec<Scalar, N> dq_d_next =
        pinv.matrix * dx_cmd + cfg_.kappa * (null_space_projector(J, pinv.matrix) * measure.gradient);  // Eq. (6)
    const Vec<Scalar, N> ddq_d =
        first ? Vec<Scalar, N>::Zero() : Vec<Scalar, N>((dq_d_next - dq_d_) / cfg_.period_s);  // Eq. (9)
    out.ddq_command_radps2 = ddq_d;
    const Vec<Scalar, N> servo = ddq_d + cfg_.joint.kv_per_s * (dq_d_ - in.dq_radps) +
                                 cfg_.joint.kp_per_s2 * (q_d_ - in.q_rad);
    const Vec<Scalar, N> tau =
        arm_.mass_matrix(in.q_rad) * servo + arm_.bias_torque(in.q_rad, in.dq_radps);  // Eq. (10)
    finish_step(cfg_, tau, out);
    if (is_fault(out.status)) return out.status;  // keep the reference where it was

    q_d_ += dq_d_ * cfg_.period_s;  // Eq. (8)
    dq_d_ = dq_d_next;
    started_ = true;
    return out.status;
  }

  const Vec<Scalar, N>& desired_position_rad() const { return q_d_; }
  const Vec<Scalar, N>& desired_velocity_radps() const { return dq_d_; }

 private:
  Arm arm_;
  Config cfg_;
  bool started_ = false;
  Vec<Scalar, N> q_d_ = Vec<Scalar, N>::Zero();   // theta_d^i
  Vec<Scalar, N> dq_d_ = Vec<Scalar, N>::Zero();  // dtheta_d^i
};

}  // namespace minorctl
