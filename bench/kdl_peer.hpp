#pragma once
// The peer of the proposed step: the same Eqs. (6), (9), (10) computed as a KDL user would write
// them with Debian's liborocos-kdl-dev 1.5 and Eigen's dynamic-size types:
//   - a KDL::Chain: for the planar arm RotZ segments, each a Frame along x by the link length, with
//     the link's RigidBodyInertia expressed in the segment's *tip* frame (a rod's centre of mass at
//     -l/2); for a spatial arm the chain of tools/common's kdl_chain() from the same SerialChain
//     (minorctl/tools/kdl_chain.hpp: joint at the joint frame, tip = the next joint's origin or the
//     tool, inertia in the tip frame);
//   - J from ChainJntToJacSolver (the first M rows of the 6 x N Jacobian, reference point at the
//     tip: x, y for the planar arm, the linear rows for a position task, all six for a pose task);
//   - M, C dtheta and G from ChainDynParam (JntToMass, JntToCoriolis, JntToGravity);
//   - J^+ from Eigen::JacobiSVD on Eigen::MatrixXd;
//   - grad H by central finite differences of H over 2N extra KDL Jacobians, the minors taken
//     from the dynamic-size matrices (the minors the model's MinorMask keeps: all of them for the
//     planar arm and the Panda's pose task), H with the law's guard against a zero minor
//     (dynamic_minor_measure);
// KDL objects are allocated once (as a careful user would); the dynamic-size Eigen temporaries
// of the algebra allocate on every step, which is part of what the comparison measures.
//
// check_kdl_peer() / check_kdl_serial_peer() compare KDL's M, N and J (and the whole step's torque)
// with the core's; the benchmark refuses to run if they disagree.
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
#include <utility>
#include <vector>

#include "fixtures.hpp"
#include "minorctl/core/laws/proposed.hpp"
#include "minorctl/core/spatial/serial_arm.hpp"
#include "minorctl/tools/kdl_chain.hpp"

namespace minorctl::bench {

template <int N>
KDL::Chain kdl_chain(const PlanarArm<N, double>& arm) {
  KDL::Chain chain;
  for (const auto& link : arm.links) {
    const double l = link.length_m;
    // Centre of mass in the tip frame: the joint frame shifted by (l, 0, 0).
    const KDL::Vector com_tip(link.com_m[0] - l, link.com_m[1], 0.0);
    const KDL::RotationalInertia inertia_com(0.0, link.inertia_kgm2, link.inertia_kgm2);
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ),
                                  KDL::Frame(KDL::Vector(l, 0.0, 0.0)),
                                  KDL::RigidBodyInertia(link.mass_kg, com_tip, inertia_com)));
  }
  return chain;
}

// The joint subsets of the minors a mask keeps, as a KDL user would list them.
template <int N, int M>
std::vector<std::vector<int>> kept_subsets(const MinorMask<N, M>& mask) {
  std::vector<std::vector<int>> out;
  for (int c = 0; c < MinorMask<N, M>::kCount; ++c) {
    if (mask.kept[c])
      out.emplace_back(Subsets<N, M>::kAll[c].begin(), Subsets<N, M>::kAll[c].end());
  }
  return out;
}

// H of Eq. (7) from the given M x M minors of a dynamic-size M x N Jacobian, with the law's guard:
// each |minor| taken as sqrt(minor^2 + eps^2) (LawConfig::minor_epsilon, minors.hpp), the measure
// whose gradient the core's analytic grad H is. It equals the plain H to relative order
// (eps / minor)^2; the guard matters only where a minor passes within a few eps of zero (the
// spatial arms' scenarios do, the 3R arm's does not).
inline double dynamic_minor_measure(const Eigen::MatrixXd& J,
                                    const std::vector<std::vector<int>>& subsets, double eps) {
  const int m = static_cast<int>(J.rows());
  double log_sum = 0.0;
  for (const auto& subset : subsets) {
    Eigen::MatrixXd A(m, m);
    for (int i = 0; i < m; ++i) A.col(i) = J.col(subset[static_cast<std::size_t>(i)]);
    const double det = A.determinant();
    log_sum += 0.5 * std::log(det * det + eps * eps);
  }
  return std::exp(log_sum / static_cast<double>(subsets.size()));
}

template <int N, int M>
class KdlProposedPeer {
 public:
  using Config = LawConfig<double, N>;

  // The planar arm (M = 2): the chain built here, every minor.
  KdlProposedPeer(const PlanarArm<N, double>& arm, const Config& cfg) requires(M == 2)
      : KdlProposedPeer(kdl_chain<N>(arm),
                        KDL::Vector(arm.gravity_mps2[0], arm.gravity_mps2[1], 0.0),
                        kept_subsets<N, M>(MinorMask<N, M>::all()), cfg) {}
  // A spatial arm: tools::kdl_chain() of its SerialChain, the minors its mask keeps. (A template, so
  // that SerialArm<N, 2> is never instantiated for the planar peer.)
  template <int TaskDim>
  requires(TaskDim == M)
      KdlProposedPeer(const SerialArm<N, TaskDim, double>& arm, const Config& cfg)
      : KdlProposedPeer(tools::kdl_chain<N>(arm.chain), tools::kdl_gravity<N>(arm.chain),
                        kept_subsets<N, M>(arm.minor_mask()), cfg) {}
  KdlProposedPeer(const KdlProposedPeer&) = delete;  // the solvers hold a reference to chain_
  KdlProposedPeer& operator=(const KdlProposedPeer&) = delete;

  void reset() { started_ = false; }

  // M x N task Jacobian at q.
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& q) {
    q_fd_.data = q;
    jac_solver_.JntToJac(q_fd_, jac_);
    return jac_.data.topRows(M);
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
  double minor_measure(const Eigen::MatrixXd& J) const {
    return dynamic_minor_measure(J, subsets_, cfg_.minor_epsilon);
  }
  // grad H by central differences of H over KDL Jacobians.
  Eigen::VectorXd minor_gradient(const Eigen::VectorXd& q) {
    Eigen::VectorXd grad(N);
    for (int k = 0; k < N; ++k) {
      Eigen::VectorXd qp = q;
      Eigen::VectorXd qm = q;
      qp[k] += kStep;
      qm[k] -= kStep;
      grad[k] = (minor_measure(jacobian(qp)) - minor_measure(jacobian(qm))) / (2.0 * kStep);
    }
    return grad;
  }

  // The proposed step (Eqs. (6), (9), (10), (8)), like ProposedLaw::step without its guards.
  Eigen::VectorXd step(const StepInput<double, N, M>& in) {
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
    const Eigen::VectorXd ddq_d = started_ ? Eigen::VectorXd((dq_d_next - dq_d_) / cfg_.period_s)
                                           : Eigen::VectorXd::Zero(N);  // Eq. (9)
    const Eigen::VectorXd servo =
        ddq_d + cfg_.joint.kv_per_s * (dq_d_ - dq) + cfg_.joint.kp_per_s2 * (q_d_ - q);
    const Eigen::VectorXd tau = mass_matrix(q) * servo + bias_torque(q, dq);  // Eq. (10)
    q_d_ += dq_d_ * cfg_.period_s;                                            // Eq. (8)
    dq_d_ = dq_d_next;
    started_ = true;
    return tau;
  }

 private:
  KdlProposedPeer(KDL::Chain chain, const KDL::Vector& gravity,
                  std::vector<std::vector<int>> subsets, const Config& cfg)
      : cfg_(cfg),
        subsets_(std::move(subsets)),
        chain_(std::move(chain)),
        jac_solver_(chain_),
        dyn_(chain_, gravity),
        q_(N),
        dq_(N),
        q_fd_(N),
        coriolis_(N),
        gravity_(N),
        mass_(N),
        jac_(N),
        q_d_(Eigen::VectorXd::Zero(N)),
        dq_d_(Eigen::VectorXd::Zero(N)) {}

  static constexpr double kStep = 1e-6;  // finite-difference step, rad
  Config cfg_;
  std::vector<std::vector<int>> subsets_;  // the minors of H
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
  double max_mass_error = 0;      // max |M_kdl - M_core| over the states, kg m^2
  double max_bias_error = 0;      // max |N_kdl - N_core|, N m
  double max_jacobian_error = 0;  // max |J_kdl - J_core|, m/rad (1 for the angular rows)
  double max_torque_error =
      0;  // max |tau_kdl - tau_core| / max(1, |tau_core|) over a step sequence
  std::string summary;
};

// KDL's M, N and J against the core's at the given states, to 1e-9 absolute; then the whole step's
// torque along `path`, a closed-loop run away from singularities, to 1e-6 relative (finite-difference
// vs analytic grad H, plain vs damped pseudoinverse: the core damps only below sigma_0).
template <typename Arm>
PeerCheck check_peer_against(
    const Arm& arm, const LawConfig<double, Arm::kJoints>& cfg,
    const std::vector<StepInput<double, Arm::kJoints, Arm::kTaskDim>>& states,
    const std::vector<StepInput<double, Arm::kJoints, Arm::kTaskDim>>& path,
    const char* states_label, const char* path_label) {
  constexpr int N = Arm::kJoints;
  constexpr int M = Arm::kTaskDim;
  PeerCheck r;
  KdlProposedPeer<N, M> peer(arm, cfg);
  ProposedLaw<Arm> core(arm, cfg);
  StepOutput<double, N> out;
  auto diff = [](const Eigen::MatrixXd& kdl, const auto& ours) {
    return (kdl - ours).cwiseAbs().maxCoeff();
  };
  for (const auto& in : states) {
    r.max_mass_error =
        std::max(r.max_mass_error, diff(peer.mass_matrix(in.q_rad), arm.mass_matrix(in.q_rad)));
    r.max_bias_error = std::max(r.max_bias_error, diff(peer.bias_torque(in.q_rad, in.dq_radps),
                                                       arm.bias_torque(in.q_rad, in.dq_radps)));
    r.max_jacobian_error =
        std::max(r.max_jacobian_error, diff(peer.jacobian(in.q_rad), arm.jacobian(in.q_rad)));
  }
  for (const auto& in : path) {
    const Eigen::VectorXd tau = peer.step(in);
    core.step(in, out);
    const double scale = std::max(1.0, out.torque_Nm.cwiseAbs().maxCoeff());
    r.max_torque_error =
        std::max(r.max_torque_error, (tau - out.torque_Nm).cwiseAbs().maxCoeff() / scale);
  }
  r.ok = r.max_mass_error < 1e-9 && r.max_bias_error < 1e-9 && r.max_jacobian_error < 1e-9 &&
         r.max_torque_error < 1e-6 && !path.empty() && !states.empty();
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "%s: max|dM| %.2e, max|dN| %.2e, max|dJ| %.2e over %zu %s; "
                "step torque rel. %.2e over the %zu samples of %s",
                r.ok ? "agree" : "DISAGREE", r.max_mass_error, r.max_bias_error,
                r.max_jacobian_error, states.size(), states_label, r.max_torque_error, path.size(),
                path_label);
  r.summary = buf;
  return r;
}

// The 3R arm: 256 random states, then the paper's experiment.
inline PeerCheck check_kdl_peer() {
  constexpr int N = 3;
  const auto sc = paper_scenario<double>();
  std::vector<StepInput<double, N, 2>> path;
  simulate(sc, Method::kProposed, [&](const auto& s) {
    path.push_back(s.input);
    return true;
  });
  return check_peer_against(bench_arm<N, double>(), LawConfig<double, N>{},
                            random_inputs<double, N>(12345u), path, "random states",
                            "the paper's experiment");
}

// A spatial arm (bench::PandaPose, bench::Iiwa14Position): the states and the step sequence of its
// default scenario's closed loop (fixtures.hpp).
template <typename ArmTag>
PeerCheck check_kdl_serial_peer() {
  const auto sc = ArmTag::template scenario<double>();
  const auto path = closed_loop_inputs<ArmTag, double>();
  return check_peer_against(sc.arm, sc.law, path, path, "closed-loop states",
                            ArmTag::kScenarioLabel);
}

}  // namespace minorctl::bench

#endif  // MINORCTL_BENCH_HAVE_KDL
