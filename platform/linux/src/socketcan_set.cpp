#include "minorctl/platform/socketcan_set.hpp"

#include <poll.h>
#include <time.h>

#include <cerrno>

namespace minorctl::platform {
namespace {

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

SocketCanSet::SocketCanSet(std::span<SocketCan* const> sockets) {
  valid_ = !sockets.empty() && sockets.size() <= kCapacity;
  if (!valid_) return;
  for (SocketCan* s : sockets) {
    valid_ = valid_ && s != nullptr && s->is_open();
    sockets_[size_++] = s;
  }
}

can::IoStatus SocketCanSet::receive(can::Received& received, std::size_t& which,
                                    std::int32_t timeout_us) {
  which = 0;
  if (!valid_) return can::IoStatus::kNotOpen;
  const std::int64_t deadline_ns =
      monotonic_ns() + std::int64_t{timeout_us > 0 ? timeout_us : 0} * 1000;
  for (;;) {
    // What is queued already, starting with the socket after the last one served.
    for (std::size_t k = 0; k < size_; ++k) {
      const std::size_t i = (next_ + k) % size_;
      const can::IoStatus st = sockets_[i]->receive(received, 0);
      if (st == can::IoStatus::kTimeout) continue;
      which = i;
      next_ = (i + 1) % size_;
      return st;
    }
    const std::int64_t remaining_ns = deadline_ns - monotonic_ns();
    if (remaining_ns <= 0) return can::IoStatus::kTimeout;
    std::array<pollfd, kCapacity> fds{};
    for (std::size_t i = 0; i < size_; ++i)
      fds[i] = pollfd{sockets_[i]->native_handle(), POLLIN, 0};
    const timespec ts{static_cast<time_t>(remaining_ns / 1'000'000'000),
                      static_cast<long>(remaining_ns % 1'000'000'000)};
    const int ready = ppoll(fds.data(), static_cast<nfds_t>(size_), &ts, nullptr);
    if (ready == 0) return can::IoStatus::kTimeout;
    if (ready < 0 && errno != EINTR) return can::IoStatus::kIoError;
    // Readable, an error pending or interrupted: the sockets' own receive() tells which.
  }
}

}  // namespace minorctl::platform
