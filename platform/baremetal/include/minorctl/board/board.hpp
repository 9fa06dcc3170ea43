#pragma once
// Board support API for the bare-metal images (QEMU MPS2 an500 = Cortex-M7, an386 = Cortex-M4F; ZCU102 = R5F).
// Everything a firmware needs from the board: text output, exit, the zero-torque hook and the stack
// region. On the MPS2 output and exit go through Arm semihosting, on the R5F output goes to UART0; a real
// board replaces write() and exit() (UART/RTT, a reset) and nothing above this header changes.
#include <cstddef>
#include <cstdint>

#include "minorctl/board/format.hpp"

namespace minorctl::board {

#ifdef MINORCTL_TARGET_SCALAR
using Scalar = MINORCTL_TARGET_SCALAR;  // double on the Cortex-M7 and R5F, float on the Cortex-M4F
#endif

// Exit status of the image: QEMU's exit status is this value (semihosting SYS_EXIT_EXTENDED).
enum class ExitCode : std::uint8_t {
  kSuccess = 0,
  kCheckFailed = 1,       // the firmware's own result check failed
  kAssert = 2,            // an assert (project or Eigen) failed
  kFault = 3,             // HardFault, MemManage, BusFault, UsageFault, NMI
  kReturnedFromMain = 4,  // main returned non-zero
  kNotStarted = 5,        // a CAN master's drives never came up (no boot-up, configuration failed)
  kSafeStop = 6,          // a CAN master stopped the drives on a fault or a crossed bound
};

// Writes NUL-terminated text (MPS2: semihosting SYS_WRITE0, on QEMU's stderr; R5F: UART0, on stdout).
void write(const char* text) noexcept;
// Ends the run; on QEMU the process exits with `code`.
[[noreturn]] void exit(ExitCode code) noexcept;

// Commands zero torque on every drive. Called first by the assert and fault handlers, before anything
// is printed. The default (weak) definition prints "zero torque commanded"; a firmware that drives
// real hardware defines its own, which must not assert, allocate or wait on an interrupt.
void command_zero_torque() noexcept;
// How many times command_zero_torque's default definition ran (tests of the handlers read it).
std::uint32_t zero_torque_count() noexcept;

// The stack: [stack_start, stack_end), growing down from stack_end. The reset handler fills all of it
// with kStackPaint before main, so stack_peak_bytes() is the deepest use since reset.
inline constexpr std::uint32_t kStackPaint = 0xC0FFEE5Au;
std::uintptr_t stack_start() noexcept;
std::uintptr_t stack_end() noexcept;
std::size_t stack_peak_bytes() noexcept;
// Re-paints the stack below the caller's frame (keeping `margin_bytes` below the current stack
// pointer untouched) so that the next stack_peak_bytes() measures only what runs afterwards.
void stack_repaint(std::size_t margin_bytes = 64) noexcept;

// Output helpers: one line per call, "name = value".
void print(const char* text) noexcept;  // text as is, no newline added
void print_line(const char* name, std::int64_t value) noexcept;
void print_hex(const char* name, std::uint32_t value) noexcept;
// "name = <decimal> <IEEE bits>"; the bits are exact, the decimal is for reading.
void print_line(const char* name, float value) noexcept;
void print_line(const char* name, double value) noexcept;  // not linked unless used (gc-sections)

}  // namespace minorctl::board

// The assert handler (newlib's assert() and Eigen's eigen_assert end here): zero torque, report, exit.
extern "C" [[noreturn]] void minorctl_assert_handler(const char* file, int line,
                                                     const char* function,
                                                     const char* expression) noexcept;

// Linker-script symbols of the stack region (for the stack-painting measurements).
extern "C" std::uint32_t __stack_start[];
extern "C" std::uint32_t __stack_end[];
