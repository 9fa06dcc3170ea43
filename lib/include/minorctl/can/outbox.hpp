#pragma once
// A fixed-capacity queue of frames a bus participant wants sent. The participant fills it while
// it handles an event; the caller drains it into its transport. Overflow is counted, not silent.
#include <array>
#include <cstddef>
#include <cstdint>

#include "minorctl/can/frame.hpp"
#include "minorctl/can/transport.hpp"

namespace minorctl::can {

template <std::size_t Capacity = 16>
class Outbox {
 public:
  constexpr bool push(const Frame& f) {
    if (count_ == Capacity) {
      ++dropped_;
      return false;
    }
    frames_[count_++] = f;
    return true;
  }
  constexpr std::size_t size() const { return count_; }
  constexpr const Frame& operator[](std::size_t i) const { return frames_[i]; }
  constexpr void clear() { count_ = 0; }
  constexpr std::uint32_t dropped() const { return dropped_; }

  // Sends every queued frame through t (a can::Transport) and empties the queue. Returns the
  // number of frames the transport refused.
  template <Transport T>
  std::size_t flush(T& t) {
    std::size_t failed = 0;
    for (std::size_t i = 0; i < count_; ++i)
      failed += t.send(frames_[i]) == IoStatus::kOk ? 0u : 1u;
    count_ = 0;
    return failed;
  }

 private:
  std::array<Frame, Capacity> frames_{};
  std::size_t count_ = 0;
  std::uint32_t dropped_ = 0;
};

}  // namespace minorctl::can
