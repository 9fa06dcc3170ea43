// Runs the paper's proposed law for a few steps through the installed or embedded headers.
#include "minorctl/minorctl.hpp"

int main() {
  using namespace minorctl;
  auto sc = paper_scenario<double>();
  int steps = 0;
  const StepStatus st = simulate(sc, Method::kProposed, [&](const auto&) { return ++steps < 10; });
  return (st == StepStatus::kOk && steps == 10) ? 0 : 1;
}
