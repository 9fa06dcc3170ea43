#pragma once
// The MIT-mode host side's own fault vocabulary (MitBus), and its protocol-neutral kind.
#include <cstdint>

#include "minorctl/bus/drive_fault.hpp"

namespace minorctl::mit {

enum class MitFault : std::uint8_t {
  kNone = 0,
  kBadConfig,  // a joint's ranges, id (1..0x7F, distinct), ratio or sign is not usable (detail: joint)
  kNoAnswer,           // a motor never answered in bring-up or enabling
  kFeedbackLost,       // replies missing beyond the tolerance (detail: cycles missed)
  kDuplicateFeedback,  // more replies than frames sent (detail: the surplus)
  kMotorError,         // an 8-byte reply with a non-zero error code (detail: the code)
  kBusOff,
  kErrorPassive,
  kController,  // the CAN controller reported a problem (overflow, ...)
};

constexpr const char* to_string(MitFault f) {
  switch (f) {
    case MitFault::kNone: return "none";
    case MitFault::kBadConfig: return "bad joint configuration";
    case MitFault::kNoAnswer: return "motor did not answer";
    case MitFault::kFeedbackLost: return "motor replies lost";
    case MitFault::kDuplicateFeedback:
      return "more replies than commands (two motors on one id, a motor answering twice, or "
             "replies "
             "over a cycle late)";
    case MitFault::kMotorError: return "motor reports an error code";
    case MitFault::kBusOff: return "CAN bus-off";
    case MitFault::kErrorPassive: return "CAN error passive";
    case MitFault::kController: return "CAN controller problem";
  }
  return "unknown";
}

constexpr bus::FaultKind kind_of(MitFault f) {
  switch (f) {
    case MitFault::kNone: return bus::FaultKind::kNone;
    case MitFault::kBadConfig: return bus::FaultKind::kConfiguration;
    case MitFault::kNoAnswer: return bus::FaultKind::kNoAnswer;
    case MitFault::kFeedbackLost: return bus::FaultKind::kFeedbackLost;
    case MitFault::kDuplicateFeedback: return bus::FaultKind::kDuplicateFeedback;
    case MitFault::kMotorError: return bus::FaultKind::kDriveFault;
    case MitFault::kBusOff:
    case MitFault::kErrorPassive:
    case MitFault::kController: return bus::FaultKind::kBusError;
  }
  return bus::FaultKind::kController;
}

struct FaultInfo {
  MitFault fault = MitFault::kNone;
  std::uint8_t node = 0;  // the motor id; 0: the bus itself
  std::uint32_t detail = 0;
  constexpr bool operator==(const FaultInfo&) const = default;
};

constexpr bus::DriveFault to_drive_fault(const FaultInfo& f) {
  return bus::DriveFault{
      kind_of(f.fault), bus::Protocol::kMit, f.node, 0, static_cast<std::uint32_t>(f.fault),
      f.detail,         to_string(f.fault)};
}

}  // namespace minorctl::mit
