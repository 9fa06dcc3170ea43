#pragma once
// A late host. In real time the trajectory clock and the Delta t of Eq. (9) advance one period per
// cycle whether or not the cycle ran on time, so a late cycle is counted here, and after a run of
// consecutive late cycles the controller stops (as Franka's communication constraint reflex does)
// rather than carry on with a law that integrates a time that did not pass.
//
// Two kinds of overrun:
//   - late start (start_cycle()): the cycle began more than the tolerance after its schedule;
//   - stale feedback (on_stale_feedback()): when the torque would go out, the joint state it was
//     computed from is older than one period (the host stalled inside the cycle). That torque
//     must not be sent.
// A cycle that is both counts once in the run of consecutive overruns.
// Times are microseconds from the caller's clock; no OS, no heap.
#include <cstdint>

namespace minorctl {

struct OverrunLimits {
  std::int64_t tolerance_us = 0;     // a start later than this after its schedule is an overrun
  std::int32_t max_consecutive = 0;  // this many overruns in a row: stop (0: never)
};

class OverrunMonitor {
 public:
  explicit OverrunMonitor(const OverrunLimits& limits = {}) : limits_(limits) {}

  // At the start of each cycle: how late it started after its schedule (<= 0: on time). Returns
  // whether that makes it an overrun.
  bool start_cycle(std::int64_t late_us) {
    if (late_us > worst_late_us_) worst_late_us_ = late_us;
    if (!this_cycle_) run_ = 0;  // the cycle before ended without an overrun: the run is over
    stale_this_cycle_ = false;
    this_cycle_ = late_us > limits_.tolerance_us;
    if (this_cycle_) {
      ++late_;
      count_in_run();
    }
    return this_cycle_;
  }

  // The cycle's feedback was older than a period when its torque was due (that torque is not sent):
  // an overrun too, counted once per cycle in the run.
  // Counted once per cycle, however often it is reported.
  void on_stale_feedback() {
    if (stale_this_cycle_) return;
    stale_this_cycle_ = true;
    ++stale_;
    if (!this_cycle_) {
      this_cycle_ = true;
      count_in_run();
    }
  }

  // max_consecutive overruns in a row have happened (latched).
  bool tripped() const { return tripped_; }
  std::uint64_t overruns() const { return late_ + stale_; }
  std::uint64_t late_starts() const { return late_; }
  std::uint64_t stale_feedback() const { return stale_; }
  std::int32_t longest_run() const { return longest_run_; }
  std::int64_t worst_late_us() const { return worst_late_us_; }
  const OverrunLimits& limits() const { return limits_; }

 private:
  OverrunLimits limits_;
  std::uint64_t late_ = 0;
  std::uint64_t stale_ = 0;
  std::int32_t run_ = 0;
  std::int32_t longest_run_ = 0;
  std::int64_t worst_late_us_ = 0;
  bool this_cycle_ = false;
  bool stale_this_cycle_ = false;
  bool tripped_ = false;

  void count_in_run() {
    if (++run_ > longest_run_) longest_run_ = run_;
    if (limits_.max_consecutive > 0 && run_ >= limits_.max_consecutive) tripped_ = true;
  }
};

}  // namespace minorctl
