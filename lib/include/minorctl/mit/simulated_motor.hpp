#pragma once
// One MIT-mode motor (bgkatz/motorcontrol firmware, CubeMars AK in MIT mode) as seen from the bus.
// It holds no physics: the plant gives it the motor's state and takes from it the torque to apply.
// Timing is the caller's (free-running u32 microseconds, wrap-safe).
//
// What it follows (bgkatz/motorcontrol 3586419, Core/Src/stm32f4xx_it.c, fsm.c, foc.c):
//  - a regular command is stored in any mode (so entering motor mode replays it, the pitfall a
//    host avoids by sending a zero command first) and resets the command timeout;
//  - enter motor mode (FF..FC) from rest; exit (FF..FD) back to rest, with every command zeroed;
//    set zero (FF..FE) acts only in rest mode (here: counted as unexpected in motor mode). The
//    firmware's silence of about 1 s after zeroing (a flash write) is not modelled;
//  - the firmware answers every frame it receives, in rest mode too, before acting on it (the
//    reply carries the state before the frame). reply_in_rest_mode = false models a motor that is
//    silent until in motor mode;
//  - in motor mode, tau = kp (p_des - p) + kd (v_des - v) + t_ff, limited to +-t_max (the current
//    limit); the firmware's low-pass on t_ff is not modelled;
//  - after command_timeout_us without a regular command in motor mode (CAN_TIMEOUT loop cycles)
//    every command is zeroed: limp, still in motor mode;
//  - reported position, velocity and torque go through float_to_uint unclamped and the packer's
//    modulo: beyond +-max they wrap (13 rad on a +-12.5 rad range reads as about -12 rad).
// Lockstep (lockstep = true): special frames are answered at once, commands only when the plant
// calls send_feedback() with the state after its step. Otherwise each frame is answered at once
// with the state last given to set_state().
// A frame for this motor with a dlc other than 8 is malformed (the firmware reads 8 bytes anyway).
#include <cstdint>

#include "minorctl/bus/rx_verdict.hpp"
#include "minorctl/can/frame.hpp"
#include "minorctl/can/outbox.hpp"
#include "minorctl/mit/codec.hpp"

namespace minorctl::mit {

struct SimulatedMotorConfig {
  std::uint8_t motor_id = 1;
  std::uint32_t master_id = kDefaultMasterId;
  Ranges ranges = kAk80_9;
  ReplyFormat reply_format = ReplyFormat::kKatz;
  bool reply_in_rest_mode = true;  // the Katz firmware answers in any mode
  bool lockstep = true;
  std::uint32_t command_timeout_us =
      25'000;                       // CAN_TIMEOUT default 1000 cycles of the 40 kHz loop; 0 = none
  float bus_voltage_V = 24.0f;      // reported in the 7-byte format
  std::uint8_t temperature_C = 30;  // reported in the 8-byte format
};

enum class MotorMode : std::uint8_t { kRest, kMotor };

class SimulatedMotor {
 public:
  SimulatedMotor() : SimulatedMotor(SimulatedMotorConfig{}) {}
  explicit SimulatedMotor(const SimulatedMotorConfig& cfg) : cfg_(cfg) {}

  const SimulatedMotorConfig& config() const { return cfg_; }
  std::uint8_t motor_id() const { return cfg_.motor_id; }

  template <std::size_t N>
  bus::RxVerdict on_frame(const can::Frame& rx, std::uint32_t now_us, can::Outbox<N>& out) {
    tick(now_us);
    if (rx.id != cfg_.motor_id) return bus::RxVerdict::kNotForMe;
    if (rx.dlc != 8) return count(bus::RxVerdict::kMalformed);
    Special s{};
    if (decode_special(rx, cfg_.motor_id, s) == Status::kOk) {
      reply(out);  // before acting, as the firmware
      switch (s) {
        case Special::kEnterMotorMode:
          if (mode_ == MotorMode::kRest) {
            mode_ = MotorMode::kMotor;
            limp_ = false;
            motor_mode_since_us_ = now_us;
          }
          return bus::RxVerdict::kUsed;
        case Special::kExitMotorMode:
          mode_ = MotorMode::kRest;
          command_ = Command{};
          pending_ = false;
          return bus::RxVerdict::kUsed;
        case Special::kSetZero:
          if (mode_ != MotorMode::kRest) return count(bus::RxVerdict::kUnexpected);
          zero_offset_rad_ += p_rad_;
          p_rad_ = 0.0f;
          return bus::RxVerdict::kUsed;
      }
    }
    Command c{};
    if (decode_command(rx, cfg_.motor_id, cfg_.ranges, c) != Status::kOk)
      return count(bus::RxVerdict::kMalformed);
    command_ = c;
    ++commands_;
    last_command_us_ = now_us;
    limp_ = false;
    if (cfg_.lockstep) {
      pending_ = true;
    } else {
      reply(out);
    }
    return bus::RxVerdict::kUsed;
  }

  // The command timeout (call with the plant's time; on_frame() calls it too).
  void tick(std::uint32_t now_us) {
    if (mode_ != MotorMode::kMotor || cfg_.command_timeout_us == 0 || limp_) return;
    const std::uint32_t since = static_cast<std::uint32_t>(now_us - motor_mode_since_us_);
    const std::uint32_t quiet = static_cast<std::uint32_t>(now_us - last_command_us_);
    if ((quiet < since ? quiet : since) >= cfg_.command_timeout_us) {
      command_ = Command{};
      limp_ = true;
      ++timeouts_;
    }
  }

  // The plant's state of the motor (output side, before this motor's zero offset).
  void set_state(float p_rad, float v_radps) {
    p_rad_ = p_rad - zero_offset_rad_;
    v_radps_ = v_radps;
  }
  // Lockstep: the reply to the held command with the state after the plant's step.
  template <std::size_t N>
  void send_feedback(float p_rad, float v_radps, can::Outbox<N>& out) {
    set_state(p_rad, v_radps);
    pending_ = false;
    reply(out);
  }
  bool has_pending_command() const { return pending_; }

  // The torque the motor applies at this state: zero in rest mode.
  float applied_torque_Nm(float p_rad, float v_radps) const {
    if (mode_ != MotorMode::kMotor) return 0.0f;
    const float p = p_rad - zero_offset_rad_;
    const float tau = command_.kp_Nm_per_rad * (command_.p_des_rad - p) +
                      command_.kd_Nm_s_per_rad * (command_.v_des_radps - v_radps) +
                      command_.t_ff_Nm;
    if (!(tau == tau)) return 0.0f;
    return tau > cfg_.ranges.t_max_Nm ? cfg_.ranges.t_max_Nm
                                      : (tau < -cfg_.ranges.t_max_Nm ? -cfg_.ranges.t_max_Nm : tau);
  }

  // Fault injection: the error code of the 8-byte reply; a motor that stops answering.
  void set_error_code(std::uint8_t code) { error_code_ = code; }
  void set_silent(bool silent) { silent_ = silent; }

  MotorMode mode() const { return mode_; }
  bool limp() const { return limp_; }
  const Command& command() const { return command_; }
  float zero_offset_rad() const { return zero_offset_rad_; }
  std::uint32_t malformed_frames() const { return malformed_; }
  std::uint32_t unexpected_frames() const { return unexpected_; }
  std::uint32_t commands_received() const { return commands_; }
  std::uint32_t replies_sent() const { return replies_; }
  std::uint32_t timeouts() const { return timeouts_; }

 private:
  bus::RxVerdict count(bus::RxVerdict v) {
    if (v == bus::RxVerdict::kMalformed) ++malformed_;
    if (v == bus::RxVerdict::kUnexpected) ++unexpected_;
    return v;
  }

  // The reply as the firmware packs it: unclamped float_to_uint, modulo the field width.
  template <std::size_t N>
  void reply(can::Outbox<N>& out) {
    if (silent_ || (mode_ == MotorMode::kRest && !cfg_.reply_in_rest_mode)) return;
    const Ranges& g = cfg_.ranges;
    RawReply r{};
    r.motor_id = cfg_.motor_id;
    r.p = wire_bits(float_to_uint(p_rad_, -g.p_max_rad, g.p_max_rad, kPositionBits), kPositionBits);
    r.v = wire_bits(float_to_uint(v_radps_, -g.v_max_radps, g.v_max_radps, kVelocityBits),
                    kVelocityBits);
    // Within +-t_max by construction, so it cannot carry into the velocity's nibble as an
    // overflowing t_int would in the firmware's packer.
    r.t = wire_bits(float_to_uint(applied_torque_Nm(p_rad_ + zero_offset_rad_, v_radps_),
                                  -g.t_max_Nm, g.t_max_Nm, kTorqueBits),
                    kTorqueBits);
    r.format = cfg_.reply_format;
    if (r.format == ReplyFormat::kKatzBusVoltage) {
      r.byte6 = static_cast<std::uint8_t>(
          wire_bits(float_to_uint(cfg_.bus_voltage_V, 0.0f, kBusVoltageMax_V, kBusVoltageBits),
                    kBusVoltageBits));
    }
    if (r.format == ReplyFormat::kCubeMars) {
      r.byte6 = cfg_.temperature_C;
      r.byte7 = error_code_;
    }
    can::Frame f;
    if (encode_reply_raw(r, cfg_.master_id, f) == Status::kOk && out.push(f)) ++replies_;
  }

  SimulatedMotorConfig cfg_;
  MotorMode mode_ = MotorMode::kRest;
  Command command_{};
  bool pending_ = false;
  bool limp_ = false;
  bool silent_ = false;
  std::uint8_t error_code_ = 0;
  float p_rad_ = 0.0f, v_radps_ = 0.0f;  // after the zero offset
  float zero_offset_rad_ = 0.0f;
  std::uint32_t last_command_us_ = 0, motor_mode_since_us_ = 0;
  std::uint32_t malformed_ = 0, unexpected_ = 0, commands_ = 0, replies_ = 0, timeouts_ = 0;
};

}  // namespace minorctl::mit
