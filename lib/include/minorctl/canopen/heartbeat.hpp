#pragma once
// NMT error control (CiA 301 7.2.8.3.2): COB-ID 0x700 + node, 1 byte, the producer's NMT state.
// The boot-up message is the same frame with state 0x00. Producer period: object 0x1017 (ms).
#include <cstdint>

#include "minorctl/can/frame.hpp"
#include "minorctl/canopen/cob_id.hpp"
#include "minorctl/canopen/nmt.hpp"
#include "minorctl/canopen/status.hpp"

namespace minorctl::canopen {

inline constexpr std::uint8_t kHeartbeatDlc = 1;

struct Heartbeat {
  std::uint8_t node = kMinNodeId;
  NmtState state = NmtState::kBootUp;

  constexpr bool operator==(const Heartbeat&) const = default;
};

constexpr bool is_nmt_state(std::uint8_t v) {
  return v == 0x00 || v == 0x04 || v == 0x05 || v == 0x7F;
}

constexpr Heartbeat boot_up(std::uint8_t node) { return Heartbeat{node, NmtState::kBootUp}; }

constexpr Status encode_heartbeat(const Heartbeat& hb, can::Frame& frame) {
  std::uint32_t id = 0;
  if (const Status s = make_cob_id(FunctionCode::kHeartbeat, hb.node, id); s != Status::kOk)
    return s;
  if (!is_nmt_state(static_cast<std::uint8_t>(hb.state))) return Status::kReservedNmtState;
  can::Frame f{};
  f.id = id;
  f.dlc = kHeartbeatDlc;
  f.data[0] = static_cast<std::uint8_t>(hb.state);
  frame = f;
  return Status::kOk;
}

constexpr Status decode_heartbeat(const can::Frame& frame, Heartbeat& hb) {
  std::uint8_t node = 0;
  if (const Status s = check_node_frame(frame, FunctionCode::kHeartbeat, kHeartbeatDlc, node);
      s != Status::kOk) {
    return s;
  }
  if (!is_nmt_state(frame.data[0])) return Status::kReservedNmtState;
  hb = Heartbeat{node, static_cast<NmtState>(frame.data[0])};
  return Status::kOk;
}

}  // namespace minorctl::canopen
