#pragma once
// minorctl-ctrl's run, a template on the arm (main.cpp; one translation unit per arm type:
// run_planar3.cpp, run_serial7_m3.cpp, run_serial7_m6.cpp, so the laws compile in parallel).
#include <algorithm>
#include <array>
#include <cstdio>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "minorctl/arms/compiled_arms.hpp"
#include "minorctl/bus/controller_loop.hpp"
#include "minorctl/bus/controller_sequence.hpp"
#include "minorctl/bus/cycle_torque.hpp"
#include "minorctl/canopen/cia402_bus.hpp"
#include "minorctl/minorctl.hpp"
#include "minorctl/mit/mit_bus.hpp"
#include "minorctl/odrive/odrive_bus.hpp"
#include "minorctl/platform/socketcan.hpp"
#include "minorctl/platform/socketcan_set.hpp"
#include "minorctl/supervision/overrun_monitor.hpp"
#include "minorctl/supervision/supervision_bounds.hpp"
#include "minorctl/tools/arm_choice.hpp"
#include "minorctl/tools/bound_tally.hpp"
#include "minorctl/tools/bus_traffic.hpp"
#include "minorctl/tools/can_buses.hpp"
#include "minorctl/tools/cycle_timing.hpp"
#include "minorctl/tools/drive_flags.hpp"
#include "minorctl/tools/node_flags.hpp"
#include "minorctl/tools/run_log.hpp"
#include "minorctl/tools/scenario_flags.hpp"
#include "minorctl/tools/supervision_flags.hpp"

namespace minorctl::ctrl {

inline std::uint32_t now_us() { return static_cast<std::uint32_t>(tools::monotonic_ns() / 1000); }

template <int N, int M>
struct LoggedCycle {
  RunRow<N, M> row;
  double period_us = 0;
  double compute_us = 0;
};

// The sequence on its SocketCAN interfaces (one per bus), the Io of bus::ControllerLoop: receives
// from all of them, sends what it queued for each on its own, and counts each bus's traffic once
// the cycles run.
template <typename Sequence>
class Controller {
 public:
  Controller(platform::SocketCanSet& can, Sequence& seq)
      : can_(can), seq_(seq), traffic_(can.size()) {}

  std::uint32_t now_us() const { return ctrl::now_us(); }
  // Receives for at most timeout_us; feeds the sequence. False on an I/O error of an interface.
  bool pump(std::int32_t timeout_us) {
    can::Received rx;
    std::size_t b = 0;
    const can::IoStatus st = can_.receive(rx, b, timeout_us);
    if (st == can::IoStatus::kTimeout) return true;
    if (st != can::IoStatus::kOk) {
      io_error_ = true;
      failed_bus_ = b;
      return false;
    }
    if (rx.event != can::BusEvent::kNone) {
      ++bus_events_;
      seq_.on_bus_event(b, rx.event);
    } else {
      if (counting_) traffic_[b].received(rx.frame);
      seq_.on_frame(b, rx.frame, now_us());
      if (collecting_ && !complete_[b] && seq_.bus(b).feedback_complete()) {
        complete_[b] = true;
        traffic_[b].feedback_complete_after(tools::monotonic_ns() - cycle_start_ns_);
      }
    }
    flush();
    return true;
  }
  void flush() {
    for (std::size_t b = 0; b < can_.size(); ++b) {
      if (counting_) {
        for (std::size_t i = 0; i < seq_.out(b).size(); ++i) traffic_[b].sent(seq_.out(b)[i]);
      }
      send_failures_ += static_cast<std::uint32_t>(seq_.out(b).flush(can_[b]));
    }
  }
  // The cycle's collection of feedback, per bus, from the cycle's start (monotonic ns): the traffic
  // of the run counts from the first cycle's SYNC on.
  void start_cycle(std::int64_t start_ns) { cycle_start_ns_ = start_ns; }
  void cycle_begun() {
    counting_ = true;
    collecting_ = true;
    for (std::size_t b = 0; b < can_.size(); ++b) {
      complete_[b] = seq_.bus(b).feedback_complete();
      if (complete_[b]) traffic_[b].feedback_complete_after(0);
    }
  }
  void collection_ended() {
    collecting_ = false;
    for (std::size_t b = 0; b < can_.size(); ++b) {
      if (!complete_[b]) traffic_[b].feedback_incomplete();
    }
  }
  bool io_error() const { return io_error_; }
  std::size_t failed_bus() const { return failed_bus_; }
  std::uint32_t bus_events() const { return bus_events_; }
  std::uint32_t send_failures() const { return send_failures_; }
  const tools::BusTraffic& traffic(std::size_t b) const { return traffic_[b]; }

 private:
  platform::SocketCanSet& can_;
  Sequence& seq_;
  std::vector<tools::BusTraffic> traffic_;
  std::array<bool, bus::kMaxBuses> complete_{};
  std::int64_t cycle_start_ns_ = 0;
  bool counting_ = false, collecting_ = false;
  bool io_error_ = false;
  std::size_t failed_bus_ = 0;
  std::uint32_t bus_events_ = 0;
  std::uint32_t send_failures_ = 0;
};

// The fault, naming the node and, where there are several buses, the bus and its interface.
inline std::string describe(const bus::DriveFault& f, const std::vector<std::string>& ifaces) {
  char where[64] = "";
  if (ifaces.size() > 1 && f.bus < ifaces.size())
    std::snprintf(where, sizeof where, " on bus %u (%s)", f.bus, ifaces[f.bus].c_str());
  char buf[260];
  if (f.node != 0) {
    std::snprintf(buf, sizeof buf, "node %u%s: %s (detail 0x%08X)", f.node, where, f.what,
                  f.detail);
  } else {
    std::snprintf(buf, sizeof buf, "bus%s: %s", where, f.what);
  }
  return buf;
}

// What the flags asked for (main.cpp fills it; run_arm() derives the rest per arm).
struct CtrlOptions {
  tools::ArmChoice arm;
  Method method = Method::kProposed;
  double rate_hz = 500;
  bool lockstep = false;
  std::string csv_path;
  double boot_timeout_s = 3.0;
  double tpdo_timeout_s = 0;           // 0: 10 periods in real time, 0.5 s in lockstep
  int feedback_tolerance_cycles = -1;  // -1: 0 in lockstep, the TPDO1 timeout alone in real time
  double hold_s = 0.2;
  double ramp_s = 0.1;
  int rt_priority = 80;
  int passes = 1;
  int max_overruns = 3;
  double overrun_tolerance_periods = 0.5;
  bool summary = true;
  double motor_torque_limit_Nm = 1000;
  double bitrate = 1e6;
  tools::ScenarioFlags scenario;
  tools::SupervisionFlags supervision;
  tools::DriveFlags drives;
};

// One run: the options, the arm's scenario after the flags, the supervisor's bounds.
template <ArmModel Arm>
struct RunContext {
  const CtrlOptions& o;
  Scenario<Arm> sc;
  SupervisionLimits<double, Arm::kJoints> supervision_limits;
};

// What each protocol's safe stop sends, for the message.
inline const char* safe_stop_words(bus::Protocol p) {
  switch (p) {
    case bus::Protocol::kCia402: return "quick stop and disable voltage";
    case bus::Protocol::kODrive: return "Estop and IDLE";
    case bus::Protocol::kMit: return "exit motor mode";
  }
  return "stop";
}

// What bring-up found, per protocol; `on` names the interface.
inline void print_bring_up(const canopen::Cia402Bus<double>& b, const char* on) {
  for (std::size_t i = 0; i < b.size(); ++i) {
    const auto& s = b.node(i).scaling;
    std::fprintf(
        stderr,
        "minorctl-ctrl: node %u%s: rated torque %.3f N m, %u increments per %u revolutions\n",
        b.node(i).id, on, s.rated_torque_mNm / 1000.0, s.encoder_increments, s.motor_revolutions);
  }
}
inline void print_bring_up(const odrive::ODriveBus<double>& b, const char* on) {
  for (std::size_t i = 0; i < b.size(); ++i) {
    const auto& j = b.joint(i).cfg;
    std::fprintf(
        stderr,
        "minorctl-ctrl: odrive node %u%s: gear ratio %g, sign %+d, motor torque limit %.3f N m\n",
        j.node, on, j.gearing.ratio, j.gearing.sign, j.motor_torque_limit_Nm);
  }
}
inline void print_bring_up(const mit::MitBus<double>& b, const char* on) {
  for (std::size_t i = 0; i < b.size(); ++i) {
    const auto& j = b.joint(i).cfg;
    std::fprintf(stderr,
                 "minorctl-ctrl: mit motor %u%s: p %.2f rad, v %.1f rad/s, t %.2f N m, gear ratio "
                 "%g, sign %+d\n",
                 j.motor_id, on, static_cast<double>(j.ranges.p_max_rad),
                 static_cast<double>(j.ranges.v_max_radps), static_cast<double>(j.ranges.t_max_Nm),
                 static_cast<double>(j.gear_ratio), j.sign);
  }
}

// The whole run over the drive buses of any protocol: bring-up, the cycles, the end, the summary.
template <typename Bus, ArmModel Arm>
int run(const bus::BusGroup<Bus>& group, platform::SocketCanSet& can, const RunContext<Arm>& c) {
  constexpr int kN = Arm::kJoints;
  constexpr int kM = Arm::kTaskDim;
  using Sequence = bus::ControllerSequence<Bus, Vec<double, kN>, bus::kMaxBuses>;
  const std::vector<std::string>& ifaces = c.o.drives.ifaces;
  const Method method = c.o.method;
  const double rate_hz = c.o.rate_hz;
  const bool lockstep = c.o.lockstep;
  const std::string& csv_path = c.o.csv_path;
  const double boot_timeout_s = c.o.boot_timeout_s;
  const double tpdo_timeout_s = c.o.tpdo_timeout_s;
  const double hold_s = c.o.hold_s;
  const double ramp_s = c.o.ramp_s;
  const int passes = c.o.passes;
  const int max_overruns = c.o.max_overruns;
  const double overrun_tolerance_periods = c.o.overrun_tolerance_periods;
  const bool summary = c.o.summary;
  const Scenario<Arm>& sc = c.sc;
  const double period_s = sc.law.period_s;
  // The trajectory's samples over every pass (t = 0 .. passes T), then the hold.
  const int path_samples = passes * (sc.sample_count() - 1) + 1;
  const bus::SequenceConfig seq_cfg = bus::run_sequence_config(
      path_samples, period_s, hold_s, ramp_s, static_cast<std::uint32_t>(boot_timeout_s * 1e6));
  Sequence seq(group, seq_cfg);
  Controller<Sequence> ctl(can, seq);
  bus::ControllerLoop<Sequence> loop(seq);

  // Bring-up: boot-up or heartbeat of every node, SDO configuration, NMT start.
  loop.bring_up(ctl);
  if (ctl.io_error()) {
    std::fprintf(stderr, "minorctl-ctrl: error: receive on %s failed: %s\n",
                 ifaces[ctl.failed_bus()].c_str(), can[ctl.failed_bus()].error_message());
    return 1;
  }
  if (seq.phase() == bus::Phase::kFailedToStart) {
    const bus::DriveFault f = seq.fault();
    if (f.kind == bus::FaultKind::kNoAnswer) {
      // CiA 402 nodes boot (a boot-up message); ODrive axes and MIT motors only answer. The time
      // waited is the fault's detail (each protocol's own timeout, or the boot timeout).
      const bool cia = Bus::kProtocol == bus::Protocol::kCia402;
      const double waited_s = f.detail != 0 ? f.detail * 1e-6 : boot_timeout_s;
      std::fprintf(stderr, "minorctl-ctrl: error: node %u never %s (no %s on %s within %.2f s)\n",
                   f.node, cia ? "booted" : "answered",
                   cia ? "boot-up or heartbeat"
                       : (Bus::kProtocol == bus::Protocol::kODrive ? "heartbeat" : "reply"),
                   ifaces[f.bus].c_str(), waited_s);
    } else {
      std::fprintf(stderr, "minorctl-ctrl: error: configuration failed: %s\n",
                   describe(f, ifaces).c_str());
    }
    return 1;
  }
  for (std::size_t b = 0; b < seq.group().buses(); ++b) {
    const std::string on = ifaces.size() > 1 ? " on " + ifaces[b] : "";
    print_bring_up(seq.bus(b), on.c_str());
  }

  const tools::RealtimeSetup rt =
      lockstep ? tools::RealtimeSetup{} : tools::request_realtime(c.o.rt_priority);
  std::vector<LoggedCycle<kN, kM>> log;
  if (!csv_path.empty()) log.reserve(static_cast<std::size_t>(seq_cfg.run_cycles + 4));
  RunSummary<kN, kM> sum;  // over t = 0 .. passes T, as minorctl-sim's; the hold is in the CSV only
  sum.mask = sc.arm.minor_mask();
  tools::CycleStats stats(static_cast<std::int64_t>(period_s * 1e9));

  const std::int64_t period_ns = static_cast<std::int64_t>(period_s * 1e9);
  OverrunMonitor overruns(
      {static_cast<std::int64_t>(overrun_tolerance_periods * period_s * 1e6), max_overruns});
  using Path = BackAndForthTrajectory<double, kM>;
  const Path path(sc.path(), passes);
  bus::CycleTorque<Arm, Path> cycle_torque(sc.arm, method, sc.law, path, period_s,
                                           c.supervision_limits, c.o.supervision.enabled);
  const Supervisor<double, kN>& supervisor = cycle_torque.supervisor();
  // --no-supervision: nothing stops the run, so every bound it crosses is named in its summary.
  const bool supervised = c.o.supervision.enabled;
  tools::BoundTally<kN> unsupervised_bounds(c.supervision_limits);
  Vec<double, kN> q = Vec<double, kN>::Zero(), dq = Vec<double, kN>::Zero(),
                  tau = Vec<double, kN>::Zero();
  std::uint32_t saturated_mask = 0;
  std::uint64_t stale_cycles = 0;
  std::string stop_reason;
  tools::PeriodicClock clock(static_cast<std::int64_t>(period_s * 1e9));
  clock.start();
  bool first = true;
  std::int64_t last_start_ns = 0;
  std::uint64_t cycles = 0;

  while (seq.cycling()) {
    const bool on_time = lockstep ? true : clock.wait();
    const std::int64_t start_ns = tools::monotonic_ns();
    const std::int64_t late_us = lockstep ? 0 : clock.last_late_ns() / 1000;
    if (!lockstep && overruns.start_cycle(late_us) && overruns.tripped()) {
      char buf[160];
      std::snprintf(
          buf, sizeof buf,
          "overrun: %d cycles in a row late (this one started %lld us after its schedule)",
          overruns.longest_run(), static_cast<long long>(late_us));
      stop_reason = buf;
      break;  // before this cycle's SYNC: nothing more is computed on a schedule that has slipped
    }
    stats.record(start_ns, on_time);
    const double this_period_us = first ? 0.0 : static_cast<double>(start_ns - last_start_ns) / 1e3;
    last_start_ns = start_ns;
    first = false;
    ++cycles;
    ctl.start_cycle(start_ns);
    // Collect this cycle's feedback: lockstep waits (up to the timeout), real time until half the
    // period. A missing TPDO1: its last values stand in, up to --feedback-tolerance cycles in a row
    // and, in real time, up to the TPDO1 timeout; beyond either the bus faults.
    const std::uint64_t missed_before = seq.group().missed_feedback_cycles();
    const bus::Duty duty = loop.collect(
        ctl, static_cast<std::uint32_t>((lockstep ? tpdo_timeout_s : period_s * 0.5) * 1e6), q, dq);
    const std::int64_t compute_start_ns = tools::monotonic_ns();
    if (ctl.io_error()) {
      stop_reason = "bus " + std::to_string(ctl.failed_bus()) + " (" + ifaces[ctl.failed_bus()] +
                    "): receive failed: " + can[ctl.failed_bus()].error_message();
      break;
    }
    if (seq.group().missed_feedback_cycles() > missed_before) ++stale_cycles;
    if (duty == bus::Duty::kStop) break;

    // The time since the last cycle: one period in lockstep, the clock's in real time.
    const double elapsed_s = (lockstep || this_period_us <= 0) ? period_s : this_period_us * 1e-6;
    const bus::CycleVerdict verdict =
        cycle_torque.compute(duty, seq.run_index(), seq.hold_position_rad(), q, dq, elapsed_s, tau);
    if (verdict == bus::CycleVerdict::kLawFault) {
      stop_reason = std::string("law: ") + to_string(method) + " returned " +
                    to_string(cycle_torque.law_status());
      break;
    }
    if (verdict == bus::CycleVerdict::kBoundCrossed) {
      stop_reason =
          "supervision: " + tools::describe_breach(supervisor.breach(), cycle_torque.t_s());
      break;  // before this cycle's torque goes out: the safe stop sends zero instead
    }
    if (duty == bus::Duty::kRun) {
      LoggedCycle<kN, kM> lc;
      lc.row = cycle_torque.row();
      lc.period_us = this_period_us;
      if (seq.run_index() < path_samples) sum.add(lc.row);
      if (!supervised) unsupervised_bounds.check(lc.row, cycle_torque.law_output(), elapsed_s);
      if (log.size() < log.capacity()) log.push_back(lc);
    }
    // A torque computed from a joint state older than one period (the host stalled inside this
    // cycle) is not sent: the drives keep the last command until their RPDO timeout.
    const bool stale =
        !lockstep && duty != bus::Duty::kSequence && tools::monotonic_ns() - start_ns > period_ns;
    if (stale) {
      overruns.on_stale_feedback();
      if (overruns.tripped()) {
        char buf[160];
        std::snprintf(
            buf, sizeof buf,
            "overrun: %d cycles in a row late (this one's feedback stale when its torque was due)",
            overruns.longest_run());
        stop_reason = buf;
        break;
      }
      loop.withhold();
    } else {
      const std::uint32_t clamped = loop.command(ctl, tau);
      saturated_mask |= clamped;
      if (!supervised && duty == bus::Duty::kRun) unsupervised_bounds.note_clamped(clamped);
      if (duty == bus::Duty::kRun &&
          cycle_torque.commanded(clamped) == bus::CycleVerdict::kBoundCrossed) {
        stop_reason =
            "supervision: " + tools::describe_breach(supervisor.breach(), cycle_torque.t_s());
        break;
      }
    }
    if (!log.empty() && duty == bus::Duty::kRun)
      log.back().compute_us = static_cast<double>(tools::monotonic_ns() - compute_start_ns) / 1e3;
    if (seq.faulted()) break;
  }

  // A cycle cut short by a fault is counted too when it overran (the host stalled inside it).
  if (!lockstep && !first && tools::monotonic_ns() - last_start_ns > period_ns)
    overruns.on_stale_feedback();
  const bool faulted = seq.faulted() || !stop_reason.empty();
  if (faulted) {
    loop.safe_stop(ctl);
    if (stop_reason.empty()) stop_reason = describe(seq.fault(), ifaces);
    std::fprintf(stderr, "minorctl-ctrl: SAFE STOP: %s; zero torque, %s sent\n",
                 stop_reason.c_str(), safe_stop_words(Bus::kProtocol));
  }

  if (!csv_path.empty()) {
    std::FILE* f = std::fopen(csv_path.c_str(), "w");
    if (!f) {
      std::fprintf(stderr, "minorctl-ctrl: error: --csv: cannot write '%s'\n", csv_path.c_str());
    } else {
      std::fprintf(f, "%s,period_us,compute_us\n", tools::csv_header<kN, kM>().c_str());
      for (const auto& lc : log)
        std::fprintf(f, "%s,%.3f,%.3f\n", tools::csv_row(lc.row).c_str(), lc.period_us,
                     lc.compute_us);
      std::fclose(f);
    }
  }
  sum.stopped = faulted;
  const tools::TimingSummary ts = stats.summarize();
  if (summary) {
    std::printf("%s", tools::summary_table<kN, kM>({{to_string(method), sum}}, supervised).c_str());
    std::printf(
        "cycle timing (%s, %.0f Hz): %zu cycles, mean period %.1f us, jitter p50 %.1f us, p99 %.1f "
        "us, max %.1f us, "
        "deadline misses %zu, stale cycles %llu, overruns %llu (late starts %llu, stale feedback "
        "%llu, "
        "longest run %d, worst lateness %lld us)%s%s\n",
        lockstep ? "lockstep" : "real time", rate_hz, ts.cycles, ts.mean_period_us,
        ts.p50_jitter_us, ts.p99_jitter_us, ts.max_jitter_us, ts.deadline_misses,
        static_cast<unsigned long long>(stale_cycles),
        static_cast<unsigned long long>(overruns.overruns()),
        static_cast<unsigned long long>(overruns.late_starts()),
        static_cast<unsigned long long>(overruns.stale_feedback()), overruns.longest_run(),
        static_cast<long long>(overruns.worst_late_us()), rt.fifo ? ", SCHED_FIFO" : "",
        rt.locked ? ", mlockall" : "");
    std::printf(
        "bus: malformed frames %u, foreign frames %u, bus events %u, torque saturations (joint "
        "mask) 0x%X, "
        "send failures %u, missed feedback %llu, protocol %s\n",
        seq.group().malformed_frames(), seq.group().foreign_frames(), ctl.bus_events(),
        saturated_mask, ctl.send_failures(),
        static_cast<unsigned long long>(seq.group().missed_feedback_cycles()),
        bus::to_string(Bus::kProtocol));
    // Replies matched to the frame they answer (MIT: docs/protocol.md, "Which cycle a reply
    // answers"): stale ones were dropped, late ones came after their cycle had written them off.
    if constexpr (requires(const Bus& cb) { cb.stale_replies(); }) {
      std::uint32_t stale = 0, late = 0;
      for (std::size_t b = 0; b < seq.group().buses(); ++b) {
        stale += seq.bus(b).stale_replies();
        late += seq.bus(b).late_replies();
      }
      std::printf("bus: replies matched to their frames: stale replies %u, late replies %u\n",
                  stale, late);
    }
    for (std::size_t b = 0; b < seq.group().buses(); ++b) {
      std::printf("%s", ctl.traffic(b).line(b, ifaces[b], cycles, rate_hz, c.o.bitrate).c_str());
    }
    std::printf("%s", tools::supervision_summary(supervisor, supervised, faulted, period_s,
                                                 unsupervised_bounds.crossed(period_s))
                          .c_str());
    if (!rt.note.empty() && !lockstep) std::printf("real time: %s\n", rt.note.c_str());
  }
  // 4: completed, but unsupervised and off a bound (main.cpp's exit statuses).
  return faulted ? 3 : (!supervised && unsupervised_bounds.any()) ? 4 : 0;
}

// The run on one arm: the flags that depend on its joint count, the sockets, the buses of the
// protocol, then run().
template <ArmModel Arm>
int run_arm(CtrlOptions& o, Scenario<Arm> sc) {
  constexpr int kN = Arm::kJoints;
  std::string error;
  o.scenario.dt_s = 1.0 / o.rate_hz;
  SupervisionLimits<double, kN> supervision_limits;
  if (!o.drives.build(kN, error) || !o.scenario.build(sc, error) ||
      !o.supervision.build<kN>(1.0 / o.rate_hz, supervision_limits, error)) {
    std::fprintf(stderr, "minorctl-ctrl: error: %s\n", error.c_str());
    return 2;
  }
  if constexpr (requires { sc.arm.chain.joints; }) {
    // A model with joint limits (the spatial arms): the supervisor watches them too (unsupervised: measures).
    {
      std::array<JointLimits<double>, static_cast<std::size_t>(kN)> model{};
      for (int j = 0; j < kN; ++j)
        model[static_cast<std::size_t>(j)] = sc.arm.chain.joints[j].limits;
      within_joint_limits(supervision_limits, model);
    }
  }
  const tools::DriveFlags& drive_flags = o.drives;
  const int feedback_tolerance_cycles = o.feedback_tolerance_cycles;
  const bool lockstep = o.lockstep;
  const double motor_torque_limit_Nm = o.motor_torque_limit_Nm;
  const double period_s = sc.law.period_s;
  if (o.tpdo_timeout_s <= 0) o.tpdo_timeout_s = lockstep ? 0.5 : 10 * period_s;
  const double tpdo_timeout_s = o.tpdo_timeout_s;

  // One socket per bus, each filtered to its own nodes' frames.
  const std::vector<std::string>& ifaces = drive_flags.ifaces;
  const std::size_t n_buses = ifaces.size();
  tools::CanBuses sockets;
  if (!sockets.open(ifaces, error)) {
    std::fprintf(stderr, "minorctl-ctrl: error: %s\n", error.c_str());
    return 1;
  }
  platform::SocketCanSet& can = sockets.set();

  const RunContext<Arm> ctx{o, sc, supervision_limits};
  // Bus b's socket reads what its protocol's bus reads (each builds its own ids).
  auto apply_filter = [&](std::size_t b, const auto& drive_bus) {
    platform::CanIdFilter filter;
    if (!drive_bus.add_receive_ids(filter)) {
      std::fprintf(stderr, "minorctl-ctrl: error: bus %zu: more ids than a receive filter holds\n",
                   b);
      return false;
    }
    if (sockets[b].set_filter(filter) == platform::SocketCanError::kNone) return true;
    std::fprintf(stderr, "minorctl-ctrl: error: %s\n", sockets[b].error_message());
    return false;
  };
  // The buses of one protocol, bus b serving drive_flags.joints_on(b); run() gets them as a group.
  auto run_group = [&](auto& buses) {
    using Bus = typename std::remove_reference_t<decltype(buses)>::value_type;
    std::vector<Bus*> ptrs;
    for (auto& b : buses) ptrs.push_back(&b);
    const bus::BusGroup<Bus> group(std::span<Bus* const>(ptrs), drive_flags.map);
    if (!group.valid()) {
      std::fprintf(stderr, "minorctl-ctrl: error: the buses do not match --buses\n");
      return 1;
    }
    return run(group, can, ctx);
  };

  if (drive_flags.protocol == bus::Protocol::kODrive) {
    std::vector<odrive::ODriveBus<double>> buses;
    buses.reserve(n_buses);
    for (std::size_t b = 0; b < n_buses; ++b) {
      odrive::ODriveBusConfig<double> oc;
      for (std::size_t j : drive_flags.joints_on(b)) {
        const int node = drive_flags.node_ids[j];
        (void)oc.add(odrive::JointConfig<double>{
            static_cast<std::uint8_t>(node),
            odrive::Gearing<double>{drive_flags.ratio(j), drive_flags.sign(j)},
            motor_torque_limit_Nm});
      }
      oc.max_feedback_age_us = static_cast<std::uint32_t>(tpdo_timeout_s * 1e6);
      oc.feedback_tolerance_cycles = feedback_tolerance_cycles >= 0
                                         ? static_cast<std::uint32_t>(feedback_tolerance_cycles)
                                         : 0u;
      // Lockstep: one estimate per cycle, sent by the plant after its step; real time: the axes
      // are expected to send one per control period (the duplicate-node rule counts against it).
      oc.estimate_period_us = lockstep ? 0u : static_cast<std::uint32_t>(period_s * 1e6);
      buses.emplace_back(oc);
      if (!apply_filter(b, buses.back())) return 1;
    }
    return run_group(buses);
  }
  if (drive_flags.protocol == bus::Protocol::kMit) {
    std::vector<mit::MitBus<double>> buses;
    buses.reserve(n_buses);
    for (std::size_t b = 0; b < n_buses; ++b) {
      std::vector<mit::JointConfig> joints;
      for (std::size_t j : drive_flags.joints_on(b)) {
        mit::JointConfig jc;
        jc.motor_id = static_cast<std::uint8_t>(drive_flags.node_ids[j]);
        jc.ranges = drive_flags.ranges_of(j);
        jc.gear_ratio = static_cast<float>(drive_flags.ratio(j));
        jc.sign = drive_flags.sign(j);
        joints.push_back(jc);
      }
      mit::MitBusConfig mcfg;
      mcfg.feedback_tolerance_cycles = feedback_tolerance_cycles >= 0
                                           ? static_cast<std::uint32_t>(feedback_tolerance_cycles)
                                           : 0u;
      buses.emplace_back(std::span<const mit::JointConfig>(joints), mcfg);
      if (!apply_filter(b, buses.back())) return 1;
    }
    return run_group(buses);
  }
  canopen::Cia402BusConfig mc;
  mc.tpdo_timeout_us = static_cast<std::uint32_t>(tpdo_timeout_s * 1e6);
  if (feedback_tolerance_cycles >= 0) {
    mc.feedback_tolerance_cycles = static_cast<std::uint32_t>(feedback_tolerance_cycles);
  } else if (lockstep) {
    mc.feedback_tolerance_cycles =
        0;  // lockstep: every cycle's feedback is waited for, so a missing one is lost
  }
  mc.heartbeat_timeout_us =
      static_cast<std::uint32_t>(mc.heartbeat_ms) * 2500u;  // 2.5 heartbeat periods
  if (lockstep) canopen::set_lockstep(mc, static_cast<std::uint32_t>(tpdo_timeout_s * 1e6));
  std::vector<canopen::Cia402Bus<double>> buses;
  buses.reserve(n_buses);
  for (std::size_t b = 0; b < n_buses; ++b) {
    canopen::Cia402Bus<double>::Nodes nodes;
    const std::vector<int> ids = drive_flags.nodes_on(b);
    if (!tools::build_node_list(ids, ids.size(), nodes, error)) {
      std::fprintf(stderr, "minorctl-ctrl: error: %s\n", error.c_str());
      return 2;
    }
    buses.emplace_back(nodes, mc);
    if (!apply_filter(b, buses.back())) return 1;
  }
  return run_group(buses);
}

// The entry points, one per arm type (the 7-joint ones per task dimension, `o.arm` naming the arm).
int run_planar3(CtrlOptions& o);
template <int M>
int run_serial7(CtrlOptions& o) {
  return run_arm(o, tools::serial7_scenario<M>(o.arm));
}
extern template int run_serial7<3>(CtrlOptions&);
extern template int run_serial7<6>(CtrlOptions&);

}  // namespace minorctl::ctrl
