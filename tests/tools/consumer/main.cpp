// Another project's program on the headers alone (minorctl::core, no compiled library): the README's
// "Using the core" examples as they are written there (consumer_test.sh checks that each of their
// lines is here), then the paper's proposed law for a few steps through simulate().
#include "minorctl/minorctl.hpp"
#include "minorctl/models/panda.hpp"

namespace {

// The README's first example, its placeholders (measured_q, measured_dq, path, t) filled in.
int planar_example() {
  using namespace minorctl;
  // The README's lines as the README has them:
  // clang-format off
  auto sc = paper_scenario<double>();                       // Sec. 4: 3 rods, 1 m, 10 kg
  const auto path = sc.path();
  const double t = 0.0;
  const Vec<double, 3> measured_q = sc.q0_rad, measured_dq = sc.dq0_radps;
  AnyLaw<PlanarArm<3>> law(Method::kProposed, sc.arm, sc.law);
  StepInput<double, 3, 2> in;  StepOutput<double, 3> out;
  in.q_rad = measured_q;  in.dq_radps = measured_dq;  in.target = path.at(t);
  if (is_fault(law.step(in, out))) { /* out.torque_Nm is zero: stop */ }
  // clang-format on
  if (is_fault(out.status)) return 1;
  return out.torque_Nm.allFinite() ? 0 : 1;
}

// The README's spatial example: the law on the constexpr model (its step is the planar one's
// code on other types; compiling it here twice would cost this test a minute).
int panda_example() {
  using namespace minorctl;
  // clang-format off
  static constexpr auto panda = models::panda<6>();     // pose task, flange as the tool
  // clang-format on
  AnyLaw<SerialArm<7, 6>> law(Method::kProposed, panda, LawConfig<double, 7>{});
  return &law.model() == &panda ? 0 : 1;
}

}  // namespace

int main() {
  using namespace minorctl;
  if (planar_example() != 0 || panda_example() != 0) return 1;
  auto sc = paper_scenario<double>();
  int steps = 0;
  const StepStatus st = simulate(sc, Method::kProposed, [&](const auto&) { return ++steps < 10; });
  return (st == StepStatus::kOk && steps == 10) ? 0 : 1;
}
