// tools::BusTraffic: the frames and bits of a bus, its load at the control rate, its feedback latency.
#include <gtest/gtest.h>

#include "minorctl/tools/bus_traffic.hpp"

namespace {

using namespace minorctl;

can::Frame frame(std::uint8_t dlc) {
  can::Frame f;
  f.id = 0x180;
  f.dlc = dlc;
  return f;
}

TEST(BusTraffic, LoadIsTheBitsOfAnAverageCycleAtTheControlRate) {
  // The CiA 402 cycle of docs/protocol.md for 3 joints: SYNC and 3 RPDO1 out, 3 TPDO1 in, 1000 cycles.
  tools::BusTraffic t;
  for (int k = 0; k < 1000; ++k) {
    t.sent(frame(0));
    for (int j = 0; j < 3; ++j) t.sent(frame(4));
    for (int j = 0; j < 3; ++j) t.received(frame(8));
  }
  EXPECT_EQ(t.frames_out(), 4000u);
  EXPECT_EQ(t.frames_in(), 3000u);
  // 47 + 3 x (79 + 111) = 617 bits a cycle nominal, 55 + 3 x (95 + 135) = 745 at worst (busload.py's cross-check).
  EXPECT_EQ(t.bits_nominal(), 617'000u);
  EXPECT_EQ(t.bits_worst(), 745'000u);
  EXPECT_NEAR(t.load_percent(t.bits_nominal(), 1000, 1000.0, 1e6), 61.7, 1e-9);
  EXPECT_NEAR(t.load_percent(t.bits_worst(), 1000, 500.0, 1e6), 37.25, 1e-9);
  EXPECT_EQ(t.load_percent(t.bits_worst(), 0, 500.0, 1e6), 0.0);
}

TEST(BusTraffic, FeedbackLatencyAndIncompleteCyclesAreCounted) {
  tools::BusTraffic t;
  for (int k = 1; k <= 100; ++k) t.feedback_complete_after(k * 10'000);  // 10 us .. 1 ms
  t.feedback_incomplete();
  EXPECT_EQ(t.feedback().count(), 100u);
  EXPECT_EQ(t.feedback_incomplete_cycles(), 1u);
  EXPECT_DOUBLE_EQ(t.feedback().max_us(), 1000.0);
  // Nearest rank of 10, 20, ..., 1000 us at q = 0.5: rank round(49.5) = 50 from 0, the 51st value, 510 us (its bin's upper edge 511).
  EXPECT_DOUBLE_EQ(t.feedback().quantile_us(0.5), 511.0);
  const std::string line = t.line(1, "vcan1", 100, 500, 1e6);
  EXPECT_NE(line.find("bus 1 (vcan1)"), std::string::npos) << line;
  EXPECT_NE(line.find("(1 cycles without)"), std::string::npos) << line;
}

}  // namespace
