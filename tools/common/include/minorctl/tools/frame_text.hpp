#pragma once
// The readable line of one logged frame, decoded by the project's own codec of one protocol
// (canopen::decode, the odrive:: decoders, mit::decode_command / decode_special / decode_reply):
//   cia402 node 1 TPDO1 position 1048576 inc velocity 0 inc/s
//   odrive node 3 Set_Input_Torque 1.500 N m
//   mit motor 2 command p 0.000 rad v 0.000 rad/s kp 0 kd 0 t 1.250 N m
// A frame the codec refuses is shown raw with the codec's reason ("malformed: wrong DLC"); a
// frame of another node or outside the protocol is shown raw as foreign. The protocol must be
// given: the ids overlap (MIT motor 1's command is 0x001, an NMT-range id; ODrive node 0 uses
// 0x000..0x01F), so no decoder can tell from a frame alone which protocol it belongs to.
#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "minorctl/bus/drive_fault.hpp"
#include "minorctl/canopen/cia402.hpp"
#include "minorctl/canopen/classify.hpp"
#include "minorctl/mit/codec.hpp"
#include "minorctl/mit/ranges.hpp"
#include "minorctl/odrive/ids.hpp"
#include "minorctl/odrive/messages.hpp"
#include "minorctl/tools/candump_line.hpp"

namespace minorctl::tools {

using bus::Protocol;  // one name for the protocols: the seam's

// What to decode: the protocol, its nodes (CiA 402 node-ids 1..127, ODrive nodes 0..63, MIT motor
// ids 1..127) and, for MIT, the scaling and the id the motors reply to. Build with make_decode_config.
struct DecodeConfig {
  Protocol protocol = Protocol::kCia402;
  canopen::NodeList<canopen::kMaxNodeId> canopen_nodes{};
  std::array<bool, 128> node{};  // node[id]: decode frames of id (ODrive and MIT)
  mit::Ranges ranges = mit::kAk80_9;
  std::uint32_t master_id = mit::kDefaultMasterId;
};

// nodes empty: every id the protocol allows. False with error when an id is out of the protocol's
// range or given twice, the ranges are invalid, or (MIT) the master id is above 0x7FF or a motor's.
inline bool make_decode_config(Protocol p, const std::vector<int>& nodes, const mit::Ranges& ranges,
                               std::uint32_t master_id, DecodeConfig& out, std::string& error) {
  const int lo = p == Protocol::kODrive ? 0 : 1;
  const int hi = p == Protocol::kODrive ? odrive::kMaxNodeId : 127;
  std::vector<int> ids = nodes;
  if (ids.empty()) {
    for (int id = lo; id <= hi; ++id) ids.push_back(id);
  }
  DecodeConfig c;
  c.protocol = p;
  c.ranges = ranges;
  c.master_id = master_id;
  for (const int id : ids) {
    if (id < lo || id > hi) {
      error = "--nodes: " + std::to_string(id) + " outside " + std::to_string(lo) + ".." +
              std::to_string(hi) + " for " + to_string(p);
      return false;
    }
    if (c.node[static_cast<std::size_t>(id)]) {
      error = "--nodes: " + std::to_string(id) + " given twice";
      return false;
    }
    c.node[static_cast<std::size_t>(id)] = true;
    if (p == Protocol::kCia402) (void)c.canopen_nodes.add(static_cast<std::uint8_t>(id));
  }
  if (p == Protocol::kMit) {
    if (mit::validate(ranges) != mit::Status::kOk) {
      error = "the MIT ranges are not all finite and positive";
      return false;
    }
    if (master_id > can::kMaxStandardId) {
      error = "--master-id: above 0x7FF";
      return false;
    }
    if (master_id < c.node.size() && c.node[master_id]) {  // ids up to 0x7FF, motors up to 127
      error = "--master-id: " + std::to_string(master_id) + " is also a motor id in --nodes";
      return false;
    }
  }
  out = c;
  return true;
}

enum class Verdict : std::uint8_t { kDecoded, kMalformed, kForeign };

struct FrameText {
  Verdict verdict = Verdict::kDecoded;
  std::string text;  // "cia402 node 1 TPDO1 ...", without timestamp and interface
};

namespace frame_text_detail {

inline void appendf(std::string& s, const char* fmt, auto... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, args...);
  s += buf;
}

// A value with `decimals` decimals; a value that rounds to zero prints without a minus sign
// (the MIT "zero" command decodes to p = -0.00019 rad).
inline std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

inline FrameText raw(Protocol p, Verdict v, const LoggedFrame& f, const std::string& why) {
  return FrameText{v, std::string(to_string(p)) + " " + f.raw +
                          (v == Verdict::kMalformed ? " malformed: " : " foreign: ") + why};
}

// --- CiA 402 ------------------------------------------------------------------------------------

inline const char* nmt_command_name(canopen::NmtCommand c) {
  switch (c) {
    case canopen::NmtCommand::kStart: return "start";
    case canopen::NmtCommand::kStop: return "stop";
    case canopen::NmtCommand::kEnterPreOperational: return "enter pre-operational";
    case canopen::NmtCommand::kResetNode: return "reset node";
    case canopen::NmtCommand::kResetCommunication: return "reset communication";
  }
  return "?";
}

inline const char* nmt_state_name(canopen::NmtState s) {
  switch (s) {
    case canopen::NmtState::kBootUp: return "boot-up";
    case canopen::NmtState::kStopped: return "stopped";
    case canopen::NmtState::kOperational: return "operational";
    case canopen::NmtState::kPreOperational: return "pre-operational";
  }
  return "?";
}

inline const char* controlword_name(std::uint16_t cw) {
  switch (canopen::decode_controlword(cw)) {
    case canopen::Command::kNone: return "no command";
    case canopen::Command::kShutdown: return "shutdown";
    case canopen::Command::kSwitchOn: return "switch on / disable operation";
    case canopen::Command::kEnableOperation: return "enable operation";
    case canopen::Command::kDisableVoltage: return "disable voltage";
    case canopen::Command::kQuickStop: return "quick stop";
    case canopen::Command::kFaultReset: return "fault reset";
  }
  return "?";
}

inline const char* statusword_name(std::uint16_t sw) {
  canopen::DriveState s{};
  if (canopen::decode_statusword(sw, s) != canopen::Status::kOk) return "no CiA 402 state";
  switch (s) {
    case canopen::DriveState::kNotReadyToSwitchOn: return "not ready to switch on";
    case canopen::DriveState::kSwitchOnDisabled: return "switch on disabled";
    case canopen::DriveState::kReadyToSwitchOn: return "ready to switch on";
    case canopen::DriveState::kSwitchedOn: return "switched on";
    case canopen::DriveState::kOperationEnabled: return "operation enabled";
    case canopen::DriveState::kQuickStopActive: return "quick stop active";
    case canopen::DriveState::kFaultReactionActive: return "fault reaction active";
    case canopen::DriveState::kFault: return "fault";
  }
  return "?";
}

// The EMCY codes the codec names (canopen/emcy.hpp); the set is open, others print as a number.
inline const char* emcy_code_name(std::uint16_t code) {
  namespace e = canopen::emcy_code;
  switch (code) {
    case e::kNoError: return " (error reset)";
    case e::kGeneric: return " (generic error)";
    case e::kCanOverrun: return " (CAN overrun)";
    case e::kCanErrorPassive: return " (CAN error passive)";
    case e::kHeartbeatError: return " (heartbeat error)";
    case e::kRecoveredFromBusOff: return " (recovered from bus-off)";
    case e::kRpdoTimeout: return " (RPDO timeout)";
    default: return "";
  }
}

// "0x6040:00 value 0x000F (2 bytes)"; size 0 = not indicated, 4 bytes shown.
inline void append_sdo_value(std::string& s, std::uint32_t value, std::uint8_t size) {
  const int digits = size == 0 ? 8 : 2 * size;
  appendf(s, " value 0x%0*X", digits, static_cast<unsigned>(value));
  if (size == 0) {
    s += " (size not indicated)";
  } else {
    appendf(s, " (%u byte%s)", static_cast<unsigned>(size), size == 1 ? "" : "s");
  }
}

inline FrameText cia402(const LoggedFrame& f, const DecodeConfig& c) {
  constexpr Protocol P = Protocol::kCia402;
  if (f.kind == LoggedKind::kRemote) return raw(P, Verdict::kForeign, f, "remote frame");
  canopen::Message m;
  const canopen::Status st = canopen::decode(f.frame, c.canopen_nodes, m);
  if (st == canopen::Status::kUnknownNode) {
    return raw(P, Verdict::kForeign, f,
               "node " + std::to_string(canopen::node_of(f.frame.id)) + " not in --nodes");
  }
  if (st == canopen::Status::kUnknownCobId)
    return raw(P, Verdict::kForeign, f, canopen::to_string(st));
  if (st != canopen::Status::kOk) return raw(P, Verdict::kMalformed, f, canopen::to_string(st));
  std::string s = "cia402";
  if (m.what.node != 0) appendf(s, " node %u", static_cast<unsigned>(m.what.node));
  switch (m.what.type) {
    case canopen::MessageType::kNmt:
      appendf(s, " NMT %s", nmt_command_name(m.nmt.command));
      if (m.nmt.node == canopen::kNmtAllNodes) {
        s += " all nodes";
      } else {
        appendf(s, " node %u", static_cast<unsigned>(m.nmt.node));
      }
      break;
    case canopen::MessageType::kSync:
      s += " SYNC";
      if (m.sync.counter != 0) appendf(s, " counter %u", static_cast<unsigned>(m.sync.counter));
      break;
    case canopen::MessageType::kEmcy:
      appendf(s, " EMCY code 0x%04X%s register 0x%02X vendor %02X %02X %02X %02X %02X",
              static_cast<unsigned>(m.emcy.error_code), emcy_code_name(m.emcy.error_code),
              static_cast<unsigned>(m.emcy.error_register), m.emcy.vendor[0], m.emcy.vendor[1],
              m.emcy.vendor[2], m.emcy.vendor[3], m.emcy.vendor[4]);
      break;
    case canopen::MessageType::kTpdo1:
      appendf(s, " TPDO1 position %ld inc velocity %ld inc/s",
              static_cast<long>(m.tpdo1.position_actual_inc),
              static_cast<long>(m.tpdo1.velocity_actual_inc_per_s));
      break;
    case canopen::MessageType::kRpdo1:
      appendf(s, " RPDO1 controlword 0x%04X (%s) target torque %d permille",
              static_cast<unsigned>(m.rpdo1.controlword), controlword_name(m.rpdo1.controlword),
              static_cast<int>(m.rpdo1.target_torque_permille));
      break;
    case canopen::MessageType::kTpdo2:
      appendf(s, " TPDO2 statusword 0x%04X (%s) torque %d permille",
              static_cast<unsigned>(m.tpdo2.statusword), statusword_name(m.tpdo2.statusword),
              static_cast<int>(m.tpdo2.torque_actual_permille));
      break;
    case canopen::MessageType::kSdoRequest: {
      const canopen::SdoRequest& r = m.sdo_request;
      const char* what = r.type == canopen::SdoRequestType::kDownload ? "download"
                         : r.type == canopen::SdoRequestType::kUpload ? "upload"
                                                                      : "abort";
      appendf(s, " SDO request %s 0x%04X:%02X", what, static_cast<unsigned>(r.index),
              static_cast<unsigned>(r.subindex));
      if (r.type == canopen::SdoRequestType::kDownload) append_sdo_value(s, r.value, r.size);
      if (r.type == canopen::SdoRequestType::kAbort)
        appendf(s, " code 0x%08X", static_cast<unsigned>(r.abort_code));
      break;
    }
    case canopen::MessageType::kSdoResponse: {
      const canopen::SdoResponse& r = m.sdo_response;
      const char* what = r.type == canopen::SdoResponseType::kDownloadAck  ? "download done"
                         : r.type == canopen::SdoResponseType::kUploadData ? "upload"
                                                                           : "abort";
      appendf(s, " SDO response %s 0x%04X:%02X", what, static_cast<unsigned>(r.index),
              static_cast<unsigned>(r.subindex));
      if (r.type == canopen::SdoResponseType::kUploadData) append_sdo_value(s, r.value, r.size);
      if (r.type == canopen::SdoResponseType::kAbort)
        appendf(s, " code 0x%08X", static_cast<unsigned>(r.abort_code));
      break;
    }
    case canopen::MessageType::kHeartbeat:
      appendf(s, " heartbeat %s", nmt_state_name(m.heartbeat.state));
      break;
  }
  return FrameText{Verdict::kDecoded, s};
}

// --- ODrive CAN Simple 0.6 ----------------------------------------------------------------------

inline const char* odrive_command_name(odrive::Command c) {
  switch (c) {
    case odrive::Command::kHeartbeat: return "Heartbeat";
    case odrive::Command::kEstop: return "Estop";
    case odrive::Command::kSetAxisState: return "Set_Axis_State";
    case odrive::Command::kGetEncoderEstimates: return "Get_Encoder_Estimates";
    case odrive::Command::kSetControllerMode: return "Set_Controller_Mode";
    case odrive::Command::kSetInputTorque: return "Set_Input_Torque";
    case odrive::Command::kClearErrors: return "Clear_Errors";
    case odrive::Command::kGetTorques: return "Get_Torques";
  }
  return "?";
}

// The axis states and error bits the codec names (odrive/messages.hpp); others print as numbers.
inline const char* axis_state_name(std::uint32_t s) {
  switch (s) {
    case odrive::axis_state::kUndefined: return " (undefined)";
    case odrive::axis_state::kIdle: return " (idle)";
    case odrive::axis_state::kClosedLoopControl: return " (closed loop control)";
    default: return "";
  }
}

inline std::string axis_error_names(std::uint32_t e) {
  namespace x = odrive::axis_error;
  if (e == x::kNone) return " (none)";
  struct Bit {
    std::uint32_t bit;
    const char* name;
  };
  static constexpr Bit kBits[] = {{x::kInitializing, "initializing"},
                                  {x::kSystemLevel, "system level"},
                                  {x::kMissingInput, "missing input"},
                                  {x::kDcBusUnderVoltage, "dc bus under voltage"},
                                  {x::kCurrentLimitViolation, "current limit violation"},
                                  {x::kWatchdogTimerExpired, "watchdog timer expired"},
                                  {x::kEstopRequested, "estop requested"}};
  std::string s;
  std::uint32_t rest = e;
  for (const Bit& b : kBits) {
    if (e & b.bit) {
      s += s.empty() ? "" : ", ";
      s += b.name;
      rest &= ~b.bit;
    }
  }
  if (rest != 0) appendf(s, "%s0x%08X unnamed", s.empty() ? "" : ", ", static_cast<unsigned>(rest));
  return " (" + s + ")";
}

inline const char* procedure_result_name(std::uint8_t r) {
  switch (r) {
    case odrive::procedure_result::kSuccess: return " (success)";
    case odrive::procedure_result::kBusy: return " (busy)";
    case odrive::procedure_result::kCancelled: return " (cancelled)";
    case odrive::procedure_result::kDisarmed: return " (disarmed)";
    default: return "";
  }
}

// One ODrive decoder: its message on kOk, else the frame as malformed with the codec's reason.
template <typename Message, typename Describe>
FrameText odrive_message(const LoggedFrame& f, std::string s, Describe describe) {
  Message m{};
  const odrive::Status st = odrive::decode(f.frame, m);
  if (st != odrive::Status::kOk)
    return raw(Protocol::kODrive, Verdict::kMalformed, f, odrive::to_string(st));
  describe(s, m);
  return FrameText{Verdict::kDecoded, s};
}

inline FrameText odrive_frame(const LoggedFrame& f, const DecodeConfig& c) {
  constexpr Protocol P = Protocol::kODrive;
  odrive::ArbitrationId a;
  if (const odrive::Status st = odrive::split_id(f.frame.id, a); st != odrive::Status::kOk) {
    return raw(P, Verdict::kMalformed, f, odrive::to_string(st));
  }
  if (!c.node[a.node])
    return raw(P, Verdict::kForeign, f, "node " + std::to_string(a.node) + " not in --nodes");
  if (!odrive::is_known_command(a.command)) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s 0x%02X", odrive::to_string(odrive::Status::kUnknownCommand),
                  static_cast<unsigned>(a.command));
    return raw(P, Verdict::kForeign, f, buf);
  }
  const auto cmd = static_cast<odrive::Command>(a.command);
  std::string s = "odrive node " + std::to_string(a.node) + " " + odrive_command_name(cmd);
  // A remote frame asks the drive for that message (Get_Encoder_Estimates on RTR, DRIVES.md).
  if (f.kind == LoggedKind::kRemote)
    return FrameText{Verdict::kDecoded, s + " request (remote frame)"};
  switch (cmd) {
    case odrive::Command::kHeartbeat:
      return odrive_message<odrive::Heartbeat>(
          f, s, [](std::string& t, const odrive::Heartbeat& m) {
            appendf(t, " axis_error 0x%08X%s state %u%s procedure_result %u%s trajectory_done %d",
                    static_cast<unsigned>(m.axis_error), axis_error_names(m.axis_error).c_str(),
                    static_cast<unsigned>(m.axis_state), axis_state_name(m.axis_state),
                    static_cast<unsigned>(m.procedure_result),
                    procedure_result_name(m.procedure_result), m.trajectory_done ? 1 : 0);
          });
    case odrive::Command::kEstop:
      return odrive_message<odrive::Estop>(f, s, [](std::string&, const odrive::Estop&) {});
    case odrive::Command::kSetAxisState:
      return odrive_message<odrive::SetAxisState>(
          f, s, [](std::string& t, const odrive::SetAxisState& m) {
            appendf(t, " %u%s", static_cast<unsigned>(m.requested_state),
                    axis_state_name(m.requested_state));
          });
    case odrive::Command::kGetEncoderEstimates:
      return odrive_message<odrive::EncoderEstimates>(
          f, s, [](std::string& t, const odrive::EncoderEstimates& m) {
            t += " position " + fixed(m.position_turn, 4) + " turn velocity " +
                 fixed(m.velocity_turnps, 4) + " turn/s";
          });
    case odrive::Command::kSetControllerMode:
      return odrive_message<odrive::SetControllerMode>(
          f, s, [](std::string& t, const odrive::SetControllerMode& m) {
            appendf(
                t, " control_mode %u%s input_mode %u%s", static_cast<unsigned>(m.control_mode),
                m.control_mode == odrive::control_mode::kTorqueControl ? " (torque control)" : "",
                static_cast<unsigned>(m.input_mode),
                m.input_mode == odrive::input_mode::kPassthrough ? " (passthrough)" : "");
          });
    case odrive::Command::kSetInputTorque:
      return odrive_message<odrive::SetInputTorque>(
          f, s, [](std::string& t, const odrive::SetInputTorque& m) {
            t += " " + fixed(m.torque_Nm, 3) + " N m";
          });
    case odrive::Command::kClearErrors:
      return odrive_message<odrive::ClearErrors>(
          f, s, [](std::string& t, const odrive::ClearErrors& m) {
            appendf(t, " identify %u", static_cast<unsigned>(m.identify));
          });
    case odrive::Command::kGetTorques:
      return odrive_message<odrive::Torques>(f, s, [](std::string& t, const odrive::Torques& m) {
        t += " target " + fixed(m.target_Nm, 3) + " N m estimate " + fixed(m.estimate_Nm, 3) +
             " N m";
      });
  }
  return raw(P, Verdict::kForeign, f, "unknown command");
}

// --- MIT mode -----------------------------------------------------------------------------------

inline const char* special_name(mit::Special s) {
  switch (s) {
    case mit::Special::kEnterMotorMode: return "enter motor mode";
    case mit::Special::kExitMotorMode: return "exit motor mode";
    case mit::Special::kSetZero: return "set zero";
  }
  return "?";
}

inline std::string gain(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", static_cast<double>(v));
  return buf;
}

inline FrameText mit_frame(const LoggedFrame& f, const DecodeConfig& c) {
  constexpr Protocol P = Protocol::kMit;
  if (f.kind == LoggedKind::kRemote) return raw(P, Verdict::kForeign, f, "remote frame");
  if (f.frame.id == c.master_id) {
    // A reply: the motor id is byte 0; a reply of a motor not in --nodes is foreign.
    if (f.frame.dlc >= 1 && mit::valid_motor_id(f.frame.data[0]) && !c.node[f.frame.data[0]]) {
      return raw(P, Verdict::kForeign, f,
                 "reply of motor " + std::to_string(f.frame.data[0]) + " not in --nodes");
    }
    mit::Reply y;
    const mit::Status st = mit::decode_reply(f.frame, c.master_id, c.ranges, y);
    if (st != mit::Status::kOk) return raw(P, Verdict::kMalformed, f, mit::to_string(st));
    std::string s = "mit reply motor " + std::to_string(y.motor_id) + " p " + fixed(y.p_rad, 3) +
                    " rad v " + fixed(y.v_radps, 3) + " rad/s t " + fixed(y.t_Nm, 3) + " N m";
    if (y.format == mit::ReplyFormat::kKatzBusVoltage)
      s += " bus " + fixed(y.bus_voltage_V, 1) + " V";
    if (y.format == mit::ReplyFormat::kCubeMars) {
      appendf(s, " temperature %u C error %u (%s)", static_cast<unsigned>(y.temperature_C),
              static_cast<unsigned>(y.error_code), mit::cubemars_error_text(y.error_code));
    }
    appendf(s, " (dlc %u)", static_cast<unsigned>(f.frame.dlc));
    return FrameText{Verdict::kDecoded, s};
  }
  if (!mit::valid_motor_id(f.frame.id) || !c.node[f.frame.id]) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "id 0x%03X is neither a motor in --nodes nor --master-id",
                  static_cast<unsigned>(f.frame.id));
    return raw(P, Verdict::kForeign, f, buf);
  }
  const auto motor = static_cast<std::uint8_t>(f.frame.id);
  const std::string s = "mit motor " + std::to_string(motor);
  mit::Special sp{};
  mit::Status st = mit::decode_special(f.frame, motor, sp);
  if (st == mit::Status::kOk) return FrameText{Verdict::kDecoded, s + " " + special_name(sp)};
  if (st != mit::Status::kNotSpecial) return raw(P, Verdict::kMalformed, f, mit::to_string(st));
  mit::Command cmd;
  st = mit::decode_command(f.frame, motor, c.ranges, cmd);
  if (st != mit::Status::kOk) return raw(P, Verdict::kMalformed, f, mit::to_string(st));
  return FrameText{Verdict::kDecoded,
                   s + " command p " + fixed(cmd.p_des_rad, 3) + " rad v " +
                       fixed(cmd.v_des_radps, 3) + " rad/s kp " + gain(cmd.kp_Nm_per_rad) + " kd " +
                       gain(cmd.kd_Nm_s_per_rad) + " t " + fixed(cmd.t_ff_Nm, 3) + " N m"};
}

}  // namespace frame_text_detail

// The text of one logged frame under c's protocol.
inline FrameText describe_frame(const LoggedFrame& f, const DecodeConfig& c) {
  using namespace frame_text_detail;
  switch (f.kind) {
    case LoggedKind::kExtended: return raw(c.protocol, Verdict::kForeign, f, "29-bit id");
    case LoggedKind::kFd: return raw(c.protocol, Verdict::kForeign, f, "CAN FD frame");
    case LoggedKind::kError: return raw(c.protocol, Verdict::kForeign, f, "error frame");
    case LoggedKind::kData:
    case LoggedKind::kRemote: break;
  }
  switch (c.protocol) {
    case Protocol::kCia402: return cia402(f, c);
    case Protocol::kODrive: return odrive_frame(f, c);
    case Protocol::kMit: return mit_frame(f, c);
  }
  return raw(c.protocol, Verdict::kForeign, f, "unknown protocol");
}

// The output line: "TIMESTAMP INTERFACE TEXT" (no timestamp when the log has none).
inline std::string format_line(const LoggedFrame& f, const FrameText& t) {
  std::string s;
  if (!f.timestamp.empty()) s += f.timestamp + " ";
  return s + f.interface + " " + t.text;
}

}  // namespace minorctl::tools
