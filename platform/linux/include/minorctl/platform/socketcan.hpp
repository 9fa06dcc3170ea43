#pragma once
// SocketCAN (Linux) behind minorctl::can::Transport: one CAN_RAW socket bound to one interface.
//
//   auto bus = minorctl::platform::SocketCan::open("vcan0");
//   if (!bus.is_open()) { std::fprintf(stderr, "%s\n", bus.error_message()); return 1; }
//   minorctl::platform::CanIdFilter filter;
//   filter.add_nodes(0x180, nodes);  // TPDO1 of every node
//   bus.set_filter(filter);
//
// The socket is non-blocking: send() waits at most retries * retry_wait_us on a full queue and
// receive() at most its timeout, so no call blocks forever. Error frames are always enabled
// (CAN_RAW_ERR_FILTER) and come out of receive() as bus events. Time stamps are the kernel's receive
// time (SO_TIMESTAMPNS): nanoseconds of CLOCK_REALTIME, as every SocketCAN tool reports them.
// No exceptions and no allocation after open().
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "minorctl/can/frame.hpp"
#include "minorctl/can/transport.hpp"
#include "minorctl/platform/detail/send_retry.hpp"

namespace minorctl::platform {

enum class SocketCanError : std::uint8_t {
  kNone = 0,
  kNoCanSupport,      // socket(AF_CAN) failed: a kernel without CAN, or not permitted
  kBadInterfaceName,  // empty, or longer than the kernel allows (IFNAMSIZ - 1)
  kNoSuchInterface,   // no network interface of that name
  kNotCanInterface,   // the interface exists but is not a CAN device
  kInterfaceDown,     // the CAN interface exists but is not up
  kSocketOption,      // a setsockopt the transport needs was refused
  kBindFailed,        // bind() to the interface failed
  kBadFilter,         // the filter overflowed or holds an identifier beyond 11 bits
  kNotOpen,           // an operation on a closed, failed or moved-from transport
};

// A stable name for logs: "no such interface".
const char* to_string(SocketCanError error);

// Error classes of linux/can/error.h (CAN_ERR_*), so callers need not include kernel headers.
inline constexpr std::uint32_t kCanErrTxTimeout = 0x001u;
inline constexpr std::uint32_t kCanErrLostArbitration = 0x002u;
inline constexpr std::uint32_t kCanErrController = 0x004u;
inline constexpr std::uint32_t kCanErrProtocol = 0x008u;
inline constexpr std::uint32_t kCanErrTransceiver = 0x010u;
inline constexpr std::uint32_t kCanErrNoAck = 0x020u;
inline constexpr std::uint32_t kCanErrBusOff = 0x040u;
inline constexpr std::uint32_t kCanErrBusError = 0x080u;
inline constexpr std::uint32_t kCanErrRestarted = 0x100u;
inline constexpr std::uint32_t kCanErrCounters = 0x200u;
inline constexpr std::uint32_t kCanErrAll = 0x1FFFFFFFu;  // CAN_ERR_MASK

// data[1] of a controller-problem error frame (CAN_ERR_CRTL_*).
inline constexpr std::uint8_t kCanErrCrtlRxOverflow = 0x01u;
inline constexpr std::uint8_t kCanErrCrtlTxOverflow = 0x02u;
inline constexpr std::uint8_t kCanErrCrtlRxWarning = 0x04u;
inline constexpr std::uint8_t kCanErrCrtlTxWarning = 0x08u;
inline constexpr std::uint8_t kCanErrCrtlRxPassive = 0x10u;
inline constexpr std::uint8_t kCanErrCrtlTxPassive = 0x20u;
inline constexpr std::uint8_t kCanErrCrtlActive = 0x40u;

// The most severe condition of one error frame (error_class = can_id & CAN_ERR_MASK), in this order:
// bus-off, error passive, error warning, restarted (CAN_ERR_RESTARTED, or back to error active),
// controller problem (overflow, TX timeout, unspecified), lost arbitration, no ACK, transceiver,
// protocol violation, other (only the error counters, or an unknown class). The raw frame stays in
// Received::frame so a caller can look at every class.
can::BusEvent decode_bus_event(std::uint32_t error_class,
                               const std::array<std::uint8_t, can::kMaxDlc>& data);

// A fixed-capacity set of kernel receive filters (CAN_RAW_FILTER). Data frames whose identifier
// matches no entry never reach the socket; error frames are not affected.
class CanIdFilter {
 public:
  static constexpr std::size_t kCapacity = 64;
  struct Entry {
    std::uint32_t id;
    std::uint32_t mask;  // over the 11 identifier bits; extended and remote frames never match
  };

  // One exact 11-bit COB-ID. False (and the filter refused by set_filter) when full or out of range.
  bool add(std::uint32_t cob_id);
  // function_code + node for every node, e.g. add_nodes(0x180, {1, 2, 3}) for TPDO1 of three drives.
  bool add_nodes(std::uint32_t function_code, std::span<const std::uint8_t> nodes);
  // Every identifier with (id & mask) == (cob_id & mask).
  bool add_masked(std::uint32_t cob_id, std::uint32_t mask_11bit);

  std::size_t size() const { return size_; }
  bool valid() const { return valid_; }
  std::span<const Entry> entries() const { return {entries_.data(), size_}; }

 private:
  std::array<Entry, kCapacity> entries_{};
  std::size_t size_ = 0;
  bool valid_ = true;
};

struct SocketCanOptions {
  std::uint32_t error_mask =
      kCanErrAll;            // CAN_RAW_ERR_FILTER; bus errors can flood on a broken bus
  bool loopback = true;      // CAN_RAW_LOOPBACK: other sockets on this host see our frames
  bool receive_own = false;  // CAN_RAW_RECV_OWN_MSGS: this socket sees its own frames
  SendRetryPolicy send_retry{};
  int receive_buffer_bytes = 0;  // SO_RCVBUF; 0 keeps the kernel's default
};

class SocketCan {
 public:
  // Opens a raw CAN socket on the interface. Always returns an object: check is_open(), and on
  // failure error() and error_message() (which names the interface).
  static SocketCan open(std::string_view interface_name, const SocketCanOptions& options = {});

  SocketCan() = default;
  ~SocketCan();
  SocketCan(const SocketCan&) = delete;
  SocketCan& operator=(const SocketCan&) = delete;
  SocketCan(SocketCan&& other) noexcept;
  SocketCan& operator=(SocketCan&& other) noexcept;

  // minorctl::can::Transport.
  // Sends one frame; kBufferFull after the bounded retries, kNotOpen when the interface is down.
  can::IoStatus send(const can::Frame& frame);
  // Waits at most timeout_us (0 = only what is queued; negative counts as 0) for one data frame or
  // bus event. Frames that are not CAN 2.0A data (extended, remote, FD) are counted and skipped.
  can::IoStatus receive(can::Received& received, std::int32_t timeout_us);

  // Kernel receive filters. Until one is set every data frame is received.
  SocketCanError set_filter(const CanIdFilter& filter);
  SocketCanError accept_all();
  SocketCanError set_error_mask(std::uint32_t error_mask);

  void close();
  bool is_open() const { return fd_ >= 0; }
  SocketCanError error() const { return error_; }
  const char* error_message() const { return message_.data(); }
  int error_number() const { return errno_; }  // errno of the last failure, 0 if none
  const char* interface_name() const { return name_.data(); }
  int native_handle() const { return fd_; }  // for an external poll/epoll; do not close it
  const SocketCanCounters& counters() const { return counters_; }

 private:
  SocketCanError fail(SocketCanError error, int error_number, const char* what);

  int fd_ = -1;
  SocketCanOptions options_{};
  SocketCanError error_ = SocketCanError::kNone;
  int errno_ = 0;
  SocketCanCounters counters_{};
  std::array<char, 16> name_{};  // IFNAMSIZ
  std::array<char, 192> message_{};
};

static_assert(can::Transport<SocketCan>);

}  // namespace minorctl::platform
