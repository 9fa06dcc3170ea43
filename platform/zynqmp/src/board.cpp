// write() and exit() of the R5F images; the rest of the board runtime (assert handler, zero-torque
// hook, stack measurement, C++ runtime symbols) is shared with the other bare-metal boards:
// platform/baremetal/src/runtime.cpp. The board API is platform/baremetal/include/minorctl/board/board.hpp.
//
// Console: UART0 only, so one stream carries everything (QEMU's -serial stdio: the process's
// stdout), as on the real board. Exit: semihosting SYS_EXIT_EXTENDED, which ends QEMU with the code;
// a real board has no debugger to serve it and replaces exit() by a reset or a halt.
#include "minorctl/board/board.hpp"

#include "minorctl/board/semihosting.hpp"
#include "minorctl/zynqmp/uart.hpp"

namespace minorctl::board {

void write(const char* text) noexcept { zynqmp::uart0::write(text); }

void exit(ExitCode code) noexcept {
  namespace sh = semihosting;
  zynqmp::uart0::flush();  // the last line must reach the console before QEMU ends
  // SYS_EXIT_EXTENDED takes {reason, status}; QEMU exits with `status` for ApplicationExit.
  const std::uint32_t block[2] = {sh::kAdpStoppedApplicationExit, static_cast<std::uint32_t>(code)};
  sh::call(sh::kSysExitExtended, block);
  // Only reached if the host ignored the extended call: plain SYS_EXIT, any failure becomes status 1.
  sh::call(sh::kSysExit, reinterpret_cast<const void*>(code == ExitCode::kSuccess
                                                           ? sh::kAdpStoppedApplicationExit
                                                           : sh::kAdpStoppedInternalError));
  for (;;) asm volatile("wfi");
}

}  // namespace minorctl::board
