// Instruction-counting image of the Franka Emika Panda's pose task (tools/scripts/embedded-costs):
// models::panda_scenario<6>() (the paper's straight line carried over to 7 joints, orientation held),
// each law counted by stepcount.hpp from sample kFirst on (25), kSteps steps of firmware::panda::control_step,
// then the stack of each step measured by painting (a pass after the counted intervals).
#include <cstdint>

#include "minorctl/board/board.hpp"
#include "minorctl/models/scenarios.hpp"
#include "panda_step.hpp"
#include "stepcount.hpp"

#ifndef MINORCTL_STEPCOUNT_STEPS
#define MINORCTL_STEPCOUNT_STEPS 10
#endif
// 50 ms into the 3 s line, accelerating, every law past its first step. Earlier than the 3R image's
// sample 100 only to keep the single-stepped warm-up short (a Panda sample with its RK4 is about 30
// times a 3R one); the counts do not depend on the window (docs/embedded.md).
#ifndef MINORCTL_STEPCOUNT_FIRST
#define MINORCTL_STEPCOUNT_FIRST 25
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
