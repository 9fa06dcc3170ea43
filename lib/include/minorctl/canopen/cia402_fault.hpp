#pragma once
// The CiA 402 master's own fault vocabulary (Cia402Bus), with the node and the protocol's detail.
// bus::DriveFault carries it protocol-neutrally (to_drive_fault()).
#include <cstdint>

#include "minorctl/bus/drive_fault.hpp"

namespace minorctl::canopen {

// Why the bus is not usable; the first one met is kept with the node it concerns.
enum class BusFault : std::uint8_t {
  kNone = 0,
  kSdoAborted,         // a drive refused a configuration transfer (detail: abort code)
  kSdoTimeout,         // a drive did not answer an SDO request (detail: object index)
  kModeNotAccepted,    // 0x6061 did not read back 10 (detail: the mode read)
  kBadScaling,         // 0x6076 or 0x608F read as zero
  kHeartbeatLost,      // no heartbeat within the timeout
  kTpdoTimeout,        // no TPDO1 within the timeout
  kEmergency,          // the drive sent an EMCY (detail: error code)
  kDriveFault,         // the statusword reports fault or fault reaction
  kEnableFailed,       // the CiA 402 enabling sequence failed (detail: EnableFailure)
  kDroppedOut,         // a running drive left operation enabled (detail: statusword)
  kBusOff,             // the CAN controller went bus-off
  kErrorPassive,       // the CAN controller is error passive
  kController,         // the CAN controller reported a problem (overflow, ...)
  kDuplicateFeedback,  // a node sent more TPDO1s than it had SYNCs (detail: the surplus)
};

constexpr const char* to_string(BusFault f) {
  switch (f) {
    case BusFault::kNone: return "none";
    case BusFault::kSdoAborted: return "SDO transfer aborted by the drive";
    case BusFault::kSdoTimeout: return "SDO timeout";
    case BusFault::kModeNotAccepted: return "drive did not accept cyclic synchronous torque mode";
    case BusFault::kBadScaling: return "invalid drive scaling";
    case BusFault::kHeartbeatLost: return "heartbeat lost";
    case BusFault::kTpdoTimeout: return "TPDO1 timeout";
    case BusFault::kEmergency: return "emergency message";
    case BusFault::kDriveFault: return "drive reports fault";
    case BusFault::kEnableFailed: return "enabling sequence failed";
    case BusFault::kDroppedOut: return "drive left operation enabled";
    case BusFault::kBusOff: return "CAN bus-off";
    case BusFault::kErrorPassive: return "CAN error passive";
    case BusFault::kController: return "CAN controller problem";
    case BusFault::kDuplicateFeedback:
      return "more TPDO1s than SYNCs from one node (a duplicate node id, or TPDO1s over a cycle "
             "late)";
  }
  return "unknown";
}

struct BusFaultInfo {
  BusFault fault = BusFault::kNone;
  std::uint8_t node = 0;     // 0: the bus itself
  std::uint32_t detail = 0;  // abort code, EMCY code, object index, statusword, ...
};

// The protocol-neutral kind of each CiA 402 fault.
constexpr bus::FaultKind kind_of(BusFault f) {
  switch (f) {
    case BusFault::kNone: return bus::FaultKind::kNone;
    case BusFault::kSdoAborted:
    case BusFault::kSdoTimeout:
    case BusFault::kModeNotAccepted:
    case BusFault::kBadScaling: return bus::FaultKind::kConfiguration;
    case BusFault::kHeartbeatLost: return bus::FaultKind::kLinkLost;
    case BusFault::kTpdoTimeout: return bus::FaultKind::kFeedbackLost;
    case BusFault::kEmergency:
    case BusFault::kDriveFault: return bus::FaultKind::kDriveFault;
    case BusFault::kEnableFailed: return bus::FaultKind::kEnableFailed;
    case BusFault::kDroppedOut: return bus::FaultKind::kDroppedOut;
    case BusFault::kBusOff:
    case BusFault::kErrorPassive:
    case BusFault::kController: return bus::FaultKind::kBusError;
    case BusFault::kDuplicateFeedback: return bus::FaultKind::kDuplicateFeedback;
  }
  return bus::FaultKind::kController;
}

constexpr bus::DriveFault to_drive_fault(const BusFaultInfo& f) {
  return bus::DriveFault{
      kind_of(f.fault), bus::Protocol::kCia402, f.node, 0, static_cast<std::uint32_t>(f.fault),
      f.detail,         to_string(f.fault)};
}

}  // namespace minorctl::canopen
