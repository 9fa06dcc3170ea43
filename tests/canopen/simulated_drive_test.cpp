// canopen::SimulatedDrive alone, fed frames by hand: behaviour that needs no master.
#include <gtest/gtest.h>

#include "minorctl/canopen/simulated_drive.hpp"

namespace {

using namespace minorctl;

can::Frame rpdo1(std::uint8_t node, std::uint16_t controlword, std::int16_t torque_permille) {
  can::Frame f;
  EXPECT_EQ(canopen::encode_rpdo1(canopen::Rpdo1{node, controlword, torque_permille}, f),
            canopen::Status::kOk);
  return f;
}

// Found by tests/fuzz/drive_bus_fuzzer: an SDO read after the RPDO1s had changed 0x6040 was taken
// for an SDO write of the controlword, which re-armed the RPDO timeout.
TEST(SimulatedDrive, SdoReadInOperationDoesNotRearmTheRpdoTimeout) {
  canopen::SimulatedDriveConfig cfg;
  cfg.node = 1;
  cfg.rpdo_timeout_us = 20'000;
  canopen::SimulatedDrive d(cfg);
  can::Outbox<> out;  // what the drive sends is not looked at here; it stays below 16 frames
  std::uint32_t now_us = 1000;
  d.boot(now_us, out);
  can::Frame sdo;
  // CST mode (the drive's only mode) and NMT start, as the master's start-up does.
  ASSERT_EQ(
      canopen::encode_sdo_request(
          canopen::SdoRequest{1, canopen::SdoRequestType::kDownload, 0x6060, 0, 1, 10, {}}, sdo),
      canopen::Status::kOk);
  d.on_frame(sdo, now_us, out);
  can::Frame start;
  ASSERT_EQ(canopen::encode_nmt(canopen::NmtMessage{canopen::NmtCommand::kStart, 1}, start),
            canopen::Status::kOk);
  d.on_frame(start, now_us, out);
  for (const std::uint16_t cw : {std::uint16_t{0x06}, std::uint16_t{0x07}, std::uint16_t{0x0F}}) {
    now_us += 1000;
    ASSERT_EQ(d.on_frame(rpdo1(1, cw, 100), now_us, out), bus::RxVerdict::kUsed);
    d.latch(out);
  }
  ASSERT_EQ(d.state(), canopen::DriveState::kOperationEnabled);
  ASSERT_EQ(d.applied_torque_permille(), 100);
  const std::uint32_t last_rpdo_us = now_us;

  // The controller goes silent; a diagnostic tool reads the statusword halfway through the timeout.
  now_us = last_rpdo_us + 15'000;
  ASSERT_EQ(canopen::encode_sdo_request(
                canopen::SdoRequest{1, canopen::SdoRequestType::kUpload, 0x6041, 0, 0, 0, {}}, sdo),
            canopen::Status::kOk);
  EXPECT_EQ(d.on_frame(sdo, now_us, out), bus::RxVerdict::kUsed);
  d.tick(now_us, out);
  EXPECT_EQ(d.state(), canopen::DriveState::kOperationEnabled);

  now_us = last_rpdo_us + 20'000;  // the timeout counts from the last RPDO1, not from the read
  d.tick(now_us, out);
  EXPECT_EQ(d.state(), canopen::DriveState::kFault);
  EXPECT_EQ(d.applied_torque_permille(), 0);
}

}  // namespace
