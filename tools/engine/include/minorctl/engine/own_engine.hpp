#pragma once
// The project's own engine: the arm's model and RK4 (plant::ArmPlant), with the arm's side of a
// wrong model (model_error.hpp) applied to a copy of the model: the masses, a payload joined to
// the last link, armature and friction as core/rk4.hpp's JointTerms.
#include "minorctl/core/planar_arm.hpp"
#include "minorctl/core/spatial/serial_arm.hpp"
#include "minorctl/engine/model_error.hpp"
#include "minorctl/engine/plant_engine.hpp"
#include "minorctl/plant/arm_plant.hpp"
#include "minorctl/tools/body_inertia.hpp"

namespace minorctl::engine {

// The payload and the mass scales on a planar arm: the payload sits at the tool point (the end of
// the last link) plus the offset's x and y in the last link's frame.
template <int N>
void apply_mass_error(PlanarArm<N, double>& arm, const ModelError<N>& e) {
  for (int j = 0; j < N; ++j) {
    arm.links[j].mass_kg *= e.mass_scale[j];
    arm.links[j].inertia_kgm2 *= e.mass_scale[j];
  }
  if (!(e.payload_kg > 0)) return;
  auto& last = arm.links[N - 1];
  const Vec<double, 2> c(last.com_m[0], last.com_m[1]);
  const Vec<double, 2> p(last.length_m + e.payload_offset_m[0], e.payload_offset_m[1]);
  const double m = last.mass_kg + e.payload_kg;
  const Vec<double, 2> com = (last.mass_kg * c + e.payload_kg * p) / m;
  last.inertia_kgm2 +=
      last.mass_kg * (c - com).squaredNorm() + e.payload_kg * (p - com).squaredNorm();
  last.mass_kg = m;
  last.com_m = {com.x(), com.y()};
}

// The same on a spatial arm: the payload at the tool frame's origin plus the offset in the tool
// frame, added to the last link by the parallel-axis theorem.
template <int N, int M>
void apply_mass_error(SerialArm<N, M, double>& arm, const ModelError<N>& e) {
  for (int j = 0; j < N; ++j) {
    auto& link = arm.chain.joints[j].link;
    link.mass_kg *= e.mass_scale[j];
    for (double& v : link.inertia_kgm2) v *= e.mass_scale[j];
  }
  if (!(e.payload_kg > 0)) return;
  auto& link = arm.chain.joints[N - 1].link;
  tools::BodyInertia a;
  a.mass_kg = link.mass_kg;
  a.com_m = Vec<double, 3>(link.com_m[0], link.com_m[1], link.com_m[2]);
  a.inertia_kgm2 = link.inertia_matrix();
  tools::BodyInertia payload;
  payload.mass_kg = e.payload_kg;
  payload.com_m =
      Vec<double, 3>(e.payload_offset_m[0], e.payload_offset_m[1], e.payload_offset_m[2]);
  const tools::BodyInertia sum =
      tools::combined(a, payload, arm.chain.tool.rotation(), arm.chain.tool.translation());
  link.mass_kg = sum.mass_kg;
  link.com_m = {sum.com_m.x(), sum.com_m.y(), sum.com_m.z()};
  const auto& I = sum.inertia_kgm2;
  link.inertia_kgm2 = {I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)};
}

template <typename Arm>
class OwnEngine final : public PlantEngine<Arm::kJoints> {
 public:
  static constexpr int N = Arm::kJoints;
  using Vector = typename PlantEngine<N>::Vector;
  OwnEngine(const Arm& nominal, const JointState<Arm>& initial, const ModelError<N>& e)
      : arm_(with_error(nominal, e)), plant_(arm_, initial) {
    JointTerms<Arm> t;
    t.armature_kgm2 = e.armature_kgm2;
    t.viscous_Nmsprad = e.viscous_Nmsprad;
    t.coulomb_Nm = e.coulomb_Nm;
    plant_.set_joint_terms(t);
  }
  OwnEngine(const OwnEngine&) = delete;
  OwnEngine& operator=(const OwnEngine&) = delete;

  bool step(const Vector& torque_Nm, unsigned braked_mask, double period_s) override {
    return plant_.step(torque_Nm, braked_mask, period_s);
  }
  const Vector& q_rad() const override { return plant_.state().q_rad; }
  const Vector& dq_radps() const override { return plant_.state().dq_radps; }
  std::uint32_t divergences() const override { return plant_.divergences(); }
  const char* name() const override { return "own"; }
  const Arm& arm() const { return arm_; }  // the plant's model, with its errors

 private:
  static Arm with_error(Arm a, const ModelError<N>& e) {
    apply_mass_error(a, e);
    return a;
  }
  const Arm arm_;  // before plant_, which refers to it
  plant::ArmPlant<Arm, true> plant_;
};

}  // namespace minorctl::engine
