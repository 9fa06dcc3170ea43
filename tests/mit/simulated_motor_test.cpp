// mit::SimulatedMotor alone, fed frames by hand.
#include <gtest/gtest.h>

#include "minorctl/mit/simulated_motor.hpp"

namespace {

using namespace minorctl;
using namespace minorctl::mit;

can::Frame special(std::uint8_t id, Special s) {
  can::Frame f;
  EXPECT_EQ(encode_special(id, s, f), Status::kOk);
  return f;
}
can::Frame command(std::uint8_t id, const Command& c, const Ranges& r = kAk80_9) {
  can::Frame f;
  EXPECT_EQ(encode_command(id, c, r, f), Status::kOk);
  return f;
}
Reply only_reply(const can::Outbox<>& out, const Ranges& r = kAk80_9, std::uint32_t master = 0) {
  EXPECT_EQ(out.size(), 1u);
  Reply y;
  EXPECT_EQ(decode_reply(out[0], master, r, y), Status::kOk);
  return y;
}

TEST(MitSimulatedMotor, AnswersEveryFrameInRestModeLikeTheKatzFirmware) {
  SimulatedMotor m(SimulatedMotorConfig{});
  can::Outbox<> out;
  m.set_state(1.0f, 0.0f);
  EXPECT_EQ(m.on_frame(special(1, Special::kExitMotorMode), 0, out), bus::RxVerdict::kUsed);
  EXPECT_EQ(m.mode(), MotorMode::kRest);
  const Reply y = only_reply(out);
  EXPECT_EQ(y.motor_id, 1);
  EXPECT_NEAR(y.p_rad, 1.0f, 25.0 / 65535);
  EXPECT_EQ(m.applied_torque_Nm(0, 0), 0.0f);
}

TEST(MitSimulatedMotor, IsSilentInRestModeWhenConfiguredSo) {
  SimulatedMotorConfig cfg;
  cfg.reply_in_rest_mode = false;
  cfg.lockstep = false;
  SimulatedMotor m(cfg);
  can::Outbox<> out;
  m.on_frame(command(1, Command{}), 0, out);
  EXPECT_EQ(out.size(), 0u);
  m.on_frame(special(1, Special::kEnterMotorMode), 0, out);
  EXPECT_EQ(out.size(), 0u);  // answered before acting: still in rest mode then
  m.on_frame(command(1, Command{}), 10, out);
  EXPECT_EQ(out.size(), 1u);
}

TEST(MitSimulatedMotor, ReplaysTheCommandStoredInRestModeOnEnteringMotorMode) {
  SimulatedMotor m(SimulatedMotorConfig{});
  can::Outbox<> out;
  m.on_frame(command(1, Command{0, 0, 0, 0, 5.0f}), 0, out);
  EXPECT_EQ(m.applied_torque_Nm(0, 0), 0.0f);  // rest mode
  m.on_frame(special(1, Special::kEnterMotorMode), 10, out);
  EXPECT_EQ(m.mode(), MotorMode::kMotor);
  EXPECT_NEAR(m.applied_torque_Nm(0, 0), 5.0f, 36.0 / 4095);  // the old command, now applied
}

TEST(MitSimulatedMotor, AppliesTheImpedanceLawClampedToTmax) {
  SimulatedMotor m(SimulatedMotorConfig{});
  can::Outbox<> out;
  m.on_frame(special(1, Special::kEnterMotorMode), 0, out);
  m.on_frame(command(1, Command{1.0f, 2.0f, 10.0f, 0.5f, 1.0f}), 10, out);
  const Command c = m.command();  // the decoded (quantised) command
  const float p = 0.25f, v = -1.0f;
  const float expected =
      c.kp_Nm_per_rad * (c.p_des_rad - p) + c.kd_Nm_s_per_rad * (c.v_des_radps - v) + c.t_ff_Nm;
  // Quantisation: kp loses up to 500 / 4095 = 0.12 (x 0.75 rad), the others less.
  EXPECT_NEAR(expected, 10.0f * 0.75f + 0.5f * 3.0f + 1.0f, 0.2);
  EXPECT_FLOAT_EQ(m.applied_torque_Nm(p, v), expected);
  EXPECT_FLOAT_EQ(m.applied_torque_Nm(-12.0f, 0), 18.0f);  // 10 * 13 + ... beyond 18 N m
  EXPECT_FLOAT_EQ(m.applied_torque_Nm(12.0f, 40.0f), -18.0f);
}

TEST(MitSimulatedMotor, LockstepHoldsTheReplyUntilTheFeedback) {
  SimulatedMotor m(SimulatedMotorConfig{});
  can::Outbox<> out;
  m.on_frame(special(1, Special::kEnterMotorMode), 0, out);
  EXPECT_EQ(out.size(), 1u);  // special frames: at once
  out.clear();
  m.on_frame(command(1, Command{0, 0, 0, 0, 2.0f}), 10, out);
  EXPECT_EQ(out.size(), 0u);
  EXPECT_TRUE(m.has_pending_command());
  m.send_feedback(0.5f, -3.0f, out);
  EXPECT_FALSE(m.has_pending_command());
  const Reply y = only_reply(out);
  EXPECT_NEAR(y.p_rad, 0.5f, 25.0 / 65535);
  EXPECT_NEAR(y.v_radps, -3.0f, 100.0 / 4095);
  EXPECT_NEAR(y.t_Nm, 2.0f, 2 * 36.0 / 4095);
}

TEST(MitSimulatedMotor, GoesLimpAfterTheCommandTimeoutButStaysInMotorMode) {
  SimulatedMotorConfig cfg;
  cfg.command_timeout_us = 1000;
  SimulatedMotor m(cfg);
  can::Outbox<> out;
  m.on_frame(special(1, Special::kEnterMotorMode), 0, out);
  m.on_frame(command(1, Command{0, 0, 0, 1.0f, 3.0f}), 100, out);
  m.tick(1099);
  EXPECT_FALSE(m.limp());
  EXPECT_GT(m.applied_torque_Nm(0, 0), 2.9f);
  m.on_frame(special(1, Special::kSetZero), 1050,
             out);  // a special frame does not feed the timeout
  m.tick(1100);
  EXPECT_TRUE(m.limp());
  EXPECT_EQ(m.mode(), MotorMode::kMotor);
  EXPECT_EQ(m.applied_torque_Nm(1.0f, 5.0f), 0.0f);
  EXPECT_EQ(m.timeouts(), 1u);
  m.on_frame(command(1, Command{0, 0, 0, 0, 1.0f}), 1200, out);
  EXPECT_FALSE(m.limp());
  EXPECT_GT(m.applied_torque_Nm(0, 0), 0.9f);
}

TEST(MitSimulatedMotor, ExitGoesToRestWithZeroTorqueAndZeroedCommands) {
  SimulatedMotor m(SimulatedMotorConfig{});
  can::Outbox<> out;
  m.on_frame(special(1, Special::kEnterMotorMode), 0, out);
  m.on_frame(command(1, Command{0, 0, 0, 0, 3.0f}), 10, out);
  m.on_frame(special(1, Special::kExitMotorMode), 20, out);
  EXPECT_EQ(m.mode(), MotorMode::kRest);
  EXPECT_EQ(m.command(), Command{});
  m.on_frame(special(1, Special::kEnterMotorMode), 30, out);
  EXPECT_EQ(m.applied_torque_Nm(0, 0), 0.0f);  // nothing to replay
}

TEST(MitSimulatedMotor, SetsZeroOnlyInRestMode) {
  SimulatedMotor m(SimulatedMotorConfig{});
  can::Outbox<> out;
  m.set_state(2.0f, 0.0f);
  EXPECT_EQ(m.on_frame(special(1, Special::kSetZero), 0, out), bus::RxVerdict::kUsed);
  EXPECT_FLOAT_EQ(m.zero_offset_rad(), 2.0f);
  out.clear();
  m.send_feedback(2.5f, 0.0f, out);
  EXPECT_NEAR(only_reply(out).p_rad, 0.5f, 25.0 / 65535);
  m.on_frame(special(1, Special::kEnterMotorMode), 10, out);
  EXPECT_EQ(m.on_frame(special(1, Special::kSetZero), 20, out), bus::RxVerdict::kUnexpected);
  EXPECT_FLOAT_EQ(m.zero_offset_rad(), 2.0f);
  EXPECT_EQ(m.unexpected_frames(), 1u);
}

// The firmware packs float_to_uint unclamped and keeps the low 16 (12) bits: 13 rad on +-12.5 is
// (25.5 * 65535 / 25) = 66845 -> 66845 - 65536 = 1309, read as 1309 * 25 / 65535 - 12.5 = -12.0006.
// 55 rad/s on +-50: (105 * 4095 / 100) = 4299 -> 4299 - 4096 = 203, read as 203 * 100 / 4095 - 50 = -45.04.
TEST(MitSimulatedMotor, ReportsValuesBeyondTheRangeWrapped) {
  SimulatedMotor m(SimulatedMotorConfig{});
  can::Outbox<> out;
  m.send_feedback(13.0f, 55.0f, out);
  const Reply y = only_reply(out);
  EXPECT_NEAR(y.p_rad, 1309.0 * 25.0 / 65535.0 - 12.5, 1e-4);
  EXPECT_NEAR(y.v_radps, 203.0 * 100.0 / 4095.0 - 50.0, 1e-4);
  out.clear();
  // -13 rad: (-0.5 * 65535 / 25) = -1310.7 -> -1310 -> 65536 - 1310 = 64226: +11.9998 rad.
  m.send_feedback(-13.0f, 0.0f, out);
  EXPECT_NEAR(only_reply(out).p_rad, 64226.0 * 25.0 / 65535.0 - 12.5, 1e-4);
}

TEST(MitSimulatedMotor, SendsTheConfiguredReplyFormat) {
  SimulatedMotorConfig cfg;
  cfg.reply_format = ReplyFormat::kCubeMars;
  cfg.temperature_C = 41;
  cfg.motor_id = 7;
  cfg.master_id = 0x20;
  SimulatedMotor m(cfg);
  m.set_error_code(3);
  can::Outbox<> out;
  m.send_feedback(0, 0, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].dlc, 8);
  EXPECT_EQ(out[0].id, 0x20u);
  const Reply y = only_reply(out, kAk80_9, 0x20);
  EXPECT_EQ(y.temperature_C, 41);
  EXPECT_EQ(y.error_code, 3);
  cfg.reply_format = ReplyFormat::kKatzBusVoltage;
  SimulatedMotor k(cfg);
  out.clear();
  k.send_feedback(0, 0, out);
  EXPECT_EQ(out[0].dlc, 7);
  EXPECT_EQ(out[0].data[6], 153);  // 24 V: 24 * 255 / 40 = 153
}

TEST(MitSimulatedMotor, CountsMalformedFramesAndIgnoresOthers) {
  SimulatedMotor m(SimulatedMotorConfig{});
  can::Outbox<> out;
  can::Frame f = command(1, Command{});
  f.dlc = 6;
  EXPECT_EQ(m.on_frame(f, 0, out), bus::RxVerdict::kMalformed);
  EXPECT_EQ(m.on_frame(command(2, Command{}), 0, out), bus::RxVerdict::kNotForMe);
  EXPECT_EQ(m.malformed_frames(), 1u);
  EXPECT_EQ(out.size(), 0u);
  EXPECT_EQ(m.commands_received(), 0u);
}

TEST(MitSimulatedMotor, SilentMotorSendsNothing) {
  SimulatedMotor m(SimulatedMotorConfig{});
  m.set_silent(true);
  can::Outbox<> out;
  m.on_frame(special(1, Special::kEnterMotorMode), 0, out);
  m.send_feedback(0, 0, out);
  EXPECT_EQ(out.size(), 0u);
  EXPECT_EQ(m.mode(), MotorMode::kMotor);
}

}  // namespace
