#pragma once
// What an unsupervised run (minorctl-ctrl --no-supervision) would have been stopped for. Such a
// run is not stopped at a bound, so its summary names every bound it crossed and when it first
// did, instead of calling it `ok`. Each bound gets its own Supervisor with only that bound set (the
// rest unbounded), so each latches its own first crossing and the rules stay the supervisor's.
#include <algorithm>
#include <array>
#include <string>

#include "minorctl/core/run_summary.hpp"
#include "minorctl/supervision/supervisor.hpp"
#include "minorctl/tools/supervision_flags.hpp"

namespace minorctl::tools {

template <int N>
class BoundTally {
 public:
  using Limits = SupervisionLimits<double, N>;

  explicit BoundTally(const Limits& all) {
    auto only = [&](auto set) {
      Limits one;
      set(one);
      return Supervisor<double, N>(one);
    };
    watch_[0] = only([&](Limits& l) { l.task_error_max_m = all.task_error_max_m; });
    watch_[1] =
        only([&](Limits& l) { l.orientation_error_max_rad = all.orientation_error_max_rad; });
    watch_[2] = only([&](Limits& l) {
      for (std::size_t j = 0; j < l.joints.size(); ++j) {
        l.joints[j].q_min_rad = all.joints[j].q_min_rad;
        l.joints[j].q_max_rad = all.joints[j].q_max_rad;
      }
    });
    watch_[3] = only([&](Limits& l) {
      for (std::size_t j = 0; j < l.joints.size(); ++j)
        l.joints[j].dq_max_radps = all.joints[j].dq_max_radps;
    });
    watch_[4] = only([&](Limits& l) {
      for (std::size_t j = 0; j < l.joints.size(); ++j)
        l.joints[j].torque_max_Nm = all.joints[j].torque_max_Nm;
    });
    watch_[5] = only([&](Limits& l) { l.position_rate_max_radps = all.position_rate_max_radps; });
    watch_[6] = only([&](Limits& l) { l.near_singular_max_cycles = all.near_singular_max_cycles; });
    watch_[7] = only([&](Limits& l) { l.saturated_max_cycles = all.saturated_max_cycles; });
    watch_[kClamped] = only([&](Limits& l) { l.saturated_max_cycles = all.saturated_max_cycles; });
  }

  // One run cycle: the row minorctl-ctrl logs (measured q, dq, the errors) and the law's output.
  template <int M>
  void check(const RunRow<N, M>& row, const StepOutput<double, N>& law, double elapsed_s) {
    // The drive-clamp watcher sees the law as kOk, so that it latches the clamp, not the law's saturation.
    StepOutput<double, N> ok_law = law;
    ok_law.status = StepStatus::kOk;
    for (std::size_t i = 0; i < watch_.size(); ++i) {
      const StepOutput<double, N>& out = i == kClamped ? ok_law : law;
      if constexpr (M == 6) {
        watch_[i].check(row.q_rad, row.dq_radps, row.task_err_m, row.orient_err_rad, out,
                        elapsed_s);
      } else {
        watch_[i].check(row.q_rad, row.dq_radps, row.task_err_m, out, elapsed_s);
      }
    }
  }
  // After the cycle's torque went out: the joints whose command the bus clamped.
  void note_clamped(std::uint32_t joint_mask) { watch_[kClamped].note_clamped(joint_mask); }

  bool any() const {
    return std::any_of(watch_.begin(), watch_.end(), [](const auto& s) { return s.breached(); });
  }
  // "joint torque above its limit: joint 1, -1110 against the bound 1000, at t = 0.178 s; ..." in
  // the order they were first crossed (one per kind), or "" when none was.
  std::string crossed(double period_s) const {
    std::array<const BreachInfo<double>*, kWatchers> first{};
    int n = 0;
    for (const auto& s : watch_) {
      if (!s.breached()) continue;
      const bool seen = std::any_of(first.begin(), first.begin() + n,
                                    [&](const auto* b) { return b->what == s.breach().what; });
      if (!seen)
        first[static_cast<std::size_t>(n++)] =
            &s.breach();  // a non-finite value latches in every watcher: once
    }
    std::sort(first.begin(), first.begin() + n,
              [](const auto* a, const auto* b) { return a->cycle < b->cycle; });
    std::string text;
    for (int i = 0; i < n; ++i) {
      const BreachInfo<double>& b = *first[static_cast<std::size_t>(i)];
      text += (i > 0 ? "; " : "") + describe_breach(b, static_cast<double>(b.cycle) * period_s);
    }
    return text;
  }

 private:
  static constexpr std::size_t kWatchers = 9;
  static constexpr std::size_t kClamped = 8;
  std::array<Supervisor<double, N>, kWatchers> watch_;
};

}  // namespace minorctl::tools
