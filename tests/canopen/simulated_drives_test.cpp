// canopen::SimulatedDrives, the plant's side of CiA 402: the conversions it does with each
// drive's own scaling, computed here from the definitions (per-mille of the rated torque,
// increments per revolution), and what it tells the plant (SYNC, brakes, every RPDO1 in).
#include "minorctl/canopen/simulated_drives.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

#include "minorctl/canopen/pdo.hpp"

namespace {

using namespace minorctl;

canopen::SimulatedDriveConfig config(std::uint8_t node, std::uint32_t rated_mNm, std::uint32_t inc,
                                     std::uint32_t revs) {
  canopen::SimulatedDriveConfig c;
  c.node = node;
  c.rated_torque_mNm = rated_mNm;
  c.encoder_increments = inc;
  c.motor_revolutions = revs;
  return c;
}

// Boot, start and enable every drive by frames (NMT start, then the controlword sequence).
void enable(canopen::SimulatedDrives<>& d, can::Outbox<64>& out) {
  d.boot(0, out);
  d.on_frame(can::Frame{0x000, 2, {0x01, 0x00}}, 0, out);  // NMT start all
  for (std::size_t i = 0; i < d.size();
       ++i) {  // SDO download 0x6060:00 = 10 (cyclic synchronous torque)
    d.on_frame(can::Frame{0x600u + d[i].node(), 8, {0x2F, 0x60, 0x60, 0x00, 0x0A, 0, 0, 0}}, 0,
               out);
  }
  for (const std::uint16_t cw : {std::uint16_t{0x06}, std::uint16_t{0x07}, std::uint16_t{0x0F}}) {
    for (std::size_t i = 0; i < d.size(); ++i) {
      can::Frame f;
      ASSERT_EQ(canopen::encode_rpdo1(canopen::Rpdo1{d[i].node(), cw, 0}, f), canopen::Status::kOk);
      d.on_frame(f, 0, out);
    }
    d.latch(out);
    out.clear();
  }
}

TEST(SimulatedDrives, TorqueIsEachDrivesPermilleOfItsOwnRatedTorque) {
  canopen::SimulatedDrives<> d;
  ASSERT_TRUE(d.add(config(1, 200'000, 1u << 20, 1)));
  ASSERT_TRUE(d.add(config(2, 50'000, 4096, 3)));
  can::Outbox<64> out;
  enable(d, out);
  for (std::size_t i = 0; i < d.size(); ++i)
    ASSERT_EQ(d[i].state(), canopen::DriveState::kOperationEnabled);
  for (std::size_t i = 0; i < d.size(); ++i) {
    can::Frame f;
    ASSERT_EQ(canopen::encode_rpdo1(
                  canopen::Rpdo1{d[i].node(), 0x0F, std::int16_t(i == 0 ? 250 : -40)}, f),
              canopen::Status::kOk);
    d.on_frame(f, 0, out);
  }
  EXPECT_TRUE(d.all_commanded());
  d.latch(out);
  EXPECT_FALSE(d.all_commanded());
  Eigen::Vector2d tau;
  d.torques_Nm(tau);
  EXPECT_DOUBLE_EQ(tau[0], 0.250 * 200.0);  // 250 per mille of 200 N m
  EXPECT_DOUBLE_EQ(tau[1], -0.040 * 50.0);
  EXPECT_EQ(d.braked_mask(), 0u);
}

TEST(SimulatedDrives, FeedbackIsInEachDrivesIncrements) {
  canopen::SimulatedDrives<> d;
  ASSERT_TRUE(d.add(config(1, 200'000, 1u << 20, 1)));
  ASSERT_TRUE(d.add(config(2, 50'000, 4096, 3)));
  can::Outbox<64> out;
  enable(d, out);
  d.send_feedback(Eigen::Vector2d(M_PI / 2, -M_PI), Eigen::Vector2d(2 * M_PI, M_PI / 3), out);
  ASSERT_EQ(out.size(), 2u);
  canopen::Tpdo1 t{};
  ASSERT_EQ(canopen::decode_tpdo1(out[0], t), canopen::Status::kOk);
  EXPECT_EQ(t.position_actual_inc, 1 << 18);        // a quarter turn of 2^20 increments
  EXPECT_EQ(t.velocity_actual_inc_per_s, 1 << 20);  // one turn per second
  ASSERT_EQ(canopen::decode_tpdo1(out[1], t), canopen::Status::kOk);
  EXPECT_EQ(t.position_actual_inc,
            -(4096 / 3 / 2) - 1);  // half a turn of 4096/3 increments per turn: -682.67 -> -683
  EXPECT_EQ(t.velocity_actual_inc_per_s, 228);  // 4096 / 3 / 6 = 227.6 -> 228
}

TEST(SimulatedDrives, ASyncIsReportedOnlyWhenNoDriveFoundItMalformed) {
  canopen::SimulatedDrives<> d;
  ASSERT_TRUE(d.add(config(1, 200'000, 1u << 20, 1)));
  can::Outbox<64> out;
  d.boot(0, out);
  EXPECT_TRUE(d.on_frame(can::Frame{0x080, 0, {}}, 0, out));
  EXPECT_FALSE(d.on_frame(can::Frame{0x080, 2, {1, 2}}, 0, out));  // SYNC with dlc 2
  EXPECT_EQ(d.malformed_frames(), 1u);
  EXPECT_FALSE(d.on_frame(can::Frame{0x181, 8, {}}, 0, out));  // not a SYNC
}

TEST(SimulatedDrives, BrakesHoldEveryJointWhosePowerStageIsOff) {
  canopen::SimulatedDrives<> d;
  ASSERT_TRUE(d.add(config(1, 200'000, 1u << 20, 1)));
  ASSERT_TRUE(d.add(config(2, 200'000, 1u << 20, 1)));
  can::Outbox<64> out;
  d.boot(0, out);
  EXPECT_EQ(d.braked_mask(), 0b11u);
  enable(d, out);
  EXPECT_EQ(d.braked_mask(), 0u);
  d.fault_all(canopen::emcy_code::kGeneric, canopen::error_register::kGeneric, out);
  EXPECT_EQ(d.braked_mask(), 0b11u);
  EXPECT_EQ(d.faults(), 2u);
}

TEST(SimulatedDrives, RefusesMoreDrivesThanItsCapacity) {
  canopen::SimulatedDrives<2> d;
  EXPECT_TRUE(d.add(config(1, 1, 1, 1)));
  EXPECT_TRUE(d.add(config(2, 1, 1, 1)));
  EXPECT_FALSE(d.add(config(3, 1, 1, 1)));
  EXPECT_EQ(d.size(), 2u);
}

}  // namespace
