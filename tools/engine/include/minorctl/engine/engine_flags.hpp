#pragma once
// The plant's engine and its model error as flags (CLI11), shared by minorctl-sim and
// minorctl-plant: --engine own|mujoco, and one flag per kind of error (model_error.hpp), each in
// its unit. The controller's model is never touched by them: minorctl-ctrl has none of these flags,
// and minorctl-sim gives the law the nominal arm.
#include <CLI/CLI.hpp>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "minorctl/core/rk4.hpp"
#include "minorctl/engine/drive_effects.hpp"
#include "minorctl/engine/model_error.hpp"
#include "minorctl/engine/mujoco_engine.hpp"
#include "minorctl/engine/own_engine.hpp"
#include "minorctl/engine/urdf_arm.hpp"

namespace minorctl::engine {

struct EngineFlags {
  std::string engine = "own";
  double payload_kg = 0;
  std::vector<double> payload_offset_m{0, 0, 0};
  std::vector<double> mass_scale{1};
  std::vector<double> viscous_Nmsprad{0};
  std::vector<double> coulomb_Nm{0};
  std::vector<double> armature_kgm2{0};
  std::uint64_t encoder_counts = 0;
  double ripple = 0;
  double ripple_periods = 6;
  double noise_Nm = 0;
  std::uint64_t noise_seed = 1;
  int delay_cycles = 0;
  // Not a flag: the arm's URDF when the program read one (--urdf, tools/arm_choice.hpp); MuJoCo
  // loads it in place of the shipped arm's (shipped_urdf).
  UrdfArm urdf;

  void add_to(CLI::App& app) {
    app.add_option("--engine", engine,
                   "the plant's engine: own (the project's model and RK4) | mujoco (MuJoCo loading "
                   "the arm's URDF: every shipped arm, or --urdf)")
        ->capture_default_str()
        ->check(CLI::IsMember({"own", "mujoco"}));
    // The model errors: docs/engines.md. The controller keeps the nominal model.
    app.add_option("--payload", payload_kg,
                   "model error: a point mass at the tool the controller does not know, kg")
        ->capture_default_str();
    app.add_option("--payload-offset", payload_offset_m,
                   "model error: the payload's offset from the tool frame's origin, in the tool "
                   "frame, x,y,z in m")
        ->delimiter(',')
        ->expected(3);
    app.add_option("--mass-scale", mass_scale,
                   "model error: each link's mass and inertia times this, one value or one per "
                   "joint, comma separated")
        ->delimiter(',');
    app.add_option(
           "--viscous", viscous_Nmsprad,
           "model error: viscous friction per joint (one value or one per joint), N m s/rad")
        ->delimiter(',');
    app.add_option("--coulomb", coulomb_Nm,
                   "model error: Coulomb friction per joint (one value or one per joint), N m")
        ->delimiter(',');
    app.add_option("--armature", armature_kgm2,
                   "model error: rotor inertia on each joint (one value or one per joint), kg m^2")
        ->delimiter(',');
    app.add_option("--encoder-counts", encoder_counts,
                   "model error: the drives report q in steps of 2 pi / COUNTS (0: exact)")
        ->capture_default_str();
    app.add_option("--torque-ripple", ripple,
                   "model error: the applied torque is tau (1 + R sin(P q)), R a fraction")
        ->capture_default_str();
    app.add_option("--ripple-periods", ripple_periods,
                   "model error: P, the torque ripple's periods per joint revolution")
        ->capture_default_str();
    app.add_option("--torque-noise", noise_Nm,
                   "model error: normal noise on the applied torque, standard deviation in N m")
        ->capture_default_str();
    app.add_option("--noise-seed", noise_seed, "the torque noise's seed")->capture_default_str();
    app.add_option("--extra-delay", delay_cycles,
                   "model error: periods a torque command waits before it takes effect")
        ->capture_default_str()
        ->check(CLI::Range(0, 100));
  }

  // The error for N joints; false (with a message naming the flag) on a size or a value that is
  // not a finite number in its range.
  template <int N>
  bool build(ModelError<N>& e, std::string& error) const {
    auto per_joint = [&](const char* flag, const std::vector<double>& v, double lo, bool lo_open,
                         Vec<double, N>& out) {
      if (v.size() != 1 && v.size() != static_cast<std::size_t>(N)) {
        error = std::string(flag) + ": one value or " + std::to_string(N) +
                " (one per joint), got " + std::to_string(v.size());
        return false;
      }
      for (int j = 0; j < N; ++j) {
        const double x = v.size() == 1 ? v[0] : v[static_cast<std::size_t>(j)];
        if (!std::isfinite(x) || x < lo || (lo_open && x == lo) || x > 1e6) {
          error = std::string(flag) + ": " + std::to_string(x) + " is not a finite value " +
                  (lo_open ? "above " : "of at least ") + std::to_string(lo);
          return false;
        }
        out[j] = x;
      }
      return true;
    };
    auto scalar = [&](const char* flag, double x, double lo, double hi) {
      if (std::isfinite(x) && x >= lo && x <= hi) return true;
      error = std::string(flag) + ": " + std::to_string(x) + " is not in [" + std::to_string(lo) +
              ", " + std::to_string(hi) + "]";
      return false;
    };
    if (!per_joint("--mass-scale", mass_scale, 0, true, e.mass_scale) ||
        !per_joint("--viscous", viscous_Nmsprad, 0, false, e.viscous_Nmsprad) ||
        !per_joint("--coulomb", coulomb_Nm, 0, false, e.coulomb_Nm) ||
        !per_joint("--armature", armature_kgm2, 0, false, e.armature_kgm2) ||
        !scalar("--payload", payload_kg, 0, 1e4) || !scalar("--torque-ripple", ripple, 0, 1) ||
        !scalar("--ripple-periods", ripple_periods, 0, 1e4) ||
        !scalar("--torque-noise", noise_Nm, 0, 1e6))
      return false;
    for (int i = 0; i < 3; ++i) {
      if (!scalar("--payload-offset", payload_offset_m[static_cast<std::size_t>(i)], -100, 100))
        return false;
      e.payload_offset_m[static_cast<std::size_t>(i)] =
          payload_offset_m[static_cast<std::size_t>(i)];
    }
    e.payload_kg = payload_kg;
    e.encoder_counts = encoder_counts;
    e.ripple = ripple;
    e.ripple_periods = ripple_periods;
    e.noise_Nm = noise_Nm;
    e.noise_seed = noise_seed;
    e.delay_cycles = delay_cycles;
    return true;
  }

  // true when a model-error flag is off its default.
  bool model_error() const {
    auto all = [](const std::vector<double>& v, double x) {
      for (double y : v) {
        if (y != x) return false;
      }
      return true;
    };
    return payload_kg != 0 || !all(mass_scale, 1) || !all(viscous_Nmsprad, 0) ||
           !all(coulomb_Nm, 0) || !all(armature_kgm2, 0) || encoder_counts != 0 || ripple != 0 ||
           noise_Nm != 0 || delay_cycles != 0;
  }
  // false when every flag is at its default: the project's own engine with the nominal model.
  bool changes_plant() const { return engine != "own" || model_error(); }
};

template <int N>
const std::array<double, 2>& arm_gravity(const PlanarArm<N, double>& arm) {
  return arm.gravity_mps2;
}
template <int N, int M>
const std::array<double, 3>& arm_gravity(const SerialArm<N, M, double>& arm) {
  return arm.chain.gravity_mps2;
}

// The plant of arm_name (its URDF for MuJoCo: flags.urdf if the program read one, else
// shipped_urdf), nominal model `arm`, at `initial`, with the flags' error; nullptr with a
// one-line message in error.
template <typename Arm>
std::unique_ptr<PlantEngine<Arm::kJoints>> make_engine(const EngineFlags& flags,
                                                       const std::string& arm_name, const Arm& arm,
                                                       const JointState<Arm>& initial,
                                                       double period_s, std::string& error) {
  constexpr int N = Arm::kJoints;
  ModelError<N> e;
  if (!flags.build(e, error)) return nullptr;
  std::unique_ptr<PlantEngine<N>> p;
  if (flags.engine == "mujoco") {
    UrdfArm urdf = flags.urdf;
    if (urdf.text.empty() && !shipped_urdf(arm_name, urdf)) {
      error = "--engine mujoco: no URDF for --arm " + arm_name;
      return nullptr;
    }
    std::array<double, 3> gravity_mps2{};  // in the base frame: the plane is z = 0 for PlanarArm
    for (std::size_t i = 0; i < arm_gravity(arm).size(); ++i) gravity_mps2[i] = arm_gravity(arm)[i];
    p = make_mujoco_engine<N>(urdf, gravity_mps2, period_s, e, initial.q_rad, initial.dq_radps,
                              error);
    if (!p) {
      error = "--engine mujoco: " + error;
      return nullptr;
    }
  } else {
    p = std::make_unique<OwnEngine<Arm>>(arm, initial, e);
  }
  if (e.drive_nominal()) return p;
  return std::make_unique<DriveEffects<N>>(std::move(p), e);
}

}  // namespace minorctl::engine
