#pragma once
// The object dictionary entries this project uses (CiA 301 communication, CiA 402 drive profile).
#include <cstdint>

namespace minorctl::canopen::object {

inline constexpr std::uint16_t kErrorRegister = 0x1001;            // u8
inline constexpr std::uint16_t kProducerHeartbeatTime = 0x1017;    // u16, ms (0 = off)
inline constexpr std::uint16_t kControlword = 0x6040;              // u16
inline constexpr std::uint16_t kStatusword = 0x6041;               // u16
inline constexpr std::uint16_t kModesOfOperation = 0x6060;         // i8
inline constexpr std::uint16_t kModesOfOperationDisplay = 0x6061;  // i8
inline constexpr std::uint16_t kPositionActual = 0x6064;           // i32, increments
inline constexpr std::uint16_t kVelocityActual = 0x606C;           // i32, increments/s
inline constexpr std::uint16_t kTargetTorque = 0x6071;             // i16, per-mille of 0x6076
inline constexpr std::uint16_t kMotorRatedTorque = 0x6076;         // u32, mNm
inline constexpr std::uint16_t kTorqueActual = 0x6077;             // i16, per-mille of 0x6076
inline constexpr std::uint16_t kPositionEncoderResolution =
    0x608F;  // sub 1 increments u32, sub 2 motor revolutions u32
inline constexpr std::uint8_t kEncoderIncrementsSub = 1;
inline constexpr std::uint8_t kMotorRevolutionsSub = 2;

inline constexpr std::int8_t kModeCyclicSynchronousTorque = 10;  // CST

}  // namespace minorctl::canopen::object
