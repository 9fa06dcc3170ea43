// docs/protocol.md: the bus-load block is exactly what tools/scripts/busload.py prints, and its
// numbers (and the ones quoted in the prose) agree with an independent computation here from the
// frame-length formula of FACTS.md.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "frame_util.hpp"
#include "minorctl/canopen/emcy.hpp"
#include "minorctl/canopen/heartbeat.hpp"
#include "minorctl/canopen/pdo.hpp"
#include "minorctl/canopen/sdo.hpp"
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

std::string busload_block(const std::string& text) {
  const std::string begin = "<!-- busload:begin -->\n";
  const std::string end = "<!-- busload:end -->";
  const auto b = text.find(begin);
  const auto e = text.find(end);
  if (b == std::string::npos || e == std::string::npos || e < b) return {};
  return text.substr(b + begin.size(), e - b - begin.size());
}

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
  const Row rows[] = {{"SYNC", 0},   {"Heartbeat / boot-up", kHeartbeatDlc}, {"RPDO1", kRpdo1Dlc},
                      {"TPDO2", kTpdo2Dlc}, {"TPDO1", kTpdo1Dlc},             {"SDO / EMCY", kSdoDlc}};
  static_assert(kSdoDlc == kEmcyDlc);
  for (const auto& row : rows) {
    const std::string line = "| " + row.name + " | " + std::to_string(row.n) + " | " +
                             std::to_string(bits_nominal(row.n)) + " | " + std::to_string(bits_worst(row.n)) + " |";
    EXPECT_NE(block.find(line + "\n"), std::string::npos) << "missing or wrong: " << line;
  }
  const std::int64_t cycle_nom = bits_nominal(0) + kJoints * (bits_nominal(kRpdo1Dlc) + bits_nominal(kTpdo1Dlc));
  const std::int64_t cycle_worst = bits_worst(0) + kJoints * (bits_worst(kRpdo1Dlc) + bits_worst(kTpdo1Dlc));
  const std::int64_t hb_nom = kJoints * 1000 / kHeartbeat_ms * bits_nominal(1);
  const std::int64_t hb_worst = kJoints * 1000 / kHeartbeat_ms * bits_worst(1);
  EXPECT_EQ(cycle_nom, 617);
  EXPECT_EQ(cycle_worst, 745);
  for (std::int64_t rate : {500, 1000}) {
    const std::string line = "| " + std::to_string(rate) + " Hz | " + std::to_string(cycle_nom) + " | " +
                             std::to_string(cycle_worst) + " | " + std::to_string(hb_nom) + " | " +
                             std::to_string(hb_worst) + " | " + percent(cycle_nom * rate + hb_nom) + " | " +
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
      "to " + whole_percent(bits_nominal(0) * 1000 + 4 * (bits_nominal(4) + bits_nominal(8)) * 1000 + 4 * 10 * bits_nominal(1)) +
          "\nnominal and " +
          whole_percent(bits_worst(0) * 1000 + 4 * (bits_worst(4) + bits_worst(8)) * 1000 + 4 * 10 * bits_worst(1)) +
          " worst case",
  };
  for (const auto& q : quoted) EXPECT_NE(text.find(q), std::string::npos) << "docs/protocol.md should say: " << q;
}

TEST(ProtocolDoc, QuotesTheCodecsFrames) {
  // The example frames in the document are the ones the codec produces.
  const std::string text = doc();
  can::Frame f{};
  auto quoted = [&](Status s) {
    ASSERT_EQ(s, Status::kOk);
    EXPECT_NE(text.find(can::to_candump(f)), std::string::npos) << "docs/protocol.md lacks " << can::to_candump(f);
  };
  quoted(encode_rpdo1({1, 0x000F, 500}, f));
  quoted(encode_rpdo1({2, 0x0006, -500}, f));
  quoted(encode_tpdo1({1, 0x12345678, -2}, f));
  quoted(encode_tpdo2({1, 0x0627, -1}, f));
  quoted(encode_sdo_request({1, SdoRequestType::kDownload, 0x6060, 0, 1, 10, SdoAbortCode::kNone}, f));
  quoted(encode_sdo_response({1, SdoResponseType::kDownloadAck, 0x6060, 0, 0, 0, SdoAbortCode::kNone}, f));
  quoted(encode_sdo_request({1, SdoRequestType::kUpload, 0x6061, 0, 0, 0, SdoAbortCode::kNone}, f));
  quoted(encode_sdo_response({1, SdoResponseType::kUploadData, 0x6061, 0, 1, 10, SdoAbortCode::kNone}, f));
  quoted(encode_sdo_response({1, SdoResponseType::kAbort, 0x6099, 0, 0, 0, SdoAbortCode::kObjectDoesNotExist}, f));
  quoted(encode_emcy({2, emcy_code::kHeartbeatError, 0x11, {1, 2, 3, 4, 5}}, f));
  quoted(encode_heartbeat(boot_up(1), f));
}

}  // namespace
}  // namespace minorctl::canopen
