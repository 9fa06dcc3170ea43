// bus::ControllerSequence against a scripted drive bus that records what the sequence asks of
// it: the order of the phases, the counts, the torques the sequence makes itself (ramp, disable),
// the timeouts, and the safe stop from every phase. The CiA 402 bus under the same sequence, with
// its frames on the wire, is in tests/canopen/cia402_bus_test.cpp.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "minorctl/bus/controller_sequence.hpp"
#include "scripted_bus.hpp"

namespace {

using namespace minorctl;
using V = test::V;
using test::ScriptedBus;

using Sequence = bus::ControllerSequence<ScriptedBus, V>;

bus::SequenceConfig config(int run, int ramp, int disable = 2) {
  bus::SequenceConfig c;
  c.boot_timeout_us = 1000;
  c.max_enable_cycles = 10;
  c.run_cycles = run;
  c.ramp_cycles = ramp;
  c.disable_cycles = disable;
  return c;
}

// Runs cycles until the sequence stops cycling; the caller's torque is (run index + 1) on joint 0,
// or 7 while holding. Returns the duties, in order.
std::vector<bus::Duty> run_all(Sequence& seq, std::uint32_t& now) {
  std::vector<bus::Duty> duties;
  for (int guard = 0; guard < 1000 && seq.cycling(); ++guard) {
    now += 2000;
    seq.begin_cycle(now);
    V q, dq;
    const bus::Duty d = seq.end_collection(now, q, dq);
    duties.push_back(d);
    if (d == bus::Duty::kStop) break;
    V tau = V::Zero();
    if (d == bus::Duty::kHold) tau[0] = 7;
    if (d == bus::Duty::kRun) tau[0] = seq.run_index() + 1;
    seq.command(tau, now);
  }
  return duties;
}

void bring_up(Sequence& seq, std::uint32_t& now) {
  seq.start(now);
  for (int i = 0; i < 10 && seq.poll(now) == bus::Phase::kBringUp; ++i) now += 100;
}

TEST(ControllerSequence, RunsBringUpEnablingRunRampDisableReleaseInThatOrder) {
  ScriptedBus b;
  Sequence seq(b, config(4, 2));
  std::uint32_t now = 0;
  bring_up(seq, now);
  ASSERT_EQ(seq.phase(), bus::Phase::kEnabling);
  const std::vector<bus::Duty> duties = run_all(seq, now);
  EXPECT_EQ(seq.phase(), bus::Phase::kDone);
  using D = bus::Duty;
  // 3 cycles to enable (the third send enables), 4 law cycles, 2 ramp, 2 disable.
  EXPECT_EQ(duties,
            (std::vector<D>{D::kHold, D::kHold, D::kHold, D::kRun, D::kRun, D::kRun, D::kRun,
                            D::kSequence, D::kSequence, D::kSequence, D::kSequence}));
  EXPECT_EQ(seq.enable_cycles(), 3);
  EXPECT_EQ(seq.run_index(), 4);
  // Enabling comes once, before the first cycle; release once, after the last disable.
  ASSERT_GE(b.calls.size(), 3u);
  EXPECT_EQ(b.calls[0], "start");
  EXPECT_EQ(b.calls[1], "enable");
  EXPECT_EQ(b.calls.back(), "release");
  int disables = 0;
  for (const auto& c : b.calls) disables += c == "disable" ? 1 : 0;
  EXPECT_EQ(disables, 2);
}

TEST(ControllerSequence, RampScalesTheLastLawTorqueLinearlyToZero) {
  ScriptedBus b;
  b.sends_until_enabled = 1;
  Sequence seq(b, config(3, 4));
  std::uint32_t now = 0;
  bring_up(seq, now);
  run_all(seq, now);
  // Sends: 1 hold, 3 law (1, 2, 3 on joint 0), 4 ramp: 3 x (1 - k/4), k = 1..4.
  ASSERT_EQ(b.torques.size(), 8u);
  EXPECT_DOUBLE_EQ(b.torques[3][0], 3.0);
  const double expected[] = {2.25, 1.5, 0.75, 0.0};
  for (int k = 0; k < 4; ++k)
    EXPECT_DOUBLE_EQ(b.torques[4 + static_cast<std::size_t>(k)][0], expected[k])
        << "ramp cycle " << k + 1;
}

TEST(ControllerSequence, HoldPositionIsTheFirstMeasuredState) {
  ScriptedBus b;
  Sequence seq(b, config(1, 0));
  std::uint32_t now = 0;
  bring_up(seq, now);
  seq.begin_cycle(now);
  V q, dq;
  ASSERT_EQ(seq.end_collection(now, q, dq), bus::Duty::kHold);
  seq.command(V::Zero(), now);
  b.q = V(9, 9, 9);  // the arm moves: the hold position stays where the enabling began
  seq.begin_cycle(now);
  ASSERT_EQ(seq.end_collection(now, q, dq), bus::Duty::kHold);
  EXPECT_EQ(seq.hold_position_rad(), V(0.1, 0.2, 0.3));
  EXPECT_EQ(q, V(9, 9, 9));
}

// A CiA 402 drive's first TPDO1 can miss the first enabling cycle (a loaded host): its position
// was then a default 0, held as the arm's, and the hold torque pulled the arm toward it (a
// 2181 N m law torque at t = 0 under user-mode Linux). Until every joint has reported, the cycle
// is the sequence's: zero torque whatever the caller passes, and the drives do not count as
// enabled.
TEST(ControllerSequence, NoJointStateYetMeansZeroTorqueAndNoHoldPosition) {
  ScriptedBus b;
  b.sends_until_enabled = 1;  // the drives would take torque at once
  b.measured = false;
  b.q = V(0, 0, 0);  // what an unmeasured bus holds
  Sequence seq(b, config(5, 0));
  std::uint32_t now = 0;
  bring_up(seq, now);
  V q = V::Constant(5), dq;
  for (int i = 0; i < 3; ++i) {
    seq.begin_cycle(now);
    ASSERT_EQ(seq.end_collection(now, q, dq), bus::Duty::kSequence);
    seq.command(V(7, 7, 7), now);
    EXPECT_EQ(b.torques.back(), V::Zero());
    EXPECT_EQ(seq.phase(), bus::Phase::kEnabling);
  }
  EXPECT_EQ(q, V::Constant(5));  // no state was handed out
  b.measured = true;
  b.q = V(0.4, 0.5, 0.6);
  seq.begin_cycle(now);
  ASSERT_EQ(seq.end_collection(now, q, dq), bus::Duty::kHold);
  EXPECT_EQ(seq.hold_position_rad(), V(0.4, 0.5, 0.6));
  seq.command(V(7, 7, 7), now);
  EXPECT_EQ(b.torques.back(), V(7, 7, 7));
  EXPECT_EQ(seq.phase(), bus::Phase::kRunning);
  EXPECT_EQ(seq.enable_cycles(), 4);
}

TEST(ControllerSequence, NoJointStateWithinTheEnablingCyclesFailsSayingSo) {
  ScriptedBus b;
  b.measured = false;
  Sequence seq(b, config(5, 0));
  std::uint32_t now = 0;
  bring_up(seq, now);
  const std::vector<bus::Duty> duties = run_all(seq, now);
  ASSERT_EQ(duties.size(), 11u);
  EXPECT_EQ(duties.back(), bus::Duty::kStop);
  EXPECT_EQ(seq.fault().kind, bus::FaultKind::kEnableFailed);
  EXPECT_STREQ(seq.fault().what, "no joint state within the enabling cycles");
  for (const V& t : b.torques) EXPECT_EQ(t, V::Zero());
}

TEST(ControllerSequence, ABusThatNeverAnswersFailsAtTheBootTimeoutNamingTheSilentNode) {
  ScriptedBus b;
  b.polls_until_ready = -1;
  Sequence seq(b, config(1, 0));
  seq.start(0);
  EXPECT_EQ(seq.poll(1000), bus::Phase::kBringUp);  // at the timeout, not beyond it
  EXPECT_EQ(seq.poll(1001), bus::Phase::kFailedToStart);
  EXPECT_EQ(seq.fault().kind, bus::FaultKind::kNoAnswer);
  EXPECT_EQ(seq.fault().node, 2);
  EXPECT_EQ(seq.fault().detail, 1001u);
  // Nothing was enabled, so the safe stop sends nothing.
  EXPECT_TRUE(seq.safe_stop(1002));
  for (const auto& c : b.calls) EXPECT_NE(c, "stop");
}

TEST(ControllerSequence, TheBootTimeoutIsWrapSafe) {
  ScriptedBus b;
  b.polls_until_ready = -1;
  Sequence seq(b, config(1, 0));
  seq.start(0xFFFF'FF00u);
  EXPECT_EQ(seq.poll(0x0000'0100u), bus::Phase::kBringUp);  // 512 us later across the wrap
  EXPECT_EQ(seq.poll(0x0000'0400u), bus::Phase::kFailedToStart);
}

TEST(ControllerSequence, DrivesThatNeverEnableFailAfterTheEnablingCyclesAndAreSafeStopped) {
  ScriptedBus b;
  b.sends_until_enabled = 1000;
  Sequence seq(b, config(5, 0));
  std::uint32_t now = 0;
  bring_up(seq, now);
  const std::vector<bus::Duty> duties = run_all(seq, now);
  ASSERT_EQ(duties.size(), 11u);  // 10 holding cycles, then the eleventh is refused
  EXPECT_EQ(duties.back(), bus::Duty::kStop);
  EXPECT_EQ(seq.fault().kind, bus::FaultKind::kEnableFailed);
  EXPECT_FALSE(seq.safe_stop(now));  // two steps
  EXPECT_TRUE(seq.safe_stop(now));
  EXPECT_EQ(seq.phase(), bus::Phase::kStopped);
  EXPECT_EQ(b.calls.back(), "release");
}

TEST(ControllerSequence, ABusFaultWhileRunningStopsBeforeTheTorqueIsSent) {
  ScriptedBus b;
  b.sends_until_enabled = 1;
  Sequence seq(b, config(100, 0));
  std::uint32_t now = 0;
  bring_up(seq, now);
  for (int i = 0; i < 5; ++i) {
    seq.begin_cycle(now);
    V q, dq;
    ASSERT_NE(seq.end_collection(now, q, dq), bus::Duty::kStop);
    seq.command(V::Zero(), now);
  }
  const std::size_t sends = b.torques.size();
  b.raise(bus::DriveFault{bus::FaultKind::kFeedbackLost, bus::Protocol::kMit, 3, 0, 0, 1, "lost"});
  seq.begin_cycle(now);
  V q, dq;
  EXPECT_EQ(seq.end_collection(now, q, dq), bus::Duty::kStop);
  EXPECT_EQ(seq.phase(),
            bus::Phase::kRunning);  // the phase stays: the drives may still hold torque
  EXPECT_EQ(b.torques.size(), sends);
  while (!seq.safe_stop(now)) {
  }
  EXPECT_EQ(seq.phase(), bus::Phase::kStopped);
}

// A lockstep cycle waits for its feedback in one blocking receive: the frame that ends the wait
// must not hide a timeout that ran out during it (an ODrive heartbeat 300 ms after the last one,
// against a 250 ms timeout, was taken as fresh, and the run went on).
TEST(ControllerSequence, AFrameAfterATimeoutRanOutDoesNotHideIt) {
  ScriptedBus b;
  b.sends_until_enabled = 1;
  Sequence seq(b, config(100, 0));
  std::uint32_t now = 0;
  bring_up(seq, now);
  ASSERT_TRUE(seq.cycling());
  b.timeout_at_us = now + 250'000;
  seq.begin_cycle(now);
  seq.on_frame(can::Frame{}, now + 1000);  // within the timeout: taken
  now += 300'000;
  seq.on_frame(can::Frame{}, now);  // after it: the timeout is raised first
  EXPECT_TRUE(seq.faulted());
  EXPECT_EQ(seq.fault().kind, bus::FaultKind::kLinkLost);
  ASSERT_GE(b.calls.size(), 2u);
  EXPECT_EQ(b.calls[b.calls.size() - 2], "frame");
  EXPECT_EQ(b.calls.back(), "frame (faulted)");
  V q, dq;
  EXPECT_EQ(seq.end_collection(now, q, dq), bus::Duty::kStop);
}

TEST(ControllerSequence, AJointStateThatCannotBeConvertedIsAControllerFault) {
  ScriptedBus b;
  b.convertible = false;
  Sequence seq(b, config(3, 0));
  std::uint32_t now = 0;
  bring_up(seq, now);
  seq.begin_cycle(now);
  V q, dq;
  EXPECT_EQ(seq.end_collection(now, q, dq), bus::Duty::kStop);
  EXPECT_EQ(seq.fault().kind, bus::FaultKind::kController);
}

TEST(ControllerSequence, AWithheldTorqueDoesNotMoveThePhaseOn) {
  ScriptedBus b;
  b.sends_until_enabled = 1;
  Sequence seq(b, config(2, 0));
  std::uint32_t now = 0;
  bring_up(seq, now);
  V q, dq;
  seq.begin_cycle(now);
  ASSERT_EQ(seq.end_collection(now, q, dq), bus::Duty::kHold);
  seq.command(V::Zero(), now);
  for (int i = 0; i < 3; ++i) {
    seq.begin_cycle(now);
    ASSERT_EQ(seq.end_collection(now, q, dq), bus::Duty::kRun);
    seq.withhold();
  }
  EXPECT_EQ(seq.run_index(), 0);
  EXPECT_EQ(b.torques.size(), 1u);
}

TEST(ControllerSequence, ClampedJointsAreReportedByCommand) {
  ScriptedBus b;
  b.sends_until_enabled = 1;
  Sequence seq(b, config(2, 0));
  std::uint32_t now = 0;
  bring_up(seq, now);
  V q, dq;
  seq.begin_cycle(now);
  (void)seq.end_collection(now, q, dq);
  EXPECT_EQ(seq.command(V(500, 0, 0), now), 1u);
  seq.begin_cycle(now);
  (void)seq.end_collection(now, q, dq);
  EXPECT_EQ(seq.command(V(5, 0, 0), now), 0u);
}

TEST(ControllerSequence, RunSequenceConfigCountsCyclesFromSeconds) {
  // The paper's run: 1501 samples at 2 ms, 0.2 s of hold, 0.1 s of ramp.
  const bus::SequenceConfig c = bus::run_sequence_config(1501, 0.002, 0.2, 0.1, 3'000'000);
  EXPECT_EQ(c.run_cycles, 1601);
  EXPECT_EQ(c.ramp_cycles, 50);
  EXPECT_EQ(c.max_enable_cycles, 2500);
  EXPECT_EQ(c.disable_cycles, 3);
  EXPECT_EQ(c.boot_timeout_us, 3'000'000u);
  // 1 kHz, and durations that are not whole periods round to the nearest.
  const bus::SequenceConfig k = bus::run_sequence_config(3001, 0.001, 0.2004, 0.0996, 1);
  EXPECT_EQ(k.run_cycles, 3201);
  EXPECT_EQ(k.ramp_cycles, 100);
  EXPECT_EQ(k.max_enable_cycles, 5000);
}

}  // namespace
