#pragma once
// The control clock of the R5F: the PMU cycle counter PMCCNTR (32 bits), extended to 64 bits in
// software, and microseconds from it at the board's CPU clock.
#include <cstdint>

namespace minorctl::zynqmp {

// The rate PMCCNTR counts at. QEMU's PMU counts at a fixed nominal 1 GHz (without -icount); a real
// R5F counts its RPU clock, ~500-600 MHz depending on the device and the PLL setup (the ZCU102
// reference design: 500 MHz), and this constant must be set to that board's value.
inline constexpr std::uint64_t kCpuClock_hz = 1'000'000'000u;
inline constexpr std::uint64_t kCyclesPerUs = kCpuClock_hz / 1'000'000u;
static_assert(kCpuClock_hz % 1'000'000u == 0,
              "now_us() divides by a whole number of cycles per us");

// The 64-bit count from the previous one and the counter's 32 bits now: right as long as fewer than
// 2^32 cycles passed since the previous read (4.29 s at 1 GHz, 7.1 s at 600 MHz).
constexpr std::uint64_t extend_cycles(std::uint64_t previous, std::uint32_t counter) noexcept {
  const std::uint32_t elapsed = counter - static_cast<std::uint32_t>(previous);  // modulo 2^32
  return previous + elapsed;
}
static_assert(extend_cycles(0x0'FFFF'FFF0u, 0x10u) == 0x1'0000'0010u,
              "a wrap of the counter carries");
static_assert(extend_cycles(0x1'0000'0010u, 0x20u) == 0x1'0000'0020u, "no wrap, no carry");

class CycleClock {
 public:
  // PMCR: E (bit 0) enables the counters, C (bit 2) resets the cycle counter, D (bit 3) = 0 counts
  // every cycle (not every 64th); PMCNTENSET bit 31 enables PMCCNTR. The board calls this at reset.
  static void start() noexcept {
    asm volatile("mcr p15, 0, %0, c9, c12, 0" ::"r"(0x5u));         // PMCR = E | C
    asm volatile("mcr p15, 0, %0, c9, c12, 1" ::"r"(0x80000000u));  // PMCNTENSET = C
    asm volatile("isb");
  }
  static std::uint32_t counter() noexcept {
    std::uint32_t value = 0;
    asm volatile("mrc p15, 0, %0, c9, c13, 0" : "=r"(value));  // PMCCNTR
    return value;
  }

  // Cycles since start(); each reader keeps its own extension state, and must read at least once
  // per 2^32 cycles (a control loop does, every cycle).
  std::uint64_t cycles() noexcept {
    last_ = extend_cycles(last_, counter());
    return last_;
  }
  std::uint64_t now_us() noexcept { return cycles() / kCyclesPerUs; }

 private:
  std::uint64_t last_ = 0;
};

}  // namespace minorctl::zynqmp
