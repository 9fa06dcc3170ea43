#pragma once
// The plant's seam: what integrates the arm behind minorctl-plant's drives and minorctl-sim's
// laws. Torques in, q and dq out, brakes, divergence; two engines behind it (own_engine.hpp: the
// project's model and RK4, plant::ArmPlant; mujoco_engine.hpp: MuJoCo loading the arm's URDF) and
// the drive side of a wrong model on top of either (drive_effects.hpp). A host seam: virtual,
// heap-allocated, never in lib/.
#include <cstdint>

#include "minorctl/core/types.hpp"

namespace minorctl::engine {

template <int N>
class PlantEngine {
 public:
  using Vector = Vec<double, N>;
  virtual ~PlantEngine() = default;
  // One period under torque_Nm, held; braked_mask bit j: joint j's brake holds it. false when the
  // arm diverged: it keeps its last finite q with zero speed (the caller faults its drives).
  virtual bool step(const Vector& torque_Nm, unsigned braked_mask, double period_s) = 0;
  // The state the drives report (after encoder quantisation, drive_effects.hpp).
  virtual const Vector& q_rad() const = 0;
  virtual const Vector& dq_radps() const = 0;
  virtual std::uint32_t divergences() const = 0;
  virtual const char* name() const = 0;
};

}  // namespace minorctl::engine
