// Instruction-counting image of the 3R arm (tools/scripts/embedded-costs): the paper's scenario, each
// law counted by stepcount.hpp from sample kFirst on, kSteps steps (the step is firmware::control_step,
// the one function the experiment image calls). The image prints the order of the laws and the counts
// the script expects.
#include <cstdint>

#include "control_step.hpp"
#include "minorctl/board/board.hpp"
#include "minorctl/core/experiment.hpp"
#include "stepcount.hpp"

#ifndef MINORCTL_STEPCOUNT_STEPS
#define MINORCTL_STEPCOUNT_STEPS 10
#endif
#ifndef MINORCTL_STEPCOUNT_FIRST
#define MINORCTL_STEPCOUNT_FIRST 100  // mid-acceleration: every law is past its first step
#endif

extern "C" [[gnu::noinline]] void minorctl_mark() { asm volatile("" ::: "memory"); }

namespace {

using namespace minorctl;

constexpr int kSteps = MINORCTL_STEPCOUNT_STEPS;
constexpr int kFirst = MINORCTL_STEPCOUNT_FIRST;
static_assert(kFirst >= 1, "count after the first step");

firmware::StepCounter<firmware::Arm, kSteps> g_counter(firmware::control_step, firmware::null_step);

}  // namespace

int main() {
  using board::print_line;
  const PlanarScenario<firmware::Scalar, firmware::kJoints> sc =
      paper_scenario<firmware::Scalar>(firmware::Scalar(9.81));
  board::print("stepcount_arm = 3r\n");
  print_line("stepcount_steps", static_cast<std::int64_t>(kSteps));
  print_line("stepcount_first_sample", static_cast<std::int64_t>(kFirst));
  for (Method m : kAllMethods) g_counter.count(sc, m, kFirst, false);
  board::print("STEPCOUNT DONE\n");
  return 0;
}
