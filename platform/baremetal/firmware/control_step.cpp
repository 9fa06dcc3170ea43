// The control step (see control_step.hpp). platform/baremetal/firmware.cmake compiles this file with
// -fstack-usage and -fcallgraph-info=su, the inputs of the static stack figure of docs/embedded.md.
#include "control_step.hpp"

namespace minorctl::firmware {

StepStatus control_step(Law& law, const StepIn& in, StepOut& out) { return law.step(in, out); }

StepStatus null_step(Law& law, const StepIn& in, StepOut& out) {
  asm volatile(""
               :
               : "r"(&law), "r"(&in), "r"(&out)
               : "memory");  // keeps the call and its arguments
  return StepStatus::kOk;
}

}  // namespace minorctl::firmware
