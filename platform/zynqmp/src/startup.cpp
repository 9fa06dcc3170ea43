// Start-up of the R5F images in C++: what runs between the reset handler (startup.S) and main, and
// the fault report every exception entry ends in.
#include <cstdint>

#include "minorctl/board/board.hpp"
#include "minorctl/zynqmp/cycle_clock.hpp"
#include "minorctl/zynqmp/startup_constants.h"
#include "minorctl/zynqmp/uart.hpp"

static_assert(STACK_PAINT == minorctl::board::kStackPaint,
              "startup.S paints what stack_peak_bytes looks for");

extern "C" {
// Linker-script symbols (zynqmp_r5.ld).
extern void (*__preinit_array_start[])();
extern void (*__preinit_array_end[])();
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();

void minorctl_board_init() noexcept;
[[noreturn]] void minorctl_board_main_returned(int status) noexcept;
[[noreturn]] void minorctl_fault_report(std::uint32_t vector, std::uint32_t spsr, std::uint32_t pc,
                                        std::uint32_t lr) noexcept;
}

extern "C" void minorctl_board_init() noexcept {
  minorctl::zynqmp::CycleClock::start();  // time since reset, for whoever reads the clock
  minorctl::zynqmp::uart0::init();        // the console, before any constructor could print
  for (auto* f = __preinit_array_start; f != __preinit_array_end; ++f) (*f)();
  for (auto* f = __init_array_start; f != __init_array_end; ++f) (*f)();
}

extern "C" void minorctl_board_main_returned(int status) noexcept {
  minorctl::board::exit(status == 0 ? minorctl::board::ExitCode::kSuccess
                                    : minorctl::board::ExitCode::kReturnedFromMain);
}

namespace {
const char* exception_name(std::uint32_t vector) noexcept {
  switch (vector) {
    case FAULT_UNDEFINED: return "undefined instruction";
    case FAULT_SVC: return "SVC";
    case FAULT_PREFETCH_ABORT: return "prefetch abort";
    case FAULT_DATA_ABORT: return "data abort";
    case FAULT_IRQ: return "unexpected IRQ";
    case FAULT_FIQ: return "unexpected FIQ";
    default: return "reserved exception";
  }
}
// The CP15 fault status and address registers (ARMv7-R).
std::uint32_t read_dfsr() noexcept {
  std::uint32_t v = 0;
  asm volatile("mrc p15, 0, %0, c5, c0, 0" : "=r"(v));
  return v;
}
std::uint32_t read_dfar() noexcept {
  std::uint32_t v = 0;
  asm volatile("mrc p15, 0, %0, c6, c0, 0" : "=r"(v));
  return v;
}
std::uint32_t read_ifsr() noexcept {
  std::uint32_t v = 0;
  asm volatile("mrc p15, 0, %0, c5, c0, 1" : "=r"(v));
  return v;
}
std::uint32_t read_ifar() noexcept {
  std::uint32_t v = 0;
  asm volatile("mrc p15, 0, %0, c6, c0, 2" : "=r"(v));
  return v;
}

// A fault inside the report (or inside a firmware's command_zero_torque) must not recurse.
volatile bool g_in_fault_report = false;
}  // namespace

// Every exception but reset (startup.S): zero torque, one line saying what happened, exit 3. It runs
// in the exception's mode, on that mode's own stack.
extern "C" void minorctl_fault_report(std::uint32_t vector, std::uint32_t spsr, std::uint32_t pc,
                                      std::uint32_t lr) noexcept {
  using namespace minorctl::board;
  if (g_in_fault_report) exit(ExitCode::kFault);
  g_in_fault_report = true;
  command_zero_torque();  // first, before anything that could fault again
  TextBuffer<200> text;
  text.put("FAULT: ").put(exception_name(vector)).put(" (vector ").put_hex(vector, 2).put(")");
  text.put(" pc=").put_hex(pc).put(" lr=").put_hex(lr).put(" spsr=").put_hex(spsr);
  if (vector == FAULT_DATA_ABORT)
    text.put(" dfsr=").put_hex(read_dfsr()).put(" dfar=").put_hex(read_dfar());
  if (vector == FAULT_PREFETCH_ABORT)
    text.put(" ifsr=").put_hex(read_ifsr()).put(" ifar=").put_hex(read_ifar());
  text.put('\n');
  write(text.c_str());
  exit(ExitCode::kFault);
}
