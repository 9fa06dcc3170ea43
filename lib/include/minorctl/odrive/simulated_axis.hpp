#pragma once
// One ODrive axis on the bus as a host sees it, CAN Simple with the 0.6 firmware layout
// (messages.hpp): heartbeat and encoder estimates on its own timers, Set_Axis_State,
// Set_Controller_Mode, Set_Input_Torque, Estop, Clear_Errors, and the watchdog. It holds no
// physics: the plant gives it the motor's position and velocity and takes from it the motor
// torque to apply. Times are a free-running u32 microsecond clock (wrap-safe), the caller's.
//
// What the simulator chooses where the firmware's behaviour is not written down:
//  - every change of axis_state or axis_error sends a heartbeat at once (on entering
//    CLOSED_LOOP_CONTROL this lets the host see state 8 without waiting a period);
//  - Set_Axis_State(CLOSED_LOOP_CONTROL) with an axis_error set leaves the axis in IDLE with
//    procedure_result DISARMED; only IDLE and CLOSED_LOOP_CONTROL are simulated, other requested
//    states are unexpected;
//  - entering IDLE (request, Estop, watchdog) zeroes the input torque, so that closed loop
//    never starts with the torque of an earlier session;
//  - the watchdog runs in CLOSED_LOOP_CONTROL only;
//  - a Get_Encoder_Estimates of dlc 0 (a host's request: the codec has no RTR bit) is answered
//    with the latest estimate.
// Lockstep (estimate_period_us = 0): the plant calls send_feedback() after each integration
// step, and once after the axis enters closed loop (wants_first_feedback()).
#include <cstddef>
#include <cstdint>

#include "minorctl/bus/rx_verdict.hpp"
#include "minorctl/can/outbox.hpp"
#include "minorctl/odrive/ids.hpp"
#include "minorctl/odrive/messages.hpp"

namespace minorctl::odrive {

struct SimulatedAxisConfig {
  std::uint8_t node = 1;
  std::uint32_t heartbeat_period_us =
      100'000;                           // 0.6 default axis0.config.can.heartbeat_msg_rate_ms = 100
  std::uint32_t estimate_period_us = 0;  // 0: off (lockstep: the plant sends them)
  std::uint32_t watchdog_timeout_us = 0;  // 0: watchdog off
};

class SimulatedAxis {
 public:
  // The modes an axis powers up with (0.6: POSITION_CONTROL, PASSTHROUGH): torque needs the host's Set_Controller_Mode.
  static constexpr std::uint32_t kPowerOnControlMode = 3;
  static constexpr std::uint32_t kPowerOnInputMode = input_mode::kPassthrough;

  SimulatedAxis() : SimulatedAxis(SimulatedAxisConfig{}) {}
  explicit SimulatedAxis(const SimulatedAxisConfig& cfg) : cfg_(cfg) {}

  const SimulatedAxisConfig& config() const { return cfg_; }
  std::uint8_t node() const { return cfg_.node; }

  // Power on: IDLE, no error, power-on modes, one heartbeat.
  template <std::size_t N>
  void boot(std::uint32_t now_us, can::Outbox<N>& out) {
    state_ = axis_state::kIdle;
    error_ = axis_error::kNone;
    procedure_result_ = procedure_result::kSuccess;
    control_mode_ = kPowerOnControlMode;
    input_mode_ = kPowerOnInputMode;
    input_torque_Nm_ = 0;
    pending_ = false;
    first_feedback_ = false;
    last_heartbeat_us_ = last_estimate_us_ = last_fed_us_ = now_us;
    send_heartbeat(now_us, out);
  }

  // Every received frame. Each frame to this axis's node feeds the watchdog, whatever it is.
  template <std::size_t N>
  bus::RxVerdict on_frame(const can::Frame& rx, std::uint32_t now_us, can::Outbox<N>& out) {
    ArbitrationId a;
    if (split_id(rx.id, a) != Status::kOk || a.node != cfg_.node) return bus::RxVerdict::kNotForMe;
    last_fed_us_ = now_us;
    if (!is_known_command(a.command)) return bus::RxVerdict::kNotForMe;  // commands not simulated
    const Command c = static_cast<Command>(a.command);
    if (c == Command::kGetEncoderEstimates && rx.dlc == 0) {
      send_estimate(out);
      return bus::RxVerdict::kUsed;
    }
    Message m;
    if (decode(rx, m) != Status::kOk) return count(bus::RxVerdict::kMalformed);
    switch (c) {
      case Command::kHeartbeat:
      case Command::kGetEncoderEstimates:
      case Command::kGetTorques:
        return count(bus::RxVerdict::kUnexpected);  // another axis on our id
      case Command::kEstop:
        error_ |= axis_error::kEstopRequested;
        enter_idle(now_us, out);
        return bus::RxVerdict::kUsed;
      case Command::kClearErrors:
        if (error_ != axis_error::kNone) {
          error_ = axis_error::kNone;
          send_heartbeat(now_us, out);
        }
        return bus::RxVerdict::kUsed;
      case Command::kSetControllerMode:
        control_mode_ = m.set_controller_mode.control_mode;
        input_mode_ = m.set_controller_mode.input_mode;
        return bus::RxVerdict::kUsed;
      case Command::kSetInputTorque:
        input_torque_Nm_ = m.set_input_torque.torque_Nm;
        pending_ = true;
        return bus::RxVerdict::kUsed;
      case Command::kSetAxisState:
        return request_state(m.set_axis_state.requested_state, now_us, out);
    }
    return bus::RxVerdict::kNotForMe;
  }

  // Lockstep: the motor state after the plant's step, sent as Get_Encoder_Estimates at once.
  template <std::size_t N>
  void send_feedback(float position_turn, float velocity_turnps, can::Outbox<N>& out) {
    set_motor_state(position_turn, velocity_turnps);
    send_estimate(out);
  }
  // Real time: the motor state the next cyclic estimate reports.
  void set_motor_state(float position_turn, float velocity_turnps) {
    position_turn_ = position_turn;
    velocity_turnps_ = velocity_turnps;
  }

  // Cyclic heartbeat and estimates; the watchdog.
  template <std::size_t N>
  void tick(std::uint32_t now_us, can::Outbox<N>& out) {
    if (cfg_.watchdog_timeout_us != 0 && state_ == axis_state::kClosedLoopControl &&
        static_cast<std::uint32_t>(now_us - last_fed_us_) >= cfg_.watchdog_timeout_us) {
      error_ |= axis_error::kWatchdogTimerExpired;
      enter_idle(now_us, out);
    }
    if (cfg_.heartbeat_period_us != 0 &&
        static_cast<std::uint32_t>(now_us - last_heartbeat_us_) >= cfg_.heartbeat_period_us) {
      send_heartbeat(now_us, out);
    }
    if (cfg_.estimate_period_us != 0 &&
        static_cast<std::uint32_t>(now_us - last_estimate_us_) >= cfg_.estimate_period_us) {
      last_estimate_us_ = now_us;
      send_estimate(out);
    }
  }

  // The motor torque the power stage applies: the input torque in closed loop with torque control.
  float applied_torque_Nm() const {
    return state_ == axis_state::kClosedLoopControl && control_mode_ == control_mode::kTorqueControl
               ? input_torque_Nm_
               : 0.0f;
  }
  // A Set_Input_Torque arrived since the last estimate was sent.
  bool has_pending_command() const { return pending_; }
  // Lockstep: the axis entered closed loop and has sent no estimate since.
  bool wants_first_feedback() const { return first_feedback_; }

  std::uint8_t axis_state() const { return state_; }
  std::uint32_t axis_error() const { return error_; }
  std::uint8_t procedure_result() const { return procedure_result_; }
  std::uint32_t control_mode() const { return control_mode_; }
  std::uint32_t input_mode() const { return input_mode_; }
  float input_torque_Nm() const { return input_torque_Nm_; }
  std::uint32_t malformed_frames() const { return malformed_; }
  std::uint32_t unexpected_frames() const { return unexpected_; }
  std::uint32_t heartbeats_sent() const { return heartbeats_sent_; }
  std::uint32_t estimates_sent() const { return estimates_sent_; }

 private:
  bus::RxVerdict count(bus::RxVerdict v) {
    if (v == bus::RxVerdict::kMalformed) ++malformed_;
    if (v == bus::RxVerdict::kUnexpected) ++unexpected_;
    return v;
  }

  template <std::size_t N>
  bus::RxVerdict request_state(std::uint32_t requested, std::uint32_t now_us, can::Outbox<N>& out) {
    if (requested == axis_state::kIdle) {
      enter_idle(now_us, out);
      return bus::RxVerdict::kUsed;
    }
    if (requested != axis_state::kClosedLoopControl) return count(bus::RxVerdict::kUnexpected);
    if (state_ == axis_state::kClosedLoopControl) return bus::RxVerdict::kUsed;
    if (error_ != axis_error::kNone) {
      procedure_result_ = procedure_result::kDisarmed;
      send_heartbeat(now_us, out);
      return bus::RxVerdict::kUsed;
    }
    state_ = axis_state::kClosedLoopControl;
    procedure_result_ = procedure_result::kSuccess;
    first_feedback_ = true;
    send_heartbeat(now_us, out);
    return bus::RxVerdict::kUsed;
  }

  template <std::size_t N>
  void enter_idle(std::uint32_t now_us, can::Outbox<N>& out) {
    state_ = axis_state::kIdle;
    input_torque_Nm_ = 0;
    first_feedback_ = false;
    send_heartbeat(now_us,
                   out);  // the state or the error changed (a repeated IDLE request: harmless)
  }

  template <std::size_t N>
  void send_heartbeat(std::uint32_t now_us, can::Outbox<N>& out) {
    last_heartbeat_us_ = now_us;
    can::Frame f;
    if (encode(Heartbeat{cfg_.node, error_, state_, procedure_result_, false}, f) == Status::kOk) {
      out.push(f);
      ++heartbeats_sent_;
    }
  }
  template <std::size_t N>
  void send_estimate(can::Outbox<N>& out) {
    pending_ = false;
    first_feedback_ = false;
    can::Frame f;
    if (encode(EncoderEstimates{cfg_.node, position_turn_, velocity_turnps_}, f) == Status::kOk) {
      out.push(f);
      ++estimates_sent_;
    }
  }

  SimulatedAxisConfig cfg_;
  std::uint8_t state_ = axis_state::kUndefined;
  std::uint32_t error_ = axis_error::kNone;
  std::uint8_t procedure_result_ = procedure_result::kSuccess;
  std::uint32_t control_mode_ = kPowerOnControlMode;
  std::uint32_t input_mode_ = kPowerOnInputMode;
  float input_torque_Nm_ = 0;
  float position_turn_ = 0;
  float velocity_turnps_ = 0;
  bool pending_ = false;
  bool first_feedback_ = false;
  std::uint32_t last_heartbeat_us_ = 0;
  std::uint32_t last_estimate_us_ = 0;
  std::uint32_t last_fed_us_ = 0;
  std::uint32_t malformed_ = 0;
  std::uint32_t unexpected_ = 0;
  std::uint32_t heartbeats_sent_ = 0;
  std::uint32_t estimates_sent_ = 0;
};

}  // namespace minorctl::odrive
