#pragma once
// The controller's life over one drive bus, written once for every protocol and every program
// (minorctl-ctrl, the firmware images, the tests):
//   bring-up (the drives answer, are configured and started; a boot timeout)
//   -> enabling (torque-control state; the caller holds the arm) -> running (the law, trajectory
//   then hold) -> ramp (the last torque to zero) -> disable (zero torque, power stage off) -> release
// and, from any point after start(), the safe stop (zero torque and the protocol's stop, then
// release). Stepped by frames and time like the bus under it: no clock, no transport, no heap. The
// caller sends what lands in out(b) on bus b after every call and, per cycle:
//   begin_cycle(now); feed frames until feedback_complete() or its own deadline;
//   switch (end_collection(now, q, dq)): kHold / kRun -> compute the torque -> command(tau, now)
//   (or withhold() when the torque came too late to be sent); kSequence -> command() with anything;
//   kStop -> safe_stop() until it returns true.
// A failed bring-up (kFailedToStart) needs no safe stop: no drive was enabled.
// The caller computes the torque (the law, its supervisor, the hold of core/hold_torque.hpp) so
// the sequence needs no model; it keeps the order, the counts and the torques it makes itself.
// Over several buses (bus::BusGroup, MaxBuses > 1) every bus steps together: one cycle serves
// every bus, and a fault on any bus is a safe stop of all of them.
#include <cstdint>
#include <type_traits>
#include <utility>

#include "minorctl/bus/bus_group.hpp"
#include "minorctl/bus/drive_bus.hpp"

namespace minorctl::bus {

struct SequenceConfig {
  std::uint32_t boot_timeout_us = 3'000'000;  // every drive answered and configured within this
  int max_enable_cycles = 2500;               // cycles for every drive to take torque
  int run_cycles = 0;                         // the law's cycles: trajectory plus hold
  int ramp_cycles = 0;                        // the last torque ramped linearly to zero
  int disable_cycles = 3;                     // zero torque, power stage off, before release
};

// The sequence of a run of path_samples law cycles plus hold_s at period_s, then ramp_s of ramp:
// the cycle counts rounded to the nearest, 5 s for the drives to enable. minorctl-ctrl and the
// firmware's CAN master both take their sequence from here.
inline SequenceConfig run_sequence_config(int path_samples, double period_s, double hold_s,
                                          double ramp_s, std::uint32_t boot_timeout_us) {
  SequenceConfig c;
  c.boot_timeout_us = boot_timeout_us;
  c.max_enable_cycles = static_cast<int>(5.0 / period_s);
  c.run_cycles = path_samples + static_cast<int>(hold_s / period_s + 0.5);
  c.ramp_cycles = static_cast<int>(ramp_s / period_s + 0.5);
  c.disable_cycles = 3;
  return c;
}

enum class Phase : std::uint8_t {
  kIdle,           // start() not called yet
  kBringUp,        // the drives answer, are configured and started
  kEnabling,       // cycles run; the drives enter their torque-control state
  kRunning,        // the law's cycles
  kRamp,           // the torque ramps to zero
  kDisable,        // zero torque, power stage off
  kDone,           // released after the orderly end
  kFailedToStart,  // bring-up or enabling failed: fault() says why
  kStopping,       // a safe stop is being sent
  kStopped,        // safe-stopped and released
};

constexpr const char* to_string(Phase p) {
  switch (p) {
    case Phase::kIdle: return "idle";
    case Phase::kBringUp: return "bring-up";
    case Phase::kEnabling: return "enabling";
    case Phase::kRunning: return "running";
    case Phase::kRamp: return "ramp";
    case Phase::kDisable: return "disable";
    case Phase::kDone: return "done";
    case Phase::kFailedToStart: return "failed to start";
    case Phase::kStopping: return "stopping";
    case Phase::kStopped: return "stopped";
  }
  return "unknown";
}

// What the caller computes in a cycle.
enum class Duty : std::uint8_t {
  kHold,      // the torque that holds the arm at hold_position_rad() (enabling)
  kRun,       // the law's torque for run_index()
  kSequence,  // nothing: the sequence makes this cycle's torque (ramp, disable; zero while
              // enabling until every joint has reported its state)
  kStop,      // a fault (fault()): safe_stop()
};

template <typename Bus, typename Vector, std::size_t MaxBuses = 1>
requires DriveBus<Bus, Vector>
class ControllerSequence {
  using Scalar = std::remove_cvref_t<decltype(std::declval<Vector&>()[0])>;

 public:
  using Group = BusGroup<Bus, MaxBuses>;

  // One bus serving every joint.
  ControllerSequence(Bus& bus, const SequenceConfig& cfg) : bus_(bus), cfg_(cfg) {}
  // Several buses; an invalid group fails at start() with a controller fault.
  ControllerSequence(const Group& group, const SequenceConfig& cfg) : bus_(group), cfg_(cfg) {}

  Group& group() { return bus_; }
  const Group& group() const { return bus_; }
  Bus& bus(std::size_t b = 0) { return bus_.bus(b); }
  const Bus& bus(std::size_t b = 0) const { return bus_.bus(b); }
  BusOutbox& out(std::size_t b = 0) { return out_[b]; }
  Phase phase() const { return phase_; }
  bool faulted() const { return bus_.faulted(); }
  DriveFault fault() const { return bus_.drive_fault(); }
  int run_index() const { return run_index_; }  // the law's cycle, 0 at t = 0
  int enable_cycles() const { return enable_cycles_; }
  const Vector& hold_position_rad() const { return q_hold_; }  // the first measured state
  // A cycle is due: bring-up is over and no end has been reached.
  bool cycling() const {
    return phase_ == Phase::kEnabling || phase_ == Phase::kRunning || phase_ == Phase::kRamp ||
           phase_ == Phase::kDisable;
  }

  // --- bring-up --------------------------------------------------------------------------------
  void start(std::uint32_t now_us) {
    phase_ = Phase::kBringUp;
    start_us_ = now_us;
    bus_.start(now_us, out_);
  }
  // A frame is taken only after the timeouts that could have run out before it came are checked
  // at its arrival: an answer after its timeout does not undo it, however long the caller waited
  // between polls (a lockstep cycle waits for its feedback in one blocking receive).
  void on_frame(const can::Frame& rx, std::uint32_t now_us) { on_frame(0, rx, now_us); }
  void on_frame(std::size_t b, const can::Frame& rx, std::uint32_t now_us) {
    if (phase_ == Phase::kBringUp || cycling()) bus_.poll(now_us, out_);
    bus_.on_frame(b, rx, now_us, out_);
  }
  void on_bus_event(can::BusEvent e) { bus_.on_bus_event(0, e); }
  void on_bus_event(std::size_t b, can::BusEvent e) { bus_.on_bus_event(b, e); }
  // Time-driven bring-up: call between frames until the phase is kEnabling or kFailedToStart.
  Phase poll(std::uint32_t now_us) {
    if (phase_ != Phase::kBringUp) return phase_;
    bus_.poll(now_us, out_);
    const BringUp b = bus_.bring_up();
    if (b == BringUp::kReady) {
      bus_.start_enabling(now_us, out_);
      phase_ = Phase::kEnabling;
    } else if (b == BringUp::kFailed) {
      phase_ = Phase::kFailedToStart;
    } else if (static_cast<std::uint32_t>(now_us - start_us_) > cfg_.boot_timeout_us) {
      std::size_t silent_bus = 0;
      const std::uint8_t silent = bus_.first_silent_node(silent_bus);
      bus_.raise(DriveFault{silent != 0 ? FaultKind::kNoAnswer : FaultKind::kConfiguration,
                            Bus::kProtocol, silent, static_cast<std::uint8_t>(silent_bus), 0,
                            static_cast<std::uint32_t>(now_us - start_us_),
                            silent != 0 ? "no answer within the boot timeout"
                                        : "configuration not finished within the boot timeout"});
      phase_ = Phase::kFailedToStart;
    }
    return phase_;
  }

  // --- the cycle -------------------------------------------------------------------------------
  void begin_cycle(std::uint32_t now_us) { bus_.begin_cycle(now_us, out_); }
  bool feedback_complete() const { return bus_.feedback_complete(); }

  // Ends this cycle's collection of feedback and says what the caller computes.
  Duty end_collection(std::uint32_t now_us, Vector& q_rad, Vector& dq_radps) {
    if (!cycling()) return Duty::kStop;
    (void)bus_.end_collection(now_us);
    bus_.poll(now_us, out_);
    // Until every joint has reported its state once there is nothing to hold: the drives go on
    // enabling with zero torque, and a default state is never taken for the arm's.
    const bool measured = bus_.state_measured();
    if (!bus_.faulted() && measured && !bus_.joint_state(q_rad, dq_radps)) {
      bus_.raise(DriveFault{FaultKind::kController, Bus::kProtocol, 0, 0, 0, 0,
                            "joint state not convertible"});
    }
    if (bus_.faulted()) return fail();
    switch (phase_) {
      case Phase::kEnabling:
        if (++enable_cycles_ > cfg_.max_enable_cycles) {
          bus_.raise(DriveFault{FaultKind::kEnableFailed, Bus::kProtocol, 0, 0, 0,
                                static_cast<std::uint32_t>(enable_cycles_),
                                measured ? "drives not enabled within the enabling cycles"
                                         : "no joint state within the enabling cycles"});
          return fail();
        }
        if (!measured) return Duty::kSequence;
        if (!holding_) {
          q_hold_ = q_rad;  // the first measured state
          holding_ = true;
        }
        return Duty::kHold;
      case Phase::kRunning: return Duty::kRun;
      default: return Duty::kSequence;
    }
  }

  // Sends this cycle's torque (kHold, kRun: the caller's; the ramp and disable make their own from
  // the last running torque) and moves the phase on. Returns the mask of clamped joints.
  std::uint32_t command(const Vector& torque_Nm, std::uint32_t now_us) {
    std::uint32_t clamped = 0;
    switch (phase_) {
      case Phase::kEnabling: {
        Vector zero = torque_Nm;
        zero.setZero();
        clamped = bus_.send_torques(holding_ ? torque_Nm : zero, now_us, out_);
        if (holding_ && bus_.all_enabled())
          phase_ = cfg_.run_cycles > 0 ? Phase::kRunning : next_after_run();  // next cycle is t = 0
        break;
      }
      case Phase::kRunning:
        clamped = bus_.send_torques(torque_Nm, now_us, out_);
        last_tau_ = torque_Nm;
        if (++run_index_ >= cfg_.run_cycles) phase_ = next_after_run();
        break;
      case Phase::kRamp: {
        ++ramp_index_;
        // In the vector's own scalar: a float target has no double arithmetic (no soft-float helper).
        const Scalar s =
            Scalar(1) - static_cast<Scalar>(ramp_index_) / static_cast<Scalar>(cfg_.ramp_cycles);
        const Scalar scale = s > Scalar(0) ? s : Scalar(0);
        Vector tau = last_tau_;
        for (int j = 0; j < static_cast<int>(bus_.size()); ++j) tau[j] = scale * tau[j];
        clamped = bus_.send_torques(tau, now_us, out_);
        if (ramp_index_ >= cfg_.ramp_cycles) phase_ = Phase::kDisable;
        break;
      }
      case Phase::kDisable:
        bus_.disable(now_us, out_);
        if (++disable_index_ >= cfg_.disable_cycles) {
          bus_.release(now_us, out_);
          phase_ = Phase::kDone;
        }
        break;
      default: break;
    }
    return clamped;
  }
  // The torque of this cycle came too late to be sent: the drives keep the last one until their
  // own timeout, and the phase does not move on.
  void withhold() {}

  // --- the safe stop ---------------------------------------------------------------------------
  // One step per call (the caller flushes out() between calls); true once the drives are released.
  bool safe_stop(std::uint32_t now_us) {
    if (phase_ == Phase::kStopped || phase_ == Phase::kDone) return true;
    if (phase_ == Phase::kIdle || phase_ == Phase::kBringUp ||
        phase_ == Phase::kFailedToStart) {  // nothing enabled yet
      phase_ = Phase::kStopped;
      return true;
    }
    phase_ = Phase::kStopping;
    if (!bus_.safe_stop(now_us, out_)) return false;
    bus_.release(now_us, out_);
    phase_ = Phase::kStopped;
    return true;
  }

 private:
  // A fault in a cycle: the phase stays, so that safe_stop() knows the drives may hold torque.
  Duty fail() { return Duty::kStop; }
  Phase next_after_run() const { return cfg_.ramp_cycles > 0 ? Phase::kRamp : Phase::kDisable; }

  Group bus_;
  SequenceConfig cfg_;
  typename Group::Outboxes out_{};
  Phase phase_ = Phase::kIdle;
  std::uint32_t start_us_ = 0;
  int enable_cycles_ = 0, run_index_ = 0, ramp_index_ = 0, disable_index_ = 0;
  bool holding_ = false;  // q_hold_ is a measured state
  Vector q_hold_ = Vector::Zero(), last_tau_ = Vector::Zero();
};

}  // namespace minorctl::bus
