#pragma once
// The benchmark families of minorctl-bench and the helpers their timed loops share.
//
// Names follow <part>/<law>/<scalar>/<N>; a part that does not depend on the law omits <law>
// (Jacobian/double/3), the generic minor measure adds M (Minors/double/7/6), and the peer puts
// its library in front (Peer/KDL/proposed/double/3). Filter with --benchmark_filter, e.g.
// '^Step/proposed/' or '/float/'.
#include <benchmark/benchmark.h>

#include <cstddef>
#include <string>

#include "fixtures.hpp"

namespace minorctl::bench {

void register_core_benchmarks();   // bench_core.cpp: every chain below, and the whole experiment
// bench_chain.cpp: the parts, the four steps and the plant step of one planar chain.
// Defined there and explicitly instantiated once per (Scalar, N) of bench/benchmarks.cmake.
template <typename Scalar, int N>
void register_chain();
void register_minor_benchmarks();  // bench_minors.cpp: the minor measure for (N, M)
void register_peer_benchmarks();   // bench_peer_kdl.cpp: the KDL peer (nothing without KDL)
// Runs the KDL peer check; false (and a message on stderr) if KDL and the core disagree.
bool check_peer();

inline std::string bench_name(const std::string& head, const char* scalar, int n) {
  return head + "/" + scalar + "/" + std::to_string(n);
}

// The timed loop: f(i) once per iteration with i cycling over the kStates inputs.
template <typename F>
void cycle(benchmark::State& st, F&& f) {
  std::size_t i = 0;
  for (auto _ : st) {
    f(i);
    i = (i + 1) & kStateMask;
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()));
}

}  // namespace minorctl::bench
