#pragma once
// The ODrive axes of one simulated arm, as a plant uses them (minorctl-plant, the tests): every
// received frame to every axis, the joint torques they apply and which joints are held, and the
// encoder estimates with the arm's state, each through its joint's gearing (units.hpp).
// Lockstep (docs/protocol.md, "Lockstep without SYNC"): once every axis in closed loop holds a
// command, the plant steps and sends every axis's feedback; an axis that has just entered closed
// loop gets its first feedback at once.
#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "minorctl/bus/drive_bus.hpp"
#include "minorctl/can/outbox.hpp"
#include "minorctl/odrive/simulated_axis.hpp"
#include "minorctl/odrive/units.hpp"

namespace minorctl::odrive {

template <std::size_t MaxAxes = bus::kMaxJointsPerBus>
class SimulatedAxes {
 public:
  bool add(const SimulatedAxisConfig& cfg, const Gearing<double>& gearing) {
    if (count_ == MaxAxes || validate(gearing) != Status::kOk) return false;
    axes_[count_] = SimulatedAxis(cfg);
    gearing_[count_++] = gearing;
    return true;
  }
  std::size_t size() const { return count_; }
  const SimulatedAxis& operator[](std::size_t i) const { return axes_[i]; }
  SimulatedAxis& operator[](std::size_t i) { return axes_[i]; }

  template <std::size_t N>
  void boot(std::uint32_t now_us, can::Outbox<N>& out) {
    for (std::size_t i = 0; i < count_; ++i) axes_[i].boot(now_us, out);
  }
  template <std::size_t N>
  void on_frame(const can::Frame& rx, std::uint32_t now_us, can::Outbox<N>& out) {
    for (std::size_t i = 0; i < count_; ++i) (void)axes_[i].on_frame(rx, now_us, out);
  }
  template <std::size_t N>
  void tick(std::uint32_t now_us, can::Outbox<N>& out) {
    for (std::size_t i = 0; i < count_; ++i) axes_[i].tick(now_us, out);
  }
  // Lockstep: every axis in closed loop holds a command, and one at least is in closed loop.
  bool all_commanded() const {
    bool any = false;
    for (std::size_t i = 0; i < count_; ++i) {
      if (axes_[i].axis_state() != axis_state::kClosedLoopControl) continue;
      if (!axes_[i].has_pending_command()) return false;
      any = true;
    }
    return any;
  }
  // Lockstep: an axis that has just entered closed loop gets its first estimate at once, the
  // others nothing (they send theirs after the next step: one estimate per axis per cycle).
  template <typename Vector, std::size_t N>
  void send_first_feedback(const Vector& q_rad, const Vector& dq_radps, can::Outbox<N>& out) {
    for (std::size_t i = 0; i < count_; ++i) {
      if (!axes_[i].wants_first_feedback()) continue;
      float p = 0, v = 0;
      motor_state(i, q_rad, dq_radps, p, v);
      axes_[i].send_feedback(p, v, out);
    }
  }

  // The joint torque each axis applies (motor torque through the gear).
  template <typename Vector>
  void torques_Nm(Vector& tau) const {
    for (std::size_t i = 0; i < count_; ++i) {
      double t = 0;
      (void)motor_Nm_to_joint_Nm(static_cast<double>(axes_[i].applied_torque_Nm()), gearing_[i], t);
      tau[static_cast<int>(i)] = static_cast<std::remove_cvref_t<decltype(tau[0])>>(t);
    }
  }
  // The same, in the form every plant calls (an MIT motor's torque depends on the state; an axis's not).
  template <typename Vector>
  void torques_Nm(const Vector& /*q_rad*/, const Vector& /*dq_radps*/, Vector& tau) const {
    torques_Nm(tau);
  }
  // Lockstep: nothing to answer outside closed loop (heartbeats come on the axis's timer).
  template <typename Vector, std::size_t N>
  void answer_at_rest(const Vector& /*q_rad*/, const Vector& /*dq_radps*/,
                      can::Outbox<N>& /*out*/) {}

  // Bit i: axis i is not in closed loop, so its joint's brake holds (as the CiA 402 plant's).
  unsigned braked_mask() const {
    unsigned m = 0;
    for (std::size_t i = 0; i < count_; ++i)
      m |= axes_[i].axis_state() != axis_state::kClosedLoopControl ? (1u << i) : 0u;
    return m;
  }
  // Real time: the state the axes' next cyclic estimates report.
  template <typename Vector>
  void set_state(const Vector& q_rad, const Vector& dq_radps) {
    for (std::size_t i = 0; i < count_; ++i) {
      float p = 0, v = 0;
      motor_state(i, q_rad, dq_radps, p, v);
      axes_[i].set_motor_state(p, v);
    }
  }
  // Lockstep: every axis's estimate with the state after the plant's step.
  template <typename Vector, std::size_t N>
  void send_feedback(const Vector& q_rad, const Vector& dq_radps, can::Outbox<N>& out) {
    for (std::size_t i = 0; i < count_; ++i) {
      float p = 0, v = 0;
      motor_state(i, q_rad, dq_radps, p, v);
      axes_[i].send_feedback(p, v, out);
    }
  }

  std::uint32_t malformed_frames() const { return sum(&SimulatedAxis::malformed_frames); }
  std::uint32_t unexpected_frames() const { return sum(&SimulatedAxis::unexpected_frames); }

 private:
  template <typename Vector>
  void motor_state(std::size_t i, const Vector& q_rad, const Vector& dq_radps, float& p_turn,
                   float& v_turnps) const {
    double p = 0, v = 0;
    (void)joint_rad_to_motor_turns(static_cast<double>(q_rad[static_cast<int>(i)]), gearing_[i], p);
    (void)joint_radps_to_motor_turnps(static_cast<double>(dq_radps[static_cast<int>(i)]),
                                      gearing_[i], v);
    p_turn = static_cast<float>(p);
    v_turnps = static_cast<float>(v);
  }
  std::uint32_t sum(std::uint32_t (SimulatedAxis::*counter)() const) const {
    std::uint32_t n = 0;
    for (std::size_t i = 0; i < count_; ++i) n += (axes_[i].*counter)();
    return n;
  }

  std::array<SimulatedAxis, MaxAxes> axes_{};
  std::array<Gearing<double>, MaxAxes> gearing_{};
  std::size_t count_ = 0;
};

}  // namespace minorctl::odrive
