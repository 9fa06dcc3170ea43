#pragma once
// ODrive "CAN Simple" addressing, 0.6 firmware layout (odriverobotics/ODrive docs/can-protocol,
// ros_odrive odrive_base/include/can_simple_messages.hpp): an 11-bit arbitration id is
// node_id << 5 | cmd_id, node 0..0x3F (one node per axis), command 0..0x1F. There is no COB-ID
// table and no master: a drive listens to the commands of its node and sends its cyclic messages
// under the same node.
#include <cstdint>

#include "minorctl/can/frame.hpp"
#include "minorctl/odrive/status.hpp"

namespace minorctl::odrive {

inline constexpr std::uint8_t kMaxNodeId = 0x3F;
inline constexpr std::uint8_t kMaxCommandId = 0x1F;
inline constexpr unsigned kCommandBits = 5;

// The commands this codec speaks: those torque control needs (drive -> host: Heartbeat,
// Get_Encoder_Estimates, Get_Torques; host -> drive: the others).
enum class Command : std::uint8_t {
  kHeartbeat = 0x01,
  kEstop = 0x02,
  kSetAxisState = 0x07,
  kGetEncoderEstimates = 0x09,
  kSetControllerMode = 0x0B,
  kSetInputTorque = 0x0E,
  kClearErrors = 0x18,
  kGetTorques = 0x1C,
};

constexpr bool is_known_command(std::uint8_t cmd) {
  switch (static_cast<Command>(cmd)) {
    case Command::kHeartbeat:
    case Command::kEstop:
    case Command::kSetAxisState:
    case Command::kGetEncoderEstimates:
    case Command::kSetControllerMode:
    case Command::kSetInputTorque:
    case Command::kClearErrors:
    case Command::kGetTorques: return true;
  }
  return false;
}

// What a drive sends (the rest is what a host sends).
constexpr bool is_drive_to_host(Command c) {
  return c == Command::kHeartbeat || c == Command::kGetEncoderEstimates ||
         c == Command::kGetTorques;
}

struct ArbitrationId {
  std::uint8_t node = 0;
  std::uint8_t command = 0;  // any 0..0x1F, known to this codec or not

  constexpr bool operator==(const ArbitrationId&) const = default;
};

constexpr Status make_id(std::uint8_t node, std::uint8_t command, std::uint32_t& id) {
  if (node > kMaxNodeId) return Status::kNodeOutOfRange;
  if (command > kMaxCommandId) return Status::kCommandOutOfRange;
  id = (static_cast<std::uint32_t>(node) << kCommandBits) | command;
  return Status::kOk;
}
constexpr Status make_id(std::uint8_t node, Command command, std::uint32_t& id) {
  return make_id(node, static_cast<std::uint8_t>(command), id);
}

constexpr Status split_id(std::uint32_t id, ArbitrationId& out) {
  if (id > can::kMaxStandardId) return Status::kIdOutOfRange;
  out = ArbitrationId{static_cast<std::uint8_t>(id >> kCommandBits),
                      static_cast<std::uint8_t>(id & kMaxCommandId)};
  return Status::kOk;
}

}  // namespace minorctl::odrive
