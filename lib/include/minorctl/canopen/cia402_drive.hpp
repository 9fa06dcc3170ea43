#pragma once
// The drive side of the CiA 402 state machine (CiA 402-2 figure "state machine"), stepped by the
// caller: on_controlword() for every controlword received (RPDO1 at SYNC, or SDO 0x6040), and the
// drive's own events (self test done, fault, fault reaction done, quick stop done).
// Transitions (the numbers CiA 402 gives them; every step function returns the one taken, 0 = none):
//    1 not ready -> switch on disabled      (self_test_complete)
//    2 switch on disabled -> ready          (shutdown)
//    3 ready -> switched on                 (switch on; "switch on + enable operation" goes on with 4)
//    4 switched on -> operation enabled     (enable operation)
//    5 operation enabled -> switched on     (disable operation)
//    6 switched on -> ready                 (shutdown)
//    7 ready -> switch on disabled          (disable voltage, quick stop)
//    8 operation enabled -> ready           (shutdown)
//    9 operation enabled -> switch on disabled (disable voltage)
//   10 switched on -> switch on disabled    (disable voltage, quick stop)
//   11 operation enabled -> quick stop active (quick stop)
//   12 quick stop active -> switch on disabled (quick_stop_complete, disable voltage)
//   13 any but fault -> fault reaction active (fault)
//   14 fault reaction active -> fault       (fault_reaction_complete)
//   15 fault -> switch on disabled          (0->1 edge of controlword bit 7)
// Transition 16 (quick stop active -> operation enabled) exists only for quick-stop option codes
// 5..8; this drive uses option code 2 (ramp, then switch on disabled) and does not take it.
// Any other command in a state leaves the state unchanged.
#include <cstdint>

#include "minorctl/canopen/cia402.hpp"

namespace minorctl::canopen {

class Cia402Drive {
 public:
  constexpr DriveState state() const { return state_; }
  // Statusword: the state's bits plus the drive's other flags (voltage enabled, remote, ...).
  constexpr std::uint16_t statusword() const {
    return static_cast<std::uint16_t>(statusword_bits(state_) | (flags_ & ~statusword::kStateBits));
  }
  // Bits outside 0x006F that the drive reports (bit 4 voltage enabled, 7 warning, 9 remote, ...).
  constexpr void set_flags(std::uint16_t flags) {
    flags_ = static_cast<std::uint16_t>(flags & ~statusword::kStateBits);
  }
  // Whether the power stage may apply torque.
  constexpr bool torque_enabled() const { return state_ == DriveState::kOperationEnabled; }

  constexpr std::uint8_t on_controlword(std::uint16_t cw) {
    const bool reset_edge = (cw & controlword::kFaultResetBit) != 0 && !last_reset_bit_;
    last_reset_bit_ = (cw & controlword::kFaultResetBit) != 0;
    const Command c = decode_controlword(cw);
    switch (state_) {
      case DriveState::kSwitchOnDisabled:
        if (c == Command::kShutdown) return go(DriveState::kReadyToSwitchOn, 2);
        return 0;
      case DriveState::kReadyToSwitchOn:
        if (c == Command::kSwitchOn) return go(DriveState::kSwitchedOn, 3);
        if (c == Command::kEnableOperation)
          return go(DriveState::kOperationEnabled, 4);  // 3 then 4
        if (c == Command::kDisableVoltage || c == Command::kQuickStop)
          return go(DriveState::kSwitchOnDisabled, 7);
        return 0;
      case DriveState::kSwitchedOn:
        if (c == Command::kEnableOperation) return go(DriveState::kOperationEnabled, 4);
        if (c == Command::kShutdown) return go(DriveState::kReadyToSwitchOn, 6);
        if (c == Command::kDisableVoltage || c == Command::kQuickStop)
          return go(DriveState::kSwitchOnDisabled, 10);
        return 0;
      case DriveState::kOperationEnabled:
        if (c == Command::kSwitchOn) return go(DriveState::kSwitchedOn, 5);
        if (c == Command::kShutdown) return go(DriveState::kReadyToSwitchOn, 8);
        if (c == Command::kDisableVoltage) return go(DriveState::kSwitchOnDisabled, 9);
        if (c == Command::kQuickStop) return go(DriveState::kQuickStopActive, 11);
        return 0;
      case DriveState::kQuickStopActive:
        if (c == Command::kDisableVoltage) return go(DriveState::kSwitchOnDisabled, 12);
        return 0;
      case DriveState::kFault:
        if (reset_edge) return go(DriveState::kSwitchOnDisabled, 15);
        return 0;
      case DriveState::kNotReadyToSwitchOn:
      case DriveState::kFaultReactionActive: return 0;
    }
    return 0;
  }

  constexpr std::uint8_t self_test_complete() {
    return state_ == DriveState::kNotReadyToSwitchOn ? go(DriveState::kSwitchOnDisabled, 1) : 0;
  }
  constexpr std::uint8_t fault() {
    if (state_ == DriveState::kFault || state_ == DriveState::kFaultReactionActive) return 0;
    return go(DriveState::kFaultReactionActive, 13);
  }
  constexpr std::uint8_t fault_reaction_complete() {
    return state_ == DriveState::kFaultReactionActive ? go(DriveState::kFault, 14) : 0;
  }
  constexpr std::uint8_t quick_stop_complete() {
    return state_ == DriveState::kQuickStopActive ? go(DriveState::kSwitchOnDisabled, 12) : 0;
  }

 private:
  constexpr std::uint8_t go(DriveState next, std::uint8_t transition) {
    state_ = next;
    return transition;
  }

  DriveState state_ = DriveState::kNotReadyToSwitchOn;
  std::uint16_t flags_ = 0;
  bool last_reset_bit_ = false;
};

}  // namespace minorctl::canopen
