// Frames the codec emits, written as a candump -l log, must decode in Wireshark's CANopen dissector
// as the CANopen message they are, with no malformed or error-level expert item.
// Skipped (not passed) when tshark is not installed.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "frame_util.hpp"
#include "minorctl/canopen/canopen.hpp"
#include "run_command.hpp"

namespace minorctl::canopen {
namespace {

struct Expected {
  can::Frame frame;
  std::string info;   // prefix of Wireshark's Info column
  std::string extra;  // a decoded field that must appear in that frame's row ("" = none)
};

can::Frame must(Status s, const can::Frame& f) {
  EXPECT_EQ(s, Status::kOk);
  return f;
}

std::vector<Expected> exchange() {
  std::vector<Expected> x;
  can::Frame f{};
  x.push_back({must(encode_heartbeat(boot_up(1), f), f), "NMT Error Control: Boot-up", "0x00"});
  x.push_back({must(encode_sdo_request({1, SdoRequestType::kDownload, object::kModesOfOperation, 0,
                                        1, 10, SdoAbortCode::kNone},
                                       f),
                    f),
               "Default-SDO (rx): Initiate download request", "0x6060"});
  x.push_back({must(encode_sdo_response({1, SdoResponseType::kDownloadAck,
                                         object::kModesOfOperation, 0, 0, 0, SdoAbortCode::kNone},
                                        f),
                    f),
               "Default-SDO (tx): Initiate download response", "0x6060"});
  x.push_back(
      {must(encode_sdo_request({1, SdoRequestType::kUpload, object::kModesOfOperationDisplay, 0, 0,
                                0, SdoAbortCode::kNone},
                               f),
            f),
       "Default-SDO (rx): Initiate upload request", "0x6061"});
  x.push_back(
      {must(encode_sdo_response({1, SdoResponseType::kUploadData, object::kModesOfOperationDisplay,
                                 0, 1, 10, SdoAbortCode::kNone},
                                f),
            f),
       "Default-SDO (tx): Initiate upload response", "0x6061"});
  x.push_back(
      {must(encode_sdo_request({1, SdoRequestType::kUpload, object::kPositionEncoderResolution, 1,
                                0, 0, SdoAbortCode::kNone},
                               f),
            f),
       "Default-SDO (rx): Initiate upload request", "0x608f"});
  x.push_back({must(encode_sdo_response({1, SdoResponseType::kAbort, 0x6099, 0, 0, 0,
                                         SdoAbortCode::kObjectDoesNotExist},
                                        f),
                    f),
               "Default-SDO (tx): Abort transfer", "0x06020000"});
  x.push_back({must(encode_sdo_request({2, SdoRequestType::kAbort, object::kMotorRatedTorque, 0, 0,
                                        0, SdoAbortCode::kTimeout},
                                       f),
                    f),
               "Default-SDO (rx): Abort transfer", "0x05040000"});
  x.push_back(
      {must(encode_nmt({NmtCommand::kStart, kNmtAllNodes}, f), f), "NMT: Start remote node", ""});
  x.push_back({must(encode_heartbeat({1, NmtState::kOperational}, f), f),
               "NMT Error Control: Operational", "0x05"});
  x.push_back({must(encode_tpdo2({1, 0x0640, 0}, f), f), "PDO2 (tx)", ""});
  x.push_back({must(encode_sync({}, f), f), "SYNC", ""});
  x.push_back({must(encode_tpdo1({1, 262144, -1000}, f), f), "PDO1 (tx)", ""});
  x.push_back({must(encode_tpdo1({2, -262144, 1000}, f), f), "PDO1 (tx)", ""});
  x.push_back({must(encode_rpdo1({1, controlword::kShutdown, 0}, f), f), "PDO1 (rx)", ""});
  x.push_back(
      {must(encode_rpdo1({2, controlword::kEnableOperation, -500}, f), f), "PDO1 (rx)", ""});
  x.push_back({must(encode_emcy({2,
                                 emcy_code::kRpdoTimeout,
                                 error_register::kGeneric | error_register::kCommunication,
                                 {}},
                                f),
                    f),
               "EMCY", "0x8250"});
  x.push_back({must(encode_heartbeat({2, NmtState::kPreOperational}, f), f),
               "NMT Error Control: Pre-operational", "0x7f"});
  return x;
}

std::string candump_log(const std::vector<can::Frame>& frames) {
  std::ostringstream log;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    char ts[40];
    std::snprintf(ts, sizeof ts, "(1700000000.%06zu)", i * 1000);
    log << ts << " vcan0 " << can::to_candump(frames[i]) << "\n";
  }
  return log.str();
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) out.push_back(cur);
  return out;
}

// Runs tshark on a log; stderr goes to a file where only the known root warning is allowed.
struct TsharkRun {
  std::vector<std::vector<std::string>>
      rows;  // frame, can.id, info, malformed, expert severity, fields
  std::string verbose;
  std::string unexpected_stderr;
};

TsharkRun run_tshark(const std::string& name, const std::vector<can::Frame>& frames) {
  const std::string log_path = test::kBinaryDir + "/" + name + ".log";
  const std::string err_path = test::kBinaryDir + "/" + name + ".stderr";
  std::ofstream(log_path) << candump_log(frames);
  TsharkRun r;
  const std::string decode = "tshark -r '" + log_path + "' -d can.subdissector,canopen";
  const auto fields = test::run_command(
      decode +
      " -T fields -E separator='|' -e frame.number -e can.id -e _ws.col.Info -e _ws.malformed"
      " -e _ws.expert.severity -e canopen.sdo.main_idx -e canopen.sdo.abort_code -e "
      "canopen.em.err_code"
      " -e canopen.nmt_guard.state 2>'" +
      err_path + "'");
  EXPECT_EQ(fields.exit_code, 0) << fields.output;
  for (const auto& line : split(fields.output, '\n')) {
    if (!line.empty()) r.rows.push_back(split(line + "|", '|'));
  }
  const auto verbose = test::run_command(decode + " -V 2>>'" + err_path + "'");
  EXPECT_EQ(verbose.exit_code, 0);
  r.verbose = verbose.output;
  // tshark run as root warns on stderr; that line is expected, anything else is not.
  for (const auto& line : split(test::read_file(err_path), '\n')) {
    if (line.empty() || line.find("Running as user \"root\"") != std::string::npos) continue;
    r.unexpected_stderr += line + "\n";
  }
  return r;
}

class Tshark : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::have_program("tshark"))
      GTEST_SKIP() << "tshark not installed (Debian package tshark)";
  }
};

TEST_F(Tshark, DecodesTheProjectsFramesAsCanopenWithoutErrors) {
  const std::vector<Expected> x = exchange();
  std::vector<can::Frame> frames;
  for (const auto& e : x) frames.push_back(e.frame);
  const TsharkRun r = run_tshark("canopen_exchange", frames);
  EXPECT_EQ(r.unexpected_stderr, "");
  ASSERT_EQ(r.rows.size(), x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto& row = r.rows[i];
    ASSERT_GE(row.size(), 9u);
    const std::string where =
        "frame " + std::to_string(i + 1) + " " + can::to_candump(x[i].frame) + ": ";
    EXPECT_EQ(row[1], std::to_string(x[i].frame.id)) << where;
    EXPECT_EQ(row[2].rfind(x[i].info, 0), 0u)
        << where << "Info '" << row[2] << "', expected '" << x[i].info << "'";
    EXPECT_EQ(row[2].find("Malformed"), std::string::npos) << where << row[2];
    EXPECT_EQ(row[3], "") << where << "malformed";
    EXPECT_EQ(row[4], "") << where << "expert info " << row[4];
    if (!x[i].extra.empty()) {
      bool found = false;
      for (std::size_t k = 5; k < row.size(); ++k) found = found || row[k] == x[i].extra;
      EXPECT_TRUE(found) << where << "decoded fields lack " << x[i].extra;
    }
  }
  EXPECT_EQ(r.verbose.find("Malformed"), std::string::npos);
  EXPECT_EQ(r.verbose.find("Expert Info"), std::string::npos);
  // Every frame went through the CANopen dissector.
  std::size_t canopen_sections = 0;
  for (const auto& line : split(r.verbose, '\n')) canopen_sections += line == "CANopen" ? 1 : 0;
  EXPECT_EQ(canopen_sections, x.size());
}

TEST_F(Tshark, TheCheckSeesAMalformedFrame) {
  // Negative control: a truncated SDO abort (DLC 1) must be flagged, or the test above proves nothing.
  const TsharkRun r = run_tshark("canopen_malformed", {test::frame(0x581, {0x80})});
  ASSERT_EQ(r.rows.size(), 1u);
  EXPECT_NE(r.rows[0][3], "");
  EXPECT_NE(r.verbose.find("Malformed"), std::string::npos);
}

}  // namespace
}  // namespace minorctl::canopen
