// Heap-guard probe: must NOT link (malloc). Built only by the target check that expects the failure.
#include <cstdlib>

#include "minorctl/board/board.hpp"

int main() {
  volatile std::size_t n = 16;
  void* p = std::malloc(n);
  minorctl::board::print_line("p", static_cast<std::int64_t>(reinterpret_cast<std::uintptr_t>(p)));
  return 0;
}
