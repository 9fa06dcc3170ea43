// odrive/ids.hpp (and the Status names of odrive/status.hpp): the arbitration id
// node_id << 5 | cmd_id, as ODrive's docs/can-protocol states it.
#include <gtest/gtest.h>

#include <string_view>

#include "minorctl/odrive/ids.hpp"

namespace {

using namespace minorctl::odrive;

// docs/can-protocol (odriverobotics/ODrive): "an Axis ID of 0x01 with a command of 0x0C would
// result in a message ID 0x2C".
TEST(OdriveIds, MatchesTheDocumentedExample) {
  std::uint32_t id = 0;
  ASSERT_EQ(make_id(0x01, 0x0C, id), Status::kOk);
  EXPECT_EQ(id, 0x2Cu);
}

TEST(OdriveIds, PutsTheNodeInTheUpperSixBits) {
  std::uint32_t id = 0;
  ASSERT_EQ(make_id(3, Command::kSetInputTorque, id), Status::kOk);
  EXPECT_EQ(id, 0x06Eu);  // 3 * 32 + 14
  ASSERT_EQ(make_id(0x3F, 0x1F, id), Status::kOk);
  EXPECT_EQ(id, 0x7FFu);
  ASSERT_EQ(make_id(0, Command::kHeartbeat, id), Status::kOk);
  EXPECT_EQ(id, 0x001u);
}

TEST(OdriveIds, RefusesANodeOrCommandOutOfRangeAndWritesNothing) {
  std::uint32_t id = 0xABCD;
  EXPECT_EQ(make_id(0x40, 0x01, id), Status::kNodeOutOfRange);
  EXPECT_EQ(make_id(0x01, 0x20, id), Status::kCommandOutOfRange);
  EXPECT_EQ(id, 0xABCDu);
}

TEST(OdriveIds, SplitsEveryElevenBitIdAndBack) {
  for (std::uint32_t id = 0; id <= 0x7FF; ++id) {
    ArbitrationId a;
    ASSERT_EQ(split_id(id, a), Status::kOk);
    EXPECT_EQ(a.node, id / 32);
    EXPECT_EQ(a.command, id % 32);
    std::uint32_t back = 0;
    ASSERT_EQ(make_id(a.node, a.command, back), Status::kOk);
    EXPECT_EQ(back, id);
  }
}

TEST(OdriveIds, RefusesAnIdAboveElevenBits) {
  ArbitrationId a{7, 7};
  EXPECT_EQ(split_id(0x800, a), Status::kIdOutOfRange);
  EXPECT_EQ(a, (ArbitrationId{7, 7}));
}

TEST(OdriveIds, KnowsExactlyTheTorqueControlCommands) {
  int known = 0;
  for (unsigned c = 0; c <= kMaxCommandId; ++c)
    known += is_known_command(static_cast<std::uint8_t>(c)) ? 1 : 0;
  EXPECT_EQ(known, 8);
  for (const int c : {0x01, 0x02, 0x07, 0x09, 0x0B, 0x0E, 0x18, 0x1C}) {
    EXPECT_TRUE(is_known_command(static_cast<std::uint8_t>(c))) << c;
  }
  EXPECT_TRUE(is_drive_to_host(Command::kHeartbeat));
  EXPECT_TRUE(is_drive_to_host(Command::kGetEncoderEstimates));
  EXPECT_TRUE(is_drive_to_host(Command::kGetTorques));
  EXPECT_FALSE(is_drive_to_host(Command::kSetInputTorque));
  EXPECT_FALSE(is_drive_to_host(Command::kEstop));
}

TEST(OdriveStatus, NamesEveryValue) {
  for (unsigned s = 0; s <= static_cast<unsigned>(Status::kInvalidGearing); ++s) {
    EXPECT_NE(std::string_view(to_string(static_cast<Status>(s))), "unknown") << s;
  }
  EXPECT_EQ(std::string_view(to_string(static_cast<Status>(200))), "unknown");
}

}  // namespace
