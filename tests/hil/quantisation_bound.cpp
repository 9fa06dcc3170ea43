// hil-quantisation-bound: how far the lockstep closed loop over CAN may stray from minorctl-sim
// because of the frames' quantisation, measured on the simulator itself (docs/hil.md, "The
// quantisation bound").
//
// The arm and its scenario are minorctl-sim's (tools/arm_choice.hpp): --arm planar3 (the paper's
// 3R arm, the default), panda or iiwa14 (7 joints, --task position or pose), or a 7-joint arm from
// a URDF (--urdf FILE --base LINK --tip LINK, with --q0 and --accel). N below is the arm's
// number of joints.
//
// The lockstep loop differs from minorctl-sim in three ways only:
//   - the controller sees q and dq rounded by the protocol's encoding;
//   - the drive applies the torque rounded by the protocol's encoding;
// with, per --protocol (gear ratio 1):
//   cia402: encoder increments (2^20 per revolution: |q_err| <= pi / 2^20 = 3.0e-6 rad, the same in
//           rad/s for the velocity in increments/s); per-mille of joint j's rated torque
//           (--rated-torque, 200 N m for every joint by default: 0.2 N m steps, |tau_err| <= 0.1 N m);
//   odrive: IEEE float32 in turns, turns/s and N m, rounded to nearest: half an ulp, taken where
//           the values are largest (|q| < 2 turns: 2^-24 turn = 3.7e-7 rad; |dq| < 4 turn/s:
//           2^-23 turn/s = 7.5e-7 rad/s; |tau_j| < 1024 N m: 2^-15 = 3.1e-5 N m). These hold on
//           the proposed law's runs of the planar arm (|tau| < 410 N m), the Panda (|q| < 0.4 turn,
//           |dq| < 0.5 turn/s, |tau| < 12 N m) and the iiwa 14's position task; a run that goes
//           further (a diverging baseline, the iiwa 14's near-singular pose run) takes the half ulp
//           at its nominal peak plus 10 %;
//   mit:    the firmware's float_to_uint truncates (one-sided, up to a whole step): position 16 bit
//           over +-p_max (25 rad / 65535 = 3.8e-4 rad for p_max 12.5), velocity 12 bit over
//           +-v_max, torque 12 bit over +-t_max (2 t_max / 4095; --mit-ranges, every joint alike);
//   - before t = 0 the drives are enabled while the controller holds the arm (gravity plus a joint
//     PD on the measured position, core/hold_torque.hpp) for a few periods with its brakes released.
// This program runs the scenario's closed loop with each of an ensemble of error sequences of
// exactly that size (|e_j| <= the half-steps above at every sample) injected at those three
// places: the bus's own rounding (the model of the lockstep run), constant biases, slowly switching
// and i.i.d. uniform errors; and 1 to 3 hold periods. The biases take every sign pattern of the N
// joints' errors (2^N: 8 on the planar arm, 128 on a 7-joint arm, whose 819 runs take about 8 s
// at -O3). It writes, per sample, the nominal run and the envelope max over the ensemble of
// |x_perturbed - x_nominal| for q, dq (as the controller logs them: measured, so including the
// measurement rounding) and tau.
//
//   hil-quantisation-bound --out FILE [--model FILE] [--arm A] [--task T] [--method M]
//                          [--protocol P] [--rated-torque R[,...]] [--runs-random K] [scenario flags]
//
// Columns of --out: t, then for x in q1..qN, dq1..dqN, tau1..tauN: the envelope e_x; then the
// difference m_x of the model run (the bus's rounding, --model-hold hold periods, as minorctl-ctrl
// takes in lockstep) from the nominal one. --model writes the model run itself (t, q1..qN,
// dq1..dqN, tau1..tauN). Exit 0, or 2 on bad flags.
#include <CLI/CLI.hpp>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "minorctl/arms/compiled_arms.hpp"
#include "minorctl/canopen/units.hpp"
#include "minorctl/core/hold_torque.hpp"
#include "minorctl/minorctl.hpp"
#include "minorctl/mit/codec.hpp"
#include "minorctl/tools/arm_choice.hpp"
#include "minorctl/tools/command_line.hpp"
#include "minorctl/tools/scenario_flags.hpp"
#include "minorctl/urdf/read_arm.hpp"

namespace {

using namespace minorctl;

// The values a sample is compared on: q, dq as the law saw them, tau as the law returned it.
template <int N>
struct Row {
  Vec<double, N> q = Vec<double, N>::Zero(), dq = Vec<double, N>::Zero(),
                 tau = Vec<double, N>::Zero();
};

// One error sequence: what is added to the measurement and to the applied torque at sample k.
struct Errors {
  enum class Kind { kBusRounding, kBias, kSwitching, kUniform } kind = Kind::kBusRounding;
  unsigned tau_flips = 0;  // bias: bit j set, joint j's errors negative
  int meas_sign = 1;
  std::uint32_t seed = 0;
  int hold_steps = 2;

  int tau_sign(int j) const { return (tau_flips >> j) & 1u ? -1 : 1; }
};

template <int N>
struct Limits {
  double q_rad = M_PI / (1 << 20);                        // half an increment
  double dq_radps = M_PI / (1 << 20);                     // half an increment per second
  Vec<double, N> tau_Nm = Vec<double, N>::Constant(0.1);  // half a per-mille of 200 N m
};

// The largest |value| of each joint over a run: where the float32 steps are taken (ODrive) and
// what the fixed-range encodings must hold.
template <int N>
struct Peaks {
  Vec<double, N> q_rad = Vec<double, N>::Zero(), dq_radps = Vec<double, N>::Zero(),
                 tau_Nm = Vec<double, N>::Zero();
};

template <int N>
Peaks<N> peaks_of(const std::vector<Row<N>>& rows) {
  Peaks<N> p;
  for (const Row<N>& r : rows) {
    p.q_rad = p.q_rad.cwiseMax(r.q.cwiseAbs());
    p.dq_radps = p.dq_radps.cwiseMax(r.dq.cwiseAbs());
    p.tau_Nm = p.tau_Nm.cwiseMax(r.tau.cwiseAbs());
  }
  return p;
}

// The protocol's own encoding of a measurement and of a torque: the model of the lockstep run.
template <int N>
struct BusRounding {
  enum class Protocol { kCia402, kODrive, kMit } protocol = Protocol::kCia402;
  std::array<canopen::DriveScaling, N> scaling{};  // joint j's drive
  mit::Ranges ranges = mit::kAk80_9;

  void measure(int j, double& q, double& dq) const {
    const canopen::DriveScaling& sj = scaling[static_cast<std::size_t>(j)];
    switch (protocol) {
      case Protocol::kCia402: {
        canopen::Saturating<std::int32_t> p{}, v{};
        (void)canopen::rad_to_increments<double>(q, sj, p);
        (void)canopen::rad_per_s_to_increments_per_s<double>(dq, sj, v);
        (void)canopen::increments_to_rad<double>(p.value, sj, q);
        (void)canopen::increments_per_s_to_rad_per_s<double>(v.value, sj, dq);
        break;
      }
      case Protocol::kODrive:  // Get_Encoder_Estimates: float32 turns and turns/s
        q = static_cast<double>(static_cast<float>(q / (2 * M_PI))) * (2 * M_PI);
        dq = static_cast<double>(static_cast<float>(dq / (2 * M_PI))) * (2 * M_PI);
        break;
      case Protocol::
          kMit:  // the reply: 16-bit position, 12-bit velocity, through float as the firmware
        q = field(q, ranges.p_max_rad, 16);
        dq = field(dq, ranges.v_max_radps, 12);
        break;
    }
  }
  double torque(int j, double tau) const {
    switch (protocol) {
      case Protocol::kCia402: {
        const canopen::DriveScaling& sj = scaling[static_cast<std::size_t>(j)];
        canopen::Saturating<std::int16_t> pm{};
        if (canopen::torque_Nm_to_permille<double>(tau, sj, pm) != canopen::Status::kOk) pm = {};
        double out = 0;
        (void)canopen::permille_to_torque_Nm<double>(pm.value, sj, out);
        return out;
      }
      case Protocol::kODrive:
        return static_cast<double>(static_cast<float>(tau));  // Set_Input_Torque float32
      case Protocol::kMit: {
        const double t = tau > ranges.t_max_Nm ? ranges.t_max_Nm
                                               : (tau < -ranges.t_max_Nm ? -ranges.t_max_Nm : tau);
        return field(t, ranges.t_max_Nm, 12);  // the host clamps, then the 12-bit field
      }
    }
    return tau;
  }
  // The largest error of each quantity (the ensemble's amplitude), for a run reaching `peak`.
  Limits<N> limits(const Peaks<N>& peak) const {
    Limits<N> l;
    switch (protocol) {
      case Protocol::kCia402:
        for (int j = 0; j < N; ++j)
          l.tau_Nm[j] = 0.5 * scaling[static_cast<std::size_t>(j)].rated_torque_mNm / 1e6;
        break;
      case Protocol::kODrive: {
        // 10 % above the nominal peak: a perturbed run may go a little further.
        const double margin = 1.1;
        l.q_rad = 2 * M_PI * float_half_ulp(margin * peak.q_rad.maxCoeff() / (2 * M_PI), 1.0);
        l.dq_radps = 2 * M_PI * float_half_ulp(margin * peak.dq_radps.maxCoeff() / (2 * M_PI), 2.0);
        l.tau_Nm.setConstant(float_half_ulp(margin * peak.tau_Nm.maxCoeff(), 512.0));
        break;
      }
      case Protocol::kMit:
        l.q_rad = 2.0 * ranges.p_max_rad / 65535.0;
        l.dq_radps = 2.0 * ranges.v_max_radps / 4095.0;
        l.tau_Nm.setConstant(2.0 * ranges.t_max_Nm / 4095.0);
        break;
    }
    return l;
  }
  // Where the nominal run leaves the encoding's range (the field saturates, the host clamps): the
  // error there is not a rounding and the ensemble does not cover it. One line on stderr each.
  void warn_out_of_range(const Peaks<N>& peak) const {
    for (int j = 0; j < N; ++j) {
      const auto warn = [j](const char* what, double value, double range) {
        std::fprintf(stderr,
                     "hil-quantisation-bound: warning: joint %d: |%s| reaches %g, beyond the "
                     "encoding's %g\n",
                     j + 1, what, value, range);
      };
      if (protocol == Protocol::kCia402) {
        const double max_Nm = 32767.0 * scaling[static_cast<std::size_t>(j)].rated_torque_mNm / 1e6;
        if (peak.tau_Nm[j] > max_Nm) warn("tau", peak.tau_Nm[j], max_Nm);
      } else if (protocol == Protocol::kMit) {
        if (peak.q_rad[j] > ranges.p_max_rad) warn("q", peak.q_rad[j], ranges.p_max_rad);
        if (peak.dq_radps[j] > ranges.v_max_radps) warn("dq", peak.dq_radps[j], ranges.v_max_radps);
        if (peak.tau_Nm[j] > ranges.t_max_Nm) warn("tau", peak.tau_Nm[j], ranges.t_max_Nm);
      }
    }
  }

 private:
  static double field(double x, float max, int bits) {
    return static_cast<double>(mit::uint_to_float(
        mit::float_to_uint(static_cast<float>(x), -max, max, bits), -max, max, bits));
  }
  // Half an ulp of a float32 at |x| (round to nearest), |x| taken as at least `floor`.
  static double float_half_ulp(double x, double floor) {
    return std::ldexp(1.0, std::ilogb(std::fmax(x, floor)) - 24);
  }
};

template <int N>
class Perturber {
 public:
  using V = Vec<double, N>;
  Perturber(const Errors& e, const Limits<N>& lim, const BusRounding<N>& bus)
      : e_(e), lim_(lim), bus_(bus), rng_(e.seed), uni_(-1.0, 1.0) {}

  void measure(V& q, V& dq, int k) {
    for (int j = 0; j < N; ++j) {
      switch (e_.kind) {
        case Errors::Kind::kBusRounding: bus_.measure(j, q[j], dq[j]); break;
        case Errors::Kind::kBias:
          q[j] += e_.meas_sign * e_.tau_sign(j) * lim_.q_rad;
          dq[j] += e_.meas_sign * e_.tau_sign(j) * lim_.dq_radps;
          break;
        case Errors::Kind::kSwitching:
          q[j] += switching_sign(k, j, 1) * lim_.q_rad;
          dq[j] += switching_sign(k, j, 2) * lim_.dq_radps;
          break;
        case Errors::Kind::kUniform:
          q[j] += uni_(rng_) * lim_.q_rad;
          dq[j] += uni_(rng_) * lim_.dq_radps;
          break;
      }
    }
  }
  V apply(const V& tau, int k) {
    V out = tau;
    for (int j = 0; j < N; ++j) {
      switch (e_.kind) {
        case Errors::Kind::kBusRounding: out[j] = bus_.torque(j, tau[j]); break;
        case Errors::Kind::kBias: out[j] += e_.tau_sign(j) * lim_.tau_Nm[j]; break;
        case Errors::Kind::kSwitching: out[j] += switching_sign(k, j, 0) * lim_.tau_Nm[j]; break;
        case Errors::Kind::kUniform: out[j] += uni_(rng_) * lim_.tau_Nm[j]; break;
      }
    }
    return out;
  }

 private:
  // A sign that holds for 25 to 100 samples, then may flip: slowly varying rounding errors.
  int switching_sign(int k, int j, int what) {
    const std::size_t i = static_cast<std::size_t>(j * 3 + what);
    if (k >= next_switch_[i]) {
      sign_[i] = uni_(rng_) < 0 ? -1 : 1;
      next_switch_[i] = k + 25 + static_cast<int>((uni_(rng_) + 1.0) * 37.5);
    }
    return sign_[i];
  }
  Errors e_;
  Limits<N> lim_;
  BusRounding<N> bus_;
  std::mt19937 rng_;
  std::uniform_real_distribution<double> uni_;
  std::array<int, 3 * N> sign_{};  // torque, position, velocity of each joint
  std::array<int, 3 * N> next_switch_{};
};

// The closed loop with errors; nullptr perturber: the nominal minorctl-sim run (core/experiment.hpp's
// simulate, which has no place to inject them).
template <ArmModel Arm>
std::vector<Row<Arm::kJoints>> run(const Scenario<Arm>& sc, Method method,
                                   Perturber<Arm::kJoints>* p, int hold_steps) {
  constexpr int N = Arm::kJoints;
  constexpr int M = Arm::kTaskDim;
  using V = Vec<double, N>;
  const double dt = sc.law.period_s;
  typename Arm::Data plant;
  JointState<Arm> s;
  s.q_rad = sc.q0_rad;
  s.dq_radps = sc.dq0_radps;
  if (p != nullptr) {
    // Enabling: minorctl-ctrl holds the arm at the first measured position (gravity + joint PD).
    V q_hold = V::Zero();
    for (int k = 0; k < hold_steps; ++k) {
      V q = s.q_rad, dq = s.dq_radps;
      p->measure(q, dq, -hold_steps + k);
      if (k == 0) q_hold = q;
      const V tau = hold_torque(sc.arm, q, dq, q_hold, sc.law.joint);
      s = rk4_step(sc.arm, plant, s, p->apply(tau, -hold_steps + k), dt);
    }
  }
  AnyLaw<Arm> law(method, sc.arm, sc.law);
  const StraightLineTrajectory<double, M> path = sc.path();
  StepInput<double, N, M> in;
  StepOutput<double, N> out;
  std::vector<Row<N>> rows;
  const int count = sc.sample_count();
  rows.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    in.q_rad = s.q_rad;
    in.dq_radps = s.dq_radps;
    if (p != nullptr) p->measure(in.q_rad, in.dq_radps, i);
    in.target = path.at(i * dt);
    const StepStatus st = law.step(in, out);
    rows.push_back(Row<N>{in.q_rad, in.dq_radps, out.torque_Nm});
    if (is_fault(st)) break;
    s = rk4_step(sc.arm, plant, s, p != nullptr ? p->apply(out.torque_Nm, i) : out.torque_Nm, dt);
    if (!s.q_rad.allFinite() || !s.dq_radps.allFinite()) break;
  }
  return rows;
}

// Per sample: |x_perturbed - x_nominal| for q1..qN, dq1..dqN, tau1..tauN.
template <int N>
using Envelope = std::vector<std::array<double, 3 * N>>;

template <int N>
void accumulate(const std::vector<Row<N>>& nominal, const std::vector<Row<N>>& r,
                Envelope<N>& env) {
  for (std::size_t i = 0; i < nominal.size(); ++i) {
    for (int j = 0; j < N; ++j) {
      // A run that stopped early (a diverged baseline) counts as an unbounded difference from there.
      const bool have = i < r.size();
      const double dq = have ? std::fabs(r[i].q[j] - nominal[i].q[j]) : INFINITY;
      const double ddq = have ? std::fabs(r[i].dq[j] - nominal[i].dq[j]) : INFINITY;
      const double dt = have ? std::fabs(r[i].tau[j] - nominal[i].tau[j]) : INFINITY;
      auto& e = env[i];
      e[static_cast<std::size_t>(j)] =
          std::fmax(e[static_cast<std::size_t>(j)], std::isnan(dq) ? INFINITY : dq);
      e[static_cast<std::size_t>(N + j)] =
          std::fmax(e[static_cast<std::size_t>(N + j)], std::isnan(ddq) ? INFINITY : ddq);
      e[static_cast<std::size_t>(2 * N + j)] =
          std::fmax(e[static_cast<std::size_t>(2 * N + j)], std::isnan(dt) ? INFINITY : dt);
    }
  }
}

// The flags that do not depend on the arm.
struct Options {
  std::string method_name = "proposed";
  std::string out_path;
  std::string model_path;
  int runs_random = 8;
  std::vector<double> rated_torque_Nm{200};  // one for every joint, or one per joint
  std::string protocol = "cia402";
  std::vector<double> mit_ranges;
  int model_hold_steps = 2;
  tools::ScenarioFlags flags;
};

template <ArmModel Arm>
int bound(Scenario<Arm> sc, const Options& o) {
  static_assert(std::is_same_v<typename Arm::Scalar, double>,
                "the bound runs in double, as minorctl-sim");
  constexpr int N = Arm::kJoints;
  Method method;
  std::string error;
  if (!parse_method(o.method_name, method) || !o.flags.build(sc, error)) {
    std::fprintf(stderr, "hil-quantisation-bound: error: bad method or scenario %s\n",
                 error.c_str());
    return 2;
  }
  if (o.rated_torque_Nm.size() != 1 && o.rated_torque_Nm.size() != static_cast<std::size_t>(N)) {
    std::fprintf(stderr,
                 "hil-quantisation-bound: error: --rated-torque: 1 value (every joint) or %d (one "
                 "per joint), got %zu\n",
                 N, o.rated_torque_Nm.size());
    return 2;
  }
  BusRounding<N> bus;
  for (std::size_t j = 0; j < static_cast<std::size_t>(N); ++j) {
    const double rated_Nm =
        o.rated_torque_Nm.size() == 1 ? o.rated_torque_Nm[0] : o.rated_torque_Nm[j];
    bus.scaling[j] = canopen::DriveScaling{static_cast<std::uint32_t>(rated_Nm * 1000.0 + 0.5),
                                           canopen::kDefaultEncoderIncrements,
                                           canopen::kDefaultMotorRevolutions};
  }
  if (o.protocol == "odrive")
    bus.protocol = BusRounding<N>::Protocol::kODrive;
  else if (o.protocol == "mit")
    bus.protocol = BusRounding<N>::Protocol::kMit;
  else if (o.protocol != "cia402") {
    std::fprintf(stderr, "hil-quantisation-bound: error: --protocol: unknown '%s'\n",
                 o.protocol.c_str());
    return 2;
  }
  if (!o.mit_ranges.empty()) {
    bus.ranges.p_max_rad = static_cast<float>(o.mit_ranges[0]);
    bus.ranges.v_max_radps = static_cast<float>(o.mit_ranges[1]);
    bus.ranges.t_max_Nm = static_cast<float>(o.mit_ranges[2]);
  }

  const std::vector<Row<N>> nominal = run(sc, method, nullptr, 0);
  const Peaks<N> peak = peaks_of(nominal);
  bus.warn_out_of_range(peak);
  const Limits<N> lim = bus.limits(peak);
  std::vector<Errors> ensemble;
  for (int h = 1; h <= 3; ++h) {
    Errors e;
    e.hold_steps = h;
    ensemble.push_back(e);  // the bus's own rounding
    e.kind = Errors::Kind::kBias;
    for (unsigned pattern = 0; pattern < (1u << N); ++pattern) {
      for (int ms : {1, -1}) {
        e.tau_flips = pattern;
        e.meas_sign = ms;
        ensemble.push_back(e);
      }
    }
    for (int r = 0; r < o.runs_random; ++r) {
      e.seed = static_cast<std::uint32_t>(1000 * h + r);
      e.kind = Errors::Kind::kSwitching;
      ensemble.push_back(e);
      e.kind = Errors::Kind::kUniform;
      ensemble.push_back(e);
    }
  }
  Envelope<N> env(nominal.size(), std::array<double, 3 * N>{});
  for (const Errors& e : ensemble) {
    Perturber<N> p(e, lim, bus);
    accumulate(nominal, run(sc, method, &p, e.hold_steps), env);
  }
  Errors model;  // bus rounding, the hold periods minorctl-ctrl takes in lockstep
  model.hold_steps = o.model_hold_steps;
  Perturber<N> pm(model, lim, bus);
  Envelope<N> model_diff(nominal.size(), std::array<double, 3 * N>{});
  const std::vector<Row<N>> model_rows = run(sc, method, &pm, model.hold_steps);
  accumulate(nominal, model_rows, model_diff);

  std::vector<std::string> names;
  for (const char* x : {"q", "dq", "tau"}) {
    for (int j = 1; j <= N; ++j) names.push_back(x + std::to_string(j));
  }
  if (!o.model_path.empty()) {
    std::FILE* mf = std::fopen(o.model_path.c_str(), "w");
    if (!mf) {
      std::fprintf(stderr, "hil-quantisation-bound: error: cannot write '%s'\n",
                   o.model_path.c_str());
      return 2;
    }
    std::fprintf(mf, "t");
    for (const std::string& n : names) std::fprintf(mf, ",%s", n.c_str());
    std::fprintf(mf, "\n");
    for (std::size_t i = 0; i < model_rows.size(); ++i) {
      std::fprintf(mf, "%.6f", static_cast<double>(i) * sc.law.period_s);
      for (int j = 0; j < N; ++j) std::fprintf(mf, ",%.9g", model_rows[i].q[j]);
      for (int j = 0; j < N; ++j) std::fprintf(mf, ",%.9g", model_rows[i].dq[j]);
      for (int j = 0; j < N; ++j) std::fprintf(mf, ",%.9g", model_rows[i].tau[j]);
      std::fprintf(mf, "\n");
    }
    std::fclose(mf);
  }

  std::FILE* f = std::fopen(o.out_path.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "hil-quantisation-bound: error: cannot write '%s'\n", o.out_path.c_str());
    return 2;
  }
  std::fprintf(f, "t");
  for (const std::string& n : names) std::fprintf(f, ",e_%s", n.c_str());
  for (const std::string& n : names) std::fprintf(f, ",m_%s", n.c_str());
  std::fprintf(f, "\n");
  for (std::size_t i = 0; i < nominal.size(); ++i) {
    std::fprintf(f, "%.6f", static_cast<double>(i) * sc.law.period_s);
    for (double v : env[i]) std::fprintf(f, ",%.6g", v);
    for (double v : model_diff[i]) std::fprintf(f, ",%.6g", v);
    std::fprintf(f, "\n");
  }
  std::fclose(f);
  std::fprintf(stderr, "hil-quantisation-bound: %s, %zu error sequences, %zu samples\n",
               o.method_name.c_str(), ensemble.size(), nominal.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "hil-quantisation-bound: the effect of the CAN frames' quantisation on the closed loop",
      "hil-quantisation-bound"};
  Options o;
  tools::ArmChoice choice;
  app.add_option("--arm", choice.arm, "planar3|panda|iiwa14: the arm and its default scenario")
      ->capture_default_str();
  app.add_option("--task", choice.task, "position|pose (pose: spatial arms only)")
      ->capture_default_str();
  app.add_option("--urdf", choice.urdf, "a 7-joint arm from this URDF instead of --arm");
  app.add_option("--base", choice.base, "with --urdf: the chain's base link");
  app.add_option("--tip", choice.tip, "with --urdf: the chain's tip link");
  app.add_option("--method", o.method_name, "proposed|khatib|hollerbach-suh|rdc")
      ->capture_default_str();
  app.add_option("--out", o.out_path, "CSV of the envelope")->required();
  app.add_option("--model", o.model_path,
                 "CSV of the model run (bus rounding, --model-hold hold periods)");
  app.add_option("--runs-random", o.runs_random, "switching and uniform runs each")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  app.add_option("--rated-torque", o.rated_torque_Nm,
                 "cia402: rated torque of the drives in N m, one value for every joint or one per "
                 "joint, comma separated")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::Range(0.001, 4e6));
  app.add_option("--protocol", o.protocol, "cia402|odrive|mit: whose encoding")
      ->capture_default_str();
  app.add_option("--mit-ranges", o.mit_ranges, "mit: P,V,T = p_max, v_max, t_max (default: AK80-9)")
      ->delimiter(',')
      ->expected(3);
  app.add_option("--model-hold", o.model_hold_steps,
                 "hold periods of the model run (the enabling cycles the plant integrates)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100));
  o.flags.add_to(app);
  if (const auto status = tools::parse_command_line(app, argc, argv, "hil-quantisation-bound"))
    return *status;
  choice.arm_given = app.count("--arm") > 0;
  std::string error;
  if (!choice.build(error) || !tools::read_urdf_arm(choice, error)) {
    std::fprintf(stderr, "hil-quantisation-bound: error: %s\n", error.c_str());
    return 2;
  }
  switch (choice.kind) {
    case tools::ArmKind::kPlanar3: return bound(paper_scenario<double>(), o);
    case tools::ArmKind::kSerial7Position: return bound(tools::serial7_scenario<3>(choice), o);
    case tools::ArmKind::kSerial7Pose: return bound(tools::serial7_scenario<6>(choice), o);
  }
  return 2;
}
