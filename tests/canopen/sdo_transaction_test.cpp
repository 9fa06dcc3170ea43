// The SDO client transaction and the SDO server against a fixed object table, separately (with
// hand-written frames) and together.
#include <gtest/gtest.h>

#include "frame_util.hpp"
#include "minorctl/canopen/object_dictionary.hpp"
#include "minorctl/canopen/objects.hpp"
#include "minorctl/canopen/sdo_client.hpp"
#include "minorctl/canopen/sdo_server.hpp"

namespace minorctl::canopen {
namespace {

using test::frame;

static_assert(ObjectDictionary<FixedObjectDictionary<4>>);

FixedObjectDictionary<8> drive_objects() {
  FixedObjectDictionary<8> od;
  using enum ObjectType;
  EXPECT_EQ(od.add({object::kModesOfOperation, 0, {kI8, ObjectAccess::kReadWrite}, 0, 10, 10}),
            Status::kOk);
  EXPECT_EQ(od.add({object::kModesOfOperationDisplay, 0, {kI8, ObjectAccess::kReadOnly}, 0}),
            Status::kOk);
  EXPECT_EQ(od.add({object::kMotorRatedTorque, 0, {kU32, ObjectAccess::kReadOnly}, 1500}),
            Status::kOk);
  EXPECT_EQ(
      od.add({object::kPositionEncoderResolution, 1, {kU32, ObjectAccess::kReadOnly}, 1u << 20}),
      Status::kOk);
  EXPECT_EQ(od.add({object::kPositionEncoderResolution, 2, {kU32, ObjectAccess::kReadOnly}, 1}),
            Status::kOk);
  EXPECT_EQ(od.add({object::kControlword, 0, {kU16, ObjectAccess::kWriteOnly}, 0}), Status::kOk);
  EXPECT_EQ(od.add({object::kTargetTorque, 0, {kI16, ObjectAccess::kReadWrite}, 0, -1000, 1000}),
            Status::kOk);
  return od;
}

struct ServeCase {
  can::Frame request;
  can::Frame response;
};

TEST(SdoServer, AnswersWithHandWrittenFrames) {
  auto od = drive_objects();
  const ServeCase cases[] = {
      // write 0x6060 = 10 -> ack
      {frame(0x601, {0x2F, 0x60, 0x60, 0x00, 0x0A, 0, 0, 0}),
       frame(0x581, {0x60, 0x60, 0x60, 0x00, 0, 0, 0, 0})},
      // write 0x6060 = 9 -> value too low 0x06090032 (range 10..10)
      {frame(0x601, {0x2F, 0x60, 0x60, 0x00, 0x09, 0, 0, 0}),
       frame(0x581, {0x80, 0x60, 0x60, 0x00, 0x32, 0x00, 0x09, 0x06})},
      // write 0x6060 with 2 bytes -> length mismatch 0x06070010
      {frame(0x601, {0x2B, 0x60, 0x60, 0x00, 0x0A, 0, 0, 0}),
       frame(0x581, {0x80, 0x60, 0x60, 0x00, 0x10, 0x00, 0x07, 0x06})},
      // read 0x6076 -> 1500 = 0x05DC
      {frame(0x601, {0x40, 0x76, 0x60, 0x00, 0, 0, 0, 0}),
       frame(0x581, {0x43, 0x76, 0x60, 0x00, 0xDC, 0x05, 0, 0})},
      // read 0x608F:01 -> 2^20
      {frame(0x601, {0x40, 0x8F, 0x60, 0x01, 0, 0, 0, 0}),
       frame(0x581, {0x43, 0x8F, 0x60, 0x01, 0x00, 0x00, 0x10, 0x00})},
      // read 0x608F:03 -> subindex does not exist 0x06090011
      {frame(0x601, {0x40, 0x8F, 0x60, 0x03, 0, 0, 0, 0}),
       frame(0x581, {0x80, 0x8F, 0x60, 0x03, 0x11, 0x00, 0x09, 0x06})},
      // read 0x1234 -> object does not exist 0x06020000
      {frame(0x601, {0x40, 0x34, 0x12, 0x00, 0, 0, 0, 0}),
       frame(0x581, {0x80, 0x34, 0x12, 0x00, 0x00, 0x00, 0x02, 0x06})},
      // write read-only 0x6076 -> 0x06010002
      {frame(0x601, {0x23, 0x76, 0x60, 0x00, 1, 2, 3, 4}),
       frame(0x581, {0x80, 0x76, 0x60, 0x00, 0x02, 0x00, 0x01, 0x06})},
      // read write-only 0x6040 -> 0x06010001
      {frame(0x601, {0x40, 0x40, 0x60, 0x00, 0, 0, 0, 0}),
       frame(0x581, {0x80, 0x40, 0x60, 0x00, 0x01, 0x00, 0x01, 0x06})},
      // write 0x6040 = 0x0F, size not indicated -> ack
      {frame(0x601, {0x22, 0x40, 0x60, 0x00, 0x0F, 0x00, 0xEE, 0xEE}),
       frame(0x581, {0x60, 0x40, 0x60, 0x00, 0, 0, 0, 0})},
      // write 0x6071 = -1001 (0xFC17) -> value too low; = 1001 -> too high 0x06090031
      {frame(0x601, {0x2B, 0x71, 0x60, 0x00, 0x17, 0xFC, 0, 0}),
       frame(0x581, {0x80, 0x71, 0x60, 0x00, 0x32, 0x00, 0x09, 0x06})},
      {frame(0x601, {0x2B, 0x71, 0x60, 0x00, 0xE9, 0x03, 0, 0}),
       frame(0x581, {0x80, 0x71, 0x60, 0x00, 0x31, 0x00, 0x09, 0x06})},
      // write 0x6071 = -1000 -> ack, read back 0xFC18 as 2 bytes
      {frame(0x601, {0x2B, 0x71, 0x60, 0x00, 0x18, 0xFC, 0, 0}),
       frame(0x581, {0x60, 0x71, 0x60, 0x00, 0, 0, 0, 0})},
      {frame(0x601, {0x40, 0x71, 0x60, 0x00, 0, 0, 0, 0}),
       frame(0x581, {0x4B, 0x71, 0x60, 0x00, 0x18, 0xFC, 0, 0})},
      // bad command specifier (ccs 7) -> 0x05040001
      {frame(0x601, {0xE0, 0x60, 0x60, 0x00, 0, 0, 0, 0}),
       frame(0x581, {0x80, 0x60, 0x60, 0x00, 0x01, 0x00, 0x04, 0x05})},
      // segmented download initiate -> 0x05040001 (not supported)
      {frame(0x601, {0x21, 0x60, 0x60, 0x00, 0x10, 0, 0, 0}),
       frame(0x581, {0x80, 0x60, 0x60, 0x00, 0x01, 0x00, 0x04, 0x05})},
      // block upload -> 0x05040001
      {frame(0x601, {0xA0, 0x76, 0x60, 0x00, 0, 0, 0, 0}),
       frame(0x581, {0x80, 0x76, 0x60, 0x00, 0x01, 0x00, 0x04, 0x05})},
  };
  for (const auto& c : cases) {
    can::Frame tx{};
    const SdoServeResult r = sdo_serve(1, c.request, od, tx);
    EXPECT_TRUE(r.send) << can::to_candump(c.request);
    EXPECT_EQ(tx, c.response) << "request " << can::to_candump(c.request);
  }
  std::uint32_t raw = 0;
  ASSERT_TRUE(od.get(object::kControlword, 0, raw));
  EXPECT_EQ(raw, 0x0Fu);
}

TEST(SdoServer, SilentOnForeignFramesWrongDlcAndClientAbort) {
  auto od = drive_objects();
  const can::Frame sentinel = frame(0x7FF, {0xAB});
  can::Frame tx = sentinel;
  EXPECT_EQ(sdo_serve(1, frame(0x602, {0x40, 0x76, 0x60, 0, 0, 0, 0, 0}), od, tx).status,
            Status::kUnexpectedCobId);
  EXPECT_EQ(sdo_serve(1, frame(0x601, {0x40, 0x76, 0x60, 0}), od, tx).status, Status::kWrongDlc);
  const SdoServeResult r = sdo_serve(1, frame(0x601, {0x80, 0x76, 0x60, 0, 0, 0, 4, 5}), od, tx);
  EXPECT_EQ(r.status, Status::kOk);
  EXPECT_FALSE(r.send);
  EXPECT_EQ(sdo_serve(0, frame(0x600, {0x40, 0x76, 0x60, 0, 0, 0, 0, 0}), od, tx).status,
            Status::kInvalidNodeId);
  EXPECT_EQ(tx, sentinel);
}

TEST(FixedObjectDictionary, CapacityAndDuplicates) {
  FixedObjectDictionary<2> od;
  EXPECT_EQ(od.add({0x1000, 0, {ObjectType::kU32, ObjectAccess::kReadOnly}, 1}), Status::kOk);
  EXPECT_EQ(od.add({0x1000, 0, {ObjectType::kU32, ObjectAccess::kReadOnly}, 2}),
            Status::kDuplicate);
  EXPECT_EQ(od.add({0x1001, 0, {ObjectType::kU8, ObjectAccess::kReadOnly}, 0x1FF}), Status::kOk);
  EXPECT_EQ(od.add({0x1002, 0, {ObjectType::kU8, ObjectAccess::kReadOnly}, 0}),
            Status::kCapacityExceeded);
  std::uint32_t raw = 0;
  ASSERT_TRUE(od.get(0x1001, 0, raw));
  EXPECT_EQ(raw, 0xFFu);  // masked to the object's size
  EXPECT_FALSE(od.get(0x1003, 0, raw));
}

constexpr std::uint32_t kTimeout_us = 50'000;

TEST(SdoClient, UploadSucceeds) {
  SdoClient c(kTimeout_us);
  can::Frame tx{};
  ASSERT_EQ(c.start_upload(2, 0x6061, 0, 1, 1000, tx), Status::kOk);
  EXPECT_EQ(tx, frame(0x602, {0x40, 0x61, 0x60, 0x00, 0, 0, 0, 0}));
  EXPECT_EQ(c.state(), SdoClientState::kWaitingUpload);
  // Frames of other nodes and other functions are not consumed.
  EXPECT_FALSE(c.on_frame(frame(0x581, {0x4F, 0x61, 0x60, 0x00, 0x0A, 0, 0, 0}), tx).consumed);
  EXPECT_FALSE(c.on_frame(frame(0x182, {0, 0, 0, 0, 0, 0, 0, 0}), tx).consumed);
  EXPECT_FALSE(c.on_frame(frame(0x582, {0x4F, 0x61, 0x60}), tx).consumed);  // wrong DLC: ignored
  const SdoClientStep s = c.on_frame(frame(0x582, {0x4F, 0x61, 0x60, 0x00, 0x0A, 0, 0, 0}), tx);
  EXPECT_TRUE(s.consumed);
  EXPECT_FALSE(s.send);
  EXPECT_EQ(c.state(), SdoClientState::kDone);
  EXPECT_EQ(c.value(), 10u);
  EXPECT_EQ(c.size(), 1);
}

TEST(SdoClient, DownloadSucceeds) {
  SdoClient c(kTimeout_us);
  can::Frame tx{};
  ASSERT_EQ(c.start_download(1, 0x6060, 0, 10, 1, 0, tx), Status::kOk);
  EXPECT_EQ(tx, frame(0x601, {0x2F, 0x60, 0x60, 0x00, 0x0A, 0, 0, 0}));
  EXPECT_EQ(c.start_upload(1, 0x6061, 0, 1, 0, tx), Status::kBusy);
  c.on_frame(frame(0x581, {0x60, 0x60, 0x60, 0x00, 0, 0, 0, 0}), tx);
  EXPECT_EQ(c.state(), SdoClientState::kDone);
  // A finished client starts the next transfer without a reset.
  EXPECT_EQ(c.start_upload(1, 0x6061, 0, 1, 0, tx), Status::kOk);
}

TEST(SdoClient, ServerAbortIsReported) {
  SdoClient c(kTimeout_us);
  can::Frame tx{};
  ASSERT_EQ(c.start_upload(1, 0x6099, 0, 0, 0, tx), Status::kOk);
  const SdoClientStep s =
      c.on_frame(frame(0x581, {0x80, 0x99, 0x60, 0x00, 0x00, 0x00, 0x02, 0x06}), tx);
  EXPECT_TRUE(s.consumed);
  EXPECT_FALSE(s.send);
  EXPECT_EQ(c.state(), SdoClientState::kServerAborted);
  EXPECT_EQ(c.abort_code(), SdoAbortCode::kObjectDoesNotExist);
}

TEST(SdoClient, TimeoutSendsAbortAtTheDeadlineNotBefore) {
  SdoClient c(kTimeout_us);
  can::Frame tx{};
  ASSERT_EQ(c.start_upload(3, 0x6076, 0, 4, 0xFFFF'0000u, tx), Status::kOk);  // clock about to wrap
  EXPECT_FALSE(c.poll(0xFFFF'0000u + kTimeout_us - 1, tx).send);
  EXPECT_TRUE(c.busy());
  const SdoClientStep s = c.poll(0xFFFF'0000u + kTimeout_us, tx);  // wraps past 2^32
  EXPECT_TRUE(s.send);
  EXPECT_EQ(tx, frame(0x603, {0x80, 0x76, 0x60, 0x00, 0x00, 0x00, 0x04, 0x05}));
  EXPECT_EQ(c.state(), SdoClientState::kClientAborted);
  EXPECT_EQ(c.abort_code(), SdoAbortCode::kTimeout);
  // A late response changes nothing.
  EXPECT_FALSE(c.on_frame(frame(0x583, {0x43, 0x76, 0x60, 0x00, 0xDC, 0x05, 0, 0}), tx).consumed);
  EXPECT_EQ(c.state(), SdoClientState::kClientAborted);
}

struct BadResponse {
  can::Frame rx;
  SdoAbortCode expected;
};

TEST(SdoClient, ProtocolErrorsAbortWithTheRightCode) {
  const BadResponse cases[] = {
      // wrong index echoed: parameter incompatibility 0x06040043
      {frame(0x581, {0x4F, 0x60, 0x60, 0x00, 0x0A, 0, 0, 0}), SdoAbortCode::kParameterIncompatible},
      // wrong subindex
      {frame(0x581, {0x4F, 0x61, 0x60, 0x01, 0x0A, 0, 0, 0}), SdoAbortCode::kParameterIncompatible},
      // download ack to an upload
      {frame(0x581, {0x60, 0x61, 0x60, 0x00, 0, 0, 0, 0}), SdoAbortCode::kBadCommandSpecifier},
      // scs 7
      {frame(0x581, {0xE0, 0x61, 0x60, 0x00, 0, 0, 0, 0}), SdoAbortCode::kBadCommandSpecifier},
      // segmented upload offered
      {frame(0x581, {0x41, 0x61, 0x60, 0x00, 4, 0, 0, 0}), SdoAbortCode::kBadCommandSpecifier},
      // 2 bytes where 1 was expected
      {frame(0x581, {0x4B, 0x61, 0x60, 0x00, 0x0A, 0, 0, 0}), SdoAbortCode::kLengthMismatch},
  };
  for (const auto& bc : cases) {
    SdoClient c(kTimeout_us);
    can::Frame tx{};
    ASSERT_EQ(c.start_upload(1, 0x6061, 0, 1, 0, tx), Status::kOk);
    const SdoClientStep s = c.on_frame(bc.rx, tx);
    EXPECT_TRUE(s.consumed && s.send) << can::to_candump(bc.rx);
    EXPECT_EQ(c.state(), SdoClientState::kClientAborted);
    EXPECT_EQ(c.abort_code(), bc.expected) << can::to_candump(bc.rx);
    SdoRequest abort{};
    ASSERT_EQ(decode_sdo_request(tx, abort), Status::kOk);
    EXPECT_EQ(abort.type, SdoRequestType::kAbort);
    EXPECT_EQ(abort.abort_code, bc.expected);
    EXPECT_EQ(abort.index, 0x6061);
  }
}

TEST(SdoClient, RejectsBadArguments) {
  SdoClient c;
  can::Frame tx{};
  EXPECT_EQ(c.start_upload(0, 0x6061, 0, 0, 0, tx), Status::kInvalidNodeId);
  EXPECT_EQ(c.start_upload(1, 0x6061, 0, 5, 0, tx), Status::kOutOfRange);
  EXPECT_EQ(c.start_download(1, 0x6060, 0, 0x100, 1, 0, tx), Status::kOutOfRange);
  EXPECT_EQ(c.start_download(1, 0x6060, 0, 1, 0, 0, tx), Status::kOutOfRange);
  EXPECT_EQ(c.state(), SdoClientState::kIdle);
}

TEST(SdoClientServer, StartUpConfigurationSequence) {
  // The controller's start-up reads (docs/protocol.md) against the server, frame by frame.
  auto od = drive_objects();
  SdoClient c(kTimeout_us);
  can::Frame req{}, rsp{};
  auto run = [&]() {
    const SdoServeResult r = sdo_serve(1, req, od, rsp);
    ASSERT_TRUE(r.send);
    const SdoClientStep s = c.on_frame(rsp, req);
    EXPECT_TRUE(s.consumed);
    EXPECT_FALSE(s.send);
  };
  ASSERT_EQ(c.start_download(1, object::kModesOfOperation, 0, 10, 1, 0, req), Status::kOk);
  run();
  EXPECT_TRUE(c.done());
  ASSERT_TRUE(od.set(object::kModesOfOperationDisplay, 0, 10));  // the drive follows the mode
  ASSERT_EQ(c.start_upload(1, object::kModesOfOperationDisplay, 0, 1, 10, req), Status::kOk);
  run();
  EXPECT_EQ(c.value(), 10u);
  ASSERT_EQ(c.start_upload(1, object::kMotorRatedTorque, 0, 4, 20, req), Status::kOk);
  run();
  EXPECT_EQ(c.value(), 1500u);
  ASSERT_EQ(c.start_upload(1, object::kPositionEncoderResolution, 1, 4, 30, req), Status::kOk);
  run();
  EXPECT_EQ(c.value(), 1u << 20);
  ASSERT_EQ(c.start_upload(1, object::kPositionEncoderResolution, 2, 4, 40, req), Status::kOk);
  run();
  EXPECT_EQ(c.value(), 1u);
}

}  // namespace
}  // namespace minorctl::canopen
