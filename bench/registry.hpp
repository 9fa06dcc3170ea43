#pragma once
// The benchmark families of minorctl-bench and the helpers their timed loops share.
//
// Names follow <part>/<law>/<scalar>/<N>; a part that does not depend on the law omits <law>
// (Jacobian/double/3), the generic minor measure adds M (Minors/double/7/6), and the peer puts
// its library in front (Peer/KDL/proposed/double/3). A spatial arm's name takes the place of N
// (Step/proposed/double/panda), and the parts of a step on the Data path are Part/<part>/...
// (parts.hpp). Filter with --benchmark_filter, e.g. '^Step/proposed/' or '/float/' or '/panda$'.
#include <benchmark/benchmark.h>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "fixtures.hpp"
#include "parts.hpp"

namespace minorctl::bench {

void register_core_benchmarks();  // bench_core.cpp: every chain below, and the whole experiment
// bench_chain.cpp: the parts, the four steps and the plant step of one planar chain.
// Defined there and explicitly instantiated once per (Scalar, N) of bench/benchmarks.cmake.
template <typename Scalar, int N>
void register_chain();
// bench_spatial.cpp: the four steps, the parts and the plant step of a spatial arm (fixtures.hpp's
// PandaPose, Iiwa14Position), instantiated once per (Scalar, arm) of bench/benchmarks.cmake.
template <typename Scalar, typename ArmTag>
void register_spatial();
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

// The same over n inputs in order, i = 0, 1, ..., n - 1, 0, ...
template <typename F>
void cycle_n(benchmark::State& st, std::size_t n, F&& f) {
  std::size_t i = 0;
  for (auto _ : st) {
    f(i);
    if (++i == n) i = 0;
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()));
}

// Registers Part/<part>/<scalar>/<tag> for every part of parts.hpp: make_arm() builds the model
// (inside the benchmark, so that its parameters are data), states() returns the inputs (a reference
// that outlives the run), stride picks the states whose workspaces the later parts start from.
template <typename Arm, typename MakeArm, typename States>
void register_parts(const std::string& scalar_and_tag, MakeArm make_arm, States states,
                    std::size_t stride) {
  for (Part p : kAllParts) {
    const std::string name = std::string("Part/") + part_name(p) + "/" + scalar_and_tag;
    benchmark::RegisterBenchmark(name.c_str(), [p, make_arm, states, stride](benchmark::State& st) {
      const auto arm = std::make_unique<Arm>(make_arm());
      benchmark::DoNotOptimize(*arm);
      PartRunner<Arm> runner(*arm, states(), stride);
      cycle_n(st, runner.count(p), [&](std::size_t i) { runner.run(p, i); });
    });
  }
}

}  // namespace minorctl::bench
