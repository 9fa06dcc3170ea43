#pragma once
// The board console: UART0 of the Zynq UltraScale+ PS, a Cadence UART (UG1085, "UART Controller").
// Transmit only, polled. On silicon the FSBL has already set the baud rate (BAUDGEN/BAUDDIV, 115200
// on the ZCU102); init() leaves it alone. QEMU sends the bytes to its -serial backend.
#include <cstdint>

namespace minorctl::zynqmp::uart0 {

inline constexpr std::uintptr_t kBase = 0xFF000000u;
inline constexpr std::uintptr_t kControl = kBase + 0x00;  // CR
inline constexpr std::uintptr_t kMode = kBase + 0x04;     // MR
inline constexpr std::uintptr_t kStatus = kBase + 0x2C;   // SR
inline constexpr std::uintptr_t kFifo = kBase + 0x30;     // TX/RX FIFO

inline constexpr std::uint32_t kControlRxReset = 1u << 0;
inline constexpr std::uint32_t kControlTxReset = 1u << 1;
inline constexpr std::uint32_t kControlRxEnable = 1u << 2;
inline constexpr std::uint32_t kControlTxEnable = 1u << 4;
inline constexpr std::uint32_t kMode8N1 =
    0x20u;  // 8 data bits, no parity (PAR = 0b100), 1 stop bit
inline constexpr std::uint32_t kStatusTxEmpty = 1u << 3;
inline constexpr std::uint32_t kStatusTxFull = 1u << 4;

// A byte at 115200 baud takes ~87 us; this many polls of a full FIFO (several ms at any R5 clock)
// means the UART is not clocked, and output is dropped rather than hanging the control loop.
inline constexpr std::uint32_t kMaxPolls = 1'000'000u;

inline volatile std::uint32_t& reg(std::uintptr_t address) noexcept {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

inline void init() noexcept {
  reg(kControl) = kControlRxReset | kControlTxReset;  // empty both FIFOs
  reg(kMode) = kMode8N1;
  reg(kControl) = kControlRxEnable | kControlTxEnable;
}

// false: the FIFO stayed full for kMaxPolls polls and the byte was dropped.
inline bool put(char c) noexcept {
  for (std::uint32_t poll = 0; poll < kMaxPolls; ++poll) {
    if ((reg(kStatus) & kStatusTxFull) == 0) {
      reg(kFifo) = static_cast<std::uint8_t>(c);
      return true;
    }
  }
  return false;
}

inline void write(const char* text) noexcept {
  while (*text != '\0') {
    if (!put(*text++)) return;
  }
}

// Waits (bounded) until the TX FIFO is empty, so nothing is lost when the run ends right after.
inline void flush() noexcept {
  for (std::uint32_t poll = 0; poll < kMaxPolls && (reg(kStatus) & kStatusTxEmpty) == 0; ++poll) {
  }
}

}  // namespace minorctl::zynqmp::uart0
