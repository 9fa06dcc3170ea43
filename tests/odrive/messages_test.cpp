// odrive/messages.hpp: golden frames written by hand from ODrive's own documents, round trips, and
// every decoder error. Sources of the layouts: odriverobotics/ODrive docs/can-protocol (id rule)
// and the 0.6 DBC as generated into odriverobotics/ros_odrive
// odrive_base/include/can_simple_messages.hpp (start bits, lengths, dlc); 0.6 enum values from
// ros_odrive odrive_base/include/odrive_enums.h. Float bit patterns are IEEE-754 binary32 by hand:
// 1.5 = 0x3FC00000, 1.0 = 0x3F800000, -2.0 = 0xC0000000, 0.5 = 0x3F000000, 0.25 = 0x3E800000.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <limits>

#include "minorctl/odrive/messages.hpp"

namespace {

using namespace minorctl;
using namespace minorctl::odrive;

can::Frame frame(std::uint32_t id, std::uint8_t dlc, std::array<std::uint8_t, 8> data = {}) {
  can::Frame f;
  f.id = id;
  f.dlc = dlc;
  f.data = data;
  return f;
}

void expect_frame(const can::Frame& got, const can::Frame& want) {
  EXPECT_EQ(got.id, want.id);
  EXPECT_EQ(got.dlc, want.dlc);
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(got.data[i], want.data[i]) << "byte " << i;
}

// --- golden frames ---------------------------------------------------------------------------

// Set_Input_Torque (0x0E) of node 3: id 3 << 5 | 0x0E = 0x06E; f32 in bytes 0-3; dlc 8 (DBC).
TEST(OdriveGolden, SetInputTorqueOnePointFiveNmOnNodeThree) {
  can::Frame f;
  ASSERT_EQ(encode(SetInputTorque{3, 1.5f}, f), Status::kOk);
  expect_frame(f, frame(0x06E, 8, {0x00, 0x00, 0xC0, 0x3F, 0, 0, 0, 0}));
}

// Heartbeat (0x01) of node 1 after a watchdog expiry: axis_error 0x01000000 (0.6
// WATCHDOG_TIMER_EXPIRED) at bit 0, axis_state IDLE (1) at bit 32, procedure_result at bit 40.
TEST(OdriveGolden, HeartbeatWithTheWatchdogErrorInIdle) {
  const can::Frame f = frame(0x021, 8, {0x00, 0x00, 0x00, 0x01, 0x01, 0x00, 0x00, 0x00});
  Heartbeat hb;
  ASSERT_EQ(decode(f, hb), Status::kOk);
  EXPECT_EQ(hb.node, 1);
  EXPECT_EQ(hb.axis_error, 0x01000000u);
  EXPECT_EQ(hb.axis_error, axis_error::kWatchdogTimerExpired);
  EXPECT_EQ(hb.axis_state, axis_state::kIdle);
  EXPECT_EQ(hb.procedure_result, 0);
  EXPECT_FALSE(hb.trajectory_done);
  can::Frame again;
  ASSERT_EQ(encode(hb, again), Status::kOk);
  expect_frame(again, f);
}

// Heartbeat of node 2 in CLOSED_LOOP_CONTROL (8), procedure_result BUSY (1), trajectory done (bit 48).
TEST(OdriveGolden, HeartbeatInClosedLoop) {
  can::Frame f;
  ASSERT_EQ(
      encode(Heartbeat{2, 0, axis_state::kClosedLoopControl, procedure_result::kBusy, true}, f),
      Status::kOk);
  expect_frame(f, frame(0x041, 8, {0, 0, 0, 0, 0x08, 0x01, 0x01, 0}));
}

TEST(OdriveGolden, EstopHasNoData) {
  can::Frame f;
  ASSERT_EQ(encode(Estop{2}, f), Status::kOk);
  expect_frame(f, frame(0x042, 0));
}

TEST(OdriveGolden, SetAxisStateClosedLoopOnNodeOne) {
  can::Frame f;
  ASSERT_EQ(encode(SetAxisState{1, axis_state::kClosedLoopControl}, f), Status::kOk);
  expect_frame(f, frame(0x027, 8, {0x08, 0, 0, 0, 0, 0, 0, 0}));
  ASSERT_EQ(encode(SetAxisState{1, axis_state::kIdle}, f), Status::kOk);
  expect_frame(f, frame(0x027, 8, {0x01, 0, 0, 0, 0, 0, 0, 0}));
}

TEST(OdriveGolden, EncoderEstimatesOfNodeTwo) {
  const can::Frame f = frame(0x049, 8, {0x00, 0x00, 0x80, 0x3F, 0x00, 0x00, 0x00, 0xC0});
  EncoderEstimates e;
  ASSERT_EQ(decode(f, e), Status::kOk);
  EXPECT_EQ(e.node, 2);
  EXPECT_EQ(e.position_turn, 1.0f);
  EXPECT_EQ(e.velocity_turnps, -2.0f);
  can::Frame again;
  ASSERT_EQ(encode(e, again), Status::kOk);
  expect_frame(again, f);
}

TEST(OdriveGolden, SetControllerModeTorquePassthrough) {
  can::Frame f;
  ASSERT_EQ(encode(SetControllerMode{1, control_mode::kTorqueControl, input_mode::kPassthrough}, f),
            Status::kOk);
  expect_frame(f, frame(0x02B, 8, {0x01, 0, 0, 0, 0x01, 0, 0, 0}));
}

TEST(OdriveGolden, ClearErrorsHasOneByteIn06) {
  can::Frame f;
  ASSERT_EQ(encode(ClearErrors{4, 0}, f), Status::kOk);
  expect_frame(f, frame(0x098, 1, {0, 0, 0, 0, 0, 0, 0, 0}));
}

TEST(OdriveGolden, GetTorquesOfNodeFive) {
  const can::Frame f = frame(0x0BC, 8, {0x00, 0x00, 0x00, 0x3F, 0x00, 0x00, 0x80, 0x3E});
  Torques t;
  ASSERT_EQ(decode(f, t), Status::kOk);
  EXPECT_EQ(t.node, 5);
  EXPECT_EQ(t.target_Nm, 0.5f);
  EXPECT_EQ(t.estimate_Nm, 0.25f);
}

// --- dlc variants ----------------------------------------------------------------------------

TEST(OdriveMessages, SetInputTorqueDecodesFromFourOrEightBytes) {
  SetInputTorque t;
  ASSERT_EQ(decode(frame(0x06E, 4, {0x00, 0x00, 0xC0, 0x3F, 0xFF, 0xFF, 0xFF, 0xFF}), t),
            Status::kOk);
  EXPECT_EQ(t, (SetInputTorque{3, 1.5f}));
  ASSERT_EQ(decode(frame(0x06E, 8, {0x00, 0x00, 0x00, 0xBF, 0, 0, 0, 0}), t), Status::kOk);  // -0.5
  EXPECT_EQ(t, (SetInputTorque{3, -0.5f}));
  for (const int dlc : {0, 1, 2, 3, 5, 6, 7}) {
    EXPECT_EQ(decode(frame(0x06E, static_cast<std::uint8_t>(dlc), {0x00, 0x00, 0xC0, 0x3F}), t),
              Status::kWrongDlc)
        << dlc;
  }
}

TEST(OdriveMessages, SetAxisStateDecodesFromFourOrEightBytes) {
  SetAxisState s;
  ASSERT_EQ(decode(frame(0x027, 4, {0x08}), s), Status::kOk);
  EXPECT_EQ(s, (SetAxisState{1, 8}));
  EXPECT_EQ(decode(frame(0x027, 2, {0x08}), s), Status::kWrongDlc);
}

// --- round trips -----------------------------------------------------------------------------

template <typename Msg>
void round_trip(const Msg& m) {
  can::Frame f;
  ASSERT_EQ(encode(m, f), Status::kOk);
  Msg back{};
  ASSERT_EQ(decode(f, back), Status::kOk);
  EXPECT_EQ(back, m);
  Message any;
  ASSERT_EQ(decode(f, any), Status::kOk);
}

TEST(OdriveMessages, EveryMessageRoundTrips) {
  for (std::uint8_t node :
       {std::uint8_t{0}, std::uint8_t{1}, std::uint8_t{0x2A}, std::uint8_t{0x3F}}) {
    round_trip(Heartbeat{node, 0xDEADBEEFu, 8, 3, true});
    round_trip(Estop{node});
    round_trip(SetAxisState{node, 0x01020304u});
    round_trip(EncoderEstimates{node, -123.456f, 7.25e-3f});
    round_trip(SetControllerMode{node, 1, 1});
    round_trip(SetInputTorque{node, -3.0e-7f});
    round_trip(ClearErrors{node, 1});
    round_trip(Torques{node, 12.5f, -12.25f});
  }
  // Extremes of float32 survive bit for bit.
  round_trip(SetInputTorque{1, std::numeric_limits<float>::max()});
  round_trip(SetInputTorque{1, std::numeric_limits<float>::denorm_min()});
  round_trip(SetInputTorque{1, -0.0f});
}

TEST(OdriveMessages, TheGenericDecoderFillsTheMatchingMember) {
  can::Frame f;
  ASSERT_EQ(encode(EncoderEstimates{7, 2.0f, 3.0f}, f), Status::kOk);
  Message m;
  ASSERT_EQ(decode(f, m), Status::kOk);
  EXPECT_EQ(m.command(), Command::kGetEncoderEstimates);
  EXPECT_EQ(m.id, (ArbitrationId{7, 0x09}));
  EXPECT_EQ(m.encoder_estimates, (EncoderEstimates{7, 2.0f, 3.0f}));
  EXPECT_EQ(m.heartbeat, Heartbeat{});
}

// --- errors ----------------------------------------------------------------------------------

TEST(OdriveMessages, EncodersRefuseANodeOutOfRangeAndWriteNothing) {
  const can::Frame sentinel = frame(0x123, 3, {1, 2, 3});
  can::Frame f = sentinel;
  EXPECT_EQ(encode(Heartbeat{0x40}, f), Status::kNodeOutOfRange);
  EXPECT_EQ(encode(Estop{0x40}, f), Status::kNodeOutOfRange);
  EXPECT_EQ(encode(SetAxisState{0x40}, f), Status::kNodeOutOfRange);
  EXPECT_EQ(encode(EncoderEstimates{0x40}, f), Status::kNodeOutOfRange);
  EXPECT_EQ(encode(SetControllerMode{0x40}, f), Status::kNodeOutOfRange);
  EXPECT_EQ(encode(SetInputTorque{0x40}, f), Status::kNodeOutOfRange);
  EXPECT_EQ(encode(ClearErrors{0x40}, f), Status::kNodeOutOfRange);
  EXPECT_EQ(encode(Torques{0x40}, f), Status::kNodeOutOfRange);
  EXPECT_EQ(f, sentinel);
}

TEST(OdriveMessages, EncodersRefuseNonFiniteFloats) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const can::Frame sentinel = frame(0x123, 3, {1, 2, 3});
  can::Frame f = sentinel;
  EXPECT_EQ(encode(SetInputTorque{1, nan}, f), Status::kNotFinite);
  EXPECT_EQ(encode(SetInputTorque{1, -inf}, f), Status::kNotFinite);
  EXPECT_EQ(encode(EncoderEstimates{1, inf, 0}, f), Status::kNotFinite);
  EXPECT_EQ(encode(EncoderEstimates{1, 0, nan}, f), Status::kNotFinite);
  EXPECT_EQ(encode(Torques{1, nan, 0}, f), Status::kNotFinite);
  EXPECT_EQ(encode(Torques{1, 0, inf}, f), Status::kNotFinite);
  EXPECT_EQ(f, sentinel);
}

template <typename Msg>
void expect_refused(const can::Frame& f, Status want) {
  const Msg sentinel{0x11};
  Msg out = sentinel;
  EXPECT_EQ(decode(f, out), want) << "id " << f.id << " dlc " << int{f.dlc};
  EXPECT_EQ(out, sentinel);
}

TEST(OdriveMessages, EveryDecoderRefusesAnotherCommand) {
  const can::Frame other = frame(0x020 | 0x1D, 8);  // node 1, command 0x1D
  expect_refused<Heartbeat>(other, Status::kWrongCommand);
  expect_refused<Estop>(other, Status::kWrongCommand);
  expect_refused<SetAxisState>(other, Status::kWrongCommand);
  expect_refused<EncoderEstimates>(other, Status::kWrongCommand);
  expect_refused<SetControllerMode>(other, Status::kWrongCommand);
  expect_refused<SetInputTorque>(other, Status::kWrongCommand);
  expect_refused<ClearErrors>(other, Status::kWrongCommand);
  expect_refused<Torques>(other, Status::kWrongCommand);
}

TEST(OdriveMessages, EveryDecoderRefusesAnIdAboveElevenBits) {
  const can::Frame big = frame(0x800 | 0x01, 8);
  expect_refused<Heartbeat>(big, Status::kIdOutOfRange);
  expect_refused<Estop>(frame(0x802, 0), Status::kIdOutOfRange);
  expect_refused<SetAxisState>(frame(0x807, 8), Status::kIdOutOfRange);
  expect_refused<EncoderEstimates>(frame(0x809, 8), Status::kIdOutOfRange);
  expect_refused<SetControllerMode>(frame(0x80B, 8), Status::kIdOutOfRange);
  expect_refused<SetInputTorque>(frame(0x80E, 8), Status::kIdOutOfRange);
  expect_refused<ClearErrors>(frame(0x818, 1), Status::kIdOutOfRange);
  expect_refused<Torques>(frame(0x81C, 8), Status::kIdOutOfRange);
  Message m;
  EXPECT_EQ(decode(big, m), Status::kIdOutOfRange);
}

TEST(OdriveMessages, EveryDecoderRefusesAWrongDlc) {
  for (std::uint8_t dlc = 0; dlc <= 9; ++dlc) {
    if (dlc != 8) expect_refused<Heartbeat>(frame(0x021, dlc), Status::kWrongDlc);
    if (dlc != 0) expect_refused<Estop>(frame(0x022, dlc), Status::kWrongDlc);
    if (dlc != 4 && dlc != 8) expect_refused<SetAxisState>(frame(0x027, dlc), Status::kWrongDlc);
    if (dlc != 8) expect_refused<EncoderEstimates>(frame(0x029, dlc), Status::kWrongDlc);
    if (dlc != 8) expect_refused<SetControllerMode>(frame(0x02B, dlc), Status::kWrongDlc);
    if (dlc != 4 && dlc != 8) expect_refused<SetInputTorque>(frame(0x02E, dlc), Status::kWrongDlc);
    if (dlc != 1) expect_refused<ClearErrors>(frame(0x038, dlc), Status::kWrongDlc);
    if (dlc != 8) expect_refused<Torques>(frame(0x03C, dlc), Status::kWrongDlc);
  }
}

TEST(OdriveMessages, FloatDecodersRefuseNanAndInfinity) {
  // 0x7FC00000 quiet NaN, 0x7F800000 +inf, 0xFF800000 -inf.
  expect_refused<EncoderEstimates>(frame(0x029, 8, {0x00, 0x00, 0xC0, 0x7F, 0, 0, 0, 0}),
                                   Status::kNotFinite);
  expect_refused<EncoderEstimates>(frame(0x029, 8, {0, 0, 0, 0, 0x00, 0x00, 0x80, 0xFF}),
                                   Status::kNotFinite);
  expect_refused<SetInputTorque>(frame(0x02E, 4, {0x00, 0x00, 0x80, 0x7F}), Status::kNotFinite);
  expect_refused<Torques>(frame(0x03C, 8, {0x00, 0x00, 0xC0, 0x7F, 0, 0, 0, 0}),
                          Status::kNotFinite);
  expect_refused<Torques>(frame(0x03C, 8, {0, 0, 0, 0, 0x00, 0x00, 0x80, 0x7F}),
                          Status::kNotFinite);
}

TEST(OdriveMessages, TheGenericDecoderRefusesAnUnknownCommandAndWritesNothing) {
  Message m;
  m.id = ArbitrationId{9, 9};
  const Message sentinel = m;
  EXPECT_EQ(decode(frame(0x020 | 0x0C, 8), m),
            Status::kUnknownCommand);  // Set_Input_Pos: not spoken here
  EXPECT_EQ(decode(frame(0x021, 3), m), Status::kWrongDlc);
  EXPECT_EQ(m, sentinel);
}

}  // namespace
