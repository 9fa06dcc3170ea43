#pragma once
// ODrive "CAN Simple" messages for torque control, 0.6 firmware layout. Sources: ODrive's
// docs/can-protocol and its 0.6 DBC as generated into odriverobotics/ros_odrive
// odrive_base/include/can_simple_messages.hpp, and the 0.6 enums (odrive_base/include/odrive_enums.h).
// The 0.5 firmware differs (heartbeat flags instead of procedure_result, Clear_Errors with dlc 0,
// other axis error bits such as WATCHDOG_TIMER_EXPIRED = 0x800): this codec does not speak 0.5.
//
// Little endian; floats are IEEE-754 binary32 carried bit for bit (std::bit_cast). A non-finite
// float is refused in both directions: NaN torque must never reach a drive, and a NaN estimate is
// no estimate. Every decoder checks the command and the dlc and writes its output only on kOk.
//
//   cmd  name                   dlc   payload
//   0x01 Heartbeat              8     u32 axis_error, u8 axis_state, u8 procedure_result, bit 48 trajectory_done
//   0x02 Estop                  0
//   0x07 Set_Axis_State         8     u32 requested state (decoded from dlc 4 or 8, see below)
//   0x09 Get_Encoder_Estimates  8     f32 pos_estimate [turn], f32 vel_estimate [turn/s]
//   0x0B Set_Controller_Mode    8     u32 control_mode, u32 input_mode
//   0x0E Set_Input_Torque       8     f32 input_torque [N m] in bytes 0-3, bytes 4-7 zero
//   0x18 Clear_Errors           1     u8 identify
//   0x1C Get_Torques            8     f32 torque_target [N m], f32 torque_estimate [N m]
//
// Set_Input_Torque is sent with dlc 8 because the DBC declares 8 (a DBC-driven bus monitor or
// logger decodes by that length), and decoded from dlc 4 or 8 because many hosts send only the
// float's 4 bytes and the firmware reads only bytes 0-3. Set_Axis_State, a lone u32 too, is
// treated the same way for the same reason.
#include <bit>
#include <cstdint>

#include "minorctl/can/bytes.hpp"
#include "minorctl/can/frame.hpp"
#include "minorctl/odrive/ids.hpp"
#include "minorctl/odrive/status.hpp"

namespace minorctl::odrive {

// ODrive.Axis.AxisState (the values a torque-control host needs).
namespace axis_state {
inline constexpr std::uint8_t kUndefined = 0;
inline constexpr std::uint8_t kIdle = 1;
inline constexpr std::uint8_t kClosedLoopControl = 8;
}  // namespace axis_state

// ODrive.Error, 0.6 values (the axis_error of the heartbeat).
namespace axis_error {
inline constexpr std::uint32_t kNone = 0;
inline constexpr std::uint32_t kInitializing = 0x00000001u;
inline constexpr std::uint32_t kSystemLevel = 0x00000002u;
inline constexpr std::uint32_t kMissingInput = 0x00000040u;
inline constexpr std::uint32_t kDcBusUnderVoltage = 0x00000200u;
inline constexpr std::uint32_t kCurrentLimitViolation = 0x00001000u;
inline constexpr std::uint32_t kWatchdogTimerExpired = 0x01000000u;
inline constexpr std::uint32_t kEstopRequested = 0x02000000u;
}  // namespace axis_error

// ODrive.ProcedureResult (heartbeat byte 5).
namespace procedure_result {
inline constexpr std::uint8_t kSuccess = 0;
inline constexpr std::uint8_t kBusy = 1;
inline constexpr std::uint8_t kCancelled = 2;
inline constexpr std::uint8_t kDisarmed = 3;
}  // namespace procedure_result

namespace control_mode {
inline constexpr std::uint32_t kTorqueControl = 1;
}  // namespace control_mode
namespace input_mode {
inline constexpr std::uint32_t kPassthrough = 1;
}  // namespace input_mode

struct Heartbeat {
  std::uint8_t node = 0;
  std::uint32_t axis_error = 0;
  std::uint8_t axis_state = 0;
  std::uint8_t procedure_result = 0;
  bool trajectory_done = false;
  constexpr bool operator==(const Heartbeat&) const = default;
};
struct Estop {
  std::uint8_t node = 0;
  constexpr bool operator==(const Estop&) const = default;
};
struct SetAxisState {
  std::uint8_t node = 0;
  std::uint32_t requested_state = 0;
  constexpr bool operator==(const SetAxisState&) const = default;
};
struct EncoderEstimates {
  std::uint8_t node = 0;
  float position_turn = 0;
  float velocity_turnps = 0;
  constexpr bool operator==(const EncoderEstimates&) const = default;
};
struct SetControllerMode {
  std::uint8_t node = 0;
  std::uint32_t control_mode = 0;
  std::uint32_t input_mode = 0;
  constexpr bool operator==(const SetControllerMode&) const = default;
};
struct SetInputTorque {
  std::uint8_t node = 0;
  float torque_Nm = 0;  // motor side
  constexpr bool operator==(const SetInputTorque&) const = default;
};
struct ClearErrors {
  std::uint8_t node = 0;
  std::uint8_t identify = 0;
  constexpr bool operator==(const ClearErrors&) const = default;
};
struct Torques {
  std::uint8_t node = 0;
  float target_Nm = 0;
  float estimate_Nm = 0;
  constexpr bool operator==(const Torques&) const = default;
};

// The dlc each message is sent with.
inline constexpr std::uint8_t kHeartbeatDlc = 8;
inline constexpr std::uint8_t kEstopDlc = 0;
inline constexpr std::uint8_t kSetAxisStateDlc = 8;
inline constexpr std::uint8_t kEncoderEstimatesDlc = 8;
inline constexpr std::uint8_t kSetControllerModeDlc = 8;
inline constexpr std::uint8_t kSetInputTorqueDlc = 8;
inline constexpr std::uint8_t kClearErrorsDlc = 1;
inline constexpr std::uint8_t kTorquesDlc = 8;

namespace detail {

// Without <cmath>, so that it stays constexpr: NaN and the infinities give x - x = NaN.
constexpr bool is_finite(float x) { return (x - x) == (x - x); }

constexpr void put_f32(can::le::Bytes& d, std::size_t at, float v) {
  can::le::put_u32(d, at, std::bit_cast<std::uint32_t>(v));
}
constexpr float get_f32(const can::le::Bytes& d, std::size_t at) {
  return std::bit_cast<float>(can::le::get_u32(d, at));
}

// A frame of `command` for `node`, all data bytes zero.
constexpr Status start_frame(std::uint8_t node, Command command, std::uint8_t dlc, can::Frame& f) {
  std::uint32_t id = 0;
  if (const Status s = make_id(node, command, id); s != Status::kOk) return s;
  f = can::Frame{};
  f.id = id;
  f.dlc = dlc;
  return Status::kOk;
}

// The node of a frame of `command`, or why the frame is not one.
constexpr Status check_frame(const can::Frame& f, Command command, std::uint8_t& node) {
  ArbitrationId a;
  if (const Status s = split_id(f.id, a); s != Status::kOk) return s;
  if (a.command != static_cast<std::uint8_t>(command)) return Status::kWrongCommand;
  node = a.node;
  return Status::kOk;
}

}  // namespace detail

// --- encoders --------------------------------------------------------------------------------

constexpr Status encode(const Heartbeat& m, can::Frame& out) {
  can::Frame f;
  if (const Status s = detail::start_frame(m.node, Command::kHeartbeat, kHeartbeatDlc, f);
      s != Status::kOk)
    return s;
  can::le::put_u32(f.data, 0, m.axis_error);
  f.data[4] = m.axis_state;
  f.data[5] = m.procedure_result;
  f.data[6] = static_cast<std::uint8_t>(m.trajectory_done ? 1u : 0u);
  out = f;
  return Status::kOk;
}
constexpr Status encode(const Estop& m, can::Frame& out) {
  can::Frame f;
  if (const Status s = detail::start_frame(m.node, Command::kEstop, kEstopDlc, f); s != Status::kOk)
    return s;
  out = f;
  return Status::kOk;
}
constexpr Status encode(const SetAxisState& m, can::Frame& out) {
  can::Frame f;
  if (const Status s = detail::start_frame(m.node, Command::kSetAxisState, kSetAxisStateDlc, f);
      s != Status::kOk)
    return s;
  can::le::put_u32(f.data, 0, m.requested_state);
  out = f;
  return Status::kOk;
}
constexpr Status encode(const EncoderEstimates& m, can::Frame& out) {
  if (!detail::is_finite(m.position_turn) || !detail::is_finite(m.velocity_turnps))
    return Status::kNotFinite;
  can::Frame f;
  if (const Status s =
          detail::start_frame(m.node, Command::kGetEncoderEstimates, kEncoderEstimatesDlc, f);
      s != Status::kOk) {
    return s;
  }
  detail::put_f32(f.data, 0, m.position_turn);
  detail::put_f32(f.data, 4, m.velocity_turnps);
  out = f;
  return Status::kOk;
}
constexpr Status encode(const SetControllerMode& m, can::Frame& out) {
  can::Frame f;
  if (const Status s =
          detail::start_frame(m.node, Command::kSetControllerMode, kSetControllerModeDlc, f);
      s != Status::kOk) {
    return s;
  }
  can::le::put_u32(f.data, 0, m.control_mode);
  can::le::put_u32(f.data, 4, m.input_mode);
  out = f;
  return Status::kOk;
}
constexpr Status encode(const SetInputTorque& m, can::Frame& out) {
  if (!detail::is_finite(m.torque_Nm)) return Status::kNotFinite;
  can::Frame f;
  if (const Status s = detail::start_frame(m.node, Command::kSetInputTorque, kSetInputTorqueDlc, f);
      s != Status::kOk)
    return s;
  detail::put_f32(f.data, 0, m.torque_Nm);
  out = f;
  return Status::kOk;
}
constexpr Status encode(const ClearErrors& m, can::Frame& out) {
  can::Frame f;
  if (const Status s = detail::start_frame(m.node, Command::kClearErrors, kClearErrorsDlc, f);
      s != Status::kOk)
    return s;
  f.data[0] = m.identify;
  out = f;
  return Status::kOk;
}
constexpr Status encode(const Torques& m, can::Frame& out) {
  if (!detail::is_finite(m.target_Nm) || !detail::is_finite(m.estimate_Nm))
    return Status::kNotFinite;
  can::Frame f;
  if (const Status s = detail::start_frame(m.node, Command::kGetTorques, kTorquesDlc, f);
      s != Status::kOk)
    return s;
  detail::put_f32(f.data, 0, m.target_Nm);
  detail::put_f32(f.data, 4, m.estimate_Nm);
  out = f;
  return Status::kOk;
}

// --- decoders --------------------------------------------------------------------------------
// Bytes beyond the payload (heartbeat bits 49-63, Set_Input_Torque bytes 4-7) are not checked:
// the firmware does not send them as anything but zero and does not read them.

constexpr Status decode(const can::Frame& f, Heartbeat& out) {
  std::uint8_t node = 0;
  if (const Status s = detail::check_frame(f, Command::kHeartbeat, node); s != Status::kOk)
    return s;
  if (f.dlc != kHeartbeatDlc) return Status::kWrongDlc;
  out = Heartbeat{node, can::le::get_u32(f.data, 0), f.data[4], f.data[5], (f.data[6] & 1u) != 0};
  return Status::kOk;
}
constexpr Status decode(const can::Frame& f, Estop& out) {
  std::uint8_t node = 0;
  if (const Status s = detail::check_frame(f, Command::kEstop, node); s != Status::kOk) return s;
  if (f.dlc != kEstopDlc) return Status::kWrongDlc;
  out = Estop{node};
  return Status::kOk;
}
constexpr Status decode(const can::Frame& f, SetAxisState& out) {
  std::uint8_t node = 0;
  if (const Status s = detail::check_frame(f, Command::kSetAxisState, node); s != Status::kOk)
    return s;
  if (f.dlc != 4 && f.dlc != kSetAxisStateDlc) return Status::kWrongDlc;
  out = SetAxisState{node, can::le::get_u32(f.data, 0)};
  return Status::kOk;
}
constexpr Status decode(const can::Frame& f, EncoderEstimates& out) {
  std::uint8_t node = 0;
  if (const Status s = detail::check_frame(f, Command::kGetEncoderEstimates, node);
      s != Status::kOk)
    return s;
  if (f.dlc != kEncoderEstimatesDlc) return Status::kWrongDlc;
  const float pos = detail::get_f32(f.data, 0);
  const float vel = detail::get_f32(f.data, 4);
  if (!detail::is_finite(pos) || !detail::is_finite(vel)) return Status::kNotFinite;
  out = EncoderEstimates{node, pos, vel};
  return Status::kOk;
}
constexpr Status decode(const can::Frame& f, SetControllerMode& out) {
  std::uint8_t node = 0;
  if (const Status s = detail::check_frame(f, Command::kSetControllerMode, node); s != Status::kOk)
    return s;
  if (f.dlc != kSetControllerModeDlc) return Status::kWrongDlc;
  out = SetControllerMode{node, can::le::get_u32(f.data, 0), can::le::get_u32(f.data, 4)};
  return Status::kOk;
}
constexpr Status decode(const can::Frame& f, SetInputTorque& out) {
  std::uint8_t node = 0;
  if (const Status s = detail::check_frame(f, Command::kSetInputTorque, node); s != Status::kOk)
    return s;
  if (f.dlc != 4 && f.dlc != kSetInputTorqueDlc) return Status::kWrongDlc;
  const float t = detail::get_f32(f.data, 0);
  if (!detail::is_finite(t)) return Status::kNotFinite;
  out = SetInputTorque{node, t};
  return Status::kOk;
}
constexpr Status decode(const can::Frame& f, ClearErrors& out) {
  std::uint8_t node = 0;
  if (const Status s = detail::check_frame(f, Command::kClearErrors, node); s != Status::kOk)
    return s;
  if (f.dlc != kClearErrorsDlc) return Status::kWrongDlc;
  out = ClearErrors{node, f.data[0]};
  return Status::kOk;
}
constexpr Status decode(const can::Frame& f, Torques& out) {
  std::uint8_t node = 0;
  if (const Status s = detail::check_frame(f, Command::kGetTorques, node); s != Status::kOk)
    return s;
  if (f.dlc != kTorquesDlc) return Status::kWrongDlc;
  const float target = detail::get_f32(f.data, 0);
  const float estimate = detail::get_f32(f.data, 4);
  if (!detail::is_finite(target) || !detail::is_finite(estimate)) return Status::kNotFinite;
  out = Torques{node, target, estimate};
  return Status::kOk;
}

// Any frame: which known command of which node it is, decoded into the matching member (the
// others stay default). kUnknownCommand: an 11-bit id of a command this codec does not speak.
struct Message {
  ArbitrationId id{};
  Heartbeat heartbeat{};
  Estop estop{};
  SetAxisState set_axis_state{};
  EncoderEstimates encoder_estimates{};
  SetControllerMode set_controller_mode{};
  SetInputTorque set_input_torque{};
  ClearErrors clear_errors{};
  Torques torques{};
  constexpr Command command() const { return static_cast<Command>(id.command); }
  constexpr bool operator==(const Message&) const = default;
};

constexpr Status decode(const can::Frame& f, Message& out) {
  Message m;
  if (const Status s = split_id(f.id, m.id); s != Status::kOk) return s;
  if (!is_known_command(m.id.command)) return Status::kUnknownCommand;
  Status s = Status::kOk;
  switch (m.command()) {
    case Command::kHeartbeat: s = decode(f, m.heartbeat); break;
    case Command::kEstop: s = decode(f, m.estop); break;
    case Command::kSetAxisState: s = decode(f, m.set_axis_state); break;
    case Command::kGetEncoderEstimates: s = decode(f, m.encoder_estimates); break;
    case Command::kSetControllerMode: s = decode(f, m.set_controller_mode); break;
    case Command::kSetInputTorque: s = decode(f, m.set_input_torque); break;
    case Command::kClearErrors: s = decode(f, m.clear_errors); break;
    case Command::kGetTorques: s = decode(f, m.torques); break;
  }
  if (s != Status::kOk) return s;
  out = m;
  return Status::kOk;
}

}  // namespace minorctl::odrive
