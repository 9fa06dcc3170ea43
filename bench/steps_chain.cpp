// The workloads of minorctl-bench-steps for one planar chain: compiled once per (scalar, N) with
// MINORCTL_BENCH_SCALAR and MINORCTL_BENCH_N (bench/benchmarks.cmake).
#include <string_view>
#include <vector>

#include "fixtures.hpp"
#include "minorctl/core/rk4.hpp"
#include "steps_driver.hpp"
#include "steps_parts.hpp"

#if !defined(MINORCTL_BENCH_SCALAR) || !defined(MINORCTL_BENCH_N)
#error "compile with -DMINORCTL_BENCH_SCALAR=<double|float> -DMINORCTL_BENCH_N=<3..8>"
#endif

namespace minorctl::bench {
namespace {

template <typename Law, typename Scalar, int N>
double run_law(long iterations) {
  const auto arm = bench_arm<N, Scalar>();
  const auto in = random_inputs<Scalar, N>();
  Law law(arm, LawConfig<Scalar, N>{});
  StepOutput<Scalar, N> out;
  double sum = 0;
  for (long k = 0; k < iterations; ++k) {
    law.step(in[static_cast<std::size_t>(k) & kStateMask], out);
    sum += static_cast<double>(out.torque_Nm[0]);
  }
  return sum;
}

template <typename Scalar, int N>
double run_plant(long iterations) {
  using Arm = PlanarArm<N, Scalar>;
  const Arm arm = bench_arm<N, Scalar>();
  const auto in = random_inputs<Scalar, N>();
  std::vector<Vec<Scalar, N>> tau;
  for (const auto& s : in) tau.push_back(arm.gravity_torque(s.q_rad));
  const Scalar dt = LawConfig<Scalar, N>{}.period_s;
  double sum = 0;
  for (long k = 0; k < iterations; ++k) {
    const std::size_t i = static_cast<std::size_t>(k) & kStateMask;
    JointState<Arm> s;
    s.q_rad = in[i].q_rad;
    s.dq_radps = in[i].dq_radps;
    sum += static_cast<double>(rk4_step(arm, s, tau[i], dt).q_rad[0]);
  }
  return sum;
}

}  // namespace

template <typename Scalar, int N>
bool run_steps(std::string_view what, long iterations, double& sum) {
  using Arm = PlanarArm<N, Scalar>;
  if (what == "proposed") {
    sum = run_law<ProposedLaw<Arm>, Scalar, N>(iterations);
  } else if (what == "khatib") {
    sum = run_law<KhatibLaw<Arm>, Scalar, N>(iterations);
  } else if (what == "hollerbach-suh") {
    sum = run_law<HollerbachSuhLaw<Arm>, Scalar, N>(iterations);
  } else if (what == "rdc") {
    sum = run_law<RdcLaw<Arm>, Scalar, N>(iterations);
  } else if (what == "plant") {
    sum = run_plant<Scalar, N>(iterations);
  } else {
    const Arm arm = bench_arm<N, Scalar>();
    return run_part(arm, random_inputs<Scalar, N>(), 1, what, iterations, sum);
  }
  return true;
}

template bool run_steps<MINORCTL_BENCH_SCALAR, MINORCTL_BENCH_N>(std::string_view, long, double&);

}  // namespace minorctl::bench
