// Every message type against frames written by hand from CiA 301 / CiA 402 and docs/protocol.md
// (not produced by the codec), both directions.
#include <gtest/gtest.h>

#include "frame_util.hpp"
#include "minorctl/canopen/emcy.hpp"
#include "minorctl/canopen/heartbeat.hpp"
#include "minorctl/canopen/nmt.hpp"
#include "minorctl/canopen/pdo.hpp"
#include "minorctl/canopen/sdo.hpp"
#include "minorctl/canopen/sync.hpp"

namespace minorctl::canopen {
namespace {

using test::frame;

template <typename Msg, typename Enc, typename Dec>
void expect_golden(const Msg& msg, const can::Frame& wire, Enc enc, Dec dec) {
  can::Frame out{};
  ASSERT_EQ(enc(msg, out), Status::kOk);
  EXPECT_EQ(out, wire);
  EXPECT_EQ(out.dlc, wire.dlc);
  Msg back{};
  ASSERT_EQ(dec(wire, back), Status::kOk);
  EXPECT_TRUE(back == msg);
}

TEST(GoldenFrames, NmtCommands) {
  auto enc = [](const NmtMessage& m, can::Frame& f) { return encode_nmt(m, f); };
  auto dec = [](const can::Frame& f, NmtMessage& m) { return decode_nmt(f, m); };
  expect_golden(NmtMessage{NmtCommand::kStart, 0}, frame(0x000, {0x01, 0x00}), enc, dec);
  expect_golden(NmtMessage{NmtCommand::kStart, 3}, frame(0x000, {0x01, 0x03}), enc, dec);
  expect_golden(NmtMessage{NmtCommand::kStop, 2}, frame(0x000, {0x02, 0x02}), enc, dec);
  expect_golden(NmtMessage{NmtCommand::kEnterPreOperational, 0}, frame(0x000, {0x80, 0x00}), enc,
                dec);
  expect_golden(NmtMessage{NmtCommand::kResetNode, 127}, frame(0x000, {0x81, 0x7F}), enc, dec);
  expect_golden(NmtMessage{NmtCommand::kResetCommunication, 1}, frame(0x000, {0x82, 0x01}), enc,
                dec);
}

TEST(GoldenFrames, Sync) {
  auto enc = [](const Sync& m, can::Frame& f) { return encode_sync(m, f); };
  auto dec = [](const can::Frame& f, Sync& m) { return decode_sync(f, m); };
  expect_golden(Sync{}, frame(0x080, {}), enc, dec);
  expect_golden(Sync{1}, frame(0x080, {0x01}), enc, dec);
  expect_golden(Sync{240}, frame(0x080, {0xF0}), enc, dec);
  EXPECT_EQ(sync_frame(), frame(0x080, {}));
}

TEST(GoldenFrames, HeartbeatAndBootUp) {
  auto enc = [](const Heartbeat& m, can::Frame& f) { return encode_heartbeat(m, f); };
  auto dec = [](const can::Frame& f, Heartbeat& m) { return decode_heartbeat(f, m); };
  expect_golden(boot_up(1), frame(0x701, {0x00}), enc, dec);
  expect_golden(Heartbeat{2, NmtState::kPreOperational}, frame(0x702, {0x7F}), enc, dec);
  expect_golden(Heartbeat{3, NmtState::kOperational}, frame(0x703, {0x05}), enc, dec);
  expect_golden(Heartbeat{127, NmtState::kStopped}, frame(0x77F, {0x04}), enc, dec);
}

TEST(GoldenFrames, Emcy) {
  auto enc = [](const Emcy& m, can::Frame& f) { return encode_emcy(m, f); };
  auto dec = [](const can::Frame& f, Emcy& m) { return decode_emcy(f, m); };
  expect_golden(Emcy{2, emcy_code::kHeartbeatError, 0x11, {1, 2, 3, 4, 5}},
                frame(0x082, {0x30, 0x81, 0x11, 0x01, 0x02, 0x03, 0x04, 0x05}), enc, dec);
  expect_golden(Emcy{1, emcy_code::kCanOverrun, 0x11, {}},
                frame(0x081, {0x10, 0x81, 0x11, 0, 0, 0, 0, 0}), enc, dec);
  expect_golden(Emcy{3, emcy_code::kCanErrorPassive, 0x11, {}},
                frame(0x083, {0x20, 0x81, 0x11, 0, 0, 0, 0, 0}), enc, dec);
  expect_golden(Emcy{4, emcy_code::kRecoveredFromBusOff, 0x00, {}},
                frame(0x084, {0x40, 0x81, 0, 0, 0, 0, 0, 0}), enc, dec);
  expect_golden(Emcy{5, emcy_code::kRpdoTimeout, 0x11, {}},
                frame(0x085, {0x50, 0x82, 0x11, 0, 0, 0, 0, 0}), enc, dec);
  expect_golden(Emcy{127, emcy_code::kNoError, 0x00, {}}, frame(0x0FF, {0, 0, 0, 0, 0, 0, 0, 0}),
                enc, dec);
}

TEST(GoldenFrames, SdoRequests) {
  auto enc = [](const SdoRequest& m, can::Frame& f) { return encode_sdo_request(m, f); };
  auto dec = [](const can::Frame& f, SdoRequest& m) { return decode_sdo_request(f, m); };
  // Write 0x6060:00 = 10 (i8, CST): ccs 1, n 3, e, s -> 0x2F.
  expect_golden(SdoRequest{1, SdoRequestType::kDownload, 0x6060, 0, 1, 10, SdoAbortCode::kNone},
                frame(0x601, {0x2F, 0x60, 0x60, 0x00, 0x0A, 0x00, 0x00, 0x00}), enc, dec);
  // Write 0x1017:00 = 100 ms (u16): 0x2B.
  expect_golden(SdoRequest{2, SdoRequestType::kDownload, 0x1017, 0, 2, 100, SdoAbortCode::kNone},
                frame(0x602, {0x2B, 0x17, 0x10, 0x00, 0x64, 0x00, 0x00, 0x00}), enc, dec);
  // 3 bytes: 0x27.
  expect_golden(
      SdoRequest{3, SdoRequestType::kDownload, 0x2000, 5, 3, 0x00ABCDEF, SdoAbortCode::kNone},
      frame(0x603, {0x27, 0x00, 0x20, 0x05, 0xEF, 0xCD, 0xAB, 0x00}), enc, dec);
  // 4 bytes: 0x23.
  expect_golden(
      SdoRequest{1, SdoRequestType::kDownload, 0x6076, 0, 4, 0xDEADBEEF, SdoAbortCode::kNone},
      frame(0x601, {0x23, 0x76, 0x60, 0x00, 0xEF, 0xBE, 0xAD, 0xDE}), enc, dec);
  // Size not indicated: 0x22.
  expect_golden(SdoRequest{1, SdoRequestType::kDownload, 0x6040, 0, 0, 0x0006, SdoAbortCode::kNone},
                frame(0x601, {0x22, 0x40, 0x60, 0x00, 0x06, 0x00, 0x00, 0x00}), enc, dec);
  // Read 0x6061:00: 0x40.
  expect_golden(SdoRequest{1, SdoRequestType::kUpload, 0x6061, 0, 0, 0, SdoAbortCode::kNone},
                frame(0x601, {0x40, 0x61, 0x60, 0x00, 0x00, 0x00, 0x00, 0x00}), enc, dec);
  expect_golden(SdoRequest{3, SdoRequestType::kUpload, 0x608F, 2, 0, 0, SdoAbortCode::kNone},
                frame(0x603, {0x40, 0x8F, 0x60, 0x02, 0x00, 0x00, 0x00, 0x00}), enc, dec);
  // Client abort, timeout 0x05040000.
  expect_golden(SdoRequest{1, SdoRequestType::kAbort, 0x6061, 0, 0, 0, SdoAbortCode::kTimeout},
                frame(0x601, {0x80, 0x61, 0x60, 0x00, 0x00, 0x00, 0x04, 0x05}), enc, dec);
}

TEST(GoldenFrames, SdoResponses) {
  auto enc = [](const SdoResponse& m, can::Frame& f) { return encode_sdo_response(m, f); };
  auto dec = [](const can::Frame& f, SdoResponse& m) { return decode_sdo_response(f, m); };
  expect_golden(SdoResponse{1, SdoResponseType::kDownloadAck, 0x6060, 0, 0, 0, SdoAbortCode::kNone},
                frame(0x581, {0x60, 0x60, 0x60, 0x00, 0x00, 0x00, 0x00, 0x00}), enc, dec);
  // 0x6061 = 10, 1 byte: scs 2, n 3, e, s -> 0x4F.
  expect_golden(SdoResponse{1, SdoResponseType::kUploadData, 0x6061, 0, 1, 10, SdoAbortCode::kNone},
                frame(0x581, {0x4F, 0x61, 0x60, 0x00, 0x0A, 0x00, 0x00, 0x00}), enc, dec);
  // 0x6041 statusword 0x0627, 2 bytes: 0x4B.
  expect_golden(
      SdoResponse{2, SdoResponseType::kUploadData, 0x6041, 0, 2, 0x0627, SdoAbortCode::kNone},
      frame(0x582, {0x4B, 0x41, 0x60, 0x00, 0x27, 0x06, 0x00, 0x00}), enc, dec);
  // 3 bytes: 0x47.
  expect_golden(
      SdoResponse{2, SdoResponseType::kUploadData, 0x2001, 1, 3, 0x010203, SdoAbortCode::kNone},
      frame(0x582, {0x47, 0x01, 0x20, 0x01, 0x03, 0x02, 0x01, 0x00}), enc, dec);
  // 0x6076 rated torque 1500 mNm (u32): 0x43.
  expect_golden(
      SdoResponse{1, SdoResponseType::kUploadData, 0x6076, 0, 4, 1500, SdoAbortCode::kNone},
      frame(0x581, {0x43, 0x76, 0x60, 0x00, 0xDC, 0x05, 0x00, 0x00}), enc, dec);
  // 0x608F:01 = 2^20 increments.
  expect_golden(
      SdoResponse{3, SdoResponseType::kUploadData, 0x608F, 1, 4, 1u << 20, SdoAbortCode::kNone},
      frame(0x583, {0x43, 0x8F, 0x60, 0x01, 0x00, 0x00, 0x10, 0x00}), enc, dec);
  // Size not indicated: 0x42.
  expect_golden(SdoResponse{1, SdoResponseType::kUploadData, 0x608F, 2, 0, 1, SdoAbortCode::kNone},
                frame(0x581, {0x42, 0x8F, 0x60, 0x02, 0x01, 0x00, 0x00, 0x00}), enc, dec);
  // Server aborts: object does not exist 0x06020000, read-only 0x06010002, length 0x06070010.
  expect_golden(
      SdoResponse{1, SdoResponseType::kAbort, 0x6099, 0, 0, 0, SdoAbortCode::kObjectDoesNotExist},
      frame(0x581, {0x80, 0x99, 0x60, 0x00, 0x00, 0x00, 0x02, 0x06}), enc, dec);
  expect_golden(SdoResponse{1, SdoResponseType::kAbort, 0x6041, 0, 0, 0, SdoAbortCode::kReadOnly},
                frame(0x581, {0x80, 0x41, 0x60, 0x00, 0x02, 0x00, 0x01, 0x06}), enc, dec);
  expect_golden(
      SdoResponse{2, SdoResponseType::kAbort, 0x6060, 0, 0, 0, SdoAbortCode::kLengthMismatch},
      frame(0x582, {0x80, 0x60, 0x60, 0x00, 0x10, 0x00, 0x07, 0x06}), enc, dec);
  expect_golden(
      SdoResponse{2, SdoResponseType::kAbort, 0x608F, 3, 0, 0, SdoAbortCode::kSubindexDoesNotExist},
      frame(0x582, {0x80, 0x8F, 0x60, 0x03, 0x11, 0x00, 0x09, 0x06}), enc, dec);
}

TEST(GoldenFrames, SdoAbortCodeValues) {
  // CiA 301 table 22.
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kTimeout), 0x05040000u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kBadCommandSpecifier), 0x05040001u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kObjectDoesNotExist), 0x06020000u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kSubindexDoesNotExist), 0x06090011u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kReadOnly), 0x06010002u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kWriteOnly), 0x06010001u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kLengthMismatch), 0x06070010u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kValueRangeExceeded), 0x06090030u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kGeneral), 0x08000000u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kDeviceState), 0x08000022u);
}

TEST(GoldenFrames, Rpdo1) {
  auto enc = [](const Rpdo1& m, can::Frame& f) { return encode_rpdo1(m, f); };
  auto dec = [](const can::Frame& f, Rpdo1& m) { return decode_rpdo1(f, m); };
  expect_golden(Rpdo1{1, 0x000F, 500}, frame(0x201, {0x0F, 0x00, 0xF4, 0x01}), enc, dec);
  expect_golden(Rpdo1{2, 0x0006, -500}, frame(0x202, {0x06, 0x00, 0x0C, 0xFE}), enc, dec);
  expect_golden(Rpdo1{3, 0x008F, -32768}, frame(0x203, {0x8F, 0x00, 0x00, 0x80}), enc, dec);
  expect_golden(Rpdo1{127, 0xFFFF, 32767}, frame(0x27F, {0xFF, 0xFF, 0xFF, 0x7F}), enc, dec);
}

TEST(GoldenFrames, Tpdo1) {
  auto enc = [](const Tpdo1& m, can::Frame& f) { return encode_tpdo1(m, f); };
  auto dec = [](const can::Frame& f, Tpdo1& m) { return decode_tpdo1(f, m); };
  expect_golden(Tpdo1{1, 0x12345678, -2},
                frame(0x181, {0x78, 0x56, 0x34, 0x12, 0xFE, 0xFF, 0xFF, 0xFF}), enc, dec);
  expect_golden(Tpdo1{2, -2147483647 - 1, 2147483647},
                frame(0x182, {0x00, 0x00, 0x00, 0x80, 0xFF, 0xFF, 0xFF, 0x7F}), enc, dec);
  expect_golden(Tpdo1{3, 262144, -1048576},
                frame(0x183, {0x00, 0x00, 0x04, 0x00, 0x00, 0x00, 0xF0, 0xFF}), enc, dec);
}

TEST(GoldenFrames, Tpdo2) {
  auto enc = [](const Tpdo2& m, can::Frame& f) { return encode_tpdo2(m, f); };
  auto dec = [](const can::Frame& f, Tpdo2& m) { return decode_tpdo2(f, m); };
  expect_golden(Tpdo2{1, 0x0627, -1}, frame(0x281, {0x27, 0x06, 0xFF, 0xFF}), enc, dec);
  expect_golden(Tpdo2{3, 0x0240, 1000}, frame(0x283, {0x40, 0x02, 0xE8, 0x03}), enc, dec);
  expect_golden(Tpdo2{2, 0x0008, 0}, frame(0x282, {0x08, 0x00, 0x00, 0x00}), enc, dec);
}

}  // namespace
}  // namespace minorctl::canopen
