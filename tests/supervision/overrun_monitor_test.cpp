// The OverrunMonitor (minorctl/supervision/overrun_monitor.hpp): a start later than the tolerance
// and a stale feedback are overruns, one just inside the tolerance is not; a cycle that is both
// counts once; only consecutive overruns trip it, and the trip is latched; the counts and the
// worst lateness are kept.
#include <gtest/gtest.h>

#include "minorctl/supervision/overrun_monitor.hpp"

namespace {

using namespace minorctl;

// One cycle: its start's lateness, then (optionally) stale feedback.
void cycle(OverrunMonitor& m, std::int64_t late_us, bool stale = false) {
  m.start_cycle(late_us);
  if (stale) m.on_stale_feedback();
}

TEST(OverrunMonitor, ClassifiesEachCycleAgainstTheTolerance) {
  OverrunMonitor m({/*tolerance_us=*/1000, /*max_consecutive=*/0});
  EXPECT_FALSE(m.start_cycle(-50));   // early
  EXPECT_FALSE(m.start_cycle(1000));  // exactly at the tolerance
  EXPECT_TRUE(m.start_cycle(1001));
  cycle(m, 0, true);     // stale only
  cycle(m, 5000, true);  // late and stale: one overrun in the run, counted in both kinds
  EXPECT_EQ(m.late_starts(), 2u);
  EXPECT_EQ(m.stale_feedback(), 2u);
  EXPECT_EQ(m.overruns(), 4u);
  EXPECT_EQ(m.worst_late_us(), 5000);
  EXPECT_EQ(m.longest_run(), 3);
  EXPECT_FALSE(m.tripped());  // max_consecutive 0: never
}

TEST(OverrunMonitor, TripsOnlyOnConsecutiveOverrunsAndLatches) {
  OverrunMonitor m({1000, 3});
  // Two overruns, an on-time cycle, two more: never three in a row.
  for (const std::int64_t late : {2000, 2000, 0, 2000, 2000, 0}) cycle(m, late);
  EXPECT_FALSE(m.tripped());
  EXPECT_EQ(m.longest_run(), 2);
  EXPECT_EQ(m.overruns(), 4u);
  cycle(m, 2000);
  cycle(m, 0, true);
  EXPECT_FALSE(m.tripped());
  cycle(m, 1500);  // the third in a row
  EXPECT_TRUE(m.tripped());
  cycle(m, 0);
  EXPECT_TRUE(m.tripped());  // latched
  EXPECT_EQ(m.longest_run(), 3);
}

TEST(OverrunMonitor, ALateAndStaleCycleCountsOnceInTheRun) {
  OverrunMonitor m({1000, 2});
  cycle(m, 5000, true);
  m.on_stale_feedback();  // the same cycle reported twice: once
  EXPECT_EQ(m.stale_feedback(), 1u);
  EXPECT_EQ(m.longest_run(), 1);
  EXPECT_FALSE(m.tripped());
  cycle(m, 0, true);
  EXPECT_TRUE(m.tripped());
}

// After a stall the absolute schedule comes back as a burst of cycles that all start late: with
// a 2 ms period and a 50 ms stall the first three of them trip a limit of three.
TEST(OverrunMonitor, AStallTripsItWithinTheLimitOfCycles) {
  const std::int64_t period_us = 2000;
  OverrunMonitor m({period_us / 2, 3});
  for (int k = 0; k < 100; ++k) cycle(m, k % 7 == 0 ? 300 : 0);  // jitter within the tolerance
  ASSERT_FALSE(m.tripped());
  int cycles_after_stall = 0;
  for (std::int64_t late = 50'000; late > 0 && !m.tripped(); late -= period_us) {
    cycle(m, late);
    ++cycles_after_stall;
  }
  EXPECT_TRUE(m.tripped());
  EXPECT_EQ(cycles_after_stall, 3);
  EXPECT_EQ(m.worst_late_us(), 50'000);
}

}  // namespace
