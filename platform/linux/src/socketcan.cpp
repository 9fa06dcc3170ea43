// SocketCAN transport: kernel names are kept (can-utils style) so the code reads against
// Documentation/networking/can.rst and linux/can/error.h.
#include "minorctl/platform/socketcan.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <net/if_arp.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>

namespace minorctl::platform {

// The public constants mirror the kernel's so callers need not include linux/can/error.h.
static_assert(kCanErrTxTimeout == CAN_ERR_TX_TIMEOUT && kCanErrLostArbitration == CAN_ERR_LOSTARB &&
              kCanErrController == CAN_ERR_CRTL && kCanErrProtocol == CAN_ERR_PROT &&
              kCanErrTransceiver == CAN_ERR_TRX && kCanErrNoAck == CAN_ERR_ACK &&
              kCanErrBusOff == CAN_ERR_BUSOFF && kCanErrBusError == CAN_ERR_BUSERROR &&
              kCanErrRestarted == CAN_ERR_RESTARTED && kCanErrAll == CAN_ERR_MASK);
static_assert(kCanErrCrtlRxOverflow == CAN_ERR_CRTL_RX_OVERFLOW &&
              kCanErrCrtlTxOverflow == CAN_ERR_CRTL_TX_OVERFLOW &&
              kCanErrCrtlRxWarning == CAN_ERR_CRTL_RX_WARNING &&
              kCanErrCrtlTxWarning == CAN_ERR_CRTL_TX_WARNING &&
              kCanErrCrtlRxPassive == CAN_ERR_CRTL_RX_PASSIVE &&
              kCanErrCrtlTxPassive == CAN_ERR_CRTL_TX_PASSIVE &&
              kCanErrCrtlActive == CAN_ERR_CRTL_ACTIVE);
static_assert(sizeof(can_frame) == CAN_MTU);

namespace {

constexpr std::int64_t kNsPerUs = 1000;
constexpr std::int64_t kNsPerS = 1000000000;

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

std::uint64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * kNsPerS + static_cast<std::uint64_t>(ts.tv_nsec);
}

timespec to_timespec(std::int64_t duration_ns) {
  if (duration_ns < 0) duration_ns = 0;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(duration_ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(duration_ns % kNsPerS);
  return ts;
}

// The real system calls behind detail::send_with_retry.
struct PosixSendSys {
  int fd;
  long write(const void* bytes, std::size_t size, int& error_number) {
    const ssize_t n = ::write(fd, bytes, size);
    if (n < 0) error_number = errno;
    return static_cast<long>(n);
  }
  void wait_writable(std::int32_t timeout_us) {
    pollfd p{fd, POLLOUT, 0};
    const timespec ts = to_timespec(std::int64_t{timeout_us} * kNsPerUs);
    (void)ppoll(&p, 1, &ts, nullptr);  // an EINTR here only shortens one wait
  }
  void sleep(std::int32_t duration_us) {
    const timespec ts = to_timespec(std::int64_t{duration_us} * kNsPerUs);
    (void)ppoll(nullptr, 0, &ts, nullptr);
  }
};

bool lost_interface(int err) { return err == ENETDOWN || err == ENODEV || err == ENXIO; }

}  // namespace

const char* to_string(SocketCanError error) {
  switch (error) {
    case SocketCanError::kNone: return "no error";
    case SocketCanError::kNoCanSupport: return "no CAN support";
    case SocketCanError::kBadInterfaceName: return "bad interface name";
    case SocketCanError::kNoSuchInterface: return "no such interface";
    case SocketCanError::kNotCanInterface: return "not a CAN interface";
    case SocketCanError::kInterfaceDown: return "interface down";
    case SocketCanError::kSocketOption: return "socket option refused";
    case SocketCanError::kBindFailed: return "bind failed";
    case SocketCanError::kBadFilter: return "bad filter";
    case SocketCanError::kNotOpen: return "not open";
  }
  return "unknown error";
}

can::BusEvent decode_bus_event(std::uint32_t error_class,
                               const std::array<std::uint8_t, can::kMaxDlc>& data) {
  using can::BusEvent;
  const std::uint8_t crtl = (error_class & CAN_ERR_CRTL) ? data[1] : std::uint8_t{0};
  if (error_class & CAN_ERR_BUSOFF) return BusEvent::kBusOff;
  if (crtl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) return BusEvent::kErrorPassive;
  if (crtl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) return BusEvent::kErrorWarning;
  if ((error_class & CAN_ERR_RESTARTED) || (crtl & CAN_ERR_CRTL_ACTIVE))
    return BusEvent::kRestarted;
  if (error_class & (CAN_ERR_CRTL | CAN_ERR_TX_TIMEOUT)) return BusEvent::kControllerProblem;
  if (error_class & CAN_ERR_LOSTARB) return BusEvent::kLostArbitration;
  if (error_class & CAN_ERR_ACK) return BusEvent::kNoAck;
  if (error_class & CAN_ERR_TRX) return BusEvent::kTransceiver;
  if (error_class & (CAN_ERR_PROT | CAN_ERR_BUSERROR)) return BusEvent::kProtocolViolation;
  return BusEvent::kOther;
}

// ------------------------------------------------------------------------------------------------
bool CanIdFilter::add_masked(std::uint32_t cob_id, std::uint32_t mask_11bit) {
  if (size_ >= kCapacity || cob_id > can::kMaxStandardId || mask_11bit > CAN_SFF_MASK) {
    valid_ = false;
    return false;
  }
  // EFF and RTR in the mask: only standard data frames match, as CANopen 2.0A wants.
  entries_[size_++] = Entry{cob_id & mask_11bit, mask_11bit};
  return true;
}

bool CanIdFilter::add(std::uint32_t cob_id) { return add_masked(cob_id, CAN_SFF_MASK); }

bool CanIdFilter::add_nodes(std::uint32_t function_code, std::span<const std::uint8_t> nodes) {
  bool ok = true;
  for (const std::uint8_t node : nodes) ok = add(function_code + node) && ok;
  return ok;
}

// ------------------------------------------------------------------------------------------------
SocketCan::~SocketCan() { close(); }

SocketCan::SocketCan(SocketCan&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      options_(other.options_),
      error_(other.error_),
      errno_(other.errno_),
      counters_(other.counters_),
      name_(other.name_),
      message_(other.message_) {}

SocketCan& SocketCan::operator=(SocketCan&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
    options_ = other.options_;
    error_ = other.error_;
    errno_ = other.errno_;
    counters_ = other.counters_;
    name_ = other.name_;
    message_ = other.message_;
  }
  return *this;
}

void SocketCan::close() {
  if (fd_ >= 0) {
    (void)::close(fd_);  // on Linux the fd is released even when close reports EINTR
    fd_ = -1;
  }
}

SocketCanError SocketCan::fail(SocketCanError error, int error_number, const char* what) {
  error_ = error;
  errno_ = error_number;
  // A message that does not fit is cut, never overrun: the interface name comes first.
  const int written =
      error_number != 0
          ? std::snprintf(message_.data(), message_.size(), "CAN interface \"%s\": %s (%s)",
                          name_.data(), what, std::strerror(error_number))
          : std::snprintf(message_.data(), message_.size(), "CAN interface \"%s\": %s",
                          name_.data(), what);
  if (written < 0) message_[0] = '\0';
  return error;
}

SocketCan SocketCan::open(std::string_view interface_name, const SocketCanOptions& options) {
  SocketCan bus;
  bus.options_ = options;
  const std::size_t n = std::min(interface_name.size(), bus.name_.size() - 1);
  std::memcpy(bus.name_.data(), interface_name.data(), n);
  if (interface_name.empty() || interface_name.size() >= IFNAMSIZ ||
      interface_name.find('\0') != std::string_view::npos) {
    bus.fail(SocketCanError::kBadInterfaceName, 0, "bad interface name (1 to 15 characters)");
    return bus;
  }

  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    bus.fail(SocketCanError::kNoCanSupport, errno,
             "cannot open a CAN_RAW socket: no CAN support in this kernel?");
    return bus;
  }
  // Owned by bus from here on, so every early return closes it.
  bus.fd_ = fd;
  auto give_up = [&bus](SocketCanError error, int error_number, const char* what) {
    bus.fail(error, error_number, what);
    bus.close();
    return std::move(bus);
  };

  ifreq ifr{};
  std::memcpy(ifr.ifr_name, bus.name_.data(), n);
  if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
    const int err = errno;
    if (err == ENODEV) return give_up(SocketCanError::kNoSuchInterface, 0, "no such interface");
    return give_up(SocketCanError::kNoSuchInterface, err, "cannot look the interface up");
  }
  const int ifindex = ifr.ifr_ifindex;
  if (ioctl(fd, SIOCGIFHWADDR, &ifr) == 0 && ifr.ifr_hwaddr.sa_family != ARPHRD_CAN) {
    return give_up(SocketCanError::kNotCanInterface, 0, "not a CAN interface");
  }
  if (ioctl(fd, SIOCGIFFLAGS, &ifr) < 0) {
    return give_up(SocketCanError::kNoSuchInterface, errno, "cannot read the interface flags");
  }
  if ((ifr.ifr_flags & IFF_UP) == 0) {
    return give_up(SocketCanError::kInterfaceDown, 0,
                   "interface is down (ip link set up dev <name>)");
  }

  const can_err_mask_t err_mask = options.error_mask & CAN_ERR_MASK;
  const int loopback = options.loopback ? 1 : 0;
  const int recv_own = options.receive_own ? 1 : 0;
  const int on = 1;
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) < 0) {
    return give_up(SocketCanError::kSocketOption, errno, "setsockopt CAN_RAW_ERR_FILTER");
  }
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_LOOPBACK, &loopback, sizeof(loopback)) < 0) {
    return give_up(SocketCanError::kSocketOption, errno, "setsockopt CAN_RAW_LOOPBACK");
  }
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &recv_own, sizeof(recv_own)) < 0) {
    return give_up(SocketCanError::kSocketOption, errno, "setsockopt CAN_RAW_RECV_OWN_MSGS");
  }
  if (setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on)) < 0) {
    return give_up(SocketCanError::kSocketOption, errno, "setsockopt SO_TIMESTAMPNS");
  }
  // The kernel's count of frames dropped on a full queue: a stale-data alarm for the controller.
  if (setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on)) < 0) {
    return give_up(SocketCanError::kSocketOption, errno, "setsockopt SO_RXQ_OVFL");
  }
  if (options.receive_buffer_bytes > 0 &&
      setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &options.receive_buffer_bytes, sizeof(int)) < 0) {
    return give_up(SocketCanError::kSocketOption, errno, "setsockopt SO_RCVBUF");
  }

  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) < 0) {
    const int err = errno;
    if (err == ENODEV)
      return give_up(SocketCanError::kNoSuchInterface, err, "interface vanished before bind");
    return give_up(SocketCanError::kBindFailed, err, "bind");
  }
  if (std::snprintf(bus.message_.data(), bus.message_.size(), "CAN interface \"%s\": open",
                    bus.name_.data()) < 0) {
    bus.message_[0] = '\0';
  }
  return bus;
}

SocketCanError SocketCan::set_filter(const CanIdFilter& filter) {
  if (fd_ < 0) return SocketCanError::kNotOpen;
  if (!filter.valid())
    return fail(SocketCanError::kBadFilter, 0, "filter overflowed or holds an ID beyond 11 bits");
  std::array<can_filter, CanIdFilter::kCapacity> raw{};
  std::size_t i = 0;
  for (const auto& e : filter.entries()) {
    raw[i++] = can_filter{e.id, e.mask | CAN_EFF_FLAG | CAN_RTR_FLAG};
  }
  // An empty set is legal: no data frames at all, bus events only.
  const auto bytes = static_cast<socklen_t>(i * sizeof(can_filter));
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, i == 0 ? nullptr : raw.data(), bytes) < 0) {
    return fail(SocketCanError::kSocketOption, errno, "setsockopt CAN_RAW_FILTER");
  }
  return SocketCanError::kNone;
}

SocketCanError SocketCan::accept_all() {
  if (fd_ < 0) return SocketCanError::kNotOpen;
  const can_filter all{0, 0};
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, &all, sizeof(all)) < 0) {
    return fail(SocketCanError::kSocketOption, errno, "setsockopt CAN_RAW_FILTER");
  }
  return SocketCanError::kNone;
}

SocketCanError SocketCan::set_error_mask(std::uint32_t error_mask) {
  if (fd_ < 0) return SocketCanError::kNotOpen;
  const can_err_mask_t mask = error_mask & CAN_ERR_MASK;
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof(mask)) < 0) {
    return fail(SocketCanError::kSocketOption, errno, "setsockopt CAN_RAW_ERR_FILTER");
  }
  options_.error_mask = error_mask;
  return SocketCanError::kNone;
}

can::IoStatus SocketCan::send(const can::Frame& frame) {
  if (fd_ < 0) return can::IoStatus::kNotOpen;
  if (frame.id > can::kMaxStandardId || frame.dlc > can::kMaxDlc) {
    ++counters_.tx_errors;
    errno_ = EINVAL;
    return can::IoStatus::kIoError;
  }
  can_frame raw{};
  raw.can_id = frame.id;
  raw.len = frame.dlc;
  std::memcpy(raw.data, frame.data.data(), frame.dlc);
  PosixSendSys sys{fd_};
  int err = 0;
  const can::IoStatus status =
      detail::send_with_retry(sys, &raw, sizeof(raw), options_.send_retry, counters_, err);
  if (status != can::IoStatus::kOk) errno_ = err;
  return status;
}

can::IoStatus SocketCan::receive(can::Received& received, std::int32_t timeout_us) {
  if (fd_ < 0) return can::IoStatus::kNotOpen;
  const std::int64_t deadline_ns =
      monotonic_ns() + std::int64_t{std::max<std::int32_t>(timeout_us, 0)} * kNsPerUs;

  for (;;) {
    can_frame raw{};
    iovec iov{&raw, sizeof(raw)};
    // Room for SCM_TIMESTAMPNS and SO_RXQ_OVFL.
    alignas(cmsghdr)
        std::array<char, CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))>
            control{};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control.data();
    msg.msg_controllen = control.size();

    const ssize_t n = recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0) {
      const int err = errno;
      if (err == EINTR) {
        ++counters_.interrupted;
        continue;
      }
      if (err == EAGAIN || err == EWOULDBLOCK) {
        const std::int64_t remaining_ns = deadline_ns - monotonic_ns();
        if (remaining_ns <= 0) return can::IoStatus::kTimeout;
        pollfd p{fd_, POLLIN, 0};
        const timespec ts = to_timespec(remaining_ns);
        const int ready = ppoll(&p, 1, &ts, nullptr);
        if (ready < 0 && errno == EINTR) ++counters_.interrupted;
        if (ready == 0) return can::IoStatus::kTimeout;
        continue;  // readable, an error pending, or interrupted: recvmsg tells which
      }
      ++counters_.rx_errors;
      errno_ = err;
      return lost_interface(err) ? can::IoStatus::kNotOpen : can::IoStatus::kIoError;
    }
    if (static_cast<std::size_t>(n) != sizeof(raw) || (msg.msg_flags & MSG_TRUNC)) {
      // Without CAN_RAW_FD_FRAMES only whole classic frames arrive; anything else is a fault.
      ++counters_.rx_errors;
      errno_ = EMSGSIZE;
      return can::IoStatus::kIoError;
    }

    std::uint64_t stamp_ns = 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SCM_TIMESTAMPNS && c->cmsg_len >= CMSG_LEN(sizeof(timespec))) {
        timespec ts{};
        std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
        stamp_ns = static_cast<std::uint64_t>(ts.tv_sec) * kNsPerS +
                   static_cast<std::uint64_t>(ts.tv_nsec);
      } else if (c->cmsg_type == SO_RXQ_OVFL && c->cmsg_len >= CMSG_LEN(sizeof(std::uint32_t))) {
        std::memcpy(&counters_.rx_kernel_drops, CMSG_DATA(c), sizeof(std::uint32_t));
      }
    }

    if (raw.can_id & CAN_ERR_FLAG) {
      received.frame.id = raw.can_id & CAN_ERR_MASK;
      received.frame.dlc = std::min<std::uint8_t>(raw.len, can::kMaxDlc);
      std::memcpy(received.frame.data.data(), raw.data, can::kMaxDlc);
      received.event = decode_bus_event(received.frame.id, received.frame.data);
      ++counters_.rx_bus_events;
    } else if ((raw.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) != 0 || raw.len > can::kMaxDlc) {
      ++counters_.rx_ignored;
      continue;
    } else {
      received.frame.id = raw.can_id & CAN_SFF_MASK;
      received.frame.dlc = raw.len;
      received.frame.data = {};
      std::memcpy(received.frame.data.data(), raw.data, raw.len);
      received.event = can::BusEvent::kNone;
      ++counters_.rx_frames;
    }
    if (stamp_ns == 0) {
      ++counters_.rx_missing_timestamps;
      stamp_ns = realtime_ns();
    }
    received.timestamp_ns = stamp_ns;
    return can::IoStatus::kOk;
  }
}

}  // namespace minorctl::platform
