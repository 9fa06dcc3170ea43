// Instruction-counting image of the Franka Emika Panda's pose task (tools/scripts/embedded-costs):
// models::panda_scenario<6>() (the paper's straight line carried over to 7 joints, orientation held),
// each law counted by stepcount.hpp from sample kFirst on (25), kSteps steps of firmware::panda::control_step,
// then the stack of each step measured by painting (a pass after the counted intervals).
#include <cstdint>

#include "minorctl/board/board.hpp"
#include "minorctl/core/limits/model_limits.hpp"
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
#ifndef MINORCTL_STEPCOUNT_LIMITED_FIRST
#define MINORCTL_STEPCOUNT_LIMITED_FIRST 120
#endif

extern "C" [[gnu::noinline]] void minorctl_mark() { asm volatile("" ::: "memory"); }

namespace {

using namespace minorctl;
namespace panda = firmware::panda;

constexpr int kSteps = MINORCTL_STEPCOUNT_STEPS;
constexpr int kFirst = MINORCTL_STEPCOUNT_FIRST;
constexpr int kLimitedFirst = MINORCTL_STEPCOUNT_LIMITED_FIRST;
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
  // The proposed law with the limit stage on the model's limits (issue 25): at kFirst no bound is
  // near (the stage only checks), and from sample kLimitedFirst on the speed limits bind (the
  // stage solves; sample 115 is the first active one of this scenario), and from the first sample
  // whose task it must scale.
  Scenario<panda::Arm> limited = sc;
  limited.law.limits = model_limits(sc.arm.chain, ModelLimitOptions<panda::Scalar>{});
  g_counter.count(limited, Method::kProposed, kFirst, true, "proposed+limits-inactive");
  g_counter.count(limited, Method::kProposed, kLimitedFirst, true, "proposed+limits-active");
  // The worst case: from the first step whose task the stage must scale (a bisection of solves).
  const int scaled = decltype(g_counter)::first_sample_with(limited, Method::kProposed,
                                                            LimitStatus::kTaskScaled, 1500);
  print_line("stepcount_scaled_first_sample", static_cast<std::int64_t>(scaled));
  if (scaled >= 0)
    g_counter.count(limited, Method::kProposed, scaled, true, "proposed+limits-scaled");
  board::print("STEPCOUNT DONE\n");
  return 0;
}
