// SplitMix64 (minorctl/core/splitmix64.hpp) against the reference implementation's first outputs
// for seed 1234567 (splitmix64.c of Vigna's xoshiro site, as quoted with it), and its uniform draws.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "minorctl/core/splitmix64.hpp"

namespace {

TEST(SplitMix64, MatchesTheReferenceStream) {
  minorctl::SplitMix64 r(1234567);
  EXPECT_EQ(r.next(), 6457827717110365317ull);
  EXPECT_EQ(r.next(), 3203168211198807973ull);
  EXPECT_EQ(r.next(), 9817491932198370423ull);
  EXPECT_EQ(r.next(), 4593380528125082431ull);
  EXPECT_EQ(r.next(), 16408922859458223821ull);
}

TEST(SplitMix64, UniformDrawsStayInTheirRangeAndFillIt) {
  minorctl::SplitMix64 r(1);
  double lo = 1, hi = 0, sum = 0;
  int counts[5] = {};
  constexpr int kDraws = 100'000;
  for (int i = 0; i < kDraws; ++i) {
    const double u = r.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
    const std::uint32_t k = r.below(5);
    ASSERT_LT(k, 5u);
    ++counts[k];
  }
  EXPECT_LT(lo, 1e-3);
  EXPECT_GT(hi, 1 - 1e-3);
  EXPECT_NEAR(sum / kDraws, 0.5, 5 * 0.2887 / std::sqrt(double{kDraws}));
  for (int c : counts) EXPECT_NEAR(c, kDraws / 5, 5 * std::sqrt(kDraws * 0.2 * 0.8));
}

}  // namespace
