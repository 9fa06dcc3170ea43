// minorctl-plant: plays one drive per joint (CiA 402, ODrive CAN Simple or MIT mode: --protocol)
// and the arm on SocketCAN interfaces (one per bus: --iface, --buses), so that minorctl-ctrl runs
// against it in closed loop (hardware in the loop on vcan). The drives follow docs/protocol.md; the arm is integrated with
// the same model and RK4 as minorctl-sim (plant::ArmPlant).
//   --arm      : planar3 (the paper's 3R, default), panda or iiwa14 (tools/arm_choice.hpp), one drive
//                per joint; each starts at its default scenario's pose for --task position|pose
//                (tools/arm_choice.hpp), with --gravity along -y (planar) or -z (spatial), as
//                minorctl-ctrl's.
//   --urdf FILE --base LINK --tip LINK : a 7-joint arm read from a URDF in place of --arm (the
//                controller's same flags), started at --q0 (it has no default).
//   --lockstep : simulated time advances one period per cycle. CiA 402: TPDO1 with the state at
//                t_k at a SYNC, then wait for every operational node's RPDO1 (wall-clock
//                timeout), then integrate; with several buses, once every bus had its SYNC and
//                every RPDO1 (a bus's next SYNC waits for that). ODrive, MIT: once every joint
//                on every bus holds a command, integrate, then every joint's feedback
//                ("Lockstep without SYNC").
//   real time  : the arm is integrated on the wall clock every period; a CiA 402 RPDO1 takes
//                effect at the next SYNC, as drives do; ODrive and MIT drives act on arrival.
// --first-reply-delay S: the drives' frames from the first one received on are held for S, then
//                sent at once in order (docs/protocol.md, "Which cycle a reply answers").
// Readiness: --ready-file PATH (docs/hil.md): removed at start, then written in one rename once the
// drives are on the bus (CiA 402: after their boot-up frames), one line
// "ready pid=P protocol=NAME iface=IFACES mode=lockstep|realtime period_s=T"; callers wait for it.
// Exit status: 0 stopped by SIGINT/SIGTERM or --run-for, 1 CAN error (or a diverged arm for
// ODrive and MIT; --ready-file not writable), 2 bad flags.
#include <unistd.h>
#include <CLI/CLI.hpp>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "minorctl/bus/bus_group.hpp"
#include "minorctl/bus/drive_bus.hpp"
#include "minorctl/canopen/simulated_drives.hpp"
#include "minorctl/engine/engine_flags.hpp"
#include "minorctl/minorctl.hpp"
#include "minorctl/mit/simulated_motors.hpp"
#include "minorctl/odrive/simulated_axes.hpp"
#include "minorctl/platform/socketcan.hpp"
#include "minorctl/platform/socketcan_set.hpp"
#include "minorctl/tools/arm_choice.hpp"
#include "minorctl/tools/can_buses.hpp"
#include "minorctl/tools/command_line.hpp"
#include "minorctl/tools/cycle_timing.hpp"
#include "minorctl/tools/drive_flags.hpp"
#include "minorctl/tools/node_flags.hpp"
#include "minorctl/urdf/read_arm.hpp"

namespace {

using namespace minorctl;
// The arms the plant serves; a spatial arm's task dimension does not matter to its dynamics.
using Planar3 = PlanarArm<3, double>;
using Serial7 = SerialArm<7, 3, double>;

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

std::uint32_t now_us() { return static_cast<std::uint32_t>(tools::monotonic_ns() / 1000); }

// A drive's state for the --log CSV: the CiA 402 state, the ODrive axis state, the MIT mode.
int state_code(const canopen::SimulatedDrive& d) { return static_cast<int>(d.state()); }
int state_code(const odrive::SimulatedAxis& a) { return a.axis_state(); }
int state_code(const mit::SimulatedMotor& m) { return static_cast<int>(m.mode()); }

// The arm and the drives of one protocol on every bus: bus b's drives serve map's joints of b.
template <typename Arm, typename Drives>
struct Plant {
  static_assert(std::is_same_v<typename Arm::Scalar, double>, "the drives take double vectors");
  static constexpr int kN = Arm::kJoints;

  Plant(std::unique_ptr<engine::PlantEngine<kN>> engine, const bus::BusJointMap<>& joint_map,
        platform::SocketCanSet& set)
      : arm_plant(std::move(engine)), map(joint_map), can(set), sides(joint_map.buses()) {}

  struct Side {
    Drives drives;
    bus::BusOutbox out;
    bool awaiting = false;  // lockstep, CiA 402: this cycle's SYNC answered, its RPDO1s due
    bool deferred_sync =
        false;  // lockstep, CiA 402: the next cycle's SYNC came first; answered after the step
    std::uint32_t sync_us = 0;
  };

  std::unique_ptr<engine::PlantEngine<kN>> arm_plant;  // the arm: --engine, the model error
  bus::BusJointMap<> map;
  platform::SocketCanSet& can;
  std::vector<Side> sides;
  std::vector<std::string> ifaces;
  std::FILE* log = nullptr;
  double t_s = 0;
  double period_s = 0.002;
  std::uint32_t send_failures = 0;

  // --first-reply-delay: from the hold_from_frame-th frame received (--hold-from-frame, default
  // the first), for delay_us, every frame the drives send is held, then all of them go out at
  // once, in order (a slow drive or simulator at start).
  std::uint32_t first_reply_delay_us = 0;
  std::uint32_t hold_from_frame = 1;
  std::uint32_t frames_heard = 0;
  bool heard = false;
  std::uint32_t heard_us = 0;
  std::vector<std::pair<std::size_t, can::Frame>> held;
  void on_received(std::uint32_t at_us) {
    if (heard || ++frames_heard < hold_from_frame) return;
    heard = true;
    heard_us = at_us;
  }
  void flush() {
    const bool holding = first_reply_delay_us > 0 && heard &&
                         static_cast<std::uint32_t>(now_us() - heard_us) < first_reply_delay_us;
    if (holding) {
      for (std::size_t b = 0; b < sides.size(); ++b) {
        for (std::size_t i = 0; i < sides[b].out.size(); ++i) held.emplace_back(b, sides[b].out[i]);
        sides[b].out.clear();
      }
      return;
    }
    for (const auto& [b, f] : held) send_failures += can[b].send(f) == can::IoStatus::kOk ? 0u : 1u;
    held.clear();
    for (std::size_t b = 0; b < sides.size(); ++b)
      send_failures += static_cast<std::uint32_t>(sides[b].out.flush(can[b]));
  }
  const Vec<double, kN>& q() const { return arm_plant->q_rad(); }
  const Vec<double, kN>& dq() const { return arm_plant->dq_radps(); }
  // Bus b's joints of the arm's state.
  void state_on(std::size_t b, Vec<double, kN>& qb, Vec<double, kN>& dqb) const {
    qb.setZero();
    dqb.setZero();
    map.gather(b, q(), qb);
    map.gather(b, dq(), dqb);
  }
  // Bus b's drives report the arm's state (lockstep: the replies of this step).
  void send_feedback(std::size_t b) {
    Vec<double, kN> qb, dqb;
    state_on(b, qb, dqb);
    sides[b].drives.send_feedback(qb, dqb, sides[b].out);
  }
  template <typename F>
  void with_state(std::size_t b, F f) {
    Vec<double, kN> qb, dqb;
    state_on(b, qb, dqb);
    f(sides[b], qb, dqb);
  }
  bool all_commanded() const {
    for (const Side& s : sides) {
      if (!s.drives.all_commanded()) return false;
    }
    return true;
  }
  std::uint32_t malformed_frames() const {
    return sum([](const Drives& d) { return d.malformed_frames(); });
  }
  std::uint32_t unexpected_frames() const {
    return sum([](const Drives& d) { return d.unexpected_frames(); });
  }
  template <typename C>
  std::uint32_t sum(C c) const {
    std::uint32_t n = 0;
    for (const Side& s : sides) n += c(s.drives);
    return n;
  }
  // The drive of joint j.
  const auto& drive(std::size_t j) const { return sides[map.bus_of(j)].drives[map.local(j)]; }

  // One period with the torque the drives apply; false when the arm diverged (it stays where it was).
  bool integrate() {
    Vec<double, kN> tau = Vec<double, kN>::Zero();
    unsigned braked = 0;
    for (std::size_t b = 0; b < sides.size(); ++b) {
      Vec<double, kN> qb, dqb, tb = Vec<double, kN>::Zero();
      state_on(b, qb, dqb);
      sides[b].drives.torques_Nm(qb, dqb, tb);
      map.scatter(b, tb, tau);
      braked |= map.arm_mask(b, sides[b].drives.braked_mask());
    }
    const bool ok = arm_plant->step(tau, braked, period_s);
    t_s += period_s;
    if (log) {
      std::fprintf(log, "%.6f", t_s);
      for (int j = 0; j < kN; ++j) std::fprintf(log, ",%.9g", q()[j]);
      for (int j = 0; j < kN; ++j) std::fprintf(log, ",%.9g", dq()[j]);
      for (int j = 0; j < kN; ++j) std::fprintf(log, ",%.9g", tau[j]);
      for (std::size_t j = 0; j < static_cast<std::size_t>(kN); ++j)
        std::fprintf(log, ",%d", state_code(drive(j)));
      std::fprintf(log, ",%u\n", braked);
    }
    return ok;
  }
};

struct PlantOptions {
  bool lockstep = false;
  double period_s = 0.002;
  double run_for_s = 0;
  std::string ready_path;  // --ready-file, "" for none
  std::string ready_line;  // what it holds
};

// --ready-file: the line goes to PATH.tmp, then a rename onto PATH, so a caller that sees the file
// sees all of it. False (with a message) when it cannot be written.
bool signal_ready(const PlantOptions& o) {
  if (o.ready_path.empty()) return true;
  const std::string tmp = o.ready_path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  const bool written = f != nullptr && std::fputs(o.ready_line.c_str(), f) >= 0;
  const bool closed = f != nullptr && std::fclose(f) == 0;
  if (!written || !closed || std::rename(tmp.c_str(), o.ready_path.c_str()) != 0) {
    std::fprintf(stderr, "minorctl-plant: error: --ready-file: cannot write '%s'\n",
                 o.ready_path.c_str());
    return false;
  }
  return true;
}

// The flags past the arm and the drive flags, as parsed.
struct PlantFlags {
  bool lockstep = false;
  double period_s = 0.002;
  std::vector<double> rated_torque_Nm{200};  // one for every drive, or one per joint
  int rpdo_timeout_periods = 10;
  double lockstep_timeout_s = 0.5;
  double heartbeat_s = 0.1;
  double estimate_period_s = 0;
  double run_for_s = 0;
  double first_reply_delay_s = 0;
  std::uint32_t hold_from_frame = 1;
  std::string log_path;
  std::string ready_path;
};

// The --log CSV header for N joints: t,q1..qN,dq1..dqN,tau1..tauN,state1..stateN,braked_mask.
std::string log_header(int joints) {
  std::string h = "t";
  for (const char* name : {"q", "dq", "tau", "state"}) {
    for (int j = 1; j <= joints; ++j) h += std::string(",") + name + std::to_string(j);
  }
  return h + ",braked_mask\n";
}

// Waits for the next frame on any bus: up to 1 ms, in real time no later than the next step.
can::IoStatus receive(platform::SocketCanSet& can, can::Received& rx, std::size_t& b, bool lockstep,
                      std::int64_t next_step_ns) {
  std::int32_t wait_us = 1000;
  if (!lockstep) {
    const std::int64_t left_ns = next_step_ns - tools::monotonic_ns();
    wait_us = static_cast<std::int32_t>(
        std::max<std::int64_t>(0, std::min<std::int64_t>(left_ns / 1000, 1000)));
  }
  return can.receive(rx, b, wait_us);
}

// CiA 402: SYNC-driven (docs/protocol.md). Lockstep: at a SYNC the drives latch and send TPDO1 with
// the state at t_k; once every bus had its SYNC and every operational drive's RPDO1 came (or a
// wall-clock timeout from a SYNC), the arm advances one period. A bus's next SYNC that comes
// before the other buses' RPDO1s (the sockets are read in turn) is answered after that step. Real
// time: the arm advances on the wall clock; an RPDO1 takes effect at the next SYNC, as drives do.
template <typename Arm>
int run_cia402(Plant<Arm, canopen::SimulatedDrives<>>& p, const PlantOptions& o) {
  using Side = typename Plant<Arm, canopen::SimulatedDrives<>>::Side;
  const bool lockstep = o.lockstep;
  const std::uint32_t start_us = now_us();
  for (auto& s : p.sides) s.drives.boot(start_us, s.out);
  p.flush();
  if (!signal_ready(o)) return 1;  // the boot-up frames are out: the drives are on the bus
  tools::PeriodicClock clock(static_cast<std::int64_t>(o.period_s * 1e9));
  std::int64_t next_step_ns = tools::monotonic_ns() + clock.period_ns();
  std::uint64_t syncs = 0;
  int exit_status = 0;
  auto integrate = [&]() {
    // A diverged arm cannot be reported: every drive faults, the arm stays where it was.
    if (!p.integrate()) {
      for (auto& s : p.sides)
        s.drives.fault_all(canopen::emcy_code::kGeneric, canopen::error_register::kGeneric, s.out);
    }
  };
  auto answer_sync = [&](std::size_t b, std::uint32_t at_us) {
    p.send_feedback(b);
    p.sides[b].awaiting = true;
    p.sides[b].sync_us = at_us;
  };
  // Lockstep: every bus's RPDO1s take effect, the arm steps, the held-back SYNCs are answered.
  auto step_all = [&](std::uint32_t at_us) {
    for (auto& s : p.sides) s.drives.latch(s.out);
    integrate();
    for (auto& s : p.sides) s.awaiting = false;
    for (std::size_t b = 0; b < p.sides.size(); ++b) {
      if (!p.sides[b].deferred_sync) continue;
      p.sides[b].deferred_sync = false;
      answer_sync(b, at_us);
    }
  };
  auto every_bus_commanded = [&]() {
    for (const Side& s : p.sides) {
      if (!s.awaiting || !s.drives.all_commanded()) return false;
    }
    return true;
  };
  while (!g_stop) {
    const std::uint32_t t_us = now_us();
    if (o.run_for_s > 0 && static_cast<double>(t_us - start_us) > o.run_for_s * 1e6) break;
    can::Received rx;
    std::size_t b = 0;
    const can::IoStatus st = receive(p.can, rx, b, lockstep, next_step_ns);
    if (st == can::IoStatus::kOk && rx.event == can::BusEvent::kNone) {
      const std::uint32_t rx_us = now_us();
      p.on_received(rx_us);
      Side& side = p.sides[b];
      if (side.drives.on_frame(rx.frame, rx_us, side.out)) {
        ++syncs;
        if (!lockstep) {
          side.drives.latch(side.out);  // synchronous RPDOs take effect at SYNC
          p.send_feedback(b);
        } else if (!side.awaiting) {
          answer_sync(b, rx_us);
        } else if (!side.drives.all_commanded()) {
          step_all(rx_us);  // a SYNC before all RPDO1s of this bus: apply what came, integrate
          if (!side.awaiting) answer_sync(b, rx_us);
        } else {
          side.deferred_sync = true;  // this bus is done, another one is not yet
        }
      }
      if (lockstep && every_bus_commanded()) step_all(rx_us);
    } else if (st == can::IoStatus::kOk) {
      // A bus event (error frame): drives on a real bus would see it too; nothing to do here.
    } else if (st != can::IoStatus::kTimeout) {
      std::fprintf(stderr, "minorctl-plant: error: receive on %s failed: %s\n", p.ifaces[b].c_str(),
                   p.can[b].error_message());
      exit_status = 1;
      break;
    }
    const std::uint32_t tick_us = now_us();
    if (lockstep) {
      bool timed_out = false;
      for (const Side& s : p.sides) {
        timed_out = timed_out || (s.awaiting && static_cast<std::uint32_t>(tick_us - s.sync_us) >=
                                                    s.drives[0].config().rpdo_timeout_us);
      }
      if (timed_out) {
        // The RPDO timeout runs from the SYNC; the drives whose RPDO1 did not come fault.
        for (auto& s : p.sides) {
          if (!s.awaiting) continue;
          for (auto& d : s.drives) {
            if (d.state() == canopen::DriveState::kOperationEnabled && !d.has_pending_rpdo()) {
              d.fault(canopen::emcy_code::kRpdoTimeout, canopen::error_register::kCommunication,
                      s.out);
            }
          }
        }
        step_all(tick_us);
      }
    }
    for (auto& s : p.sides) {
      // In lockstep the drive's own RPDO timeout would fire during the wait above; it is handled there.
      if (lockstep && s.awaiting) continue;
      for (auto& d : s.drives) d.tick(tick_us, s.out);
    }
    if (!lockstep && tools::monotonic_ns() >= next_step_ns) {
      integrate();
      next_step_ns += clock.period_ns();
    }
    p.flush();
  }
  std::uint32_t faults = 0;
  for (const auto& s : p.sides) faults += s.drives.faults();
  std::fprintf(stderr,
               "minorctl-plant: stopped after %.3f s simulated, %llu SYNC; malformed frames %u, "
               "unexpected frames %u, "
               "drive faults %u, send failures %u\n",
               p.t_s, static_cast<unsigned long long>(syncs), p.malformed_frames(),
               p.unexpected_frames(), faults, p.send_failures);
  for (std::size_t b = 0; b < p.sides.size(); ++b) {
    const std::string on = p.sides.size() > 1 ? " on " + p.ifaces[b] : "";
    for (const auto& d : p.sides[b].drives) {
      std::fprintf(
          stderr,
          "minorctl-plant: node %u%s: state %d, torque %d permille, faults %u, last fault EMCY "
          "0x%04X%s\n",
          d.node(), on.c_str(), static_cast<int>(d.state()), d.applied_torque_permille(),
          d.faults(), d.last_fault_code(),
          d.last_fault_code() == canopen::emcy_code::kRpdoTimeout ? " (RPDO timeout)" : "");
    }
  }
  return exit_status;
}

// ODrive and MIT mode: no SYNC (docs/protocol.md, "Lockstep without SYNC"). Lockstep: once every
// drive in its torque state on every bus holds a command, the arm advances one period and every
// drive sends its feedback. Real time: the arm advances on the wall clock and the drives report
// it on their own (ODrive: estimates on its timer; MIT: a reply to every command).
template <typename Arm, typename Drives>
int run_commanded(Plant<Arm, Drives>& p, const PlantOptions& o) {
  using Side = typename Plant<Arm, Drives>::Side;
  constexpr int kN = Arm::kJoints;
  const std::uint32_t start_us = now_us();
  for (std::size_t b = 0; b < p.sides.size(); ++b) {
    p.with_state(b, [&](Side& s, const Vec<double, kN>& qb, const Vec<double, kN>& dqb) {
      s.drives.set_state(qb, dqb);
      s.drives.boot(start_us, s.out);
    });
  }
  p.flush();
  if (!signal_ready(o)) return 1;  // the drives listen and answer from here on
  tools::PeriodicClock clock(static_cast<std::int64_t>(o.period_s * 1e9));
  std::int64_t next_step_ns = tools::monotonic_ns() + clock.period_ns();
  std::uint64_t steps = 0;
  int exit_status = 0;
  auto integrate = [&]() {
    ++steps;
    if (p.integrate()) return true;
    std::fprintf(
        stderr,
        "minorctl-plant: error: the arm diverged at t = %.3f s; stopping the drives' plant\n",
        p.t_s);
    exit_status = 1;
    return false;
  };
  while (!g_stop && exit_status == 0) {
    const std::uint32_t t_us = now_us();
    if (o.run_for_s > 0 && static_cast<double>(t_us - start_us) > o.run_for_s * 1e6) break;
    can::Received rx;
    std::size_t b = 0;
    const can::IoStatus st = receive(p.can, rx, b, o.lockstep, next_step_ns);
    if (st == can::IoStatus::kOk && rx.event == can::BusEvent::kNone) {
      p.on_received(now_us());
      p.sides[b].drives.on_frame(rx.frame, now_us(), p.sides[b].out);
      if (o.lockstep) {
        p.with_state(b, [&](Side& s, const Vec<double, kN>& qb, const Vec<double, kN>& dqb) {
          s.drives.answer_at_rest(qb, dqb, s.out);
          s.drives.send_first_feedback(qb, dqb, s.out);
        });
        if (p.all_commanded() && integrate()) {
          for (std::size_t k = 0; k < p.sides.size(); ++k) p.send_feedback(k);
        }
      }
    } else if (st != can::IoStatus::kOk && st != can::IoStatus::kTimeout) {
      std::fprintf(stderr, "minorctl-plant: error: receive on %s failed: %s\n", p.ifaces[b].c_str(),
                   p.can[b].error_message());
      exit_status = 1;
      break;
    }
    if (!o.lockstep && tools::monotonic_ns() >= next_step_ns) {
      if (integrate()) {
        for (std::size_t k = 0; k < p.sides.size(); ++k) {
          p.with_state(k, [](Side& s, const Vec<double, kN>& qb, const Vec<double, kN>& dqb) {
            s.drives.set_state(qb, dqb);
          });
        }
      }
      next_step_ns += clock.period_ns();
    }
    for (auto& s : p.sides) s.drives.tick(now_us(), s.out);
    p.flush();
  }
  std::fprintf(stderr,
               "minorctl-plant: stopped after %.3f s simulated, %llu steps; malformed frames %u, "
               "unexpected frames %u, "
               "send failures %u\n",
               p.t_s, static_cast<unsigned long long>(steps), p.malformed_frames(),
               p.unexpected_frames(), p.send_failures);
  Vec<double, kN> tau = Vec<double, kN>::Zero();
  for (std::size_t b = 0; b < p.sides.size(); ++b) {
    Vec<double, kN> qb, dqb, tb = Vec<double, kN>::Zero();
    p.state_on(b, qb, dqb);
    p.sides[b].drives.torques_Nm(qb, dqb, tb);
    p.map.scatter(b, tb, tau);
  }
  for (std::size_t j = 0; j < static_cast<std::size_t>(kN); ++j) {
    std::fprintf(stderr, "minorctl-plant: joint %zu: state %d, torque %.3f N m\n", j + 1,
                 state_code(p.drive(j)), tau[static_cast<int>(j)]);
  }
  return exit_status;
}

// Everything past the flags for one arm: the sockets, the log, the drives of the protocol, the run.
// The flags are checked already (main), so a bad flag never waits for a socket.
template <typename Arm>
int run_plant(const Arm& arm, const JointState<Arm>& initial, const std::string& arm_name,
              tools::DriveFlags& drive_flags, const engine::EngineFlags& engine_flags,
              const PlantFlags& f) {
  constexpr int kN = Arm::kJoints;
  std::string error;
  // Built before a socket opens, so a bad --engine or model error exits 2 first; the Plant of the
  // protocol below takes it.
  std::unique_ptr<engine::PlantEngine<kN>> arm_engine =
      engine::make_engine(engine_flags, arm_name, arm, initial, f.period_s, error);
  if (!arm_engine) {
    std::fprintf(stderr, "minorctl-plant: error: %s\n", error.c_str());
    return 2;
  }
  tools::CanBuses sockets;
  if (!sockets.open(drive_flags.ifaces, error)) {
    std::fprintf(stderr, "minorctl-plant: error: %s\n", error.c_str());
    return 1;
  }
  platform::SocketCanSet& can = sockets.set();
  std::FILE* log = nullptr;
  if (!f.log_path.empty()) {
    log = std::fopen(f.log_path.c_str(), "w");
    if (!log) {
      std::fprintf(stderr, "minorctl-plant: error: --log: cannot write '%s'\n", f.log_path.c_str());
      return 2;
    }
    std::fputs(log_header(kN).c_str(), log);
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const bool lockstep = f.lockstep;
  const double period_s = f.period_s;
  PlantOptions o{lockstep, period_s, f.run_for_s, f.ready_path, ""};
  // The drives' own watchdog: in lockstep on the wall clock (as long as a cycle may wait), else periods.
  const std::uint32_t watchdog_us =
      lockstep ? static_cast<std::uint32_t>(f.lockstep_timeout_s * 1e6)
               : static_cast<std::uint32_t>(f.rpdo_timeout_periods * period_s * 1e6);
  std::string on;
  for (std::size_t b = 0; b < drive_flags.ifaces.size(); ++b)
    on += (b > 0 ? "," : "") + drive_flags.ifaces[b];
  std::fprintf(stderr, "minorctl-plant: %d %s drives on %s (%s, %s, period %.4f s, %s engine%s)\n",
               kN, drive_flags.protocol_name.c_str(), on.c_str(), arm_name.c_str(),
               lockstep ? "lockstep" : "real time", period_s, engine_flags.engine.c_str(),
               engine_flags.model_error() ? ", model error" : "");
  char ready[320];
  std::snprintf(ready, sizeof ready, "ready pid=%ld protocol=%s iface=%s mode=%s period_s=%.6g\n",
                static_cast<long>(getpid()), drive_flags.protocol_name.c_str(), on.c_str(),
                lockstep ? "lockstep" : "realtime", period_s);
  o.ready_line = ready;
  auto setup = [&](auto& p) {
    p.ifaces = drive_flags.ifaces;
    p.period_s = period_s;
    p.log = log;
    p.first_reply_delay_us = static_cast<std::uint32_t>(f.first_reply_delay_s * 1e6);
    p.hold_from_frame = f.hold_from_frame;
  };
  int status = 0;
  if (drive_flags.protocol == bus::Protocol::kODrive) {
    Plant<Arm, odrive::SimulatedAxes<>> p(std::move(arm_engine), drive_flags.map, can);
    setup(p);
    for (std::size_t j = 0; j < static_cast<std::size_t>(kN); ++j) {
      odrive::SimulatedAxisConfig ac;
      ac.node = static_cast<std::uint8_t>(drive_flags.node_ids[j]);
      ac.heartbeat_period_us = static_cast<std::uint32_t>(f.heartbeat_s * 1e6);
      ac.estimate_period_us =
          lockstep ? 0u
                   : static_cast<std::uint32_t>(
                         (f.estimate_period_s > 0 ? f.estimate_period_s : period_s) * 1e6);
      ac.watchdog_timeout_us = watchdog_us;
      (void)p.sides[drive_flags.map.bus_of(j)].drives.add(
          ac, odrive::Gearing<double>{drive_flags.ratio(j), drive_flags.sign(j)});
    }
    status = run_commanded(p, o);
  } else if (drive_flags.protocol == bus::Protocol::kMit) {
    Plant<Arm, mit::SimulatedMotors<>> p(std::move(arm_engine), drive_flags.map, can);
    setup(p);
    for (std::size_t j = 0; j < static_cast<std::size_t>(kN); ++j) {
      mit::SimulatedMotorConfig mc;
      mc.motor_id = static_cast<std::uint8_t>(drive_flags.node_ids[j]);
      mc.ranges = drive_flags.ranges_of(j);
      mc.lockstep = lockstep;
      mc.command_timeout_us = watchdog_us;
      (void)p.sides[drive_flags.map.bus_of(j)].drives.add(
          mc, mit::MotorGearing{static_cast<float>(drive_flags.ratio(j)), drive_flags.sign(j)});
    }
    status = run_commanded(p, o);
  } else {
    Plant<Arm, canopen::SimulatedDrives<>> p(std::move(arm_engine), drive_flags.map, can);
    setup(p);
    for (std::size_t b = 0; b < drive_flags.ifaces.size(); ++b) {
      canopen::NodeList<bus::kMaxJointsPerBus> nodes;
      const std::vector<int> ids = drive_flags.nodes_on(b);
      const std::vector<std::size_t> joints = drive_flags.joints_on(b);  // in the order of ids
      if (!tools::build_node_list(ids, ids.size(), nodes, error)) {
        std::fprintf(stderr, "minorctl-plant: error: %s\n", error.c_str());
        return 2;
      }
      for (std::size_t i = 0; i < nodes.size(); ++i) {
        canopen::SimulatedDriveConfig dc;
        dc.node = nodes[i];
        const double rated_Nm =
            f.rated_torque_Nm.size() == 1 ? f.rated_torque_Nm[0] : f.rated_torque_Nm[joints[i]];
        dc.rated_torque_mNm = static_cast<std::uint32_t>(rated_Nm * 1000.0 + 0.5);
        dc.heartbeat_ms = static_cast<std::uint16_t>(f.heartbeat_s * 1000.0 + 0.5);
        // In lockstep the RPDO timeout is on the wall clock, measured from the SYNC that asked.
        dc.rpdo_timeout_us = watchdog_us;
        (void)p.sides[b].drives.add(dc);
      }
    }
    status = run_cia402(p, o);
  }
  if (log) std::fclose(log);
  return status;
}

// The start pose: --q0 in degrees, or the arm's default in radians when it was not given.
template <typename Arm>
JointState<Arm> initial_state(const std::vector<double>& q0_deg,
                              const typename Arm::JointVector& default_rad) {
  const double deg = M_PI / 180.0;
  JointState<Arm> initial{};
  if (q0_deg.empty()) {
    initial.q_rad = default_rad;
  } else {
    for (int j = 0; j < Arm::kJoints; ++j)
      initial.q_rad[j] = q0_deg[static_cast<std::size_t>(j)] * deg;
  }
  initial.dq_radps.setZero();
  return initial;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "minorctl-plant: simulated drives (CiA 402, ODrive CAN Simple or MIT mode) and the arm on a "
      "CAN interface",
      "minorctl-plant"};
  PlantFlags f;
  std::string arm_name = "planar3";
  std::string task_name = "position";
  double gravity = 9.81;
  std::vector<double> q0_deg;  // empty: the arm's default
  tools::DriveFlags drive_flags;
  engine::EngineFlags engine_flags;
  app.add_option("--arm", arm_name, "planar3 (the paper's 3R) | panda | iiwa14")
      ->capture_default_str();
  app.add_option("--task", task_name,
                 "position | pose: whose default start the arm takes (the controller's --task)")
      ->capture_default_str();
  tools::ArmChoice choice;
  app.add_option("--urdf", choice.urdf,
                 "a 7-joint arm from this URDF instead of --arm (with --base, --tip and --q0; the "
                 "controller's flags)");
  app.add_option("--base", choice.base, "with --urdf: the chain's base link");
  app.add_option("--tip", choice.tip, "with --urdf: the chain's tip link");
  drive_flags.add_to(app);
  engine_flags.add_to(app);
  app.add_flag("--lockstep", f.lockstep,
               "advance simulated time one period per cycle (CiA 402: per SYNC; odrive, mit: once "
               "every joint holds a command)");
  app.add_option("--period", f.period_s, "integration period in s")
      ->capture_default_str()
      ->check(CLI::Range(1e-5, 0.1));
  app.add_option("--gravity", gravity, "gravity in m/s^2, along -y (planar) or -z (spatial arms)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  app.add_option(
         "--q0", q0_deg,
         "initial joint angles in degrees, one per joint, comma separated (default: planar3 "
         "140,-50,-10; panda, iiwa14 the start pose of their default scenario)")
      ->delimiter(',');
  app.add_option("--rated-torque", f.rated_torque_Nm,
                 "cia402: motor rated torque 0x6076 in N m, one value for every drive or one per "
                 "joint, comma separated")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::Range(0.001, 4e6));
  app.add_option("--rpdo-timeout", f.rpdo_timeout_periods,
                 "periods without a command before a drive's own watchdog acts, real time (cia402: "
                 "fault; odrive: IDLE "
                 "with WATCHDOG_TIMER_EXPIRED; mit: limp)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  app.add_option("--lockstep-timeout", f.lockstep_timeout_s,
                 "lockstep: wall-clock wait for the commands of a cycle (cia402: after a SYNC), "
                 "also the drives' watchdog, s")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 3600.0));
  app.add_option("--heartbeat", f.heartbeat_s,
                 "heartbeat period in s (cia402: the default of 0x1017; odrive: the axis's)")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 60.0));
  app.add_option("--estimate-period", f.estimate_period_s,
                 "odrive, real time: encoder estimate period in s (0: one per --period)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--run-for", f.run_for_s,
                 "exit after this many wall-clock seconds (0: until SIGINT/SIGTERM)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--first-reply-delay", f.first_reply_delay_s,
                 "hold every frame the drives send for this many s from the first frame they "
                 "receive, then send them all, in order (a drive or simulator slow at start)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--hold-from-frame", f.hold_from_frame,
                 "with --first-reply-delay: the hold begins at the K-th frame received, not the "
                 "first (the drives answer the controller's first K-1 frames in time)")
      ->capture_default_str()
      ->check(CLI::Range(1u, 1000000u));
  app.add_option("--log", f.log_path, "CSV of the plant state, one row per integration step");
  app.add_option("--ready-file", f.ready_path,
                 "readiness for callers: PATH is removed at start and, once the drives are on the "
                 "bus (cia402: after their "
                 "boot-up frames), written in one rename with the line 'ready pid=P protocol=NAME "
                 "iface=IFACES "
                 "mode=lockstep|realtime period_s=T'; wait for it to exist, not for a message");
  if (const auto status = tools::parse_command_line(app, argc, argv, "minorctl-plant"))
    return *status;
  // A file left by an earlier run must not pass for this one's readiness.
  if (!f.ready_path.empty()) std::remove(f.ready_path.c_str());
  // Every flag is checked here, before a socket opens.
  choice.arm = arm_name;
  choice.task = task_name;
  choice.arm_given = app.count("--arm") > 0;
  std::string error;
  if (!choice.build(error) || !tools::read_urdf_arm(choice, error) ||
      !drive_flags.build(static_cast<std::size_t>(choice.joints()), error)) {
    std::fprintf(stderr, "minorctl-plant: error: %s\n", error.c_str());
    return 2;
  }
  const std::size_t joints = static_cast<std::size_t>(choice.joints());
  if (!q0_deg.empty() && q0_deg.size() != joints) {
    std::fprintf(stderr,
                 "minorctl-plant: error: --q0: %zu angles needed (one per joint of %s), got %zu\n",
                 joints, choice.name().c_str(), q0_deg.size());
    return 2;
  }
  if (choice.from_urdf() && q0_deg.empty()) {
    std::fprintf(stderr, "minorctl-plant: error: the arm has no default start pose: give --q0\n");
    return 2;
  }
  for (double v : q0_deg) {
    if (!std::isfinite(v)) {
      std::fprintf(stderr, "minorctl-plant: error: --q0: angles must be finite\n");
      return 2;
    }
  }
  if (f.rated_torque_Nm.size() != 1 && f.rated_torque_Nm.size() != joints) {
    std::fprintf(stderr,
                 "minorctl-plant: error: --rated-torque: 1 value (every drive) or %zu (one per "
                 "joint of %s), got %zu\n",
                 joints, choice.name().c_str(), f.rated_torque_Nm.size());
    return 2;
  }

  switch (choice.kind) {
    case tools::ArmKind::kPlanar3: {
      // The paper's arm and start (Sec. 4), as minorctl-ctrl and minorctl-sim take them.
      const PlanarScenario<double, 3> scenario = paper_scenario<double>(gravity);
      return run_plant(scenario.arm, initial_state<Planar3>(q0_deg, scenario.q0_rad), arm_name,
                       drive_flags, engine_flags, f);
    }
    case tools::ArmKind::kSerial7Position:
    case tools::ArmKind::kSerial7Pose: {
      // The dynamics do not depend on the task; the start does (models/scenarios.hpp).
      Scenario<Serial7> scenario = tools::serial7_scenario<3>(choice);
      if (choice.kind == tools::ArmKind::kSerial7Pose)
        scenario.q0_rad = tools::serial7_scenario<6>(choice).q0_rad;
      // Along -z of the base frame, as minorctl-ctrl's --gravity (tools/scenario_flags.hpp).
      scenario.arm.chain.gravity_mps2 = {0.0, 0.0, -gravity};
      if (choice.from_urdf())  // MuJoCo loads the same file (--engine mujoco)
        engine_flags.urdf = {choice.urdf_text, choice.urdf, choice.base, choice.tip};
      return run_plant(scenario.arm, initial_state<Serial7>(q0_deg, scenario.q0_rad), choice.name(),
                       drive_flags, engine_flags, f);
    }
  }
  return 2;
}
