#pragma once
// The interface every arm offers the control laws, split as Pinocchio splits it: a constant
// model (parameters only, shared by reference) and a data workspace that one kinematics pass
// fills once per step and that the dynamics and the laws then reuse. PlanarArm and SerialArm
// implement it.
//
// The order of a step: compute_frames(data, q) first (the trigonometry and the joint frames,
// once), then any of compute_kinematics, compute_jacobian_partials, compute_dynamics,
// inverse_dynamics, gravity_torque and task_error, which read the frames.
#include <array>
#include <concepts>
#include <type_traits>

#include "minorctl/core/minor_mask.hpp"
#include "minorctl/core/types.hpp"

namespace minorctl {

// What every law reads from the workspace. Each model's Data derives from it and adds its frames.
template <typename Scalar, int N, int M>
struct ArmData {
  Vec<Scalar, M> x = Vec<Scalar, M>::Zero();           // task coordinates (compute_frames)
  Mat<Scalar, M, N> J = Mat<Scalar, M, N>::Zero();     // dx/dtheta (compute_kinematics)
  Vec<Scalar, M> jdot_qdot = Vec<Scalar, M>::Zero();   // Jdot dtheta (compute_kinematics)
  std::array<Mat<Scalar, M, N>, N> dJ{};               // dJ/dtheta_k (compute_jacobian_partials)
  Mat<Scalar, N, N> mass = Mat<Scalar, N, N>::Zero();  // M(theta) of Eq. (1) (compute_dynamics)
  Vec<Scalar, N> bias_Nm =
      Vec<Scalar, N>::Zero();  // N(theta, dtheta) of Eq. (1) (compute_dynamics)
};

template <typename A>
concept ArmModel = requires(const A& model, typename A::Data& data,
                            const typename A::JointVector& q, const typename A::JointVector& dq,
                            const typename A::JointVector& ddq, const typename A::TaskVector& x_d) {
  typename A::Scalar;
  requires std::same_as < std::remove_cvref_t<decltype(A::kJoints)>,
  int > ;
  requires std::same_as < std::remove_cvref_t<decltype(A::kTaskDim)>,
  int > ;
  requires A::kJoints > A::kTaskDim;
  requires std::derived_from<typename A::Data,
                             ArmData<typename A::Scalar, A::kJoints, A::kTaskDim>>;
  // Joint frames at theta and the task coordinates x(theta).
  { model.compute_frames(data, q) } -> std::same_as<void>;
  // J and Jdot dtheta, from the frames.
  { model.compute_kinematics(data, dq) } -> std::same_as<void>;
  // dJ/dtheta_k for every k in closed form: the input of the analytic gradient of H.
  { model.compute_jacobian_partials(data) } -> std::same_as<void>;
  // M (composite rigid body algorithm) and N = C dtheta + G (recursive Newton-Euler).
  { model.compute_dynamics(data, dq) } -> std::same_as<void>;
  // tau = M ddtheta + N by the recursive Newton-Euler algorithm.
  { model.inverse_dynamics(data, dq, ddq) } -> std::same_as<typename A::JointVector>;
  // G(theta): the torque that holds the arm still.
  { model.gravity_torque(data) } -> std::same_as<typename A::JointVector>;
  // The task error x_d - x in the task's own sense (an orientation error is not a subtraction).
  { model.task_error(data, x_d) } -> std::same_as<typename A::TaskVector>;
  // The minors that enter the minor measure.
  { model.minor_mask() } -> std::same_as<const MinorMask<A::kJoints, A::kTaskDim>&>;
};

// The usual dimension aliases of a model, spelled once.
template <typename Scalar_, int N, int M>
struct ArmTypes {
  using Scalar = Scalar_;
  static constexpr int kJoints = N;
  static constexpr int kTaskDim = M;
  using JointVector = Vec<Scalar, N>;
  using JointMatrix = Mat<Scalar, N, N>;
  using TaskVector = Vec<Scalar, M>;
  using Jacobian = Mat<Scalar, M, N>;
};

}  // namespace minorctl
