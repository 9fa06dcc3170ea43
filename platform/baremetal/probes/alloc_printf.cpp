// Heap-guard probe: must NOT link. newlib's printf allocates its stream buffers (_malloc_r): the trap
// that makes "just use printf" a heap dependency.
#include <cstdio>

int main() {
  std::printf("%d\n", 42);
  return 0;
}
