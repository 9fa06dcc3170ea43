// Heap-guard probe: must NOT link (operator new). Built only by the target check that expects the failure.
#include "minorctl/board/board.hpp"

int main() {
  volatile int n = 4;
  int* p = new int[static_cast<unsigned>(n)];
  p[0] = 1;
  minorctl::board::print_line("p0", static_cast<std::int64_t>(p[0]));
  return 0;
}
