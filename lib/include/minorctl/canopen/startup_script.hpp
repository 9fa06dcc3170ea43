#pragma once
// The SDO start-up configuration of every CiA 402 drive, as one table (docs/protocol.md, "Start-up
// sequence"): canopen::Cia402Bus runs it step by step, one transfer at a time per drive, and
// uses what each read returns. No scaling is assumed: what the drive reports is what is used.
#include <array>
#include <cstdint>

#include "minorctl/canopen/objects.hpp"

namespace minorctl::canopen {

enum class StartupAction : std::uint8_t { kWrite, kRead };

// What a step's value is (writes) or what the read value is used for.
enum class StartupUse : std::uint8_t {
  kHeartbeatPeriod,    // write: the master's configured heartbeat period, ms
  kLiteral,            // write: StartupStep::value
  kMustBeCst,          // read: must be 10 (cyclic synchronous torque), else the drive is refused
  kRatedTorque,        // read: 0x6076, mNm
  kEncoderIncrements,  // read: 0x608F:01
  kMotorRevolutions,   // read: 0x608F:02
};

struct StartupStep {
  StartupAction action = StartupAction::kRead;
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint8_t size = 0;  // bytes of the expedited transfer
  StartupUse use = StartupUse::kLiteral;
  std::uint32_t value = 0;  // kLiteral writes
};

inline constexpr std::array<StartupStep, 6> kStartupScript{{
    {StartupAction::kWrite, object::kProducerHeartbeatTime, 0, 2, StartupUse::kHeartbeatPeriod, 0},
    {StartupAction::kWrite, object::kModesOfOperation, 0, 1, StartupUse::kLiteral,
     static_cast<std::uint8_t>(object::kModeCyclicSynchronousTorque)},
    {StartupAction::kRead, object::kModesOfOperationDisplay, 0, 1, StartupUse::kMustBeCst, 0},
    {StartupAction::kRead, object::kMotorRatedTorque, 0, 4, StartupUse::kRatedTorque, 0},
    {StartupAction::kRead, object::kPositionEncoderResolution, object::kEncoderIncrementsSub, 4,
     StartupUse::kEncoderIncrements, 0},
    {StartupAction::kRead, object::kPositionEncoderResolution, object::kMotorRevolutionsSub, 4,
     StartupUse::kMotorRevolutions, 0},
}};

}  // namespace minorctl::canopen
