// Stateful libFuzzer target: one canopen::Cia402Bus and up to three canopen::SimulatedDrives on a shared
// in-memory CAN bus, driven by an arbitrary sequence of operations and times. The master is driven
// through its public interface only, the drive seam (bus::DriveBus), as the programs drive it. After every single
// step (one call into the master or a drive, or one frame delivered to one participant) the
// invariants below are checked; a broken one calls __builtin_trap(), which libFuzzer reports as a
// crash. ASan, UBSan and _GLIBCXX_ASSERTIONS (std::array bounds) catch out-of-range indices.
//
// Drive: its state changes only along the CiA 402 edges the step allows (a controlword, a reboot,
// a fault, the RPDO timeout), so operation enabled is reached only from ready to switch on or
// switched on by an enable-operation command, and from fault only through switch on disabled; it
// applies torque only in operation enabled and CST mode, and then the latched RPDO1's; no RPDO1
// survives a fault; the RPDO timeout faults it exactly when due; it sends only its own frames,
// PDOs only when operational, and no TPDO2 with torque outside operation enabled.
// Master: the first fault is kept; node phases only move forward, configured only with a valid
// scaling; heartbeat and TPDO1 losses are reported exactly when due; no duplicate-feedback alarm
// without that surplus of TPDO1s over SYNCs; a drive's fault statusword or EMCY always faults it;
// RPDO1s carry zero torque for NaN or an unread scaling, the torque's sign, the saturation flags,
// and the enabler's controlword (disable voltage when idle or failed); SDO only to a drive being
// configured. The master has no torque gate of its own: after a fault it still sends what the
// caller asks, so that is not checked.
//
// Input: an 8-byte header, then operations until the input ends.
//   header: [0] topology: bits 0-1 master nodes - 1 (ids 1..n), bits 2-3 drives - 1 (ids 1..m, at
//               most 3), bit 4 the last drive takes id 1 (a duplicate), bits 5-6 drive 1's
//               scaling (normal, rated torque 0, encoder increments 0, rated torque 1 mN m)
//           [1] master timeouts, 2 bits each: heartbeat, TPDO1, SDO, enabler step
//           [2] bits 0-1 fault resets, bits 2-4 duplicate-feedback frames - 1, bits 5-6 drives'
//               heartbeat period, bit 7 short RPDO timeout
//           [3..6] start time, u32 LE (0xFFFFxxxx crosses the wrap early)
//           [7] reserved
//   operation: one byte, low 5 bits the kind (enum Op), high 3 bits its argument, then the
//   operands that kind reads (Reader returns 0 once the input is used up).
// tests/fuzz/make_drive_bus_seeds.py writes the seed corpus in this format.
//
// The clock is kept in 64 bits here and handed to the code under test as u32, so that the timeout
// checks are independent of the wrap-safe u32 arithmetic they test.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "fuzz_input.hpp"
#include "minorctl/canopen/cia402_bus.hpp"
#include "minorctl/canopen/simulated_drive.hpp"

namespace {

using namespace minorctl;
using can::Frame;
using canopen::DriveState;

using minorctl::fuzz::check;
using minorctl::fuzz::Reader;

constexpr std::size_t kMaxMasterNodes = 4;
constexpr std::size_t kMaxDrives = 3;
using Master = canopen::Cia402Bus<double, 8>;

// What send_torques() and joint_state() index with an int.
struct JointVector {
  std::array<double, 8> v{};
  double& operator[](int i) { return v[static_cast<std::size_t>(i)]; }
  double operator[](int i) const { return v[static_cast<std::size_t>(i)]; }
};

enum Op : std::uint8_t {
  kFrameToMaster,  // id u16, dlc u8 (unmasked), min(dlc, 8) data bytes
  kFrameToDrive,   // arg: drive; the same operands
  kAdvanceSmall,   // u8 * 16 us
  kAdvance,        // u16 us
  kAdvanceLarge,   // u32 us
  kBeginCycle,
  kPoll,                // the master's time-driven checks (and bring-up steps)
  kStartConfiguration,  // start(): the configuration of every booted node begins
  kStartEnabling,
  kSendTorques,     // one torque code per node; arg bit 0: disable() instead (zero, shutdown)
  kStartNodes,      // a poll (which starts the nodes once every one is configured)
  kBroadcastNmt,    // arg: command, from another master on the bus (to every drive)
  kBusEvent,        // u8: event
  kArmTpdoTimeout,  // a begin_cycle() (the first SYNC arms the TPDO1 timeout)
  kDriveBoot,       // arg: drive
  kDriveLatch,      // arg: drive
  kDriveTick,       // arg: drive
  kDriveTpdo1,      // arg: drive; position i16, velocity i16
  kDriveFault,      // arg: drive; EMCY code u16
  kRoute,           // every queued frame to every other participant, until the bus is quiet
  kRouteOne,  // arg: what happens to the oldest queued frame: deliver, drop, twice, to the back
  kCycle,  // one lockstep cycle (SYNC, latch, TPDO1, RPDO1, ticks, poll); one torque code per node
  kOpCount,
};

// A torque code: the specials a controller may produce, or a plain value in N m.
double torque_from_code(std::uint8_t c) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr std::array<double, 8> special{
      std::numeric_limits<double>::quiet_NaN(),  kInf, -kInf, 1e300, -1e300,
      std::numeric_limits<double>::denorm_min(), -0.0, 6553.5};
  if (c & 0x80) return special[c & 7u];
  return (static_cast<int>(c) - 64) * 1.5;
}

// The CiA 402 edges a controlword may take (cia402_drive.hpp's transitions 2-12 and 15; 3+4 as one).
bool controlword_edge(DriveState from, DriveState to) {
  using enum DriveState;
  switch (from) {
    case kSwitchOnDisabled: return to == kReadyToSwitchOn;
    case kReadyToSwitchOn:
      return to == kSwitchedOn || to == kOperationEnabled || to == kSwitchOnDisabled;
    case kSwitchedOn:
      return to == kOperationEnabled || to == kReadyToSwitchOn || to == kSwitchOnDisabled;
    case kOperationEnabled:
      return to == kSwitchedOn || to == kReadyToSwitchOn || to == kSwitchOnDisabled ||
             to == kQuickStopActive;
    case kQuickStopActive: return to == kSwitchOnDisabled;
    case kFault: return to == kSwitchOnDisabled;
    case kNotReadyToSwitchOn:
    case kFaultReactionActive: return false;
  }
  return false;
}

// What one step may do to a drive's state.
enum DriveAct : std::uint8_t {
  kNoAct = 0,
  kControlword = 1,  // latch, or an SDO frame (0x6040 written)
  kReboot = 2,       // boot(), or an NMT reset frame
  kFaults = 4,       // fault()
  kTicks = 8,        // tick(): the RPDO timeout, from operation enabled only
};

struct DriveShadow {
  DriveState state = DriveState::kNotReadyToSwitchOn;
  bool refresh_known = false;    // an RPDO timeout refresh has been seen
  std::uint64_t refresh_us = 0;  // last RPDO1 used, NMT start, or SDO write of 0x6040
  bool pending_known = false;    // the drive holds an RPDO1 the harness saw it take
  std::int16_t pending_torque_permille = 0;
};

struct NodeShadow {
  canopen::NodePhase phase = canopen::NodePhase::kSilent;
  bool heartbeat_known = false;
  std::uint64_t heartbeat_us =
      0;  // last heartbeat delivered, or the moment the node was configured
  bool tpdo_known = false;
  std::uint64_t tpdo_us = 0;  // last TPDO1 used (not stale) delivered, or arm_tpdo_timeout()
  // Duplicate-feedback bound (bus::ReplyMatch): after a SYNC, the first TPDO1 of a cycle answers a
  // SYNC, so a cycle of k TPDO1s adds at most k - 1 surplus; before the first SYNC, every one is
  // surplus. The master's window (this cycle and the 7 before) can never see more than the sum of
  // these over the open cycle and the last 8 finished ones.
  std::array<int, 8> extra{};
  std::size_t extra_next = 0;
  int open = 0;
  bool synced = false;
  int bound() const {
    int b = synced ? std::max(0, open - 1) : open;
    for (int e : extra) b += e;
    return b;
  }
  std::uint32_t saturations = 0;
};

struct QueuedFrame {
  Frame frame{};
  int sender = -1;  // -1: the master, else the drive's index
};

// The header: the bus's topology and every timeout.
struct Setup {
  canopen::NodeList<8> nodes;
  std::size_t drive_count = 1;
  canopen::Cia402BusConfig master{};
  std::array<canopen::SimulatedDriveConfig, kMaxDrives> drives{};
  std::uint32_t start_us = 0;
};

Setup read_setup(Reader& r) {
  Setup s;
  const std::uint8_t topology = r.u8();
  const std::uint8_t timeouts = r.u8();
  const std::uint8_t misc = r.u8();
  s.start_us = r.u32();
  (void)r.u8();

  check(canopen::NodeList<8>::make_default((topology & 3u) + 1u, s.nodes) == canopen::Status::kOk);
  s.drive_count = (((topology >> 2) & 3u) % kMaxDrives) + 1u;
  constexpr std::array<std::uint32_t, 4> heartbeat_us{250'000, 25'000, 2'500, 0};
  constexpr std::array<std::uint32_t, 4> tpdo_us{20'000, 2'000, 200, 0};
  constexpr std::array<std::uint32_t, 4> sdo_us{200'000, 20'000, 2'000, 1};
  constexpr std::array<std::uint32_t, 4> step_us{500'000, 50'000, 5'000, 0};
  s.master.heartbeat_timeout_us = heartbeat_us[timeouts & 3u];
  s.master.tpdo_timeout_us = tpdo_us[(timeouts >> 2) & 3u];
  s.master.sdo_timeout_us = sdo_us[(timeouts >> 4) & 3u];
  s.master.enabler.step_timeout_us = step_us[(timeouts >> 6) & 3u];
  s.master.enabler.max_fault_resets = static_cast<std::uint8_t>(misc & 3u);
  s.master.duplicate_feedback_frames = static_cast<std::uint8_t>(((misc >> 2) & 7u) + 1u);

  constexpr std::array<std::uint16_t, 4> heartbeat_ms{100, 10, 1, 0};
  for (std::size_t d = 0; d < kMaxDrives; ++d) {
    canopen::SimulatedDriveConfig& c = s.drives[d];
    c.node = static_cast<std::uint8_t>(d + 1);
    if ((topology & 0x10) && d > 0 && d + 1 == s.drive_count)
      c.node = 1;  // two drives answer to node 1
    c.heartbeat_ms = heartbeat_ms[(misc >> 5) & 3u];
    c.rpdo_timeout_us = (misc & 0x80) ? 2'000 : 20'000;
  }
  switch ((topology >> 5) & 3u) {
    case 1: s.drives[0].rated_torque_mNm = 0; break;
    case 2: s.drives[0].encoder_increments = 0; break;
    case 3: s.drives[0].rated_torque_mNm = 1; break;
    default: break;
  }
  return s;
}

class Harness {
 public:
  explicit Harness(const Setup& s)
      : drive_count_(s.drive_count),
        master_cfg_(s.master),
        master_(s.nodes, s.master),
        drives_{canopen::SimulatedDrive{s.drives[0]}, canopen::SimulatedDrive{s.drives[1]},
                canopen::SimulatedDrive{s.drives[2]}},
        now_us_(s.start_us) {}

  void run(Reader& r) {
    while (r.n > 0) {
      const std::uint8_t op = r.u8();
      const std::uint8_t arg = static_cast<std::uint8_t>(op >> 5);
      step(static_cast<Op>((op & 0x1Fu) % kOpCount), arg, r);
    }
    route_all();
  }

 private:
  std::uint32_t now() const { return static_cast<std::uint32_t>(now_us_); }
  std::size_t drive_index(std::uint8_t arg) const { return arg % drive_count_; }

  Frame read_frame(Reader& r) {
    Frame f;
    f.id = r.u16();
    f.dlc = r.u8();
    for (std::size_t i = 0; i < f.dlc && i < can::kMaxDlc; ++i) f.data[i] = r.u8();
    return f;
  }
  void read_torques(Reader& r) {
    for (std::size_t i = 0; i < master_.size(); ++i) torque_Nm_.v[i] = torque_from_code(r.u8());
  }

  void step(Op op, std::uint8_t arg, Reader& r) {
    switch (op) {
      case kFrameToMaster: deliver_to_master(read_frame(r)); break;
      case kFrameToDrive: {
        const std::size_t d = drive_index(arg);
        deliver_to_drive(d, read_frame(r));
        break;
      }
      case kAdvanceSmall: now_us_ += static_cast<std::uint64_t>(r.u8()) * 16u; break;
      case kAdvance: now_us_ += r.u16(); break;
      case kAdvanceLarge: now_us_ += r.u32(); break;
      case kBeginCycle:
      case kArmTpdoTimeout: begin_cycle(); break;
      case kPoll:
      case kStartNodes: poll(); break;
      case kStartConfiguration:
        master_.start(now(), master_out_);
        after_master();
        break;
      case kStartEnabling:
        master_.start_enabling(now(), master_out_);
        after_master();
        break;
      case kSendTorques: {
        read_torques(r);
        send_torques((arg & 1u) != 0);
        break;
      }
      case kBroadcastNmt: {
        constexpr std::array<canopen::NmtCommand, 5> cmds{
            canopen::NmtCommand::kStart, canopen::NmtCommand::kStop,
            canopen::NmtCommand::kEnterPreOperational, canopen::NmtCommand::kResetNode,
            canopen::NmtCommand::kResetCommunication};
        Frame f;
        check(canopen::encode_nmt(
                  canopen::NmtMessage{cmds[arg % cmds.size()], canopen::kNmtAllNodes}, f) ==
              canopen::Status::kOk);
        enqueue(f, -1);
        break;
      }
      case kBusEvent:
        master_.on_bus_event(static_cast<can::BusEvent>(r.u8() % 11u));
        after_master();
        break;
      case kDriveBoot: {
        const std::size_t d = drive_index(arg);
        drives_[d].boot(now(), drive_out_[d]);
        powered_[d] = true;
        shadow_[d].pending_known = false;
        after_drive(d, kReboot);
        break;
      }
      case kDriveLatch: latch(drive_index(arg)); break;
      case kDriveTick: tick(drive_index(arg)); break;
      case kDriveTpdo1: {
        const std::size_t d = drive_index(arg);
        const auto pos = static_cast<std::int16_t>(r.u16());
        const auto vel = static_cast<std::int16_t>(r.u16());
        drives_[d].send_tpdo1(pos * 1024, vel, drive_out_[d]);
        after_drive(d, kNoAct);
        break;
      }
      case kDriveFault: {
        const std::size_t d = drive_index(arg);
        drives_[d].fault(r.u16(), 0x01, drive_out_[d]);
        check(!drives_[d].has_pending_rpdo());  // no RPDO1 received before the fault survives it
        shadow_[d].pending_known = false;
        after_drive(d, kFaults);
        break;
      }
      case kRoute: route_all(); break;
      case kRouteOne: route_one(arg & 3u); break;
      case kCycle: {
        now_us_ += 1000;
        read_torques(r);
        begin_cycle();
        for (std::size_t d = 0; d < drive_count_; ++d) {
          if (!powered_[d]) continue;
          latch(d);
          drives_[d].send_tpdo1(0, 0, drive_out_[d]);
          after_drive(d, kNoAct);
        }
        route_all();
        send_torques(false);
        route_all();
        for (std::size_t d = 0; d < drive_count_; ++d) {
          if (powered_[d]) tick(d);
        }
        route_all();
        poll();
        break;
      }
      case kOpCount: break;
    }
  }

  void begin_cycle() {
    master_.begin_cycle(now(), master_out_);
    if (!cycles_begun_) {  // the first SYNC starts every node's TPDO1 timeout clock
      cycles_begun_ = true;
      for (std::size_t i = 0; i < master_.size(); ++i) {
        node_[i].tpdo_known = true;
        node_[i].tpdo_us = now_us_;
      }
    }
    for (std::size_t i = 0; i < master_.size(); ++i) {
      NodeShadow& s = node_[i];
      s.extra[s.extra_next] = s.synced ? std::max(0, s.open - 1) : s.open;
      s.extra_next = (s.extra_next + 1) % s.extra.size();
      s.synced = true;
      s.open = 0;
    }
    after_master();
  }

  void poll() {
    const bool cyclic = cycles_begun_;  // TPDO1 timeouts are judged from the first SYNC on
    const bool faulted_before = master_.faulted();
    master_.poll(now(), master_out_);
    // Independently of the u32 arithmetic: a lost heartbeat or TPDO1 is reported (if nothing was
    // before), and a reported one has really been lost. Intervals of 2^32 us and more alias in a
    // u32 clock by design and are not judged.
    bool must_fault = false;
    for (std::size_t i = 0; i < master_.size(); ++i) {
      const NodeShadow& s = node_[i];
      const auto& n = master_.node(i);
      const std::uint64_t hb_age_us = now_us_ - s.heartbeat_us;
      const std::uint64_t tpdo_age_us = now_us_ - s.tpdo_us;
      if (n.phase == canopen::NodePhase::kConfigured && s.heartbeat_known &&
          hb_age_us < (1ull << 32) && hb_age_us > master_cfg_.heartbeat_timeout_us) {
        must_fault = true;
      }
      if (cyclic && s.tpdo_known && tpdo_age_us < (1ull << 32) &&
          tpdo_age_us > master_cfg_.tpdo_timeout_us) {
        must_fault = true;
      }
      if (!faulted_before && master_.fault().node == n.id) {
        if (master_.fault().fault == canopen::BusFault::kHeartbeatLost &&
            hb_age_us < (1ull << 32)) {
          check(s.heartbeat_known && hb_age_us > master_cfg_.heartbeat_timeout_us);
        }
        if (master_.fault().fault == canopen::BusFault::kTpdoTimeout &&
            tpdo_age_us < (1ull << 32)) {
          check(cyclic && s.tpdo_known && tpdo_age_us > master_cfg_.tpdo_timeout_us);
        }
      }
    }
    if (must_fault) check(master_.faulted());
    after_master();
  }

  // disable: the seam's disable() (zero torque, shutdown) instead of the torques.
  void send_torques(bool disable) {
    const std::size_t first = master_out_.size();
    std::uint32_t saturated = 0;
    if (disable) {
      torque_Nm_ = JointVector{};
      master_.disable(now(), master_out_);
    } else {
      saturated = master_.send_torques(torque_Nm_, now(), master_out_);
    }
    check(saturated < (1u << master_.size()));
    check(master_out_.size() - first == master_.size() || master_out_.dropped() > 0);
    bool enabler_failed = false;
    for (std::size_t i = 0; i < master_.size() && first + i < master_out_.size(); ++i) {
      const auto& n = master_.node(i);
      canopen::Rpdo1 p;
      check(canopen::decode_rpdo1(master_out_[first + i], p) == canopen::Status::kOk &&
            p.node == n.id);
      const double tau = torque_Nm_.v[i];
      const bool sat = (saturated >> i) & 1u;
      // A NaN torque, or a drive whose rated torque is unknown, is sent as zero.
      if (std::isnan(tau) || n.scaling.rated_torque_mNm == 0)
        check(p.target_torque_permille == 0 && !sat);
      if (tau > 0) check(p.target_torque_permille >= 0);
      if (tau < 0) check(p.target_torque_permille <= 0);
      if (std::isinf(tau) && n.scaling.rated_torque_mNm != 0) check(sat);
      if (sat) check(p.target_torque_permille == 32767 || p.target_torque_permille == -32768);
      node_[i].saturations += sat ? 1u : 0u;
      check(n.torque_saturations == node_[i].saturations);
      if (disable) {
        check(p.controlword == canopen::controlword::kShutdown && p.target_torque_permille == 0);
      } else {
        const std::uint16_t cw = p.controlword;
        check(cw == 0x0000 || cw == 0x0006 || cw == 0x0007 || cw == 0x000F || cw == 0x0080);
        // Idle or failed: disable voltage, which takes the power stage off.
        if (n.enabler.phase() == canopen::EnablePhase::kIdle ||
            n.enabler.phase() == canopen::EnablePhase::kFailed) {
          check(cw == 0x0000);
        }
        if (n.enabler.phase() == canopen::EnablePhase::kEnabled) check(cw == 0x000F);
        enabler_failed = enabler_failed || n.enabler.phase() == canopen::EnablePhase::kFailed;
      }
    }
    if (enabler_failed) check(master_.faulted());
    after_master();
  }

  void latch(std::size_t d) {
    canopen::SimulatedDrive& drive = drives_[d];
    const bool had_pending = drive.has_pending_rpdo();
    check(had_pending == shadow_[d].pending_known);
    const std::int16_t before_permille = drive.applied_torque_permille();
    drive.latch(drive_out_[d]);
    check(!drive.has_pending_rpdo());
    if (had_pending) {
      // The drive applies what the RPDO1 commanded, and only while it may apply torque.
      check(drive.applied_torque_permille() ==
            (drive.torque_enabled() ? shadow_[d].pending_torque_permille : 0));
    } else {
      check(drive.applied_torque_permille() == before_permille);
    }
    shadow_[d].pending_known = false;
    after_drive(d, had_pending ? kControlword : kNoAct);
  }

  void tick(std::size_t d) {
    canopen::SimulatedDrive& drive = drives_[d];
    const DriveShadow& s = shadow_[d];
    const bool enabled_before = drive.state() == DriveState::kOperationEnabled;
    drive.tick(now(), drive_out_[d]);
    // The RPDO timeout: operation enabled without an RPDO1 (or an NMT start, or an SDO controlword)
    // for rpdo_timeout_us faults the drive, and nothing shorter does.
    const std::uint64_t age_us = now_us_ - s.refresh_us;
    if (enabled_before && s.refresh_known && age_us < (1ull << 32)) {
      const bool expired = age_us >= drive.config().rpdo_timeout_us;
      check(expired == (drive.state() == DriveState::kFault));
    }
    if (drive.state() == DriveState::kFault && enabled_before) {
      check(!drive.has_pending_rpdo());
      shadow_[d].pending_known = false;
    }
    after_drive(d, kTicks);
  }

  void deliver_to_master(const Frame& f) {
    canopen::Message m;
    const bool ok =
        canopen::decode(f, master_.nodes(), m) == canopen::Status::kOk && m.what.node_index >= 0;
    const std::size_t ni = ok ? static_cast<std::size_t>(m.what.node_index) : 0;
    const std::uint32_t stale_before =
        ok && ni < master_.size() ? master_.node(ni).tpdo1_match.stale_replies() : 0;
    master_.on_frame(f, now(), master_out_);
    if (ok) {
      check(ni < master_.size());
      NodeShadow& s = node_[ni];
      switch (m.what.type) {
        case canopen::MessageType::kHeartbeat:
          s.heartbeat_known = true;
          s.heartbeat_us = now_us_;
          break;
        case canopen::MessageType::kTpdo1: {
          // One that answers an older SYNC than the awaited one is stale: its state and time are
          // not taken (docs/protocol.md, "Which cycle a reply answers").
          const std::uint32_t stale_after = master_.node(ni).tpdo1_match.stale_replies();
          check(stale_after == stale_before || stale_after == stale_before + 1);
          if (stale_after == stale_before) {
            s.tpdo_known = true;
            s.tpdo_us = now_us_;
          }
          ++s.open;
          // The duplicate-feedback fault needs that much surplus over the SYNCs: no false alarm.
          if (master_.fault().fault == canopen::BusFault::kDuplicateFeedback &&
              master_.fault().node == m.what.node && !faulted_before_step_) {
            check(s.bound() >= master_cfg_.duplicate_feedback_frames);
          }
          break;
        }
        case canopen::MessageType::kTpdo2: {
          DriveState ds{};
          if (canopen::decode_statusword(m.tpdo2.statusword, ds) == canopen::Status::kOk &&
              (ds == DriveState::kFault || ds == DriveState::kFaultReactionActive)) {
            check(master_.faulted());  // a drive in fault is never missed
          }
          break;
        }
        case canopen::MessageType::kEmcy:
          if (m.emcy.error_code != canopen::emcy_code::kNoError) check(master_.faulted());
          break;
        default: break;
      }
    }
    after_master();
  }

  void deliver_to_drive(std::size_t d, const Frame& f) {
    canopen::SimulatedDrive& drive = drives_[d];
    DriveShadow& s = shadow_[d];
    const std::uint8_t node = drive.node();
    std::uint32_t cw_before = 0;
    (void)drive.objects().get(canopen::object::kControlword, 0, cw_before);
    const canopen::NmtState nmt_before = drive.nmt_state();
    const bus::RxVerdict v = drive.on_frame(f, now(), drive_out_[d]);
    std::uint32_t cw_after = 0;
    (void)drive.objects().get(canopen::object::kControlword, 0, cw_after);
    std::uint8_t act = kNoAct;
    canopen::NmtMessage nmt;
    if (canopen::decode_nmt(f, nmt) == canopen::Status::kOk && canopen::nmt_addresses(nmt, node)) {
      act = kReboot;
      // A reset reboots the drive, which forgets a received RPDO1.
      if (nmt.command == canopen::NmtCommand::kResetNode ||
          nmt.command == canopen::NmtCommand::kResetCommunication) {
        s.pending_known = false;
      }
    }
    if (f.id == static_cast<std::uint32_t>(canopen::FunctionCode::kSdoRx) + node) {
      act = kControlword;
      if (cw_after != cw_before) {
        s.refresh_known = true;
        s.refresh_us = now_us_;
      }
    }
    if (f.id == static_cast<std::uint32_t>(canopen::FunctionCode::kRpdo1) + node &&
        v == bus::RxVerdict::kUsed) {
      canopen::Rpdo1 p;
      check(canopen::decode_rpdo1(f, p) == canopen::Status::kOk);
      s.pending_known = true;
      s.pending_torque_permille = p.target_torque_permille;
      s.refresh_known = true;
      s.refresh_us = now_us_;
    }
    if (nmt_before != canopen::NmtState::kOperational &&
        drive.nmt_state() == canopen::NmtState::kOperational) {
      s.refresh_known = true;
      s.refresh_us = now_us_;
    }
    after_drive(d, act);
  }

  // Moves what the master sent onto the bus and checks the whole system.
  void after_master() {
    for (std::size_t i = 0; i < master_out_.size(); ++i) {
      const Frame& f = master_out_[i];
      canopen::Message m;
      check(canopen::decode(f, master_.nodes(), m) == canopen::Status::kOk);
      switch (m.what.type) {
        case canopen::MessageType::kNmt: break;
        case canopen::MessageType::kSync: break;
        case canopen::MessageType::kRpdo1: break;
        case canopen::MessageType::kSdoRequest: {
          // Only a drive being configured is asked (or told of an abort).
          const auto phase = master_.node(static_cast<std::size_t>(m.what.node_index)).phase;
          check(phase == canopen::NodePhase::kConfiguring || phase == canopen::NodePhase::kFailed);
          break;
        }
        default: check(false);  // a master sends nothing else
      }
      enqueue(f, -1);
    }
    master_out_.clear();
    check_all(drive_count_);
  }

  void after_drive(std::size_t d, std::uint8_t act) {
    canopen::SimulatedDrive& drive = drives_[d];
    canopen::NodeList<1> self;
    check(self.add(drive.node()) == canopen::Status::kOk);
    for (std::size_t i = 0; i < drive_out_[d].size(); ++i) {
      const Frame& f = drive_out_[d][i];
      canopen::Message m;
      check(canopen::decode(f, self, m) == canopen::Status::kOk);
      switch (m.what.type) {
        case canopen::MessageType::kHeartbeat:
        case canopen::MessageType::kSdoResponse:
        case canopen::MessageType::kEmcy: break;
        case canopen::MessageType::kTpdo1:
          check(drive.nmt_state() == canopen::NmtState::kOperational);
          break;
        case canopen::MessageType::kTpdo2: {
          check(drive.nmt_state() == canopen::NmtState::kOperational);
          DriveState ds{};
          check(canopen::decode_statusword(m.tpdo2.statusword, ds) == canopen::Status::kOk);
          if (m.tpdo2.torque_actual_permille != 0) check(ds == DriveState::kOperationEnabled);
          break;
        }
        default: check(false);  // a drive sends nothing else
      }
      enqueue(f, static_cast<int>(d));
    }
    drive_out_[d].clear();
    check_drive_step(d, act);
    check_all(d);
  }

  // The state change of the drive a step acted on.
  void check_drive_step(std::size_t d, std::uint8_t act) {
    const DriveState before = shadow_[d].state;
    const DriveState after = drives_[d].state();
    const canopen::SimulatedDrive& drive = drives_[d];
    if (after != before) {
      bool ok = false;
      if ((act & kControlword) && controlword_edge(before, after)) ok = true;
      if ((act & kReboot) && after == DriveState::kSwitchOnDisabled) ok = true;
      if ((act & kFaults) && after == DriveState::kFault) ok = true;
      if ((act & kTicks) && before == DriveState::kOperationEnabled && after == DriveState::kFault)
        ok = true;
      check(ok);
      // Operation enabled only by an enable-operation command (from ready to switch on or switched on).
      if (after == DriveState::kOperationEnabled) {
        std::uint32_t cw = 0;
        check(drive.objects().get(canopen::object::kControlword, 0, cw));
        check(canopen::decode_controlword(static_cast<std::uint16_t>(cw)) ==
              canopen::Command::kEnableOperation);
      }
    }
  }

  // A step on drive d: its invariants; the master and the other drives cannot have changed.
  void check_all(std::size_t acted) {
    for (std::size_t d = 0; d < drive_count_; ++d) {
      if (d == acted) {
        check_drive(d);
      } else {
        check(drives_[d].state() == shadow_[d].state);  // no drive changes untouched
      }
    }
    if (acted == drive_count_) check_master();
  }

  void check_drive(std::size_t d) {
    const canopen::SimulatedDrive& drive = drives_[d];
    DriveState decoded{};
    check(canopen::decode_statusword(drive.statusword(), decoded) == canopen::Status::kOk &&
          decoded == drive.state());
    const bool enabled = drive.state() == DriveState::kOperationEnabled;
    check(drive.brake_engaged() == !enabled);
    // Torque only in operation enabled and CST mode: never in fault, never after one until the
    // drive went through switch on disabled and the enabling sequence again (the edges above).
    if (drive.applied_torque_permille() != 0) {
      std::uint32_t mode = 0;
      check(drive.objects().get(canopen::object::kModesOfOperationDisplay, 0, mode));
      check(enabled && drive.torque_enabled() &&
            static_cast<std::int8_t>(mode) == canopen::object::kModeCyclicSynchronousTorque);
    }
    if (!enabled) check(!drive.torque_enabled());
    shadow_[d].state = drive.state();
  }

  // The master: the first fault is kept, phases only move forward, counters only grow.
  void check_master() {
    const canopen::BusFaultInfo& f = master_.fault();
    if (faulted_before_step_) {
      check(f.fault == first_fault_.fault && f.node == first_fault_.node &&
            f.detail == first_fault_.detail);
    }
    if (f.fault != canopen::BusFault::kNone) {
      check(f.node == 0 || master_.nodes().contains(f.node));
      first_fault_ = f;
      faulted_before_step_ = true;
    }
    check(master_.malformed_frames() >= malformed_ && master_.foreign_frames() >= foreign_ &&
          master_.bus_warnings() >= bus_warnings_);
    malformed_ = master_.malformed_frames();
    foreign_ = master_.foreign_frames();
    bus_warnings_ = master_.bus_warnings();

    bool scaled = true;
    for (std::size_t i = 0; i < master_.size(); ++i) {
      const auto& n = master_.node(i);
      NodeShadow& s = node_[i];
      using enum canopen::NodePhase;
      if (n.phase != s.phase) {
        const bool forward =
            (s.phase == kSilent && n.phase == kBooted) ||
            (s.phase == kBooted && n.phase == kConfiguring) ||
            (s.phase == kConfiguring && (n.phase == kConfigured || n.phase == kFailed));
        check(forward);
        if (n.phase == kConfigured) {  // the heartbeat timeout runs from here
          s.heartbeat_known = true;
          s.heartbeat_us = now_us_;
        }
        s.phase = n.phase;
      }
      if (n.phase == kConfigured) check(canopen::validate(n.scaling) == canopen::Status::kOk);
      check(n.tpdo1_seen == s.tpdo_known);
      scaled = scaled && n.scaling.encoder_increments != 0 && n.scaling.motor_revolutions != 0;
    }
    JointVector q_rad;
    JointVector dq_radps;
    const bool have_state = master_.joint_state(q_rad, dq_radps);
    check(have_state == scaled);
    if (have_state) {
      for (std::size_t i = 0; i < master_.size(); ++i)
        check(std::isfinite(q_rad.v[i]) && std::isfinite(dq_radps.v[i]));
    }
    bool all_configured = master_.size() > 0;
    for (std::size_t i = 0; i < master_.size(); ++i)
      all_configured = all_configured && master_.node(i).phase == canopen::NodePhase::kConfigured;
    if (all_configured) check(master_.first_silent_node() == 0);
  }

  void enqueue(const Frame& f, int sender) {
    check(f.id <= can::kMaxStandardId && f.dlc <= can::kMaxDlc);
    if (queued_ == bus_.size()) return;  // a full bus loses the frame, like a full transmit queue
    bus_[(head_ + queued_) % bus_.size()] = QueuedFrame{f, sender};
    ++queued_;
  }
  QueuedFrame dequeue() {
    const QueuedFrame q = bus_[head_];
    head_ = (head_ + 1) % bus_.size();
    --queued_;
    return q;
  }
  // Every participant but the sender receives the frame, as on a CAN bus; a drive not yet booted
  // is not on the bus (kFrameToDrive still reaches it).
  void deliver(const QueuedFrame& q) {
    if (q.sender != -1) deliver_to_master(q.frame);
    for (std::size_t d = 0; d < drive_count_; ++d) {
      if (static_cast<int>(d) != q.sender && powered_[d]) deliver_to_drive(d, q.frame);
    }
  }
  void route_all() {
    for (int budget = 256; budget > 0 && queued_ > 0; --budget) deliver(dequeue());
  }
  void route_one(std::uint8_t how) {
    if (queued_ == 0) return;
    const QueuedFrame q = dequeue();
    switch (how) {
      case 0: deliver(q); break;
      case 1: break;  // lost
      case 2:
        deliver(q);
        deliver(q);
        break;
      default: enqueue(q.frame, q.sender); break;  // overtaken by the others
    }
  }

  std::size_t drive_count_ = 1;
  canopen::Cia402BusConfig master_cfg_{};
  Master master_;
  std::array<canopen::SimulatedDrive, kMaxDrives> drives_;
  bus::BusOutbox master_out_;
  std::array<can::Outbox<>, kMaxDrives> drive_out_{};
  std::array<DriveShadow, kMaxDrives> shadow_{};
  std::array<bool, kMaxDrives> powered_{};
  std::array<NodeShadow, kMaxMasterNodes> node_{};
  std::array<QueuedFrame, 64> bus_{};
  std::size_t head_ = 0;
  std::size_t queued_ = 0;
  std::uint64_t now_us_ = 0;
  bool cycles_begun_ = false;  // a begin_cycle() was made (the master's TPDO1 clock runs)
  JointVector torque_Nm_{};
  canopen::BusFaultInfo first_fault_{};
  bool faulted_before_step_ = false;
  std::uint32_t malformed_ = 0;
  std::uint32_t foreign_ = 0;
  std::uint32_t bus_warnings_ = 0;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reader r{data, size};
  Harness h(read_setup(r));
  h.run(r);
  return 0;
}
