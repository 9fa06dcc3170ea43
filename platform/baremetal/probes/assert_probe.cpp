// Assert probe: an out-of-range Eigen index must end in the assert handler, which commands zero torque
// first and exits with ExitCode::kAssert (2). Not built with MINORCTL_TARGET_NDEBUG.
#include <Eigen/Dense>

#include "minorctl/board/board.hpp"

int main() {
  Eigen::Matrix<minorctl::board::Scalar, 3, 1> v =
      Eigen::Matrix<minorctl::board::Scalar, 3, 1>::Zero();
  volatile int index = 3;  // one past the end, unknown to the compiler
  v(index) = minorctl::board::Scalar(1);
  minorctl::board::print("not reached: the assert did not fire\n");
  return 0;
}
