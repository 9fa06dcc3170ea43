#pragma once
// MuJoCo behind the plant's seam: the arm's URDF written as MJCF (urdf/mjcf.hpp), with the arm's
// side of a wrong model (model_error.hpp) in MuJoCo's terms: the payload a body at the tip, the
// mass scales on the bodies, armature, damping and frictionloss on the joints.
#include <memory>
#include <string>
#include <vector>

#include "minorctl/engine/model_error.hpp"
#include "minorctl/engine/mujoco_arm.hpp"
#include "minorctl/engine/plant_engine.hpp"
#include "minorctl/engine/urdf_arm.hpp"

namespace minorctl::engine {

template <int N>
class MujocoEngine final : public PlantEngine<N> {
 public:
  using Vector = typename PlantEngine<N>::Vector;
  explicit MujocoEngine(std::unique_ptr<MujocoArm> arm) : arm_(std::move(arm)) { read(); }

  bool step(const Vector& torque_Nm, unsigned braked_mask, double period_s) override {
    const bool ok = arm_->step(torque_Nm.data(), braked_mask, period_s);
    read();
    return ok;
  }
  const Vector& q_rad() const override { return q_; }
  const Vector& dq_radps() const override { return dq_; }
  std::uint32_t divergences() const override { return arm_->divergences(); }
  const char* name() const override { return "mujoco"; }
  MujocoArm& mujoco() { return *arm_; }

 private:
  void read() {
    q_ = Eigen::Map<const Vector>(arm_->q_rad());
    dq_ = Eigen::Map<const Vector>(arm_->dq_radps());
  }
  std::unique_ptr<MujocoArm> arm_;
  Vector q_, dq_;
};

// The URDF arm in MuJoCo at (q, dq), gravity in the base frame, with the error e; nullptr with a
// one-line message in error.
template <int N>
std::unique_ptr<MujocoEngine<N>> make_mujoco_engine(const UrdfArm& urdf,
                                                    const std::array<double, 3>& gravity_mps2,
                                                    double period_s, const ModelError<N>& e,
                                                    const Vec<double, N>& q_rad,
                                                    const Vec<double, N>& dq_radps,
                                                    std::string& error) {
  auto v = [](const Vec<double, N>& x) { return std::vector<double>(x.data(), x.data() + N); };
  MujocoSetup s;
  s.urdf = urdf;
  s.gravity_mps2 = gravity_mps2;
  s.period_s = period_s;
  s.mass_scale = v(e.mass_scale);
  s.armature_kgm2 = v(e.armature_kgm2);
  s.viscous_Nmsprad = v(e.viscous_Nmsprad);
  s.coulomb_Nm = v(e.coulomb_Nm);
  s.payload_kg = e.payload_kg;
  s.payload_offset_m = e.payload_offset_m;
  std::unique_ptr<MujocoArm> arm = load_mujoco_arm(s, N, error);
  if (!arm) return nullptr;
  arm->set_state(q_rad.data(), dq_radps.data());
  return std::make_unique<MujocoEngine<N>>(std::move(arm));
}

}  // namespace minorctl::engine
