// Every decoder error path: a typed error, and the output left exactly as it was.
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
using test::with_dlc;

// Decodes with an output pre-filled by sentinel and checks the status and that nothing changed.
template <typename Msg, typename Dec>
void expect_rejected(Dec dec, const can::Frame& f, Status expected, const Msg& sentinel) {
  Msg out = sentinel;
  EXPECT_EQ(dec(f, out), expected) << can::to_candump(f) << " dlc " << int(f.dlc);
  EXPECT_TRUE(out == sentinel) << "partial update by " << can::to_candump(f);
}

TEST(DecoderErrors, Nmt) {
  auto dec = [](const can::Frame& f, NmtMessage& m) { return decode_nmt(f, m); };
  const NmtMessage s{NmtCommand::kResetNode, 42};
  expect_rejected(dec, frame(0x000, {0x01}), Status::kWrongDlc, s);
  expect_rejected(dec, frame(0x000, {0x01, 0x00, 0x00}), Status::kWrongDlc, s);
  expect_rejected(dec, with_dlc(frame(0x000, {0x01, 0x00}), 9), Status::kWrongDlc, s);
  expect_rejected(dec, frame(0x001, {0x01, 0x00}), Status::kUnexpectedCobId, s);
  expect_rejected(dec, frame(0x800, {0x01, 0x00}), Status::kUnknownCobId, s);
  for (int cs : {0x00, 0x03, 0x7F, 0x83, 0xFF}) {
    expect_rejected(dec, frame(0x000, {static_cast<std::uint8_t>(cs), 0x00}),
                    Status::kReservedNmtCommand, s);
  }
  expect_rejected(dec, frame(0x000, {0x01, 0x80}), Status::kInvalidNodeId, s);
}

TEST(DecoderErrors, NmtEncoderRejectsReservedCommandAndNode) {
  can::Frame f = frame(0x123, {1, 2, 3});
  const can::Frame before = f;
  EXPECT_EQ(encode_nmt(NmtMessage{static_cast<NmtCommand>(0x03), 0}, f),
            Status::kReservedNmtCommand);
  EXPECT_EQ(encode_nmt(NmtMessage{NmtCommand::kStart, 128}, f), Status::kInvalidNodeId);
  EXPECT_EQ(f, before);
}

TEST(DecoderErrors, Sync) {
  auto dec = [](const can::Frame& f, Sync& m) { return decode_sync(f, m); };
  const Sync s{77};
  expect_rejected(dec, frame(0x080, {0x00}), Status::kOutOfRange, s);
  expect_rejected(dec, frame(0x080, {241}), Status::kOutOfRange, s);
  expect_rejected(dec, frame(0x080, {1, 2}), Status::kWrongDlc, s);
  expect_rejected(dec, with_dlc(frame(0x080, {}), 15), Status::kWrongDlc, s);
  expect_rejected(dec, frame(0x081, {}), Status::kUnexpectedCobId, s);
  expect_rejected(dec, frame(0xFFFF, {}), Status::kUnknownCobId, s);
  can::Frame f{};
  EXPECT_EQ(encode_sync(Sync{241}, f), Status::kOutOfRange);
}

TEST(DecoderErrors, Heartbeat) {
  auto dec = [](const can::Frame& f, Heartbeat& m) { return decode_heartbeat(f, m); };
  const Heartbeat s{99, NmtState::kStopped};
  expect_rejected(dec, frame(0x701, {}), Status::kWrongDlc, s);
  expect_rejected(dec, frame(0x701, {0x05, 0x00}), Status::kWrongDlc, s);
  expect_rejected(dec, frame(0x700, {0x05}), Status::kInvalidNodeId, s);
  expect_rejected(dec, frame(0x681, {0x05}), Status::kUnexpectedCobId, s);
  for (int st : {0x01, 0x02, 0x03, 0x06, 0x7E, 0x80, 0x85, 0xFF}) {
    expect_rejected(dec, frame(0x701, {static_cast<std::uint8_t>(st)}), Status::kReservedNmtState,
                    s);
  }
  can::Frame f{};
  EXPECT_EQ(encode_heartbeat(Heartbeat{0, NmtState::kOperational}, f), Status::kInvalidNodeId);
  EXPECT_EQ(encode_heartbeat(Heartbeat{128, NmtState::kOperational}, f), Status::kInvalidNodeId);
  EXPECT_EQ(encode_heartbeat(Heartbeat{1, static_cast<NmtState>(0x06)}, f),
            Status::kReservedNmtState);
}

TEST(DecoderErrors, Emcy) {
  auto dec = [](const can::Frame& f, Emcy& m) { return decode_emcy(f, m); };
  const Emcy s{9, 0x1234, 0x56, {7, 7, 7, 7, 7}};
  expect_rejected(dec, frame(0x081, {0x10, 0x81, 0x11}), Status::kWrongDlc, s);
  expect_rejected(dec, frame(0x081, {}), Status::kWrongDlc, s);
  expect_rejected(dec, frame(0x080, {0, 0, 0, 0, 0, 0, 0, 0}), Status::kInvalidNodeId, s);
  expect_rejected(dec, frame(0x181, {0, 0, 0, 0, 0, 0, 0, 0}), Status::kUnexpectedCobId, s);
}

TEST(DecoderErrors, Pdos) {
  auto d1 = [](const can::Frame& f, Rpdo1& m) { return decode_rpdo1(f, m); };
  auto d2 = [](const can::Frame& f, Tpdo1& m) { return decode_tpdo1(f, m); };
  auto d3 = [](const can::Frame& f, Tpdo2& m) { return decode_tpdo2(f, m); };
  const Rpdo1 r{5, 0xAAAA, 1234};
  const Tpdo1 t1{5, 111, 222};
  const Tpdo2 t2{5, 0xBBBB, -77};
  for (int d : {0, 1, 2, 3, 5, 6, 7, 8, 9, 255}) {
    const auto dlc = static_cast<std::uint8_t>(d);
    expect_rejected(d1, with_dlc(frame(0x201, {1, 2, 3, 4, 5, 6, 7, 8}), dlc), Status::kWrongDlc,
                    r);
    expect_rejected(d3, with_dlc(frame(0x281, {1, 2, 3, 4, 5, 6, 7, 8}), dlc), Status::kWrongDlc,
                    t2);
  }
  for (int d : {0, 1, 4, 7, 9, 16}) {
    const auto dlc = static_cast<std::uint8_t>(d);
    expect_rejected(d2, with_dlc(frame(0x181, {1, 2, 3, 4, 5, 6, 7, 8}), dlc), Status::kWrongDlc,
                    t1);
  }
  expect_rejected(d1, frame(0x200, {1, 2, 3, 4}), Status::kInvalidNodeId, r);
  expect_rejected(d1, frame(0x181, {1, 2, 3, 4}), Status::kUnexpectedCobId, r);
  expect_rejected(d1, frame(0x301, {1, 2, 3, 4}), Status::kUnexpectedCobId, r);
  expect_rejected(d2, frame(0x180, {1, 2, 3, 4, 5, 6, 7, 8}), Status::kInvalidNodeId, t1);
  expect_rejected(d2, frame(0x281, {1, 2, 3, 4, 5, 6, 7, 8}), Status::kUnexpectedCobId, t1);
  expect_rejected(d3, frame(0x280, {1, 2, 3, 4}), Status::kInvalidNodeId, t2);
  expect_rejected(d3, frame(0x201, {1, 2, 3, 4}), Status::kUnexpectedCobId, t2);
  expect_rejected(d3, frame(0x1281, {1, 2, 3, 4}), Status::kUnknownCobId, t2);
  can::Frame f{};
  EXPECT_EQ(encode_rpdo1(Rpdo1{0, 0, 0}, f), Status::kInvalidNodeId);
  EXPECT_EQ(encode_tpdo1(Tpdo1{128, 0, 0}, f), Status::kInvalidNodeId);
  EXPECT_EQ(encode_tpdo2(Tpdo2{200, 0, 0}, f), Status::kInvalidNodeId);
}

TEST(DecoderErrors, SdoRequest) {
  auto dec = [](const can::Frame& f, SdoRequest& m) { return decode_sdo_request(f, m); };
  const SdoRequest s{7, SdoRequestType::kAbort, 0x1111, 9, 3, 0x42, SdoAbortCode::kGeneral};
  expect_rejected(dec, frame(0x601, {0x40, 0x61, 0x60, 0x00}), Status::kWrongDlc, s);
  expect_rejected(dec, frame(0x600, {0x40, 0x61, 0x60, 0, 0, 0, 0, 0}), Status::kInvalidNodeId, s);
  expect_rejected(dec, frame(0x581, {0x40, 0x61, 0x60, 0, 0, 0, 0, 0}), Status::kUnexpectedCobId,
                  s);
  // ccs 7: not defined.
  for (int cmd : {0xE0, 0xE2, 0xFF}) {
    expect_rejected(dec, frame(0x601, {static_cast<std::uint8_t>(cmd), 0x61, 0x60, 0, 0, 0, 0, 0}),
                    Status::kBadCommandSpecifier, s);
  }
  // Segmented download initiate (e = 0), download segment (ccs 0), upload segment (ccs 3), block (5, 6).
  for (int cmd : {0x21, 0x20, 0x00, 0x10, 0x60, 0x70, 0xA0, 0xC0, 0xC4}) {
    expect_rejected(dec, frame(0x601, {static_cast<std::uint8_t>(cmd), 0x61, 0x60, 0, 0, 0, 0, 0}),
                    Status::kUnsupportedTransfer, s);
  }
}

TEST(DecoderErrors, SdoResponse) {
  auto dec = [](const can::Frame& f, SdoResponse& m) { return decode_sdo_response(f, m); };
  const SdoResponse s{7, SdoResponseType::kAbort, 0x1111, 9, 3, 0x42, SdoAbortCode::kGeneral};
  expect_rejected(dec, frame(0x581, {0x60, 0x60, 0x60, 0x00, 0, 0, 0}), Status::kWrongDlc, s);
  expect_rejected(dec, frame(0x580, {0x60, 0x60, 0x60, 0, 0, 0, 0, 0}), Status::kInvalidNodeId, s);
  expect_rejected(dec, frame(0x601, {0x60, 0x60, 0x60, 0, 0, 0, 0, 0}), Status::kUnexpectedCobId,
                  s);
  for (int cmd : {0xE0, 0xFF}) {
    expect_rejected(dec, frame(0x581, {static_cast<std::uint8_t>(cmd), 0x61, 0x60, 0, 0, 0, 0, 0}),
                    Status::kBadCommandSpecifier, s);
  }
  // Segmented upload initiate (0x41), upload segment (scs 0), download segment (scs 1), block (5, 6).
  for (int cmd : {0x41, 0x40, 0x00, 0x20, 0x30, 0xA0, 0xC0}) {
    expect_rejected(dec, frame(0x581, {static_cast<std::uint8_t>(cmd), 0x61, 0x60, 0, 0, 0, 0, 0}),
                    Status::kUnsupportedTransfer, s);
  }
}

TEST(DecoderErrors, SdoEncoderRejectsValueWiderThanSize) {
  can::Frame f = frame(0x123, {9});
  const can::Frame before = f;
  EXPECT_EQ(
      encode_sdo_request(
          SdoRequest{1, SdoRequestType::kDownload, 0x6060, 0, 1, 0x100, SdoAbortCode::kNone}, f),
      Status::kOutOfRange);
  EXPECT_EQ(encode_sdo_request(
                SdoRequest{1, SdoRequestType::kDownload, 0x6060, 0, 5, 1, SdoAbortCode::kNone}, f),
            Status::kOutOfRange);
  EXPECT_EQ(encode_sdo_response(SdoResponse{1, SdoResponseType::kUploadData, 0x6041, 0, 2, 0x10000,
                                            SdoAbortCode::kNone},
                                f),
            Status::kOutOfRange);
  EXPECT_EQ(encode_sdo_request(
                SdoRequest{0, SdoRequestType::kUpload, 0x6041, 0, 0, 0, SdoAbortCode::kNone}, f),
            Status::kInvalidNodeId);
  EXPECT_EQ(
      encode_sdo_request(
          SdoRequest{1, static_cast<SdoRequestType>(9), 0x6041, 0, 0, 0, SdoAbortCode::kNone}, f),
      Status::kOutOfRange);
  EXPECT_EQ(f, before);
}

TEST(DecoderErrors, SdoDecodesIgnoreUnusedBytesAndTakeIndicatedSize) {
  SdoRequest r{};
  // 1 byte indicated, junk in the 3 unused bytes: value is the one byte.
  ASSERT_EQ(decode_sdo_request(frame(0x601, {0x2F, 0x60, 0x60, 0x00, 0x0A, 0xAA, 0xBB, 0xCC}), r),
            Status::kOk);
  EXPECT_EQ(r.value, 0x0Au);
  EXPECT_EQ(r.size, 1);
}

TEST(DecoderErrors, CobIdHelpers) {
  std::uint32_t id = 7;
  EXPECT_EQ(make_cob_id(FunctionCode::kTpdo1, 0, id), Status::kInvalidNodeId);
  EXPECT_EQ(make_cob_id(FunctionCode::kTpdo1, 128, id), Status::kInvalidNodeId);
  EXPECT_EQ(id, 7u);
  EXPECT_EQ(make_cob_id(FunctionCode::kTpdo1, 1, id), Status::kOk);
  EXPECT_EQ(id, 0x181u);
  EXPECT_EQ(make_cob_id(FunctionCode::kHeartbeat, 127, id), Status::kOk);
  EXPECT_EQ(id, 0x77Fu);
  for (int n = 0; n < 256; ++n)
    EXPECT_EQ(is_valid_node_id(static_cast<std::uint8_t>(n)), n >= 1 && n <= 127);
}

}  // namespace
}  // namespace minorctl::canopen
