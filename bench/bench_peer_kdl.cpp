// The KDL peer (bench/kdl_peer.hpp), side by side with the core in the same run:
//   Peer/KDL/proposed/double/3         the whole proposed step
//   Peer/KDL/<part>/double/3           its parts: Jacobian, MassMatrix, BiasTorque, Pseudoinverse, MinorGradient
// Built only when orocos_kdl is found; without it nothing is registered and the run says so.
#include <cstdio>

#include "registry.hpp"

#if MINORCTL_BENCH_HAVE_KDL
#include "kdl_peer.hpp"
#endif

namespace minorctl::bench {

#if MINORCTL_BENCH_HAVE_KDL

bool check_peer() {
  const PeerCheck c = check_kdl_peer();
  std::fprintf(stderr, "KDL peer check: %s\n", c.summary.c_str());
  benchmark::AddCustomContext("kdl_peer_check", c.summary);
  return c.ok;
}

namespace {

using Inputs = std::vector<StepInput<double, 3, 2>>;

template <typename Body>
void reg_peer(const char* part, Body body) {
  benchmark::RegisterBenchmark((std::string("Peer/KDL/") + part + "/double/3").c_str(), [body](benchmark::State& st) {
    KdlProposedPeer<3> peer(bench_arm<3, double>(), LawConfig<double, 3>{});
    const Inputs in = random_inputs<double, 3>();
    body(st, peer, in);
  });
}

}  // namespace

void register_peer_benchmarks() {
  reg_peer("proposed", [](benchmark::State& st, KdlProposedPeer<3>& peer, const Inputs& in) {
    cycle(st, [&](std::size_t i) { benchmark::DoNotOptimize(peer.step(in[i])); });
  });
  reg_peer("Jacobian", [](benchmark::State& st, KdlProposedPeer<3>& peer, const Inputs& in) {
    cycle(st, [&](std::size_t i) { benchmark::DoNotOptimize(peer.jacobian(in[i].q_rad)); });
  });
  reg_peer("MassMatrix", [](benchmark::State& st, KdlProposedPeer<3>& peer, const Inputs& in) {
    cycle(st, [&](std::size_t i) { benchmark::DoNotOptimize(peer.mass_matrix(in[i].q_rad)); });
  });
  reg_peer("BiasTorque", [](benchmark::State& st, KdlProposedPeer<3>& peer, const Inputs& in) {
    cycle(st, [&](std::size_t i) { benchmark::DoNotOptimize(peer.bias_torque(in[i].q_rad, in[i].dq_radps)); });
  });
  reg_peer("Pseudoinverse", [](benchmark::State& st, KdlProposedPeer<3>& peer, const Inputs& in) {
    std::vector<Eigen::MatrixXd> J;
    for (const auto& s : in) J.push_back(peer.jacobian(s.q_rad));
    cycle(st, [&](std::size_t i) { benchmark::DoNotOptimize(KdlProposedPeer<3>::pseudo_inverse(J[i])); });
  });
  reg_peer("MinorGradient", [](benchmark::State& st, KdlProposedPeer<3>& peer, const Inputs& in) {
    cycle(st, [&](std::size_t i) { benchmark::DoNotOptimize(peer.minor_gradient(in[i].q_rad)); });
  });
}

#else  // no KDL: the peer is skipped, the rest of the suite runs

bool check_peer() {
  std::fprintf(stderr, "KDL peer skipped: orocos_kdl was not found when minorctl-bench was configured\n");
  benchmark::AddCustomContext("kdl_peer_check", "skipped (orocos_kdl not found)");
  return true;
}

void register_peer_benchmarks() {}

#endif

}  // namespace minorctl::bench
