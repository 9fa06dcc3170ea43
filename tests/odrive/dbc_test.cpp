// docs/odrive.dbc against the codec (lib/include/minorctl/odrive/messages.hpp): exactly the
// messages minorctl uses for nodes 1..3, each with the codec's id and dlc, signal names as in
// ODrive's own DBC (tools/odrive-cansimple.dbc; 0.6 names from ros_odrive
// odrive_base/include/can_simple_messages.hpp), and every signal read from codec-encoded frames
// (several values, extremes) gives back the encoded value. The reader: tests/support/dbc.hpp.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "minorctl/odrive/messages.hpp"
#include "support/dbc.hpp"

namespace minorctl::odrive {
namespace {

namespace dbc = minorctl::test::dbc;
using dbc::physical;
using dbc::raw;
using dbc::raw_bits;
using dbc::signal;

const std::string kDbcPath = std::string(MINORCTL_SOURCE_DIR) + "/docs/odrive.dbc";
constexpr std::uint8_t kNodes[] = {1, 2, 3};

// The message names of ODrive's DBC (Axis<node>_<name>) and the command each stands for.
struct Expected {
  const char* name;
  Command command;
  std::uint8_t dlc;
  bool from_drive;
};
constexpr Expected kExpected[] = {
    {"Heartbeat", Command::kHeartbeat, kHeartbeatDlc, true},
    {"Estop", Command::kEstop, kEstopDlc, false},
    {"Set_Axis_State", Command::kSetAxisState, kSetAxisStateDlc, false},
    {"Get_Encoder_Estimates", Command::kGetEncoderEstimates, kEncoderEstimatesDlc, true},
    {"Set_Controller_Mode", Command::kSetControllerMode, kSetControllerModeDlc, false},
    {"Set_Input_Torque", Command::kSetInputTorque, kSetInputTorqueDlc, false},
    {"Clear_Errors", Command::kClearErrors, kClearErrorsDlc, false},
    {"Get_Torques", Command::kGetTorques, kTorquesDlc, true},
};

std::string axis(std::uint8_t node) { return "Axis" + std::to_string(node) + "_"; }

// Float values for the float signals: zero of both signs, the extremes, the smallest subnormal,
// values with every mantissa bit in use.
const std::vector<float> kFloats = {0.0f,
                                    -0.0f,
                                    1.5f,
                                    -3.25f,
                                    0.1f,
                                    std::numeric_limits<float>::max(),
                                    std::numeric_limits<float>::lowest(),
                                    std::numeric_limits<float>::min(),
                                    std::numeric_limits<float>::denorm_min(),
                                    -std::numeric_limits<float>::denorm_min(),
                                    16777215.0f};
const std::vector<std::uint32_t> kU32 = {0,           1,           8,          0x80000000u,
                                         0x01000000u, 0xFFFFFFFFu, 0x12345678u};

// A float signal gives back the encoded float bit for bit (so -0 and 0 differ).
void expect_float(const can::Frame& f, const dbc::Signal& s, float v) {
  EXPECT_EQ(s.value_type, dbc::ValueType::kFloat32) << s.name << " must be marked SIG_VALTYPE_ 1";
  EXPECT_EQ(raw_bits(f, s), std::bit_cast<std::uint32_t>(v)) << s.name;
  EXPECT_EQ(physical(f, s), static_cast<double>(v)) << s.name;
}

class OdriveDbc : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = dbc::load(kDbcPath);
    ASSERT_FALSE(db_.messages.empty());
  }
  const dbc::Message& msg(std::uint8_t node, const char* name) const {
    return dbc::message(db_, axis(node) + name);
  }
  dbc::Database db_;
};

TEST_F(OdriveDbc, HoldsExactlyTheMessagesMinorctlUsesForNodes1To3) {
  std::set<std::string> expected;
  for (std::uint8_t n : kNodes) {
    for (const Expected& e : kExpected) expected.insert(axis(n) + e.name);
  }
  std::set<std::string> found;
  for (const auto& [name, m] : db_.messages) found.insert(name);
  EXPECT_EQ(found, expected);
  EXPECT_EQ(db_.nodes,
            (std::vector<std::string>{"Master", "ODrive_Axis1", "ODrive_Axis2", "ODrive_Axis3"}));
}

TEST_F(OdriveDbc, EveryMessageHasTheCodecsIdDlcAndDirection) {
  for (std::uint8_t n : kNodes) {
    for (const Expected& e : kExpected) {
      const dbc::Message& m = msg(n, e.name);
      std::uint32_t id = 0;
      ASSERT_EQ(make_id(n, e.command, id), Status::kOk);
      EXPECT_EQ(m.id, id) << m.name;
      EXPECT_EQ(m.id, (std::uint32_t{n} << 5) | static_cast<std::uint32_t>(e.command))
          << m.name << ": node << 5 | cmd";
      EXPECT_EQ(m.dlc, e.dlc) << m.name;
      EXPECT_EQ(is_drive_to_host(e.command), e.from_drive) << m.name;
      const std::string drive = "ODrive_Axis" + std::to_string(n);
      EXPECT_EQ(m.transmitter, e.from_drive ? drive : "Master") << m.name;
      for (const auto& s : m.signals) {
        EXPECT_EQ(s.receivers, std::vector<std::string>{e.from_drive ? "Master" : drive})
            << m.name << "." << s.name;
      }
    }
  }
}

TEST_F(OdriveDbc, LayoutIsLittleEndianWithoutOverlapsAndScaleOne) {
  for (const auto& [name, m] : db_.messages) {
    EXPECT_EQ(dbc::layout_errors(m), std::vector<std::string>{}) << name;
    for (const auto& s : m.signals) {
      EXPECT_EQ(s.byte_order, dbc::ByteOrder::kIntel)
          << name << "." << s.name << ": CAN Simple is little-endian";
      EXPECT_EQ(s.factor, 1.0) << name << "." << s.name;
      EXPECT_EQ(s.offset, 0.0) << name << "." << s.name;
      if (s.value_type == dbc::ValueType::kInteger) {
        EXPECT_FALSE(s.is_signed) << name << "." << s.name;
        EXPECT_EQ(s.min, 0.0) << name << "." << s.name;
        EXPECT_EQ(s.max, static_cast<double>((std::uint64_t{1} << s.length) - 1))
            << name << "." << s.name;
      }
    }
  }
}

TEST_F(OdriveDbc, HeartbeatMatchesTheCodec) {
  for (std::uint8_t n : kNodes) {
    const dbc::Message& m = msg(n, "Heartbeat");
    for (std::uint32_t err : kU32) {
      for (std::uint8_t state : {axis_state::kUndefined, axis_state::kIdle,
                                 axis_state::kClosedLoopControl, std::uint8_t{0xFF}}) {
        for (bool done : {false, true}) {
          const Heartbeat h{
              n, err, state,
              static_cast<std::uint8_t>(state == 0xFF ? 0xFF : procedure_result::kDisarmed), done};
          can::Frame f{};
          ASSERT_EQ(encode(h, f), Status::kOk);
          EXPECT_EQ(raw(f, signal(m, "Axis_Error")), h.axis_error);
          EXPECT_EQ(raw(f, signal(m, "Axis_State")), h.axis_state);
          EXPECT_EQ(raw(f, signal(m, "Procedure_Result")), h.procedure_result);
          EXPECT_EQ(raw(f, signal(m, "Trajectory_Done_Flag")), done ? 1 : 0);
        }
      }
    }
    EXPECT_EQ(signal(m, "Axis_State").choices.at(axis_state::kClosedLoopControl),
              "CLOSED_LOOP_CONTROL");
    EXPECT_EQ(signal(m, "Axis_State").choices.at(axis_state::kIdle), "IDLE");
    EXPECT_EQ(signal(m, "Procedure_Result").choices.at(procedure_result::kDisarmed), "DISARMED");
  }
}

TEST_F(OdriveDbc, CommandsWithIntegersMatchTheCodec) {
  for (std::uint8_t n : kNodes) {
    const dbc::Message& state = msg(n, "Set_Axis_State");
    const dbc::Message& mode = msg(n, "Set_Controller_Mode");
    const dbc::Message& clear = msg(n, "Clear_Errors");
    for (std::uint32_t v : kU32) {
      can::Frame f{};
      ASSERT_EQ(encode(SetAxisState{n, v}, f), Status::kOk);
      EXPECT_EQ(raw(f, signal(state, "Axis_Requested_State")), v);
      ASSERT_EQ(encode(SetControllerMode{n, v, ~v}, f), Status::kOk);
      EXPECT_EQ(raw(f, signal(mode, "Control_Mode")), v);
      EXPECT_EQ(raw(f, signal(mode, "Input_Mode")), ~v);
      const auto id = static_cast<std::uint8_t>(v);
      ASSERT_EQ(encode(ClearErrors{n, id}, f), Status::kOk);
      EXPECT_EQ(raw(f, signal(clear, "Identify")), id);
    }
    can::Frame f{};
    ASSERT_EQ(encode(Estop{n}, f), Status::kOk);
    EXPECT_TRUE(msg(n, "Estop").signals.empty());
    EXPECT_EQ(signal(state, "Axis_Requested_State").choices.at(axis_state::kClosedLoopControl),
              "CLOSED_LOOP_CONTROL");
    EXPECT_EQ(signal(mode, "Control_Mode").choices.at(control_mode::kTorqueControl),
              "TORQUE_CONTROL");
    EXPECT_EQ(signal(mode, "Input_Mode").choices.at(input_mode::kPassthrough), "PASSTHROUGH");
  }
}

TEST_F(OdriveDbc, FloatSignalsMatchTheCodec) {
  for (std::uint8_t n : kNodes) {
    const dbc::Message& torque = msg(n, "Set_Input_Torque");
    const dbc::Message& enc = msg(n, "Get_Encoder_Estimates");
    const dbc::Message& torques = msg(n, "Get_Torques");
    EXPECT_EQ(signal(torque, "Input_Torque").unit, "Nm");
    EXPECT_EQ(signal(enc, "Pos_Estimate").unit, "rev");
    EXPECT_EQ(signal(enc, "Vel_Estimate").unit, "rev/s");
    for (float a : kFloats) {
      const float b = -a * 0.5f;
      can::Frame f{};
      ASSERT_EQ(encode(SetInputTorque{n, a}, f), Status::kOk);
      expect_float(f, signal(torque, "Input_Torque"), a);
      ASSERT_EQ(encode(EncoderEstimates{n, a, b}, f), Status::kOk);
      expect_float(f, signal(enc, "Pos_Estimate"), a);
      expect_float(f, signal(enc, "Vel_Estimate"), b);
      ASSERT_EQ(encode(Torques{n, b, a}, f), Status::kOk);
      expect_float(f, signal(torques, "Torque_Target"), b);
      expect_float(f, signal(torques, "Torque_Estimate"), a);
    }
  }
}

TEST(OdriveDbcReader, CatchesAFloatSignalWithoutSigValtype) {
  // The float checks above can fail: without SIG_VALTYPE_ the torque 1.5 reads as 0x3FC00000.
  const dbc::Database db = dbc::parse(
      "BO_ 46 Axis1_Set_Input_Torque: 8 Master\n"
      " SG_ Input_Torque : 0|32@1+ (1,0) [0|0] \"Nm\" ODrive_Axis1\n");
  can::Frame f{};
  ASSERT_EQ(encode(SetInputTorque{1, 1.5f}, f), Status::kOk);
  EXPECT_NE(physical(f, signal(dbc::message(db, "Axis1_Set_Input_Torque"), "Input_Torque")), 1.5);
}

}  // namespace
}  // namespace minorctl::odrive
