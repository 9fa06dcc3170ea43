// docs/minorctl.dbc against the codec: every PDO of nodes 1..3 is there with the codec's COB-ID and
// DLC, and each signal read from codec-encoded frames with the DBC's start bit, length, byte order
// and signedness gives back the value the codec encoded (the reader: tests/support/dbc.hpp).
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "frame_util.hpp"
#include "minorctl/canopen/pdo.hpp"
#include "run_command.hpp"
#include "support/dbc.hpp"

namespace minorctl::canopen {
namespace {

namespace dbc = minorctl::test::dbc;
using dbc::raw;
using dbc::signal;

// The PDO signals are raw object values: factor 1, offset 0, integers (the parser reads any).
void expect_raw_object_values(const dbc::Message& m) {
  for (const auto& s : m.signals) {
    EXPECT_EQ(s.factor, 1.0) << m.name << "." << s.name
                             << ": the PDO signals are raw object values";
    EXPECT_EQ(s.offset, 0.0) << m.name << "." << s.name;
    EXPECT_EQ(s.value_type, dbc::ValueType::kInteger) << m.name << "." << s.name;
  }
}

template <typename I>
void expect_range(const dbc::Signal& s) {
  EXPECT_EQ(s.is_signed, std::numeric_limits<I>::is_signed) << s.name;
  EXPECT_EQ(s.length, static_cast<int>(8 * sizeof(I))) << s.name;
  EXPECT_EQ(s.min, static_cast<double>(std::numeric_limits<I>::min())) << s.name;
  EXPECT_EQ(s.max, static_cast<double>(std::numeric_limits<I>::max())) << s.name;
}

void expect_layout(const dbc::Message& m) {
  for (const auto& s : m.signals) {
    EXPECT_EQ(s.byte_order, dbc::ByteOrder::kIntel)
        << m.name << "." << s.name << " must be little-endian (@1)";
  }
  EXPECT_EQ(dbc::layout_errors(m), std::vector<std::string>{}) << m.name;
  EXPECT_EQ(dbc::covered_bits(m), 8 * m.dlc) << m.name << ": signals must cover the PDO";
  expect_raw_object_values(m);
}

class Dbc : public ::testing::Test {
 protected:
  void SetUp() override {
    messages_ = dbc::load(test::kSourceDir + "/docs/minorctl.dbc").messages;
    ASSERT_FALSE(messages_.empty()) << "docs/minorctl.dbc has no messages";
  }
  std::map<std::string, dbc::Message> messages_;
};

TEST_F(Dbc, HoldsExactlyThePdosOfNodes1To3) {
  std::set<std::string> expected;
  for (int n = 1; n <= 3; ++n) {
    for (const char* p : {"RPDO1", "TPDO1", "TPDO2"})
      expected.insert(std::string(p) + "_Node" + std::to_string(n));
  }
  std::set<std::string> found;
  for (const auto& [name, m] : messages_) found.insert(name);
  EXPECT_EQ(found, expected);
}

TEST_F(Dbc, Rpdo1MatchesTheCodec) {
  for (std::uint8_t n = 1; n <= 3; ++n) {
    const dbc::Message& m = messages_["RPDO1_Node" + std::to_string(n)];
    EXPECT_EQ(m.transmitter, "Controller");
    const Rpdo1 values[] = {
        {n, 0x000F, 500}, {n, 0x0006, -500}, {n, 0xFFFF, -32768}, {n, 0x8000, 32767}, {n, 0, -1}};
    for (const Rpdo1& v : values) {
      can::Frame f{};
      ASSERT_EQ(encode_rpdo1(v, f), Status::kOk);
      EXPECT_EQ(m.id, f.id);
      EXPECT_EQ(m.dlc, f.dlc);
      EXPECT_EQ(raw(f, signal(m, "Controlword")), v.controlword);
      EXPECT_EQ(raw(f, signal(m, "TargetTorque")), v.target_torque_permille);
    }
    expect_range<std::uint16_t>(signal(m, "Controlword"));
    expect_range<std::int16_t>(signal(m, "TargetTorque"));
    EXPECT_EQ(signal(m, "TargetTorque").unit, "permille");
    expect_layout(m);
  }
}

TEST_F(Dbc, Tpdo1MatchesTheCodec) {
  for (std::uint8_t n = 1; n <= 3; ++n) {
    const dbc::Message& m = messages_["TPDO1_Node" + std::to_string(n)];
    EXPECT_EQ(m.transmitter, "Drive" + std::to_string(n));
    const Tpdo1 values[] = {
        {n, 0x12345678, -2},
        {n, std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::max()},
        {n, -1, 1048576}};
    for (const Tpdo1& v : values) {
      can::Frame f{};
      ASSERT_EQ(encode_tpdo1(v, f), Status::kOk);
      EXPECT_EQ(m.id, f.id);
      EXPECT_EQ(m.dlc, f.dlc);
      EXPECT_EQ(raw(f, signal(m, "PositionActual")), v.position_actual_inc);
      EXPECT_EQ(raw(f, signal(m, "VelocityActual")), v.velocity_actual_inc_per_s);
    }
    expect_range<std::int32_t>(signal(m, "PositionActual"));
    expect_range<std::int32_t>(signal(m, "VelocityActual"));
    expect_layout(m);
  }
}

TEST_F(Dbc, Tpdo2MatchesTheCodec) {
  for (std::uint8_t n = 1; n <= 3; ++n) {
    const dbc::Message& m = messages_["TPDO2_Node" + std::to_string(n)];
    EXPECT_EQ(m.transmitter, "Drive" + std::to_string(n));
    const Tpdo2 values[] = {{n, 0x0627, -1}, {n, 0x0040, 1000}, {n, 0xFFFF, -32768}};
    for (const Tpdo2& v : values) {
      can::Frame f{};
      ASSERT_EQ(encode_tpdo2(v, f), Status::kOk);
      EXPECT_EQ(m.id, f.id);
      EXPECT_EQ(m.dlc, f.dlc);
      EXPECT_EQ(raw(f, signal(m, "Statusword")), v.statusword);
      EXPECT_EQ(raw(f, signal(m, "TorqueActual")), v.torque_actual_permille);
    }
    expect_range<std::uint16_t>(signal(m, "Statusword"));
    expect_range<std::int16_t>(signal(m, "TorqueActual"));
    expect_layout(m);
  }
}

TEST(DbcParser, CatchesAWrongSignedness) {
  // The checks above can fail: a DBC with an unsigned torque reads -1 as 65535.
  const auto msgs = dbc::parse(
      "BO_ 641 TPDO2_Node1: 4 Drive1\n"
      " SG_ Statusword : 0|16@1+ (1,0) [0|65535] \"\" Controller\n"
      " SG_ TorqueActual : 16|16@1+ (1,0) [0|65535] \"permille\" Controller\n");
  can::Frame f{};
  ASSERT_EQ(encode_tpdo2(Tpdo2{1, 0x0627, -1}, f), Status::kOk);
  EXPECT_NE(raw(f, signal(msgs.messages.at("TPDO2_Node1"), "TorqueActual")), -1);
}

}  // namespace
}  // namespace minorctl::canopen
