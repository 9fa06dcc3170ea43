// The four laws' whole steps, the parts of a step (parts.hpp) and the RK4 plant step for one spatial
// arm of fixtures.hpp (the Panda's pose task, the iiwa 14's position task), every loop over the 1501
// inputs of the arm's default scenario run in closed loop by the proposed law:
//   Step/<law>/<scalar>/<arm>        the law classes' step(), as in Step/<law>/<scalar>/<N>
//   Part/<part>/<scalar>/<arm>       one part of a step on the Data path
//   PlantStep/<scalar>/<arm>         one 2 ms rk4_step of the plant (4 x frames, CRBA, RNEA, LDLT)
// Compiled once per (scalar, arm) with MINORCTL_BENCH_SCALAR and MINORCTL_BENCH_ARM (benchmarks.cmake).
#include <memory>
#include <string>
#include <vector>

#include "minorctl/core/any_law.hpp"
#include "minorctl/core/rk4.hpp"
#include "registry.hpp"

#if !defined(MINORCTL_BENCH_SCALAR) || !defined(MINORCTL_BENCH_ARM)
#error \
    "compile with -DMINORCTL_BENCH_SCALAR=<double|float> -DMINORCTL_BENCH_ARM=<PandaPose|Iiwa14Position>"
#endif

namespace minorctl::bench {
namespace {

// The parts' workspaces start from every 19th sample: 79 of the 1501 (1501 = 19 x 79).
constexpr std::size_t kDataStride = 19;

template <typename ArmTag, typename Scalar>
const std::vector<SpatialInput<ArmTag, Scalar>>& spatial_inputs() {
  static const auto in = closed_loop_inputs<ArmTag, Scalar>();
  return in;
}

template <typename ArmTag, typename Scalar>
std::string tail() {
  return std::string(scalar_name<Scalar>()) + "/" + ArmTag::kName;
}

template <typename Law, typename ArmTag, typename Scalar>
void register_step(const char* law_name) {
  using Arm = SpatialArm<ArmTag, Scalar>;
  const std::string name = std::string("Step/") + law_name + "/" + tail<ArmTag, Scalar>();
  benchmark::RegisterBenchmark(name.c_str(), [](benchmark::State& st) {
    const auto sc = ArmTag::template scenario<Scalar>();
    const auto arm = std::make_unique<Arm>(sc.arm);  // the law keeps a reference to it
    benchmark::DoNotOptimize(*arm);
    const auto& in = spatial_inputs<ArmTag, Scalar>();
    Law law(*arm, sc.law);
    StepOutput<Scalar, Arm::kJoints> out;
    StepStatus worst_status = StepStatus::kOk;
    cycle_n(st, in.size(), [&](std::size_t i) {
      worst_status = worst(worst_status, law.step(in[i], out));
      benchmark::DoNotOptimize(out);
    });
    st.counters["samples"] = static_cast<double>(in.size());
    if (is_fault(worst_status)) st.SkipWithError("a step ended in a fault");
  });
}

template <typename ArmTag, typename Scalar>
void register_plant_step() {
  using Arm = SpatialArm<ArmTag, Scalar>;
  const std::string name = "PlantStep/" + tail<ArmTag, Scalar>();
  benchmark::RegisterBenchmark(name.c_str(), [](benchmark::State& st) {
    const auto sc = ArmTag::template scenario<Scalar>();
    const auto arm = std::make_unique<Arm>(sc.arm);
    benchmark::DoNotOptimize(*arm);
    const auto& in = spatial_inputs<ArmTag, Scalar>();
    std::vector<typename Arm::JointVector> tau;
    for (const auto& s : in) tau.push_back(arm->gravity_torque(s.q_rad));
    typename Arm::Data data;
    const Scalar dt = sc.law.period_s;
    cycle_n(st, in.size(), [&](std::size_t i) {
      JointState<Arm> s;
      s.q_rad = in[i].q_rad;
      s.dq_radps = in[i].dq_radps;
      benchmark::DoNotOptimize(rk4_step(*arm, data, s, tau[i], dt));
    });
  });
}

}  // namespace

template <typename Scalar, typename ArmTag>
void register_spatial() {
  using Arm = SpatialArm<ArmTag, Scalar>;
  register_step<ProposedLaw<Arm>, ArmTag, Scalar>("proposed");
  register_step<KhatibLaw<Arm>, ArmTag, Scalar>("khatib");
  register_step<HollerbachSuhLaw<Arm>, ArmTag, Scalar>("hollerbach-suh");
  register_step<RdcLaw<Arm>, ArmTag, Scalar>("rdc");
  register_parts<Arm>(
      tail<ArmTag, Scalar>(), [] { return ArmTag::template scenario<Scalar>().arm; },
      []() -> const auto& { return spatial_inputs<ArmTag, Scalar>(); }, kDataStride);
  register_plant_step<ArmTag, Scalar>();
}

template void register_spatial<MINORCTL_BENCH_SCALAR, MINORCTL_BENCH_ARM>();

}  // namespace minorctl::bench
