// odrive::SimulatedAxis alone, fed frames by hand: behaviour that needs no host.
#include <gtest/gtest.h>

#include <array>

#include "minorctl/odrive/simulated_axis.hpp"

namespace {

using namespace minorctl;
using namespace minorctl::odrive;

template <typename Msg>
can::Frame frame_of(const Msg& m) {
  can::Frame f;
  EXPECT_EQ(encode(m, f), Status::kOk);
  return f;
}

// The last heartbeat in the outbox.
bool last_heartbeat(const can::Outbox<>& out, Heartbeat& hb) {
  for (std::size_t i = out.size(); i-- > 0;) {
    if (decode(out[i], hb) == Status::kOk) return true;
  }
  return false;
}

struct Fixture : ::testing::Test {
  SimulatedAxisConfig cfg{1, 100'000, 0, 5'000};
  SimulatedAxis axis{cfg};
  can::Outbox<> out;
  std::uint32_t now_us = 1000;

  void to_closed_loop_in_torque_mode() {
    axis.boot(now_us, out);
    ASSERT_EQ(axis.on_frame(frame_of(SetControllerMode{1, control_mode::kTorqueControl,
                                                       input_mode::kPassthrough}),
                            now_us, out),
              bus::RxVerdict::kUsed);
    ASSERT_EQ(axis.on_frame(frame_of(SetAxisState{1, axis_state::kClosedLoopControl}), now_us, out),
              bus::RxVerdict::kUsed);
    ASSERT_EQ(axis.axis_state(), axis_state::kClosedLoopControl);
    out.clear();
  }
};

using SimulatedAxisTest = Fixture;

// Heartbeat of node 1, no error, IDLE: 0x021 [8] 00 00 00 00 01 00 00 00 (0.6 layout, by hand).
TEST_F(SimulatedAxisTest, BootsIdleWithOneHeartbeat) {
  axis.boot(now_us, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id, 0x021u);
  EXPECT_EQ(out[0].dlc, 8);
  const std::array<std::uint8_t, 8> want{0, 0, 0, 0, 1, 0, 0, 0};
  EXPECT_EQ(out[0].data, want);
  EXPECT_EQ(axis.axis_state(), axis_state::kIdle);
  EXPECT_EQ(axis.applied_torque_Nm(), 0.0f);
}

TEST_F(SimulatedAxisTest, EnteringClosedLoopSendsAHeartbeatAndAsksForTheFirstFeedback) {
  axis.boot(now_us, out);
  out.clear();
  ASSERT_EQ(axis.on_frame(frame_of(SetAxisState{1, axis_state::kClosedLoopControl}), now_us, out),
            bus::RxVerdict::kUsed);
  Heartbeat hb;
  ASSERT_TRUE(last_heartbeat(out, hb));
  EXPECT_EQ(hb.axis_state, axis_state::kClosedLoopControl);
  EXPECT_TRUE(axis.wants_first_feedback());
  axis.send_feedback(0.5f, -1.0f, out);
  EXPECT_FALSE(axis.wants_first_feedback());
  EncoderEstimates e;
  ASSERT_EQ(decode(out[out.size() - 1], e), Status::kOk);
  EXPECT_EQ(e, (EncoderEstimates{1, 0.5f, -1.0f}));
}

TEST_F(SimulatedAxisTest, AppliesTorqueOnlyInClosedLoopWithTorqueControl) {
  axis.boot(now_us, out);
  ASSERT_EQ(axis.on_frame(frame_of(SetInputTorque{1, 0.75f}), now_us, out), bus::RxVerdict::kUsed);
  EXPECT_EQ(axis.applied_torque_Nm(), 0.0f);  // IDLE
  ASSERT_EQ(axis.on_frame(frame_of(SetAxisState{1, axis_state::kClosedLoopControl}), now_us, out),
            bus::RxVerdict::kUsed);
  ASSERT_EQ(axis.on_frame(frame_of(SetInputTorque{1, 0.75f}), now_us, out), bus::RxVerdict::kUsed);
  EXPECT_EQ(axis.applied_torque_Nm(), 0.0f);  // closed loop, but the power-on position control
  ASSERT_EQ(axis.on_frame(frame_of(SetControllerMode{1, control_mode::kTorqueControl,
                                                     input_mode::kPassthrough}),
                          now_us, out),
            bus::RxVerdict::kUsed);
  EXPECT_EQ(axis.applied_torque_Nm(), 0.75f);
}

TEST_F(SimulatedAxisTest, AcceptsSetInputTorqueOfDlcFourOrEightAndCountsOthers) {
  to_closed_loop_in_torque_mode();
  can::Frame f = frame_of(SetInputTorque{1, 1.5f});
  f.dlc = 4;
  EXPECT_EQ(axis.on_frame(f, now_us, out), bus::RxVerdict::kUsed);
  EXPECT_TRUE(axis.has_pending_command());
  EXPECT_EQ(axis.applied_torque_Nm(), 1.5f);
  f.dlc = 3;
  EXPECT_EQ(axis.on_frame(f, now_us, out), bus::RxVerdict::kMalformed);
  EXPECT_EQ(axis.malformed_frames(), 1u);
  EXPECT_EQ(axis.applied_torque_Nm(), 1.5f);
  axis.send_feedback(0, 0, out);
  EXPECT_FALSE(axis.has_pending_command());
}

TEST_F(SimulatedAxisTest, WatchdogPutsTheAxisInIdleWithThe06ErrorAndZeroTorque) {
  to_closed_loop_in_torque_mode();
  ASSERT_EQ(axis.on_frame(frame_of(SetInputTorque{1, 2.0f}), now_us, out), bus::RxVerdict::kUsed);
  axis.tick(now_us + 4'999, out);
  EXPECT_EQ(axis.axis_state(), axis_state::kClosedLoopControl);
  axis.tick(now_us + 5'000, out);
  EXPECT_EQ(axis.axis_state(), axis_state::kIdle);
  EXPECT_EQ(axis.axis_error(), 0x01000000u);
  EXPECT_EQ(axis.applied_torque_Nm(), 0.0f);
  EXPECT_EQ(axis.input_torque_Nm(), 0.0f);
  Heartbeat hb;
  ASSERT_TRUE(last_heartbeat(out, hb));
  EXPECT_EQ(hb.axis_error, 0x01000000u);
  EXPECT_EQ(hb.axis_state, axis_state::kIdle);
  // With the error set the axis refuses closed loop until Clear_Errors.
  ASSERT_EQ(
      axis.on_frame(frame_of(SetAxisState{1, axis_state::kClosedLoopControl}), now_us + 6'000, out),
      bus::RxVerdict::kUsed);
  EXPECT_EQ(axis.axis_state(), axis_state::kIdle);
  EXPECT_EQ(axis.procedure_result(), procedure_result::kDisarmed);
  ASSERT_EQ(axis.on_frame(frame_of(ClearErrors{1, 0}), now_us + 6'000, out), bus::RxVerdict::kUsed);
  EXPECT_EQ(axis.axis_error(), 0u);
  ASSERT_EQ(
      axis.on_frame(frame_of(SetAxisState{1, axis_state::kClosedLoopControl}), now_us + 6'000, out),
      bus::RxVerdict::kUsed);
  EXPECT_EQ(axis.axis_state(), axis_state::kClosedLoopControl);
}

TEST_F(SimulatedAxisTest, EveryFrameToTheAxisFeedsTheWatchdogEvenAMalformedOne) {
  to_closed_loop_in_torque_mode();
  can::Frame bad = frame_of(SetInputTorque{1, 1.0f});
  bad.dlc = 2;
  EXPECT_EQ(axis.on_frame(bad, now_us + 4'000, out), bus::RxVerdict::kMalformed);
  axis.tick(now_us + 8'000, out);
  EXPECT_EQ(axis.axis_state(), axis_state::kClosedLoopControl);
  EXPECT_EQ(axis.on_frame(frame_of(SetInputTorque{2, 1.0f}), now_us + 8'500, out),
            bus::RxVerdict::kNotForMe);  // another node
  axis.tick(now_us + 9'000, out);
  EXPECT_EQ(axis.axis_state(), axis_state::kIdle);
}

TEST_F(SimulatedAxisTest, EstopGoesIdleWithTheEstopBitAndClearErrorsClearsIt) {
  to_closed_loop_in_torque_mode();
  ASSERT_EQ(axis.on_frame(frame_of(Estop{1}), now_us, out), bus::RxVerdict::kUsed);
  EXPECT_EQ(axis.axis_state(), axis_state::kIdle);
  EXPECT_EQ(axis.axis_error(), 0x02000000u);  // 0.6 ESTOP_REQUESTED
  EXPECT_EQ(axis.applied_torque_Nm(), 0.0f);
  ASSERT_EQ(axis.on_frame(frame_of(ClearErrors{1, 0}), now_us, out), bus::RxVerdict::kUsed);
  EXPECT_EQ(axis.axis_error(), 0u);
}

TEST_F(SimulatedAxisTest, SendsHeartbeatsAndEstimatesAtItsRatesAndNoneAtZero) {
  SimulatedAxis rt({1, 10'000, 1'000, 0});
  rt.boot(0, out);
  out.clear();
  rt.set_motor_state(2.0f, 0.0f);
  for (std::uint32_t t = 100; t <= 20'000; t += 100) rt.tick(t, out);
  EXPECT_EQ(rt.heartbeats_sent(), 1u + 2u);
  EXPECT_EQ(rt.estimates_sent(), 20u);
  SimulatedAxis quiet({1, 0, 0, 0});
  quiet.boot(0, out);
  for (std::uint32_t t = 100; t <= 20'000; t += 100) quiet.tick(t, out);
  EXPECT_EQ(quiet.heartbeats_sent(), 1u);  // the power-on one
  EXPECT_EQ(quiet.estimates_sent(), 0u);
}

TEST_F(SimulatedAxisTest, AnotherAxisOnItsIdIsUnexpected) {
  axis.boot(now_us, out);
  EXPECT_EQ(axis.on_frame(frame_of(Heartbeat{1, 0, 1, 0, false}), now_us, out),
            bus::RxVerdict::kUnexpected);
  EXPECT_EQ(axis.on_frame(frame_of(EncoderEstimates{1, 0, 0}), now_us, out),
            bus::RxVerdict::kUnexpected);
  EXPECT_EQ(axis.unexpected_frames(), 2u);
  EXPECT_EQ(axis.on_frame(frame_of(SetAxisState{1, 3}), now_us, out),
            bus::RxVerdict::kUnexpected);  // calibration: not simulated
}

TEST_F(SimulatedAxisTest, AnswersAnEstimateRequestOfDlcZero) {
  axis.boot(now_us, out);
  axis.set_motor_state(4.0f, 1.0f);
  out.clear();
  can::Frame req;
  req.id = 0x029;
  req.dlc = 0;
  EXPECT_EQ(axis.on_frame(req, now_us, out), bus::RxVerdict::kUsed);
  ASSERT_EQ(out.size(), 1u);
  EncoderEstimates e;
  ASSERT_EQ(decode(out[0], e), Status::kOk);
  EXPECT_EQ(e, (EncoderEstimates{1, 4.0f, 1.0f}));
}

}  // namespace
