// minorctl-bench-steps <what> <scalar> <arm> <iterations>
//
// Runs <iterations> control steps over the same inputs as minorctl-bench and prints a checksum.
// Meant for `valgrind --tool=callgrind` (tools/scripts/bench-instructions): the instructions of a
// run with <iterations> minus those of a run with 0, divided by <iterations>, are the instructions
// per step, start-up and input generation removed.
//   <what>    proposed | khatib | hollerbach-suh | rdc | plant (one RK4 sample) |
//             part:<Frames|Kinematics|Partials|MinorGradient|Pseudoinverse|Dynamics|RNEA> (parts.hpp) |
//             peer-kdl (the KDL peer's proposed step, double)
//   <scalar>  double | float (N = 3 and panda only)
//   <arm>     3..8 (planar chains, the 256 random states) | panda | iiwa14-position (the 1501
//             closed-loop inputs of the arm's default scenario)
// Four positional arguments: parsed by hand to keep the driver's start-up (the baseline) small.
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "fixtures.hpp"
#include "steps_driver.hpp"

#if MINORCTL_BENCH_HAVE_KDL
#include "kdl_peer.hpp"
#endif

namespace {

using namespace minorctl;
using namespace minorctl::bench;

#if MINORCTL_BENCH_HAVE_KDL
template <int N, int M, typename Inputs>
double run_peer(KdlProposedPeer<N, M>& peer, const Inputs& in, long iterations) {
  double sum = 0;
  std::size_t i = 0;
  for (long k = 0; k < iterations; ++k) {
    sum += peer.step(in[i])[0];
    if (++i == in.size()) i = 0;
  }
  return sum;
}

template <typename ArmTag>
double run_spatial_peer(long iterations) {
  const auto sc = ArmTag::template scenario<double>();
  KdlProposedPeer<ArmTag::kJoints, ArmTag::kTaskDim> peer(sc.arm, sc.law);
  return run_peer(peer, closed_loop_inputs<ArmTag, double>(), iterations);
}

bool run_peer_of(std::string_view scalar, std::string_view arm, long iterations, double& sum) {
  if (scalar != "double") return false;
  if (arm == "3") {
    KdlProposedPeer<3, 2> peer(bench_arm<3, double>(), LawConfig<double, 3>{});
    sum = run_peer(peer, random_inputs<double, 3>(), iterations);
  } else if (arm == PandaPose::kName) {
    sum = run_spatial_peer<PandaPose>(iterations);
  } else if (arm == Iiwa14Position::kName) {
    sum = run_spatial_peer<Iiwa14Position>(iterations);
  } else {
    return false;
  }
  return true;
}
#endif

// The arms of bench/benchmarks.cmake: double for N = 3..8 and the spatial arms, float for the 3R
// arm and the Panda.
bool run_arm(std::string_view what, std::string_view scalar, std::string_view arm, long iterations,
             double& sum) {
  if (scalar == "float") {
    if (arm == "3") return run_steps<float, 3>(what, iterations, sum);
    if (arm == PandaPose::kName) return run_spatial_steps<float, PandaPose>(what, iterations, sum);
    return false;
  }
  if (scalar != "double") return false;
  if (arm == PandaPose::kName) return run_spatial_steps<double, PandaPose>(what, iterations, sum);
  if (arm == Iiwa14Position::kName)
    return run_spatial_steps<double, Iiwa14Position>(what, iterations, sum);
  if (arm.size() != 1) return false;
  switch (arm[0]) {
    case '3': return run_steps<double, 3>(what, iterations, sum);
    case '4': return run_steps<double, 4>(what, iterations, sum);
    case '5': return run_steps<double, 5>(what, iterations, sum);
    case '6': return run_steps<double, 6>(what, iterations, sum);
    case '7': return run_steps<double, 7>(what, iterations, sum);
    case '8': return run_steps<double, 8>(what, iterations, sum);
    default: return false;
  }
}

int usage() {
  std::fputs(
      "usage: minorctl-bench-steps <proposed|khatib|hollerbach-suh|rdc|plant|part:<Part>|peer-kdl> "
      "<double|float> "
      "<3..8|panda|iiwa14-position> <iterations>\n",
      stderr);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) return usage();
  const std::string_view what = argv[1];
  const std::string_view scalar = argv[2];
  const std::string_view arm = argv[3];
  char* end = nullptr;
  const long iterations = std::strtol(argv[4], &end, 10);
  if (*end != '\0' || iterations < 0) return usage();
  double sum = 0;
  bool ok = false;
  if (what == "peer-kdl") {
#if MINORCTL_BENCH_HAVE_KDL
    ok = run_peer_of(scalar, arm, iterations, sum);
#else
    std::fputs("minorctl-bench-steps: built without KDL\n", stderr);
    return 3;
#endif
  } else {
    ok = run_arm(what, scalar, arm, iterations, sum);
  }
  if (!ok) return usage();
  std::printf("%s %s %s x %ld: checksum %.17g\n", argv[1], argv[2], argv[3], iterations, sum);
  return 0;
}
