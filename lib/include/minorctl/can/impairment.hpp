#pragma once
// A lossy, late bus between two participants, for tests: each frame that passes is, with the
// configured probabilities, dropped, duplicated, held back and sent after the next frame
// (reordered), corrupted (one bit of its payload flipped, or of its DLC when it has no payload),
// or delayed by a number of cycles; otherwise forwarded at once. One uniform draw per frame picks
// at most one of these, so each rate is exactly the probability of its kind.
//
// A "cycle" is whatever the caller says it is (tick()): the bridge program ticks on each SYNC from
// the controller, so that a delay of k cycles means what it does to a cyclic protocol, independent
// of how fast a lockstep run goes. A real CAN controller would reject a corrupted frame by its CRC
// and retransmit it; a corrupted frame here stands for a faulty node or gateway, which no CRC stops.
//
// Deterministic for a seed (SplitMix64), fixed capacity, no heap, no OS.
#include <array>
#include <cstddef>
#include <cstdint>

#include "minorctl/can/frame.hpp"
#include "minorctl/core/splitmix64.hpp"

namespace minorctl::can {

struct ImpairmentConfig {
  double drop = 0;  // probability per frame
  double duplicate = 0;
  double reorder = 0;
  double corrupt = 0;
  double delay = 0;
  std::uint32_t delay_cycles =
      1;  // a delayed frame goes out at the delay_cycles-th tick after it came
  std::uint64_t seed = 1;
};

// False when a rate is outside [0, 1], their sum above 1, or a delay of zero cycles is asked for.
constexpr bool valid(const ImpairmentConfig& c) {
  for (const double p : {c.drop, c.duplicate, c.reorder, c.corrupt, c.delay}) {
    if (!(p >= 0.0 && p <= 1.0)) return false;  // also NaN
  }
  return c.drop + c.duplicate + c.reorder + c.corrupt + c.delay <= 1.0 &&
         (c.delay == 0.0 || c.delay_cycles > 0);
}

struct ImpairmentCounts {
  std::uint64_t frames = 0;  // frames that came in
  std::uint64_t passed = 0;  // forwarded at once, unchanged
  std::uint64_t dropped = 0;
  std::uint64_t duplicated = 0;
  std::uint64_t reordered = 0;
  std::uint64_t corrupted = 0;
  std::uint64_t delayed = 0;
  std::uint64_t overflowed = 0;  // delayed frames that found the queue full and went out at once
};

enum class Impaired : std::uint8_t {
  kPassed,
  kDropped,
  kDuplicated,
  kReordered,
  kCorrupted,
  kDelayed
};

template <std::size_t DelayCapacity = 64>
class Impairment {
 public:
  explicit Impairment(const ImpairmentConfig& cfg = {}) : cfg_(cfg), random_(cfg.seed) {}

  // One frame in; `send(const Frame&)` is called for every frame that goes out now (a frame held
  // back for reordering goes out after this one). Returns what was done to it.
  template <typename Send>
  Impaired on_frame(const Frame& f, Send&& send) {
    ++counts_.frames;
    const double u = random_.uniform01();
    double edge = cfg_.drop;
    Impaired what = Impaired::kPassed;
    if (u < edge) {
      what = Impaired::kDropped;
    } else if (u < (edge += cfg_.duplicate)) {
      what = Impaired::kDuplicated;
    } else if (u < (edge += cfg_.reorder)) {
      what = Impaired::kReordered;
    } else if (u < (edge += cfg_.corrupt)) {
      what = Impaired::kCorrupted;
    } else if (u < (edge += cfg_.delay)) {
      what = Impaired::kDelayed;
    }
    switch (what) {
      case Impaired::kPassed:
        ++counts_.passed;
        send(f);
        break;
      case Impaired::kDropped: ++counts_.dropped; break;
      case Impaired::kDuplicated:
        ++counts_.duplicated;
        send(f);
        send(f);
        break;
      case Impaired::kReordered:
        ++counts_.reordered;
        if (held_valid_) send(held_);  // two in a row: the first goes, the second waits
        held_ = f;
        held_valid_ = true;
        return what;  // not behind this frame: it is the one waiting
      case Impaired::kCorrupted: {
        ++counts_.corrupted;
        Frame c = f;
        if (c.dlc > 0) {
          const std::uint32_t bit = random_.below(8u * c.dlc);
          c.data[bit / 8] = static_cast<std::uint8_t>(c.data[bit / 8] ^ (1u << (bit % 8)));
        } else {
          c.dlc = static_cast<std::uint8_t>(1u << random_.below(4));  // 1, 2, 4 or 8 bytes of zeros
        }
        send(c);
        break;
      }
      case Impaired::kDelayed:
        ++counts_.delayed;
        if (delayed_count_ == DelayCapacity) {
          ++counts_.overflowed;
          send(f);
        } else {
          delayed_[(delayed_first_ + delayed_count_) % DelayCapacity] =
              Held{f, tick_ + cfg_.delay_cycles};
          ++delayed_count_;
        }
        break;
    }
    release_held(send);
    return what;
  }

  // A cycle boundary: the delayed frames that are due and a frame held for reordering go out.
  template <typename Send>
  void tick(Send&& send) {
    ++tick_;
    while (delayed_count_ > 0 && delayed_[delayed_first_].due_tick <= tick_) {
      send(delayed_[delayed_first_].frame);
      delayed_first_ = (delayed_first_ + 1) % DelayCapacity;
      --delayed_count_;
    }
    release_held(send);
  }

  const ImpairmentCounts& counts() const { return counts_; }
  const ImpairmentConfig& config() const { return cfg_; }
  std::size_t delayed_pending() const { return delayed_count_; }

 private:
  struct Held {
    Frame frame{};
    std::uint64_t due_tick = 0;
  };
  template <typename Send>
  void release_held(Send&& send) {
    if (!held_valid_) return;
    held_valid_ = false;
    send(held_);
  }

  ImpairmentConfig cfg_;
  SplitMix64 random_;
  ImpairmentCounts counts_{};
  std::array<Held, DelayCapacity> delayed_{};
  std::size_t delayed_first_ = 0;
  std::size_t delayed_count_ = 0;
  std::uint64_t tick_ = 0;
  Frame held_{};
  bool held_valid_ = false;
};

}  // namespace minorctl::can
