#pragma once
// Inputs shared by the Google Benchmark suite and the callgrind driver: the benchmarked arms,
// tables of random joint states and task targets, random generic M x N Jacobians, and the inputs
// of a spatial arm's closed loop.
//
// Every timed loop of a planar chain cycles through kStates precomputed inputs, so neither the
// compiler (the input changes each iteration) nor the branch predictor (256 different states) sees
// one repeated state. A spatial arm's loop cycles through the 1501 samples of its default
// scenario's closed loop, in order: the inputs a controller of that arm sees.
#include <array>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "minorctl/core/any_law.hpp"
#include "minorctl/core/experiment.hpp"
#include "minorctl/core/planar_arm.hpp"
#include "minorctl/models/scenarios.hpp"

namespace minorctl::bench {

inline constexpr std::size_t kStates = 256;  // a power of two: the index wraps with a mask
inline constexpr std::size_t kStateMask = kStates - 1;

template <typename Scalar>
constexpr const char* scalar_name() {
  if constexpr (sizeof(Scalar) == sizeof(float)) {
    return "float";
  } else {
    return "double";
  }
}

// The paper's links for every N: uniform thin rods of 1 m and 10 kg, gravity 9.81 m/s^2 along -y.
template <int N, typename Scalar>
PlanarArm<N, Scalar> bench_arm() {
  return PlanarArm<N, Scalar>::uniform_rods(Scalar(1), Scalar(10), Scalar(9.81));
}

// Random joint states (q in [-pi, pi), dq in [-1, 1] rad/s) with targets near the arm's current
// end-effector position, drawn in double and rounded to Scalar so float and double see the same states.
template <typename Scalar, int N>
std::vector<StepInput<Scalar, N, 2>> random_inputs(std::uint32_t seed = 20240601u) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> angle(-3.14159265358979323846, 3.14159265358979323846);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const PlanarArm<N, double> arm = bench_arm<N, double>();
  std::vector<StepInput<Scalar, N, 2>> out(kStates);
  for (auto& in : out) {
    Vec<double, N> q;
    Vec<double, N> dq;
    for (int j = 0; j < N; ++j) q[j] = angle(gen);
    for (int j = 0; j < N; ++j) dq[j] = unit(gen);
    const Vec<double, 2> x = arm.forward_kinematics(q);
    in.q_rad = q.template cast<Scalar>();
    in.dq_radps = dq.template cast<Scalar>();
    in.target.position_m =
        (x + 0.01 * Vec<double, 2>(unit(gen), unit(gen))).template cast<Scalar>();
    in.target.velocity_mps = (0.5 * Vec<double, 2>(unit(gen), unit(gen))).template cast<Scalar>();
    in.target.acceleration_mps2 = Vec<double, 2>(unit(gen), unit(gen)).template cast<Scalar>();
  }
  return out;
}

// A random M x N Jacobian and N random partials dJ/dtheta_k, entries in [-1, 1]: the input of the
// minor measure for (N, M) pairs that no planar arm has (the planar arm has M = 2 only).
template <typename Scalar, int M, int N>
struct GenericJacobian {
  Mat<Scalar, M, N> J;
  std::array<Mat<Scalar, M, N>, static_cast<std::size_t>(N)> dJ;
};

template <typename Scalar, int M, int N>
std::vector<GenericJacobian<Scalar, M, N>> random_jacobians(std::uint32_t seed = 7u) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<GenericJacobian<Scalar, M, N>> out(kStates);
  for (auto& g : out) {
    for (int r = 0; r < M; ++r) {
      for (int c = 0; c < N; ++c) g.J(r, c) = static_cast<Scalar>(unit(gen));
    }
    for (auto& d : g.dJ) {
      for (int r = 0; r < M; ++r) {
        for (int c = 0; c < N; ++c) d(r, c) = static_cast<Scalar>(unit(gen));
      }
    }
  }
  return out;
}

// The spatial arms of the suite, by the name their benchmarks carry in the <N> slot
// (Step/proposed/double/panda): the arm, its task and its default scenario (models/scenarios.hpp).
struct PandaPose {
  static constexpr const char* kName = "panda";  // Franka Emika Panda, pose task (M = 6, 7 minors)
  static constexpr const char* kScenarioLabel = "models::panda_scenario<6>()";
  static constexpr int kJoints = 7;
  static constexpr int kTaskDim = 6;
  template <typename Scalar>
  static Scenario<SerialArm<7, 6, Scalar>> scenario() {
    return models::panda_scenario<6, Scalar>();
  }
};
struct Iiwa14Position {
  static constexpr const char* kName =
      "iiwa14-position";  // KUKA iiwa 14, position task (M = 3, 18 of 35 minors)
  static constexpr const char* kScenarioLabel = "models::iiwa14_scenario<3>()";
  static constexpr int kJoints = 7;
  static constexpr int kTaskDim = 3;
  template <typename Scalar>
  static Scenario<SerialArm<7, 3, Scalar>> scenario() {
    return models::iiwa14_scenario<3, Scalar>();
  }
};

template <typename ArmTag, typename Scalar>
using SpatialArm = SerialArm<ArmTag::kJoints, ArmTag::kTaskDim, Scalar>;
template <typename ArmTag, typename Scalar>
using SpatialInput = StepInput<Scalar, ArmTag::kJoints, ArmTag::kTaskDim>;

// The inputs of every sample of the arm's default scenario run by the proposed law in closed loop
// (minorctl::simulate, in double), rounded to Scalar so float and double see the same states.
template <typename ArmTag, typename Scalar>
std::vector<SpatialInput<ArmTag, Scalar>> closed_loop_inputs() {
  std::vector<SpatialInput<ArmTag, Scalar>> out;
  const auto sc = ArmTag::template scenario<double>();
  simulate(sc, Method::kProposed, [&](const auto& s) {
    SpatialInput<ArmTag, Scalar> in;
    in.q_rad = s.input.q_rad.template cast<Scalar>();
    in.dq_radps = s.input.dq_radps.template cast<Scalar>();
    in.target.position_m = s.input.target.position_m.template cast<Scalar>();
    in.target.velocity_mps = s.input.target.velocity_mps.template cast<Scalar>();
    in.target.acceleration_mps2 = s.input.target.acceleration_mps2.template cast<Scalar>();
    out.push_back(in);
    return true;
  });
  return out;
}

}  // namespace minorctl::bench
