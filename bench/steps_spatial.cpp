// The workloads of minorctl-bench-steps for one spatial arm (fixtures.hpp): compiled once per
// (scalar, arm) with MINORCTL_BENCH_SCALAR and MINORCTL_BENCH_ARM (bench/benchmarks.cmake). Every
// loop runs over the 1501 inputs of the arm's default scenario in closed loop, as minorctl-bench does.
#include <string_view>
#include <vector>

#include "fixtures.hpp"
#include "minorctl/core/rk4.hpp"
#include "steps_driver.hpp"
#include "steps_parts.hpp"

#if !defined(MINORCTL_BENCH_SCALAR) || !defined(MINORCTL_BENCH_ARM)
#error \
    "compile with -DMINORCTL_BENCH_SCALAR=<double|float> -DMINORCTL_BENCH_ARM=<PandaPose|Iiwa14Position>"
#endif

namespace minorctl::bench {
namespace {

constexpr std::size_t kDataStride = 19;  // as bench_spatial.cpp: 79 of the 1501 samples

template <typename Law, typename ArmTag, typename Scalar>
double run_law(long iterations) {
  const auto sc = ArmTag::template scenario<Scalar>();
  const auto in = closed_loop_inputs<ArmTag, Scalar>();
  Law law(sc.arm, sc.law);
  StepOutput<Scalar, ArmTag::kJoints> out;
  double sum = 0;
  std::size_t i = 0;
  for (long k = 0; k < iterations; ++k) {
    law.step(in[i], out);
    sum += static_cast<double>(out.torque_Nm[0]);
    if (++i == in.size()) i = 0;
  }
  return sum;
}

template <typename ArmTag, typename Scalar>
double run_plant(long iterations) {
  using Arm = SpatialArm<ArmTag, Scalar>;
  const auto sc = ArmTag::template scenario<Scalar>();
  const auto in = closed_loop_inputs<ArmTag, Scalar>();
  std::vector<typename Arm::JointVector> tau;
  for (const auto& s : in) tau.push_back(sc.arm.gravity_torque(s.q_rad));
  typename Arm::Data data;
  double sum = 0;
  std::size_t i = 0;
  for (long k = 0; k < iterations; ++k) {
    JointState<Arm> s;
    s.q_rad = in[i].q_rad;
    s.dq_radps = in[i].dq_radps;
    sum += static_cast<double>(rk4_step(sc.arm, data, s, tau[i], sc.law.period_s).q_rad[0]);
    if (++i == in.size()) i = 0;
  }
  return sum;
}

}  // namespace

template <typename Scalar, typename ArmTag>
bool run_spatial_steps(std::string_view what, long iterations, double& sum) {
  using Arm = SpatialArm<ArmTag, Scalar>;
  if (what == "proposed") {
    sum = run_law<ProposedLaw<Arm>, ArmTag, Scalar>(iterations);
  } else if (what == "khatib") {
    sum = run_law<KhatibLaw<Arm>, ArmTag, Scalar>(iterations);
  } else if (what == "hollerbach-suh") {
    sum = run_law<HollerbachSuhLaw<Arm>, ArmTag, Scalar>(iterations);
  } else if (what == "rdc") {
    sum = run_law<RdcLaw<Arm>, ArmTag, Scalar>(iterations);
  } else if (what == "plant") {
    sum = run_plant<ArmTag, Scalar>(iterations);
  } else {
    const auto sc = ArmTag::template scenario<Scalar>();
    return run_part(sc.arm, closed_loop_inputs<ArmTag, Scalar>(), kDataStride, what, iterations,
                    sum);
  }
  return true;
}

template bool run_spatial_steps<MINORCTL_BENCH_SCALAR, MINORCTL_BENCH_ARM>(std::string_view, long,
                                                                           double&);

}  // namespace minorctl::bench
