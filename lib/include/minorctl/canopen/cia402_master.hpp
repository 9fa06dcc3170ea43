#pragma once
// The master side of CiA 402: brings one drive to operation enabled, one state at a time,
//   switch on disabled --0x06 shutdown--> ready to switch on --0x07 switch on--> switched on
//   --0x0F enable operation--> operation enabled
// clearing a fault on the way with a 0->1 edge of controlword bit 7 (0x00 then 0x80).
// Stepped by the caller once per cycle with the drive's latest statusword (TPDO2) and the caller's
// microsecond clock (u32, wrap-safe); step() returns the controlword to send in the next RPDO1.
// Timeout: the drive must change state within step_timeout_us of the last change, else kFailed.
// Once enabled, a drive that leaves operation enabled (fault, quick stop, ...) is kFailed with
// kDroppedOut: the controller decides whether to start() again. In kIdle and kFailed the
// controlword is disable voltage (0x0000), which takes the power stage off.
#include <cstdint>

#include "minorctl/canopen/cia402.hpp"
#include "minorctl/canopen/status.hpp"

namespace minorctl::canopen {

enum class EnablePhase : std::uint8_t { kIdle, kEnabling, kEnabled, kFailed };

enum class EnableFailure : std::uint8_t {
  kNone,
  kTimeout,          // the drive did not change state in time (state(): where it stuck)
  kFaultNotCleared,  // still in fault after max_fault_resets resets
  kDroppedOut,       // left operation enabled after having reached it
  kBadStatusword,    // the statusword stayed a pattern CiA 402 does not define until the timeout
};

struct EnablerConfig {
  std::uint32_t step_timeout_us = 500'000;
  std::uint8_t max_fault_resets = 1;
};

class Cia402Enabler {
 public:
  constexpr Cia402Enabler() = default;
  constexpr explicit Cia402Enabler(EnablerConfig config) : config_(config) {}

  // Begins (or restarts) the enabling sequence.
  constexpr void start(std::uint32_t now_us) {
    phase_ = EnablePhase::kEnabling;
    failure_ = EnableFailure::kNone;
    resets_used_ = 0;
    have_state_ = false;
    since_us_ = now_us;
    controlword_ = controlword::kDisableVoltage;
  }
  // Back to idle: the next controlwords disable the voltage.
  constexpr void stop() {
    phase_ = EnablePhase::kIdle;
    failure_ = EnableFailure::kNone;
    controlword_ = controlword::kDisableVoltage;
  }

  constexpr std::uint16_t step(std::uint16_t sw, std::uint32_t now_us) {
    DriveState s{};
    const bool valid = decode_statusword(sw, s) == Status::kOk;
    if (phase_ == EnablePhase::kEnabled) {
      if (valid && s == DriveState::kOperationEnabled) return controlword_;
      if (valid) state_ = s;
      return fail(EnableFailure::kDroppedOut);
    }
    if (phase_ != EnablePhase::kEnabling) return controlword_;

    if (valid && (!have_state_ || s != state_)) {
      state_ = s;
      have_state_ = true;
      since_us_ = now_us;
    } else if (static_cast<std::uint32_t>(now_us - since_us_) >= config_.step_timeout_us) {
      if (!valid) return fail(EnableFailure::kBadStatusword);
      if (state_ == DriveState::kFault && resets_used_ >= config_.max_fault_resets) {
        return fail(EnableFailure::kFaultNotCleared);
      }
      return fail(EnableFailure::kTimeout);
    }
    if (!valid) return controlword_;  // keep the last command until the statusword makes sense

    switch (state_) {
      case DriveState::kNotReadyToSwitchOn:
      case DriveState::kFaultReactionActive: controlword_ = controlword::kDisableVoltage; break;
      case DriveState::kSwitchOnDisabled: controlword_ = controlword::kShutdown; break;
      case DriveState::kReadyToSwitchOn: controlword_ = controlword::kSwitchOn; break;
      case DriveState::kSwitchedOn: controlword_ = controlword::kEnableOperation; break;
      case DriveState::kOperationEnabled:
        controlword_ = controlword::kEnableOperation;
        phase_ = EnablePhase::kEnabled;
        break;
      case DriveState::kQuickStopActive: controlword_ = controlword::kDisableVoltage; break;
      case DriveState::kFault:
        if (controlword_ & controlword::kFaultResetBit) {
          // The edge was sent; drop bit 7 again so that a further reset makes a new edge.
          controlword_ = controlword::kDisableVoltage;
        } else if (resets_used_ < config_.max_fault_resets) {
          controlword_ = controlword::kFaultReset;
          ++resets_used_;
        }
        break;
    }
    return controlword_;
  }

  constexpr EnablePhase phase() const { return phase_; }
  constexpr EnableFailure failure() const { return failure_; }
  constexpr bool enabled() const { return phase_ == EnablePhase::kEnabled; }
  // The drive state last seen (meaningful once a valid statusword arrived).
  constexpr DriveState state() const { return state_; }
  constexpr std::uint16_t controlword() const { return controlword_; }
  constexpr std::uint8_t fault_resets_used() const { return resets_used_; }

 private:
  constexpr std::uint16_t fail(EnableFailure f) {
    phase_ = EnablePhase::kFailed;
    failure_ = f;
    controlword_ = controlword::kDisableVoltage;
    return controlword_;
  }

  EnablerConfig config_{};
  EnablePhase phase_ = EnablePhase::kIdle;
  EnableFailure failure_ = EnableFailure::kNone;
  DriveState state_ = DriveState::kNotReadyToSwitchOn;
  bool have_state_ = false;
  std::uint8_t resets_used_ = 0;
  std::uint32_t since_us_ = 0;
  std::uint16_t controlword_ = controlword::kDisableVoltage;
};

}  // namespace minorctl::canopen
