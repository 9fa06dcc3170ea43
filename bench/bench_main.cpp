// minorctl-bench: the Google Benchmark suite of issue 6. Checks the KDL peer against the core
// before anything is timed and refuses to run if they disagree.
#include <benchmark/benchmark.h>

#include <cstdio>

#include "registry.hpp"

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  if (!minorctl::bench::check_peer()) return 2;
#if defined(__VERSION__)
  benchmark::AddCustomContext("compiler", __VERSION__);
#endif
#if defined(__AVX__)
  benchmark::AddCustomContext("isa", "AVX enabled (-march)");
#elif defined(__SSE2__)
  benchmark::AddCustomContext("isa", "x86-64 baseline (SSE2), no -march");
#endif
#if defined(EIGEN_DONT_VECTORIZE)
  benchmark::AddCustomContext("eigen", "not vectorised");
#endif
  minorctl::bench::register_core_benchmarks();
  minorctl::bench::register_minor_benchmarks();
  minorctl::bench::register_peer_benchmarks();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
