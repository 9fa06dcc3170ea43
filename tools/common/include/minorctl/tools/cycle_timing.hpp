#pragma once
// The real-time side of a periodic loop on Linux: an absolute-time period (clock_nanosleep with
// TIMER_ABSTIME on CLOCK_MONOTONIC, so a late cycle does not shift the ones after it), optional
// SCHED_FIFO and mlockall, and the statistics of the achieved period (jitter percentiles,
// deadline misses) kept in a buffer sized before the loop starts.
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

#include "minorctl/tools/quantile.hpp"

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
    late_ns_ = monotonic_ns() - due;  // after the sleep: a stall during it makes this cycle late too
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

// Records the start time of each cycle; reserve() before the loop so record() never allocates.
class CycleStats {
 public:
  void reserve(std::size_t cycles) { starts_ns_.reserve(cycles + 1); }
  void record(std::int64_t start_ns, bool on_time) {
    if (starts_ns_.size() < starts_ns_.capacity()) starts_ns_.push_back(start_ns);
    if (!on_time) ++misses_;
  }
  TimingSummary summarize(std::int64_t nominal_ns) const {
    TimingSummary s;
    s.deadline_misses = misses_;
    if (starts_ns_.size() < 2) return s;
    std::vector<double> jitter;
    double sum = 0;
    for (std::size_t i = 1; i < starts_ns_.size(); ++i) {
      const double p = static_cast<double>(starts_ns_[i] - starts_ns_[i - 1]);
      sum += p;
      jitter.push_back(std::abs(p - static_cast<double>(nominal_ns)) / 1e3);
    }
    s.cycles = jitter.size();
    s.mean_period_us = sum / static_cast<double>(jitter.size()) / 1e3;
    std::sort(jitter.begin(), jitter.end());
    s.p50_jitter_us = quantile_of_sorted(jitter, 0.50);
    s.p99_jitter_us = quantile_of_sorted(jitter, 0.99);
    s.max_jitter_us = jitter.back();
    return s;
  }
  std::size_t misses() const { return misses_; }

 private:
  std::vector<std::int64_t> starts_ns_;
  std::size_t misses_ = 0;
};

}  // namespace minorctl::tools
