#pragma once
// The firmware as a CAN master: minorctl-ctrl's lockstep run of the paper's experiment, over a real
// CAN controller, against drives on the wire (minorctl-plant --lockstep, or the drives themselves).
//   bring-up (boot-up, SDO configuration, NMT start) -> enabling while the arm is held -> the law
//   along the line, then the hold -> the ramp to zero -> disable; any fault: the safe stop.
// bus::ControllerSequence keeps the order, bus::ControllerLoop the loop around it (the bring-up
// pump, the wait for each cycle's feedback, the flushes, the safe stop) and bus::CycleTorque the
// arithmetic, as in minorctl-ctrl; what is left here is the transport, the clock and the run's
// statistics. Portable (no OS, no heap): Transport is any can::Transport,
// Clock anything with now_us().
#include <cstdint>

#include "minorctl/bus/controller_loop.hpp"
#include "minorctl/bus/controller_sequence.hpp"
#include "minorctl/bus/cycle_torque.hpp"
#include "minorctl/can/transport.hpp"
#include "minorctl/canopen/cia402_bus.hpp"
#include "minorctl/core/experiment.hpp"
#include "minorctl/core/run_summary.hpp"
#include "minorctl/supervision/supervision_bounds.hpp"

namespace minorctl::firmware {

// minorctl-ctrl's defaults (tools/ctrl/main.cpp), so that the two runs can be compared.
struct CanMasterConfig {
  Method method = Method::kProposed;
  std::uint8_t first_node = 1;  // nodes first_node .. first_node + 2, joints 1..3
  std::uint32_t boot_timeout_us = 3'000'000;
  std::uint32_t feedback_wait_us = 500'000;  // lockstep: a cycle waits this long for its TPDO1s
  double hold_s = 0.2;
  double ramp_s = 0.1;
  bool supervise = true;
  SupervisionBounds bounds{};
};

enum class CanMasterOutcome : std::uint8_t {
  kDone,         // every sample ran and every bound held; the drives disabled in order
  kNotStarted,   // a node never booted, or its configuration failed (fault())
  kSafeStopped,  // a drive or bus fault, the law's fault or a crossed bound: the safe stop was sent
};

struct CanMasterResult {
  CanMasterOutcome outcome = CanMasterOutcome::kNotStarted;
  bus::DriveFault fault{};  // kNotStarted / kSafeStopped by the bus
  bus::CycleVerdict stop_verdict = bus::CycleVerdict::kTorque;  // kLawFault / kBoundCrossed stops
  StepStatus law_status = StepStatus::kOk;
  RunSummary<3, 2> summary{};  // over t = 0 .. T, as minorctl-ctrl's
  int enable_cycles = 0;
  std::uint32_t cycles = 0;
  std::uint32_t torque_saturation_mask = 0;
  std::uint32_t send_failures = 0;
  std::uint32_t bus_events = 0;
  can::BusEvent first_bus_event = can::BusEvent::kNone;  // what the controller reported first
  can::IoStatus io_error = can::IoStatus::kOk;           // the first failed receive, if any
  std::uint32_t frames_in = 0, frames_out = 0;
  // Before the run: what had queued up while the controller was off (the drives' heartbeats; under
  // QEMU the bridge hands them over late, all at once, and they can overflow the RX FIFO).
  std::uint32_t stale_frames = 0, stale_events = 0;
  std::uint64_t missed_feedback_cycles = 0;
  std::uint32_t malformed_frames = 0, foreign_frames = 0;
  std::uint64_t run_us = 0;  // from the first cycle to the end
};

template <can::Transport Transport, typename Clock>
class CanMaster {
 public:
  using Arm = PlanarArm<3, double>;
  using V = Vec<double, 3>;
  using Master = canopen::Cia402Bus<double>;
  using Sequence = bus::ControllerSequence<Master, V>;
  using Path = BackAndForthTrajectory<double, 2>;  // one pass: minorctl-ctrl's path

  CanMaster(Transport& can, Clock& clock, const PlanarScenario<double, 3>& sc,
            const CanMasterConfig& cfg)
      : can_(can),
        clock_(clock),
        sc_(sc),
        cfg_(cfg),
        master_(nodes(cfg), master_config(cfg)),
        seq_(master_, sequence_config(sc, cfg)),
        cycle_(sc.arm, cfg.method, sc.law,
               Path(StraightLineTrajectory<double, 2>(sc.arm.forward_kinematics(sc.q0_rad),
                                                      sc.accel_mps2, sc.duration_s),
                    1),
               sc.law.period_s, cfg.bounds.limits<3>(sc.law.period_s), cfg.supervise) {}

  CanMasterResult run() {
    CanMasterResult r;
    drain_stale(r);
    Io io{*this, r};
    if (loop_.bring_up(io) == bus::Phase::kFailedToStart) {
      r.outcome = CanMasterOutcome::kNotStarted;
      r.fault = seq_.fault();
      return r;
    }
    const double period_s = sc_.law.period_s;
    const int path_samples = sc_.sample_count();
    const std::uint64_t start_us = clock_.now_us();
    V q = V::Zero(), dq = V::Zero(), tau = V::Zero();
    bool stopped = false;
    while (seq_.cycling()) {
      ++r.cycles;
      // Lockstep: the plant integrates once it holds every RPDO1 and answers the next SYNC with
      // the state at t_k; wait for every TPDO1 up to the timeout.
      const bus::Duty duty = loop_.collect(io, cfg_.feedback_wait_us, q, dq);
      if (duty == bus::Duty::kStop) break;
      const bus::CycleVerdict verdict =
          cycle_.compute(duty, seq_.run_index(), seq_.hold_position_rad(), q, dq, period_s, tau);
      if (verdict == bus::CycleVerdict::kLawFault || verdict == bus::CycleVerdict::kBoundCrossed) {
        r.stop_verdict = verdict;
        r.law_status = cycle_.law_status();
        stopped = true;
        break;  // before this cycle's torque goes out: the safe stop sends zero instead
      }
      if (duty == bus::Duty::kRun && seq_.run_index() < path_samples) r.summary.add(cycle_.row());
      const std::uint32_t clamped = loop_.command(io, tau);
      r.torque_saturation_mask |= clamped;
      if (duty == bus::Duty::kRun &&
          cycle_.commanded(clamped) == bus::CycleVerdict::kBoundCrossed) {
        r.stop_verdict = bus::CycleVerdict::kBoundCrossed;
        stopped = true;
        break;  // the drives clamped the torque for longer than the saturation bound
      }
      if (seq_.faulted()) break;
    }
    if (seq_.faulted() || stopped) {
      loop_.safe_stop(io);
      r.outcome = CanMasterOutcome::kSafeStopped;
      r.fault = seq_.fault();
      r.summary.stopped = true;
    } else {
      r.outcome = CanMasterOutcome::kDone;
    }
    r.run_us = clock_.now_us() - start_us;
    r.enable_cycles = seq_.enable_cycles();
    r.missed_feedback_cycles = seq_.group().missed_feedback_cycles();
    r.malformed_frames = seq_.group().malformed_frames();
    r.foreign_frames = seq_.group().foreign_frames();
    return r;
  }

  const bus::CycleTorque<Arm, Path>& cycle_torque() const { return cycle_; }
  const Master& master() const { return master_; }

 private:
  static Master::Nodes nodes(const CanMasterConfig& cfg) {
    Master::Nodes n;
    for (std::uint8_t i = 0; i < 3; ++i) (void)n.add(static_cast<std::uint8_t>(cfg.first_node + i));
    return n;
  }
  // minorctl-ctrl --lockstep's master and sequence, from the same functions: every cycle's TPDO1s
  // waited for (a missing one is lost, tolerance 0), canopen::set_lockstep()'s timeouts.
  static canopen::Cia402BusConfig master_config(const CanMasterConfig& cfg) {
    canopen::Cia402BusConfig mc;
    mc.feedback_tolerance_cycles = 0;
    canopen::set_lockstep(mc, cfg.feedback_wait_us);
    return mc;
  }
  static bus::SequenceConfig sequence_config(const PlanarScenario<double, 3>& sc,
                                             const CanMasterConfig& cfg) {
    return bus::run_sequence_config(sc.sample_count(), sc.law.period_s, cfg.hold_s, cfg.ramp_s,
                                    cfg.boot_timeout_us);
  }

  std::uint32_t now_us() { return static_cast<std::uint32_t>(clock_.now_us()); }

  // bus::ControllerLoop's Io: this master's transport and clock, counted into the run's result. A
  // failed receive is a bus event (the bus faults), so pumping always goes on.
  struct Io {
    CanMaster& m;
    CanMasterResult& r;
    std::uint32_t now_us() { return m.now_us(); }
    bool pump(std::int32_t timeout_us) {
      m.pump(r, timeout_us);
      return true;
    }
    void flush() { m.flush(r); }
  };

  // Discards what arrived before the run, until the bus has been quiet for kQuiet_us (the drives'
  // heartbeats, every 100 ms, leave such gaps), for at most kMaxDrain_us. Nothing is lost by it:
  // bring-up waits for a boot-up or a heartbeat, which the drives go on sending. An overflow or a
  // bus error from then on is the run's (a fault), as is a controller that fails to receive.
  void drain_stale(CanMasterResult& r) {
    constexpr std::uint64_t kQuiet_us = 20'000, kMaxDrain_us = 2'000'000;
    const std::uint64_t give_up_us = clock_.now_us() + kMaxDrain_us;
    can::Received rx;
    while (clock_.now_us() < give_up_us) {
      const can::IoStatus st = can_.receive(rx, static_cast<std::int32_t>(kQuiet_us));
      if (st != can::IoStatus::kOk) return;  // quiet (timeout), or an error the bring-up will meet
      if (rx.event != can::BusEvent::kNone) {
        ++r.stale_events;
      } else {
        ++r.stale_frames;
      }
    }
  }

  // One frame or bus event within timeout_us, to the sequence; what it queued goes out.
  void pump(CanMasterResult& r, std::int32_t timeout_us) {
    can::Received rx;
    const can::IoStatus st = can_.receive(rx, timeout_us);
    if (st == can::IoStatus::kOk) {
      if (rx.event != can::BusEvent::kNone) {
        if (r.bus_events++ == 0) r.first_bus_event = rx.event;
        seq_.on_bus_event(rx.event);
      } else {
        ++r.frames_in;
        seq_.on_frame(rx.frame, now_us());
      }
    } else if (st != can::IoStatus::kTimeout) {
      if (r.io_error == can::IoStatus::kOk) r.io_error = st;
      seq_.on_bus_event(
          can::BusEvent::kControllerProblem);  // the controller is gone: the bus faults
    }
    flush(r);
  }
  void flush(CanMasterResult& r) {
    r.frames_out += static_cast<std::uint32_t>(seq_.out().size());
    r.send_failures += static_cast<std::uint32_t>(seq_.out().flush(can_));
  }

  Transport& can_;
  Clock& clock_;
  const PlanarScenario<double, 3>& sc_;
  CanMasterConfig cfg_;
  Master master_;
  Sequence seq_;
  bus::ControllerLoop<Sequence> loop_{seq_};
  bus::CycleTorque<Arm, Path> cycle_;
};

}  // namespace minorctl::firmware
