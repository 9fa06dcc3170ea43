#pragma once
// The interface every arm model offers the control laws. PlanarArm implements it; a spatial
// arm can implement it later without touching the laws.
#include <array>
#include <concepts>

#include "minorctl/core/types.hpp"

namespace minorctl {

template <typename A>
concept ArmModel = requires(const A& arm, const typename A::JointVector& q,
                            const typename A::JointVector& dq) {
  typename A::Scalar;
  requires std::same_as<std::remove_cvref_t<decltype(A::kJoints)>, int>;
  requires std::same_as<std::remove_cvref_t<decltype(A::kTaskDim)>, int>;
  requires A::kJoints > A::kTaskDim;
  // x(theta): end-effector task coordinates.
  { arm.forward_kinematics(q) } -> std::same_as<typename A::TaskVector>;
  // J(theta) = dx/dtheta.
  { arm.jacobian(q) } -> std::same_as<typename A::Jacobian>;
  // dJ/dtheta_k for every k, the input of the analytic gradient of the minor measure.
  { arm.jacobian_partials(q) } -> std::same_as<std::array<typename A::Jacobian, A::kJoints>>;
  // Jdot(theta, dtheta) * dtheta.
  { arm.jacobian_dot_qdot(q, dq) } -> std::same_as<typename A::TaskVector>;
  // M(theta) of Eq. (1).
  { arm.mass_matrix(q) } -> std::same_as<typename A::JointMatrix>;
  // N(theta, dtheta) of Eq. (1): Coriolis, centripetal and gravity torques.
  { arm.bias_torque(q, dq) } -> std::same_as<typename A::JointVector>;
};

}  // namespace minorctl
