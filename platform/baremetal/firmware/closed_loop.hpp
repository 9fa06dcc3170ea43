#pragma once
// The paper's experiment (Sec. 4) in closed loop over CiA 402 frames, on one in-memory CAN bus: the
// controller (canopen::Cia402Bus + the law) on endpoint 0, three simulated drives (canopen::SimulatedDrive)
// and the arm (RK4 of the same PlanarArm, with the brakes of minorctl-plant) on endpoint 1. It is the
// lockstep mode of minorctl-ctrl and minorctl-plant over SocketCAN, without the OS:
//   boot-up -> SDO configuration -> NMT start -> CiA 402 enabling (the controller holds the arm)
//   -> one cycle per sample: SYNC -> TPDO1 (joint state at t_k) -> law -> RPDO1 -> drives latch
//   -> the plant integrates one period with the torque the drives apply -> ... -> shutdown.
// The order of it all is bus::ControllerSequence and the loop around it bus::ControllerLoop, the
// ones minorctl-ctrl runs; a fault anywhere after bring-up is its safe stop. Time is the cycle index: the bus layer's u32 microsecond clock is
// cycle x period, and each bring-up exchange counts 1 ms (no clock needed).
// Portable: the host reference build (tests/target/checks) compiles the same code.
#include <array>
#include <bit>
#include <cstdint>

#include "control_step.hpp"
#include "minorctl/bus/controller_loop.hpp"
#include "minorctl/bus/controller_sequence.hpp"
#include "minorctl/can/loopback.hpp"
#include "minorctl/canopen/cia402_bus.hpp"
#include "minorctl/canopen/simulated_drives.hpp"
#include "minorctl/core/experiment.hpp"
#include "minorctl/core/hold_torque.hpp"
#include "minorctl/core/minors.hpp"
#include "minorctl/core/run_summary.hpp"
#include "minorctl/plant/arm_plant.hpp"
#include "stack_probe.hpp"

namespace minorctl::firmware {

inline constexpr int kMinorCount = binomial(kJoints, 2);

// 32-bit FNV-1a over the IEEE bits of every torque coefficient (a double as its low word, then its
// high word): equal digests mean bit-identical torque trajectories.
class TorqueDigest {
 public:
  void add(float v) { add_word(std::bit_cast<std::uint32_t>(v)); }
  void add(double v) {
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(v);
    add_word(static_cast<std::uint32_t>(bits));
    add_word(static_cast<std::uint32_t>(bits >> 32));
  }
  std::uint32_t value() const { return hash_; }

 private:
  void add_word(std::uint32_t w) {
    for (int i = 0; i < 4; ++i) {
      hash_ ^= (w >> (8 * i)) & 0xFFu;
      hash_ *= 16777619u;
    }
  }
  std::uint32_t hash_ = 2166136261u;
};

struct ExperimentResult {
  Method method = Method::kProposed;
  bool completed = false;                     // every sample ran, no bus or law fault
  StepStatus worst_status = StepStatus::kOk;  // over the samples the law ran
  canopen::BusFaultInfo bus_fault{};
  int enable_cycles = 0;  // cycles of the CiA 402 enabling sequence before t = 0
  // Over the samples the law ran (summary.samples of them), as minorctl-sim's and minorctl-ctrl's.
  RunSummary<kJoints, 2, Scalar> summary{};
  std::uint32_t torque_digest = 0;
  std::uint32_t frames = 0;  // every frame on the bus, both directions
  // The same frames by kind (COB-ID function code): SYNC, TPDO1, TPDO2, RPDO1, SDO, heartbeat, NMT, EMCY.
  std::uint32_t sync_frames = 0, tpdo1_frames = 0, tpdo2_frames = 0, rpdo1_frames = 0,
                sdo_frames = 0, heartbeat_frames = 0, nmt_frames = 0, emcy_frames = 0;
  std::uint32_t torque_saturations = 0;  // RPDO1 torques clamped to +-32767 per mille
  std::uint32_t rx_overruns = 0;         // must stay 0: the loopback FIFOs are large enough
  std::uint32_t step_stack_peak_bytes =
      0;  // deepest stack of one control step (painted; 0 on the host)
};

class ClosedLoop {
 public:
  static constexpr std::uint8_t kFirstNode = 1;
  static constexpr int kMaxEnableCycles = 50;
  static constexpr int kConfigRounds = 64;
  static constexpr std::uint32_t kBringUpExchange_us = 1000;
  static constexpr std::uint32_t kRatedTorque_mNm = 200'000;  // as minorctl-plant's default

  ClosedLoop(const PlanarScenario<Scalar, kJoints>& sc, Method method)
      : sc_(sc),
        period_us_(static_cast<std::uint32_t>(sc.law.period_s * Scalar(1e6f) + Scalar(0.5f))),
        master_(make_nodes(), master_config()),
        arm_plant_(sc.arm, JointState<Arm>{sc.q0_rad, sc.dq0_radps}),
        law_(method, sc.arm, sc.law),
        path_(sc.arm.forward_kinematics(sc.q0_rad), sc.accel_mps2, sc.duration_s) {
    result_.method = method;
    for (int j = 0; j < kJoints; ++j) (void)drives_.add(drive_config(j));
  }

  // Runs the whole experiment once; measure_stack paints the stack around every control step.
  ExperimentResult run(bool measure_stack) {
    measure_stack_ = measure_stack;
    bring_up();
    while (seq_.cycling() && cycle()) {
    }
    if (seq_.phase() != bus::Phase::kDone) safe_stop();
    result_.bus_fault = master_.fault();
    result_.enable_cycles = seq_.enable_cycles();
    result_.completed = seq_.phase() == bus::Phase::kDone && !is_fault(result_.worst_status) &&
                        result_.summary.samples == sc_.sample_count();
    result_.torque_digest = digest_.value();
    result_.frames = bus_.counters(0).frames_sent + bus_.counters(1).frames_sent;
    result_.rx_overruns = bus_.counters(0).rx_overruns + bus_.counters(1).rx_overruns;
    for (std::size_t i = 0; i < master_.size(); ++i)
      result_.torque_saturations += master_.node(i).torque_saturations;
    return result_;
  }

 private:
  using Master = canopen::Cia402Bus<Scalar>;
  using V = Vec<Scalar, kJoints>;
  using Sequence = bus::ControllerSequence<Master, V>;

  static typename Master::Nodes make_nodes() {
    typename Master::Nodes nodes;
    for (int i = 0; i < kJoints; ++i) (void)nodes.add(static_cast<std::uint8_t>(kFirstNode + i));
    return nodes;
  }
  static canopen::Cia402BusConfig master_config() {
    canopen::Cia402BusConfig mc;  // minorctl-ctrl's lockstep settings
    mc.tpdo_timeout_us = 500'000;
    mc.heartbeat_timeout_us = mc.heartbeat_ms * 2500u;
    mc.feedback_tolerance_cycles = 0;  // lockstep: a TPDO1 missing from its cycle is lost
    return mc;
  }
  bus::SequenceConfig sequence_config() const {
    bus::SequenceConfig c;
    c.boot_timeout_us = kConfigRounds * kBringUpExchange_us;
    c.max_enable_cycles = kMaxEnableCycles;
    c.run_cycles = sc_.sample_count();
    c.ramp_cycles = 0;
    c.disable_cycles = 2;
    return c;
  }
  static canopen::SimulatedDriveConfig drive_config(int joint) {
    canopen::SimulatedDriveConfig dc;
    dc.node = static_cast<std::uint8_t>(kFirstNode + joint);
    dc.rated_torque_mNm = kRatedTorque_mNm;
    return dc;
  }

  // --- the two sides of the bus --------------------------------------------------------------
  // bus::ControllerLoop's Io: the bus time is the loop's clock. A bring-up exchange delivers what
  // each side queued and costs kBringUpExchange_us; in a cycle one exchange delivers the SYNC's
  // answers and nothing more can come until the next cycle (time stands at the cycle's).
  struct Io {
    ClosedLoop& l;
    bool in_cycle = false;
    std::uint32_t now_us() const { return l.now_us_; }
    bool pump(std::int32_t) {
      l.pump_plant();
      l.pump_controller();
      if (in_cycle) return false;
      l.flush_controller();
      l.now_us_ += kBringUpExchange_us;
      return true;
    }
    void flush() { l.flush_controller(); }
    void settle() {  // a step of the safe stop reaches the drives, and their answers come back
      l.pump_plant();
      l.drives_.latch(l.plant_out_);
      l.flush_plant();
      l.pump_controller();
    }
  };

  void flush_controller() { (void)seq_.out().flush(ctrl_); }
  void flush_plant() { (void)plant_out_.flush(plant_); }

  // Everything queued for the controller.
  void pump_controller() {
    can::Received rx;
    while (ctrl_.receive(rx, 0) == can::IoStatus::kOk) {
      if (rx.event != can::BusEvent::kNone) {
        seq_.on_bus_event(rx.event);
        continue;
      }
      count_frame(rx.frame);
      seq_.on_frame(rx.frame, now_us_);
      flush_controller();
    }
  }
  // Everything queued for the drives; a SYNC makes the plant send TPDO1 with the state at t_k.
  void pump_plant() {
    can::Received rx;
    while (plant_.receive(rx, 0) == can::IoStatus::kOk) {
      if (rx.event != can::BusEvent::kNone) continue;
      count_frame(rx.frame);
      if (drives_.on_frame(rx.frame, now_us_, plant_out_)) {
        drives_.send_feedback(arm_plant_.state().q_rad, arm_plant_.state().dq_radps, plant_out_);
      }
      flush_plant();
    }
  }

  void count_frame(const can::Frame& f) {
    switch (f.id & 0x780u) {
      case 0x000: ++result_.nmt_frames; break;
      case 0x080: ++(f.id == 0x080 ? result_.sync_frames : result_.emcy_frames); break;
      case 0x180: ++result_.tpdo1_frames; break;
      case 0x280: ++result_.tpdo2_frames; break;
      case 0x200: ++result_.rpdo1_frames; break;
      case 0x580:
      case 0x600: ++result_.sdo_frames; break;
      case 0x700: ++result_.heartbeat_frames; break;
      default: break;
    }
  }

  // One period of the arm with the torque the drives apply; a drive with its power stage off brakes its joint.
  void integrate() {
    V tau = V::Zero();
    drives_.torques_Nm(tau);
    // As minorctl-plant: a diverged arm faults every drive and stays where it was.
    if (!arm_plant_.step(tau, drives_.braked_mask(), sc_.law.period_s)) {
      drives_.fault_all(canopen::emcy_code::kGeneric, canopen::error_register::kGeneric,
                        plant_out_);
    }
  }

  // --- phases --------------------------------------------------------------------------------
  // Boot-up, SDO configuration and NMT start, one bus exchange (1 ms of bus time) per round.
  void bring_up() {
    drives_.boot(now_us_, plant_out_);
    flush_plant();
    Io io{*this};
    loop_.bring_up(io);
    pump_plant();
    pump_controller();
  }

  // One lockstep cycle; false when the sequence must stop (a fault, or the law's).
  bool cycle() {
    Io io{*this, true};
    V q = V::Zero(), dq = V::Zero(), tau = V::Zero();
    // SYNC -> TPDO1s -> master (and TPDO2s, heartbeats)
    const bus::Duty duty = loop_.collect(io, period_us_, q, dq);
    if (duty == bus::Duty::kStop) return false;
    // The drives enable while the controller holds the arm (minorctl-ctrl does the same).
    if (duty == bus::Duty::kHold)
      tau = hold_torque(sc_.arm, q, dq, seq_.hold_position_rad(), sc_.law.joint);
    if (duty == bus::Duty::kRun && !law_step(q, dq, tau)) return false;
    (void)loop_.command(io, tau);
    pump_plant();  // RPDO1s: latched on arrival in lockstep
    drives_.latch(plant_out_);
    integrate();
    drives_.tick(now_us_, plant_out_);
    flush_plant();
    now_us_ += period_us_;
    return !seq_.faulted();
  }

  bool law_step(const V& q, const V& dq, V& tau) {
    in_.q_rad = q;
    in_.dq_radps = dq;
    in_.target = path_.at(Scalar(seq_.run_index()) * sc_.law.period_s);
    StepStatus st;
    if (measure_stack_) {
      board::stack_repaint();
      const std::uintptr_t sp = current_sp();
      st = control_step(law_, in_, out_);
      const std::uint32_t used = stack_used_below(sp);
      if (used > result_.step_stack_peak_bytes) result_.step_stack_peak_bytes = used;
    } else {
      st = control_step(law_, in_, out_);
    }
    result_.worst_status = worst(result_.worst_status, st);
    if (is_fault(st)) return false;  // the safe stop stops the drives
    record(q, dq, out_.torque_Nm, st);
    tau = out_.torque_Nm;
    return true;
  }

  // The sequence's safe stop (after a fault or the law's), each step delivered to the drives.
  void safe_stop() {
    Io io{*this, true};
    loop_.safe_stop(io);
  }

  // The sample's row into the run's summary (core/run_summary.hpp), its torque into the digest.
  void record(const V& q, const V& dq, const V& tau, StepStatus st) {
    for (int j = 0; j < kJoints; ++j) digest_.add(tau[j]);
    const Scalar t_s = static_cast<Scalar>(seq_.run_index()) * sc_.law.period_s;
    result_.summary.add(make_row(sc_.arm, row_data_, t_s, q, dq, tau, in_.target.position_m, st));
  }

  const PlanarScenario<Scalar, kJoints>& sc_;
  std::uint32_t period_us_;
  std::uint32_t now_us_ = 0;
  can::LoopbackBus<32, 2> bus_;
  can::LoopbackBus<32, 2>::Endpoint ctrl_ = bus_.endpoint<0>();
  can::LoopbackBus<32, 2>::Endpoint plant_ = bus_.endpoint<1>();
  can::Outbox<> plant_out_;
  Master master_;
  Sequence seq_{master_, sequence_config()};
  bus::ControllerLoop<Sequence> loop_{seq_};
  canopen::SimulatedDrives<kJoints> drives_;
  plant::ArmPlant<Arm> arm_plant_;
  Law law_;
  StraightLineTrajectory<Scalar, 2> path_;
  StepIn in_{};
  StepOut out_{};
  bool measure_stack_ = false;
  TorqueDigest digest_;
  typename Arm::Data row_data_{};  // make_row's workspace
  ExperimentResult result_{};
};

}  // namespace minorctl::firmware
