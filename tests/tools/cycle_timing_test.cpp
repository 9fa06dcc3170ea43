// CycleStats (minorctl/tools/cycle_timing.hpp) in fixed memory against the direct computation: the
// periods kept in full, their jitter sorted, the nearest-rank quantile of tools/quantile.hpp. The
// histogram's percentiles are never below the exact ones and at most one bin width above; the mean,
// the maximum and the counts are exact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "minorctl/tools/cycle_timing.hpp"
#include "minorctl/tools/quantile.hpp"

namespace {

using minorctl::tools::CycleStats;

struct Direct {
  double mean_us, p50_us, p99_us, max_us;
};

Direct direct(const std::vector<std::int64_t>& starts, std::int64_t nominal_ns) {
  std::vector<double> jitter;
  double sum = 0;
  for (std::size_t i = 1; i < starts.size(); ++i) {
    const double p = static_cast<double>(starts[i] - starts[i - 1]);
    sum += p;
    jitter.push_back(std::abs(p - static_cast<double>(nominal_ns)) / 1e3);
  }
  std::sort(jitter.begin(), jitter.end());
  return {sum / static_cast<double>(jitter.size()) / 1e3,
          minorctl::tools::quantile_of_sorted(jitter, 0.5),
          minorctl::tools::quantile_of_sorted(jitter, 0.99), jitter.back()};
}

// The bin width at a jitter: 1 us below 10 ms, 100 us below 1 s.
double width_us(double jitter_us) { return jitter_us < 10'000 ? 1.0 : 100.0; }

void expect_matches(const std::vector<std::int64_t>& starts, std::int64_t nominal_ns) {
  CycleStats stats(nominal_ns);
  for (std::size_t i = 0; i < starts.size(); ++i) stats.record(starts[i], i % 10 != 3);
  const auto s = stats.summarize();
  const Direct d = direct(starts, nominal_ns);
  EXPECT_EQ(s.cycles, starts.size() - 1);
  EXPECT_EQ(s.deadline_misses, (starts.size() + 6) / 10);
  EXPECT_NEAR(s.mean_period_us, d.mean_us, 1e-9 * d.mean_us);
  EXPECT_DOUBLE_EQ(s.max_jitter_us, d.max_us);
  for (const auto& [got, want] :
       {std::pair{s.p50_jitter_us, d.p50_us}, std::pair{s.p99_jitter_us, d.p99_us}}) {
    EXPECT_GE(got, want);
    EXPECT_LE(got, want + width_us(want) + 1e-9) << "want " << want;
  }
}

TEST(CycleStats, MatchesTheSortedPeriodsOnARealTimeLikeRun) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> small(0.0, 30e3);  // 30 us of jitter
  std::vector<std::int64_t> starts;
  std::int64_t t = 1'000'000'000;
  const std::int64_t nominal = 2'000'000;
  for (int i = 0; i < 20'000; ++i) {
    starts.push_back(t);
    std::int64_t p = nominal + static_cast<std::int64_t>(small(rng));
    if (i % 997 == 0) p += 15'000'000;    // now and then a 15 ms hiccup (the coarse bins)
    if (i == 12'345) p += 2'000'000'000;  // one 2 s stall (the overflow bin)
    t += p;
  }
  expect_matches(starts, nominal);
}

TEST(CycleStats, MatchesWhenEveryCycleIsLate) {
  std::vector<std::int64_t> starts;
  std::int64_t t = 0;
  for (int i = 0; i < 3'000; ++i) {
    starts.push_back(t);
    t += 6'000'000 + (i % 7) * 1'000'000;  // 6-12 ms against 2 ms: all in the coarse range
  }
  expect_matches(starts, 2'000'000);
}

TEST(CycleStats, OneOrNoPeriodIsAnEmptySummary) {
  CycleStats stats(1'000'000);
  EXPECT_EQ(stats.summarize().cycles, 0u);
  stats.record(5, false);
  EXPECT_EQ(stats.summarize().cycles, 0u);
  EXPECT_EQ(stats.summarize().deadline_misses, 1u);
}

}  // namespace
