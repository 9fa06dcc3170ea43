// write() and exit() of the MPS2 images: both over Arm semihosting (QEMU prints SYS_WRITE0 text on its
// stderr and exits with SYS_EXIT_EXTENDED's status). The rest of the board runtime is shared with the
// other bare-metal boards: platform/baremetal/src/runtime.cpp.
#include "minorctl/board/board.hpp"

#include "minorctl/board/semihosting.hpp"

namespace minorctl::board {

void write(const char* text) noexcept { semihosting::call(semihosting::kSysWrite0, text); }

void exit(ExitCode code) noexcept {
  // SYS_EXIT_EXTENDED takes {reason, status}; QEMU exits with `status` for ApplicationExit.
  const std::uint32_t block[2] = {semihosting::kAdpStoppedApplicationExit,
                                  static_cast<std::uint32_t>(code)};
  semihosting::call(semihosting::kSysExitExtended, block);
  // Only reached if the host ignored the extended call: plain SYS_EXIT, any failure becomes status 1.
  semihosting::call(semihosting::kSysExit,
                    reinterpret_cast<const void*>(code == ExitCode::kSuccess
                                                      ? semihosting::kAdpStoppedApplicationExit
                                                      : semihosting::kAdpStoppedInternalError));
  for (;;) asm volatile("wfi");
}

}  // namespace minorctl::board
