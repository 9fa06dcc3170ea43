#pragma once
// NMT module control (CiA 301 7.2.8.3.1): COB-ID 0x000, 2 bytes [command specifier, node-id (0 = all)].
// Also the NMT states a node reports in its heartbeat, and the slave-side NMT state transitions.
#include <cstdint>

#include "minorctl/can/frame.hpp"
#include "minorctl/canopen/cob_id.hpp"
#include "minorctl/canopen/status.hpp"

namespace minorctl::canopen {

enum class NmtCommand : std::uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};

// The states of the heartbeat byte (bit 7, the node-guarding toggle, is 0 in a heartbeat).
enum class NmtState : std::uint8_t {
  kBootUp = 0x00,  // initialising; the boot-up message carries this value
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};

inline constexpr std::uint8_t kNmtAllNodes = 0;
inline constexpr std::uint8_t kNmtDlc = 2;

struct NmtMessage {
  NmtCommand command = NmtCommand::kStart;
  std::uint8_t node = kNmtAllNodes;  // 0 = all nodes, else 1..127

  constexpr bool operator==(const NmtMessage&) const = default;
};

constexpr bool is_nmt_command(std::uint8_t cs) {
  return cs == 0x01 || cs == 0x02 || cs == 0x80 || cs == 0x81 || cs == 0x82;
}

constexpr Status encode_nmt(const NmtMessage& msg, can::Frame& frame) {
  if (!is_nmt_command(static_cast<std::uint8_t>(msg.command))) return Status::kReservedNmtCommand;
  if (msg.node > kMaxNodeId) return Status::kInvalidNodeId;
  can::Frame f{};
  f.id = static_cast<std::uint32_t>(FunctionCode::kNmt);
  f.dlc = kNmtDlc;
  f.data[0] = static_cast<std::uint8_t>(msg.command);
  f.data[1] = msg.node;
  frame = f;
  return Status::kOk;
}

constexpr Status decode_nmt(const can::Frame& frame, NmtMessage& msg) {
  if (frame.id > can::kMaxStandardId) return Status::kUnknownCobId;
  if (frame.dlc > can::kMaxDlc) return Status::kWrongDlc;
  if (frame.id != static_cast<std::uint32_t>(FunctionCode::kNmt)) return Status::kUnexpectedCobId;
  if (frame.dlc != kNmtDlc) return Status::kWrongDlc;
  if (!is_nmt_command(frame.data[0])) return Status::kReservedNmtCommand;
  if (frame.data[1] > kMaxNodeId) return Status::kInvalidNodeId;
  msg = NmtMessage{static_cast<NmtCommand>(frame.data[0]), frame.data[1]};
  return Status::kOk;
}

// Whether an NMT command addressed to target (0 = all) concerns node.
constexpr bool nmt_addresses(const NmtMessage& msg, std::uint8_t node) {
  return msg.node == kNmtAllNodes || msg.node == node;
}

// The slave's NMT state after a command (CiA 301 figure 48). The reset commands return kBootUp:
// the node re-initialises, sends its boot-up message and then enters pre-operational by itself.
constexpr NmtState nmt_next_state(NmtState current, NmtCommand cmd) {
  switch (cmd) {
    case NmtCommand::kStart: return current == NmtState::kBootUp ? current : NmtState::kOperational;
    case NmtCommand::kStop: return current == NmtState::kBootUp ? current : NmtState::kStopped;
    case NmtCommand::kEnterPreOperational:
      return current == NmtState::kBootUp ? current : NmtState::kPreOperational;
    case NmtCommand::kResetNode:
    case NmtCommand::kResetCommunication: return NmtState::kBootUp;
  }
  return current;
}

}  // namespace minorctl::canopen
