#pragma once
// CiA 402 words: the controlword commands and the drive states the statusword reports.
//   controlword (bits 7, 3, 2, 1, 0)          statusword (mask, value)
//   shutdown          0 x 1 1 0  (0x06)       not ready to switch on (0x4F, 0x00)
//   switch on         0 0 1 1 1  (0x07)       switch on disabled     (0x4F, 0x40)
//   enable operation  0 1 1 1 1  (0x0F)       ready to switch on     (0x6F, 0x21)
//   disable voltage   0 x x 0 x  (0x00)       switched on            (0x6F, 0x23)
//   quick stop        0 x 0 1 x  (0x02)       operation enabled      (0x6F, 0x27)
//   disable operation 0 0 1 1 1  (0x07)       quick stop active      (0x6F, 0x07)
//   fault reset       0->1 edge of bit 7      fault reaction active  (0x4F, 0x0F)
//                                             fault                  (0x4F, 0x08)
#include <cstdint>

#include "minorctl/canopen/status.hpp"

namespace minorctl::canopen {

namespace controlword {
inline constexpr std::uint16_t kDisableVoltage = 0x0000;
inline constexpr std::uint16_t kQuickStop = 0x0002;
inline constexpr std::uint16_t kShutdown = 0x0006;
inline constexpr std::uint16_t kSwitchOn = 0x0007;
inline constexpr std::uint16_t kDisableOperation = 0x0007;
inline constexpr std::uint16_t kEnableOperation = 0x000F;
inline constexpr std::uint16_t kFaultReset = 0x0080;
inline constexpr std::uint16_t kFaultResetBit = 0x0080;
}  // namespace controlword

namespace statusword {
inline constexpr std::uint16_t kReadyToSwitchOn = 0x0001;
inline constexpr std::uint16_t kSwitchedOn = 0x0002;
inline constexpr std::uint16_t kOperationEnabled = 0x0004;
inline constexpr std::uint16_t kFault = 0x0008;
inline constexpr std::uint16_t kVoltageEnabled = 0x0010;
inline constexpr std::uint16_t kQuickStop = 0x0020;  // active low: 0 = quick stop in progress
inline constexpr std::uint16_t kSwitchOnDisabled = 0x0040;
inline constexpr std::uint16_t kWarning = 0x0080;
inline constexpr std::uint16_t kRemote = 0x0200;
inline constexpr std::uint16_t kTargetReached = 0x0400;
inline constexpr std::uint16_t kStateBits = 0x006F;  // the bits that encode the state
}  // namespace statusword

enum class DriveState : std::uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
};

// The defining bits of a state (what a drive puts into bits 0..3, 5, 6 of its statusword).
constexpr std::uint16_t statusword_bits(DriveState s) {
  switch (s) {
    case DriveState::kNotReadyToSwitchOn: return 0x0000;
    case DriveState::kSwitchOnDisabled: return 0x0040;
    case DriveState::kReadyToSwitchOn: return 0x0021;
    case DriveState::kSwitchedOn: return 0x0023;
    case DriveState::kOperationEnabled: return 0x0027;
    case DriveState::kQuickStopActive: return 0x0007;
    case DriveState::kFaultReactionActive: return 0x000F;
    case DriveState::kFault: return 0x0008;
  }
  return 0x0000;
}

// The state a statusword reports; kOutOfRange for a pattern CiA 402 does not define.
constexpr Status decode_statusword(std::uint16_t sw, DriveState& state) {
  DriveState s{};
  switch (sw & 0x4Fu) {
    case 0x00: s = DriveState::kNotReadyToSwitchOn; break;
    case 0x40: s = DriveState::kSwitchOnDisabled; break;
    case 0x0F: s = DriveState::kFaultReactionActive; break;
    case 0x08: s = DriveState::kFault; break;
    default:
      switch (sw & 0x6Fu) {
        case 0x21: s = DriveState::kReadyToSwitchOn; break;
        case 0x23: s = DriveState::kSwitchedOn; break;
        case 0x27: s = DriveState::kOperationEnabled; break;
        case 0x07: s = DriveState::kQuickStopActive; break;
        default: return Status::kOutOfRange;
      }
  }
  state = s;
  return Status::kOk;
}

// The command a controlword carries (bits 0..3 and 7; bits 4..6, 8 and up are mode-specific or
// halt and do not change the state). With bit 7 set the word is the fault-reset command, acted on
// only at its 0->1 edge in the fault state; in every other state it is no command (kNone).
enum class Command : std::uint8_t {
  kNone,
  kShutdown,
  kSwitchOn,
  kEnableOperation,
  kDisableVoltage,
  kQuickStop,
  kFaultReset
};

constexpr Command decode_controlword(std::uint16_t cw) {
  if (cw & controlword::kFaultResetBit) return Command::kFaultReset;
  if ((cw & 0x02u) == 0) return Command::kDisableVoltage;  // x x 0 x
  if ((cw & 0x06u) == 0x02u) return Command::kQuickStop;   // x 0 1 x
  if ((cw & 0x07u) == 0x06u) return Command::kShutdown;    // x 1 1 0
  if ((cw & 0x0Fu) == 0x07u) return Command::kSwitchOn;    // 0 1 1 1 (also disable operation)
  return Command::kEnableOperation;                        // 1 1 1 1
}

}  // namespace minorctl::canopen
