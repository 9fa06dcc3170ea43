#pragma once
// A scenario as data (an arm, a start state, the paper's straight-line task, the law's
// configuration) and the closed loop that runs a law against the simulated plant. Shared by
// minorctl-sim, the tests, the benchmarks and the firmware image. paper_scenario is the paper's
// experiment (Sec. 4); models/scenarios.hpp holds the spatial arms' default scenarios.
#include "minorctl/core/any_law.hpp"
#include "minorctl/core/planar_arm.hpp"
#include "minorctl/core/rk4.hpp"
#include "minorctl/core/trajectory.hpp"

namespace minorctl {

template <ArmModel Arm>
struct Scenario {
  using Scalar = typename Arm::Scalar;
  static constexpr int N = Arm::kJoints;
  static constexpr int M = Arm::kTaskDim;
  Arm arm{};
  Vec<Scalar, N> q0_rad = Vec<Scalar, N>::Zero();
  Vec<Scalar, N> dq0_radps = Vec<Scalar, N>::Zero();
  // Task acceleration, +a over the first half, -a over the second. For a pose task the three
  // orientation rows are zero: the orientation is held.
  Vec<Scalar, M> accel_mps2 = Vec<Scalar, M>::Zero();
  Scalar duration_s = Scalar(3);
  LawConfig<Scalar, N> law{};

  int sample_count() const { return static_cast<int>(duration_s / law.period_s + Scalar(0.5)) + 1; }
  // The task: the line from the start pose, x(theta^0).
  StraightLineTrajectory<Scalar, M> path() const {
    return StraightLineTrajectory<Scalar, M>(arm.forward_kinematics(q0_rad), accel_mps2,
                                             duration_s);
  }
};

template <typename Scalar, int N>
using PlanarScenario = Scenario<PlanarArm<N, Scalar>>;

// Sec. 4: three uniform thin rods of 1 m and 10 kg, theta^0 = [140, -50, -10] deg, dtheta^0 = 0,
// ddx_d = [+-1.4, -+1.1] m/s^2, T = 3 s, dt = 2 ms, kappa = 0.001. Gravity 9.81 m/s^2 along -y;
// gains 400 s^-2 and 40 s^-1 (critically damped at 20 rad/s; the paper gives none).
template <typename Scalar>
PlanarScenario<Scalar, 3> paper_scenario(Scalar gravity_mps2 = Scalar(9.81)) {
  PlanarScenario<Scalar, 3> s;
  s.arm = PlanarArm<3, Scalar>::uniform_rods(Scalar(1), Scalar(10), gravity_mps2);
  const Scalar deg = Scalar(3.14159265358979323846) / Scalar(180);
  s.q0_rad = Vec<Scalar, 3>(Scalar(140) * deg, Scalar(-50) * deg, Scalar(-10) * deg);
  s.accel_mps2 = Vec<Scalar, 2>(Scalar(1.4), Scalar(-1.1));
  return s;
}

template <ArmModel Arm>
struct Sample {
  int index = 0;
  typename Arm::Scalar t_s = 0;
  JointState<Arm> state{};  // measured at t_s
  StepInput<typename Arm::Scalar, Arm::kJoints, Arm::kTaskDim> input{};
  StepOutput<typename Arm::Scalar, Arm::kJoints> output{};
};

// Runs one law over the scenario against a plant: at each sample the law sees the state the plant
// reports, and plant(state, torque) advances it one sample under that torque, held (false: the
// plant diverged; the loop stops). sink(const Sample<Arm>&) is called for every sample and may
// return false to stop. The loop stops at the first fault status (the sink sees that sample).
// Returns the worst status met.
template <ArmModel Arm, typename Plant, typename Sink>
StepStatus simulate_with(const Scenario<Arm>& sc, Method method, Plant&& plant, Sink&& sink) {
  using Scalar = typename Arm::Scalar;
  AnyLaw<Arm> law(method, sc.arm, sc.law);
  const StraightLineTrajectory<Scalar, Arm::kTaskDim> path = sc.path();
  Sample<Arm> s;
  s.state.q_rad = sc.q0_rad;
  s.state.dq_radps = sc.dq0_radps;
  StepStatus worst_status = StepStatus::kOk;
  const int count = sc.sample_count();
  for (int i = 0; i < count; ++i) {
    s.index = i;
    s.t_s = Scalar(i) * sc.law.period_s;
    s.input.q_rad = s.state.q_rad;
    s.input.dq_radps = s.state.dq_radps;
    s.input.target = path.at(s.t_s);
    const StepStatus st = law.step(s.input, s.output);
    worst_status = worst(worst_status, st);
    if (!sink(static_cast<const Sample<Arm>&>(s))) break;
    if (is_fault(st)) break;
    if (!plant(s.state, static_cast<const typename Arm::JointVector&>(s.output.torque_Nm))) break;
  }
  return worst_status;
}

// The same against the scenario's own arm, integrated by RK4 (the project's plant).
template <ArmModel Arm, typename Sink>
StepStatus simulate(const Scenario<Arm>& sc, Method method, Sink&& sink) {
  typename Arm::Data plant;
  return simulate_with(
      sc, method,
      [&](JointState<Arm>& state, const typename Arm::JointVector& torque_Nm) {
        state = rk4_step(sc.arm, plant, state, torque_Nm, sc.law.period_s);
        return true;
      },
      static_cast<Sink&&>(sink));
}

}  // namespace minorctl
