#pragma once
// What each bus of a run carried, for the programs' summaries: the frames each way, the bits they
// took (nominal and worst-case stuffing, can/frame_bits.hpp), the load that makes at the control
// rate, and per cycle how long after the cycle began the bus's feedback was complete. Fixed memory
// however long the run (the latency is a DurationHistogram).
#include <cstdint>
#include <cstdio>
#include <string>

#include "minorctl/can/frame.hpp"
#include "minorctl/can/frame_bits.hpp"
#include "minorctl/tools/cycle_timing.hpp"

namespace minorctl::tools {

class BusTraffic {
 public:
  void sent(const can::Frame& f) { count(f, frames_out_); }
  void received(const can::Frame& f) { count(f, frames_in_); }
  // The bus's feedback was complete this long after the cycle began.
  void feedback_complete_after(std::int64_t ns) { feedback_.record(ns); }
  // A cycle ended without this bus's feedback complete.
  void feedback_incomplete() { ++incomplete_; }

  std::uint64_t frames_out() const { return frames_out_; }
  std::uint64_t frames_in() const { return frames_in_; }
  std::uint64_t bits_nominal() const { return bits_nominal_; }
  std::uint64_t bits_worst() const { return bits_worst_; }
  const DurationHistogram& feedback() const { return feedback_; }
  std::uint64_t feedback_incomplete_cycles() const { return incomplete_; }

  // Load in percent at the control rate: the bits of an average cycle, rate_hz times a second.
  double load_percent(std::uint64_t bits, std::uint64_t cycles, double rate_hz,
                      double bitrate) const {
    return cycles == 0 ? 0.0
                       : 100.0 * static_cast<double>(bits) / static_cast<double>(cycles) * rate_hz /
                             bitrate;
  }

  // One line of the summary.
  std::string line(std::size_t bus, const std::string& iface, std::uint64_t cycles, double rate_hz,
                   double bitrate) const {
    char buf[400];
    const double per_cycle =
        cycles == 0 ? 0.0
                    : static_cast<double>(frames_out_ + frames_in_) / static_cast<double>(cycles);
    std::snprintf(buf, sizeof buf,
                  "bus %zu (%s): frames out %llu, in %llu (%.2f per cycle), load at %.0f Hz and "
                  "%.0f kbit/s %.2f %% nominal, "
                  "%.2f %% worst-case stuffing; feedback complete after p50 %.1f us, p99 %.1f us, "
                  "max %.1f us "
                  "(%llu cycles without)\n",
                  bus, iface.c_str(), static_cast<unsigned long long>(frames_out_),
                  static_cast<unsigned long long>(frames_in_), per_cycle, rate_hz, bitrate / 1e3,
                  load_percent(bits_nominal_, cycles, rate_hz, bitrate),
                  load_percent(bits_worst_, cycles, rate_hz, bitrate), feedback_.quantile_us(0.5),
                  feedback_.quantile_us(0.99), feedback_.max_us(),
                  static_cast<unsigned long long>(incomplete_));
    return buf;
  }

 private:
  void count(const can::Frame& f, std::uint64_t& frames) {
    ++frames;
    bits_nominal_ += can::nominal_bits(f.dlc);
    bits_worst_ += can::worst_case_bits(f.dlc);
  }

  std::uint64_t frames_out_ = 0, frames_in_ = 0, bits_nominal_ = 0, bits_worst_ = 0,
                incomplete_ = 0;
  DurationHistogram feedback_;
};

}  // namespace minorctl::tools
