// Heap-guard probe: must NOT link (operator new). Built only by the target check that expects the failure.
#include "minorctl/board/board.hpp"

// The pointer escapes into a volatile: otherwise GCC elides the unused allocation and the probe
// proves nothing (it did, in the first version of this probe).
int* volatile g_sink = nullptr;

int main() {
  volatile unsigned n = 4;
  g_sink = new int[n];
  return 0;
}
