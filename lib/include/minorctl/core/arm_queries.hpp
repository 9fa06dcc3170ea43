#pragma once
// One-shot queries of a model at a state, for tools, tests and set-up code: each call fills a
// workspace of its own and returns one quantity. The control loop does not use these; it fills
// one Data per step and reads everything from it (arm_model.hpp).
//
// A model derives from ArmQueries<Model> (CRTP) and repeats `using ArmQueries<...>::name;` for
// the names it also defines on Data (gravity_torque, inverse_dynamics).
#include <array>

#include "minorctl/core/types.hpp"

namespace minorctl {

template <typename Model>
class ArmQueries {
  // The signatures name Model's types through a defaulted parameter M, because Model is still
  // incomplete where this base is instantiated.
 public:
  template <typename M = Model>
  typename M::TaskVector forward_kinematics(const typename M::JointVector& q) const {
    return frames(q).x;
  }
  template <typename M = Model>
  typename M::Jacobian jacobian(const typename M::JointVector& q) const {
    return kinematics(q, M::JointVector::Zero()).J;
  }
  template <typename M = Model>
  std::array<typename M::Jacobian, M::kJoints> jacobian_partials(
      const typename M::JointVector& q) const {
    typename M::Data d = kinematics(q, M::JointVector::Zero());
    self().compute_jacobian_partials(d);
    return d.dJ;
  }
  template <typename M = Model>
  typename M::TaskVector jacobian_dot_qdot(const typename M::JointVector& q,
                                           const typename M::JointVector& dq) const {
    return kinematics(q, dq).jdot_qdot;
  }
  template <typename M = Model>
  typename M::JointMatrix mass_matrix(const typename M::JointVector& q) const {
    typename M::Data d = frames(q);
    self().compute_dynamics(d, M::JointVector::Zero());
    return d.mass;
  }
  template <typename M = Model>
  typename M::JointVector bias_torque(const typename M::JointVector& q,
                                      const typename M::JointVector& dq) const {
    typename M::Data d = frames(q);
    self().compute_dynamics(d, dq);
    return d.bias_Nm;
  }
  template <typename M = Model>
  typename M::JointVector gravity_torque(const typename M::JointVector& q) const {
    return self().gravity_torque(frames(q));
  }
  template <typename M = Model>
  typename M::JointVector inverse_dynamics(const typename M::JointVector& q,
                                           const typename M::JointVector& dq,
                                           const typename M::JointVector& ddq) const {
    return self().inverse_dynamics(frames(q), dq, ddq);
  }
  // The task error x_d - x(theta) in the task's own sense.
  template <typename M = Model>
  typename M::TaskVector task_error(const typename M::JointVector& q,
                                    const typename M::TaskVector& x_d) const {
    return self().task_error(frames(q), x_d);
  }

 private:
  const Model& self() const { return static_cast<const Model&>(*this); }
  template <typename M = Model>
  typename M::Data frames(const typename M::JointVector& q) const {
    typename M::Data d;
    self().compute_frames(d, q);
    return d;
  }
  template <typename M = Model>
  typename M::Data kinematics(const typename M::JointVector& q,
                              const typename M::JointVector& dq) const {
    typename M::Data d = frames(q);
    self().compute_kinematics(d, dq);
    return d;
  }
};

}  // namespace minorctl
