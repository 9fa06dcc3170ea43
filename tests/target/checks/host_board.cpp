// The board API on the build host, for reference builds of the firmware images: the same main()
// compiled natively prints the same "name = value" lines, so target and host results can be compared.
#include <cstdio>
#include <cstdlib>

#include "minorctl/board/board.hpp"

namespace minorctl::board {

void write(const char* text) noexcept { std::fputs(text, stdout); }
void exit(ExitCode code) noexcept {
  std::fflush(stdout);
  std::_Exit(static_cast<int>(code));
}
void command_zero_torque() noexcept { write("zero torque commanded\n"); }
std::uint32_t zero_torque_count() noexcept { return 0; }
// No painted stack on the host: the reference prints 0, and the comparison ignores stack lines.
std::uintptr_t stack_start() noexcept { return 0; }
std::uintptr_t stack_end() noexcept { return 0; }
std::size_t stack_peak_bytes() noexcept { return 0; }
void stack_repaint(std::size_t) noexcept {}

}  // namespace minorctl::board
