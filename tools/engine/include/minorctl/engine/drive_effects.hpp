#pragma once
// The drive's side of a wrong model (model_error.hpp), the same on top of either engine: the
// torque a drive applies is late, rippled and noisy; the angle it reports is an encoder's.
#include <cmath>
#include <deque>
#include <memory>
#include <utility>

#include "minorctl/core/splitmix64.hpp"
#include "minorctl/engine/model_error.hpp"
#include "minorctl/engine/plant_engine.hpp"

namespace minorctl::engine {

// q in whole encoder steps of 2 pi / counts (round to nearest); counts 0: q itself.
inline double encoder_angle_rad(double q_rad, std::uint64_t counts) {
  if (counts == 0) return q_rad;
  const double step_rad = 2.0 * 3.14159265358979323846 / static_cast<double>(counts);
  return std::nearbyint(q_rad / step_rad) * step_rad;
}

template <int N>
class DriveEffects final : public PlantEngine<N> {
 public:
  using Vector = typename PlantEngine<N>::Vector;
  DriveEffects(std::unique_ptr<PlantEngine<N>> inner, const ModelError<N>& e)
      : inner_(std::move(inner)), e_(e), rng_(e.noise_seed) {
    quantise();
  }

  bool step(const Vector& torque_Nm, unsigned braked_mask, double period_s) override {
    // delay_cycles late: the first command stands for the ones before it (the drive held it).
    if (history_.empty()) history_.assign(static_cast<std::size_t>(e_.delay_cycles), torque_Nm);
    history_.push_back(torque_Nm);
    Vector applied = history_.front();
    history_.pop_front();
    const Vector& q = inner_->q_rad();  // the true angle: the ripple is the motor's
    for (int j = 0; j < N; ++j) {
      applied[j] *= 1.0 + e_.ripple * std::sin(e_.ripple_periods * q[j]);
      if (e_.noise_Nm > 0) applied[j] += e_.noise_Nm * normal();
    }
    const bool ok = inner_->step(applied, braked_mask, period_s);
    quantise();
    return ok;
  }
  const Vector& q_rad() const override { return q_; }
  const Vector& dq_radps() const override { return inner_->dq_radps(); }
  std::uint32_t divergences() const override { return inner_->divergences(); }
  const char* name() const override { return inner_->name(); }

 private:
  void quantise() {
    for (int j = 0; j < N; ++j) q_[j] = encoder_angle_rad(inner_->q_rad()[j], e_.encoder_counts);
  }
  // Box-Muller on the project's generator: the same stream on every machine.
  double normal() {
    const double u1 = 1.0 - rng_.uniform01();  // (0, 1]
    const double u2 = rng_.uniform01();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
  }

  std::unique_ptr<PlantEngine<N>> inner_;
  ModelError<N> e_;
  SplitMix64 rng_;
  std::deque<Vector> history_;
  Vector q_ = Vector::Zero();
};

}  // namespace minorctl::engine
