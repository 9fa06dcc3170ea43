// classify() and decode() of received frames against a configured node list.
#include <gtest/gtest.h>

#include "frame_util.hpp"
#include "minorctl/canopen/classify.hpp"

namespace minorctl::canopen {
namespace {

using test::frame;
using test::with_dlc;

NodeList<> three_joints() {
  NodeList<> n;
  EXPECT_EQ(NodeList<>::make_default(3, n), Status::kOk);
  return n;
}

TEST(NodeList, AddValidatesAndKeepsOrder) {
  NodeList<3> n;
  EXPECT_EQ(n.add(0), Status::kInvalidNodeId);
  EXPECT_EQ(n.add(128), Status::kInvalidNodeId);
  EXPECT_EQ(n.add(12), Status::kOk);
  EXPECT_EQ(n.add(5), Status::kOk);
  EXPECT_EQ(n.add(12), Status::kDuplicate);
  EXPECT_EQ(n.add(127), Status::kOk);
  EXPECT_EQ(n.add(9), Status::kCapacityExceeded);
  EXPECT_EQ(n.size(), 3u);
  EXPECT_EQ(n.index_of(5), 1);
  EXPECT_EQ(n.index_of(9), -1);
  NodeList<3> d;
  EXPECT_EQ(NodeList<3>::make_default(4, d), Status::kCapacityExceeded);
  EXPECT_EQ(d.size(), 0u);
}

struct Case {
  can::Frame f;
  MessageType type;
  std::uint8_t node;
  std::int8_t index;
};

TEST(Classify, EveryMessageType) {
  const NodeList<> nodes = three_joints();
  const Case cases[] = {
      {frame(0x000, {0x01, 0x00}), MessageType::kNmt, 0, -1},
      {frame(0x080, {}), MessageType::kSync, 0, -1},
      {frame(0x080, {0x05}), MessageType::kSync, 0, -1},
      {frame(0x082, {0x10, 0x81, 0x11, 0, 0, 0, 0, 0}), MessageType::kEmcy, 2, 1},
      {frame(0x181, {1, 2, 3, 4, 5, 6, 7, 8}), MessageType::kTpdo1, 1, 0},
      {frame(0x203, {0x0F, 0x00, 0x00, 0x00}), MessageType::kRpdo1, 3, 2},
      {frame(0x282, {0x27, 0x06, 0x00, 0x00}), MessageType::kTpdo2, 2, 1},
      {frame(0x581, {0x60, 0x60, 0x60, 0, 0, 0, 0, 0}), MessageType::kSdoResponse, 1, 0},
      {frame(0x603, {0x40, 0x61, 0x60, 0, 0, 0, 0, 0}), MessageType::kSdoRequest, 3, 2},
      {frame(0x701, {0x00}), MessageType::kHeartbeat, 1, 0},
  };
  for (const auto& c : cases) {
    Classified out{};
    ASSERT_EQ(classify(c.f, nodes, out), Status::kOk) << can::to_candump(c.f);
    EXPECT_EQ(out.type, c.type) << can::to_candump(c.f);
    EXPECT_EQ(out.node, c.node);
    EXPECT_EQ(out.node_index, c.index);
    Message m{};
    EXPECT_EQ(decode(c.f, nodes, m), Status::kOk) << can::to_candump(c.f);
    EXPECT_EQ(m.what, out);
  }
}

TEST(Classify, Errors) {
  const NodeList<> nodes = three_joints();
  const std::pair<can::Frame, Status> cases[] = {
      {frame(0x800, {}), Status::kUnknownCobId},
      {frame(0xFFFFFFFF, {}), Status::kUnknownCobId},
      {with_dlc(frame(0x181, {}), 9), Status::kWrongDlc},
      {frame(0x100, {0, 0, 0, 0, 0, 0}), Status::kUnknownCobId},        // TIME: not used
      {frame(0x301, {0, 0}), Status::kUnknownCobId},                    // RPDO2: not mapped
      {frame(0x381, {0, 0}), Status::kUnknownCobId},                    // TPDO3
      {frame(0x7E5, {0, 0, 0, 0, 0, 0, 0, 0}), Status::kUnknownCobId},  // LSS
      {frame(0x001, {}), Status::kUnknownCobId},
      {frame(0x180, {1, 2, 3, 4, 5, 6, 7, 8}), Status::kInvalidNodeId},
      {frame(0x700, {0}), Status::kInvalidNodeId},
      {frame(0x184, {1, 2, 3, 4, 5, 6, 7, 8}), Status::kUnknownNode},
      {frame(0x77F, {0}), Status::kUnknownNode},
      {frame(0x181, {1, 2, 3, 4}), Status::kWrongDlc},
      {frame(0x201, {1, 2, 3, 4, 5}), Status::kWrongDlc},
      {frame(0x000, {0x01}), Status::kWrongDlc},
      {frame(0x080, {1, 2}), Status::kWrongDlc},
      {frame(0x581, {0x60}), Status::kWrongDlc},
      {frame(0x701, {}), Status::kWrongDlc},
  };
  for (const auto& [f, expected] : cases) {
    Classified out{MessageType::kHeartbeat, 99, 42};
    EXPECT_EQ(classify(f, nodes, out), expected) << can::to_candump(f);
    EXPECT_EQ(out, (Classified{MessageType::kHeartbeat, 99, 42}));
  }
}

TEST(Decode, ContentErrorsAfterAValidClassification) {
  const NodeList<> nodes = three_joints();
  Message sentinel{};
  sentinel.what = Classified{MessageType::kSync, 77, 7};
  sentinel.tpdo1.position_actual_inc = 12345;
  const std::pair<can::Frame, Status> cases[] = {
      {frame(0x000, {0x03, 0x00}), Status::kReservedNmtCommand},
      {frame(0x000, {0x01, 0x80}), Status::kInvalidNodeId},
      {frame(0x080, {0}), Status::kOutOfRange},
      {frame(0x701, {0x06}), Status::kReservedNmtState},
      {frame(0x601, {0xE0, 0, 0, 0, 0, 0, 0, 0}), Status::kBadCommandSpecifier},
      {frame(0x581, {0x41, 0, 0, 0, 0, 0, 0, 0}), Status::kUnsupportedTransfer},
  };
  for (const auto& [f, expected] : cases) {
    Message m = sentinel;
    EXPECT_EQ(decode(f, nodes, m), expected) << can::to_candump(f);
    EXPECT_TRUE(m == sentinel);
  }
}

TEST(Decode, PayloadsOfAConfiguredNodeList) {
  NodeList<> nodes;
  ASSERT_EQ(nodes.add(10), Status::kOk);
  ASSERT_EQ(nodes.add(4), Status::kOk);
  Message m{};
  ASSERT_EQ(decode(frame(0x184, {0x00, 0x00, 0x04, 0x00, 0xFF, 0xFF, 0xFF, 0xFF}), nodes, m),
            Status::kOk);
  EXPECT_EQ(m.what, (Classified{MessageType::kTpdo1, 4, 1}));
  EXPECT_EQ(m.tpdo1, (Tpdo1{4, 262144, -1}));
  ASSERT_EQ(decode(frame(0x28A, {0x27, 0x06, 0xF4, 0x01}), nodes, m), Status::kOk);
  EXPECT_EQ(m.what, (Classified{MessageType::kTpdo2, 10, 0}));
  EXPECT_EQ(m.tpdo2, (Tpdo2{10, 0x0627, 500}));
  EXPECT_EQ(m.tpdo1, Tpdo1{});  // only the named payload is filled
  ASSERT_EQ(decode(frame(0x08A, {0x50, 0x82, 0x11, 0, 0, 0, 0, 0}), nodes, m), Status::kOk);
  EXPECT_EQ(m.emcy.error_code, emcy_code::kRpdoTimeout);
  ASSERT_EQ(decode(frame(0x000, {0x82, 0x04}), nodes, m), Status::kOk);
  EXPECT_EQ(m.nmt, (NmtMessage{NmtCommand::kResetCommunication, 4}));
}

TEST(Nmt, SlaveStateTransitions) {
  using S = NmtState;
  using C = NmtCommand;
  EXPECT_EQ(nmt_next_state(S::kPreOperational, C::kStart), S::kOperational);
  EXPECT_EQ(nmt_next_state(S::kOperational, C::kStop), S::kStopped);
  EXPECT_EQ(nmt_next_state(S::kStopped, C::kEnterPreOperational), S::kPreOperational);
  EXPECT_EQ(nmt_next_state(S::kStopped, C::kStart), S::kOperational);
  EXPECT_EQ(nmt_next_state(S::kOperational, C::kResetNode), S::kBootUp);
  EXPECT_EQ(nmt_next_state(S::kPreOperational, C::kResetCommunication), S::kBootUp);
  EXPECT_EQ(nmt_next_state(S::kBootUp, C::kStart), S::kBootUp);
  EXPECT_TRUE(nmt_addresses(NmtMessage{C::kStart, 0}, 5));
  EXPECT_TRUE(nmt_addresses(NmtMessage{C::kStart, 5}, 5));
  EXPECT_FALSE(nmt_addresses(NmtMessage{C::kStart, 6}, 5));
}

}  // namespace
}  // namespace minorctl::canopen
