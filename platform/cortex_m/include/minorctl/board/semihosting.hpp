#pragma once
// Arm semihosting (Thumb: "bkpt 0xAB", operation in r0, argument in r1). QEMU's -semihosting serves
// it; on a board without a debugger attached the bkpt faults, so real firmware does not call this.
#include <cstdint>

namespace minorctl::board::semihosting {

inline constexpr std::uint32_t kSysWrite0 = 0x04;
inline constexpr std::uint32_t kSysExit = 0x18;
inline constexpr std::uint32_t kSysExitExtended = 0x20;
inline constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026;

inline std::uint32_t call(std::uint32_t operation, const void* argument) noexcept {
  register std::uint32_t r0 asm("r0") = operation;
  register const void* r1 asm("r1") = argument;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

}  // namespace minorctl::board::semihosting
