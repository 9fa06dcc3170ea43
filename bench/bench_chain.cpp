// The parts of a control step on their own, the four laws' whole steps and the RK4 plant step for
// one planar chain: compiled once per (scalar, N) with MINORCTL_BENCH_SCALAR and MINORCTL_BENCH_N
// (bench/benchmarks.cmake), so the instantiations build in parallel and in bounded memory. The
// parts come twice: as the one-shot queries of the arm (ForwardKinematics, Jacobian, ..., each
// filling a workspace of its own, as tools and tests call them) and on the Data path the laws take
// (Part/<part>/<scalar>/<N>, parts.hpp: one kinematics pass, then the rest from the workspace).
#include <utility>
#include <vector>

#include "minorctl/core/any_law.hpp"
#include "minorctl/core/experiment.hpp"
#include "minorctl/core/minors.hpp"
#include "minorctl/core/pseudoinverse.hpp"
#include "minorctl/core/rk4.hpp"
#include "registry.hpp"

#if !defined(MINORCTL_BENCH_SCALAR) || !defined(MINORCTL_BENCH_N)
#error "compile with -DMINORCTL_BENCH_SCALAR=<double|float> -DMINORCTL_BENCH_N=<3..8>"
#endif

namespace minorctl::bench {
namespace {

// Per-state quantities the parts downstream of the kinematics take as input.
template <typename Scalar, int N>
struct Precomputed {
  std::vector<Mat<Scalar, 2, N>> J;
  std::vector<Mat<Scalar, N, N>> mass;
  std::vector<Vec<Scalar, N>> gravity;
};

template <typename Scalar, int N>
Precomputed<Scalar, N> precompute(const PlanarArm<N, Scalar>& arm,
                                  const std::vector<StepInput<Scalar, N, 2>>& in) {
  Precomputed<Scalar, N> p;
  for (const auto& s : in) {
    p.J.push_back(arm.jacobian(s.q_rad));
    p.mass.push_back(arm.mass_matrix(s.q_rad));
    p.gravity.push_back(arm.gravity_torque(s.q_rad));
  }
  return p;
}

// Registers `head/<scalar>/<N>` running body(state, arm, inputs, precomputed).
template <typename Scalar, int N, typename Body>
void reg(const std::string& head, Body body) {
  benchmark::RegisterBenchmark(
      bench_name(head, scalar_name<Scalar>(), N).c_str(), [body](benchmark::State& st) {
        PlanarArm<N, Scalar> arm = bench_arm<N, Scalar>();
        benchmark::DoNotOptimize(arm);  // the link parameters are data, as in a law, not constants
        const auto in = random_inputs<Scalar, N>();
        const auto pre = precompute(arm, in);
        body(st, arm, in, pre);
      });
}

template <typename Scalar, int N>
void register_queries() {
  using Arm = PlanarArm<N, Scalar>;
  using In = std::vector<StepInput<Scalar, N, 2>>;
  using Pre = Precomputed<Scalar, N>;
  reg<Scalar, N>("ForwardKinematics",
                 [](benchmark::State& st, const Arm& arm, const In& in, const Pre&) {
                   cycle(st, [&](std::size_t i) {
                     benchmark::DoNotOptimize(arm.forward_kinematics(in[i].q_rad));
                   });
                 });
  reg<Scalar, N>("Jacobian", [](benchmark::State& st, const Arm& arm, const In& in, const Pre&) {
    cycle(st, [&](std::size_t i) { benchmark::DoNotOptimize(arm.jacobian(in[i].q_rad)); });
  });
  reg<Scalar, N>("JacobianPartials", [](benchmark::State& st, const Arm& arm, const In& in,
                                        const Pre&) {
    cycle(st, [&](std::size_t i) { benchmark::DoNotOptimize(arm.jacobian_partials(in[i].q_rad)); });
  });
  reg<Scalar, N>("JacobianDotQdot",
                 [](benchmark::State& st, const Arm& arm, const In& in, const Pre&) {
                   cycle(st, [&](std::size_t i) {
                     benchmark::DoNotOptimize(arm.jacobian_dot_qdot(in[i].q_rad, in[i].dq_radps));
                   });
                 });
  // Minors, H and grad H of the arm (Eq. (7)), J and dJ/dtheta computed outside the timed call.
  reg<Scalar, N>("MinorGradient",
                 [](benchmark::State& st, const Arm& arm, const In& in, const Pre& pre) {
                   std::vector<std::array<Mat<Scalar, 2, N>, static_cast<std::size_t>(N)>> dJ;
                   for (const auto& s : in) dJ.push_back(arm.jacobian_partials(s.q_rad));
                   const Scalar eps = LawConfig<Scalar, N>{}.minor_epsilon;
                   cycle(st, [&](std::size_t i) {
                     benchmark::DoNotOptimize(minor_measure_with_gradient(pre.J[i], dJ[i], eps));
                   });
                 });
  reg<Scalar, N>("Pseudoinverse", [](benchmark::State& st, const Arm&, const In&, const Pre& pre) {
    const DampingConfig<Scalar> damping{};
    cycle(st, [&](std::size_t i) { benchmark::DoNotOptimize(pseudo_inverse(pre.J[i], damping)); });
  });
  reg<Scalar, N>(
      "WeightedPseudoinverse", [](benchmark::State& st, const Arm&, const In&, const Pre& pre) {
        const DampingConfig<Scalar> damping{};
        cycle(st, [&](std::size_t i) {
          benchmark::DoNotOptimize(inertia_weighted_pseudo_inverse(pre.J[i], pre.mass[i], damping));
        });
      });
  reg<Scalar, N>("NullSpaceBasis", [](benchmark::State& st, const Arm&, const In&, const Pre& pre) {
    cycle(st, [&](std::size_t i) { benchmark::DoNotOptimize(null_space_basis(pre.J[i])); });
  });
  reg<Scalar, N>("MassMatrix", [](benchmark::State& st, const Arm& arm, const In& in, const Pre&) {
    cycle(st, [&](std::size_t i) { benchmark::DoNotOptimize(arm.mass_matrix(in[i].q_rad)); });
  });
  reg<Scalar, N>("BiasTorque", [](benchmark::State& st, const Arm& arm, const In& in, const Pre&) {
    cycle(st, [&](std::size_t i) {
      benchmark::DoNotOptimize(arm.bias_torque(in[i].q_rad, in[i].dq_radps));
    });
  });
  // Eq. (10) with a given servo acceleration: M(theta) ddtheta + N(theta, dtheta), dynamics included.
  reg<Scalar, N>("ComputedTorque", [](benchmark::State& st, const Arm& arm, const In& in,
                                      const Pre&) {
    cycle(st, [&](std::size_t i) {
      const Vec<Scalar, N> tau = arm.mass_matrix(in[i].q_rad) * in[(i + 1) & kStateMask].dq_radps +
                                 arm.bias_torque(in[i].q_rad, in[i].dq_radps);
      benchmark::DoNotOptimize(tau);
    });
  });
  // One 2 ms RK4 sample of the plant (four forward dynamics: CRBA, RNEA, LDLT) at the holding torque.
  reg<Scalar, N>("PlantStep",
                 [](benchmark::State& st, const Arm& arm, const In& in, const Pre& pre) {
                   const Scalar dt = LawConfig<Scalar, N>{}.period_s;
                   cycle(st, [&](std::size_t i) {
                     JointState<Arm> s;
                     s.q_rad = in[i].q_rad;
                     s.dq_radps = in[i].dq_radps;
                     benchmark::DoNotOptimize(rk4_step(arm, s, pre.gravity[i], dt));
                   });
                 });
}

template <typename Law, typename Scalar, int N>
void register_step(const char* law_name) {
  reg<Scalar, N>(std::string("Step/") + law_name,
                 [](benchmark::State& st, const PlanarArm<N, Scalar>& arm,
                    const std::vector<StepInput<Scalar, N, 2>>& in, const Precomputed<Scalar, N>&) {
                   Law law(arm, LawConfig<Scalar, N>{});
                   StepOutput<Scalar, N> out;
                   cycle(st, [&](std::size_t i) {
                     law.step(in[i], out);
                     benchmark::DoNotOptimize(out);
                   });
                 });
}

template <typename Scalar, int N>
void register_steps() {
  using Arm = PlanarArm<N, Scalar>;
  register_step<ProposedLaw<Arm>, Scalar, N>("proposed");
  register_step<KhatibLaw<Arm>, Scalar, N>("khatib");
  register_step<HollerbachSuhLaw<Arm>, Scalar, N>("hollerbach-suh");
  register_step<RdcLaw<Arm>, Scalar, N>("rdc");
}

// The inputs of the Data-path parts: one table per chain, alive for the whole run.
template <typename Scalar, int N>
const std::vector<StepInput<Scalar, N, 2>>& chain_inputs() {
  static const auto in = random_inputs<Scalar, N>();
  return in;
}

}  // namespace

template <typename Scalar, int N>
void register_chain() {
  register_queries<Scalar, N>();
  register_steps<Scalar, N>();
  register_parts<PlanarArm<N, Scalar>>(
      std::string(scalar_name<Scalar>()) + "/" + std::to_string(N),
      [] { return bench_arm<N, Scalar>(); },
      []() -> const auto& { return chain_inputs<Scalar, N>(); }, 1);
}

template void register_chain<MINORCTL_BENCH_SCALAR, MINORCTL_BENCH_N>();

}  // namespace minorctl::bench
