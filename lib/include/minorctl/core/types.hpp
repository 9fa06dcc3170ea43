#pragma once
// Fixed-size Eigen aliases used across the core. Every size is a compile-time constant, so no
// expression here can allocate.
#include <Eigen/Core>

namespace minorctl {

template <typename Scalar, int Rows>
using Vec = Eigen::Matrix<Scalar, Rows, 1>;

template <typename Scalar, int Rows, int Cols>
using Mat = Eigen::Matrix<Scalar, Rows, Cols>;

// True when every coefficient is finite (no NaN, no Inf).
template <typename Derived>
constexpr bool all_finite(const Eigen::MatrixBase<Derived>& m) {
  return m.allFinite();
}

}  // namespace minorctl
