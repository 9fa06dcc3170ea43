#pragma once
// The peer of the proposed step: the same Eqs. (6), (9), (10) computed as a KDL user would write
// them with Debian's liborocos-kdl-dev 1.5 and Eigen's dynamic-size types:
//   - a KDL::Chain of RotZ segments, each a Frame along x by the link length, with the link's
//     RigidBodyInertia expressed in the segment's *tip* frame (a rod's centre of mass at -l/2);
//   - J from ChainJntToJacSolver (rows x, y of the 6 x N Jacobian, reference point at the tip);
//   - M, C dtheta and G from ChainDynParam (JntToMass, JntToCoriolis, JntToGravity);
//   - J^+ from Eigen::JacobiSVD on Eigen::MatrixXd;
//   - grad H by central finite differences of H over 2N extra KDL Jacobians, the minors taken
//     from the dynamic-size matrices.
// KDL objects are allocated once (as a careful user would); the dynamic-size Eigen temporaries
// of the algebra allocate on every step, which is part of what the comparison measures.
//
// check_kdl_peer() compares KDL's M, N and J (and the whole step's torque) with the core's for
// random states; the benchmark refuses to run if they disagree.
#if MINORCTL_BENCH_HAVE_KDL

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "fixtures.hpp"
#include "minorctl/core/laws/proposed.hpp"

namespace minorctl::bench {

template <int N>
KDL::Chain kdl_chain(const PlanarArm<N, double>& arm) {
  KDL::Chain chain;
  for (const auto& link : arm.links) {
    const double l = link.length_m;
    // Centre of mass in the tip frame: the joint frame shifted by (l, 0, 0).
    const KDL::Vector com_tip(link.com_m[0] - l, link.com_m[1], 0.0);
    const KDL::RotationalInertia inertia_com(0.0, link.inertia_kgm2, link.inertia_kgm2);
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame(KDL::Vector(l, 0.0, 0.0)),
                                  KDL::RigidBodyInertia(link.mass_kg, com_tip, inertia_com)));
  }
  return chain;
}

// H of Eq. (7) from the M x M minors of a dynamic-size M x N Jacobian.
inline double dynamic_minor_measure(const Eigen::MatrixXd& J) {
  const int m = static_cast<int>(J.rows());
  const int n = static_cast<int>(J.cols());
  std::vector<int> subset(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) subset[static_cast<std::size_t>(i)] = i;
  double log_sum = 0.0;
  int count = 0;
  while (true) {
    Eigen::MatrixXd A(m, m);
    for (int i = 0; i < m; ++i) A.col(i) = J.col(subset[static_cast<std::size_t>(i)]);
    const double det = A.determinant();
    if (det == 0.0) return 0.0;
    log_sum += std::log(std::abs(det));
    ++count;
    int i = m - 1;
    while (i >= 0 && subset[static_cast<std::size_t>(i)] == n - m + i) --i;
    if (i < 0) break;
    ++subset[static_cast<std::size_t>(i)];
    for (int j = i + 1; j < m; ++j) subset[static_cast<std::size_t>(j)] = subset[static_cast<std::size_t>(j - 1)] + 1;
  }
  return std::exp(log_sum / count);
}

template <int N>
class KdlProposedPeer {
 public:
  static constexpr int kTaskDim = 2;
  using Config = LawConfig<double, N>;

  KdlProposedPeer(const PlanarArm<N, double>& arm, const Config& cfg)
      : cfg_(cfg),
        chain_(kdl_chain<N>(arm)),
        jac_solver_(chain_),
        dyn_(chain_, KDL::Vector(arm.gravity_mps2[0], arm.gravity_mps2[1], 0.0)),
        q_(N),
        dq_(N),
        q_fd_(N),
        coriolis_(N),
        gravity_(N),
        mass_(N),
        jac_(N),
        q_d_(Eigen::VectorXd::Zero(N)),
        dq_d_(Eigen::VectorXd::Zero(N)) {}
  KdlProposedPeer(const KdlProposedPeer&) = delete;  // the solvers hold a reference to chain_
  KdlProposedPeer& operator=(const KdlProposedPeer&) = delete;

  void reset() { started_ = false; }

  // 2 x N task Jacobian at q.
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& q) {
    q_fd_.data = q;
    jac_solver_.JntToJac(q_fd_, jac_);
    return jac_.data.topRows(kTaskDim);
  }
  Eigen::MatrixXd mass_matrix(const Eigen::VectorXd& q) {
    q_.data = q;
    dyn_.JntToMass(q_, mass_);
    return mass_.data;
  }
  // N(theta, dtheta) = C dtheta + G.
  Eigen::VectorXd bias_torque(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
    q_.data = q;
    dq_.data = dq;
    dyn_.JntToCoriolis(q_, dq_, coriolis_);
    dyn_.JntToGravity(q_, gravity_);
    return coriolis_.data + gravity_.data;
  }
  static Eigen::MatrixXd pseudo_inverse(const Eigen::MatrixXd& J) {
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
    Eigen::VectorXd inv = svd.singularValues();
    for (Eigen::Index i = 0; i < inv.size(); ++i) inv[i] = inv[i] > 1e-12 ? 1.0 / inv[i] : 0.0;
    return svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();
  }
  // grad H by central differences of H over KDL Jacobians.
  Eigen::VectorXd minor_gradient(const Eigen::VectorXd& q) {
    Eigen::VectorXd grad(N);
    for (int k = 0; k < N; ++k) {
      Eigen::VectorXd qp = q;
      Eigen::VectorXd qm = q;
      qp[k] += kStep;
      qm[k] -= kStep;
      grad[k] = (dynamic_minor_measure(jacobian(qp)) - dynamic_minor_measure(jacobian(qm))) / (2.0 * kStep);
    }
    return grad;
  }

  // The proposed step (Eqs. (6), (9), (10), (8)), like ProposedLaw::step without its guards.
  Eigen::VectorXd step(const StepInput<double, N, 2>& in) {
    const Eigen::VectorXd q = in.q_rad;
    const Eigen::VectorXd dq = in.dq_radps;
    if (!started_) {
      q_d_ = q;
      dq_d_ = dq;
    }
    const Eigen::MatrixXd J = jacobian(q);
    const Eigen::MatrixXd pinv = pseudo_inverse(J);
    const Eigen::VectorXd grad = minor_gradient(q);
    const Eigen::MatrixXd P = Eigen::MatrixXd::Identity(N, N) - pinv * J;
    const Eigen::VectorXd dx = in.target.velocity_mps;
    const Eigen::VectorXd dq_d_next = pinv * dx + cfg_.kappa * (P * grad);  // Eq. (6)
    const Eigen::VectorXd ddq_d =
        started_ ? Eigen::VectorXd((dq_d_next - dq_d_) / cfg_.period_s) : Eigen::VectorXd::Zero(N);  // Eq. (9)
    const Eigen::VectorXd servo =
        ddq_d + cfg_.joint.kv_per_s * (dq_d_ - dq) + cfg_.joint.kp_per_s2 * (q_d_ - q);
    const Eigen::VectorXd tau = mass_matrix(q) * servo + bias_torque(q, dq);  // Eq. (10)
    q_d_ += dq_d_ * cfg_.period_s;  // Eq. (8)
    dq_d_ = dq_d_next;
    started_ = true;
    return tau;
  }

 private:
  static constexpr double kStep = 1e-6;  // finite-difference step, rad
  Config cfg_;
  KDL::Chain chain_;
  KDL::ChainJntToJacSolver jac_solver_;
  KDL::ChainDynParam dyn_;
  KDL::JntArray q_, dq_, q_fd_, coriolis_, gravity_;
  KDL::JntSpaceInertiaMatrix mass_;
  KDL::Jacobian jac_;
  bool started_ = false;
  Eigen::VectorXd q_d_, dq_d_;
};

struct PeerCheck {
  bool ok = false;
  double max_mass_error = 0;  // max |M_kdl - M_core| over the states, kg m^2
  double max_bias_error = 0;  // max |N_kdl - N_core|, N m
  double max_jacobian_error = 0;  // max |J_kdl - J_core|, m/rad
  double max_torque_error = 0;  // max |tau_kdl - tau_core| / max(1, |tau_core|) over a step sequence
  std::string summary;
};

// KDL's M, N (Coriolis + gravity along -y) and J against the core's for random states, to 1e-9,
// and the whole step's torque (finite-difference vs analytic grad H) to 1e-6 relative.
inline PeerCheck check_kdl_peer() {
  constexpr int N = 3;
  PeerCheck r;
  const auto arm = bench_arm<N, double>();
  const LawConfig<double, N> cfg{};
  KdlProposedPeer<N> peer(arm, cfg);
  ProposedLaw<PlanarArm<N, double>> core(arm, cfg);
  const auto inputs = random_inputs<double, N>(12345u);
  StepOutput<double, N> out;
  for (const auto& in : inputs) {
    r.max_mass_error = std::max(r.max_mass_error,
                                (peer.mass_matrix(in.q_rad) - arm.mass_matrix(in.q_rad)).cwiseAbs().maxCoeff());
    r.max_bias_error = std::max(
        r.max_bias_error,
        (peer.bias_torque(in.q_rad, in.dq_radps) - arm.bias_torque(in.q_rad, in.dq_radps)).cwiseAbs().maxCoeff());
    r.max_jacobian_error =
        std::max(r.max_jacobian_error, (peer.jacobian(in.q_rad) - arm.jacobian(in.q_rad)).cwiseAbs().maxCoeff());
  }
  // A step sequence along the paper's experiment, away from singularities (the core damps there).
  const auto sc = paper_scenario<double>();
  std::vector<StepInput<double, N, 2>> path;
  simulate(sc, Method::kProposed, [&](const auto& s) {
    path.push_back(s.input);
    return true;
  });
  for (const auto& in : path) {
    const Eigen::VectorXd tau = peer.step(in);
    core.step(in, out);
    const double scale = std::max(1.0, out.torque_Nm.cwiseAbs().maxCoeff());
    r.max_torque_error = std::max(r.max_torque_error, (tau - out.torque_Nm).cwiseAbs().maxCoeff() / scale);
  }
  r.ok = r.max_mass_error < 1e-9 && r.max_bias_error < 1e-9 && r.max_jacobian_error < 1e-9 &&
         r.max_torque_error < 1e-6 && !path.empty();
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "%s: max|dM| %.2e, max|dN| %.2e, max|dJ| %.2e over %zu random states; step torque rel. %.2e "
                "over the %zu samples of the paper's experiment",
                r.ok ? "agree" : "DISAGREE", r.max_mass_error, r.max_bias_error, r.max_jacobian_error,
                inputs.size(), r.max_torque_error, path.size());
  r.summary = buf;
  return r;
}

}  // namespace minorctl::bench

#endif  // MINORCTL_BENCH_HAVE_KDL
