#pragma once
// Why a drive bus is not usable, in terms every protocol shares, with the protocol's own detail
// kept beside it: the controller sequence and the programs act on the kind, the message names the
// node and what the protocol said (a CiA 402 EMCY code, an ODrive axis error, an SDO abort code).
#include <cstdint>

namespace minorctl::bus {

enum class FaultKind : std::uint8_t {
  kNone = 0,
  kNoAnswer,           // a joint never answered during bring-up
  kConfiguration,      // a drive refused or failed its start-up configuration
  kFeedbackLost,       // a joint's feedback missing beyond its tolerance
  kLinkLost,           // a drive's heartbeat (or any sign of life) stopped
  kDriveFault,         // the drive reports a fault or an error of its own
  kEnableFailed,       // the drive did not reach its torque-control state
  kDroppedOut,         // a running drive left its torque-control state
  kDuplicateFeedback,  // more feedback than one drive sends: two drives on one id
  kBusError,           // the CAN controller: bus-off, error passive, overflow
  kController,         // the controller's own (a bad scaling, a missing joint state)
};

constexpr const char* to_string(FaultKind k) {
  switch (k) {
    case FaultKind::kNone: return "none";
    case FaultKind::kNoAnswer: return "no answer";
    case FaultKind::kConfiguration: return "configuration failed";
    case FaultKind::kFeedbackLost: return "feedback lost";
    case FaultKind::kLinkLost: return "link lost";
    case FaultKind::kDriveFault: return "drive fault";
    case FaultKind::kEnableFailed: return "enabling failed";
    case FaultKind::kDroppedOut: return "drive dropped out";
    case FaultKind::kDuplicateFeedback: return "duplicate feedback";
    case FaultKind::kBusError: return "CAN bus error";
    case FaultKind::kController: return "controller";
  }
  return "unknown";
}

enum class Protocol : std::uint8_t { kCia402 = 0, kODrive, kMit };

constexpr const char* to_string(Protocol p) {
  switch (p) {
    case Protocol::kCia402: return "cia402";
    case Protocol::kODrive: return "odrive";
    case Protocol::kMit: return "mit";
  }
  return "unknown";
}

struct DriveFault {
  FaultKind kind = FaultKind::kNone;
  Protocol protocol = Protocol::kCia402;
  std::uint8_t node = 0;      // 0: the bus itself
  std::uint8_t bus = 0;       // which bus, where there are several
  std::uint32_t code = 0;     // the protocol's own fault enum value
  std::uint32_t detail = 0;   // abort code, EMCY code, axis error, statusword, cycles missed, ...
  const char* what = "none";  // the protocol's own words for code (static storage)
};

}  // namespace minorctl::bus
