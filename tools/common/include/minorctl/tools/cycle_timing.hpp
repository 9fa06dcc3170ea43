#pragma once
// The real-time side of a periodic loop on Linux: an absolute-time period (clock_nanosleep with
// TIMER_ABSTIME on CLOCK_MONOTONIC, so a late cycle does not shift the ones after it), optional
// SCHED_FIFO and mlockall, and the statistics of the achieved period (jitter percentiles,
// deadline misses) in fixed memory, so a soak of hours stays flat.
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace minorctl::tools {

inline std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

// What real-time privileges were obtained; each is optional and reported, never required.
struct RealtimeSetup {
  bool fifo = false;
  bool locked = false;
  std::string note;
};

inline RealtimeSetup request_realtime(int fifo_priority) {
  RealtimeSetup r;
  if (fifo_priority > 0) {
    sched_param sp{};
    sp.sched_priority = fifo_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) == 0) {
      r.fifo = true;
    } else {
      r.note += std::string("SCHED_FIFO not granted (") + std::strerror(errno) + "); ";
    }
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    r.locked = true;
  } else {
    r.note += std::string("mlockall failed (") + std::strerror(errno) + "); ";
  }
  return r;
}

class PeriodicClock {
 public:
  explicit PeriodicClock(std::int64_t period_ns) : period_ns_(period_ns) {}
  void start() {
    clock_gettime(CLOCK_MONOTONIC, &next_);
    advance();
  }
  // Sleeps until the next period boundary. Returns false if the boundary had already passed
  // (a deadline miss); the schedule is kept, not reset, so misses are counted honestly, and after
  // a stall the missed boundaries come back as a burst of late cycles.
  bool wait() {
    const std::int64_t now = monotonic_ns();
    const std::int64_t due = std::int64_t{next_.tv_sec} * 1'000'000'000 + next_.tv_nsec;
    const bool on_time = now <= due;
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next_, nullptr) == EINTR) {
    }
    late_ns_ =
        monotonic_ns() - due;  // after the sleep: a stall during it makes this cycle late too
    advance();
    return on_time;
  }
  std::int64_t period_ns() const { return period_ns_; }
  // How late the last wait() returned after its boundary: the wake-up latency, or more when the
  // boundary had passed or the process was stopped while it slept.
  std::int64_t last_late_ns() const { return late_ns_; }

 private:
  void advance() {
    next_.tv_nsec += period_ns_;
    while (next_.tv_nsec >= 1'000'000'000) {
      next_.tv_nsec -= 1'000'000'000;
      ++next_.tv_sec;
    }
  }
  std::int64_t period_ns_;
  timespec next_{};
  std::int64_t late_ns_ = 0;
};

struct TimingSummary {
  std::size_t cycles = 0;
  double mean_period_us = 0;
  double p50_jitter_us = 0;  // |period - nominal|
  double p99_jitter_us = 0;
  double max_jitter_us = 0;
  std::size_t deadline_misses = 0;
};

// Durations in fixed memory, however long the run: 1 us bins up to 10 ms, then 100 us bins up to
// 1 s, then one overflow bin, so the percentiles are exact to the bin width and the maximum is
// exact. Nothing is allocated after construction. The cycle's jitter (CycleStats) and each bus's
// feedback latency (BusTraffic) are kept in one.
class DurationHistogram {
 public:
  static constexpr int kFineBins = 10'000;   // 1 us each: 0 .. 10 ms
  static constexpr int kCoarseBins = 9'900;  // 100 us each: 10 ms .. 1 s
  DurationHistogram() : bins_(kFineBins + kCoarseBins + 1, 0) {}

  void record(std::int64_t ns) {
    if (ns < 0) ns = 0;
    max_ns_ = std::max(max_ns_, ns);
    ++bins_[static_cast<std::size_t>(bin_of(ns))];
    ++count_;
  }
  std::uint64_t count() const { return count_; }
  double max_us() const { return static_cast<double>(max_ns_) / 1e3; }
  // Nearest rank, as tools::quantile_of_sorted (the value at rank round(q (n - 1)) from 0), read
  // off as its bin's upper edge: never below the value, at most a bin width above it, and never
  // above the exact maximum. 0 when empty.
  double quantile_us(double q) const {
    if (count_ == 0) return 0;
    const std::uint64_t rank =
        static_cast<std::uint64_t>(std::llround(q * static_cast<double>(count_ - 1))) + 1;
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < bins_.size(); ++b) {
      seen += bins_[b];
      if (seen >= rank) return std::min(bin_upper_us(static_cast<int>(b)), max_us());
    }
    return max_us();
  }

  // The bin of a duration, and the upper edge of a bin in us (the overflow bin: the maximum).
  static int bin_of(std::int64_t ns) {
    const std::int64_t us = ns / 1000;
    if (us < kFineBins) return static_cast<int>(us);
    const std::int64_t coarse = (us - kFineBins) / 100;
    return coarse < kCoarseBins ? kFineBins + static_cast<int>(coarse) : kFineBins + kCoarseBins;
  }
  double bin_upper_us(int bin) const {
    if (bin < kFineBins) return bin + 1.0;
    if (bin < kFineBins + kCoarseBins) return kFineBins + (bin - kFineBins + 1) * 100.0;
    return max_us();
  }

 private:
  std::vector<std::uint32_t> bins_;
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

// The statistics of the achieved period: each period's jitter |period - nominal| in a
// DurationHistogram, the mean period and the deadline misses.
class CycleStats {
 public:
  explicit CycleStats(std::int64_t nominal_ns) : nominal_ns_(nominal_ns) {}

  void record(std::int64_t start_ns, bool on_time) {
    if (!on_time) ++misses_;
    if (have_last_) {
      const std::int64_t period = start_ns - last_ns_;
      sum_period_ns_ += static_cast<double>(period);
      jitter_.record(period > nominal_ns_ ? period - nominal_ns_ : nominal_ns_ - period);
    }
    last_ns_ = start_ns;
    have_last_ = true;
  }
  TimingSummary summarize() const {
    TimingSummary s;
    s.deadline_misses = misses_;
    s.cycles = jitter_.count();
    if (s.cycles == 0) return s;
    s.mean_period_us = sum_period_ns_ / static_cast<double>(s.cycles) / 1e3;
    s.p50_jitter_us = jitter_.quantile_us(0.50);
    s.p99_jitter_us = jitter_.quantile_us(0.99);
    s.max_jitter_us = jitter_.max_us();
    return s;
  }
  std::size_t misses() const { return misses_; }

 private:
  std::int64_t nominal_ns_;
  DurationHistogram jitter_;
  double sum_period_ns_ = 0;
  std::int64_t last_ns_ = 0;
  bool have_last_ = false;
  std::size_t misses_ = 0;
};

}  // namespace minorctl::tools
