// docs/minorctl.dbc against the codec: every PDO of nodes 1..3 is there with the codec's COB-ID and
// DLC, and each signal read from codec-encoded frames with the DBC's start bit, length, byte order
// and signedness gives back the value the codec encoded.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "frame_util.hpp"
#include "minorctl/canopen/pdo.hpp"
#include "run_command.hpp"

namespace minorctl::canopen {
namespace {

struct DbcSignal {
  std::string name;
  int start_bit = 0;
  int length = 0;
  bool little_endian = false;
  bool is_signed = false;
  double min = 0;
  double max = 0;
  std::string unit;
};

struct DbcMessage {
  std::uint32_t id = 0;
  std::string name;
  int dlc = 0;
  std::string transmitter;
  std::vector<DbcSignal> signals;
};

std::map<std::string, DbcMessage> parse_dbc(const std::string& text) {
  std::map<std::string, DbcMessage> messages;
  const std::regex bo(R"(^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+(\w+)\s*$)");
  const std::regex sg(
      R"(^\s+SG_\s+(\w+)\s*:\s*(\d+)\|(\d+)@([01])([+-])\s+\(([^,]+),([^)]+)\)\s+\[([^|]+)\|([^\]]+)\]\s+\"([^\"]*)\"\s+(.+)$)");
  std::istringstream in(text);
  std::string line;
  DbcMessage* current = nullptr;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, bo)) {
      DbcMessage msg;
      msg.id = static_cast<std::uint32_t>(std::stoul(m[1]));
      msg.name = m[2];
      msg.dlc = std::stoi(m[3]);
      msg.transmitter = m[4];
      current = &(messages[msg.name] = msg);
    } else if (std::regex_match(line, m, sg)) {
      EXPECT_NE(current, nullptr) << "signal outside a message: " << line;
      if (current == nullptr) continue;
      DbcSignal s;
      s.name = m[1];
      s.start_bit = std::stoi(m[2]);
      s.length = std::stoi(m[3]);
      s.little_endian = m[4] == "1";
      s.is_signed = m[5] == "-";
      EXPECT_EQ(std::stod(m[6]), 1.0) << s.name << ": the PDO signals are raw object values";
      EXPECT_EQ(std::stod(m[7]), 0.0) << s.name;
      s.min = std::stod(m[8]);
      s.max = std::stod(m[9]);
      s.unit = m[10];
      current->signals.push_back(s);
    } else if (line.rfind("BO_ ", 0) == 0 || std::regex_search(line, std::regex(R"(^\s+SG_ )"))) {
      ADD_FAILURE() << "unparsed DBC line: " << line;
    } else if (!line.empty() && line[0] != ' ' && line[0] != '\t') {
      current = nullptr;
    }
  }
  return messages;
}

// A signal's raw value from a frame, as a DBC reader (cantools) computes it for Intel byte order.
std::int64_t extract(const can::Frame& f, const DbcSignal& s) {
  std::uint64_t raw = 0;
  for (int i = 0; i < 8; ++i) raw |= static_cast<std::uint64_t>(f.data[static_cast<std::size_t>(i)]) << (8 * i);
  std::uint64_t v = (raw >> s.start_bit) & ((s.length == 64) ? ~0ull : ((1ull << s.length) - 1));
  if (s.is_signed && (v >> (s.length - 1)) != 0) return static_cast<std::int64_t>(v) - (std::int64_t{1} << s.length);
  return static_cast<std::int64_t>(v);
}

template <typename I>
void expect_range(const DbcSignal& s) {
  EXPECT_EQ(s.is_signed, std::numeric_limits<I>::is_signed) << s.name;
  EXPECT_EQ(s.length, static_cast<int>(8 * sizeof(I))) << s.name;
  EXPECT_EQ(s.min, static_cast<double>(std::numeric_limits<I>::min())) << s.name;
  EXPECT_EQ(s.max, static_cast<double>(std::numeric_limits<I>::max())) << s.name;
}

const DbcSignal& signal(const DbcMessage& m, const std::string& name) {
  for (const auto& s : m.signals) {
    if (s.name == name) return s;
  }
  static const DbcSignal missing{};
  ADD_FAILURE() << m.name << " has no signal " << name;
  return missing;
}

void expect_layout(const DbcMessage& m) {
  std::set<int> bits;
  for (const auto& s : m.signals) {
    EXPECT_TRUE(s.little_endian) << m.name << "." << s.name << " must be little-endian (@1)";
    for (int b = s.start_bit; b < s.start_bit + s.length; ++b) EXPECT_TRUE(bits.insert(b).second) << m.name << " overlap";
  }
  EXPECT_EQ(static_cast<int>(bits.size()), 8 * m.dlc) << m.name << ": signals must cover the PDO";
}

class Dbc : public ::testing::Test {
 protected:
  void SetUp() override {
    text_ = test::read_file(test::kSourceDir + "/docs/minorctl.dbc");
    ASSERT_FALSE(text_.empty()) << "docs/minorctl.dbc missing";
    messages_ = parse_dbc(text_);
  }
  std::string text_;
  std::map<std::string, DbcMessage> messages_;
};

TEST_F(Dbc, HoldsExactlyThePdosOfNodes1To3) {
  std::set<std::string> expected;
  for (int n = 1; n <= 3; ++n) {
    for (const char* p : {"RPDO1", "TPDO1", "TPDO2"}) expected.insert(std::string(p) + "_Node" + std::to_string(n));
  }
  std::set<std::string> found;
  for (const auto& [name, m] : messages_) found.insert(name);
  EXPECT_EQ(found, expected);
}

TEST_F(Dbc, Rpdo1MatchesTheCodec) {
  for (std::uint8_t n = 1; n <= 3; ++n) {
    const DbcMessage& m = messages_["RPDO1_Node" + std::to_string(n)];
    EXPECT_EQ(m.transmitter, "Controller");
    const Rpdo1 values[] = {{n, 0x000F, 500}, {n, 0x0006, -500}, {n, 0xFFFF, -32768}, {n, 0x8000, 32767}, {n, 0, -1}};
    for (const Rpdo1& v : values) {
      can::Frame f{};
      ASSERT_EQ(encode_rpdo1(v, f), Status::kOk);
      EXPECT_EQ(m.id, f.id);
      EXPECT_EQ(m.dlc, f.dlc);
      EXPECT_EQ(extract(f, signal(m, "Controlword")), v.controlword);
      EXPECT_EQ(extract(f, signal(m, "TargetTorque")), v.target_torque_permille);
    }
    expect_range<std::uint16_t>(signal(m, "Controlword"));
    expect_range<std::int16_t>(signal(m, "TargetTorque"));
    EXPECT_EQ(signal(m, "TargetTorque").unit, "permille");
    expect_layout(m);
  }
}

TEST_F(Dbc, Tpdo1MatchesTheCodec) {
  for (std::uint8_t n = 1; n <= 3; ++n) {
    const DbcMessage& m = messages_["TPDO1_Node" + std::to_string(n)];
    EXPECT_EQ(m.transmitter, "Drive" + std::to_string(n));
    const Tpdo1 values[] = {{n, 0x12345678, -2},
                            {n, std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::max()},
                            {n, -1, 1048576}};
    for (const Tpdo1& v : values) {
      can::Frame f{};
      ASSERT_EQ(encode_tpdo1(v, f), Status::kOk);
      EXPECT_EQ(m.id, f.id);
      EXPECT_EQ(m.dlc, f.dlc);
      EXPECT_EQ(extract(f, signal(m, "PositionActual")), v.position_actual_inc);
      EXPECT_EQ(extract(f, signal(m, "VelocityActual")), v.velocity_actual_inc_per_s);
    }
    expect_range<std::int32_t>(signal(m, "PositionActual"));
    expect_range<std::int32_t>(signal(m, "VelocityActual"));
    expect_layout(m);
  }
}

TEST_F(Dbc, Tpdo2MatchesTheCodec) {
  for (std::uint8_t n = 1; n <= 3; ++n) {
    const DbcMessage& m = messages_["TPDO2_Node" + std::to_string(n)];
    EXPECT_EQ(m.transmitter, "Drive" + std::to_string(n));
    const Tpdo2 values[] = {{n, 0x0627, -1}, {n, 0x0040, 1000}, {n, 0xFFFF, -32768}};
    for (const Tpdo2& v : values) {
      can::Frame f{};
      ASSERT_EQ(encode_tpdo2(v, f), Status::kOk);
      EXPECT_EQ(m.id, f.id);
      EXPECT_EQ(m.dlc, f.dlc);
      EXPECT_EQ(extract(f, signal(m, "Statusword")), v.statusword);
      EXPECT_EQ(extract(f, signal(m, "TorqueActual")), v.torque_actual_permille);
    }
    expect_range<std::uint16_t>(signal(m, "Statusword"));
    expect_range<std::int16_t>(signal(m, "TorqueActual"));
    expect_layout(m);
  }
}

TEST(DbcParser, CatchesAWrongSignedness) {
  // The checks above can fail: a DBC with an unsigned torque reads -1 as 65535.
  const auto msgs = parse_dbc(
      "BO_ 641 TPDO2_Node1: 4 Drive1\n"
      " SG_ Statusword : 0|16@1+ (1,0) [0|65535] \"\" Controller\n"
      " SG_ TorqueActual : 16|16@1+ (1,0) [0|65535] \"permille\" Controller\n");
  can::Frame f{};
  ASSERT_EQ(encode_tpdo2(Tpdo2{1, 0x0627, -1}, f), Status::kOk);
  EXPECT_NE(extract(f, signal(msgs.at("TPDO2_Node1"), "TorqueActual")), -1);
}

}  // namespace
}  // namespace minorctl::canopen
