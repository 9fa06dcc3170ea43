#pragma once
// The default scenarios of the shipped spatial arms (docs/results.md, "Spatial arms"): the paper's
// task carried over to 7 joints. The tool point moves on a straight line of about 0.5 m with the
// paper's profile (+a over the first half of T, -a over the second), the orientation held (pose
// task), T = 3 s, dt = 2 ms, kappa = 0.001 and the paper's gains. The start poses are away from
// singularities and joint limits (chosen from 300 random starts and line directions as one where
// the proposed law tracks within 2 mm and uses at most 16 % of any joint's torque limit).
#include "minorctl/core/experiment.hpp"
#include "minorctl/models/iiwa14.hpp"
#include "minorctl/models/panda.hpp"

namespace minorctl::models {

// A line of length L over T with the paper's profile: |a| = 4 L / T^2.
template <typename Scalar>
Vec<Scalar, 3> line_acceleration(const Vec<Scalar, 3>& direction, Scalar length_m, Scalar duration_s) {
  return direction.normalized() * (Scalar(4) * length_m / (duration_s * duration_s));
}

template <int M, typename Scalar = double>
Scenario<SerialArm<7, M, Scalar>> panda_scenario() {
  Scenario<SerialArm<7, M, Scalar>> s;
  s.arm = panda<M, Scalar>();
  s.q0_rad << Scalar(0.9), Scalar(-0.2), Scalar(1.6), Scalar(-0.7), Scalar(-1.0), Scalar(1.8), Scalar(1.0);
  s.accel_mps2.setZero();
  s.accel_mps2.template head<3>() =
      line_acceleration<Scalar>(Vec<Scalar, 3>(Scalar(1), Scalar(0), Scalar(0)), Scalar(0.5), s.duration_s);
  return s;
}

template <int M, typename Scalar = double>
Scenario<SerialArm<7, M, Scalar>> iiwa14_scenario() {
  Scenario<SerialArm<7, M, Scalar>> s;
  s.arm = iiwa14<M, Scalar>();
  s.q0_rad << Scalar(1.5), Scalar(-0.4), Scalar(-0.5), Scalar(-0.8), Scalar(-0.1), Scalar(1.0), Scalar(1.7);
  s.accel_mps2.setZero();
  s.accel_mps2.template head<3>() =
      line_acceleration<Scalar>(Vec<Scalar, 3>(Scalar(-0.97), Scalar(-0.15), Scalar(0.18)), Scalar(0.5), s.duration_s);
  return s;
}

}  // namespace minorctl::models
