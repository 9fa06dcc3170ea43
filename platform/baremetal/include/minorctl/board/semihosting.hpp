#pragma once
// Arm semihosting: operation in r0, argument in r1, then the trap of the core's profile:
//   M profile (Cortex-M7/M4F): "bkpt 0xAB";
//   A/R profile (Cortex-R5F):  "svc 0xAB" in Thumb state, "svc 0x123456" in ARM state.
// QEMU's -semihosting (-semihosting-config enable=on) serves it. On a board without a debugger
// attached the bkpt faults and the svc is a plain SVC exception (the fault report), so real firmware
// does not call this.
#include <cstdint>

namespace minorctl::board::semihosting {

inline constexpr std::uint32_t kSysWrite0 = 0x04;
inline constexpr std::uint32_t kSysExit = 0x18;
inline constexpr std::uint32_t kSysExitExtended = 0x20;
inline constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026;
inline constexpr std::uint32_t kAdpStoppedInternalError = 0x20024;

inline std::uint32_t call(std::uint32_t operation, const void* argument) noexcept {
  register std::uint32_t r0 asm("r0") = operation;
  register const void* r1 asm("r1") = argument;
#if defined(__ARM_ARCH_PROFILE) && __ARM_ARCH_PROFILE == 'M'
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
#elif defined(__thumb__)
  // lr: a debugger that serves the call by catching the SVC leaves LR_svc overwritten.
  asm volatile("svc 0xAB" : "+r"(r0) : "r"(r1) : "memory", "lr");
#else
  asm volatile("svc 0x123456" : "+r"(r0) : "r"(r1) : "memory", "lr");
#endif
  return r0;
}

}  // namespace minorctl::board::semihosting
