// can::nominal_bits / worst_case_bits against an independent count: the fields of a CAN 2.0A
// data frame bit by bit, and the worst case of stuffing (a stuff bit after every 4 bits of the
// stuffed region after the first 5: SOF through CRC, 34 + 8n bits).
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "minorctl/can/frame_bits.hpp"

namespace {

using namespace minorctl;

// SOF 1, identifier 11, RTR 1, IDE 1, r0 1, DLC 4, data 8n, CRC 15, CRC delimiter 1, ACK slot 1,
// ACK delimiter 1, EOF 7, interframe space 3.
std::uint32_t field_count(std::uint32_t n) {
  return 1 + 11 + 1 + 1 + 1 + 4 + 8 * n + 15 + 1 + 1 + 1 + 7 + 3;
}
std::uint32_t stuffed_region(std::uint32_t n) { return 1 + 11 + 1 + 1 + 1 + 4 + 8 * n + 15; }

TEST(FrameBits, NominalIsTheSumOfTheFields) {
  for (std::uint8_t n = 0; n <= 8; ++n)
    EXPECT_EQ(can::nominal_bits(n), field_count(n)) << int(n) << " bytes";
}

// A real bit stuffer: after five equal bits (stuff bits count) the complement is inserted.
std::uint32_t stuff_bits(const std::vector<int>& bits) {
  std::uint32_t inserted = 0;
  int last = -1, run = 0;
  for (int b : bits) {
    run = b == last ? run + 1 : 1;
    last = b;
    if (run == 5) {
      ++inserted;
      last = 1 - b;  // the stuff bit starts the next run
      run = 1;
    }
  }
  return inserted;
}

TEST(FrameBits, WorstCaseIsWhatABitStufferInsertsIntoTheWorstPattern) {
  for (std::uint8_t n = 0; n <= 8; ++n) {
    // The worst pattern: five equal bits, then groups of four, each the complement of the one
    // before, so every stuff bit and the four after it make the next run of five.
    std::vector<int> bits;
    int level = 1;
    for (int i = 0; i < 5; ++i) bits.push_back(level);
    while (bits.size() < stuffed_region(n)) {
      level = 1 - level;
      for (int i = 0; i < 4 && bits.size() < stuffed_region(n); ++i) bits.push_back(level);
    }
    // No pattern does worse: a run of five is needed for the first stuff bit, four more for each next.
    EXPECT_EQ(can::worst_case_bits(n), field_count(n) + stuff_bits(bits)) << int(n) << " bytes";
  }
  // The known reference points: 8 data bytes take 111 bits nominal and 135 at worst.
  EXPECT_EQ(can::nominal_bits(8), 111u);
  EXPECT_EQ(can::worst_case_bits(8), 135u);
}

}  // namespace
