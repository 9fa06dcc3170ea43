#pragma once
// CiA 301 pre-defined connection set: COB-ID = function code base + node-id (node-id 1..127).
#include <cstdint>

#include "minorctl/can/frame.hpp"
#include "minorctl/canopen/status.hpp"

namespace minorctl::canopen {

inline constexpr std::uint8_t kMinNodeId = 1;
inline constexpr std::uint8_t kMaxNodeId = 127;

// Base COB-IDs of the functions (the node-id is added for all but NMT and SYNC).
enum class FunctionCode : std::uint16_t {
  kNmt = 0x000,
  kSync = 0x080,  // SYNC is 0x080 exactly; 0x081..0x0FF is EMCY
  kEmcy = 0x080,
  kTpdo1 = 0x180,
  kRpdo1 = 0x200,
  kTpdo2 = 0x280,
  kRpdo2 = 0x300,
  kTpdo3 = 0x380,
  kRpdo3 = 0x400,
  kTpdo4 = 0x480,
  kRpdo4 = 0x500,
  kSdoTx = 0x580,      // server -> client (response)
  kSdoRx = 0x600,      // client -> server (request)
  kHeartbeat = 0x700,  // NMT error control: heartbeat and boot-up
};

constexpr bool is_valid_node_id(std::uint8_t node) {
  return node >= kMinNodeId && node <= kMaxNodeId;
}

// COB-ID of function f for node; kInvalidNodeId unless 1 <= node <= 127.
constexpr Status make_cob_id(FunctionCode f, std::uint8_t node, std::uint32_t& cob_id) {
  if (!is_valid_node_id(node)) return Status::kInvalidNodeId;
  cob_id = static_cast<std::uint32_t>(f) + node;
  return Status::kOk;
}

// The node-id part (low 7 bits) and the function part (bits 7..10) of an 11-bit identifier.
constexpr std::uint8_t node_of(std::uint32_t cob_id) {
  return static_cast<std::uint8_t>(cob_id & 0x7Fu);
}
constexpr std::uint32_t function_of(std::uint32_t cob_id) { return cob_id & 0x780u; }

// Checks that frame is a classic frame with a valid DLC and id, the function is f and the node-id
// is valid, and writes the node-id. The common first step of every node-addressed decoder.
constexpr Status check_node_frame(const can::Frame& frame, FunctionCode f, std::uint8_t dlc,
                                  std::uint8_t& node) {
  if (frame.id > can::kMaxStandardId) return Status::kUnknownCobId;
  if (frame.dlc > can::kMaxDlc) return Status::kWrongDlc;
  if (function_of(frame.id) != static_cast<std::uint32_t>(f)) return Status::kUnexpectedCobId;
  const std::uint8_t n = node_of(frame.id);
  if (!is_valid_node_id(n)) return Status::kInvalidNodeId;
  if (frame.dlc != dlc) return Status::kWrongDlc;
  node = n;
  return Status::kOk;
}

}  // namespace minorctl::canopen
