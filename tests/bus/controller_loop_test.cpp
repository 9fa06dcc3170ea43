// bus::ControllerLoop against the scripted bus and a scripted Io that logs what the loop asks of
// it: every frame the sequence queues is flushed before the loop waits or returns, the collection
// waits no longer than its deadline in pumps no longer than the cap, the hooks come in their place,
// and each step of the safe stop is on the wire and settled before the next.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "minorctl/bus/controller_loop.hpp"
#include "scripted_bus.hpp"

namespace {

using namespace minorctl;
using V = test::V;
using test::ScriptedBus;
using Sequence = bus::ControllerSequence<ScriptedBus, V>;
using Loop = bus::ControllerLoop<Sequence>;

// Time moves only in pump(): by the timeout when nothing comes, by 1 us when a frame does.
struct ScriptedIo {
  explicit ScriptedIo(Sequence& s) : seq(s) {}
  Sequence& seq;
  std::uint32_t now = 0;
  std::vector<std::string> log;
  std::vector<std::int32_t> pump_timeouts;
  int frames_to_deliver = 0;  // per cycle, one per pump
  bool fail = false;          // the transport fails: pump() returns false
  std::size_t unflushed_when_waiting = 0;

  std::uint32_t now_us() const { return now; }
  bool pump(std::int32_t timeout_us) {
    unflushed_when_waiting += seq.out().size();
    pump_timeouts.push_back(timeout_us);
    log.push_back("pump");
    if (fail) return false;
    if (frames_to_deliver > 0) {
      --frames_to_deliver;
      now += 1;
      seq.on_frame(can::Frame{}, now);
      return true;
    }
    now += static_cast<std::uint32_t>(timeout_us);
    return true;
  }
  void flush() {
    log.push_back("flush(" + std::to_string(seq.out().size()) + ")");
    seq.out().clear();
  }
  void cycle_begun() { log.push_back("cycle_begun"); }
  void collection_ended() { log.push_back("collection_ended"); }
  void settle() { log.push_back("settle"); }
};

bus::SequenceConfig config() {
  bus::SequenceConfig c;
  c.boot_timeout_us = 1'000'000;
  c.max_enable_cycles = 10;
  c.run_cycles = 3;
  c.ramp_cycles = 0;
  c.disable_cycles = 1;
  return c;
}

// The scripted bus, the sequence over it, the scripted Io and the loop; a test sets the bus's
// script (read at run time) before it starts the loop.
class ControllerLoop : public ::testing::Test {
 protected:
  ScriptedBus b;
  Sequence seq{b, config()};
  ScriptedIo io{seq};
  Loop loop{seq};
};

TEST_F(ControllerLoop, BringUpPumpsAtMostTheBringUpPeriodAndFlushesFirstAndLast) {
  b.polls_until_ready = 3;
  EXPECT_EQ(loop.bring_up(io), bus::Phase::kEnabling);
  ASSERT_FALSE(io.log.empty());
  EXPECT_EQ(io.log.front().rfind("flush", 0), 0u);
  EXPECT_EQ(io.log.back().rfind("flush", 0), 0u);
  EXPECT_EQ(io.pump_timeouts.size(), 2u);  // polls 1 and 2 waiting, the third ready
  for (const std::int32_t t : io.pump_timeouts) EXPECT_EQ(t, Loop::kBringUpPump_us);
  EXPECT_EQ(seq.out().size(), 0u);
}

TEST_F(ControllerLoop, BringUpEndsWhenTheTransportFails) {
  b.polls_until_ready = -1;
  io.fail = true;
  EXPECT_EQ(loop.bring_up(io), bus::Phase::kBringUp);
  EXPECT_EQ(io.pump_timeouts.size(), 1u);
}

TEST_F(ControllerLoop, CollectSendsTheSyncBeforeWaitingAndStopsAtCompleteFeedback) {
  b.polls_until_ready = 0;
  b.frames_until_complete = 3;
  ASSERT_EQ(loop.bring_up(io), bus::Phase::kEnabling);
  io.log.clear();
  io.pump_timeouts.clear();
  io.frames_to_deliver = 5;
  V q, dq;
  EXPECT_EQ(loop.collect(io, 500'000, q, dq), bus::Duty::kHold);
  EXPECT_EQ(io.unflushed_when_waiting, 0u);
  EXPECT_EQ(io.log, (std::vector<std::string>{"cycle_begun", "flush(1)", "pump", "pump", "pump",
                                              "collection_ended"}));
  EXPECT_EQ(io.frames_to_deliver, 2);  // complete after 3 frames: the loop stops waiting
}

TEST_F(ControllerLoop, CollectWaitsNoLongerThanItsDeadlineInCappedPumps) {
  b.polls_until_ready = 0;
  b.frames_until_complete = 1;  // never comes: nothing is delivered
  ASSERT_EQ(loop.bring_up(io), bus::Phase::kEnabling);
  io.pump_timeouts.clear();
  const std::uint32_t start = io.now;
  V q, dq;
  (void)loop.collect(io, 250'000, q, dq);
  // 100 ms, 100 ms, then the 50 ms left: exactly the deadline, never past it.
  EXPECT_EQ(io.pump_timeouts, (std::vector<std::int32_t>{100'000, 100'000, 50'000}));
  EXPECT_EQ(io.now - start, 250'000u);
}

TEST_F(ControllerLoop, CommandFlushesTheTorqueAndTheSafeStopSettlesEveryStep) {
  b.polls_until_ready = 0;
  b.sends_until_enabled = 1;
  b.safe_stop_steps = 3;
  ASSERT_EQ(loop.bring_up(io), bus::Phase::kEnabling);
  V q, dq;
  ASSERT_EQ(loop.collect(io, 1000, q, dq), bus::Duty::kHold);
  io.log.clear();
  loop.command(io, V(1, 2, 3));
  EXPECT_EQ(b.torques.back(), V(1, 2, 3));
  EXPECT_EQ(io.log, (std::vector<std::string>{"flush(0)"}));
  io.log.clear();
  loop.safe_stop(io);
  EXPECT_EQ(seq.phase(), bus::Phase::kStopped);
  EXPECT_EQ(io.log, (std::vector<std::string>{"flush(0)", "settle", "flush(0)", "settle",
                                              "flush(0)", "settle"}));
  int stops = 0;
  for (const auto& c : b.calls) stops += c == "stop";
  EXPECT_EQ(stops, 3);
}

}  // namespace
