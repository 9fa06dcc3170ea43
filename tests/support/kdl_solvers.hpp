#pragma once
// KDL's solvers on one chain, for the tests that check this project's kinematics and dynamics
// against KDL (Debian's liborocos-kdl-dev): tests/core/serial_arm_kdl_test.cpp (a chain built from
// the same SerialChain) and tests/urdf/urdf_arm_kdl_test.cpp (a chain kdl_parser read from the
// URDF). The solvers keep a reference to the chain, so the object is neither copied nor moved.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>
#include <utility>

#include "minorctl/core/types.hpp"

namespace minorctl::test {

template <int N>
class KdlSolvers {
 public:
  KdlSolvers(KDL::Chain chain, const KDL::Vector& gravity_mps2)
      : chain_(std::move(chain)),
        dyn_(chain_, gravity_mps2),
        jac_solver_(chain_),
        fk_solver_(chain_),
        q_(N),
        dq_(N),
        out_(N),
        mass_(N),
        jac_(N) {}
  KdlSolvers(const KdlSolvers&) = delete;
  KdlSolvers& operator=(const KdlSolvers&) = delete;

  unsigned joints() const { return chain_.getNrOfJoints(); }
  unsigned segments() const { return chain_.getNrOfSegments(); }

  Eigen::MatrixXd mass(const Vec<double, N>& q) {
    q_.data = q;
    EXPECT_GE(dyn_.JntToMass(q_, mass_), 0);
    return mass_.data;
  }
  Eigen::VectorXd coriolis(const Vec<double, N>& q, const Vec<double, N>& dq) {
    q_.data = q;
    dq_.data = dq;
    EXPECT_GE(dyn_.JntToCoriolis(q_, dq_, out_), 0);
    return out_.data;
  }
  Eigen::VectorXd gravity(const Vec<double, N>& q) {
    q_.data = q;
    EXPECT_GE(dyn_.JntToGravity(q_, out_), 0);
    return out_.data;
  }
  // C(q, dq) dq + g(q).
  Eigen::VectorXd bias(const Vec<double, N>& q, const Vec<double, N>& dq) {
    const Eigen::VectorXd c = coriolis(q, dq);
    return c + gravity(q);
  }
  // The base-frame Jacobian at the chain's tip, rows linear then angular.
  Eigen::MatrixXd jacobian(const Vec<double, N>& q) {
    q_.data = q;
    EXPECT_GE(jac_solver_.JntToJac(q_, jac_), 0);
    return jac_.data;
  }
  // The tool pose as a 3 x 4 matrix [R p].
  Eigen::Matrix<double, 3, 4> tool_pose(const Vec<double, N>& q) {
    q_.data = q;
    KDL::Frame f;
    EXPECT_GE(fk_solver_.JntToCart(q_, f), 0);
    Eigen::Matrix<double, 3, 4> T;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) T(r, c) = f.M(r, c);
      T(r, 3) = f.p(r);
    }
    return T;
  }

 private:
  KDL::Chain chain_;
  KDL::ChainDynParam dyn_;
  KDL::ChainJntToJacSolver jac_solver_;
  KDL::ChainFkSolverPos_recursive fk_solver_;
  KDL::JntArray q_, dq_, out_;
  KDL::JntSpaceInertiaMatrix mass_;
  KDL::Jacobian jac_;
};

}  // namespace minorctl::test
