#pragma once
// The limits of one joint: position range, speed, acceleration and torque. Infinite means not
// limited (and not watched by the supervisor, which does not watch acceleration at all).
#include <limits>

namespace minorctl {

template <typename Scalar>
struct JointLimits {
  Scalar q_min_rad = -std::numeric_limits<Scalar>::infinity();
  Scalar q_max_rad = std::numeric_limits<Scalar>::infinity();
  Scalar dq_max_radps = std::numeric_limits<Scalar>::infinity();
  Scalar torque_max_Nm = std::numeric_limits<Scalar>::infinity();
  Scalar ddq_max_radps2 = std::numeric_limits<Scalar>::infinity();  // the limit stage's only
};

}  // namespace minorctl
