// The impairment stage (minorctl/can/impairment.hpp): each kind happens at its rate (within a
// binomial bound over 10^5 frames), does what it says to the frame stream, and a seed gives the
// same stream again; bad configurations are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "minorctl/can/impairment.hpp"

namespace {

using namespace minorctl;
using can::Frame;
using can::Impaired;
using can::Impairment;
using can::ImpairmentConfig;

Frame numbered(std::uint32_t k) {
  Frame f;
  f.id = 0x180 + (k % 3);
  f.dlc = 4;
  for (int b = 0; b < 4; ++b)
    f.data[static_cast<std::size_t>(b)] = static_cast<std::uint8_t>(k >> (8 * b));
  return f;
}
std::uint32_t number_of(const Frame& f) {
  std::uint32_t k = 0;
  for (int b = 0; b < 4; ++b) k |= std::uint32_t{f.data[static_cast<std::size_t>(b)]} << (8 * b);
  return k;
}

TEST(Impairment, NoImpairmentForwardsEveryFrameAtOnceInOrder) {
  Impairment<> imp;
  std::vector<Frame> out;
  for (std::uint32_t k = 0; k < 1000; ++k) {
    EXPECT_EQ(imp.on_frame(numbered(k), [&](const Frame& f) { out.push_back(f); }),
              Impaired::kPassed);
    ASSERT_EQ(out.size(), k + 1);
    EXPECT_EQ(out.back(), numbered(k));
  }
  EXPECT_EQ(imp.counts().passed, 1000u);
}

// Each kind alone at 10 %: its count is within 5 standard deviations of 10^4 in 10^5 frames, and
// the stream out is what that kind makes of the stream in.
TEST(Impairment, EachKindHappensAtItsRateAndDoesWhatItSays) {
  constexpr std::uint32_t kFrames = 100'000;
  const double p = 0.1;
  const double sigma = std::sqrt(kFrames * p * (1 - p));
  for (int kind = 0; kind < 5; ++kind) {
    ImpairmentConfig c;
    c.seed = 7 + static_cast<std::uint64_t>(kind);
    double* rate[] = {&c.drop, &c.duplicate, &c.reorder, &c.corrupt, &c.delay};
    *rate[kind] = p;
    c.delay_cycles = 2;
    Impairment<256> imp(c);
    std::vector<std::pair<Frame, std::uint64_t>> out;  // with the tick it left at
    std::uint64_t tick = 0;
    std::uint64_t hits = 0;
    for (std::uint32_t k = 0; k < kFrames; ++k) {
      if (k % 4 == 0) {  // four frames per cycle
        imp.tick([&](const Frame& f) { out.emplace_back(f, tick + 1); });
        ++tick;
      }
      if (imp.on_frame(numbered(k), [&](const Frame& f) { out.emplace_back(f, tick); }) !=
          Impaired::kPassed)
        ++hits;
    }
    SCOPED_TRACE(kind);
    EXPECT_NEAR(static_cast<double>(hits), kFrames * p, 5 * sigma);
    const auto& n = imp.counts();
    EXPECT_EQ(n.frames, kFrames);
    EXPECT_EQ(n.passed + n.dropped + n.duplicated + n.reordered + n.corrupted + n.delayed, kFrames);
    if (kind == 0) {  // drop: the frames out are the frames in less the dropped, in order
      EXPECT_EQ(out.size(), kFrames - n.dropped);
      for (std::size_t i = 1; i < out.size(); ++i)
        EXPECT_LT(number_of(out[i - 1].first), number_of(out[i].first));
    } else if (kind == 1) {  // duplicate: a copy right behind the original
      EXPECT_EQ(out.size(), kFrames + n.duplicated);
      std::uint64_t pairs = 0;
      for (std::size_t i = 1; i < out.size(); ++i)
        pairs += out[i].first == out[i - 1].first ? 1 : 0;
      EXPECT_EQ(pairs, n.duplicated);
    } else if (kind == 2) {  // reorder: every frame out once; each displaced by at most one place
      EXPECT_EQ(out.size(), kFrames);
      std::uint64_t swaps = 0;
      for (std::size_t i = 0; i < out.size(); ++i) {
        const long d = static_cast<long>(number_of(out[i].first)) - static_cast<long>(i);
        EXPECT_LE(std::labs(d), 1) << i;
        swaps += d == 1 ? 1 : 0;
      }
      // A held frame that meets a tick (1 in 4 here) or another reordered frame goes out unswapped.
      EXPECT_GT(swaps, n.reordered * 6 / 10);
    } else if (kind == 3) {  // corrupt: one bit differs, the identifier is kept
      EXPECT_EQ(out.size(), kFrames);
      std::uint64_t flipped = 0;
      for (std::size_t i = 0; i < out.size(); ++i) {
        const Frame in = numbered(static_cast<std::uint32_t>(i));
        ASSERT_EQ(out[i].first.id, in.id);
        const std::uint32_t x = number_of(out[i].first) ^ number_of(in);
        if (x != 0) {
          EXPECT_EQ(x & (x - 1), 0u) << "exactly one bit";
          ++flipped;
        }
      }
      EXPECT_EQ(flipped, n.corrupted);
    } else {  // delay: a delayed frame leaves exactly delay_cycles ticks after it came
      EXPECT_EQ(out.size() + imp.delayed_pending(), kFrames);
      EXPECT_EQ(n.overflowed, 0u);
      std::uint64_t late = 0;
      for (const auto& [f, t] : out) {
        const std::uint64_t came = number_of(f) / 4 + 1;  // the tick before the frame's group
        EXPECT_TRUE(t == came || t == came + c.delay_cycles) << number_of(f);
        late += t == came + c.delay_cycles ? 1 : 0;
      }
      EXPECT_EQ(late + imp.delayed_pending(), n.delayed);
    }
  }
}

TEST(Impairment, TheSameSeedGivesTheSameStreamAndAnotherSeedAnother) {
  ImpairmentConfig c;
  c.drop = c.duplicate = c.reorder = c.corrupt = c.delay = 0.05;
  const auto run = [&](std::uint64_t seed) {
    c.seed = seed;
    Impairment<> imp(c);
    std::vector<Frame> out;
    for (std::uint32_t k = 0; k < 5000; ++k) {
      if (k % 4 == 0) imp.tick([&](const Frame& f) { out.push_back(f); });
      imp.on_frame(numbered(k), [&](const Frame& f) { out.push_back(f); });
    }
    return out;
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(run(3), run(4));
}

TEST(Impairment, AFullDelayQueueSendsAtOnceAndCountsIt) {
  ImpairmentConfig c;
  c.delay = 1.0;
  c.delay_cycles = 1;
  Impairment<4> imp(c);
  int sent = 0;
  for (std::uint32_t k = 0; k < 6; ++k) imp.on_frame(numbered(k), [&](const Frame&) { ++sent; });
  EXPECT_EQ(sent, 2);
  EXPECT_EQ(imp.counts().overflowed, 2u);
  imp.tick([&](const Frame&) { ++sent; });
  EXPECT_EQ(sent, 6);
  EXPECT_EQ(imp.delayed_pending(), 0u);
}

TEST(Impairment, AFrameWithoutPayloadIsCorruptedInItsLength) {
  ImpairmentConfig c;
  c.corrupt = 1.0;
  Impairment<> imp(c);
  Frame sync;
  sync.id = 0x080;
  Frame got;
  imp.on_frame(sync, [&](const Frame& f) { got = f; });
  EXPECT_EQ(got.id, 0x080u);
  EXPECT_TRUE(got.dlc == 1 || got.dlc == 2 || got.dlc == 4 || got.dlc == 8) << int{got.dlc};
}

TEST(Impairment, ValidRejectsRatesOutsideTheUnitIntervalTheirSumAboveOneAndZeroCycleDelays) {
  ImpairmentConfig c;
  EXPECT_TRUE(can::valid(c));
  c.drop = 0.6;
  c.delay = 0.4;
  EXPECT_TRUE(can::valid(c));
  c.duplicate = 0.01;
  EXPECT_FALSE(can::valid(c));
  c = {};
  c.corrupt = -0.1;
  EXPECT_FALSE(can::valid(c));
  c.corrupt = std::nan("");
  EXPECT_FALSE(can::valid(c));
  c = {};
  c.delay = 0.1;
  c.delay_cycles = 0;
  EXPECT_FALSE(can::valid(c));
}

}  // namespace
