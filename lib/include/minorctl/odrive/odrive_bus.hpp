#pragma once
// The controller's side of a CAN bus of ODrive axes speaking CAN Simple, 0.6 firmware layout
// (messages.hpp), one joint per axis. It implements bus::DriveBus; like canopen::Cia402Bus it
// holds no clock and no transport: the caller feeds received frames with their receive time
// (free-running u32 microseconds, wrap-safe) and sends what lands in the outbox.
//
// CAN Simple is not connection-based: a frame sent proves nothing (no acknowledgement beyond the
// CAN ACK bit, which any node gives). The axis's heartbeat is its only sign of life, and its
// axis_state and axis_error are the only read-back of what a command did.
//
// The life of the bus (bus/drive_bus.hpp):
//   start()           Clear_Errors and Set_Controller_Mode(TORQUE_CONTROL, PASSTHROUGH) to every
//                     axis. kWaiting until every axis has sent a heartbeat, kConfiguring until
//                     each one's latest heartbeat is free of errors, then kReady. An error that
//                     outlives the heartbeat timeout after start() (the Clear_Errors had its
//                     chance) is kAxisError; no heartbeat at all within it is kNoHeartbeat.
//   start_enabling()  Set_Controller_Mode again (a lost frame cannot be read back) and
//                     Set_Axis_State(CLOSED_LOOP_CONTROL); a joint is enabled once a heartbeat
//                     reports state 8; all of them within the enabling timeout or kEnableTimeout.
//   once ready        a heartbeat with axis_error != 0 is kAxisError (detail: the bits); an
//                     enabled axis reporting another state is kLeftClosedLoop; no heartbeat for
//                     the heartbeat timeout is kHeartbeatLost.
//   per cycle         begin_cycle() (nothing sent: no SYNC), Get_Encoder_Estimates as the axes
//                     send them, end_collection(), joint_state(), send_torques(): one
//                     Set_Input_Torque per joint, clamped to the joint's motor torque limit.
//   the end           disable(): zero torque; safe_stop(): zero torque, Estop, Set_Axis_State(IDLE),
//                     each twice, one step per call; release(): Set_Axis_State(IDLE). From the
//                     first safe_stop() or release() on, heartbeats are no longer judged: the
//                     Estop's own ESTOP_REQUESTED and IDLE are what was asked for.
//
// Feedback. The axes send their estimates on their own timers, not locked to the host's cycle,
// so in real time staleness is judged by age: end_collection(now) counts a joint as missing when its latest
// estimate is older than max_feedback_age_us (or there is none); in lockstep (estimate_period_us
// == 0), when none came since begin_cycle(), since the plant sends one per step; more than
// feedback_tolerance_cycles misses in a row is kFeedbackLost. feedback_complete() is the lockstep
// test: every joint has an estimate received since begin_cycle().
//
// Duplicate node ids. Over the last kFeedbackWindow cycles (the current one included), a node's
// estimates are counted against what one axis can send in that time, `expected`:
//   lockstep (estimate_period_us == 0): expected = the cycles in the window (one estimate each);
//   real time: expected = the window's elapsed time / estimate_period_us.
// One axis sends at most expected + 1 (the phase of its timer) + 1 (a frame delayed into the
// window) estimates; the bus raises kDuplicateFeedback when count > 1.5 * expected + 2, which such
// an axis cannot reach, while two axes on one id (2 * expected) do once expected exceeds 4, i.e.
// within 5 lockstep cycles. A real-time estimate period longer than a quarter of the window's
// time is too slow for this test to see a duplicate.
#include <array>
#include <cstddef>
#include <cstdint>

#include "minorctl/bus/drive_bus.hpp"
#include "minorctl/bus/fault_latch.hpp"
#include "minorctl/bus/missed_cycles.hpp"
#include "minorctl/can/outbox.hpp"
#include "minorctl/can/transport.hpp"
#include "minorctl/odrive/fault.hpp"
#include "minorctl/odrive/ids.hpp"
#include "minorctl/odrive/messages.hpp"
#include "minorctl/odrive/units.hpp"

namespace minorctl::odrive {

template <typename Scalar>
struct JointConfig {
  // 1..0x3F. Node 0 is refused: the seam's first_silent_node() and DriveFault::node use 0 for
  // "none / the bus itself", and 0 is the id an unconfigured axis answers to.
  std::uint8_t node = 0;
  Gearing<Scalar> gearing{};
  Scalar motor_torque_limit_Nm = 0;  // > 0: Set_Input_Torque is clamped to +-this
};

template <typename Scalar, std::size_t MaxJoints = bus::kMaxJointsPerBus>
struct ODriveBusConfig {
  std::array<JointConfig<Scalar>, MaxJoints> joints{};
  std::size_t joint_count = 0;
  std::uint32_t heartbeat_timeout_us =
      250'000;                                  // 2.5 periods of the 0.6 default heartbeat (100 ms)
  std::uint32_t max_feedback_age_us = 2'000;    // an estimate older than this is missing
  std::uint32_t feedback_tolerance_cycles = 3;  // misses in a row that are still tolerated
  std::uint32_t enabling_timeout_us = 1'000'000;
  std::uint32_t estimate_period_us = 0;  // the axes' encoder message period; 0: lockstep

  constexpr bool add(const JointConfig<Scalar>& j) {
    if (joint_count == MaxJoints) return false;
    joints[joint_count++] = j;
    return true;
  }
};

template <typename Scalar, std::size_t MaxJoints = bus::kMaxJointsPerBus>
class ODriveBus {
  static_assert(MaxJoints >= 1 && MaxJoints <= 32, "the clamp mask has 32 bits");
  static_assert(2 * MaxJoints <= bus::kOutboxCapacity, "start() queues two frames per joint");

 public:
  using Config = ODriveBusConfig<Scalar, MaxJoints>;
  static constexpr std::size_t kFeedbackWindow = 16;  // cycles over which estimates are counted
  static constexpr bus::Protocol kProtocol = bus::Protocol::kODrive;

  struct Joint {
    JointConfig<Scalar> cfg{};
    bool heartbeat_seen = false;
    std::uint32_t last_heartbeat_us = 0;
    Heartbeat heartbeat{};
    bool enabled = false;
    bool estimate_seen = false;
    bool estimate_fresh = false;  // received since begin_cycle()
    std::uint32_t last_estimate_us = 0;
    EncoderEstimates estimate{};
    bool torques_seen = false;
    Torques torques{};  // Get_Torques, where the axis sends it (not needed for control)
    std::uint32_t estimates_this_cycle = 0;
    std::array<std::uint32_t, kFeedbackWindow - 1>
        estimate_counts{};  // the finished cycles, a ring
    std::uint32_t counts_sum = 0;
    bus::MissedCycles missed{};
    std::uint32_t torque_clamps = 0;
    std::uint32_t invalid_torques = 0;  // a joint torque that did not convert: zero was sent
  };

  explicit ODriveBus(const Config& cfg) : cfg_(cfg) {
    count_ = cfg.joint_count <= MaxJoints ? cfg.joint_count : MaxJoints;
    if (cfg.joint_count > MaxJoints || cfg.joint_count == 0) raise(ODriveFault::kBadConfig, 0, 0);
    for (std::size_t i = 0; i < count_; ++i) {
      const JointConfig<Scalar>& j = cfg.joints[i];
      joint_[i].cfg = j;
      const bool limit_ok =
          detail::finite(j.motor_torque_limit_Nm) && j.motor_torque_limit_Nm > Scalar(0);
      bool unique = true;
      for (std::size_t k = 0; k < i; ++k) unique = unique && cfg.joints[k].node != j.node;
      if (j.node == 0 || j.node > kMaxNodeId || validate(j.gearing) != Status::kOk || !limit_ok ||
          !unique) {
        raise(ODriveFault::kBadConfig, j.node, static_cast<std::uint32_t>(i));
      }
    }
  }

  std::size_t size() const { return count_; }
  // The frames this bus reads, into a receive filter (add_masked(id, mask), e.g. the Linux
  // platform's CanIdFilter): every message of each joint's node, whatever its command.
  template <typename Filter>
  bool add_receive_ids(Filter& f) const {
    constexpr std::uint32_t kNodeMask = static_cast<std::uint32_t>(kMaxNodeId) << kCommandBits;
    bool ok = true;
    for (std::size_t i = 0; i < count_; ++i)
      ok = f.add_masked(static_cast<std::uint32_t>(node_of(i)) << kCommandBits, kNodeMask) && ok;
    return ok;
  }
  std::uint8_t node_of(std::size_t i) const { return joint_[i].cfg.node; }
  const Joint& joint(std::size_t i) const { return joint_[i]; }
  const FaultInfo& fault() const { return fault_.own(); }
  bool faulted() const { return fault_.faulted(); }
  std::uint32_t malformed_frames() const { return malformed_; }
  std::uint32_t foreign_frames() const { return foreign_; }
  std::uint32_t bus_warnings() const { return bus_warnings_; }
  std::uint64_t missed_feedback_cycles() const {
    std::uint64_t sum = 0;
    for (std::size_t i = 0; i < count_; ++i) sum += joint_[i].missed.total;
    return sum;
  }

  // --- bring-up -----------------------------------------------------------------------------
  void start(std::uint32_t now_us, bus::BusOutbox& out) {
    started_ = true;
    start_us_ = now_us;
    for (std::size_t i = 0; i < count_; ++i) {
      push(ClearErrors{node_of(i), 0}, out);
      push(SetControllerMode{node_of(i), control_mode::kTorqueControl, input_mode::kPassthrough},
           out);
    }
    poll(now_us, out);
  }
  bus::BringUp bring_up() const {
    if (faulted()) return bus::BringUp::kFailed;
    if (!started_ || first_silent_node() != 0) return bus::BringUp::kWaiting;
    return ready_ ? bus::BringUp::kReady : bus::BringUp::kConfiguring;
  }
  std::uint8_t first_silent_node() const {
    for (std::size_t i = 0; i < count_; ++i) {
      if (!joint_[i].heartbeat_seen) return node_of(i);
    }
    return 0;
  }

  // --- frames, events, time -----------------------------------------------------------------
  void on_frame(const can::Frame& rx, std::uint32_t now_us, bus::BusOutbox& /*out*/) {
    Message m;
    const Status s = decode(rx, m);
    ArbitrationId a;
    if (split_id(rx.id, a) != Status::kOk) {
      ++foreign_;
      return;
    }
    const int i = index_of(a.node);
    if (i < 0 || s == Status::kUnknownCommand ||
        !is_drive_to_host(static_cast<Command>(a.command))) {
      ++foreign_;  // another node, a command we do not use, or another host's command
      return;
    }
    if (s != Status::kOk) {
      ++malformed_;
      return;
    }
    Joint& j = joint_[static_cast<std::size_t>(i)];
    switch (m.command()) {
      case Command::kHeartbeat: on_heartbeat(j, m.heartbeat, now_us); break;
      case Command::kGetEncoderEstimates: on_estimate(j, m.encoder_estimates, now_us); break;
      case Command::kGetTorques:
        j.torques = m.torques;
        j.torques_seen = true;
        break;
      default: break;  // not drive-to-host: filtered above
    }
  }

  void on_bus_event(can::BusEvent e) {
    switch (e) {
      case can::BusEvent::kBusOff: raise(ODriveFault::kBusOff, 0, 0); break;
      case can::BusEvent::kErrorPassive: raise(ODriveFault::kErrorPassive, 0, 0); break;
      case can::BusEvent::kControllerProblem: raise(ODriveFault::kCanController, 0, 0); break;
      default: ++bus_warnings_; break;  // warnings, lost arbitration, no ack: counted, not fatal
    }
  }

  // Time-driven checks: the bring-up and enabling timeouts, the heartbeat timeout.
  void poll(std::uint32_t now_us, bus::BusOutbox& /*out*/) { check_time(now_us); }

  // --- the cycle ----------------------------------------------------------------------------
  void begin_cycle(std::uint32_t now_us, bus::BusOutbox& /*out*/) {
    if (cycles_begun_) {  // the cycle that ends here joins the window
      for (std::size_t i = 0; i < count_; ++i) {
        Joint& j = joint_[i];
        if (counts_filled_ == j.estimate_counts.size())
          j.counts_sum -= j.estimate_counts[counts_next_];
        j.estimate_counts[counts_next_] = j.estimates_this_cycle;
        j.counts_sum += j.estimates_this_cycle;
      }
      cycle_starts_[counts_next_] = cycle_start_us_;
      if (counts_filled_ < cycle_starts_.size()) ++counts_filled_;
      counts_next_ = (counts_next_ + 1) % cycle_starts_.size();
    }
    for (std::size_t i = 0; i < count_; ++i) {
      joint_[i].estimate_fresh = false;
      joint_[i].estimates_this_cycle = 0;
    }
    cycle_start_us_ = now_us;
    cycles_begun_ = true;
  }
  bool feedback_complete() const {
    for (std::size_t i = 0; i < count_; ++i) {
      if (!joint_[i].estimate_fresh) return false;
    }
    return true;
  }
  // Joints whose latest estimate is older than the maximum age (or missing) at now_us.
  std::size_t end_collection(std::uint32_t now_us) {
    check_time(now_us);
    std::size_t missing = 0;
    for (std::size_t i = 0; i < count_; ++i) {
      Joint& j = joint_[i];
      // Lockstep (no estimate period): the estimate of this cycle, as the plant sends one per step;
      // real time: one young enough, whenever it came.
      const bool fresh =
          cfg_.estimate_period_us == 0
              ? j.estimate_fresh
              : j.estimate_seen && static_cast<std::uint32_t>(now_us - j.last_estimate_us) <=
                                       cfg_.max_feedback_age_us;
      if (j.missed.count(fresh, cfg_.feedback_tolerance_cycles) && !stopping_)
        raise(ODriveFault::kFeedbackLost, j.cfg.node, j.missed.in_row);
      if (!fresh) ++missing;
    }
    return missing;
  }
  // Every joint has reported its state once.
  bool state_measured() const {
    for (std::size_t i = 0; i < count_; ++i) {
      if (!joint_[i].estimate_seen) return false;
    }
    return true;
  }
  // The latest estimates in joint units; false while a joint has none or it does not convert.
  template <typename Vector>
  bool joint_state(Vector& q_rad, Vector& dq_radps) const {
    for (std::size_t i = 0; i < count_; ++i) {
      const Joint& j = joint_[i];
      Scalar q = 0;
      Scalar dq = 0;
      if (!j.estimate_seen) return false;
      if (motor_turns_to_joint_rad(static_cast<Scalar>(j.estimate.position_turn), j.cfg.gearing,
                                   q) != Status::kOk)
        return false;
      if (motor_turnps_to_joint_radps(static_cast<Scalar>(j.estimate.velocity_turnps),
                                      j.cfg.gearing, dq) != Status::kOk) {
        return false;
      }
      q_rad[static_cast<int>(i)] = q;
      dq_radps[static_cast<int>(i)] = dq;
    }
    return true;
  }

  // --- enabling -----------------------------------------------------------------------------
  void start_enabling(std::uint32_t now_us, bus::BusOutbox& out) {
    enabling_ = true;
    enabling_start_us_ = now_us;
    for (std::size_t i = 0; i < count_; ++i) {
      joint_[i].enabled = false;
      push(SetControllerMode{node_of(i), control_mode::kTorqueControl, input_mode::kPassthrough},
           out);
      push(SetAxisState{node_of(i), axis_state::kClosedLoopControl}, out);
    }
  }
  bool all_enabled() const {
    for (std::size_t i = 0; i < count_; ++i) {
      if (!joint_[i].enabled) return false;
    }
    return enabling_;
  }

  // One Set_Input_Torque per joint: motor torque = sign * joint torque / gear ratio, clamped to
  // the joint's limit (counted; a bit per clamped joint in the result). A torque that does not
  // convert (NaN) is sent as zero and counted.
  template <typename Vector>
  std::uint32_t send_torques(const Vector& torque_Nm, std::uint32_t now_us, bus::BusOutbox& out) {
    check_time(now_us);
    std::uint32_t clamped = 0;
    for (std::size_t i = 0; i < count_; ++i) {
      Joint& j = joint_[i];
      Scalar motor = 0;
      if (joint_Nm_to_motor_Nm(static_cast<Scalar>(torque_Nm[static_cast<int>(i)]), j.cfg.gearing,
                               motor) != Status::kOk) {
        motor = 0;
        ++j.invalid_torques;
      }
      const Scalar limit = j.cfg.motor_torque_limit_Nm;
      if (motor > limit || motor < -limit) {
        motor = motor > limit ? limit : -limit;
        clamped |= 1u << i;
        ++j.torque_clamps;
      }
      push(SetInputTorque{j.cfg.node, static_cast<float>(motor)}, out);
    }
    return clamped;
  }

  // --- the end ------------------------------------------------------------------------------
  // Zero torque; the axes stay in closed loop, holding nothing.
  void disable(std::uint32_t /*now_us*/, bus::BusOutbox& out) { zero_torques(out); }
  // Zero torque, Estop, Set_Axis_State(IDLE), each twice so that one lost frame does not leave
  // an axis powered; one step per call (the caller flushes between).
  bool safe_stop(std::uint32_t /*now_us*/, bus::BusOutbox& out) {
    stopping_ = true;
    if (safe_stop_step_ < 6) {
      switch (safe_stop_step_ / 2) {
        case 0: zero_torques(out); break;
        case 1:
          for (std::size_t i = 0; i < count_; ++i) push(Estop{node_of(i)}, out);
          break;
        default:
          for (std::size_t i = 0; i < count_; ++i)
            push(SetAxisState{node_of(i), axis_state::kIdle}, out);
          break;
      }
      ++safe_stop_step_;
    }
    return safe_stop_step_ >= 6;
  }
  void release(std::uint32_t /*now_us*/, bus::BusOutbox& out) {
    stopping_ = true;
    for (std::size_t i = 0; i < count_; ++i) push(SetAxisState{node_of(i), axis_state::kIdle}, out);
  }

  // --- faults -------------------------------------------------------------------------------
  bus::DriveFault drive_fault() const { return fault_.drive_fault(); }
  // A controller-side fault through the seam: reported as it was raised (the first one stays).
  void raise(const bus::DriveFault& f) {
    (void)fault_.latch(f, FaultInfo{ODriveFault::kController, f.node, f.detail});
  }
  void raise(ODriveFault f, std::uint8_t node, std::uint32_t detail) {
    (void)fault_.latch(FaultInfo{f, node, detail});
  }

 private:
  template <typename Msg>
  static void push(const Msg& m, bus::BusOutbox& out) {
    can::Frame f;
    if (encode(m, f) == Status::kOk) out.push(f);
  }
  void zero_torques(bus::BusOutbox& out) {
    for (std::size_t i = 0; i < count_; ++i) push(SetInputTorque{node_of(i), 0.0f}, out);
  }
  int index_of(std::uint8_t node) const {
    for (std::size_t i = 0; i < count_; ++i) {
      if (joint_[i].cfg.node == node) return static_cast<int>(i);
    }
    return -1;
  }

  void on_heartbeat(Joint& j, const Heartbeat& hb, std::uint32_t now_us) {
    j.heartbeat = hb;
    j.heartbeat_seen = true;
    j.last_heartbeat_us = now_us;
    if (stopping_) return;
    if (hb.axis_error != axis_error::kNone) {
      if (ready_) raise(ODriveFault::kAxisError, j.cfg.node, hb.axis_error);
      return;  // during bring-up the Clear_Errors gets until the heartbeat timeout (check_time)
    }
    if (enabling_) {
      if (hb.axis_state == axis_state::kClosedLoopControl) {
        j.enabled = true;
      } else if (j.enabled) {
        raise(ODriveFault::kLeftClosedLoop, j.cfg.node, hb.axis_state);
      }
    }
    if (!ready_ && started_) {
      bool clean = true;
      for (std::size_t i = 0; i < count_; ++i) {
        clean = clean && joint_[i].heartbeat_seen &&
                joint_[i].heartbeat.axis_error == axis_error::kNone;
      }
      ready_ = clean;
    }
  }

  void on_estimate(Joint& j, const EncoderEstimates& e, std::uint32_t now_us) {
    j.estimate = e;
    j.estimate_seen = true;
    j.estimate_fresh = true;
    j.last_estimate_us = now_us;
    if (!cycles_begun_) return;
    ++j.estimates_this_cycle;
    const std::uint64_t count = std::uint64_t{j.counts_sum} + j.estimates_this_cycle;
    bool duplicate = false;
    if (cfg_.estimate_period_us == 0) {
      const std::uint64_t cycles = counts_filled_ + 1u;
      duplicate = 2 * count > 4 + 3 * cycles;
    } else {
      const std::uint32_t oldest = counts_filled_ == 0 ? cycle_start_us_
                                   : counts_filled_ == cycle_starts_.size()
                                       ? cycle_starts_[counts_next_]
                                       : cycle_starts_[0];
      const std::uint64_t elapsed = static_cast<std::uint32_t>(now_us - oldest);
      const std::uint64_t period = cfg_.estimate_period_us;
      duplicate = 2 * count * period > 4 * period + 3 * elapsed;
    }
    if (duplicate && !stopping_)
      raise(ODriveFault::kDuplicateFeedback, j.cfg.node, static_cast<std::uint32_t>(count));
  }

  void check_time(std::uint32_t now_us) {
    if (!started_ || stopping_ || faulted()) return;
    const std::uint32_t since_start = now_us - start_us_;
    for (std::size_t i = 0; i < count_; ++i) {
      const Joint& j = joint_[i];
      if (!j.heartbeat_seen) {
        if (since_start > cfg_.heartbeat_timeout_us)
          raise(ODriveFault::kNoHeartbeat, j.cfg.node, since_start);  // detail: us waited
        continue;
      }
      if (!ready_ && j.heartbeat.axis_error != axis_error::kNone &&
          since_start > cfg_.heartbeat_timeout_us) {
        raise(ODriveFault::kAxisError, j.cfg.node, j.heartbeat.axis_error);
      }
      const std::uint32_t silent = now_us - j.last_heartbeat_us;
      if (silent > cfg_.heartbeat_timeout_us)
        raise(ODriveFault::kHeartbeatLost, j.cfg.node, silent);
      if (enabling_ && !j.enabled &&
          static_cast<std::uint32_t>(now_us - enabling_start_us_) > cfg_.enabling_timeout_us) {
        raise(ODriveFault::kEnableTimeout, j.cfg.node, j.heartbeat.axis_state);
      }
    }
  }

  Config cfg_;
  std::size_t count_ = 0;
  std::array<Joint, MaxJoints> joint_{};
  bus::FaultLatch<FaultInfo> fault_;
  std::uint32_t malformed_ = 0;
  std::uint32_t foreign_ = 0;
  std::uint32_t bus_warnings_ = 0;
  bool started_ = false, ready_ = false, enabling_ = false, stopping_ = false,
       cycles_begun_ = false;
  std::uint32_t start_us_ = 0;
  std::uint32_t enabling_start_us_ = 0;
  std::uint32_t cycle_start_us_ = 0;
  std::array<std::uint32_t, kFeedbackWindow - 1>
      cycle_starts_{};  // of the finished cycles, a ring beside the counts
  std::size_t counts_filled_ = 0;
  std::size_t counts_next_ = 0;
  std::uint8_t safe_stop_step_ = 0;
};

}  // namespace minorctl::odrive
