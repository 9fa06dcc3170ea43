// The KDL peer (bench/kdl_peer.hpp), side by side with the core in the same run:
//   Peer/KDL/proposed/double/<arm>     the whole proposed step
//   Peer/KDL/<part>/double/<arm>       its parts: Jacobian, MassMatrix, BiasTorque, Pseudoinverse, MinorGradient
// for the 3R arm (<arm> = 3, the 256 random states of the core's Step/.../3), the Panda's pose task
// (panda) and the iiwa 14's position task (iiwa14-position), both over the 1501 closed-loop inputs
// their core steps see. Built only when orocos_kdl is found; without it nothing is registered and the
// run says so.
#include <cstdio>
#include <memory>
#include <string>

#include "registry.hpp"

#if MINORCTL_BENCH_HAVE_KDL
#include "kdl_peer.hpp"
#endif

namespace minorctl::bench {

#if MINORCTL_BENCH_HAVE_KDL

namespace {

bool report(const char* what, const char* context_key, const PeerCheck& c) {
  std::fprintf(stderr, "KDL peer check%s: %s\n", what, c.summary.c_str());
  benchmark::AddCustomContext(context_key, c.summary);
  return c.ok;
}

// Registers Peer/KDL/<part>/double/<tag> for a peer made by make_peer() over the inputs of states().
template <int N, int M, typename MakePeer, typename States>
void register_peer(const std::string& tag, MakePeer make_peer, States states) {
  using Peer = KdlProposedPeer<N, M>;
  using Inputs = std::vector<StepInput<double, N, M>>;
  auto reg = [&](const char* part, auto body) {
    benchmark::RegisterBenchmark((std::string("Peer/KDL/") + part + "/double/" + tag).c_str(),
                                 [make_peer, states, body](benchmark::State& st) {
                                   const std::unique_ptr<Peer> peer = make_peer();
                                   const Inputs& in = states();
                                   body(st, *peer, in);
                                 });
  };
  reg("proposed", [](benchmark::State& st, Peer& peer, const Inputs& in) {
    cycle_n(st, in.size(), [&](std::size_t i) { benchmark::DoNotOptimize(peer.step(in[i])); });
  });
  reg("Jacobian", [](benchmark::State& st, Peer& peer, const Inputs& in) {
    cycle_n(st, in.size(),
            [&](std::size_t i) { benchmark::DoNotOptimize(peer.jacobian(in[i].q_rad)); });
  });
  reg("MassMatrix", [](benchmark::State& st, Peer& peer, const Inputs& in) {
    cycle_n(st, in.size(),
            [&](std::size_t i) { benchmark::DoNotOptimize(peer.mass_matrix(in[i].q_rad)); });
  });
  reg("BiasTorque", [](benchmark::State& st, Peer& peer, const Inputs& in) {
    cycle_n(st, in.size(), [&](std::size_t i) {
      benchmark::DoNotOptimize(peer.bias_torque(in[i].q_rad, in[i].dq_radps));
    });
  });
  reg("Pseudoinverse", [](benchmark::State& st, Peer& peer, const Inputs& in) {
    std::vector<Eigen::MatrixXd> J;
    for (const auto& s : in) J.push_back(peer.jacobian(s.q_rad));
    cycle_n(st, J.size(),
            [&](std::size_t i) { benchmark::DoNotOptimize(Peer::pseudo_inverse(J[i])); });
  });
  reg("MinorGradient", [](benchmark::State& st, Peer& peer, const Inputs& in) {
    cycle_n(st, in.size(),
            [&](std::size_t i) { benchmark::DoNotOptimize(peer.minor_gradient(in[i].q_rad)); });
  });
}

template <typename ArmTag>
void register_spatial_peer() {
  using Peer = KdlProposedPeer<ArmTag::kJoints, ArmTag::kTaskDim>;
  register_peer<ArmTag::kJoints, ArmTag::kTaskDim>(
      ArmTag::kName,
      [] {
        const auto sc = ArmTag::template scenario<double>();
        return std::make_unique<Peer>(sc.arm, sc.law);
      },
      []() -> const auto& {
        static const auto in = closed_loop_inputs<ArmTag, double>();
        return in;
      });
}

}  // namespace

bool check_peer() {
  bool ok = report("", "kdl_peer_check", check_kdl_peer());
  ok = report(" (panda)", "kdl_peer_check_panda", check_kdl_serial_peer<PandaPose>()) && ok;
  ok = report(" (iiwa14-position)", "kdl_peer_check_iiwa14_position",
              check_kdl_serial_peer<Iiwa14Position>()) &&
       ok;
  return ok;
}

void register_peer_benchmarks() {
  register_peer<3, 2>(
      "3",
      [] {
        return std::make_unique<KdlProposedPeer<3, 2>>(bench_arm<3, double>(),
                                                       LawConfig<double, 3>{});
      },
      []() -> const auto& {
        static const auto in = random_inputs<double, 3>();
        return in;
      });
  register_spatial_peer<PandaPose>();
  register_spatial_peer<Iiwa14Position>();
}

#else  // no KDL: the peer is skipped, the rest of the suite runs

bool check_peer() {
  std::fprintf(stderr,
               "KDL peer skipped: orocos_kdl was not found when minorctl-bench was configured\n");
  benchmark::AddCustomContext("kdl_peer_check", "skipped (orocos_kdl not found)");
  return true;
}

void register_peer_benchmarks() {}

#endif

}  // namespace minorctl::bench
