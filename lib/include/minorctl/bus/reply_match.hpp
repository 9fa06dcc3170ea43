#pragma once
// Which request a drive's reply answers, when nothing in the reply says so: one per joint, for a
// drive that answers each request once, in the order it got them (CAN keeps one sender's frames in
// order). MIT mode: a reply per frame; CiA 402: a TPDO1 per SYNC. The n-th reply answers the n-th
// request, so a reply to a request older than the awaited one (a bring-up command answered after
// its retry) is stale: counted, its state never used (docs/protocol.md, "Which cycle a reply
// answers").
//
// A cycle's reply is the one to the last request sent before begin_cycle(). One that has not come
// by end_collection() is written off as lost; if it comes after all, the reply after it is one more
// than the requests and takes the write-off back (a late reply: counted, and the newer reply is
// the state). After a write-off the first reply may be that late one, so the joint's feedback is
// complete only at end_collection() (the caller's deadline), where a single reply is taken for the
// awaited one: the assumption is that a reply comes within the cycle after its request. Replies
// beyond the requests and every write-off are surplus (a drive answering twice, two drives on one
// id), summed over the last kWindow cycles for the protocol's duplicate test.
// No clock, no heap; frame numbers are u32 and compared wrap-safe.
#include <array>
#include <cstddef>
#include <cstdint>

namespace minorctl::bus {

class ReplyMatch {
 public:
  static constexpr std::size_t kWindow = 8;  // cycles over which surplus replies are summed

  // A request that the drive will answer went out.
  void on_request() { ++sent_; }
  // The requests sent so far will never be answered (a motor silent in its rest mode).
  void forget_unanswered() { matched_ = sent_; }
  // From here on only the reply to the last request counts (enter motor mode's acknowledgement).
  void await_last() { awaited_ = sent_; }
  // True once the reply to the request awaited by await_last() came.
  bool answered_awaited() const { return !before(matched_, awaited_); }

  // A cycle begins: the reply to the last request sent is its feedback.
  void begin_cycle() {
    surplus_sum_ -= ring_[ring_next_];  // the ring starts zeroed: no fill count needed
    ring_[ring_next_] = surplus_;
    surplus_sum_ += surplus_;
    ring_next_ = static_cast<std::uint8_t>((ring_next_ + 1) % ring_.size());
    surplus_ = 0;
    awaited_ = sent_;
    current_ = fresh_ = false;
  }

  enum class Reply : std::uint8_t {
    kUse,    // answers the awaited request or a later one: the state to keep
    kStale,  // answers an older request: drop its state
  };
  Reply on_reply() {
    if (before(matched_, sent_)) {
      ++matched_;
    } else if (written_off_ > 0) {
      --written_off_;  // the reply to a written-off request came after all: this one is the newest
      ++late_;
    } else if (surplus_ < 0xFF) {
      ++surplus_;
    }
    if (before(matched_, awaited_)) {
      ++stale_;
      return Reply::kStale;
    }
    current_ = true;
    fresh_ = written_off_ == 0;
    return Reply::kUse;
  }

  // This cycle's reply came (and no late one may still stand in its place).
  bool fresh() const { return fresh_; }
  // Ends the cycle's collection; true when its reply came. may_write_off: a missing reply is taken
  // as lost (false while the drive is not yet enabled, whose enabling has its own timeout).
  bool end_collection(bool may_write_off) {
    if (current_ &&
        !fresh_) {  // one reply after a write-off, none after it: the write-off was a loss
      written_off_ = 0;
      fresh_ = true;
    }
    if (!fresh_ && may_write_off && before(matched_, awaited_)) {
      written_off_ += awaited_ - matched_;
      matched_ = awaited_;
    }
    return fresh_;
  }

  // Surplus replies this cycle plus those of the kWindow - 1 cycles before it.
  int surplus_in_window() const { return surplus_sum_ + surplus_; }
  std::uint32_t stale_replies() const { return stale_; }
  std::uint32_t late_replies() const { return late_; }

 private:
  static bool before(std::uint32_t a, std::uint32_t b) {
    return static_cast<std::int32_t>(a - b) < 0;
  }

  std::uint32_t sent_ = 0, matched_ = 0, awaited_ = 0;
  std::uint32_t written_off_ = 0;  // requests whose reply missed its cycle and may still come
  std::uint32_t stale_ = 0, late_ = 0;
  bool current_ = false, fresh_ = false;
  std::uint8_t surplus_ = 0;
  std::array<std::uint8_t, kWindow - 1> ring_{};
  std::uint8_t ring_next_ = 0;
  int surplus_sum_ = 0;
};

}  // namespace minorctl::bus
