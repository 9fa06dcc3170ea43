#pragma once
// The ODrive host side's own fault vocabulary (ODriveBus), with the node and the detail the
// protocol gave. bus::DriveFault carries it protocol-neutrally (to_drive_fault()).
#include <cstdint>

#include "minorctl/bus/drive_fault.hpp"

namespace minorctl::odrive {

// Why the bus is not usable; the first one met is kept.
enum class ODriveFault : std::uint8_t {
  kNone = 0,
  kBadConfig,  // a joint's node id or gearing or torque limit is invalid, or two joints share a node
  kNoHeartbeat,    // an axis sent no heartbeat within the timeout after start() (detail: 0)
  kAxisError,      // a heartbeat reports axis_error != 0 (detail: the 0.6 error bits)
  kHeartbeatLost,  // the heartbeats of an axis stopped (detail: us since the last one)
  kFeedbackLost,  // no estimate younger than the maximum age, beyond the tolerance (detail: cycles in a row)
  kEnableTimeout,  // an axis did not report CLOSED_LOOP_CONTROL in time (detail: its last axis_state)
  kLeftClosedLoop,  // an enabled axis reports another state (detail: that axis_state)
  kDuplicateFeedback,  // more estimates from one node than one drive sends (detail: estimates in the window)
  kBusOff,             // the CAN controller went bus-off
  kErrorPassive,   // the CAN controller is error passive
  kCanController,  // the CAN controller reported a problem (overflow, ...)
  kController,     // raised by the controller through the seam
};

constexpr const char* to_string(ODriveFault f) {
  switch (f) {
    case ODriveFault::kNone: return "none";
    case ODriveFault::kBadConfig: return "invalid ODrive joint configuration";
    case ODriveFault::kNoHeartbeat: return "no heartbeat from the axis";
    case ODriveFault::kAxisError: return "axis reports an error";
    case ODriveFault::kHeartbeatLost: return "heartbeat lost";
    case ODriveFault::kFeedbackLost: return "encoder estimates too old";
    case ODriveFault::kEnableTimeout: return "axis did not enter closed loop control";
    case ODriveFault::kLeftClosedLoop: return "axis left closed loop control";
    case ODriveFault::kDuplicateFeedback:
      return "more encoder estimates than one axis sends (duplicate node id?)";
    case ODriveFault::kBusOff: return "CAN bus-off";
    case ODriveFault::kErrorPassive: return "CAN error passive";
    case ODriveFault::kCanController: return "CAN controller problem";
    case ODriveFault::kController: return "controller";
  }
  return "unknown";
}

constexpr bus::FaultKind kind_of(ODriveFault f) {
  switch (f) {
    case ODriveFault::kNone: return bus::FaultKind::kNone;
    case ODriveFault::kBadConfig: return bus::FaultKind::kConfiguration;
    case ODriveFault::kNoHeartbeat: return bus::FaultKind::kNoAnswer;
    case ODriveFault::kAxisError: return bus::FaultKind::kDriveFault;
    case ODriveFault::kHeartbeatLost: return bus::FaultKind::kLinkLost;
    case ODriveFault::kFeedbackLost: return bus::FaultKind::kFeedbackLost;
    case ODriveFault::kEnableTimeout: return bus::FaultKind::kEnableFailed;
    case ODriveFault::kLeftClosedLoop: return bus::FaultKind::kDroppedOut;
    case ODriveFault::kDuplicateFeedback: return bus::FaultKind::kDuplicateFeedback;
    case ODriveFault::kBusOff:
    case ODriveFault::kErrorPassive:
    case ODriveFault::kCanController: return bus::FaultKind::kBusError;
    case ODriveFault::kController: return bus::FaultKind::kController;
  }
  return bus::FaultKind::kController;
}

struct FaultInfo {
  ODriveFault fault = ODriveFault::kNone;
  std::uint8_t node = 0;  // 0: the bus itself
  std::uint32_t detail = 0;
  constexpr bool operator==(const FaultInfo&) const = default;
};

constexpr bus::DriveFault to_drive_fault(const FaultInfo& f) {
  return bus::DriveFault{
      kind_of(f.fault), bus::Protocol::kODrive, f.node, 0, static_cast<std::uint32_t>(f.fault),
      f.detail,         to_string(f.fault)};
}

}  // namespace minorctl::odrive
