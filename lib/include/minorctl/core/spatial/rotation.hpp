#pragma once
// Rotation vectors (axis times angle) and the orientation error of the pose task.
//
// The pose task's coordinates are x = (p, r) with r the rotation vector of the tool's rotation
// R (R = exp([r]x)). Its error is not x_d - x: the orientation error is
//   e_o = log(R_d R^T)  (a rotation vector in the base frame),
// the rotation that takes the tool's orientation to the desired one, so that e_o is the
// integral of the angular velocity (the angular rows of the geometric Jacobian) needed to close
// it. For small errors e_o = 1/2 (n x n_d + s x s_d + a x a_d) of Siciliano's textbook.
#include <Eigen/Geometry>
#include <cmath>

#include "minorctl/core/types.hpp"

namespace minorctl {

// r with R = exp([r]x), |r| <= pi; through the unit quaternion, which stays accurate at small and
// at large angles.
template <typename Scalar>
Vec<Scalar, 3> rotation_vector(const Mat<Scalar, 3, 3>& R) {
  using std::atan2;
  Eigen::Quaternion<Scalar> q(R);
  if (q.w() < Scalar(0)) q.coeffs() = -q.coeffs();
  const Vec<Scalar, 3> v = q.vec();
  const Scalar s = v.norm();
  if (s < Scalar(1e-6) * (q.w() + Scalar(1))) return (Scalar(2) / q.w()) * v;  // angle ~ 2 s / w
  return (Scalar(2) * atan2(s, q.w()) / s) * v;
}

// exp([r]x).
template <typename Scalar>
Mat<Scalar, 3, 3> rotation_from_vector(const Vec<Scalar, 3>& r) {
  const Scalar angle = r.norm();
  if (!(angle > Scalar(0))) return Mat<Scalar, 3, 3>::Identity();
  return Eigen::AngleAxis<Scalar>(angle, r / angle).toRotationMatrix();
}

// log(R_d R^T): the orientation error in the base frame.
template <typename Scalar>
Vec<Scalar, 3> orientation_error(const Mat<Scalar, 3, 3>& R_desired, const Mat<Scalar, 3, 3>& R) {
  return rotation_vector<Scalar>(Mat<Scalar, 3, 3>(R_desired * R.transpose()));
}

}  // namespace minorctl
