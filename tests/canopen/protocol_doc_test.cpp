// docs/protocol.md: the bus-load blocks (CiA 402, and the table of every protocol) are exactly what
// tools/scripts/busload.py prints, and their numbers (and the ones quoted in the prose) agree with
// an independent computation here from the frame-length formula of FACTS.md, with the data lengths
// taken from the codecs (CiA 402, ODrive, MIT).
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "frame_util.hpp"
#include "minorctl/canopen/emcy.hpp"
#include "minorctl/canopen/heartbeat.hpp"
#include "minorctl/canopen/pdo.hpp"
#include "minorctl/canopen/sdo.hpp"
#include "minorctl/mit/codec.hpp"
#include "minorctl/odrive/messages.hpp"
#include "run_command.hpp"

namespace minorctl::canopen {
namespace {

constexpr std::int64_t kBitrate = 1'000'000;
constexpr std::int64_t kJoints = 3;
constexpr std::int64_t kHeartbeat_ms = 100;

constexpr std::int64_t bits_nominal(std::int64_t n) { return 47 + 8 * n; }
constexpr std::int64_t bits_worst(std::int64_t n) { return 47 + 8 * n + (34 + 8 * n - 1) / 4; }
static_assert(bits_nominal(8) == 111 && bits_worst(8) == 135);  // FACTS.md

// "31.02 %": bits/s as a percentage of the bit rate, rounded half up to 2 decimals.
std::string percent(std::int64_t bits_per_s) {
  const std::int64_t hundredths = (bits_per_s * 10000 * 2 + kBitrate) / (2 * kBitrate);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%lld.%02lld %%", static_cast<long long>(hundredths / 100),
                static_cast<long long>(hundredths % 100));
  return buf;
}

std::string doc() { return test::read_file(test::kSourceDir + "/docs/protocol.md"); }

std::string block_between(const std::string& text, const std::string& marker) {
  const std::string begin = "<!-- " + marker + ":begin -->\n";
  const std::string end = "<!-- " + marker + ":end -->";
  const auto b = text.find(begin);
  const auto e = text.find(end);
  if (b == std::string::npos || e == std::string::npos || e < b) return {};
  return text.substr(b + begin.size(), e - b - begin.size());
}
std::string busload_block(const std::string& text) { return block_between(text, "busload"); }

TEST(BusLoad, DocumentMatchesScript) {
  const std::string block = busload_block(doc());
  ASSERT_FALSE(block.empty()) << "docs/protocol.md lacks the busload markers";
  if (!test::have_program("python3")) GTEST_SKIP() << "python3 not installed";
  const auto r = test::run_command("python3 '" + test::kSourceDir + "/tools/scripts/busload.py'");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_EQ(block, r.output) << "regenerate with tools/scripts/busload.py";
}

TEST(BusLoad, DocumentNumbersAreRight) {
  const std::string block = busload_block(doc());
  ASSERT_FALSE(block.empty());
  // Frame lengths, with the data lengths taken from the codec.
  struct Row {
    std::string name;
    std::int64_t n;
  };
  const Row rows[] = {{"SYNC", 0},          {"Heartbeat / boot-up", kHeartbeatDlc},
                      {"RPDO1", kRpdo1Dlc}, {"TPDO2", kTpdo2Dlc},
                      {"TPDO1", kTpdo1Dlc}, {"SDO / EMCY", kSdoDlc}};
  static_assert(kSdoDlc == kEmcyDlc);
  for (const auto& row : rows) {
    const std::string line = "| " + row.name + " | " + std::to_string(row.n) + " | " +
                             std::to_string(bits_nominal(row.n)) + " | " +
                             std::to_string(bits_worst(row.n)) + " |";
    EXPECT_NE(block.find(line + "\n"), std::string::npos) << "missing or wrong: " << line;
  }
  const std::int64_t cycle_nom =
      bits_nominal(0) + kJoints * (bits_nominal(kRpdo1Dlc) + bits_nominal(kTpdo1Dlc));
  const std::int64_t cycle_worst =
      bits_worst(0) + kJoints * (bits_worst(kRpdo1Dlc) + bits_worst(kTpdo1Dlc));
  const std::int64_t hb_nom = kJoints * 1000 / kHeartbeat_ms * bits_nominal(1);
  const std::int64_t hb_worst = kJoints * 1000 / kHeartbeat_ms * bits_worst(1);
  EXPECT_EQ(cycle_nom, 617);
  EXPECT_EQ(cycle_worst, 745);
  for (std::int64_t rate : {500, 1000}) {
    const std::string line = "| " + std::to_string(rate) + " Hz | " + std::to_string(cycle_nom) +
                             " | " + std::to_string(cycle_worst) + " | " + std::to_string(hb_nom) +
                             " | " + std::to_string(hb_worst) + " | " +
                             percent(cycle_nom * rate + hb_nom) + " | " +
                             percent(cycle_worst * rate + hb_worst) + " | " +
                             std::to_string(cycle_worst * 1'000'000 / kBitrate) + " us of " +
                             std::to_string(1'000'000 / rate) + " us |";
    EXPECT_NE(block.find(line + "\n"), std::string::npos) << "missing or wrong: " << line;
  }
}

TEST(BusLoad, ProseNumbersAreRight) {
  const std::string text = doc();
  const std::int64_t cycle_worst = bits_worst(0) + kJoints * (bits_worst(4) + bits_worst(8));
  const std::int64_t hb_nom = kJoints * 1000 / kHeartbeat_ms * bits_nominal(1);
  const std::int64_t hb_worst = kJoints * 1000 / kHeartbeat_ms * bits_worst(1);
  const std::int64_t cycle_nom = bits_nominal(0) + kJoints * (bits_nominal(4) + bits_nominal(8));
  auto whole_percent = [](std::int64_t bits_per_s) {
    return std::to_string((bits_per_s * 100 * 2 + kBitrate) / (2 * kBitrate)) + " %";
  };
  const std::vector<std::string> quoted = {
      "about " + whole_percent(cycle_nom * 500 + hb_nom) + " of the bus",
      "(" + std::to_string((cycle_worst * 500 + hb_worst) * 100 / kBitrate) + " % worst case)",
      "it is " + whole_percent(cycle_nom * 1000 + hb_nom) + "\nnominal",
      "but " + whole_percent(cycle_worst * 1000 + hb_worst) + " with worst-case stuffing",
      "about " + std::to_string(1000 - cycle_worst) + " bit times per cycle",
      "55 + 3 x 135 bits = " + std::to_string(bits_worst(0) + 3 * bits_worst(8)) + " us",
      "to " +
          whole_percent(bits_nominal(0) * 1000 + 4 * (bits_nominal(4) + bits_nominal(8)) * 1000 +
                        4 * 10 * bits_nominal(1)) +
          "\nnominal and " +
          whole_percent(bits_worst(0) * 1000 + 4 * (bits_worst(4) + bits_worst(8)) * 1000 +
                        4 * 10 * bits_worst(1)) +
          " worst case",
  };
  for (const auto& q : quoted)
    EXPECT_NE(text.find(q), std::string::npos) << "docs/protocol.md should say: " << q;
}

// --- the protocol table (busload.py --table) -----------------------------------------------------

// One protocol's cyclic frames: data bytes of the frames once per bus per cycle, per joint per
// cycle, and of a heartbeat per joint every kHeartbeat_ms (-1: none). Data lengths from the codecs.
struct ProtocolLoad {
  std::string label;
  std::string frames;
  std::vector<std::int64_t> per_bus;
  std::vector<std::int64_t> per_joint;
  std::int64_t heartbeat_bytes;
};

std::vector<ProtocolLoad> protocols() {
  can::Frame command{};
  can::Frame katz{};
  can::Frame cubemars{};
  EXPECT_EQ(mit::encode_command(1, mit::Command{}, mit::kAk80_9, command), mit::Status::kOk);
  EXPECT_EQ(mit::encode_reply_raw({1, 0, 0, 0, mit::ReplyFormat::kKatz, 0, 0},
                                  mit::kDefaultMasterId, katz),
            mit::Status::kOk);
  EXPECT_EQ(mit::encode_reply_raw({1, 0, 0, 0, mit::ReplyFormat::kCubeMars, 0, 0},
                                  mit::kDefaultMasterId, cubemars),
            mit::Status::kOk);
  return {
      {"CiA 402 CST",
       "SYNC 0 B + J x RPDO1 4 B + J x TPDO1 8 B",
       {0},
       {kRpdo1Dlc, kTpdo1Dlc},
       kHeartbeatDlc},
      {"ODrive CAN Simple",
       "J x Set_Input_Torque 8 B + J x Get_Encoder_Estimates 8 B",
       {},
       {odrive::kSetInputTorqueDlc, odrive::kEncoderEstimatesDlc},
       odrive::kHeartbeatDlc},
      {"MIT, reply 6 B", "J x command 8 B + J x reply 6 B", {}, {command.dlc, katz.dlc}, -1},
      {"MIT, reply 8 B", "J x command 8 B + J x reply 8 B", {}, {command.dlc, cubemars.dlc}, -1},
  };
}

// Load in bit/s of the worst bus: ceil(joints / buses) joints on it.
struct BitsPerSecond {
  std::int64_t nominal;
  std::int64_t worst;
};
BitsPerSecond bus_load(const ProtocolLoad& p, std::int64_t joints, std::int64_t rate,
                       std::int64_t buses) {
  const std::int64_t j = (joints + buses - 1) / buses;
  std::int64_t nom = 0;
  std::int64_t worst = 0;
  for (std::int64_t n : p.per_bus) {
    nom += bits_nominal(n) * rate;
    worst += bits_worst(n) * rate;
  }
  for (std::int64_t n : p.per_joint) {
    nom += j * bits_nominal(n) * rate;
    worst += j * bits_worst(n) * rate;
  }
  if (p.heartbeat_bytes >= 0) {
    nom += j * (1000 / kHeartbeat_ms) * bits_nominal(p.heartbeat_bytes);
    worst += j * (1000 / kHeartbeat_ms) * bits_worst(p.heartbeat_bytes);
  }
  return {nom, worst};
}

// DRIVES.md's figures (cyclic frames only, 3 joints at 1 kHz): 617 / 745, 666 / 810, 618 / 750 bits per cycle.
TEST(BusLoad, CyclicBitsAreThoseOfDrivesMd) {
  const auto ps = protocols();
  ASSERT_EQ(ps.size(), 4u);
  const std::int64_t expected[3][2] = {{617, 745}, {666, 810}, {618, 750}};
  for (std::size_t i = 0; i < 3; ++i) {
    ProtocolLoad cyclic = ps[i];
    cyclic.heartbeat_bytes = -1;
    const BitsPerSecond b = bus_load(cyclic, 3, 1, 1);
    EXPECT_EQ(b.nominal, expected[i][0]) << cyclic.label;
    EXPECT_EQ(b.worst, expected[i][1]) << cyclic.label;
  }
}

TEST(BusLoad, TableMatchesScript) {
  const std::string block = block_between(doc(), "busload-table");
  ASSERT_FALSE(block.empty()) << "docs/protocol.md lacks the busload-table markers";
  if (!test::have_program("python3")) GTEST_SKIP() << "python3 not installed";
  const auto r =
      test::run_command("python3 '" + test::kSourceDir + "/tools/scripts/busload.py' --table");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_EQ(block, r.output) << "regenerate with tools/scripts/busload.py --table";
}

TEST(BusLoad, TableNumbersAreRight) {
  const std::string block = block_between(doc(), "busload-table");
  ASSERT_FALSE(block.empty());
  struct Case {
    std::int64_t joints, rate, buses;
    std::string head;
  };
  const Case cases[] = {
      {3, 1000, 1, "3 joints 1 kHz, 1 bus"},   {7, 1000, 1, "7 joints 1 kHz, 1 bus"},
      {7, 1000, 2, "7 joints 1 kHz, 2 buses"}, {7, 1000, 4, "7 joints 1 kHz, 4 buses"},
      {7, 500, 1, "7 joints 500 Hz, 1 bus"},   {7, 500, 2, "7 joints 500 Hz, 2 buses"}};
  std::string header = "| Protocol | Frames per cycle and bus (J joints on it) |";
  for (const Case& c : cases) header += " " + c.head + " |";
  EXPECT_NE(block.find(header + "\n"), std::string::npos) << "missing or wrong: " << header;
  for (const ProtocolLoad& p : protocols()) {
    std::string line = "| " + p.label + " | " + p.frames + " |";
    for (const Case& c : cases) {
      const BitsPerSecond b = bus_load(p, c.joints, c.rate, c.buses);
      line += " " + percent(b.nominal) + " / " + percent(b.worst) + " |";
    }
    EXPECT_NE(block.find(line + "\n"), std::string::npos) << "missing or wrong: " << line;
  }
  // By hand (heartbeats included): CiA 402, 3 joints at 1 kHz: 617 * 1000 + 30 * 55 = 618650 bit/s.
  EXPECT_NE(
      block.find("| CiA 402 CST | SYNC 0 B + J x RPDO1 4 B + J x TPDO1 8 B | 61.87 % / 74.70 % |"),
      std::string::npos);
  // ODrive, 7 joints at 1 kHz on 2 buses: 4 joints, 4 * 2 * 111 * 1000 + 40 * 111 = 892440 bit/s.
  EXPECT_EQ(bus_load(protocols()[1], 7, 1000, 2).nominal, 892440);
  // MIT 6 B, 7 joints at 500 Hz, 1 bus: 7 * (135 + 115) * 500 = 875000 bit/s worst.
  EXPECT_EQ(bus_load(protocols()[2], 7, 500, 1).worst, 875000);
}

TEST(ProtocolDoc, QuotesTheCodecsFrames) {
  // The example frames in the document are the ones the codec produces.
  const std::string text = doc();
  can::Frame f{};
  auto quoted = [&](Status s) {
    ASSERT_EQ(s, Status::kOk);
    EXPECT_NE(text.find(can::to_candump(f)), std::string::npos)
        << "docs/protocol.md lacks " << can::to_candump(f);
  };
  quoted(encode_rpdo1({1, 0x000F, 500}, f));
  quoted(encode_rpdo1({2, 0x0006, -500}, f));
  quoted(encode_tpdo1({1, 0x12345678, -2}, f));
  quoted(encode_tpdo2({1, 0x0627, -1}, f));
  quoted(
      encode_sdo_request({1, SdoRequestType::kDownload, 0x6060, 0, 1, 10, SdoAbortCode::kNone}, f));
  quoted(encode_sdo_response(
      {1, SdoResponseType::kDownloadAck, 0x6060, 0, 0, 0, SdoAbortCode::kNone}, f));
  quoted(encode_sdo_request({1, SdoRequestType::kUpload, 0x6061, 0, 0, 0, SdoAbortCode::kNone}, f));
  quoted(encode_sdo_response(
      {1, SdoResponseType::kUploadData, 0x6061, 0, 1, 10, SdoAbortCode::kNone}, f));
  quoted(encode_sdo_response(
      {1, SdoResponseType::kAbort, 0x6099, 0, 0, 0, SdoAbortCode::kObjectDoesNotExist}, f));
  quoted(encode_emcy({2, emcy_code::kHeartbeatError, 0x11, {1, 2, 3, 4, 5}}, f));
  quoted(encode_heartbeat(boot_up(1), f));
}

}  // namespace
}  // namespace minorctl::canopen
