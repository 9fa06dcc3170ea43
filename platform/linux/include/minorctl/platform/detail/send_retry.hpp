#pragma once
// The send path of SocketCan, written against a small system-call seam so that the paths the
// kernel rarely takes on vcan (ENOBUFS, EAGAIN, EINTR, a short write) are unit-tested with a fake.
#include <cerrno>
#include <cstddef>
#include <cstdint>

#include "minorctl/can/transport.hpp"

namespace minorctl::platform {

// Monotonic counters of one SocketCan; never reset while the socket lives.
struct SocketCanCounters {
  std::uint64_t tx_frames = 0;           // frames the kernel accepted whole
  std::uint64_t rx_frames = 0;           // data frames delivered by receive()
  std::uint64_t rx_bus_events = 0;       // error frames delivered by receive() as bus events
  std::uint64_t tx_enobufs_retries = 0;  // waits after ENOBUFS (device queue full) before a retry
  std::uint64_t tx_eagain_retries = 0;   // waits after EAGAIN (socket send buffer full)
  std::uint64_t tx_buffer_full = 0;      // sends given up after the bounded retries (kBufferFull)
  std::uint64_t tx_short_writes = 0;     // writes that took fewer bytes than a whole frame
  std::uint64_t tx_errors = 0;   // failed sends other than kBufferFull, short writes included
  std::uint64_t rx_errors = 0;   // failed or malformed receives
  std::uint64_t rx_ignored = 0;  // extended, remote or CAN FD frames: not CANopen 2.0A data
  std::uint64_t rx_missing_timestamps =
      0;                          // frames without a kernel time stamp (read the clock instead)
  std::uint64_t interrupted = 0;  // system calls restarted after EINTR
  std::uint32_t rx_kernel_drops =
      0;  // frames the kernel dropped on a full receive queue (SO_RXQ_OVFL)
};

struct SendRetryPolicy {
  std::int32_t retries = 4;          // waits after ENOBUFS/EAGAIN before kBufferFull
  std::int32_t retry_wait_us = 100;  // length of each wait
};

namespace detail {

// Restarts after EINTR are bounded too, so a signal storm cannot hold a control cycle.
inline constexpr int kMaxEintrRestarts = 16;

// Sys is the seam:
//   long write(const void* bytes, std::size_t size, int& error_number);  // -1 and errno on failure
//   void wait_writable(std::int32_t timeout_us);  // poll(POLLOUT) for at most timeout_us
//   void sleep(std::int32_t duration_us);
// Returns kOk only when the whole frame was taken; error_number keeps the last errno.
template <typename Sys>
can::IoStatus send_with_retry(Sys& sys, const void* bytes, std::size_t size,
                              const SendRetryPolicy& policy, SocketCanCounters& counters,
                              int& error_number) {
  std::int32_t retries = 0;
  int restarts = 0;
  for (;;) {
    int err = 0;
    const long written = sys.write(bytes, size, err);
    if (written >= 0 && static_cast<std::size_t>(written) == size) {
      ++counters.tx_frames;
      return can::IoStatus::kOk;
    }
    if (written >= 0) {
      // A CAN frame is one datagram: a partial write means the kernel did not take the frame.
      ++counters.tx_short_writes;
      ++counters.tx_errors;
      error_number = EIO;
      return can::IoStatus::kIoError;
    }
    error_number = err;
    if (err == EINTR && restarts < kMaxEintrRestarts) {
      ++restarts;
      ++counters.interrupted;
      continue;
    }
    if (err == ENOBUFS || err == EAGAIN || err == EWOULDBLOCK) {
      if (retries >= policy.retries) {
        ++counters.tx_buffer_full;
        return can::IoStatus::kBufferFull;
      }
      ++retries;
      if (err == ENOBUFS) {
        // The device queue is full while the socket is still writable, so POLLOUT would return at
        // once: wait a fixed short time for the queue to drain instead.
        ++counters.tx_enobufs_retries;
        sys.sleep(policy.retry_wait_us);
      } else {
        ++counters.tx_eagain_retries;
        sys.wait_writable(policy.retry_wait_us);
      }
      continue;
    }
    ++counters.tx_errors;
    if (err == ENETDOWN || err == ENODEV || err == ENXIO) return can::IoStatus::kNotOpen;
    return can::IoStatus::kIoError;
  }
}

}  // namespace detail
}  // namespace minorctl::platform
