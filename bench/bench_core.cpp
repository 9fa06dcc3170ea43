// The registration of the per-chain benchmarks (bench_chain.cpp), the spatial arms'
// (bench_spatial.cpp) and the paper's whole experiment through minorctl::simulate (the
// faster-than-real-time figure).
#include <string>

#include "minorctl/core/experiment.hpp"
#include "registry.hpp"

namespace minorctl::bench {
namespace {

// The paper's whole experiment (Sec. 4: 3 s, 1501 samples of law step + RK4 plant step) through
// minorctl::simulate; the counter is simulated seconds per second of CPU time.
template <typename Scalar>
void register_simulate(Method method) {
  const std::string name =
      bench_name(std::string("Simulate/") + to_string(method), scalar_name<Scalar>(), 3);
  benchmark::RegisterBenchmark(name.c_str(), [method](benchmark::State& st) {
    const auto sc = paper_scenario<Scalar>();
    StepStatus worst_status = StepStatus::kOk;
    for (auto _ : st) {
      Scalar sum = 0;
      worst_status = worst(worst_status, simulate(sc, method, [&](const auto& s) {
                             sum += s.output.torque_Nm[0];
                             return true;
                           }));
      benchmark::DoNotOptimize(sum);
    }
    if (is_fault(worst_status)) st.SkipWithError("the experiment ended in a fault");
    const double simulated_s = static_cast<double>(sc.duration_s);
    st.counters["sim_s_per_s"] =
        benchmark::Counter(simulated_s, benchmark::Counter::kIsIterationInvariantRate);
    st.counters["samples"] = static_cast<double>(sc.sample_count());
  })->Unit(benchmark::kMillisecond);
}

}  // namespace

void register_core_benchmarks() {
  register_chain<double, 3>();
  register_chain<double, 4>();
  register_chain<double, 5>();
  register_chain<double, 6>();
  register_chain<double, 7>();
  register_chain<double, 8>();
  register_chain<float, 3>();
  register_spatial<double, PandaPose>();
  register_spatial<float, PandaPose>();
  register_spatial<double, Iiwa14Position>();
  for (Method m : kAllMethods) register_simulate<double>(m);
  for (Method m : kAllMethods) register_simulate<float>(m);
}

}  // namespace minorctl::bench
