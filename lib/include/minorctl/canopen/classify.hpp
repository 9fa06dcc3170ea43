#pragma once
// The entry point for a received frame: which message it is, for which configured node, and its
// decoded content. A fixed-capacity node list holds the node-ids of the bus (joint i is node i by
// default; any order, 1..127, no duplicates).
#include <array>
#include <cstddef>
#include <cstdint>

#include "minorctl/can/frame.hpp"
#include "minorctl/canopen/cob_id.hpp"
#include "minorctl/canopen/emcy.hpp"
#include "minorctl/canopen/heartbeat.hpp"
#include "minorctl/canopen/nmt.hpp"
#include "minorctl/canopen/pdo.hpp"
#include "minorctl/canopen/sdo.hpp"
#include "minorctl/canopen/status.hpp"
#include "minorctl/canopen/sync.hpp"

namespace minorctl::canopen {

inline constexpr std::size_t kMaxNodes = 16;

template <std::size_t Capacity = kMaxNodes>
class NodeList {
  static_assert(Capacity > 0 && Capacity <= kMaxNodeId, "1..127 nodes");

 public:
  constexpr NodeList() = default;

  constexpr Status add(std::uint8_t node) {
    if (!is_valid_node_id(node)) return Status::kInvalidNodeId;
    if (contains(node)) return Status::kDuplicate;
    if (count_ == Capacity) return Status::kCapacityExceeded;
    nodes_[count_++] = node;
    return Status::kOk;
  }
  // Nodes 1..count (joint i is node i).
  static constexpr Status make_default(std::size_t count, NodeList& out) {
    if (count > Capacity) return Status::kCapacityExceeded;
    NodeList l;
    for (std::size_t i = 0; i < count; ++i) (void)l.add(static_cast<std::uint8_t>(i + 1));
    out = l;
    return Status::kOk;
  }

  // Position of node in the list (the joint index), or -1.
  constexpr int index_of(std::uint8_t node) const {
    for (std::size_t i = 0; i < count_; ++i) {
      if (nodes_[i] == node) return static_cast<int>(i);
    }
    return -1;
  }
  constexpr bool contains(std::uint8_t node) const { return index_of(node) >= 0; }
  constexpr std::size_t size() const { return count_; }
  static constexpr std::size_t capacity() { return Capacity; }
  constexpr std::uint8_t operator[](std::size_t i) const { return nodes_[i]; }

 private:
  std::array<std::uint8_t, Capacity> nodes_{};
  std::size_t count_ = 0;
};

enum class MessageType : std::uint8_t {
  kNmt,          // 0x000
  kSync,         // 0x080
  kEmcy,         // 0x080 + node
  kTpdo1,        // 0x180 + node
  kRpdo1,        // 0x200 + node
  kTpdo2,        // 0x280 + node
  kSdoResponse,  // 0x580 + node, server -> client
  kSdoRequest,   // 0x600 + node, client -> server
  kHeartbeat,    // 0x700 + node (boot-up included)
};

struct Classified {
  MessageType type = MessageType::kSync;
  std::uint8_t node = 0;        // the sending or addressed node; 0 for NMT and SYNC
  std::int8_t node_index = -1;  // its position in the node list; -1 for NMT and SYNC

  constexpr bool operator==(const Classified&) const = default;
};

// Which message frame is, by COB-ID and DLC. Errors: kUnknownCobId (id above 0x7FF or a function
// this project does not use: TIME, RPDO2..4, TPDO3..4, LSS, ...), kInvalidNodeId (a node-addressed
// function with node-id 0), kUnknownNode (not in nodes), kWrongDlc (DLC above 8 or not the
// message's length). The content is not checked: decode() does that.
template <std::size_t C>
constexpr Status classify(const can::Frame& frame, const NodeList<C>& nodes, Classified& out) {
  if (frame.id > can::kMaxStandardId) return Status::kUnknownCobId;
  if (frame.dlc > can::kMaxDlc) return Status::kWrongDlc;
  if (frame.id == static_cast<std::uint32_t>(FunctionCode::kNmt)) {
    if (frame.dlc != kNmtDlc) return Status::kWrongDlc;
    out = Classified{MessageType::kNmt, 0, -1};
    return Status::kOk;
  }
  if (frame.id == static_cast<std::uint32_t>(FunctionCode::kSync)) {
    if (frame.dlc > 1) return Status::kWrongDlc;
    out = Classified{MessageType::kSync, 0, -1};
    return Status::kOk;
  }
  MessageType type{};
  std::uint8_t dlc = 0;
  switch (function_of(frame.id)) {
    case static_cast<std::uint32_t>(FunctionCode::kEmcy):
      type = MessageType::kEmcy;
      dlc = kEmcyDlc;
      break;
    case static_cast<std::uint32_t>(FunctionCode::kTpdo1):
      type = MessageType::kTpdo1;
      dlc = kTpdo1Dlc;
      break;
    case static_cast<std::uint32_t>(FunctionCode::kRpdo1):
      type = MessageType::kRpdo1;
      dlc = kRpdo1Dlc;
      break;
    case static_cast<std::uint32_t>(FunctionCode::kTpdo2):
      type = MessageType::kTpdo2;
      dlc = kTpdo2Dlc;
      break;
    case static_cast<std::uint32_t>(FunctionCode::kSdoTx):
      type = MessageType::kSdoResponse;
      dlc = kSdoDlc;
      break;
    case static_cast<std::uint32_t>(FunctionCode::kSdoRx):
      type = MessageType::kSdoRequest;
      dlc = kSdoDlc;
      break;
    case static_cast<std::uint32_t>(FunctionCode::kHeartbeat):
      type = MessageType::kHeartbeat;
      dlc = kHeartbeatDlc;
      break;
    default: return Status::kUnknownCobId;
  }
  const std::uint8_t node = node_of(frame.id);
  if (!is_valid_node_id(node)) return Status::kInvalidNodeId;
  const int index = nodes.index_of(node);
  if (index < 0) return Status::kUnknownNode;
  if (frame.dlc != dlc) return Status::kWrongDlc;
  out = Classified{type, node, static_cast<std::int8_t>(index)};
  return Status::kOk;
}

// A decoded frame: what plus the one payload member that type names (the others stay default).
struct Message {
  Classified what{};
  NmtMessage nmt{};
  Sync sync{};
  Emcy emcy{};
  Tpdo1 tpdo1{};
  Rpdo1 rpdo1{};
  Tpdo2 tpdo2{};
  SdoResponse sdo_response{};
  SdoRequest sdo_request{};
  Heartbeat heartbeat{};

  constexpr bool operator==(const Message&) const = default;
};

// classify() and then the decoder of that type; out is written only when both succeed.
template <std::size_t C>
constexpr Status decode(const can::Frame& frame, const NodeList<C>& nodes, Message& out) {
  Message m{};
  if (const Status s = classify(frame, nodes, m.what); s != Status::kOk) return s;
  Status s = Status::kOk;
  switch (m.what.type) {
    case MessageType::kNmt: s = decode_nmt(frame, m.nmt); break;
    case MessageType::kSync: s = decode_sync(frame, m.sync); break;
    case MessageType::kEmcy: s = decode_emcy(frame, m.emcy); break;
    case MessageType::kTpdo1: s = decode_tpdo1(frame, m.tpdo1); break;
    case MessageType::kRpdo1: s = decode_rpdo1(frame, m.rpdo1); break;
    case MessageType::kTpdo2: s = decode_tpdo2(frame, m.tpdo2); break;
    case MessageType::kSdoResponse: s = decode_sdo_response(frame, m.sdo_response); break;
    case MessageType::kSdoRequest: s = decode_sdo_request(frame, m.sdo_request); break;
    case MessageType::kHeartbeat: s = decode_heartbeat(frame, m.heartbeat); break;
  }
  if (s != Status::kOk) return s;
  out = m;
  return Status::kOk;
}

}  // namespace minorctl::canopen
