// docs/mit.dbc against the codec (lib/include/minorctl/mit/codec.hpp): the command of motors
// 1..3 and the reply (dlc 8 CubeMars, dlc 6 Katz: the same message without bytes 6-7) with the
// codec's ids and dlc; every big-endian field read from codec-encoded frames (several values,
// extremes) gives back the raw value the codec packed, and through the DBC's factor and offset
// the physical value of the AK80-9 preset (mit::kAk80_9). The reader: tests/support/dbc.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "minorctl/mit/codec.hpp"
#include "support/dbc.hpp"

namespace minorctl::mit {
namespace {

namespace dbc = minorctl::test::dbc;
using dbc::physical;
using dbc::raw;
using dbc::signal;

const std::string kDbcPath = std::string(MINORCTL_SOURCE_DIR) + "/docs/mit.dbc";
constexpr std::uint8_t kMotors[] = {1, 2, 3};
constexpr Ranges kPreset = kAk80_9;

// The scaling of a field, computed here from the preset (math_ops.c uint_to_float):
// physical = raw * (max - min) / (2^bits - 1) + min.
void expect_scaling(const dbc::Signal& s, double lo, double hi, int bits, const char* unit) {
  const double factor = (hi - lo) / static_cast<double>((1 << bits) - 1);
  EXPECT_EQ(s.length, bits) << s.name;
  EXPECT_FALSE(s.is_signed) << s.name;
  EXPECT_EQ(s.byte_order, dbc::ByteOrder::kMotorola) << s.name << ": MIT fields are big-endian";
  EXPECT_NEAR(s.factor, factor, factor * 1e-12) << s.name;
  EXPECT_EQ(s.offset, lo) << s.name;
  EXPECT_EQ(s.min, lo) << s.name;
  EXPECT_EQ(s.max, hi) << s.name;
  EXPECT_EQ(s.unit, unit) << s.name;
}

// The DBC's physical value against the codec's float one (uint_to_float in float arithmetic:
// a few ulp of the range apart at most).
void expect_physical(const can::Frame& f, const dbc::Signal& s, float codec_value, double range) {
  EXPECT_NEAR(physical(f, s), static_cast<double>(codec_value), range * 1e-6) << s.name;
}

class MitDbc : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = dbc::load(kDbcPath);
    ASSERT_FALSE(db_.messages.empty());
  }
  const dbc::Message& command(std::uint8_t m) const {
    return dbc::message(db_, "Motor" + std::to_string(m) + "_Command");
  }
  const dbc::Message& reply() const { return dbc::message(db_, "Reply"); }
  dbc::Database db_;
};

TEST_F(MitDbc, HoldsExactlyTheCommandsOfMotors1To3AndTheReply) {
  std::set<std::string> found;
  for (const auto& [name, m] : db_.messages) found.insert(name);
  EXPECT_EQ(found,
            (std::set<std::string>{"Motor1_Command", "Motor2_Command", "Motor3_Command", "Reply"}));
  EXPECT_EQ(db_.nodes, (std::vector<std::string>{"Host", "Motor1", "Motor2", "Motor3"}));
}

TEST_F(MitDbc, IdsAndDlcAreTheCodecs) {
  for (std::uint8_t m : kMotors) {
    can::Frame f{};
    ASSERT_EQ(encode_command(m, Command{}, kPreset, f), Status::kOk);
    EXPECT_EQ(command(m).id, f.id);
    EXPECT_EQ(command(m).dlc, f.dlc);
    EXPECT_EQ(command(m).transmitter, "Host");
    ASSERT_EQ(encode_reply(Reply{m, 0, 0, 0, ReplyFormat::kCubeMars, 0, 0, 0}, kPreset,
                           kDefaultMasterId, f),
              Status::kOk);
    EXPECT_EQ(reply().id, f.id);
    EXPECT_EQ(reply().dlc, f.dlc);
  }
}

TEST_F(MitDbc, LayoutHasNoOverlapsAndTheKatzReplyFitsInSixBytes) {
  for (const auto& [name, m] : db_.messages) {
    EXPECT_EQ(dbc::layout_errors(m), std::vector<std::string>{}) << name;
    EXPECT_EQ(dbc::covered_bits(m), 8 * m.dlc) << name << ": every bit is a field";
  }
  for (std::uint8_t m : kMotors) {
    const std::string p = "Motor" + std::to_string(m) + "_";
    for (const char* field : {"Position", "Velocity", "Torque"}) {
      for (int bit : dbc::bit_positions(signal(reply(), p + field)))
        EXPECT_LT(bit, 48) << p << field << " beyond dlc 6";
      EXPECT_EQ(signal(reply(), p + field).multiplexer_value, m);
    }
  }
  EXPECT_TRUE(signal(reply(), "Motor_Id").is_multiplexer);
}

TEST_F(MitDbc, ScalingIsTheAk80_9Preset) {
  for (std::uint8_t m : kMotors) {
    const dbc::Message& c = command(m);
    expect_scaling(signal(c, "P_Des"), -kPreset.p_max_rad, kPreset.p_max_rad, kPositionBits, "rad");
    expect_scaling(signal(c, "V_Des"), -kPreset.v_max_radps, kPreset.v_max_radps, kVelocityBits,
                   "rad/s");
    expect_scaling(signal(c, "Kp"), kKpMin, kPreset.kp_max_Nm_per_rad, kGainBits, "Nm/rad");
    expect_scaling(signal(c, "Kd"), kKdMin, kPreset.kd_max_Nm_s_per_rad, kGainBits, "Nm*s/rad");
    expect_scaling(signal(c, "T_Ff"), -kPreset.t_max_Nm, kPreset.t_max_Nm, kTorqueBits, "Nm");
    const std::string p = "Motor" + std::to_string(m) + "_";
    expect_scaling(signal(reply(), p + "Position"), -kPreset.p_max_rad, kPreset.p_max_rad,
                   kPositionBits, "rad");
    expect_scaling(signal(reply(), p + "Velocity"), -kPreset.v_max_radps, kPreset.v_max_radps,
                   kVelocityBits, "rad/s");
    expect_scaling(signal(reply(), p + "Torque"), -kPreset.t_max_Nm, kPreset.t_max_Nm, kTorqueBits,
                   "Nm");
  }
  // By hand: 25 / 65535 = 3.8147554741741...e-4 rad per step, 36 / 4095 = 8.791208791...e-3 N m.
  EXPECT_NEAR(signal(command(1), "P_Des").factor, 3.81475547417e-4, 1e-15);
  EXPECT_NEAR(signal(command(1), "T_Ff").factor, 8.79120879121e-3, 1e-14);
}

TEST_F(MitDbc, CommandFieldsMatchTheCodec) {
  const RawCommand raws[] = {{0, 0, 0, 0, 0},
                             {0xFFFF, 0xFFF, 0xFFF, 0xFFF, 0xFFF},
                             {0x8000, 0x800, 0x001, 0xFFE, 0x7FF},
                             {0x1234, 0x567, 0x89A, 0xBCD, 0xEF0},
                             {0x7FFF, 0x7FF, 0x7FF, 0x7FF, 0x800}};
  for (std::uint8_t m : kMotors) {
    const dbc::Message& c = command(m);
    for (const RawCommand& r : raws) {
      can::Frame f{};
      ASSERT_EQ(encode_command_raw(m, r, f), Status::kOk);
      EXPECT_EQ(raw(f, signal(c, "P_Des")), r.p);
      EXPECT_EQ(raw(f, signal(c, "V_Des")), r.v);
      EXPECT_EQ(raw(f, signal(c, "Kp")), r.kp);
      EXPECT_EQ(raw(f, signal(c, "Kd")), r.kd);
      EXPECT_EQ(raw(f, signal(c, "T_Ff")), r.t);
      const Command y = to_command(r, kPreset);
      expect_physical(f, signal(c, "P_Des"), y.p_des_rad, 25.0);
      expect_physical(f, signal(c, "V_Des"), y.v_des_radps, 100.0);
      expect_physical(f, signal(c, "Kp"), y.kp_Nm_per_rad, 500.0);
      expect_physical(f, signal(c, "Kd"), y.kd_Nm_s_per_rad, 5.0);
      expect_physical(f, signal(c, "T_Ff"), y.t_ff_Nm, 36.0);
    }
    // A scaled command: the DBC reads back what was asked within one quantisation step, below it
    // (float_to_uint truncates).
    const Command cmds[] = {{1.0f, -2.0f, 10.0f, 0.5f, 3.0f},
                            {-12.5f, 50.0f, 500.0f, 5.0f, -18.0f},
                            {12.5f, -50.0f, 0.0f, 0.0f, 18.0f}};
    for (const Command& x : cmds) {
      can::Frame f{};
      ASSERT_EQ(encode_command(m, x, kPreset, f), Status::kOk);
      const auto within_a_step = [&](const char* name, float asked) {
        const dbc::Signal& s = signal(c, name);
        const double got = physical(f, s);
        EXPECT_LE(got, static_cast<double>(asked) + s.factor * 1e-3) << name;
        EXPECT_GT(got, static_cast<double>(asked) - s.factor * 1.001) << name;
      };
      within_a_step("P_Des", x.p_des_rad);
      within_a_step("V_Des", x.v_des_radps);
      within_a_step("Kp", x.kp_Nm_per_rad);
      within_a_step("Kd", x.kd_Nm_s_per_rad);
      within_a_step("T_Ff", x.t_ff_Nm);
    }
  }
}

TEST_F(MitDbc, SpecialFramesReadAsTheCommentSays) {
  // docs/mit.dbc: every field at its maximum and T_Ff raw 0xFFC / 0xFFD / 0xFFE.
  for (std::uint8_t m : kMotors) {
    for (const auto& [s, t] :
         {std::pair{Special::kEnterMotorMode, 0xFFC}, std::pair{Special::kExitMotorMode, 0xFFD},
          std::pair{Special::kSetZero, 0xFFE}}) {
      can::Frame f{};
      ASSERT_EQ(encode_special(m, s, f), Status::kOk);
      EXPECT_EQ(f.id, command(m).id);
      EXPECT_EQ(raw(f, signal(command(m), "P_Des")), 0xFFFF);
      EXPECT_EQ(raw(f, signal(command(m), "V_Des")), 0xFFF);
      EXPECT_EQ(raw(f, signal(command(m), "Kp")), 0xFFF);
      EXPECT_EQ(raw(f, signal(command(m), "Kd")), 0xFFF);
      EXPECT_EQ(raw(f, signal(command(m), "T_Ff")), t);
    }
  }
}

TEST_F(MitDbc, ReplyFieldsMatchTheCodecInBothFormats) {
  const dbc::Message& r = reply();
  for (std::uint8_t m : kMotors) {
    const std::string p = "Motor" + std::to_string(m) + "_";
    const RawReply raws[] = {{m, 0, 0, 0, ReplyFormat::kCubeMars, 0, 0},
                             {m, 0xFFFF, 0xFFF, 0xFFF, ReplyFormat::kCubeMars, 0xFF, 6},
                             {m, 0x8000, 0x800, 0x7FF, ReplyFormat::kKatz, 0, 0},
                             {m, 0x1234, 0xABC, 0x123, ReplyFormat::kKatz, 0, 0},
                             {m, 0x7FFF, 0x001, 0xFFE, ReplyFormat::kCubeMars, 40, 1}};
    for (const RawReply& y : raws) {
      can::Frame f{};
      ASSERT_EQ(encode_reply_raw(y, kDefaultMasterId, f), Status::kOk);
      EXPECT_EQ(f.dlc, static_cast<std::uint8_t>(y.format));
      EXPECT_EQ(raw(f, signal(r, "Motor_Id")), m);
      EXPECT_EQ(raw(f, signal(r, p + "Position")), y.p);
      EXPECT_EQ(raw(f, signal(r, p + "Velocity")), y.v);
      EXPECT_EQ(raw(f, signal(r, p + "Torque")), y.t);
      const Reply phys = to_reply(y, kPreset);
      expect_physical(f, signal(r, p + "Position"), phys.p_rad, 25.0);
      expect_physical(f, signal(r, p + "Velocity"), phys.v_radps, 100.0);
      expect_physical(f, signal(r, p + "Torque"), phys.t_Nm, 36.0);
      if (y.format == ReplyFormat::kCubeMars) {
        EXPECT_EQ(raw(f, signal(r, p + "Temperature")), phys.temperature_C);
        EXPECT_EQ(raw(f, signal(r, p + "Error_Code")), phys.error_code);
      }
    }
    const auto& choices = signal(r, p + "Error_Code").choices;
    EXPECT_EQ(choices.size(), 7u);
    for (const auto& [code, text] : choices)
      EXPECT_EQ(text, cubemars_error_text(static_cast<std::uint8_t>(code)));
  }
}

}  // namespace
}  // namespace minorctl::mit
