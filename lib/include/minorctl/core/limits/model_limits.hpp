#pragma once
// The limit stage's bounds from an arm model's own joint limits (`--limits model` in the programs,
// the firmware's Panda image): the law keeps a margin inside each range and some headroom under each
// speed limit, so that what the arm measures stays within the limits the supervisor watches; a
// joint whose model gives no acceleration limit gets a default one (docs/theory.md, "Limits inside
// the law").
#include "minorctl/core/limits/limit_stage.hpp"
#include "minorctl/core/spatial/serial_chain.hpp"

namespace minorctl {

template <typename Scalar>
struct ModelLimitOptions {
  // For a joint whose model gives none, in rad/s^2: the deceleration at which it must still stop
  // inside its range. A choice of this project (the iiwa 14's maker publishes none).
  Scalar default_accel_radps2 = Scalar(10);
  // How far inside each range the law keeps: the arm's tracking of the bounded reference and the
  // measurement's rounding must not cross the range itself.
  Scalar range_margin_rad = Scalar(0.01);
  // The share of each speed limit the law may use: the plant's speed at the end of a period
  // differs from dq + ddq dt by the change of M and N within it.
  Scalar speed_share = Scalar(0.99);
};

template <int N, typename Scalar>
LimitConfig<Scalar, N> model_limits(const SerialChain<N, Scalar>& chain,
                                    const ModelLimitOptions<Scalar>& opt) {
  LimitConfig<Scalar, N> cfg;
  cfg.enabled = true;
  for (int j = 0; j < N; ++j) {
    JointLimits<Scalar> l = chain.joints[j].limits;
    if (!(l.ddq_max_radps2 < std::numeric_limits<Scalar>::infinity()))
      l.ddq_max_radps2 = opt.default_accel_radps2;
    l.dq_max_radps *= opt.speed_share;
    if (l.q_max_rad - l.q_min_rad > Scalar(2) * opt.range_margin_rad) {
      l.q_min_rad += opt.range_margin_rad;
      l.q_max_rad -= opt.range_margin_rad;
    }
    cfg.joints[static_cast<std::size_t>(j)] = l;
  }
  return cfg;
}

}  // namespace minorctl
