// Fault probe: an undefined instruction must end in the fault handler, which commands zero torque
// first and exits with ExitCode::kFault (3).
#include "minorctl/board/board.hpp"

int main() {
  minorctl::board::print("executing an undefined instruction\n");
  asm volatile("udf #0");
  minorctl::board::print("not reached: no fault\n");
  return 0;
}
