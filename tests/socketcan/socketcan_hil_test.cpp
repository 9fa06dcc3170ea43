// SocketCan on a real (virtual) CAN interface. Run through tools/scripts/with-vcan, which brings
// up MINORCTL_TEST_IFACE (and MINORCTL_TEST_DOWN_IFACE, created down). Without vcan every test is
// reported SKIPPED with the reason, never passed.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <initializer_list>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "minorctl/platform/socketcan.hpp"
#include "minorctl/platform/socketcan_set.hpp"

namespace {

using minorctl::can::BusEvent;
using minorctl::can::Frame;
using minorctl::can::IoStatus;
using minorctl::can::Received;
using minorctl::platform::CanIdFilter;
using minorctl::platform::SocketCan;
using minorctl::platform::SocketCanError;
using minorctl::platform::SocketCanOptions;
using minorctl::platform::SocketCanSet;
using Clock = std::chrono::steady_clock;

constexpr std::int32_t kWaitUs =
    2'000'000;  // generous: user-mode Linux is slow, never hit when all is well

std::string test_iface() {
  const char* name = std::getenv("MINORCTL_TEST_IFACE");
  return name != nullptr && *name != '\0' ? name : "vcan0";
}

// Empty when CAN sockets work here, else why not.
std::string can_unavailable() {
  if (const char* reason = std::getenv("MINORCTL_VCAN_UNAVAILABLE"); reason != nullptr) {
    return std::string("no vcan: ") + reason;
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) {
    return std::string("socket(AF_CAN) failed (") + std::strerror(errno) +
           "): run under tools/scripts/with-vcan";
  }
  ::close(fd);
  return {};
}

std::string vcan_unavailable() {
  std::string reason = can_unavailable();
  if (reason.empty() && if_nametoindex(test_iface().c_str()) == 0) {
    reason = "no interface " + test_iface() + ": run under tools/scripts/with-vcan";
  }
  return reason;
}

#define SKIP_WITHOUT_CAN()                                     \
  do {                                                         \
    if (const std::string r = can_unavailable(); !r.empty()) { \
      GTEST_SKIP() << r;                                       \
    }                                                          \
  } while (0)

#define SKIP_WITHOUT_VCAN()                                     \
  do {                                                          \
    if (const std::string r = vcan_unavailable(); !r.empty()) { \
      GTEST_SKIP() << r;                                        \
    }                                                           \
  } while (0)

// A plain raw socket for what the transport itself must not do: send error, extended or remote frames.
class RawSocket {
 public:
  explicit RawSocket(const std::string& iface) {
    fd_ = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(if_nametoindex(iface.c_str()));
    if (fd_ >= 0 && ::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
      ::close(fd_);
      fd_ = -1;
    }
  }
  ~RawSocket() {
    if (fd_ >= 0) ::close(fd_);
  }
  RawSocket(const RawSocket&) = delete;
  RawSocket& operator=(const RawSocket&) = delete;
  bool ok() const { return fd_ >= 0; }
  bool send(canid_t id, std::initializer_list<std::uint8_t> bytes) {
    can_frame f{};
    f.can_id = id;
    f.len = static_cast<std::uint8_t>(bytes.size());
    std::copy(bytes.begin(), bytes.end(), f.data);
    return ::write(fd_, &f, sizeof(f)) == static_cast<ssize_t>(sizeof(f));
  }

 private:
  int fd_ = -1;
};

Frame make_frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  Frame f;
  f.id = id;
  f.dlc = static_cast<std::uint8_t>(bytes.size());
  std::copy(bytes.begin(), bytes.end(), f.data.begin());
  return f;
}

SocketCan open_or_fail(const SocketCanOptions& options = {}) {
  SocketCan bus = SocketCan::open(test_iface(), options);
  EXPECT_TRUE(bus.is_open()) << bus.error_message();
  return bus;
}

// Drains whatever earlier tests left queued, so each test sees only its own frames.
void drain(SocketCan& bus) {
  Received rx;
  while (bus.receive(rx, 0) == IoStatus::kOk) {
  }
}

TEST(SocketCanHil, SendsAndReceivesBetweenTwoSockets) {
  SKIP_WITHOUT_VCAN();
  SocketCan tx = open_or_fail();
  SocketCan rx = open_or_fail();
  ASSERT_TRUE(tx.is_open() && rx.is_open());
  const Frame sent = make_frame(0x201, {0x0F, 0x00, 0x34, 0x12});
  ASSERT_EQ(tx.send(sent), IoStatus::kOk);

  Received got;
  ASSERT_EQ(rx.receive(got, kWaitUs), IoStatus::kOk);
  EXPECT_EQ(got.event, BusEvent::kNone);
  EXPECT_EQ(got.frame, sent);
  EXPECT_EQ(tx.counters().tx_frames, 1u);
  EXPECT_EQ(rx.counters().rx_frames, 1u);
  // Without CAN_RAW_RECV_OWN_MSGS the sender does not see its own frame.
  EXPECT_EQ(tx.receive(got, 0), IoStatus::kTimeout);
}

TEST(SocketCanHil, SendsEveryLengthFromZeroToEightWhole) {
  SKIP_WITHOUT_VCAN();
  SocketCan tx = open_or_fail();
  SocketCan rx = open_or_fail();
  ASSERT_TRUE(tx.is_open() && rx.is_open());
  for (std::uint8_t dlc = 0; dlc <= 8; ++dlc) {
    Frame f;
    f.id = 0x180u + dlc;
    f.dlc = dlc;
    for (std::uint8_t i = 0; i < dlc; ++i) f.data[i] = static_cast<std::uint8_t>(0xA0 + i);
    ASSERT_EQ(tx.send(f), IoStatus::kOk) << "dlc " << int{dlc};
    Received got;
    ASSERT_EQ(rx.receive(got, kWaitUs), IoStatus::kOk);
    EXPECT_EQ(got.frame, f) << "dlc " << int{dlc};
  }
  EXPECT_EQ(tx.counters().tx_frames, 9u);
  EXPECT_EQ(tx.counters().tx_short_writes, 0u);
}

TEST(SocketCanHil, RefusesFramesThatAreNotCan20aData) {
  SKIP_WITHOUT_VCAN();
  SocketCan tx = open_or_fail();
  ASSERT_TRUE(tx.is_open());
  EXPECT_EQ(tx.send(make_frame(0x800, {})), IoStatus::kIoError);
  Frame too_long;
  too_long.dlc = 9;
  EXPECT_EQ(tx.send(too_long), IoStatus::kIoError);
  EXPECT_EQ(tx.counters().tx_frames, 0u);
}

TEST(SocketCanHil, ReceivesItsOwnFramesOnlyWhenAsked) {
  SKIP_WITHOUT_VCAN();
  SocketCanOptions own;
  own.receive_own = true;
  SocketCan bus = open_or_fail(own);
  ASSERT_TRUE(bus.is_open());
  ASSERT_EQ(bus.send(make_frame(0x080, {})), IoStatus::kOk);
  Received got;
  ASSERT_EQ(bus.receive(got, kWaitUs), IoStatus::kOk);
  EXPECT_EQ(got.frame.id, 0x080u);
}

TEST(SocketCanHil, KernelFilterDropsIdsOfOtherNodesAndFunctions) {
  SKIP_WITHOUT_VCAN();
  SocketCan tx = open_or_fail();
  SocketCan rx = open_or_fail();
  ASSERT_TRUE(tx.is_open() && rx.is_open());
  CanIdFilter filter;
  const std::array<std::uint8_t, 2> nodes{1, 2};
  ASSERT_TRUE(filter.add_nodes(0x180, nodes));  // TPDO1 of nodes 1 and 2
  ASSERT_TRUE(filter.add(0x080));               // and SYNC
  ASSERT_EQ(rx.set_filter(filter), SocketCanError::kNone);

  ASSERT_EQ(tx.send(make_frame(0x183, {3})), IoStatus::kOk);  // node 3: not ours
  ASSERT_EQ(tx.send(make_frame(0x281, {1})), IoStatus::kOk);  // TPDO2 of node 1: not asked for
  ASSERT_EQ(tx.send(make_frame(0x182, {2})), IoStatus::kOk);
  ASSERT_EQ(tx.send(make_frame(0x080, {})), IoStatus::kOk);

  Received got;
  ASSERT_EQ(rx.receive(got, kWaitUs), IoStatus::kOk);
  EXPECT_EQ(got.frame.id, 0x182u) << "0x183 and 0x281 must have been filtered out by the kernel";
  ASSERT_EQ(rx.receive(got, kWaitUs), IoStatus::kOk);
  EXPECT_EQ(got.frame.id, 0x080u);
  EXPECT_EQ(rx.receive(got, 100'000), IoStatus::kTimeout);

  // Back to everything: the next 0x183 arrives.
  ASSERT_EQ(rx.accept_all(), SocketCanError::kNone);
  ASSERT_EQ(tx.send(make_frame(0x183, {3})), IoStatus::kOk);
  ASSERT_EQ(rx.receive(got, kWaitUs), IoStatus::kOk);
  EXPECT_EQ(got.frame.id, 0x183u);
}

TEST(SocketCanHil, EmptyFilterPassesBusEventsOnly) {
  SKIP_WITHOUT_VCAN();
  RawSocket raw(test_iface());
  SocketCan rx = open_or_fail();
  ASSERT_TRUE(raw.ok() && rx.is_open());
  ASSERT_EQ(rx.set_filter(CanIdFilter{}), SocketCanError::kNone);
  ASSERT_TRUE(raw.send(0x181, {1}));
  ASSERT_TRUE(raw.send(CAN_ERR_FLAG | CAN_ERR_BUSOFF, {0, 0, 0, 0, 0, 0, 0, 0}));
  Received got;
  ASSERT_EQ(rx.receive(got, kWaitUs), IoStatus::kOk);
  EXPECT_EQ(got.event, BusEvent::kBusOff);
}

TEST(SocketCanHil, SkipsExtendedAndRemoteFramesAndCountsThem) {
  SKIP_WITHOUT_VCAN();
  RawSocket raw(test_iface());
  SocketCan rx = open_or_fail();
  ASSERT_TRUE(raw.ok() && rx.is_open());
  ASSERT_TRUE(raw.send(CAN_EFF_FLAG | 0x181, {1}));
  ASSERT_TRUE(raw.send(CAN_RTR_FLAG | 0x701, {}));
  ASSERT_TRUE(raw.send(0x701, {0x05}));
  Received got;
  ASSERT_EQ(rx.receive(got, kWaitUs), IoStatus::kOk);
  EXPECT_EQ(got.frame, make_frame(0x701, {0x05}));
  EXPECT_EQ(rx.counters().rx_ignored, 2u);

  // An exact-ID filter does not let an extended or remote frame of the same number through.
  CanIdFilter filter;
  ASSERT_TRUE(filter.add(0x181));
  ASSERT_EQ(rx.set_filter(filter), SocketCanError::kNone);
  ASSERT_TRUE(raw.send(CAN_EFF_FLAG | 0x181, {1}));
  EXPECT_EQ(rx.receive(got, 100'000), IoStatus::kTimeout);
  EXPECT_EQ(rx.counters().rx_ignored, 2u)
      << "the kernel filter, not the transport, must have dropped it";
}

TEST(SocketCanHil, ReceiveTimesOutAfterTheTimeoutNotBeforeAndNotNever) {
  SKIP_WITHOUT_VCAN();
  SocketCan rx = open_or_fail();
  ASSERT_TRUE(rx.is_open());
  ASSERT_EQ(rx.set_filter(CanIdFilter{}), SocketCanError::kNone);  // nothing else may wake it
  drain(rx);
  constexpr std::int32_t kTimeoutUs = 200'000;
  Received got;
  const auto t0 = Clock::now();
  EXPECT_EQ(rx.receive(got, kTimeoutUs), IoStatus::kTimeout);
  const auto waited_us =
      std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - t0).count();
  EXPECT_GE(waited_us, kTimeoutUs / 2);
  EXPECT_LT(waited_us, 30'000'000) << "a timeout must end the wait";

  EXPECT_EQ(rx.receive(got, 0), IoStatus::kTimeout);
  EXPECT_EQ(rx.receive(got, -5), IoStatus::kTimeout) << "a negative timeout is a poll, not forever";
}

struct InjectedError {
  const char* name;
  canid_t error_class;
  std::uint8_t data1;
  BusEvent expected;
};

TEST(SocketCanHil, InjectedErrorFramesBecomeTheRightBusEvents) {
  SKIP_WITHOUT_VCAN();
  // On vcan a raw socket may send a frame with CAN_ERR_FLAG set; the CAN core loops it back to the
  // other sockets whose CAN_RAW_ERR_FILTER matches, exactly as a driver's error frame.
  RawSocket raw(test_iface());
  SocketCan rx = open_or_fail();
  ASSERT_TRUE(raw.ok() && rx.is_open());
  const std::array<InjectedError, 8> cases{{
      {"bus-off", CAN_ERR_BUSOFF, 0, BusEvent::kBusOff},
      {"error passive", CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE, BusEvent::kErrorPassive},
      {"error warning", CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING, BusEvent::kErrorWarning},
      {"rx overflow", CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW, BusEvent::kControllerProblem},
      {"lost arbitration", CAN_ERR_LOSTARB, 0, BusEvent::kLostArbitration},
      {"no ack", CAN_ERR_ACK, 0, BusEvent::kNoAck},
      {"restarted", CAN_ERR_RESTARTED, 0, BusEvent::kRestarted},
      {"protocol", CAN_ERR_PROT | CAN_ERR_BUSERROR, 0, BusEvent::kProtocolViolation},
  }};
  for (const auto& c : cases) {
    ASSERT_TRUE(raw.send(CAN_ERR_FLAG | c.error_class, {0, c.data1, 0, 0, 0, 0, 0, 0})) << c.name;
    Received got;
    ASSERT_EQ(rx.receive(got, kWaitUs), IoStatus::kOk) << c.name;
    EXPECT_EQ(got.event, c.expected) << c.name;
    EXPECT_EQ(got.frame.id, c.error_class) << c.name;
    EXPECT_EQ(got.frame.data[1], c.data1) << c.name;
    EXPECT_NE(got.timestamp_ns, 0u) << c.name;
  }
  EXPECT_EQ(rx.counters().rx_bus_events, cases.size());
  EXPECT_EQ(rx.counters().rx_frames, 0u);
}

TEST(SocketCanHil, ErrorMaskSelectsTheBusEventsDelivered) {
  SKIP_WITHOUT_VCAN();
  RawSocket raw(test_iface());
  SocketCan rx = open_or_fail();
  ASSERT_TRUE(raw.ok() && rx.is_open());
  ASSERT_EQ(rx.set_filter(CanIdFilter{}), SocketCanError::kNone);
  ASSERT_EQ(rx.set_error_mask(CAN_ERR_BUSOFF), SocketCanError::kNone);
  ASSERT_TRUE(raw.send(CAN_ERR_FLAG | CAN_ERR_LOSTARB, {0, 0, 0, 0, 0, 0, 0, 0}));
  ASSERT_TRUE(raw.send(CAN_ERR_FLAG | CAN_ERR_BUSOFF, {0, 0, 0, 0, 0, 0, 0, 0}));
  Received got;
  ASSERT_EQ(rx.receive(got, kWaitUs), IoStatus::kOk);
  EXPECT_EQ(got.event, BusEvent::kBusOff) << "lost arbitration was not in the mask";
  EXPECT_EQ(rx.receive(got, 100'000), IoStatus::kTimeout);
}

TEST(SocketCanHil, TimestampsAreKernelTimeNonZeroAndMonotonic) {
  SKIP_WITHOUT_VCAN();
  SocketCan tx = open_or_fail();
  SocketCan rx = open_or_fail();
  ASSERT_TRUE(tx.is_open() && rx.is_open());
  timespec before{};
  clock_gettime(CLOCK_REALTIME, &before);
  constexpr int kFrames = 50;
  for (int i = 0; i < kFrames; ++i) {
    ASSERT_EQ(tx.send(make_frame(0x181, {static_cast<std::uint8_t>(i)})), IoStatus::kOk);
  }
  std::uint64_t previous_ns = 0;
  for (int i = 0; i < kFrames; ++i) {
    Received got;
    ASSERT_EQ(rx.receive(got, kWaitUs), IoStatus::kOk);
    EXPECT_EQ(got.frame.data[0], i) << "frames arrive in order";
    EXPECT_NE(got.timestamp_ns, 0u);
    EXPECT_GE(got.timestamp_ns, previous_ns) << "frame " << i;
    previous_ns = got.timestamp_ns;
  }
  timespec after{};
  clock_gettime(CLOCK_REALTIME, &after);
  const auto to_ns = [](const timespec& t) {
    return static_cast<std::uint64_t>(t.tv_sec) * 1'000'000'000u +
           static_cast<std::uint64_t>(t.tv_nsec);
  };
  // Kernel software stamps are CLOCK_REALTIME: they lie between the two reads of that clock.
  EXPECT_GE(previous_ns, to_ns(before));
  EXPECT_LE(previous_ns, to_ns(after));
  EXPECT_EQ(rx.counters().rx_missing_timestamps, 0u)
      << "SO_TIMESTAMPNS stamps must come with every frame";
}

TEST(SocketCanHil, MovedTransportKeepsTheSocketAndTheSourceIsClosed) {
  SKIP_WITHOUT_VCAN();
  SocketCan tx = open_or_fail();
  SocketCan rx = open_or_fail();
  ASSERT_TRUE(tx.is_open() && rx.is_open());
  const int fd = tx.native_handle();
  SocketCan moved = std::move(tx);
  EXPECT_FALSE(tx.is_open());  // NOLINT(bugprone-use-after-move): the moved-from state is specified
  EXPECT_EQ(tx.send(make_frame(0x181, {})), IoStatus::kNotOpen);
  EXPECT_EQ(moved.native_handle(), fd);
  ASSERT_EQ(moved.send(make_frame(0x181, {9})), IoStatus::kOk);
  Received got;
  ASSERT_EQ(rx.receive(got, kWaitUs), IoStatus::kOk);
  EXPECT_EQ(got.frame.data[0], 9);
  moved.close();
  EXPECT_EQ(::fcntl(fd, F_GETFD), -1) << "close() must release the descriptor";
}

// A token-bucket qdisc on the interface (with-vcan --iface-throttled) makes the kernel answer a
// burst with ENOBUFS, as a saturated real bus does; vcan alone never pushes back.
TEST(SocketCanHil, FullQueueGivesBoundedRetriesThenBufferFullThenRecovers) {
  SKIP_WITHOUT_CAN();
  const char* slow = std::getenv("MINORCTL_TEST_THROTTLED_IFACE");
  if (slow == nullptr || *slow == '\0' || if_nametoindex(slow) == 0) {
    GTEST_SKIP() << "no MINORCTL_TEST_THROTTLED_IFACE (with-vcan --iface-throttled NAME, needs tc "
                    "and sch_tbf)";
  }
  SocketCanOptions impatient;
  impatient.send_retry = {3, 100};
  SocketCan bus = SocketCan::open(slow, impatient);
  ASSERT_TRUE(bus.is_open()) << bus.error_message();

  // Sends until the queue overflows a few times (frames of an earlier run may still be queued, so
  // how many pass first is not fixed); the bucket drains one frame per ~0.1 s, far slower than a
  // send, so this holds even on a loaded machine.
  int ok = 0;
  int full = 0;
  for (int i = 0; i < 200 && full < 5; ++i) {
    const IoStatus status = bus.send(make_frame(0x181, {1, 2, 3, 4, 5, 6, 7, 8}));
    ASSERT_TRUE(status == IoStatus::kOk || status == IoStatus::kBufferFull)
        << static_cast<int>(status);
    (status == IoStatus::kOk ? ok : full) += 1;
  }
  ASSERT_EQ(full, 5) << "the 200-byte queue must have overflowed";
  const auto& c = bus.counters();
  EXPECT_EQ(c.tx_buffer_full, static_cast<std::uint64_t>(full));
  EXPECT_EQ(c.tx_frames, static_cast<std::uint64_t>(ok));
  // Every give-up used exactly its three retries; a frame accepted after a wait used fewer.
  EXPECT_GE(c.tx_enobufs_retries + c.tx_eagain_retries, 3u * static_cast<std::uint64_t>(full));
  EXPECT_EQ(bus.error_number(), ENOBUFS);

  // The queue is full now; a patient policy waits until it drains and gets the frame through.
  SocketCanOptions patient;
  patient.send_retry = {400, 10'000};
  SocketCan bus2 = SocketCan::open(slow, patient);
  ASSERT_TRUE(bus2.is_open()) << bus2.error_message();
  EXPECT_EQ(bus2.send(make_frame(0x182, {})), IoStatus::kOk);
  EXPECT_GT(bus2.counters().tx_enobufs_retries, 0u)
      << "the frame should have met a full queue first";
}

TEST(SocketCanHil, MissingInterfaceIsAnErrorThatNamesIt) {
  SKIP_WITHOUT_CAN();
  SocketCan bus = SocketCan::open("nosuchcan7");
  EXPECT_FALSE(bus.is_open());
  EXPECT_EQ(bus.error(), SocketCanError::kNoSuchInterface);
  EXPECT_NE(std::strstr(bus.error_message(), "nosuchcan7"), nullptr) << bus.error_message();
  EXPECT_NE(std::strstr(bus.error_message(), "no such interface"), nullptr) << bus.error_message();
}

TEST(SocketCanHil, NonCanInterfaceIsRefused) {
  SKIP_WITHOUT_CAN();
  if (if_nametoindex("lo") == 0) GTEST_SKIP() << "no loopback interface";
  SocketCan bus = SocketCan::open("lo");
  EXPECT_FALSE(bus.is_open());
  EXPECT_EQ(bus.error(), SocketCanError::kNotCanInterface) << bus.error_message();
  EXPECT_NE(std::strstr(bus.error_message(), "\"lo\""), nullptr) << bus.error_message();
}

TEST(SocketCanHil, DownInterfaceIsAnErrorThatNamesIt) {
  SKIP_WITHOUT_CAN();
  const char* down = std::getenv("MINORCTL_TEST_DOWN_IFACE");
  if (down == nullptr || *down == '\0' || if_nametoindex(down) == 0) {
    GTEST_SKIP() << "no MINORCTL_TEST_DOWN_IFACE (with-vcan --iface-down NAME creates one)";
  }
  SocketCan bus = SocketCan::open(down);
  EXPECT_FALSE(bus.is_open());
  EXPECT_EQ(bus.error(), SocketCanError::kInterfaceDown) << bus.error_message();
  EXPECT_NE(std::strstr(bus.error_message(), down), nullptr) << bus.error_message();
  EXPECT_NE(std::strstr(bus.error_message(), "down"), nullptr) << bus.error_message();
}

// --- SocketCanSet: several interfaces as one stream (the second bus is vcan5, which hil-tests brings up) ---
constexpr const char* kSecondIface = "vcan5";

#define SKIP_WITHOUT_SECOND_VCAN()                                                      \
  do {                                                                                  \
    SKIP_WITHOUT_VCAN();                                                                \
    if (if_nametoindex(kSecondIface) == 0)                                              \
      GTEST_SKIP() << "no " << kSecondIface << ": run through tools/scripts/hil-tests"; \
  } while (0)

struct TwoBuses {
  TwoBuses()
      : tx{SocketCan::open(test_iface()), SocketCan::open(kSecondIface)},
        rx{SocketCan::open(test_iface()), SocketCan::open(kSecondIface)} {
    for (auto* s : {&tx[0], &tx[1], &rx[0], &rx[1]})
      EXPECT_TRUE(s->is_open()) << s->error_message();
    drain(rx[0]);
    drain(rx[1]);
  }
  SocketCanSet set() {
    ptrs = {&rx[0], &rx[1]};
    return SocketCanSet(std::span<SocketCan* const>(ptrs.data(), ptrs.size()));
  }
  std::array<SocketCan, 2> tx, rx;
  std::array<SocketCan*, 2> ptrs{};
};

TEST(SocketCanSetHil, ReceivesFromEveryInterfaceAndSaysWhich) {
  SKIP_WITHOUT_SECOND_VCAN();
  TwoBuses b;
  SocketCanSet set = b.set();
  ASSERT_TRUE(set.valid());
  ASSERT_EQ(b.tx[1].send(make_frame(0x203, {3})), IoStatus::kOk);
  ASSERT_EQ(b.tx[0].send(make_frame(0x201, {1})), IoStatus::kOk);
  std::array<std::uint32_t, 2> got_id{};
  for (int k = 0; k < 2; ++k) {
    Received got;
    std::size_t which = 9;
    ASSERT_EQ(set.receive(got, which, kWaitUs), IoStatus::kOk);
    ASSERT_LT(which, 2u);
    got_id[which] = got.frame.id;
  }
  EXPECT_EQ(got_id[0], 0x201u);  // the frame sent on the first interface came from the first socket
  EXPECT_EQ(got_id[1], 0x203u);
}

TEST(SocketCanSetHil, ServesTheInterfacesInTurnSoABusyBusCannotStarveAQuietOne) {
  SKIP_WITHOUT_SECOND_VCAN();
  TwoBuses b;
  SocketCanSet set = b.set();
  for (std::uint8_t k = 0; k < 6; ++k)
    ASSERT_EQ(b.tx[0].send(make_frame(0x201, {k})), IoStatus::kOk);
  for (std::uint8_t k = 0; k < 2; ++k)
    ASSERT_EQ(b.tx[1].send(make_frame(0x203, {k})), IoStatus::kOk);
  // Wait until all eight are queued, then read them: the two of the quiet bus come within the first four.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::vector<std::size_t> order;
  Received got;
  std::size_t which = 0;
  while (order.size() < 8 && set.receive(got, which, kWaitUs) == IoStatus::kOk)
    order.push_back(which);
  ASSERT_EQ(order.size(), 8u);
  EXPECT_EQ(std::count(order.begin(), order.begin() + 4, std::size_t{1}), 2)
      << "the quiet bus waited behind the busy one";
}

TEST(SocketCanSetHil, TimesOutAfterTheTimeoutOnEveryInterface) {
  SKIP_WITHOUT_SECOND_VCAN();
  TwoBuses b;
  for (auto& r : b.rx)
    ASSERT_EQ(r.set_filter(CanIdFilter{}), SocketCanError::kNone);  // nothing else may wake it
  SocketCanSet set = b.set();
  Received got;
  std::size_t which = 0;
  const auto t0 = Clock::now();
  EXPECT_EQ(set.receive(got, which, 200'000), IoStatus::kTimeout);
  const auto waited_us =
      std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - t0).count();
  EXPECT_GE(waited_us, 100'000);
  EXPECT_LT(waited_us, 30'000'000) << "a timeout must end the wait";
  EXPECT_EQ(set.receive(got, which, 0), IoStatus::kTimeout);
}

TEST(SocketCanSetHil, AClosedOrMissingSocketMakesTheSetInvalid) {
  SocketCan closed;
  std::array<SocketCan*, 1> one{&closed};
  SocketCanSet set(std::span<SocketCan* const>(one.data(), one.size()));
  EXPECT_FALSE(set.valid());
  Received got;
  std::size_t which = 0;
  EXPECT_EQ(set.receive(got, which, 1000), IoStatus::kNotOpen);
  SocketCanSet empty{std::span<SocketCan* const>()};
  EXPECT_FALSE(empty.valid());
}

}  // namespace
