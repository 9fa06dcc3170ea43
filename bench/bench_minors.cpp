// The minor measure alone for (N, M) pairs, N = 3..8, M = 1..N-1, on random M x N Jacobians and
// random partials (a planar arm has M = 2 only), so the cost of the C(N, M) minors is visible:
//   Minors/<scalar>/<N>/<M>     minor_measure_with_gradient: the C(N, M) minors, H (Eq. (7)), grad H
//   MinorsH/<scalar>/<N>/<M>    minors() and minor_measure(): the minors and H only
// Each reports the counter `minors` = C(N, M).
#include <utility>

#include "minorctl/core/minors.hpp"
#include "registry.hpp"

namespace minorctl::bench {
namespace {

template <typename Scalar, int N, int M>
void register_pair() {
  const std::string tail =
      std::string("/") + scalar_name<Scalar>() + "/" + std::to_string(N) + "/" + std::to_string(M);
  constexpr int kMinors = binomial(N, M);
  benchmark::RegisterBenchmark(("Minors" + tail).c_str(), [](benchmark::State& st) {
    const auto g = random_jacobians<Scalar, M, N>();
    const Scalar eps = Scalar(1e-6);
    cycle(st, [&](std::size_t i) {
      benchmark::DoNotOptimize(minor_measure_with_gradient(g[i].J, g[i].dJ, eps));
    });
    st.counters["minors"] = kMinors;
  });
  benchmark::RegisterBenchmark(("MinorsH" + tail).c_str(), [](benchmark::State& st) {
    const auto g = random_jacobians<Scalar, M, N>();
    cycle(st, [&](std::size_t i) {
      const Vec<Scalar, kMinors> d = minors(g[i].J);
      benchmark::DoNotOptimize(minor_measure<Scalar, kMinors>(d));
    });
    st.counters["minors"] = kMinors;
  });
}

template <int N, int... Ms>
void register_row(std::integer_sequence<int, Ms...>) {
  (register_pair<double, N, Ms + 1>(), ...);  // M = 1..N-1
}

template <int... Ns>
void register_all(std::integer_sequence<int, Ns...>) {
  (register_row<Ns>(std::make_integer_sequence<int, Ns - 1>{}), ...);
}

}  // namespace

void register_minor_benchmarks() {
  register_all(std::integer_sequence<int, 3, 4, 5, 6, 7, 8>{});
  register_pair<float, 3, 2>();
  register_pair<float, 7, 6>();
}

}  // namespace minorctl::bench
