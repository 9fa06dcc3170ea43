// The driver skeleton of board_can.hpp against a fake register set with call counters: the seam a
// real bxCAN/FDCAN driver fills in compiles, satisfies the Transport concept and behaves like one.
#include "minorctl/board/board_can.hpp"

#include <gtest/gtest.h>

#include <deque>
#include <utility>

namespace minorctl::board {
namespace {

struct FakeRegisters {
  int free_mailboxes = 3;
  int writes = 0;
  bool overrun = false;
  std::deque<can::Frame> rx;  // host-only fake: the driver itself never allocates

  bool tx_mailbox_free() { return free_mailboxes > 0; }
  void write_tx_mailbox(const can::Frame&) {
    --free_mailboxes;
    ++writes;
  }
  bool read_rx_fifo(can::Frame& out, std::uint64_t& stamp_ns) {
    if (rx.empty()) return false;
    out = rx.front();
    rx.pop_front();
    stamp_ns = 42;
    return true;
  }
  bool rx_overrun() { return std::exchange(overrun, false); }
};

static_assert(can::Transport<ControllerCan<FakeRegisters>>);

TEST(ControllerCan, ReportsBufferFullWhenNoMailboxFrees) {
  FakeRegisters registers;
  registers.free_mailboxes = 1;
  ControllerCan<FakeRegisters> can(registers);
  can::Frame frame{};
  frame.id = 0x201;
  EXPECT_EQ(can.send(frame), can::IoStatus::kOk);
  EXPECT_EQ(can.send(frame), can::IoStatus::kBufferFull);
  EXPECT_EQ(registers.writes, 1);
}

TEST(ControllerCan, ReportsHardwareOverrunBeforeTheFrames) {
  FakeRegisters registers;
  registers.overrun = true;
  can::Frame frame{};
  frame.id = 0x181;
  registers.rx.push_back(frame);
  ControllerCan<FakeRegisters> can(registers);
  can::Received got{};
  ASSERT_EQ(can.receive(got, 0), can::IoStatus::kOk);
  EXPECT_EQ(got.event, can::BusEvent::kControllerProblem);
  ASSERT_EQ(can.receive(got, 0), can::IoStatus::kOk);
  EXPECT_EQ(got.frame.id, 0x181u);
  EXPECT_EQ(got.timestamp_ns, 42u);
  EXPECT_EQ(can.receive(got, 0), can::IoStatus::kTimeout);
}

}  // namespace
}  // namespace minorctl::board
