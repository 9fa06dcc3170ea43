// Instruction-counting image of the Franka Emika Panda's pose task (tools/scripts/embedded-costs):
// models::panda_scenario<6>() (the paper's straight line carried over to 7 joints, orientation held),
// each law counted by stepcount.hpp from sample kFirst on, kSteps steps of firmware::panda::control_step,
// then the stack of each step measured by painting (a pass after the counted intervals).
#include <cstdint>

#include "minorctl/board/board.hpp"
#include "minorctl/models/scenarios.hpp"
#include "panda_step.hpp"
#include "stepcount.hpp"

#ifndef MINORCTL_STEPCOUNT_STEPS
#define MINORCTL_STEPCOUNT_STEPS 10
#endif
#ifndef MINORCTL_STEPCOUNT_FIRST
#define MINORCTL_STEPCOUNT_FIRST 100  // 0.2 s into the 3 s line, mid-acceleration, as for the 3R arm
#endif

extern "C" [[gnu::noinline]] void minorctl_mark() { asm volatile("" ::: "memory"); }

namespace {

using namespace minorctl;
namespace panda = firmware::panda;

constexpr int kSteps = MINORCTL_STEPCOUNT_STEPS;
constexpr int kFirst = MINORCTL_STEPCOUNT_FIRST;
static_assert(kFirst >= 1, "count after the first step");

firmware::StepCounter<panda::Arm, kSteps> g_counter(panda::control_step, panda::null_step);

}  // namespace

int main() {
  using board::print_line;
  const Scenario<panda::Arm> sc = models::panda_scenario<panda::kTaskDim, panda::Scalar>();
  board::print("stepcount_arm = panda\n");
  print_line("stepcount_steps", static_cast<std::int64_t>(kSteps));
  print_line("stepcount_first_sample", static_cast<std::int64_t>(kFirst));
  for (Method m : kAllMethods) g_counter.count(sc, m, kFirst, true);
  board::print("STEPCOUNT DONE\n");
  return 0;
}
