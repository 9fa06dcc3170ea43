#pragma once
// The MIT-mode motors of one simulated arm, as a plant uses them (minorctl-plant, the tests):
// every received frame to every motor, the joint torques they apply at the arm's state and which
// joints are held, and the replies with the arm's state, each through its joint's gearing
// (gearing.hpp). Lockstep (docs/protocol.md, "Lockstep without SYNC"): once every motor in motor
// mode holds a command, the plant steps and every motor replies with the state after the step; a
// motor in rest mode answers at once (answer_at_rest()).
#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "minorctl/bus/drive_bus.hpp"
#include "minorctl/can/outbox.hpp"
#include "minorctl/mit/gearing.hpp"
#include "minorctl/mit/simulated_motor.hpp"

namespace minorctl::mit {

struct MotorGearing {
  float ratio = 1.0f;
  std::int8_t sign = 1;
};

template <std::size_t MaxMotors = bus::kMaxJointsPerBus>
class SimulatedMotors {
 public:
  bool add(const SimulatedMotorConfig& cfg, const MotorGearing& g) {
    if (count_ == MaxMotors || !(g.ratio > 0.0f) || (g.sign != 1 && g.sign != -1)) return false;
    motors_[count_] = SimulatedMotor(cfg);
    gearing_[count_++] = g;
    return true;
  }
  std::size_t size() const { return count_; }
  const SimulatedMotor& operator[](std::size_t i) const { return motors_[i]; }
  SimulatedMotor& operator[](std::size_t i) { return motors_[i]; }

  template <std::size_t N>
  void on_frame(const can::Frame& rx, std::uint32_t now_us, can::Outbox<N>& out) {
    for (std::size_t i = 0; i < count_; ++i) (void)motors_[i].on_frame(rx, now_us, out);
  }
  // The command timeout of every motor (a motor sends nothing on its own).
  template <std::size_t N>
  void tick(std::uint32_t now_us, can::Outbox<N>& /*out*/) {
    for (std::size_t i = 0; i < count_; ++i) motors_[i].tick(now_us);
  }
  // A motor boots silent, in rest mode.
  template <std::size_t N>
  void boot(std::uint32_t /*now_us*/, can::Outbox<N>& /*out*/) {}
  // Lockstep: the first reply of motor mode is the one to enter-motor-mode, sent at once by the motor.
  template <typename Vector, std::size_t N>
  void send_first_feedback(const Vector& /*q_rad*/, const Vector& /*dq_radps*/,
                           can::Outbox<N>& /*out*/) {}
  // Lockstep: every motor in motor mode holds a command, and one at least is in motor mode.
  bool all_commanded() const {
    bool any = false;
    for (std::size_t i = 0; i < count_; ++i) {
      if (motors_[i].mode() != MotorMode::kMotor) continue;
      if (!motors_[i].has_pending_command()) return false;
      any = true;
    }
    return any;
  }

  // The joint torque each motor applies at the arm's state (its impedance law through the gear).
  template <typename Vector>
  void torques_Nm(const Vector& q_rad, const Vector& dq_radps, Vector& tau) const {
    using Scalar = std::remove_cvref_t<decltype(tau[0])>;
    for (std::size_t i = 0; i < count_; ++i) {
      float p = 0, v = 0;
      motor_state(i, q_rad, dq_radps, p, v);
      const MotorGearing& g = gearing_[i];
      tau[static_cast<int>(i)] = motor_torque_to_joint(
          static_cast<Scalar>(motors_[i].applied_torque_Nm(p, v)), g.ratio, g.sign);
    }
  }
  // Bit i: motor i is in rest mode, so its joint's brake holds (as the CiA 402 plant's).
  unsigned braked_mask() const {
    unsigned m = 0;
    for (std::size_t i = 0; i < count_; ++i)
      m |= motors_[i].mode() != MotorMode::kMotor ? (1u << i) : 0u;
    return m;
  }
  // The state the motors' next replies report (special frames, and every reply in real time).
  template <typename Vector>
  void set_state(const Vector& q_rad, const Vector& dq_radps) {
    for (std::size_t i = 0; i < count_; ++i) {
      float p = 0, v = 0;
      motor_state(i, q_rad, dq_radps, p, v);
      motors_[i].set_state(p, v);
    }
  }
  // Lockstep: every motor replies with the state after the plant's step.
  template <typename Vector, std::size_t N>
  void send_feedback(const Vector& q_rad, const Vector& dq_radps, can::Outbox<N>& out) {
    for (std::size_t i = 0; i < count_; ++i) {
      float p = 0, v = 0;
      motor_state(i, q_rad, dq_radps, p, v);
      if (motors_[i].has_pending_command())
        motors_[i].send_feedback(p, v, out);
      else
        motors_[i].set_state(p, v);
    }
  }

  // Lockstep: a motor in rest mode does not move the arm, so a command it holds (the host's zero
  // commands of bring-up) is answered at once with the arm's state.
  template <typename Vector, std::size_t N>
  void answer_at_rest(const Vector& q_rad, const Vector& dq_radps, can::Outbox<N>& out) {
    for (std::size_t i = 0; i < count_; ++i) {
      if (motors_[i].mode() == MotorMode::kMotor || !motors_[i].has_pending_command()) continue;
      float p = 0, v = 0;
      motor_state(i, q_rad, dq_radps, p, v);
      motors_[i].send_feedback(p, v, out);
    }
  }

  std::uint32_t malformed_frames() const { return sum(&SimulatedMotor::malformed_frames); }
  std::uint32_t unexpected_frames() const { return sum(&SimulatedMotor::unexpected_frames); }

 private:
  template <typename Vector>
  void motor_state(std::size_t i, const Vector& q_rad, const Vector& dq_radps, float& p,
                   float& v) const {
    const MotorGearing& g = gearing_[i];
    p = static_cast<float>(
        joint_to_motor(static_cast<double>(q_rad[static_cast<int>(i)]), g.ratio, g.sign));
    v = static_cast<float>(
        joint_to_motor(static_cast<double>(dq_radps[static_cast<int>(i)]), g.ratio, g.sign));
  }
  std::uint32_t sum(std::uint32_t (SimulatedMotor::*counter)() const) const {
    std::uint32_t n = 0;
    for (std::size_t i = 0; i < count_; ++i) n += (motors_[i].*counter)();
    return n;
  }

  std::array<SimulatedMotor, MaxMotors> motors_{};
  std::array<MotorGearing, MaxMotors> gearing_{};
  std::size_t count_ = 0;
};

}  // namespace minorctl::mit
