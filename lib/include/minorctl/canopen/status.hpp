#pragma once
// The one error type of the CANopen codec. Every fallible function returns a Status and writes its
// result through an out-parameter only when it returns kOk: a failed call never half-updates the output.
// The values are stable (they may be logged or sent as diagnostics); add new ones at the end.
#include <cstdint>

namespace minorctl::canopen {

enum class Status : std::uint8_t {
  kOk = 0,
  kWrongDlc,             // DLC above 8, or not the length this message type has
  kUnknownCobId,         // identifier above 0x7FF, or a function code this codec does not handle
  kUnexpectedCobId,      // a valid COB-ID, but not the message the called decoder decodes
  kInvalidNodeId,        // node-id outside 1..127 (0..127 where 0 means "all nodes")
  kUnknownNode,          // a valid node-id that is not in the configured node list
  kReservedNmtCommand,   // NMT command byte that CiA 301 does not define
  kReservedNmtState,     // heartbeat state byte that is no NMT state (or has the toggle bit set)
  kBadCommandSpecifier,  // SDO command byte that is not valid in its direction
  kUnsupportedTransfer,  // segmented or block SDO: this codec does expedited transfers only
  kOutOfRange,      // a field outside its legal range (SDO size, SYNC counter, statusword pattern)
  kInvalidScaling,  // zero rated torque, zero increments or zero revolutions
  kNotFinite,       // NaN given to a unit conversion
  kCapacityExceeded,  // fixed-size container full
  kDuplicate,         // node or object already present
  kBusy,              // SDO client: a transfer is already in progress
};

constexpr const char* to_string(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kWrongDlc: return "wrong DLC";
    case Status::kUnknownCobId: return "unknown COB-ID";
    case Status::kUnexpectedCobId: return "unexpected COB-ID";
    case Status::kInvalidNodeId: return "invalid node-id";
    case Status::kUnknownNode: return "unknown node";
    case Status::kReservedNmtCommand: return "reserved NMT command";
    case Status::kReservedNmtState: return "reserved NMT state";
    case Status::kBadCommandSpecifier: return "bad SDO command specifier";
    case Status::kUnsupportedTransfer: return "unsupported SDO transfer";
    case Status::kOutOfRange: return "value out of range";
    case Status::kInvalidScaling: return "invalid scaling";
    case Status::kNotFinite: return "not finite";
    case Status::kCapacityExceeded: return "capacity exceeded";
    case Status::kDuplicate: return "duplicate";
    case Status::kBusy: return "busy";
  }
  return "unknown status";
}

}  // namespace minorctl::canopen
