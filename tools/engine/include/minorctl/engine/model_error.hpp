#pragma once
// A plant whose model is wrong on purpose, the controller's left nominal. Each field is one kind
// of error, with its unit; all zero (the default) is the nominal model. The arm's side (payload,
// mass, friction, armature) is applied by each engine in its own terms (own_engine.hpp,
// mujoco_engine.hpp); the drive's side (encoder, ripple, noise, delay) by drive_effects.hpp on top
// of either, so both engines get the same one.
#include <array>
#include <cstdint>

#include "minorctl/core/types.hpp"

namespace minorctl::engine {

template <int N>
struct ModelError {
  // A point mass at the tool frame's origin plus payload_offset_m (in the tool frame).
  double payload_kg = 0;
  std::array<double, 3> payload_offset_m{0, 0, 0};
  // Each link's mass and inertia times this (1: nominal); the centres of mass stay.
  Vec<double, N> mass_scale = Vec<double, N>::Ones();
  Vec<double, N> viscous_Nmsprad = Vec<double, N>::Zero();  // b: tau_f = -b dq
  Vec<double, N> coulomb_Nm = Vec<double, N>::Zero();       // c: tau_f = -c sign(dq)
  Vec<double, N> armature_kgm2 = Vec<double, N>::Zero();    // rotor inertia on M's diagonal
  // The drive's side: q in steps of 2 pi / encoder_counts (0: exact); the applied torque
  // tau (1 + ripple sin(ripple_periods q)) + a normal noise of noise_Nm standard deviation
  // (seeded by noise_seed); delay_cycles periods before a command takes effect.
  std::uint64_t encoder_counts = 0;
  double ripple = 0;
  double ripple_periods = 6;  // per revolution of the joint
  double noise_Nm = 0;
  std::uint64_t noise_seed = 1;
  int delay_cycles = 0;

  bool arm_nominal() const {
    return payload_kg == 0 && (mass_scale.array() == 1).all() && viscous_Nmsprad.isZero(0) &&
           coulomb_Nm.isZero(0) && armature_kgm2.isZero(0);
  }
  bool drive_nominal() const {
    return encoder_counts == 0 && ripple == 0 && noise_Nm == 0 && delay_cycles == 0;
  }
};

}  // namespace minorctl::engine
