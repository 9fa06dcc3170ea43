#pragma once
// One CiA 402 servo drive in cyclic synchronous torque mode, as seen from the bus: NMT slave with
// boot-up and heartbeat producer, SDO server, the drive state machine, RPDO1 in, TPDO1/TPDO2 out,
// EMCY, and the RPDO timeout. It holds no physics: the plant gives it the joint state for TPDO1
// and takes from it the torque to apply and whether the brake holds the joint.
// Timing is the caller's: times are a free-running microsecond clock (u32, wrap-safe).
// docs/protocol.md is the contract this follows.
#include <cstddef>
#include <cstdint>

#include "minorctl/bus/rx_verdict.hpp"
#include "minorctl/can/outbox.hpp"
#include "minorctl/canopen/canopen.hpp"

namespace minorctl::canopen {

struct SimulatedDriveConfig {
  std::uint8_t node = 1;
  std::uint32_t rated_torque_mNm = 200'000;                               // 0x6076
  std::uint32_t encoder_increments = canopen::kDefaultEncoderIncrements;  // 0x608F:01
  std::uint32_t motor_revolutions = canopen::kDefaultMotorRevolutions;    // 0x608F:02
  std::uint16_t heartbeat_ms = 100;        // 0x1017 default; the controller may rewrite it
  std::uint32_t rpdo_timeout_us = 20'000;  // no RPDO1 for this long in operation enabled: fault
};

class SimulatedDrive {
 public:
  using Od = canopen::FixedObjectDictionary<24>;

  SimulatedDrive() : SimulatedDrive(SimulatedDriveConfig{}) {}
  explicit SimulatedDrive(const SimulatedDriveConfig& cfg) : cfg_(cfg) { init_objects(); }

  const SimulatedDriveConfig& config() const { return cfg_; }
  std::uint8_t node() const { return cfg_.node; }

  // Power on or NMT reset: objects to defaults, boot-up message, pre-operational.
  template <std::size_t N>
  void boot(std::uint32_t now_us, can::Outbox<N>& out) {
    init_objects();
    drive_ = canopen::Cia402Drive{};
    drive_.self_test_complete();
    drive_.set_flags(canopen::statusword::kVoltageEnabled | canopen::statusword::kRemote);
    nmt_ = canopen::NmtState::kPreOperational;
    last_heartbeat_us_ = now_us;
    pending_valid_ = false;
    applied_permille_ = 0;
    sync_statusword();
    can::Frame f;
    (void)canopen::encode_heartbeat(canopen::boot_up(cfg_.node), f);
    out.push(f);
  }

  // Every received frame. Synchronous RPDO1s are stored; latch() applies them.
  template <std::size_t N>
  bus::RxVerdict on_frame(const can::Frame& rx, std::uint32_t now_us, can::Outbox<N>& out) {
    using canopen::FunctionCode;
    const std::uint32_t id = rx.id;
    if (id == static_cast<std::uint32_t>(FunctionCode::kNmt)) {
      canopen::NmtMessage m;
      if (canopen::decode_nmt(rx, m) != canopen::Status::kOk)
        return count(bus::RxVerdict::kMalformed);
      if (!canopen::nmt_addresses(m, cfg_.node)) return bus::RxVerdict::kNotForMe;
      on_nmt(m.command, now_us, out);
      return bus::RxVerdict::kUsed;
    }
    if (id == static_cast<std::uint32_t>(FunctionCode::kSdoRx) + cfg_.node) {
      can::Frame tx;
      const canopen::SdoServeResult r = canopen::sdo_serve(cfg_.node, rx, od_, tx);
      if (r.status != canopen::Status::kOk) count(bus::RxVerdict::kMalformed);
      if (r.send) out.push(tx);
      after_sdo(now_us, out);
      return r.status == canopen::Status::kOk ? bus::RxVerdict::kUsed : bus::RxVerdict::kMalformed;
    }
    if (id == static_cast<std::uint32_t>(FunctionCode::kRpdo1) + cfg_.node) {
      canopen::Rpdo1 p;
      if (canopen::decode_rpdo1(rx, p) != canopen::Status::kOk)
        return count(bus::RxVerdict::kMalformed);
      if (nmt_ != canopen::NmtState::kOperational) return count(bus::RxVerdict::kUnexpected);
      pending_ = p;
      pending_valid_ = true;
      last_rpdo_us_ = now_us;
      return bus::RxVerdict::kUsed;
    }
    if (id == static_cast<std::uint32_t>(FunctionCode::kSync)) {
      canopen::Sync s;
      if (canopen::decode_sync(rx, s) != canopen::Status::kOk)
        return count(bus::RxVerdict::kMalformed);
      return bus::RxVerdict::kUsed;  // the plant acts on SYNC (latch, TPDO1): it calls those itself
    }
    return bus::RxVerdict::kNotForMe;
  }

  // Applies the last received RPDO1 (controlword, then target torque): at SYNC in real time, as
  // a synchronous RPDO takes effect at the next SYNC; on arrival in lockstep.
  template <std::size_t N>
  void latch(can::Outbox<N>& out) {
    if (!pending_valid_) return;
    pending_valid_ = false;
    drive_.on_controlword(pending_.controlword);
    (void)od_.set(canopen::object::kControlword, 0, pending_.controlword);
    last_sdo_controlword_ =
        pending_.controlword;  // else the next SDO of any object passes for a 0x6040 write
    (void)od_.set(canopen::object::kTargetTorque, 0,
                  static_cast<std::uint16_t>(pending_.target_torque_permille));
    applied_permille_ = pending_.target_torque_permille;
    status_changed(out);
  }

  // TPDO1 with the joint state at this SYNC (operational only).
  template <std::size_t N>
  void send_tpdo1(std::int32_t position_inc, std::int32_t velocity_inc_per_s, can::Outbox<N>& out) {
    (void)od_.set(canopen::object::kPositionActual, 0, static_cast<std::uint32_t>(position_inc));
    (void)od_.set(canopen::object::kVelocityActual, 0,
                  static_cast<std::uint32_t>(velocity_inc_per_s));
    if (nmt_ != canopen::NmtState::kOperational) return;
    can::Frame f;
    if (canopen::encode_tpdo1(canopen::Tpdo1{cfg_.node, position_inc, velocity_inc_per_s}, f) ==
        canopen::Status::kOk) {
      out.push(f);
    }
  }

  // Time-driven duties: heartbeat, and the RPDO timeout in operation enabled (fault, EMCY 0x8250,
  // zero torque, brake).
  template <std::size_t N>
  void tick(std::uint32_t now_us, can::Outbox<N>& out) {
    std::uint32_t hb_ms = 0;
    (void)od_.get(canopen::object::kProducerHeartbeatTime, 0, hb_ms);
    if (hb_ms != 0 && static_cast<std::uint32_t>(now_us - last_heartbeat_us_) >= hb_ms * 1000u) {
      last_heartbeat_us_ = now_us;
      can::Frame f;
      (void)canopen::encode_heartbeat(canopen::Heartbeat{cfg_.node, nmt_}, f);
      out.push(f);
    }
    if (drive_.state() == canopen::DriveState::kOperationEnabled &&
        static_cast<std::uint32_t>(now_us - last_rpdo_us_) >= cfg_.rpdo_timeout_us) {
      fault(canopen::emcy_code::kRpdoTimeout, canopen::error_register::kCommunication, out);
    }
  }

  // A drive fault: fault reaction, fault state, EMCY, zero torque.
  template <std::size_t N>
  void fault(std::uint16_t emcy_code, std::uint8_t error_register, can::Outbox<N>& out) {
    drive_.fault();
    drive_.fault_reaction_complete();
    last_fault_code_ = emcy_code;
    applied_permille_ = 0;
    pending_valid_ = false;
    can::Frame f;
    (void)canopen::encode_emcy(canopen::Emcy{cfg_.node, emcy_code, error_register, {}}, f);
    out.push(f);
    ++faults_;
    status_changed(out);
  }

  // What the power stage applies: the target torque in operation enabled and CST mode, else zero.
  bool torque_enabled() const {
    std::uint32_t mode = 0;
    (void)od_.get(canopen::object::kModesOfOperationDisplay, 0, mode);
    return drive_.torque_enabled() &&
           static_cast<std::int8_t>(mode) == canopen::object::kModeCyclicSynchronousTorque;
  }
  std::int16_t applied_torque_permille() const {
    return torque_enabled() ? applied_permille_ : std::int16_t{0};
  }
  // The brake holds the joint whenever the power stage is off.
  bool brake_engaged() const { return !drive_.torque_enabled(); }

  canopen::DriveState state() const { return drive_.state(); }
  canopen::NmtState nmt_state() const { return nmt_; }
  std::uint16_t statusword() const { return drive_.statusword(); }
  bool has_pending_rpdo() const { return pending_valid_; }
  std::uint32_t malformed_frames() const { return malformed_; }
  std::uint32_t unexpected_frames() const { return unexpected_; }
  std::uint32_t faults() const { return faults_; }
  // The EMCY code of the latest fault (0: none yet), so that a plant can say why a drive stopped.
  std::uint16_t last_fault_code() const { return last_fault_code_; }
  const Od& objects() const { return od_; }

 private:
  bus::RxVerdict count(bus::RxVerdict v) {
    if (v == bus::RxVerdict::kMalformed) ++malformed_;
    if (v == bus::RxVerdict::kUnexpected) ++unexpected_;
    return v;
  }

  template <std::size_t N>
  void on_nmt(canopen::NmtCommand cmd, std::uint32_t now_us, can::Outbox<N>& out) {
    if (cmd == canopen::NmtCommand::kResetNode || cmd == canopen::NmtCommand::kResetCommunication) {
      boot(now_us, out);
      return;
    }
    const canopen::NmtState before = nmt_;
    nmt_ = canopen::nmt_next_state(nmt_, cmd);
    if (nmt_ == canopen::NmtState::kOperational && before != canopen::NmtState::kOperational) {
      last_rpdo_us_ = now_us;
      send_tpdo2(out);  // once after NMT start
    }
  }

  template <std::size_t N>
  void after_sdo(std::uint32_t now_us, can::Outbox<N>& out) {
    std::uint32_t mode = 0;
    (void)od_.get(canopen::object::kModesOfOperation, 0, mode);
    (void)od_.set(canopen::object::kModesOfOperationDisplay, 0, mode);
    std::uint32_t cw = 0;
    (void)od_.get(canopen::object::kControlword, 0, cw);
    if (cw != last_sdo_controlword_) {
      last_sdo_controlword_ = cw;
      drive_.on_controlword(static_cast<std::uint16_t>(cw));
      last_rpdo_us_ = now_us;
      status_changed(out);
    }
  }

  template <std::size_t N>
  void status_changed(can::Outbox<N>& out) {
    if (drive_.statusword() == last_sent_statusword_ && tpdo2_sent_) return;
    sync_statusword();
    send_tpdo2(out);
  }

  template <std::size_t N>
  void send_tpdo2(can::Outbox<N>& out) {
    sync_statusword();
    if (nmt_ != canopen::NmtState::kOperational) return;
    can::Frame f;
    if (canopen::encode_tpdo2(
            canopen::Tpdo2{cfg_.node, drive_.statusword(), applied_torque_permille()}, f) ==
        canopen::Status::kOk) {
      out.push(f);
      last_sent_statusword_ = drive_.statusword();
      tpdo2_sent_ = true;
    }
  }

  void sync_statusword() {
    (void)od_.set(canopen::object::kStatusword, 0, drive_.statusword());
    (void)od_.set(canopen::object::kTorqueActual, 0,
                  static_cast<std::uint16_t>(applied_torque_permille()));
  }

  void init_objects() {
    using canopen::ObjectAccess;
    using canopen::ObjectType;
    namespace obj = canopen::object;
    od_ = Od{};
    auto add = [&](std::uint16_t index, std::uint8_t sub, ObjectType t, ObjectAccess a,
                   std::uint32_t raw, std::int64_t min = INT64_MIN, std::int64_t max = INT64_MAX) {
      (void)od_.add(canopen::ObjectEntry{index, sub, {t, a}, raw, min, max});
    };
    add(0x1000, 0, ObjectType::kU32, ObjectAccess::kReadOnly,
        0x00020192u);  // device type: CiA 402 servo
    add(obj::kErrorRegister, 0, ObjectType::kU8, ObjectAccess::kReadOnly, 0);
    add(obj::kProducerHeartbeatTime, 0, ObjectType::kU16, ObjectAccess::kReadWrite,
        cfg_.heartbeat_ms);
    add(obj::kControlword, 0, ObjectType::kU16, ObjectAccess::kReadWrite, 0);
    add(obj::kStatusword, 0, ObjectType::kU16, ObjectAccess::kReadOnly, 0);
    // Only cyclic synchronous torque is supported: other modes are refused (value range abort).
    add(obj::kModesOfOperation, 0, ObjectType::kI8, ObjectAccess::kReadWrite, 0,
        obj::kModeCyclicSynchronousTorque, obj::kModeCyclicSynchronousTorque);
    add(obj::kModesOfOperationDisplay, 0, ObjectType::kI8, ObjectAccess::kReadOnly, 0);
    add(obj::kPositionActual, 0, ObjectType::kI32, ObjectAccess::kReadOnly, 0);
    add(obj::kVelocityActual, 0, ObjectType::kI32, ObjectAccess::kReadOnly, 0);
    add(obj::kTargetTorque, 0, ObjectType::kI16, ObjectAccess::kReadWrite, 0);
    add(obj::kMotorRatedTorque, 0, ObjectType::kU32, ObjectAccess::kReadOnly,
        cfg_.rated_torque_mNm);
    add(obj::kTorqueActual, 0, ObjectType::kI16, ObjectAccess::kReadOnly, 0);
    add(obj::kPositionEncoderResolution, obj::kEncoderIncrementsSub, ObjectType::kU32,
        ObjectAccess::kReadOnly, cfg_.encoder_increments);
    add(obj::kPositionEncoderResolution, obj::kMotorRevolutionsSub, ObjectType::kU32,
        ObjectAccess::kReadOnly, cfg_.motor_revolutions);
    last_sdo_controlword_ = 0;
    tpdo2_sent_ = false;
  }

  SimulatedDriveConfig cfg_;
  Od od_{};
  canopen::Cia402Drive drive_{};
  canopen::NmtState nmt_ = canopen::NmtState::kBootUp;
  canopen::Rpdo1 pending_{};
  bool pending_valid_ = false;
  std::int16_t applied_permille_ = 0;
  std::uint32_t last_rpdo_us_ = 0;
  std::uint32_t last_heartbeat_us_ = 0;
  std::uint32_t last_sdo_controlword_ = 0;
  std::uint16_t last_sent_statusword_ = 0;
  bool tpdo2_sent_ = false;
  std::uint32_t malformed_ = 0;
  std::uint32_t unexpected_ = 0;
  std::uint32_t faults_ = 0;
  std::uint16_t last_fault_code_ = 0;
};

}  // namespace minorctl::canopen
