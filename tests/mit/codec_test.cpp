// mit/codec.hpp: golden frames from the firmware's formulas, round trips, every decoder error.
// Source of the formulas: bgkatz/motorcontrol (commit 3586419) Core/Src/math_ops.c
//   float_to_uint(x, min, max, bits) = (int)((x - min) * (2^bits - 1) / (max - min))
//   uint_to_float(n, min, max, bits) = n * (max - min) / (2^bits - 1) + min
// and Core/Src/can.c (unpack_cmd, pack_reply) for the byte layout. Expected bytes are computed by
// hand in the comments beside each test.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "minorctl/mit/codec.hpp"

namespace {

using namespace minorctl;
using namespace minorctl::mit;

can::Frame frame(std::uint32_t id, std::uint8_t dlc, can::Payload d) {
  return can::Frame{id, dlc, d};
}

TEST(MitCodec, FloatToUintTruncatesAndDoesNotClamp) {
  // (0 + 12.5) * 65535 / 25 = 32767.5 -> 32767
  EXPECT_EQ(float_to_uint(0.0f, -12.5f, 12.5f, 16), 32767);
  EXPECT_EQ(float_to_uint(-12.5f, -12.5f, 12.5f, 16), 0);
  EXPECT_EQ(float_to_uint(12.5f, -12.5f, 12.5f, 16), 65535);
  // beyond max: (13 + 12.5) * 65535 / 25 = 66845.7 -> 66845 (not clamped to 65535)
  EXPECT_EQ(float_to_uint(13.0f, -12.5f, 12.5f, 16), 66845);
  // below min: (-12.6 + 12.5) * 65535 / 25 = -262.14 -> -262 (truncation toward zero)
  EXPECT_EQ(float_to_uint(-12.6f, -12.5f, 12.5f, 16), -262);
  // just below min: -0.26 truncates to 0, not -1
  EXPECT_EQ(float_to_uint(-12.5001f, -12.5f, 12.5f, 16), 0);
  // (1 + 0) * 4095 / 5 = 819
  EXPECT_EQ(float_to_uint(1.0f, 0.0f, 5.0f, 12), 819);
  // where the firmware's cast is undefined: saturation, NaN -> 0
  EXPECT_EQ(float_to_uint(1e30f, -1.0f, 1.0f, 16), 2147483647);
  EXPECT_EQ(float_to_uint(-1e30f, -1.0f, 1.0f, 16), -2147483647 - 1);
  EXPECT_EQ(float_to_uint(std::numeric_limits<float>::quiet_NaN(), -1.0f, 1.0f, 16), 0);
  EXPECT_EQ(float_to_uint(0.5f, -1.0f, 1.0f, 0), 0);
}

TEST(MitCodec, UintToFloatFollowsTheFirmwareFormula) {
  EXPECT_FLOAT_EQ(uint_to_float(0, -12.5f, 12.5f, 16), -12.5f);
  EXPECT_FLOAT_EQ(uint_to_float(65535, -12.5f, 12.5f, 16), 12.5f);
  // 2047 * 100 / 4095 - 50 = -0.012210
  EXPECT_NEAR(uint_to_float(2047, -50.0f, 50.0f, 12), -0.0122100122, 1e-5);
  EXPECT_FLOAT_EQ(uint_to_float(819, 0.0f, 500.0f, 12), 100.0f);  // 819 * 500 / 4095 = 100
}

// The zero command for the AK80-9: p (12.5 * 65535 / 25 = 32767.5) -> 0x7FFF, v (50 * 4095 / 100
// = 2047.5) -> 0x7FF, kp 0, kd 0, t (18 * 4095 / 36 = 2047.5) -> 0x7FF:
// 7F FF | 7F F0 | 00 | 00 | 07 FF.
TEST(MitCodec, EncodesTheZeroCommandAsTheFirmwareReadsIt) {
  can::Frame f;
  ASSERT_EQ(encode_command(3, Command{}, kAk80_9, f), Status::kOk);
  EXPECT_EQ(f, frame(3, 8, {0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x07, 0xFF}));
}

// p = 1: 13.5 * 65535 / 25 = 35388.9 -> 35388 = 0x8A3C; v = -10: 40 * 4095 / 100 = 1638 = 0x666;
// kp = 100: 100 * 4095 / 500 = 819 = 0x333; kd = 1: 4095 / 5 = 819 = 0x333;
// t = 5: 23 * 4095 / 36 = 2616.25 -> 2616 = 0xA38.
// Bytes: [8A][3C] [66][6|3] [33] [33][3|A] [38].
TEST(MitCodec, EncodesAGoldenCommand) {
  can::Frame f;
  ASSERT_EQ(encode_command(0x7F, Command{1.0f, -10.0f, 100.0f, 1.0f, 5.0f}, kAk80_9, f),
            Status::kOk);
  EXPECT_EQ(f, frame(0x7F, 8, {0x8A, 0x3C, 0x66, 0x63, 0x33, 0x33, 0x3A, 0x38}));
  RawCommand raw;
  ASSERT_EQ(decode_command_raw(f, 0x7F, raw), Status::kOk);
  EXPECT_EQ(raw, (RawCommand{0x8A3C, 0x666, 0x333, 0x333, 0xA38}));
  Command c;
  ASSERT_EQ(decode_command(f, 0x7F, kAk80_9, c), Status::kOk);
  EXPECT_NEAR(c.p_des_rad, 35388.0 * 25.0 / 65535.0 - 12.5, 1e-5);
  EXPECT_NEAR(c.v_des_radps, -10.0, 1e-5);
  EXPECT_NEAR(c.kp_Nm_per_rad, 100.0, 1e-4);
  EXPECT_NEAR(c.kd_Nm_s_per_rad, 1.0, 1e-6);
  EXPECT_NEAR(c.t_ff_Nm, 2616.0 * 36.0 / 4095.0 - 18.0, 1e-5);
}

// Katz reply (Core/Src/can.c pack_reply): [id][p 15:8][p 7:0][v 11:4][v 3:0 | t 11:8][t 7:0].
// Motor 1, p 0x8A3C, v 0x666, t 0xA38 -> 01 8A 3C 66 6A 38.
TEST(MitCodec, DecodesAGoldenKatzReply) {
  const can::Frame f = frame(0, 6, {0x01, 0x8A, 0x3C, 0x66, 0x6A, 0x38});
  RawReply raw;
  ASSERT_EQ(decode_reply_raw(f, 0, raw), Status::kOk);
  EXPECT_EQ(raw, (RawReply{1, 0x8A3C, 0x666, 0xA38, ReplyFormat::kKatz, 0, 0}));
  Reply y;
  ASSERT_EQ(decode_reply(f, 0, kAk80_9, y), Status::kOk);
  EXPECT_EQ(y.motor_id, 1);
  EXPECT_NEAR(y.p_rad, 35388.0 * 25.0 / 65535.0 - 12.5, 1e-5);   // 0.99966
  EXPECT_NEAR(y.v_radps, 1638.0 * 100.0 / 4095.0 - 50.0, 1e-5);  // -10
  EXPECT_NEAR(y.t_Nm, 2616.0 * 36.0 / 4095.0 - 18.0, 1e-5);      // 4.9978
  can::Frame again;
  ASSERT_EQ(encode_reply_raw(raw, 0, again), Status::kOk);
  EXPECT_EQ(again, f);
}

// CubeMars 8-byte reply: the Katz 6 bytes + temperature (deg C) + error code
// (neurobionics/TMotorCANControl mit_can.py parse_MIT_message). Zero state of an AK70-10 at 31 C
// with error 2 (over current): p 0x7FFF, v 0x7FF, t (25 * 4095 / 50 = 2047.5) 0x7FF:
// 05 7F FF 7F F7 FF 1F 02.
TEST(MitCodec, EncodesAGoldenCubeMarsReply) {
  Reply y;
  y.motor_id = 5;
  y.format = ReplyFormat::kCubeMars;
  y.temperature_C = 31;
  y.error_code = 2;
  can::Frame f;
  ASSERT_EQ(encode_reply(y, kAk70_10, 0x10, f), Status::kOk);
  EXPECT_EQ(f, frame(0x10, 8, {0x05, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF, 0x1F, 0x02}));
  Reply back;
  ASSERT_EQ(decode_reply(f, 0x10, kAk70_10, back), Status::kOk);
  EXPECT_EQ(back.temperature_C, 31);
  EXPECT_EQ(back.error_code, 2);
  EXPECT_STREQ(cubemars_error_text(back.error_code), "over current");
}

// Katz firmware at commit 3586419 sends 7 bytes: + bus voltage, float_to_uint(vb, 0, 40, 8).
// 24 V: 24 * 255 / 40 = 153 = 0x99.
TEST(MitCodec, DecodesTheKatzReplyWithBusVoltage) {
  const can::Frame f = frame(0, 7, {0x02, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF, 0x99});
  Reply y;
  ASSERT_EQ(decode_reply(f, 0, kAk80_9, y), Status::kOk);
  EXPECT_EQ(y.format, ReplyFormat::kKatzBusVoltage);
  EXPECT_NEAR(y.bus_voltage_V, 153.0 * 40.0 / 255.0, 1e-5);
  y.bus_voltage_V = 24.0f;
  can::Frame again;
  ASSERT_EQ(encode_reply(y, kAk80_9, 0, again), Status::kOk);
  EXPECT_EQ(again.data[6], 0x99);
}

TEST(MitCodec, SpecialFramesAreTheDocumentedBytes) {
  const std::pair<Special, std::uint8_t> cases[] = {
      {Special::kEnterMotorMode, 0xFC}, {Special::kExitMotorMode, 0xFD}, {Special::kSetZero, 0xFE}};
  for (const auto& [s, last] : cases) {
    can::Frame f;
    ASSERT_EQ(encode_special(9, s, f), Status::kOk);
    EXPECT_EQ(f, frame(9, 8, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, last}));
    Special back{};
    ASSERT_EQ(decode_special(f, 9, back), Status::kOk);
    EXPECT_EQ(back, s);
    Command c;
    EXPECT_EQ(decode_command(f, 9, kAk80_9, c), Status::kSpecialFrame);
  }
}

TEST(MitCodec, SpecialDecoderErrors) {
  Special s = Special::kSetZero;
  EXPECT_EQ(decode_special(frame(9, 8, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFC}), 8, s),
            Status::kWrongId);
  EXPECT_EQ(decode_special(frame(9, 7, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFC}), 9, s),
            Status::kWrongDlc);
  EXPECT_EQ(decode_special(frame(9, 8, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}), 9, s),
            Status::kNotSpecial);
  EXPECT_EQ(decode_special(frame(9, 8, {0xFF, 0xFF, 0xFF, 0xFE, 0xFF, 0xFF, 0xFF, 0xFC}), 9, s),
            Status::kNotSpecial);
  EXPECT_EQ(s, Special::kSetZero);
  can::Frame f{};
  EXPECT_EQ(encode_special(0, Special::kSetZero, f), Status::kWrongId);
  EXPECT_EQ(encode_special(0x80, Special::kSetZero, f), Status::kWrongId);
  EXPECT_EQ(encode_special(1, static_cast<Special>(0x12), f), Status::kNotSpecial);
  EXPECT_EQ(f, can::Frame{});
}

TEST(MitCodec, CommandDecoderErrorsWriteNothing) {
  const Command sentinel{1, 2, 3, 4, 5};
  Command c = sentinel;
  const can::Frame ok = frame(3, 8, {0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x07, 0xFF});
  EXPECT_EQ(decode_command(ok, 4, kAk80_9, c), Status::kWrongId);
  EXPECT_EQ(decode_command(ok, 0, kAk80_9, c), Status::kWrongId);
  can::Frame short_frame = ok;
  short_frame.dlc = 7;
  EXPECT_EQ(decode_command(short_frame, 3, kAk80_9, c), Status::kWrongDlc);
  EXPECT_EQ(decode_command(ok, 3, Ranges{0.0f, 1, 1, 1, 1}, c), Status::kBadRanges);
  EXPECT_EQ(c, sentinel);
}

TEST(MitCodec, CommandEncoderErrorsWriteNothing) {
  can::Frame f{};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(encode_command(0, Command{}, kAk80_9, f), Status::kWrongId);
  EXPECT_EQ(encode_command(0x80, Command{}, kAk80_9, f), Status::kWrongId);
  EXPECT_EQ(encode_command(1, Command{nan, 0, 0, 0, 0}, kAk80_9, f), Status::kNotFinite);
  EXPECT_EQ(encode_command(1, Command{0, 0, 0, 0, inf}, kAk80_9, f), Status::kNotFinite);
  EXPECT_EQ(encode_command(1, Command{0, 0, 0, 0, 18.01f}, kAk80_9, f), Status::kOutOfRange);
  EXPECT_EQ(encode_command(1, Command{0, 0, -0.1f, 0, 0}, kAk80_9, f), Status::kOutOfRange);
  EXPECT_EQ(encode_command(1, Command{}, Ranges{12.5f, 50, -1, 500, 5}, f), Status::kBadRanges);
  EXPECT_EQ(encode_command_raw(1, RawCommand{0, 0x1000, 0, 0, 0}, f), Status::kOutOfRange);
  // All fields at their maximum with t = 0xFFC reads as "enter motor mode": refused.
  EXPECT_EQ(encode_command_raw(1, RawCommand{0xFFFF, 0xFFF, 0xFFF, 0xFFF, 0xFFC}, f),
            Status::kReservedPattern);
  // t = -18 + 4092.4 * 36 / 4095 = 17.97802 quantises to 0xFFC.
  EXPECT_EQ(encode_command(1, Command{12.5f, 50.0f, 500.0f, 5.0f, 17.97802f}, kAk80_9, f),
            Status::kReservedPattern);
  EXPECT_EQ(f, can::Frame{});
  // 0xFFF in t is not special: accepted.
  EXPECT_EQ(encode_command(1, Command{12.5f, 50.0f, 500.0f, 5.0f, 18.0f}, kAk80_9, f), Status::kOk);
  EXPECT_EQ(f, frame(1, 8, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
}

TEST(MitCodec, ClampsEachFieldAndSaysWhich) {
  Command out;
  std::uint8_t mask = 0xFF;
  ASSERT_EQ(clamp_command(Command{13.0f, -60.0f, 600.0f, -1.0f, 20.0f}, kAk80_9, out, mask),
            Status::kOk);
  EXPECT_EQ(mask, 0x1F);  // kP | kV | kKp | kKd | kT
  EXPECT_EQ(out, (Command{12.5f, -50.0f, 500.0f, 0.0f, 18.0f}));
  ASSERT_EQ(clamp_command(Command{1.0f, 2.0f, 3.0f, 4.0f, -18.5f}, kAk80_9, out, mask),
            Status::kOk);
  EXPECT_EQ(mask, clamp_bit::kT);
  EXPECT_EQ(out, (Command{1.0f, 2.0f, 3.0f, 4.0f, -18.0f}));
  ASSERT_EQ(clamp_command(Command{1.0f, 2.0f, 3.0f, 4.0f, 5.0f}, kAk80_9, out, mask), Status::kOk);
  EXPECT_EQ(mask, 0);
  const Command before = out;
  EXPECT_EQ(clamp_command(Command{0, std::numeric_limits<float>::quiet_NaN(), 0, 0, 0}, kAk80_9,
                          out, mask),
            Status::kNotFinite);
  EXPECT_EQ(clamp_command(Command{}, Ranges{1, 1, 1, 1, 0}, out, mask), Status::kBadRanges);
  EXPECT_EQ(out, before);
  EXPECT_EQ(mask, 0);
}

TEST(MitCodec, ReplyDecoderErrorsWriteNothing) {
  const Reply sentinel{7, 1, 2, 3, ReplyFormat::kCubeMars, 4, 5, 6};
  Reply y = sentinel;
  const can::Payload d{0x01, 0x8A, 0x3C, 0x66, 0x6A, 0x38, 0, 0};
  EXPECT_EQ(decode_reply(frame(1, 6, d), 0, kAk80_9, y), Status::kWrongId);  // not the master id
  EXPECT_EQ(decode_reply(frame(0x800, 6, d), 0x800, kAk80_9, y),
            Status::kWrongId);  // not an 11-bit id
  for (const int dlc : {0, 1, 5})
    EXPECT_EQ(decode_reply(frame(0, static_cast<std::uint8_t>(dlc), d), 0, kAk80_9, y),
              Status::kWrongDlc);
  EXPECT_EQ(decode_reply(frame(0, 9, d), 0, kAk80_9, y), Status::kWrongDlc);
  can::Payload bad_id = d;
  bad_id[0] = 0x00;
  EXPECT_EQ(decode_reply(frame(0, 6, bad_id), 0, kAk80_9, y), Status::kWrongId);
  bad_id[0] = 0x80;
  EXPECT_EQ(decode_reply(frame(0, 6, bad_id), 0, kAk80_9, y), Status::kWrongId);
  EXPECT_EQ(decode_reply(frame(0, 6, d), 0,
                         Ranges{1, 1, std::numeric_limits<float>::quiet_NaN(), 1, 1}, y),
            Status::kBadRanges);
  EXPECT_EQ(y, sentinel);
}

TEST(MitCodec, ReplyEncoderErrorsWriteNothing) {
  can::Frame f{};
  Reply y;
  y.motor_id = 1;
  EXPECT_EQ(encode_reply(y, kAk80_9, 0x800, f), Status::kWrongId);
  y.motor_id = 0;
  EXPECT_EQ(encode_reply(y, kAk80_9, 0, f), Status::kWrongId);
  y.motor_id = 1;
  y.p_rad = 12.6f;
  EXPECT_EQ(encode_reply(y, kAk80_9, 0, f), Status::kOutOfRange);
  y.p_rad = std::numeric_limits<float>::infinity();
  EXPECT_EQ(encode_reply(y, kAk80_9, 0, f), Status::kNotFinite);
  y.p_rad = 0;
  y.format = static_cast<ReplyFormat>(5);
  EXPECT_EQ(encode_reply(y, kAk80_9, 0, f), Status::kWrongDlc);
  EXPECT_EQ(encode_reply_raw(RawReply{1, 0, 0x1000, 0, ReplyFormat::kKatz, 0, 0}, 0, f),
            Status::kOutOfRange);
  EXPECT_EQ(f, can::Frame{});
}

// Round trips within one quantisation step: truncation puts the decoded value at most
// (max - min) / (2^bits - 1) below the original, never above it (plus float rounding).
TEST(MitCodec, RoundTripsWithinOneQuantisationStep) {
  const Ranges r = kAk70_10;
  const double step_p = 25.0 / 65535.0, step_v = 100.0 / 4095.0, step_kp = 500.0 / 4095.0,
               step_kd = 5.0 / 4095.0, step_t = 50.0 / 4095.0;
  auto within = [](double x, double back, double step) {
    return back <= x + 1e-3 * step && x - back <= step * 1.001;
  };
  for (int i = 0; i <= 1000; ++i) {
    const double a = i / 1000.0;  // 0..1
    const Command c{static_cast<float>(-12.5 + 25.0 * a), static_cast<float>(50.0 - 100.0 * a),
                    static_cast<float>(500.0 * a), static_cast<float>(5.0 * (1.0 - a)),
                    static_cast<float>(-25.0 + 50.0 * a * a)};
    can::Frame f;
    const Status s = encode_command(42, c, r, f);
    if (s == Status::kReservedPattern) continue;
    ASSERT_EQ(s, Status::kOk) << i;
    Command back;
    ASSERT_EQ(decode_command(f, 42, r, back), Status::kOk);
    EXPECT_TRUE(within(c.p_des_rad, back.p_des_rad, step_p))
        << i << " " << c.p_des_rad << " " << back.p_des_rad;
    EXPECT_TRUE(within(c.v_des_radps, back.v_des_radps, step_v)) << i;
    EXPECT_TRUE(within(c.kp_Nm_per_rad, back.kp_Nm_per_rad, step_kp)) << i;
    EXPECT_TRUE(within(c.kd_Nm_s_per_rad, back.kd_Nm_s_per_rad, step_kd)) << i;
    EXPECT_TRUE(within(c.t_ff_Nm, back.t_ff_Nm, step_t)) << i;
    Reply y;
    y.motor_id = 42;
    y.p_rad = c.p_des_rad;
    y.v_radps = c.v_des_radps;
    y.t_Nm = c.t_ff_Nm;
    ASSERT_EQ(encode_reply(y, r, 0, f), Status::kOk);
    Reply yb;
    ASSERT_EQ(decode_reply(f, 0, r, yb), Status::kOk);
    EXPECT_TRUE(within(y.p_rad, yb.p_rad, step_p)) << i;
    EXPECT_TRUE(within(y.v_radps, yb.v_radps, step_v)) << i;
    EXPECT_TRUE(within(y.t_Nm, yb.t_Nm, step_t)) << i;
  }
}

TEST(MitCodec, RawCommandsRoundTripExactly) {
  for (std::uint32_t k = 0; k < 4096; k += 7) {
    const RawCommand c{static_cast<std::uint16_t>(k * 16 + 3), static_cast<std::uint16_t>(k),
                       static_cast<std::uint16_t>(4095 - k),
                       static_cast<std::uint16_t>((k * 5) & 0xFFF),
                       static_cast<std::uint16_t>((k * 11) & 0xFFF)};
    can::Frame f;
    if (encode_command_raw(5, c, f) != Status::kOk) continue;
    RawCommand back;
    ASSERT_EQ(decode_command_raw(f, 5, back), Status::kOk);
    EXPECT_EQ(back, c);
  }
}

TEST(MitCodec, StatusHasWords) {
  EXPECT_STREQ(to_string(Status::kWrongDlc), "wrong dlc");
  EXPECT_STREQ(to_string(Status::kReservedPattern), "command would read as a special frame");
}

}  // namespace
