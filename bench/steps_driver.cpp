// minorctl-bench-steps <what> <scalar> <N> <iterations>
//
// Runs <iterations> control steps over the same 256 random states as minorctl-bench and prints a
// checksum. Meant for `valgrind --tool=callgrind` (tools/scripts/bench-instructions): the
// instructions of a run with <iterations> minus those of a run with 0, divided by <iterations>,
// are the instructions per step, start-up and state generation removed.
//   <what>    proposed | khatib | hollerbach-suh | rdc | plant (one RK4 sample) | peer-kdl (KDL peer, double 3)
//   <scalar>  double (N = 3..8) | float (N = 3)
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
double run_peer(long iterations) {
  KdlProposedPeer<3> peer(bench_arm<3, double>(), LawConfig<double, 3>{});
  const auto in = random_inputs<double, 3>();
  double sum = 0;
  for (long k = 0; k < iterations; ++k) sum += peer.step(in[static_cast<std::size_t>(k) & kStateMask])[0];
  return sum;
}
#endif

// The chains of bench/benchmarks.cmake: double for N = 3..8, float for the 3R arm.
bool run_chain(std::string_view what, std::string_view scalar, long n, long iterations, double& sum) {
  if (scalar == "float") return n == 3 && run_steps<float, 3>(what, iterations, sum);
  if (scalar != "double") return false;
  switch (n) {
    case 3: return run_steps<double, 3>(what, iterations, sum);
    case 4: return run_steps<double, 4>(what, iterations, sum);
    case 5: return run_steps<double, 5>(what, iterations, sum);
    case 6: return run_steps<double, 6>(what, iterations, sum);
    case 7: return run_steps<double, 7>(what, iterations, sum);
    case 8: return run_steps<double, 8>(what, iterations, sum);
    default: return false;
  }
}

int usage() {
  std::fputs(
      "usage: minorctl-bench-steps <proposed|khatib|hollerbach-suh|rdc|plant|peer-kdl> <double|float> <N 3..8> "
      "<iterations>\n",
      stderr);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) return usage();
  const std::string_view what = argv[1];
  const std::string_view scalar = argv[2];
  char* end = nullptr;
  const long n = std::strtol(argv[3], &end, 10);
  if (*end != '\0') return usage();
  const long iterations = std::strtol(argv[4], &end, 10);
  if (*end != '\0' || iterations < 0) return usage();
  double sum = 0;
  bool ok = false;
  if (what == "peer-kdl") {
#if MINORCTL_BENCH_HAVE_KDL
    ok = scalar == "double" && n == 3;
    if (ok) sum = run_peer(iterations);
#else
    std::fputs("minorctl-bench-steps: built without KDL\n", stderr);
    return 3;
#endif
  } else {
    ok = run_chain(what, scalar, n, iterations, sum);
  }
  if (!ok) return usage();
  std::printf("%s %.*s %ld x %ld: checksum %.17g\n", argv[1], static_cast<int>(scalar.size()), scalar.data(), n,
              iterations, sum);
  return 0;
}
