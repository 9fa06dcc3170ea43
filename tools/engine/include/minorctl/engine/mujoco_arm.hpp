#pragma once
// MuJoCo (Debian's libmujoco-dev 2.2) holding one arm: an MJCF model (urdf/mjcf.hpp), its joints
// named in the chain's order, torques applied as generalised forces (a URDF model has no
// actuators). Sizes are the model's, at run time; mujoco_engine.hpp puts it behind PlantEngine<N>.
// Built without MuJoCo, load() says so and returns nothing (mujoco_absent.cpp).
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "minorctl/engine/urdf_arm.hpp"

namespace minorctl::engine {

// true when this build has MuJoCo.
bool mujoco_available();

class MujocoArm;

// What MuJoCo's model of a URDF arm is made of: the chain, gravity in the base frame, the period,
// and the arm's side of a model error (model_error.hpp; empty vectors: none).
struct MujocoSetup {
  UrdfArm urdf;
  std::array<double, 3> gravity_mps2{0, 0, -9.81};
  double period_s = 0.001;
  std::vector<double> mass_scale, armature_kgm2, viscous_Nmsprad, coulomb_Nm;
  double payload_kg = 0;
  std::array<double, 3> payload_offset_m{0, 0, 0};
};

// The arm in MuJoCo (urdf/mjcf.hpp writes it) at rest at q = 0, its moving joints in the chain's
// order; nullptr with a one-line message when this build has no MuJoCo, the URDF or chain is bad,
// it has not `joints` moving joints, or MuJoCo's compiler rejects it.
std::unique_ptr<MujocoArm> load_mujoco_arm(const MujocoSetup& setup, int joints,
                                           std::string& error);

class MujocoArm {
 public:
  // The model from MJCF text; nullptr with a one-line message in error (no MuJoCo in this build,
  // MuJoCo's compiler rejected it, a joint name it does not have).
  static std::unique_ptr<MujocoArm> load(const std::string& mjcf,
                                         const std::vector<std::string>& joint_names,
                                         std::string& error);
  ~MujocoArm();
  MujocoArm(const MujocoArm&) = delete;
  MujocoArm& operator=(const MujocoArm&) = delete;

  int joints() const;
  // Rotor inertia (kg m^2), viscous damping (N m s/rad) and Coulomb friction (MuJoCo's
  // frictionloss, N m) per joint, set on the model.
  void set_joint_terms(const double* armature_kgm2, const double* damping_Nmsprad,
                       const double* frictionloss_Nm);
  void set_state(const double* q_rad, const double* dq_radps);
  // One period of MuJoCo's RK4 under tau_Nm; the braked joints held where they are (their q
  // restored and dq zeroed after the step, docs/engines.md). false on a divergence: a non-finite
  // state or MuJoCo's own bad-acceleration warning (it resets its data); the arm keeps its last
  // finite q with zero speed.
  bool step(const double* tau_Nm, unsigned braked_mask, double period_s);
  const double* q_rad() const;
  const double* dq_radps() const;
  std::uint32_t divergences() const;
  // At (q, dq), without touching the state: M(q) row-major (armature included), the bias
  // C(q, dq) dq + g(q), and ddq under tau (friction and damping included).
  void dynamics(const double* q_rad, const double* dq_radps, double* mass_rowmajor,
                double* bias_Nm);
  void acceleration(const double* q_rad, const double* dq_radps, const double* tau_Nm,
                    double* ddq_radps2);

  struct Impl;

 private:
  explicit MujocoArm(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace minorctl::engine
