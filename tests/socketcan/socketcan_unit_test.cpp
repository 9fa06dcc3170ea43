// The SocketCAN paths that vcan rarely or never takes: the send retry loop against a scripted fake
// of the system calls (ENOBUFS, EAGAIN, EINTR, short writes), the error-frame decoder, the filter
// builder, and opening where the kernel has no CAN at all.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "minorctl/platform/detail/send_retry.hpp"
#include "minorctl/platform/socketcan.hpp"

namespace {

using minorctl::can::BusEvent;
using minorctl::can::IoStatus;
using minorctl::platform::CanIdFilter;
using minorctl::platform::SendRetryPolicy;
using minorctl::platform::SocketCan;
using minorctl::platform::SocketCanCounters;
using minorctl::platform::SocketCanError;
namespace mp = minorctl::platform;

// Plays back one scripted result per write: a byte count, or -errno.
struct ScriptedSys {
  std::vector<long> results;
  std::size_t calls = 0;
  int waits_writable = 0;
  int sleeps = 0;
  std::int64_t waited_us = 0;

  long write(const void*, std::size_t size, int& error_number) {
    const long r = calls < results.size() ? results[calls] : static_cast<long>(size);
    ++calls;
    if (r < 0) {
      error_number = static_cast<int>(-r);
      return -1;
    }
    return r;
  }
  void wait_writable(std::int32_t timeout_us) {
    ++waits_writable;
    waited_us += timeout_us;
  }
  void sleep(std::int32_t duration_us) {
    ++sleeps;
    waited_us += duration_us;
  }
};

constexpr std::size_t kFrameBytes = 16;  // sizeof(struct can_frame)
const std::array<std::uint8_t, kFrameBytes> kBytes{};

IoStatus send(ScriptedSys& sys, SocketCanCounters& counters, int& err,
              SendRetryPolicy policy = {}) {
  return mp::detail::send_with_retry(sys, kBytes.data(), kBytes.size(), policy, counters, err);
}

TEST(SocketCanSend, AcceptsAWholeFrameAtOnce) {
  ScriptedSys sys{{16}};
  SocketCanCounters c;
  int err = 0;
  EXPECT_EQ(send(sys, c, err), IoStatus::kOk);
  EXPECT_EQ(sys.calls, 1u);
  EXPECT_EQ(c.tx_frames, 1u);
  EXPECT_EQ(c.tx_errors, 0u);
}

TEST(SocketCanSend, TreatsAShortWriteAsAnErrorNotASuccess) {
  ScriptedSys sys{{8}};
  SocketCanCounters c;
  int err = 0;
  EXPECT_EQ(send(sys, c, err), IoStatus::kIoError);
  EXPECT_EQ(c.tx_frames, 0u);
  EXPECT_EQ(c.tx_short_writes, 1u);
  EXPECT_EQ(c.tx_errors, 1u);
  EXPECT_EQ(sys.calls, 1u) << "a partial frame must not be completed by a second write";
}

TEST(SocketCanSend, RetriesEnobufsBoundedlyThenSucceeds) {
  ScriptedSys sys{{-ENOBUFS, -ENOBUFS, 16}};
  SocketCanCounters c;
  int err = 0;
  EXPECT_EQ(send(sys, c, err, {4, 100}), IoStatus::kOk);
  EXPECT_EQ(c.tx_enobufs_retries, 2u);
  EXPECT_EQ(sys.sleeps, 2);
  EXPECT_EQ(c.tx_frames, 1u);
}

TEST(SocketCanSend, GivesUpWithBufferFullAfterTheRetries) {
  ScriptedSys sys{std::vector<long>(100, -ENOBUFS)};
  SocketCanCounters c;
  int err = 0;
  EXPECT_EQ(send(sys, c, err, {3, 250}), IoStatus::kBufferFull);
  EXPECT_EQ(sys.calls, 4u);  // the first try and three retries
  EXPECT_EQ(c.tx_enobufs_retries, 3u);
  EXPECT_EQ(c.tx_buffer_full, 1u);
  EXPECT_EQ(sys.waited_us, 3 * 250) << "the time a send may block is retries * retry_wait_us";
  EXPECT_EQ(err, ENOBUFS);
}

TEST(SocketCanSend, WaitsForPolloutOnEagain) {
  ScriptedSys sys{{-EAGAIN, 16}};
  SocketCanCounters c;
  int err = 0;
  EXPECT_EQ(send(sys, c, err), IoStatus::kOk);
  EXPECT_EQ(sys.waits_writable, 1);
  EXPECT_EQ(c.tx_eagain_retries, 1u);
}

TEST(SocketCanSend, RestartsAfterEintrWithoutUsingARetry) {
  ScriptedSys sys{{-EINTR, -EINTR, 16}};
  SocketCanCounters c;
  int err = 0;
  EXPECT_EQ(send(sys, c, err, {0, 100}), IoStatus::kOk);
  EXPECT_EQ(c.interrupted, 2u);
  EXPECT_EQ(sys.waits_writable + sys.sleeps, 0);
}

TEST(SocketCanSend, BoundsEintrRestartsToo) {
  ScriptedSys sys{std::vector<long>(1000, -EINTR)};
  SocketCanCounters c;
  int err = 0;
  EXPECT_EQ(send(sys, c, err), IoStatus::kIoError);
  EXPECT_LE(sys.calls, 1u + mp::detail::kMaxEintrRestarts);
}

TEST(SocketCanSend, ReportsADownInterfaceAsNotOpen) {
  ScriptedSys sys{{-ENETDOWN}};
  SocketCanCounters c;
  int err = 0;
  EXPECT_EQ(send(sys, c, err), IoStatus::kNotOpen);
  EXPECT_EQ(err, ENETDOWN);
  EXPECT_EQ(c.tx_errors, 1u);
}

// --- error frames ---------------------------------------------------------------------------------
std::array<std::uint8_t, 8> crtl(std::uint8_t status) { return {0, status, 0, 0, 0, 0, 0, 0}; }

TEST(SocketCanBusEvents, DecodesEachErrorClass) {
  const std::array<std::uint8_t, 8> none{};
  EXPECT_EQ(mp::decode_bus_event(mp::kCanErrBusOff, none), BusEvent::kBusOff);
  EXPECT_EQ(mp::decode_bus_event(mp::kCanErrController, crtl(mp::kCanErrCrtlTxPassive)),
            BusEvent::kErrorPassive);
  EXPECT_EQ(mp::decode_bus_event(mp::kCanErrController, crtl(mp::kCanErrCrtlRxPassive)),
            BusEvent::kErrorPassive);
  EXPECT_EQ(mp::decode_bus_event(mp::kCanErrController, crtl(mp::kCanErrCrtlRxWarning)),
            BusEvent::kErrorWarning);
  EXPECT_EQ(mp::decode_bus_event(mp::kCanErrController, crtl(mp::kCanErrCrtlTxWarning)),
            BusEvent::kErrorWarning);
  EXPECT_EQ(mp::decode_bus_event(mp::kCanErrController, crtl(mp::kCanErrCrtlRxOverflow)),
            BusEvent::kControllerProblem);
  EXPECT_EQ(mp::decode_bus_event(mp::kCanErrController, crtl(mp::kCanErrCrtlActive)),
            BusEvent::kRestarted);
  EXPECT_EQ(mp::decode_bus_event(mp::kCanErrRestarted, none), BusEvent::kRestarted);
  EXPECT_EQ(mp::decode_bus_event(mp::kCanErrTxTimeout, none), BusEvent::kControllerProblem);
  EXPECT_EQ(mp::decode_bus_event(mp::kCanErrLostArbitration, none), BusEvent::kLostArbitration);
  EXPECT_EQ(mp::decode_bus_event(mp::kCanErrNoAck, none), BusEvent::kNoAck);
  EXPECT_EQ(mp::decode_bus_event(mp::kCanErrTransceiver, none), BusEvent::kTransceiver);
  EXPECT_EQ(mp::decode_bus_event(mp::kCanErrProtocol | mp::kCanErrBusError, none),
            BusEvent::kProtocolViolation);
  EXPECT_EQ(mp::decode_bus_event(mp::kCanErrCounters, none), BusEvent::kOther);
}

TEST(SocketCanBusEvents, ReportsTheMostSevereConditionOfAFrame) {
  // Drivers report bus-off together with the controller state and protocol details.
  EXPECT_EQ(mp::decode_bus_event(mp::kCanErrBusOff | mp::kCanErrController | mp::kCanErrProtocol,
                                 crtl(mp::kCanErrCrtlTxPassive)),
            BusEvent::kBusOff);
  EXPECT_EQ(mp::decode_bus_event(mp::kCanErrController | mp::kCanErrProtocol | mp::kCanErrBusError,
                                 crtl(mp::kCanErrCrtlTxWarning | mp::kCanErrCrtlTxPassive)),
            BusEvent::kErrorPassive);
  // data[1] only means something with the controller class set.
  EXPECT_EQ(mp::decode_bus_event(mp::kCanErrLostArbitration, crtl(mp::kCanErrCrtlTxPassive)),
            BusEvent::kLostArbitration);
}

// --- filters ----------------------------------------------------------------------------------------
TEST(SocketCanFilter, BuildsFunctionCodePlusNodeIds) {
  CanIdFilter f;
  const std::array<std::uint8_t, 3> nodes{1, 2, 7};
  EXPECT_TRUE(f.add_nodes(0x180, nodes));
  EXPECT_TRUE(f.add(0x080));
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f.entries()[0].id, 0x181u);
  EXPECT_EQ(f.entries()[2].id, 0x187u);
  EXPECT_EQ(f.entries()[2].mask, 0x7FFu);
  EXPECT_EQ(f.entries()[3].id, 0x080u);
  EXPECT_TRUE(f.valid());
}

TEST(SocketCanFilter, RefusesIdsBeyondElevenBitsAndOverflow) {
  CanIdFilter f;
  EXPECT_FALSE(f.add(0x800));
  EXPECT_FALSE(f.valid());
  CanIdFilter full;
  for (std::uint32_t i = 0; i < CanIdFilter::kCapacity; ++i) EXPECT_TRUE(full.add(i));
  EXPECT_TRUE(full.valid());
  EXPECT_FALSE(full.add(0x100));
  EXPECT_FALSE(full.valid()) << "a filter that lost an entry must not be installed";
}

// --- opening ----------------------------------------------------------------------------------------
TEST(SocketCanOpen, NamesTheReasonWhereTheKernelHasNoCan) {
  const int fd = ::socket(PF_CAN, SOCK_RAW, 1 /* CAN_RAW */);
  if (fd >= 0) {
    ::close(fd);
    GTEST_SKIP() << "this kernel has CAN; the hil tests cover opening";
  }
  SocketCan bus = SocketCan::open("vcan0");
  EXPECT_FALSE(bus.is_open());
  EXPECT_EQ(bus.error(), SocketCanError::kNoCanSupport);
  EXPECT_NE(std::strstr(bus.error_message(), "vcan0"), nullptr) << bus.error_message();
  EXPECT_EQ(bus.send({}), IoStatus::kNotOpen);
  minorctl::can::Received rx;
  EXPECT_EQ(bus.receive(rx, 0), IoStatus::kNotOpen);
}

TEST(SocketCanOpen, RefusesABadInterfaceNameBeforeTouchingTheKernel) {
  SocketCan too_long = SocketCan::open("a_name_longer_than_15");
  EXPECT_EQ(too_long.error(), SocketCanError::kBadInterfaceName);
  EXPECT_NE(std::strstr(too_long.error_message(), "a_name_longer_t"), nullptr)
      << too_long.error_message();
  EXPECT_EQ(SocketCan::open("").error(), SocketCanError::kBadInterfaceName);
}

TEST(SocketCanOpen, ClosedTransportRefusesEverything) {
  SocketCan bus;
  EXPECT_FALSE(bus.is_open());
  EXPECT_EQ(bus.send({}), IoStatus::kNotOpen);
  EXPECT_EQ(bus.set_filter(CanIdFilter{}), SocketCanError::kNotOpen);
  EXPECT_EQ(bus.accept_all(), SocketCanError::kNotOpen);
}

}  // namespace
