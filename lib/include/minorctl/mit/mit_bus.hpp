#pragma once
// The controller's side of MIT-mode motors on one bus (bus::DriveBus). No clock, no transport:
// the caller feeds received frames and the time (free-running u32 microseconds, wrap-safe) and
// sends what lands in the outbox.
//
// The life of the bus:
//   start()           a zero command to every motor (p = v = kp = kd = t = 0: the firmware keeps
//                     the last command and applies it on entering motor mode), repeated every
//                     retry_period_us until each motor has answered (the Katz firmware answers in
//                     rest mode); answer_timeout_us without an answer: kNoAnswer naming the motor.
//                     With motors_answer_in_rest_mode = false the bus is ready once the zero
//                     commands are queued and the answer is awaited in enabling instead.
//   start_enabling()  enter motor mode (FF..FC) to every motor; a motor is enabled once a reply
//                     came after it (the reply does not say the mode: the best MIT offers).
//                     answer_timeout_us without one: kNoAnswer.
//   per cycle         one command per joint, torque only (kp, kd from the configuration, default
//                     0), clamped to +-t_max; the feedback is each motor's reply.
//   disable()         a zero command; safe_stop() zero commands then exit motor mode (FF..FD),
//                     each twice, one step per call; release() exit motor mode once more (so the
//                     wire of a safe stop shows zero x2, then exit x3).
//
// Which frame a reply answers: MIT mode has no sequence number, so the bus counts (bus::ReplyMatch).
// A motor answers every frame once, in order (the Katz firmware answers in its CAN interrupt,
// before acting), so a reply to a frame older than the one awaited (a bring-up zero command
// answered after its retry) is stale: never a state, never the motor-mode acknowledgement. A
// cycle's feedback is the reply to the last frame sent before begin_cycle(). docs/protocol.md,
// "Which cycle a reply answers", says what is assumed and what is tolerated.
// Joint = sign * motor / gear_ratio for position and velocity; motor torque = sign * joint / ratio.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "minorctl/bus/drive_bus.hpp"
#include "minorctl/bus/drive_fault.hpp"
#include "minorctl/bus/fault_latch.hpp"
#include "minorctl/bus/missed_cycles.hpp"
#include "minorctl/bus/reply_match.hpp"
#include "minorctl/can/frame.hpp"
#include "minorctl/can/transport.hpp"
#include "minorctl/mit/codec.hpp"
#include "minorctl/mit/fault.hpp"
#include "minorctl/mit/gearing.hpp"

namespace minorctl::mit {

struct JointConfig {
  std::uint8_t motor_id = 1;
  Ranges ranges = kAk80_9;
  float gear_ratio = 1.0f;       // an extra reduction after the motor's output; > 0
  std::int8_t sign = 1;          // +1 or -1
  float kp_Nm_per_rad = 0.0f;    // sent with p_des = 0: leave 0 unless a spring to zero is wanted
  float kd_Nm_s_per_rad = 0.0f;  // damping to v_des = 0
};

struct MitBusConfig {
  std::uint32_t master_id = kDefaultMasterId;  // where the motors reply (their CAN_MASTER)
  std::uint32_t answer_timeout_us = 200'000;   // bring-up and enabling
  std::uint32_t retry_period_us = 20'000;      // the zero command again while a motor is silent
  bool motors_answer_in_rest_mode =
      true;  // Katz firmware: yes; a CubeMars silent until MIT mode: no
  // A joint whose reply is missing from more than this many consecutive cycles is lost
  // (kFeedbackLost, detail: the cycles missed); until then its last values stand.
  std::uint32_t feedback_tolerance_cycles = 2;
  // Replies beyond the frames sent to a motor (after the late replies are taken for their
  // write-offs), summed over kFeedbackWindow cycles, that make it a duplicate: two motors on one
  // id, or a motor that answers a frame twice.
  std::uint8_t duplicate_feedback_frames = 3;
};

template <typename Scalar, std::size_t MaxJoints = bus::kMaxJointsPerBus>
class MitBus {
  static_assert(MaxJoints >= 1 && MaxJoints <= bus::kOutboxCapacity && MaxJoints <= 32,
                "a cycle's commands must fit the outbox and the clamp mask");

 public:
  static constexpr bus::Protocol kProtocol = bus::Protocol::kMit;
  static constexpr std::size_t kFeedbackWindow =
      bus::ReplyMatch::kWindow;  // cycles over which surplus replies are summed

  struct Joint {
    JointConfig cfg{};
    bool answered = false;  // a reply in bring-up (or any time)
    bool enable_sent = false;
    bool enabled = false;  // the reply to enter motor mode came
    bool seen = false;     // a state to report
    Reply reply{};
    bus::ReplyMatch match{};  // which frame each reply answers
    bus::MissedCycles missed{};
    std::uint32_t torque_clamps = 0;
    std::uint32_t replies = 0;
  };

  MitBus(std::span<const JointConfig> joints, const MitBusConfig& cfg) : cfg_(cfg) {
    if (joints.size() > MaxJoints || joints.empty()) {
      set_fault(MitFault::kBadConfig, 0, static_cast<std::uint32_t>(joints.size()));
      return;
    }
    count_ = joints.size();
    for (std::size_t i = 0; i < count_; ++i) {
      const JointConfig& j = joints[i];
      joint_[i].cfg = j;
      bool ok = validate(j.ranges) == Status::kOk && valid_motor_id(j.motor_id) &&
                j.gear_ratio > 0.0f && j.gear_ratio <= 1e6f && (j.sign == 1 || j.sign == -1) &&
                j.kp_Nm_per_rad >= kKpMin && j.kp_Nm_per_rad <= j.ranges.kp_max_Nm_per_rad &&
                j.kd_Nm_s_per_rad >= kKdMin && j.kd_Nm_s_per_rad <= j.ranges.kd_max_Nm_s_per_rad;
      for (std::size_t k = 0; k < i; ++k) ok = ok && joints[k].motor_id != j.motor_id;
      if (!ok) set_fault(MitFault::kBadConfig, j.motor_id, static_cast<std::uint32_t>(i));
    }
    // Replies on a motor's command id would be taken for commands by that motor.
    bool master_ok = cfg_.master_id <= can::kMaxStandardId;
    for (std::size_t i = 0; i < count_; ++i)
      master_ok = master_ok && joint_[i].cfg.motor_id != cfg_.master_id;
    if (!master_ok) set_fault(MitFault::kBadConfig, 0, cfg_.master_id);
  }

  std::size_t size() const { return count_; }
  std::uint8_t node_of(std::size_t i) const { return joint_[i].cfg.motor_id; }
  // The frames this bus reads, into a receive filter (add_masked(id, mask), e.g. the Linux
  // platform's CanIdFilter): every reply comes to the master id, the motor id in byte 0.
  template <typename Filter>
  bool add_receive_ids(Filter& f) const {
    return f.add_masked(cfg_.master_id, can::kMaxStandardId);
  }
  const Joint& joint(std::size_t i) const { return joint_[i]; }

  // --- bring-up -----------------------------------------------------------------------------
  void start(std::uint32_t now_us, bus::BusOutbox& out) {
    if (faulted()) return;
    started_ = true;
    start_us_ = now_us;
    last_retry_us_ = now_us;
    send_zero(now_us, out, false);
  }
  bus::BringUp bring_up() const {
    if (faulted()) return bus::BringUp::kFailed;
    if (!started_) return bus::BringUp::kWaiting;
    if (!cfg_.motors_answer_in_rest_mode) return bus::BringUp::kReady;
    return first_silent_node() == 0 ? bus::BringUp::kReady : bus::BringUp::kWaiting;
  }
  // The first motor that has not answered yet (in bring-up, or in enabling once it has begun), or 0.
  std::uint8_t first_silent_node() const {
    for (std::size_t i = 0; i < count_; ++i) {
      const Joint& j = joint_[i];
      if (enabling_ ? !j.enabled : (cfg_.motors_answer_in_rest_mode && !j.answered))
        return j.cfg.motor_id;
    }
    return 0;
  }

  // --- frames -------------------------------------------------------------------------------
  void on_frame(const can::Frame& rx, std::uint32_t /*now_us*/, bus::BusOutbox& /*out*/) {
    RawReply raw{};
    const Status s = decode_reply_raw(rx, cfg_.master_id, raw);
    if (s == Status::kWrongId && rx.id != cfg_.master_id) {
      ++foreign_;  // our commands seen from another master, other protocols
      return;
    }
    if (s != Status::kOk) {
      ++malformed_;
      return;
    }
    Joint* jp = nullptr;
    for (std::size_t i = 0; i < count_; ++i) {
      if (joint_[i].cfg.motor_id == raw.motor_id) jp = &joint_[i];
    }
    if (jp == nullptr) {
      ++foreign_;  // a motor of another bus configuration
      return;
    }
    Joint& j = *jp;
    j.answered = true;
    ++j.replies;
    if (raw.format == ReplyFormat::kCubeMars && raw.byte7 != 0)
      set_fault(MitFault::kMotorError, j.cfg.motor_id, raw.byte7);
    const bus::ReplyMatch::Reply r = j.match.on_reply();
    const int surplus = j.match.surplus_in_window();
    if (cycle_open_ && surplus >= cfg_.duplicate_feedback_frames)
      set_fault(MitFault::kDuplicateFeedback, j.cfg.motor_id, static_cast<std::uint32_t>(surplus));
    if (r == bus::ReplyMatch::Reply::kStale) return;  // answers an older frame than the awaited one
    j.reply = to_reply(raw, j.cfg.ranges);
    j.seen = true;
    if (j.enable_sent && j.match.answered_awaited()) j.enabled = true;
  }

  void on_bus_event(can::BusEvent e) {
    switch (e) {
      case can::BusEvent::kBusOff: set_fault(MitFault::kBusOff, 0, 0); break;
      case can::BusEvent::kErrorPassive: set_fault(MitFault::kErrorPassive, 0, 0); break;
      case can::BusEvent::kControllerProblem: set_fault(MitFault::kController, 0, 0); break;
      default: ++bus_warnings_; break;
    }
  }
  std::uint32_t bus_warnings() const { return bus_warnings_; }

  // Retries of the zero command in bring-up; the answer timeouts.
  void poll(std::uint32_t now_us, bus::BusOutbox& out) {
    if (!started_ || faulted()) return;
    if (enabling_) {
      if (!all_enabled() &&
          static_cast<std::uint32_t>(now_us - enable_us_) > cfg_.answer_timeout_us) {
        set_fault(MitFault::kNoAnswer, first_silent_node(),
                  static_cast<std::uint32_t>(now_us - enable_us_));
      }
      return;
    }
    if (bring_up() != bus::BringUp::kWaiting) return;
    if (static_cast<std::uint32_t>(now_us - start_us_) > cfg_.answer_timeout_us) {
      set_fault(MitFault::kNoAnswer, first_silent_node(),
                static_cast<std::uint32_t>(now_us - start_us_));
      return;
    }
    if (static_cast<std::uint32_t>(now_us - last_retry_us_) >= cfg_.retry_period_us) {
      last_retry_us_ = now_us;
      send_zero(now_us, out, true);
    }
  }

  // --- the cycle ------------------------------------------------------------------------------
  void begin_cycle(std::uint32_t now_us, bus::BusOutbox& out) {
    poll(now_us, out);
    for (std::size_t i = 0; i < count_; ++i) joint_[i].match.begin_cycle();
    cycle_open_ = true;
  }
  bool feedback_complete() const {
    for (std::size_t i = 0; i < count_; ++i) {
      if (!joint_[i].match.fresh()) return false;
    }
    return true;
  }
  std::size_t end_collection(std::uint32_t /*now_us*/) {
    std::size_t missing = 0;
    for (std::size_t i = 0; i < count_; ++i) {
      Joint& j = joint_[i];
      // Not enabled yet: enabling's own timeout judges it, and a write-off would pass a stale reply
      // for the motor-mode acknowledgement.
      const bool fed = j.match.end_collection(j.enabled);
      // A motor not yet enabled is the enabling's answer timeout's (kNoAnswer), not lost.
      if (j.missed.count(fed, cfg_.feedback_tolerance_cycles) && j.enabled)
        set_fault(MitFault::kFeedbackLost, j.cfg.motor_id, j.missed.in_row);
      if (!fed) ++missing;
    }
    return missing;
  }
  std::uint64_t missed_feedback_cycles() const {
    std::uint64_t sum = 0;
    for (std::size_t i = 0; i < count_; ++i) sum += joint_[i].missed.total;
    return sum;
  }

  // Every joint has reported its state once.
  bool state_measured() const {
    for (std::size_t i = 0; i < count_; ++i) {
      if (!joint_[i].seen) return false;
    }
    return true;
  }
  // Joint positions and velocities from the latest replies; false while a joint has none.
  template <typename Vector>
  bool joint_state(Vector& q_rad, Vector& dq_radps) const {
    if (!state_measured()) return false;
    for (std::size_t i = 0; i < count_; ++i) {
      const Joint& j = joint_[i];
      q_rad[static_cast<int>(i)] =
          motor_to_joint(static_cast<Scalar>(j.reply.p_rad), j.cfg.gear_ratio, j.cfg.sign);
      dq_radps[static_cast<int>(i)] =
          motor_to_joint(static_cast<Scalar>(j.reply.v_radps), j.cfg.gear_ratio, j.cfg.sign);
    }
    return true;
  }

  void start_enabling(std::uint32_t now_us, bus::BusOutbox& out) {
    if (faulted()) return;
    enabling_ = true;
    enable_us_ = now_us;
    for (std::size_t i = 0; i < count_; ++i) {
      Joint& j = joint_[i];
      // A motor silent in rest mode never answers its zero commands; one that answers may still
      // owe replies to them (a late first reply and its retry), which must not pass for this one's.
      if (!cfg_.motors_answer_in_rest_mode) j.match.forget_unanswered();
      j.enabled = false;
      j.enable_sent = true;
      push_special(j, Special::kEnterMotorMode, out);
      j.match.await_last();
    }
  }
  bool all_enabled() const {
    if (!enabling_) return false;
    for (std::size_t i = 0; i < count_; ++i) {
      if (!joint_[i].enabled) return false;
    }
    return true;
  }

  // One command per joint; a torque beyond +-t_max (motor side) is clamped and counted, its bit
  // set in the result; NaN or infinity is sent as zero torque.
  template <typename Vector>
  std::uint32_t send_torques(const Vector& torque_Nm, std::uint32_t /*now_us*/,
                             bus::BusOutbox& out) {
    std::uint32_t clamped = 0;
    for (std::size_t i = 0; i < count_; ++i) {
      Joint& j = joint_[i];
      const Scalar tau = torque_Nm[static_cast<int>(i)];
      Scalar t_motor = joint_torque_to_motor(tau, j.cfg.gear_ratio, j.cfg.sign);
      if (!(t_motor - t_motor == Scalar(0))) t_motor = Scalar(0);
      const Scalar t_max = static_cast<Scalar>(j.cfg.ranges.t_max_Nm);
      if (t_motor > t_max || t_motor < -t_max) {
        t_motor = t_motor > t_max ? t_max : -t_max;
        clamped |= 1u << i;
        ++j.torque_clamps;
      }
      push_command(j,
                   Command{0.0f, 0.0f, j.cfg.kp_Nm_per_rad, j.cfg.kd_Nm_s_per_rad,
                           static_cast<float>(t_motor)},
                   out);
    }
    return clamped;
  }

  // --- the end --------------------------------------------------------------------------------
  void disable(std::uint32_t now_us, bus::BusOutbox& out) { send_zero(now_us, out, false); }
  bool safe_stop(std::uint32_t now_us, bus::BusOutbox& out) {
    if (safe_stop_step_ < 2) {
      send_zero(now_us, out, false);
    } else if (safe_stop_step_ < 4) {
      for (std::size_t i = 0; i < count_; ++i)
        push_special(joint_[i], Special::kExitMotorMode, out);
    }
    if (safe_stop_step_ < 4) ++safe_stop_step_;
    return safe_stop_step_ >= 4;
  }
  void release(std::uint32_t /*now_us*/, bus::BusOutbox& out) {
    for (std::size_t i = 0; i < count_; ++i) push_special(joint_[i], Special::kExitMotorMode, out);
  }

  // --- faults and counters --------------------------------------------------------------------
  MitFault fault() const { return fault_.own().fault; }  // kNone after a fault of the seam's
  bool faulted() const { return fault_.faulted(); }
  bus::DriveFault drive_fault() const { return fault_.drive_fault(); }
  void raise(const bus::DriveFault& f) { (void)fault_.latch(f, FaultInfo{}); }
  // Over every joint: replies to a frame older than the awaited one (dropped), and replies that came
  // after their cycle had written them off.
  std::uint32_t stale_replies() const { return sum(&bus::ReplyMatch::stale_replies); }
  std::uint32_t late_replies() const { return sum(&bus::ReplyMatch::late_replies); }
  std::uint32_t malformed_frames() const { return malformed_; }
  std::uint32_t foreign_frames() const { return foreign_; }

 private:
  void set_fault(MitFault f, std::uint8_t node, std::uint32_t detail) {
    (void)fault_.latch(FaultInfo{f, node, detail});
  }
  std::uint32_t sum(std::uint32_t (bus::ReplyMatch::*counter)() const) const {
    std::uint32_t n = 0;
    for (std::size_t i = 0; i < count_; ++i) n += (joint_[i].match.*counter)();
    return n;
  }
  void push_command(Joint& j, const Command& c, bus::BusOutbox& out) {
    can::Frame f;
    if (encode_command(j.cfg.motor_id, c, j.cfg.ranges, f) != Status::kOk) {
      (void)encode_command(j.cfg.motor_id, Command{}, j.cfg.ranges,
                           f);  // not reachable with a valid config
    }
    if (out.push(f)) j.match.on_request();
  }
  void push_special(Joint& j, Special s, bus::BusOutbox& out) {
    can::Frame f;
    (void)encode_special(j.cfg.motor_id, s, f);
    if (out.push(f)) j.match.on_request();
  }
  // The zero command; only_silent: to the motors that have not answered yet.
  void send_zero(std::uint32_t /*now_us*/, bus::BusOutbox& out, bool only_silent) {
    for (std::size_t i = 0; i < count_; ++i) {
      if (only_silent && joint_[i].answered) continue;
      push_command(joint_[i], Command{}, out);
    }
  }

  MitBusConfig cfg_;
  std::array<Joint, MaxJoints> joint_{};
  std::size_t count_ = 0;
  bus::FaultLatch<FaultInfo> fault_;
  std::uint32_t malformed_ = 0, foreign_ = 0, bus_warnings_ = 0;
  bool started_ = false, enabling_ = false, cycle_open_ = false;
  std::uint32_t start_us_ = 0, last_retry_us_ = 0, enable_us_ = 0;
  std::uint8_t safe_stop_step_ = 0;
};

}  // namespace minorctl::mit
