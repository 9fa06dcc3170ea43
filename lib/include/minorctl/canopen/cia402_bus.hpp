#pragma once
// The controller's side of the bus: it tracks every configured drive (boot-up and heartbeat, the
// SDO start-up configuration, TPDO1/TPDO2, EMCY), converts their PDOs to joint units with the
// scaling each drive reported, and builds the RPDO1s. It holds no clock and no transport: the
// caller feeds received frames and the time (free-running u32 microseconds, wrap-safe) and sends
// what lands in the outbox. The sequence is in docs/protocol.md.
//
// Start-up configuration per drive, one SDO transfer at a time (drives are configured in parallel):
// the table kStartupScript (startup_script.hpp): write 0x1017 = heartbeat period, write 0x6060 = 10
// (CST), read 0x6061 (must be 10), read 0x6076 (rated torque), read 0x608F:01 and 0x608F:02.
// No scaling is assumed: a drive whose scaling has not been read cannot be converted.
#include <array>
#include <cstddef>
#include <cstdint>

#include "minorctl/bus/drive_bus.hpp"
#include "minorctl/bus/fault_latch.hpp"
#include "minorctl/bus/missed_cycles.hpp"
#include "minorctl/bus/reply_match.hpp"
#include "minorctl/can/outbox.hpp"
#include "minorctl/can/transport.hpp"
#include "minorctl/canopen/canopen.hpp"
#include "minorctl/canopen/cia402_fault.hpp"
#include "minorctl/canopen/startup_script.hpp"

namespace minorctl::canopen {

struct Cia402BusConfig {
  std::uint16_t heartbeat_ms = 100;              // written to each drive's 0x1017
  std::uint32_t heartbeat_timeout_us = 250'000;  // 2.5 heartbeat periods without one: lost
  std::uint32_t tpdo_timeout_us = 20'000;        // no TPDO1 this long while cyclic: lost
  std::uint32_t sdo_timeout_us = 200'000;
  // A node whose TPDO1s outnumber the SYNCs by this many over the last kFeedbackWindow cycles:
  // two drives answer to its id. A late frame only moves one from a cycle to the next (0, then 2),
  // which this count does not see, whatever the order the frames arrive in.
  std::uint8_t duplicate_feedback_frames = 3;
  // A node whose TPDO1 is missing from more than this many consecutive cycles (end_collection())
  // is lost (kTpdoTimeout, detail: the cycles missed); until then its last values stand. The
  // default leaves it to tpdo_timeout_us.
  std::uint32_t feedback_tolerance_cycles = 0xFFFF'FFFFu;
  canopen::EnablerConfig enabler{};
};

// Lockstep (the plant advances once it holds every RPDO1, docs/protocol.md): each cycle waits up to
// feedback_wait_us for its TPDO1s, and a missing one is counted in cycles (end_collection()), so
// there is no wall-clock TPDO1 timeout, which would turn the first miss into a fault whatever the
// tolerance. And a drive sends no heartbeat while it waits for a cycle's RPDO1s, which is as long
// as the controller waits for a missing TPDO1 (up to tolerance + 1 cycles in a row, twice over), so
// the heartbeat timeout allows one lost heartbeat plus those waits, and at least 2.5 periods.
inline void set_lockstep(Cia402BusConfig& c, std::uint32_t feedback_wait_us) {
  c.tpdo_timeout_us = 0xFFFF'FFFFu;
  const std::uint64_t in_a_row = static_cast<std::uint64_t>(c.feedback_tolerance_cycles < 1'000'000u
                                                                ? c.feedback_tolerance_cycles
                                                                : 1'000'000u) +
                                 1u;
  const std::uint64_t waits_us = 2u * in_a_row * feedback_wait_us;
  const std::uint64_t lockstep_us = static_cast<std::uint64_t>(c.heartbeat_ms) * 2000u +
                                    (waits_us < 4'000'000'000u ? waits_us : 4'000'000'000u);
  const std::uint64_t lost_us = static_cast<std::uint64_t>(c.heartbeat_ms) * 2500u;
  const std::uint64_t timeout_us = lost_us > lockstep_us ? lost_us : lockstep_us;
  c.heartbeat_timeout_us =
      static_cast<std::uint32_t>(timeout_us < 0xFFFF'FFFFu ? timeout_us : 0xFFFF'FFFFu);
}

enum class NodePhase : std::uint8_t { kSilent, kBooted, kConfiguring, kConfigured, kFailed };

template <typename Scalar, std::size_t MaxNodes = bus::kMaxJointsPerBus>
class Cia402Bus {
 public:
  using Nodes = canopen::NodeList<MaxNodes>;
  static constexpr std::size_t kFeedbackWindow =
      bus::ReplyMatch::kWindow;  // cycles over which TPDO1s are counted against SYNCs

  struct Node {
    std::uint8_t id = 0;
    NodePhase phase = NodePhase::kSilent;
    canopen::NmtState nmt = canopen::NmtState::kBootUp;
    std::uint32_t last_heartbeat_us = 0;
    bool boot_up_seen = false;
    canopen::SdoClient sdo{};
    std::uint8_t config_step = 0;
    canopen::DriveScaling scaling{};
    canopen::Tpdo1 tpdo1{};
    // Which SYNC each TPDO1 answers (one per SYNC, in order): a late one is not this cycle's.
    bus::ReplyMatch tpdo1_match{};
    bool tpdo1_seen = false;      // a TPDO1 came, or its timeout clock started
    bool tpdo1_received = false;  // a TPDO1 came: its position is a measurement
    std::uint32_t last_tpdo1_us = 0;
    std::uint16_t statusword = 0;
    bool statusword_seen = false;
    std::int16_t torque_actual_permille = 0;
    canopen::Cia402Enabler enabler{};
    std::uint32_t torque_saturations = 0;
    bus::MissedCycles missed{};  // cycles without a TPDO1 (end_collection())
  };

  Cia402Bus(const Nodes& nodes, const Cia402BusConfig& cfg) : nodes_(nodes), cfg_(cfg) {
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      node_[i].id = nodes_[i];
      node_[i].sdo = canopen::SdoClient(cfg_.sdo_timeout_us);
      node_[i].enabler = canopen::Cia402Enabler(cfg_.enabler);
    }
  }

  std::size_t size() const { return nodes_.size(); }
  // The frames this bus reads, into a receive filter (add_masked(id, mask), e.g. the Linux
  // platform's CanIdFilter): each node's EMCY, TPDO1, TPDO2, SDO response and heartbeat.
  template <typename Filter>
  bool add_receive_ids(Filter& f) const {
    using canopen::FunctionCode;
    bool ok = true;
    for (std::size_t i = 0; i < size(); ++i) {
      for (FunctionCode fc : {FunctionCode::kEmcy, FunctionCode::kTpdo1, FunctionCode::kTpdo2,
                              FunctionCode::kSdoTx, FunctionCode::kHeartbeat}) {
        std::uint32_t id = 0;
        ok = canopen::make_cob_id(fc, nodes_[i], id) == canopen::Status::kOk &&
             f.add_masked(id, can::kMaxStandardId) && ok;
      }
    }
    return ok;
  }
  const Node& node(std::size_t i) const { return node_[i]; }
  const Nodes& nodes() const { return nodes_; }
  const BusFaultInfo& fault() const { return fault_.own(); }
  bool faulted() const { return fault_.faulted(); }
  std::uint32_t malformed_frames() const { return malformed_; }
  std::uint32_t foreign_frames() const { return foreign_; }

  // Every received frame.
  void on_frame(const can::Frame& rx, std::uint32_t now_us, bus::BusOutbox& out) {
    canopen::Message m;
    const canopen::Status s = canopen::decode(rx, nodes_, m);
    if (s == canopen::Status::kUnknownNode || s == canopen::Status::kUnknownCobId) {
      ++foreign_;
      return;
    }
    if (s != canopen::Status::kOk) {
      ++malformed_;
      return;
    }
    if (m.what.node_index < 0) return;  // NMT or SYNC of another master: nothing for us
    Node& n = node_[static_cast<std::size_t>(m.what.node_index)];
    switch (m.what.type) {
      case canopen::MessageType::kHeartbeat:
        n.last_heartbeat_us = now_us;
        n.nmt = m.heartbeat.state;
        if (m.heartbeat.state == canopen::NmtState::kBootUp) n.boot_up_seen = true;
        if (n.phase == NodePhase::kSilent) n.phase = NodePhase::kBooted;
        break;
      case canopen::MessageType::kSdoResponse: {
        can::Frame tx;
        const canopen::SdoClientStep st = n.sdo.on_frame(rx, tx);
        if (st.send) out.push(tx);
        if (st.consumed) advance_configuration(n, now_us, out);
        break;
      }
      case canopen::MessageType::kTpdo1: {
        // frames over the window (this cycle and the finished ones) beyond its SYNCs
        const bus::ReplyMatch::Reply r = n.tpdo1_match.on_reply();
        const int surplus = n.tpdo1_match.surplus_in_window();
        if (surplus >= cfg_.duplicate_feedback_frames) {
          raise(BusFault::kDuplicateFeedback, n.id, static_cast<std::uint32_t>(surplus));
        }
        if (r == bus::ReplyMatch::Reply::kStale) break;  // the answer to an earlier SYNC
        n.tpdo1 = m.tpdo1;
        n.tpdo1_seen = true;
        n.tpdo1_received = true;
        n.last_tpdo1_us = now_us;
        break;
      }
      case canopen::MessageType::kTpdo2: {
        n.statusword = m.tpdo2.statusword;
        n.statusword_seen = true;
        n.torque_actual_permille = m.tpdo2.torque_actual_permille;
        canopen::DriveState ds{};
        if (canopen::decode_statusword(n.statusword, ds) == canopen::Status::kOk &&
            (ds == canopen::DriveState::kFault ||
             ds == canopen::DriveState::kFaultReactionActive)) {
          raise(BusFault::kDriveFault, n.id, n.statusword);
        }
        break;
      }
      case canopen::MessageType::kEmcy:
        if (m.emcy.error_code != canopen::emcy_code::kNoError)
          raise(BusFault::kEmergency, n.id, m.emcy.error_code);
        break;
      default:
        ++foreign_;  // our own kinds of frame echoed by another master, or RPDOs of another controller
        break;
    }
  }

  // A CAN controller event from the transport.
  void on_bus_event(can::BusEvent e) {
    switch (e) {
      case can::BusEvent::kBusOff: raise(BusFault::kBusOff, 0, 0); break;
      case can::BusEvent::kErrorPassive: raise(BusFault::kErrorPassive, 0, 0); break;
      case can::BusEvent::kControllerProblem: raise(BusFault::kController, 0, 0); break;
      default: ++bus_warnings_; break;  // warnings, lost arbitration, no ack: counted, not fatal
    }
  }
  std::uint32_t bus_warnings() const { return bus_warnings_; }

  // The first node that has not booted, or 0.
  std::uint8_t first_silent_node() const {
    for (std::size_t i = 0; i < size(); ++i) {
      if (node_[i].phase == NodePhase::kSilent) return node_[i].id;
    }
    return 0;
  }

  // TPDO1s that answered an earlier SYNC than the awaited one (dropped), and those that came after
  // their cycle had written them off; summed over the nodes.
  std::uint32_t stale_replies() const {
    std::uint32_t sum = 0;
    for (std::size_t i = 0; i < size(); ++i) sum += node_[i].tpdo1_match.stale_replies();
    return sum;
  }
  std::uint32_t late_replies() const {
    std::uint32_t sum = 0;
    for (std::size_t i = 0; i < size(); ++i) sum += node_[i].tpdo1_match.late_replies();
    return sum;
  }
  // Cycles without a TPDO1, summed over the nodes.
  std::uint64_t missed_feedback_cycles() const {
    std::uint64_t sum = 0;
    for (std::size_t i = 0; i < size(); ++i) sum += node_[i].missed.total;
    return sum;
  }

  // Until a node's first TPDO1 its position is a default, not a measurement.
  bool state_measured() const {
    for (std::size_t i = 0; i < size(); ++i) {
      if (!node_[i].tpdo1_received) return false;
    }
    return true;
  }
  // The joint state from the latest TPDO1s, in rad and rad/s.
  template <typename Vector>
  bool joint_state(Vector& q_rad, Vector& dq_radps) const {
    for (std::size_t i = 0; i < size(); ++i) {
      const Node& n = node_[i];
      Scalar q = 0;
      Scalar dq = 0;
      if (canopen::increments_to_rad<Scalar>(n.tpdo1.position_actual_inc, n.scaling, q) !=
          canopen::Status::kOk)
        return false;
      if (canopen::increments_per_s_to_rad_per_s<Scalar>(n.tpdo1.velocity_actual_inc_per_s,
                                                         n.scaling, dq) != canopen::Status::kOk) {
        return false;
      }
      q_rad[static_cast<int>(i)] = q;
      dq_radps[static_cast<int>(i)] = dq;
    }
    return true;
  }

  bool all_enabled() const {
    for (std::size_t i = 0; i < size(); ++i) {
      if (!node_[i].enabler.enabled()) return false;
    }
    return true;
  }

  // --- the drive bus seam (bus::DriveBus), in terms of the steps below -------------------------
  static constexpr bus::Protocol kProtocol = bus::Protocol::kCia402;
  std::uint8_t node_of(std::size_t i) const { return node_[i].id; }

  // Bring-up: once every node has booted (boot-up or heartbeat), the SDO configuration of all of
  // them; once every one is configured, NMT start. poll() moves it on.
  void start(std::uint32_t now_us, bus::BusOutbox& out) {
    started_ = true;
    poll(now_us, out);
  }
  bus::BringUp bring_up() const {
    if (faulted()) return bus::BringUp::kFailed;
    if (!started_ || !all_booted()) return bus::BringUp::kWaiting;
    return nodes_started_ ? bus::BringUp::kReady : bus::BringUp::kConfiguring;
  }
  void poll(std::uint32_t now_us, bus::BusOutbox& out) {
    poll(now_us, cycles_begun_, out);
    if (!started_ || faulted()) return;
    if (!configuration_started_ && all_booted()) {
      configuration_started_ = true;
      start_configuration(now_us, out);
    }
    if (configuration_started_ && !nodes_started_ && all_configured()) {
      nodes_started_ = true;
      start_nodes(out);
    }
  }
  // SYNC opens the cycle; the first one starts the TPDO1 timeout clock.
  void begin_cycle(std::uint32_t now_us, bus::BusOutbox& out) {
    begin_cycle();
    out.push(canopen::sync_frame());
    if (!cycles_begun_) arm_tpdo_timeout(now_us);
    cycles_begun_ = true;
  }
  bool feedback_complete() const { return all_tpdo1_fresh(); }
  std::size_t end_collection(std::uint32_t /*now_us*/) { return end_collection(); }
  void start_enabling(std::uint32_t now_us, bus::BusOutbox& /*out*/) { start_enabling(now_us); }
  template <typename Vector>
  std::uint32_t send_torques(const Vector& torque_Nm, std::uint32_t now_us, bus::BusOutbox& out) {
    return send_torques(torque_Nm, now_us, out, -1);
  }
  // Zero torque with the power stage off (shutdown: brakes on).
  void disable(std::uint32_t now_us, bus::BusOutbox& out) {
    zero_torques(canopen::controlword::kShutdown, now_us, out);
  }
  // Zero torque with quick stop, then disable voltage, each twice so a single lost frame does not
  // leave a drive enabled, and each followed by a SYNC: the RPDO1 is synchronous, so a drive acts
  // on it only at the next SYNC (docs/protocol.md). One step per call: the caller flushes between.
  bool safe_stop(std::uint32_t now_us, bus::BusOutbox& out) {
    static constexpr std::uint16_t kWords[] = {
        canopen::controlword::kQuickStop, canopen::controlword::kQuickStop,
        canopen::controlword::kDisableVoltage, canopen::controlword::kDisableVoltage};
    if (safe_stop_step_ < 4) {
      zero_torques(kWords[safe_stop_step_++], now_us, out);
      out.push(canopen::sync_frame());
    }
    return safe_stop_step_ >= 4;
  }
  // Every node to pre-operational: no PDOs any more.
  void release(std::uint32_t /*now_us*/, bus::BusOutbox& out) {
    broadcast_nmt(canopen::NmtCommand::kEnterPreOperational, out);
  }
  // A fault raised through the seam is reported as it was raised; the master's own in its terms.
  bus::DriveFault drive_fault() const { return fault_.drive_fault(); }
  // A fault raised through the seam (the sequence's own: a boot or enabling timeout, a joint state
  // that does not convert) carries no CiA 402 code; it is kept as raised, and the master records
  // the nearest of its own faults so that it stops like for any other.
  void raise(const bus::DriveFault& f) {
    const bool own = f.protocol == bus::Protocol::kCia402 && f.code != 0;
    (void)fault_.latch(
        f, BusFaultInfo{own ? static_cast<BusFault>(f.code) : nearest(f.kind), f.node, f.detail});
  }

 private:
  // --- the steps the seam is made of (bring-up, the cycle, faults) ----------------------------
  bool all_booted() const {
    for (std::size_t i = 0; i < size(); ++i) {
      if (node_[i].phase == NodePhase::kSilent) return false;
    }
    return true;
  }
  bool all_configured() const {
    for (std::size_t i = 0; i < size(); ++i) {
      if (node_[i].phase != NodePhase::kConfigured) return false;
    }
    return true;
  }
  // Starts the SDO configuration of every booted drive.
  void start_configuration(std::uint32_t now_us, bus::BusOutbox& out) {
    for (std::size_t i = 0; i < size(); ++i) {
      Node& n = node_[i];
      if (n.phase != NodePhase::kBooted) continue;
      n.phase = NodePhase::kConfiguring;
      n.config_step = 0;
      issue_config_step(n, now_us, out);
    }
  }
  // NMT start of every configured node.
  void start_nodes(bus::BusOutbox& out) {
    for (std::size_t i = 0; i < size(); ++i) {
      can::Frame f;
      (void)canopen::encode_nmt(canopen::NmtMessage{canopen::NmtCommand::kStart, node_[i].id}, f);
      out.push(f);
    }
  }
  // NMT command to all nodes (e.g. enter pre-operational at the end).
  void broadcast_nmt(canopen::NmtCommand cmd, bus::BusOutbox& out) {
    can::Frame f;
    (void)canopen::encode_nmt(canopen::NmtMessage{cmd, canopen::kNmtAllNodes}, f);
    out.push(f);
  }
  // Time-driven checks: SDO timeouts; heartbeats once configured; TPDO1 timeouts once cyclic.
  void poll(std::uint32_t now_us, bool cyclic, bus::BusOutbox& out) {
    for (std::size_t i = 0; i < size(); ++i) {
      Node& n = node_[i];
      can::Frame tx;
      const canopen::SdoClientStep st = n.sdo.poll(now_us, tx);
      if (st.send) {
        out.push(tx);
        n.phase = NodePhase::kFailed;
        raise(BusFault::kSdoTimeout, n.id, n.sdo.index());
      }
      if (n.phase == NodePhase::kConfigured &&
          static_cast<std::uint32_t>(now_us - n.last_heartbeat_us) > cfg_.heartbeat_timeout_us) {
        raise(BusFault::kHeartbeatLost, n.id,
              static_cast<std::uint32_t>(now_us - n.last_heartbeat_us));
      }
      if (cyclic && n.tpdo1_seen &&
          static_cast<std::uint32_t>(now_us - n.last_tpdo1_us) > cfg_.tpdo_timeout_us) {
        raise(BusFault::kTpdoTimeout, n.id, static_cast<std::uint32_t>(now_us - n.last_tpdo1_us));
      }
    }
  }
  // Marks the start of a cycle (call when sending SYNC).
  void begin_cycle() {
    for (std::size_t i = 0; i < size(); ++i) {
      node_[i].tpdo1_match.on_request();  // this SYNC, which every started node answers
      node_[i].tpdo1_match.begin_cycle();
    }
  }
  bool all_tpdo1_fresh() const {
    for (std::size_t i = 0; i < size(); ++i) {
      if (!node_[i].tpdo1_match.fresh()) return false;
    }
    return true;
  }
  // The first node whose TPDO1 of this cycle is missing, or 0.
  std::uint8_t first_stale_node() const {
    for (std::size_t i = 0; i < size(); ++i) {
      if (!node_[i].tpdo1_match.fresh()) return node_[i].id;
    }
    return 0;
  }
  // Call once per cycle when its collection of TPDO1s ends (before the joint state is used): a
  // node without one since begin_cycle() has missed one more cycle in a row, and beyond the
  // configured tolerance it is lost. Returns how many nodes missed this cycle.
  std::size_t end_collection() {
    std::size_t missing = 0;
    for (std::size_t i = 0; i < size(); ++i) {
      Node& n = node_[i];
      const bool fed = n.tpdo1_match.end_collection(true);
      if (n.missed.count(fed, cfg_.feedback_tolerance_cycles))
        raise(BusFault::kTpdoTimeout, n.id, n.missed.in_row);
      if (!fed) ++missing;
    }
    return missing;
  }
  // Starts the timeout clock of TPDO1 for every node (call at the first cyclic SYNC).
  void arm_tpdo_timeout(std::uint32_t now_us) {
    for (std::size_t i = 0; i < size(); ++i) {
      node_[i].tpdo1_seen = true;
      node_[i].last_tpdo1_us = now_us;
    }
  }
  // Starts the CiA 402 enabling sequence of every drive.
  void start_enabling(std::uint32_t now_us) {
    for (std::size_t i = 0; i < size(); ++i) node_[i].enabler.start(now_us);
  }
  // One RPDO1 per drive: the enabler's controlword (or `override_controlword` when non-negative)
  // and the torque in N m, converted with the drive's rated torque. Saturation at +-32767
  // per-mille is counted per node and reported through the return value (a bit per node).
  template <typename Vector>
  std::uint32_t send_torques(const Vector& torque_Nm, std::uint32_t now_us, bus::BusOutbox& out,
                             int override_controlword) {
    std::uint32_t saturated = 0;
    for (std::size_t i = 0; i < size(); ++i) {
      Node& n = node_[i];
      std::uint16_t cw = 0;
      if (override_controlword >= 0) {
        cw = static_cast<std::uint16_t>(override_controlword);
      } else {
        cw = n.enabler.step(n.statusword, now_us);
        if (n.enabler.phase() == canopen::EnablePhase::kFailed) {
          raise(n.enabler.failure() == canopen::EnableFailure::kDroppedOut
                    ? BusFault::kDroppedOut
                    : BusFault::kEnableFailed,
                n.id,
                n.enabler.failure() == canopen::EnableFailure::kDroppedOut
                    ? n.statusword
                    : static_cast<std::uint32_t>(n.enabler.failure()));
        }
      }
      canopen::Saturating<std::int16_t> permille{};
      if (canopen::torque_Nm_to_permille<Scalar>(torque_Nm[static_cast<int>(i)], n.scaling,
                                                 permille) != canopen::Status::kOk) {
        permille = {};  // NaN or no scaling: zero torque
      }
      if (permille.saturated) {
        saturated |= 1u << i;
        ++n.torque_saturations;
      }
      can::Frame f;
      (void)canopen::encode_rpdo1(canopen::Rpdo1{n.id, cw, permille.value}, f);
      out.push(f);
    }
    return saturated;
  }
  // A controller-side fault (a bad law status, a missing frame in a cycle): recorded like the others.
  void raise(BusFault f, std::uint8_t node, std::uint32_t detail) {
    (void)fault_.latch(BusFaultInfo{f, node, detail});
  }

  static constexpr BusFault nearest(bus::FaultKind k) {
    switch (k) {
      case bus::FaultKind::kNoAnswer:
      case bus::FaultKind::kLinkLost: return BusFault::kHeartbeatLost;
      case bus::FaultKind::kConfiguration: return BusFault::kSdoTimeout;
      case bus::FaultKind::kFeedbackLost: return BusFault::kTpdoTimeout;
      case bus::FaultKind::kDriveFault: return BusFault::kDriveFault;
      case bus::FaultKind::kEnableFailed: return BusFault::kEnableFailed;
      case bus::FaultKind::kDroppedOut: return BusFault::kDroppedOut;
      case bus::FaultKind::kDuplicateFeedback: return BusFault::kDuplicateFeedback;
      case bus::FaultKind::kBusError: return BusFault::kController;
      case bus::FaultKind::kNone:
      case bus::FaultKind::kController: break;
    }
    return BusFault::kBadScaling;  // the controller's own: a joint state it cannot convert
  }
  void zero_torques(std::uint16_t controlword, std::uint32_t now_us, bus::BusOutbox& out) {
    std::array<Scalar, MaxNodes> zero{};
    struct Zeros {
      const std::array<Scalar, MaxNodes>& a;
      Scalar operator[](int i) const { return a[static_cast<std::size_t>(i)]; }
    };
    (void)send_torques(Zeros{zero}, now_us, out, controlword);
  }
  // The next step of the start-up script (startup_script.hpp), or, after the last, the check of
  // the scaling the drive reported.
  void issue_config_step(Node& n, std::uint32_t now_us, bus::BusOutbox& out) {
    if (n.config_step >= kStartupScript.size()) {
      if (canopen::validate(n.scaling) != canopen::Status::kOk) {
        n.phase = NodePhase::kFailed;
        raise(BusFault::kBadScaling, n.id, 0);
        return;
      }
      n.phase = NodePhase::kConfigured;
      n.last_heartbeat_us = now_us;  // the heartbeat timeout runs from here
      return;
    }
    const StartupStep& st = kStartupScript[n.config_step];
    can::Frame tx;
    const canopen::Status s =
        st.action == StartupAction::kWrite
            ? n.sdo.start_download(
                  n.id, st.index, st.sub,
                  st.use == StartupUse::kHeartbeatPeriod ? cfg_.heartbeat_ms : st.value, st.size,
                  now_us, tx)
            : n.sdo.start_upload(n.id, st.index, st.sub, st.size, now_us, tx);
    if (s == canopen::Status::kOk) out.push(tx);
  }

  void advance_configuration(Node& n, std::uint32_t now_us, bus::BusOutbox& out) {
    if (n.phase != NodePhase::kConfiguring) return;
    if (n.sdo.state() == canopen::SdoClientState::kServerAborted ||
        n.sdo.state() == canopen::SdoClientState::kClientAborted) {
      n.phase = NodePhase::kFailed;
      raise(BusFault::kSdoAborted, n.id, static_cast<std::uint32_t>(n.sdo.abort_code()));
      return;
    }
    if (!n.sdo.done()) return;
    const std::uint32_t v = n.sdo.value();
    switch (kStartupScript[n.config_step].use) {
      case StartupUse::kMustBeCst:
        if (static_cast<std::int8_t>(v) != canopen::object::kModeCyclicSynchronousTorque) {
          n.phase = NodePhase::kFailed;
          raise(BusFault::kModeNotAccepted, n.id, v);
          return;
        }
        break;
      case StartupUse::kRatedTorque: n.scaling.rated_torque_mNm = v; break;
      case StartupUse::kEncoderIncrements: n.scaling.encoder_increments = v; break;
      case StartupUse::kMotorRevolutions: n.scaling.motor_revolutions = v; break;
      case StartupUse::kHeartbeatPeriod:
      case StartupUse::kLiteral: break;
    }
    n.sdo.reset();
    ++n.config_step;
    issue_config_step(n, now_us, out);
  }

  Nodes nodes_;
  Cia402BusConfig cfg_;
  std::array<Node, MaxNodes> node_{};
  bus::FaultLatch<BusFaultInfo> fault_;
  std::uint32_t malformed_ = 0;
  std::uint32_t foreign_ = 0;
  std::uint32_t bus_warnings_ = 0;
  bool started_ = false, configuration_started_ = false, nodes_started_ = false,
       cycles_begun_ = false;
  std::uint8_t safe_stop_step_ = 0;
};

}  // namespace minorctl::canopen
