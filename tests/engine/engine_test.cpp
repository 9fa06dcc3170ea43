// The plant's engines (tools/engine). MuJoCo against the project's model: M(q) and the bias torque
// to 1e-12 at random states, and a second of RK4 at 1 ms under the same torques to 1e-9 rad, on
// the Panda and the iiwa 14 loaded from their URDFs. The model errors in both engines against each
// other (two independent compositions of a payload and a mass scale, armature and damping) and
// the drive's effects against their closed forms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "minorctl/arms/compiled_arms.hpp"
#include "minorctl/core/experiment.hpp"
#include "minorctl/core/splitmix64.hpp"
#include "minorctl/engine/drive_effects.hpp"
#include "minorctl/engine/mujoco_engine.hpp"
#include "minorctl/engine/own_engine.hpp"
#include "minorctl/models/scenarios.hpp"

namespace {

using namespace minorctl;
using Arm = arms::Serial7Position;
using V = Arm::JointVector;
using engine::ModelError;

struct Case {
  const char* name;
  Arm arm;
};

std::vector<Case> arms_under_test() {
  return {{"panda", models::panda<3>()}, {"iiwa14", models::iiwa14<3>()}};
}

engine::UrdfArm urdf_of(const char* name) {
  engine::UrdfArm u;
  EXPECT_TRUE(engine::shipped_urdf(name, u));
  return u;
}

V random_in(SplitMix64& rng, double lo, double hi) {
  V v;
  for (int j = 0; j < 7; ++j) v[j] = lo + (hi - lo) * rng.uniform01();
  return v;
}

// The MuJoCo engine of a shipped arm with error e, at (q, dq).
std::unique_ptr<engine::MujocoEngine<7>> mujoco(const char* name, const Arm& arm,
                                                const ModelError<7>& e = {}, V q = V::Zero(),
                                                V dq = V::Zero()) {
  std::string error;
  auto m =
      engine::make_mujoco_engine<7>(urdf_of(name), arm.chain.gravity_mps2, 0.001, e, q, dq, error);
  EXPECT_NE(m, nullptr) << error;
  return m;
}

// The largest differences are printed for docs/engines.md; the test asserts the tolerance.
void expect_same_dynamics(const char* name, const Arm& model, engine::MujocoArm& mj, double tol,
                          int states, std::uint64_t seed) {
  SplitMix64 rng(seed);
  Arm::Data d;
  double worst_M = 0, worst_bias = 0;
  for (int k = 0; k < states; ++k) {
    const V q = random_in(rng, -2.5, 2.5);
    const V dq = random_in(rng, -2, 2);
    model.compute_frames(d, q);
    model.compute_dynamics(d, dq);
    Mat<double, 7, 7> M;
    V bias;
    mj.dynamics(q.data(), dq.data(), M.data(), bias.data());  // symmetric: row- or column-major
    EXPECT_LE((M - d.mass).cwiseAbs().maxCoeff(), tol) << name << " state " << k;
    EXPECT_LE((bias - d.bias_Nm).cwiseAbs().maxCoeff(), tol) << name << " state " << k;
    worst_M = std::max(worst_M, (M - d.mass).cwiseAbs().maxCoeff());
    worst_bias = std::max(worst_bias, (bias - d.bias_Nm).cwiseAbs().maxCoeff());
  }
  std::printf("measured: %s, %d states: max |M - M_model| %.1e, max |bias - bias_model| %.1e N m\n",
              name, states, worst_M, worst_bias);
}

TEST(MujocoEngine, MassMatrixAndBiasEqualTheModelAtRandomStates) {
  if (!engine::mujoco_available()) GTEST_SKIP() << "this build has no MuJoCo";
  for (const Case& c : arms_under_test()) {
    auto m = mujoco(c.name, c.arm);
    ASSERT_NE(m, nullptr);
    expect_same_dynamics(c.name, c.arm, m->mujoco(), 1e-12, 50, 11);
  }
}

TEST(MujocoEngine, OneSecondOfRk4AgreesWithTheProjectsPlant) {
  if (!engine::mujoco_available()) GTEST_SKIP() << "this build has no MuJoCo";
  for (const Case& c : arms_under_test()) {
    SplitMix64 rng(5);
    const V q0 = random_in(rng, -1, 1);
    const V dq0 = random_in(rng, -0.5, 0.5);
    auto mj = mujoco(c.name, c.arm, {}, q0, dq0);
    ASSERT_NE(mj, nullptr);
    JointState<Arm> s0;
    s0.q_rad = q0;
    s0.dq_radps = dq0;
    engine::OwnEngine<Arm> own(c.arm, s0, {});
    // One torque sequence for both, computed on the own engine's state: a soft computed-torque
    // PD about the start with sines, M (25 e - 10 de + 20 sin(2 j t)) + bias, so that the arm
    // swings through a few tenths of a radian and stays near its start.
    Arm::Data d;
    double worst = 0;
    for (int i = 0; i < 1000; ++i) {
      c.arm.compute_frames(d, own.q_rad());
      c.arm.compute_dynamics(d, own.dq_radps());
      V ddq = 25.0 * (q0 - own.q_rad()) - 10.0 * own.dq_radps();
      for (int j = 0; j < 7; ++j) ddq[j] += 20.0 * std::sin(2.0 * (j + 1) * i * 0.001);
      const V tau = d.mass * ddq + d.bias_Nm;
      ASSERT_TRUE(own.step(tau, 0, 0.001));
      ASSERT_TRUE(mj->step(tau, 0, 0.001));
      worst = std::max(worst, (own.q_rad() - mj->q_rad()).cwiseAbs().maxCoeff());
    }
    EXPECT_LE(worst, 1e-9) << c.name;
    std::printf(
        "measured: %s, 1 s of RK4 at 1 ms: max |q - q_own| %.1e rad, the arm moved %.2f rad\n",
        c.name, worst, (own.q_rad() - q0).cwiseAbs().maxCoeff());
    EXPECT_GT((own.q_rad() - q0).cwiseAbs().maxCoeff(), 0.1) << c.name << ": the arm moved";
  }
}

// The paper's arm from models/urdf/planar3.urdf: the same dynamics as paper_scenario()'s model, and
// the payload on it composed the same way by both engines.
TEST(MujocoEngine, ThePlanarArmsUrdfIsThePapersModel) {
  if (!engine::mujoco_available()) GTEST_SKIP() << "this build has no MuJoCo";
  using Planar = arms::Planar3;
  const Planar arm = paper_scenario<double>().arm;
  engine::UrdfArm u;
  ASSERT_TRUE(engine::shipped_urdf("planar3", u));
  ModelError<3> e;
  e.payload_kg = 2;
  e.payload_offset_m = {0.1, -0.05, 0};
  e.mass_scale << 1.1, 1, 0.9;
  for (const bool with_error : {false, true}) {
    std::string error;
    const ModelError<3> err = with_error ? e : ModelError<3>{};
    auto mj = engine::make_mujoco_engine<3>(u, {0, -9.81, 0}, 0.002, err, Vec<double, 3>::Zero(),
                                            Vec<double, 3>::Zero(), error);
    ASSERT_NE(mj, nullptr) << error;
    const engine::OwnEngine<Planar> own(arm, JointState<Planar>{}, err);
    SplitMix64 rng(21);
    Planar::Data d;
    for (int k = 0; k < 30; ++k) {
      Vec<double, 3> q, dq;
      for (int j = 0; j < 3; ++j) {
        q[j] = -3 + 6 * rng.uniform01();
        dq[j] = -2 + 4 * rng.uniform01();
      }
      own.arm().compute_frames(d, q);
      own.arm().compute_dynamics(d, dq);
      Mat<double, 3, 3> M;
      Vec<double, 3> bias;
      mj->mujoco().dynamics(q.data(), dq.data(), M.data(), bias.data());
      EXPECT_LE((M - d.mass).cwiseAbs().maxCoeff(), 1e-12) << "error " << with_error;
      EXPECT_LE((bias - d.bias_Nm).cwiseAbs().maxCoeff(), 1e-12) << "error " << with_error;
    }
  }
}

TEST(MujocoEngine, PayloadAndMassScaleComposeAsTheOwnEngines) {
  if (!engine::mujoco_available()) GTEST_SKIP() << "this build has no MuJoCo";
  for (const Case& c : arms_under_test()) {
    ModelError<7> e;
    e.payload_kg = 1.5;
    e.payload_offset_m = {0.01, -0.02, 0.08};
    e.mass_scale << 1.1, 0.9, 1.05, 0.95, 1.2, 0.8, 1.3;
    JointState<Arm> s0;
    const engine::OwnEngine<Arm> own(c.arm, s0, e);
    auto mj = mujoco(c.name, c.arm, e);
    ASSERT_NE(mj, nullptr);
    // Two independent routes: the last link's inertia summed here, MuJoCo's bodies summed there.
    expect_same_dynamics(c.name, own.arm(), mj->mujoco(), 1e-12, 20, 12);
    // And the error is there: the nominal model is well away.
    Mat<double, 7, 7> M;
    V bias;
    const V q = V::Constant(0.3);
    mj->mujoco().dynamics(q.data(), V::Zero().eval().data(), M.data(), bias.data());
    Arm::Data d;
    c.arm.compute_frames(d, q);
    c.arm.compute_dynamics(d, V::Zero());
    EXPECT_GT((bias - d.bias_Nm).cwiseAbs().maxCoeff(), 1.0) << c.name;
  }
}

TEST(MujocoEngine, ArmatureAndDampingActAsTheOwnEngines) {
  if (!engine::mujoco_available()) GTEST_SKIP() << "this build has no MuJoCo";
  const Case c = arms_under_test()[0];
  ModelError<7> e;
  e.armature_kgm2 << 0.3, 0.3, 0.2, 0.2, 0.1, 0.1, 0.05;
  e.viscous_Nmsprad << 2, 2, 1.5, 1.5, 1, 1, 0.5;
  auto mj = mujoco(c.name, c.arm, e);
  ASSERT_NE(mj, nullptr);
  JointTerms<Arm> t;
  t.armature_kgm2 = e.armature_kgm2;
  t.viscous_Nmsprad = e.viscous_Nmsprad;
  SplitMix64 rng(13);
  for (int k = 0; k < 20; ++k) {
    const V q = random_in(rng, -2.5, 2.5);
    const V dq = random_in(rng, -2, 2);
    const V tau = random_in(rng, -20, 20);
    V ddq_mj;
    mj->mujoco().acceleration(q.data(), dq.data(), tau.data(), ddq_mj.data());
    const V ddq = forward_dynamics(c.arm, q, dq, tau, 0, &t);
    EXPECT_LE((ddq - ddq_mj).cwiseAbs().maxCoeff(), 1e-9 * (1 + ddq.cwiseAbs().maxCoeff()));
    EXPECT_GT((ddq - forward_dynamics(c.arm, q, dq, tau)).cwiseAbs().maxCoeff(), 1e-3);
  }
}

TEST(MujocoEngine, CoulombFrictionOpposesTheMotionInBothEngines) {
  if (!engine::mujoco_available()) GTEST_SKIP() << "this build has no MuJoCo";
  const Case c = arms_under_test()[0];
  ModelError<7> e;
  e.coulomb_Nm = V::Constant(2.0);
  auto mj = mujoco(c.name, c.arm, e);
  ASSERT_NE(mj, nullptr);
  JointTerms<Arm> t;
  t.coulomb_Nm = e.coulomb_Nm;
  const V q = V::Constant(0.2);
  const V dq = V::Constant(1.0);  // far above the smoothing speed: friction is c
  Arm::Data d;
  c.arm.compute_frames(d, q);
  c.arm.compute_dynamics(d, dq);
  const V tau = d.bias_Nm;  // no acceleration without friction
  V ddq_mj;
  mj->mujoco().acceleration(q.data(), dq.data(), tau.data(), ddq_mj.data());
  const V ddq = forward_dynamics(c.arm, q, dq, tau, 0, &t);
  // Both decelerate the arm: the power of the friction torque M ddq is negative.
  const V f_own = d.mass * ddq;
  const V f_mj = d.mass * ddq_mj;
  EXPECT_LT(f_own.dot(dq), -1.0);
  EXPECT_LT(f_mj.dot(dq), -1.0);
  // The own engine's is c sign(dq) to tanh(100) (1 - 4e-87).
  EXPECT_LE((f_own + e.coulomb_Nm).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(MujocoEngine, ABrakedJointStaysAndADivergenceKeepsTheLastState) {
  if (!engine::mujoco_available()) GTEST_SKIP() << "this build has no MuJoCo";
  const Case c = arms_under_test()[0];
  const V q0 = V::Constant(0.4);
  auto mj = mujoco(c.name, c.arm, {}, q0);
  ASSERT_NE(mj, nullptr);
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(mj->step(V::Zero(), 0b0000101, 0.001));
  EXPECT_EQ(mj->q_rad()[0], q0[0]);
  EXPECT_EQ(mj->q_rad()[2], q0[2]);
  EXPECT_EQ(mj->dq_radps()[0], 0.0);
  EXPECT_GT(std::abs(mj->q_rad()[1] - q0[1]), 1e-3);  // the free joints fall
  const V before = mj->q_rad();
  V bad = V::Zero();
  bad[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(mj->step(bad, 0, 0.001));
  EXPECT_EQ(mj->divergences(), 1u);
  EXPECT_EQ(mj->q_rad(), before);
  EXPECT_EQ(mj->dq_radps(), V::Zero());
}

TEST(MujocoEngine, ABuildWithoutMujocoOrABadChainSaysWhy) {
  const Case c = arms_under_test()[0];
  std::string error;
  engine::UrdfArm u = urdf_of("panda");
  u.tip = "panda_link5";  // five moving joints, not seven
  EXPECT_EQ((engine::make_mujoco_engine<7>(u, c.arm.chain.gravity_mps2, 0.001, {}, V::Zero(),
                                           V::Zero(), error)),
            nullptr);
  const char* why = engine::mujoco_available() ? "5 moving joints" : "libmujoco-dev";
  EXPECT_NE(error.find(why), std::string::npos) << error;
  u = urdf_of("panda");
  u.base = "no_such_link";
  EXPECT_EQ((engine::make_mujoco_engine<7>(u, c.arm.chain.gravity_mps2, 0.001, {}, V::Zero(),
                                           V::Zero(), error)),
            nullptr);
  why = engine::mujoco_available() ? "--base no_such_link: no such link" : "libmujoco-dev";
  EXPECT_NE(error.find(why), std::string::npos) << error;
}

// A recording engine under DriveEffects: what torque reaches the arm, and what q it has.
struct Recorder final : engine::PlantEngine<7> {
  V q = V::Zero(), dq = V::Zero(), last = V::Zero();
  bool step(const V& tau, unsigned, double) override {
    last = tau;
    return true;
  }
  const V& q_rad() const override { return q; }
  const V& dq_radps() const override { return dq; }
  std::uint32_t divergences() const override { return 0; }
  const char* name() const override { return "recorder"; }
};

TEST(DriveEffects, EncoderRoundsToItsStepAndNothingElseChanges) {
  ModelError<7> e;
  e.encoder_counts = 4096;
  auto rec = std::make_unique<Recorder>();
  Recorder* r = rec.get();
  const double step = 2 * M_PI / 4096;
  r->q << 0.1, -0.2, 1.0, 3 * step + 0.49 * step, 3 * step + 0.51 * step, 0, -2.5;
  engine::DriveEffects<7> de(std::move(rec), e);
  for (int j = 0; j < 7; ++j) {
    EXPECT_LE(std::abs(de.q_rad()[j] - r->q[j]), step / 2 + 1e-15);
    EXPECT_NEAR(std::remainder(de.q_rad()[j], step), 0.0, 1e-12);
  }
  EXPECT_DOUBLE_EQ(de.q_rad()[3], 3 * step);
  EXPECT_DOUBLE_EQ(de.q_rad()[4], 4 * step);
  const V tau = V::LinSpaced(7, 1, 7);
  de.step(tau, 0, 0.001);
  EXPECT_EQ(r->last, tau);
}

TEST(DriveEffects, OneCycleLateRippledAndNoisy) {
  ModelError<7> e;
  e.delay_cycles = 1;
  auto rec = std::make_unique<Recorder>();
  Recorder* r = rec.get();
  engine::DriveEffects<7> late(std::move(rec), e);
  late.step(V::Constant(1), 0, 0.001);
  EXPECT_EQ(r->last, V::Constant(1));  // the first command stands for the one before it
  late.step(V::Constant(2), 0, 0.001);
  EXPECT_EQ(r->last, V::Constant(1));
  late.step(V::Constant(3), 0, 0.001);
  EXPECT_EQ(r->last, V::Constant(2));

  ModelError<7> rip;
  rip.ripple = 0.05;
  rip.ripple_periods = 6;
  auto rec2 = std::make_unique<Recorder>();
  Recorder* r2 = rec2.get();
  r2->q = V::LinSpaced(7, 0.1, 1.3);
  engine::DriveEffects<7> rippled(std::move(rec2), rip);
  rippled.step(V::Constant(10), 0, 0.001);
  for (int j = 0; j < 7; ++j)
    EXPECT_NEAR(r2->last[j], 10 * (1 + 0.05 * std::sin(6 * r2->q[j])), 1e-12);

  ModelError<7> noisy;
  noisy.noise_Nm = 0.5;
  auto rec3 = std::make_unique<Recorder>();
  Recorder* r3 = rec3.get();
  engine::DriveEffects<7> n(std::move(rec3), noisy);
  double sum = 0, sum2 = 0;
  const int steps = 20000;
  for (int i = 0; i < steps; ++i) {
    n.step(V::Constant(4), 0, 0.001);
    for (int j = 0; j < 7; ++j) {
      sum += r3->last[j] - 4;
      sum2 += (r3->last[j] - 4) * (r3->last[j] - 4);
    }
  }
  const double count = 7.0 * steps;
  EXPECT_NEAR(sum / count, 0.0, 0.02);              // 5 sigma of the mean is 0.0067
  EXPECT_NEAR(std::sqrt(sum2 / count), 0.5, 0.01);  // the standard deviation asked
}

}  // namespace
