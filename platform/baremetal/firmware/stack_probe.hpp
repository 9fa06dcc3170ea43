#pragma once
// Measuring the stack of one call: board::stack_repaint() before it, the stack pointer read right
// before the call, then stack_used_below(sp) after it (docs/embedded.md). Shared by the experiment
// image (closed_loop.hpp) and the Panda's instruction-counting image (stepcount.hpp).
#include <cstddef>
#include <cstdint>

#include "minorctl/board/board.hpp"

namespace minorctl::firmware {

// Stack used below `sp_before` since the last stack_repaint() (0 where the board does not paint).
inline std::uint32_t stack_used_below(std::uintptr_t sp_before) {
  const std::size_t peak = board::stack_peak_bytes();
  const std::uintptr_t above = board::stack_end() - sp_before;
  return board::stack_end() == 0 || peak < above ? 0u : static_cast<std::uint32_t>(peak - above);
}

inline std::uintptr_t current_sp() {
#if defined(__arm__)
  std::uintptr_t sp = 0;
  asm volatile("mov %0, sp" : "=r"(sp));
  return sp;
#else
  return 0;
#endif
}

}  // namespace minorctl::firmware
