#pragma once
// The paper's task (Sec. 4): a straight Cartesian line from the start pose with constant
// acceleration a over the first half of the duration and -a over the second, starting and
// ending at rest. Before t = 0 it waits at the start, after t = T it holds the end point.
#include "minorctl/core/step_types.hpp"

namespace minorctl {

template <typename Scalar, int M>
class StraightLineTrajectory {
 public:
  StraightLineTrajectory(const Vec<Scalar, M>& start_m, const Vec<Scalar, M>& acceleration_mps2,
                         Scalar duration_s)
      : start_m_(start_m), accel_mps2_(acceleration_mps2), duration_s_(duration_s) {}

  TaskTarget<Scalar, M> at(Scalar t_s) const {
    const Scalar half = duration_s_ / Scalar(2);
    TaskTarget<Scalar, M> x;
    if (!(t_s > Scalar(0))) {
      x.position_m = start_m_;
    } else if (t_s < half) {
      x.position_m = start_m_ + Scalar(0.5) * t_s * t_s * accel_mps2_;
      x.velocity_mps = t_s * accel_mps2_;
      x.acceleration_mps2 = accel_mps2_;
    } else if (t_s < duration_s_) {
      const Scalar u = t_s - half;
      x.position_m =
          start_m_ + (Scalar(0.5) * half * half + half * u - Scalar(0.5) * u * u) * accel_mps2_;
      x.velocity_mps = (half - u) * accel_mps2_;
      x.acceleration_mps2 = -accel_mps2_;
    } else {
      x.position_m = end_m();
    }
    return x;
  }

  Vec<Scalar, M> end_m() const {
    return start_m_ + (duration_s_ * duration_s_ / Scalar(4)) * accel_mps2_;
  }
  Scalar duration_s() const { return duration_s_; }
  const Vec<Scalar, M>& start_m() const { return start_m_; }
  const Vec<Scalar, M>& acceleration_mps2() const { return accel_mps2_; }

 private:
  Vec<Scalar, M> start_m_;
  Vec<Scalar, M> accel_mps2_;
  Scalar duration_s_;
};

// The line traversed `passes` times, forth and back: pass k (from 0) runs the profile above from
// the start to the end when k is even and from the end to the start when odd, each in the same
// duration, at rest at every turn. For long runs (soaks) on one stretch of the workspace.
template <typename Scalar, int M>
class BackAndForthTrajectory {
 public:
  BackAndForthTrajectory(const StraightLineTrajectory<Scalar, M>& forth, int passes)
      : forth_(forth),
        back_(forth.end_m(), -forth.acceleration_mps2(), forth.duration_s()),
        passes_(passes < 1 ? 1 : passes) {}

  TaskTarget<Scalar, M> at(Scalar t_s) const {
    const Scalar T = forth_.duration_s();
    if (!(t_s > Scalar(0))) return forth_.at(Scalar(0));
    int k = static_cast<int>(t_s / T);
    if (k >= passes_) k = passes_ - 1;  // past the last pass: its end, at rest
    const Scalar local = t_s - static_cast<Scalar>(k) * T;
    return (k % 2 == 0) ? forth_.at(local) : back_.at(local);
  }
  Scalar duration_s() const { return static_cast<Scalar>(passes_) * forth_.duration_s(); }
  int passes() const { return passes_; }

 private:
  StraightLineTrajectory<Scalar, M> forth_;
  StraightLineTrajectory<Scalar, M> back_;
  int passes_;
};

}  // namespace minorctl
