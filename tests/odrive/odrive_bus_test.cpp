// odrive::ODriveBus against odrive::SimulatedAxis on can::LoopbackBus: bring-up, enabling, cycles
// and the safe stop in lockstep and in real time, and each way the bus fails.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <string_view>
#include <vector>

#include "minorctl/can/loopback.hpp"
#include "minorctl/odrive/odrive_bus.hpp"
#include "minorctl/odrive/simulated_axis.hpp"
#include "minorctl/odrive/units.hpp"

namespace {

using namespace minorctl;
using namespace minorctl::odrive;

using Bus = ODriveBus<double, 8>;
using Vec = Eigen::Matrix<double, 3, 1>;
static_assert(bus::DriveBus<ODriveBus<double, 8>, Eigen::Matrix<double, 3, 1>>);

constexpr std::uint32_t kPeriodUs = 1000;
constexpr double kInertia = 0.01;  // kg m^2 at the joint

Bus::Config bus_config(std::size_t joints = 3) {
  Bus::Config c;
  const Gearing<double> gears[] = {{9.0, 1}, {9.0, -1}, {6.0, 1}};
  for (std::size_t i = 0; i < joints; ++i) {
    EXPECT_TRUE(c.add(JointConfig<double>{static_cast<std::uint8_t>(i + 1), gears[i % 3], 2.0}));
  }
  c.max_feedback_age_us = 500;  // lockstep: an estimate belongs to this cycle or is missing
  c.feedback_tolerance_cycles = 3;
  c.heartbeat_timeout_us = 250'000;
  c.enabling_timeout_us = 50'000;
  return c;
}

// Three independent 1-DOF inertias behind the axes, host on endpoint 0, axes on 1..4.
struct Rig {
  can::LoopbackBus<256, 5> wire;
  can::LoopbackBus<256, 5>::Endpoint host_ep = wire.endpoint<0>();
  std::vector<can::LoopbackBus<256, 5>::Endpoint> axis_ep{wire.endpoint<1>(), wire.endpoint<2>(),
                                                          wire.endpoint<3>(), wire.endpoint<4>()};
  Bus bus;
  std::vector<SimulatedAxis> axes;
  std::vector<Gearing<double>> gearing;  // of each axis's plant
  std::vector<double> q, dq;             // joint side
  std::vector<bool> silent;
  std::vector<bool> twice;          // lockstep: the axis sends each estimate twice
  std::vector<bool> late;           // its frames reach the wire one axes_run() later
  std::vector<can::Outbox<>> held;  // of the late axes
  bus::BusOutbox host_out;
  std::uint32_t now_us = 0;
  bool lockstep = true;

  Rig(const Bus::Config& c, std::vector<SimulatedAxisConfig> acfg,
      std::vector<Gearing<double>> gears)
      : bus(c), gearing(gears) {
    for (const auto& a : acfg) axes.emplace_back(a);
    q.assign(axes.size(), 0.0);
    dq.assign(axes.size(), 0.0);
    silent.assign(axes.size(), false);
    twice.assign(axes.size(), false);
    late.assign(axes.size(), false);
    held.resize(axes.size());
    for (std::size_t i = 0; i < axes.size(); ++i) {
      can::Outbox<> o;
      axes[i].boot(now_us, o);
      (void)o.flush(axis_ep[i]);
    }
  }

  void flush_host() { (void)host_out.flush(host_ep); }

  // A step of the plant for axis i of dt seconds, with the torque the axis applies.
  void integrate(std::size_t i, double dt) {
    double tau = 0;
    ASSERT_EQ(
        motor_Nm_to_joint_Nm(static_cast<double>(axes[i].applied_torque_Nm()), gearing[i], tau),
        Status::kOk);
    dq[i] += tau / kInertia * dt;
    q[i] += dq[i] * dt;
  }
  void set_motor_state(std::size_t i, bool send, can::Outbox<>& o) {
    double turns = 0, turnps = 0;
    ASSERT_EQ(joint_rad_to_motor_turns(q[i], gearing[i], turns), Status::kOk);
    ASSERT_EQ(joint_radps_to_motor_turnps(dq[i], gearing[i], turnps), Status::kOk);
    if (send)
      axes[i].send_feedback(static_cast<float>(turns), static_cast<float>(turnps), o);
    else
      axes[i].set_motor_state(static_cast<float>(turns), static_cast<float>(turnps));
  }

  // The axes take what is on the wire and run their timers; in lockstep the plant steps each
  // axis that holds a fresh command and sends its feedback, and sends the first feedback of an
  // axis that has just entered closed loop.
  void axes_run(double dt = kPeriodUs * 1e-6) {
    for (std::size_t i = 0; i < axes.size(); ++i) {
      can::Outbox<> o;
      can::Received r;
      while (axis_ep[i].receive(r, 0) == can::IoStatus::kOk) {
        if (r.event == can::BusEvent::kNone) (void)axes[i].on_frame(r.frame, now_us, o);
      }
      if (silent[i]) continue;  // an axis without power: it hears nothing and sends nothing
      axes[i].tick(now_us, o);
      if (lockstep) {
        if (axes[i].has_pending_command()) {
          integrate(i, dt);
          set_motor_state(i, true, o);
          if (twice[i]) set_motor_state(i, true, o);
        } else if (axes[i].wants_first_feedback()) {
          set_motor_state(i, true, o);
        }
      } else {
        integrate(i, dt);
        set_motor_state(i, false, o);
      }
      EXPECT_EQ(o.dropped(), 0u);
      (void)held[i].flush(axis_ep[i]);  // what an axis held back last time goes out first
      if (late[i]) {
        for (std::size_t k = 0; k < o.size(); ++k) (void)held[i].push(o[k]);
        o.clear();
      }
      (void)o.flush(axis_ep[i]);
    }
  }
  void host_receive() {
    can::Received r;
    while (host_ep.receive(r, 0) == can::IoStatus::kOk) {
      if (r.event != can::BusEvent::kNone)
        bus.on_bus_event(r.event);
      else
        bus.on_frame(r.frame, now_us, host_out);
    }
    flush_host();
  }

  // Bring-up to kReady or kFailed, 1 ms at a time; false on kFailed or after max_ms.
  bool bring_up(std::uint32_t max_ms = 1000) {
    bus.start(now_us, host_out);
    flush_host();
    for (std::uint32_t k = 0; k < max_ms; ++k) {
      now_us += kPeriodUs;
      axes_run();
      host_receive();
      bus.poll(now_us, host_out);
      flush_host();
      if (bus.bring_up() == bus::BringUp::kReady) return true;
      if (bus.bring_up() == bus::BringUp::kFailed) return false;
    }
    return false;
  }

  // One lockstep cycle of a PD controller to target_rad; returns the clamp mask.
  std::uint32_t cycle(double target_rad, bool* complete = nullptr) {
    now_us += kPeriodUs;
    bus.begin_cycle(now_us, host_out);
    flush_host();
    host_receive();
    if (complete != nullptr) *complete = bus.feedback_complete();
    (void)bus.end_collection(now_us);
    Vec qv = Vec::Zero(), dqv = Vec::Zero(), tau = Vec::Zero();
    if (bus.joint_state(qv, dqv)) {
      for (int i = 0; i < static_cast<int>(bus.size()); ++i)
        tau[i] = 10.0 * (target_rad - qv[i]) - 0.6 * dqv[i];
    }
    const std::uint32_t mask = bus.send_torques(tau, now_us, host_out);
    flush_host();
    axes_run();
    return mask;
  }
};

std::vector<SimulatedAxisConfig> lockstep_axes(std::vector<std::uint8_t> nodes) {
  std::vector<SimulatedAxisConfig> v;
  for (auto n : nodes) v.push_back(SimulatedAxisConfig{n, 100'000, 0, 20'000});
  return v;
}
const std::vector<Gearing<double>> kGears{{9.0, 1}, {9.0, -1}, {6.0, 1}, {9.0, -1}};

// --- the whole life in lockstep --------------------------------------------------------------

TEST(ODriveBus, RunsThreeAxesInLockstepFromBringUpToSafeStop) {
  Rig rig(bus_config(), lockstep_axes({1, 2, 3}), kGears);
  ASSERT_TRUE(rig.bring_up()) << rig.bus.drive_fault().what;
  EXPECT_EQ(rig.bus.first_silent_node(), 0);
  for (const auto& a : rig.axes) {
    EXPECT_EQ(a.control_mode(), control_mode::kTorqueControl);  // start() configured it
    EXPECT_EQ(a.input_mode(), input_mode::kPassthrough);
  }
  rig.bus.start_enabling(rig.now_us, rig.host_out);
  rig.flush_host();
  rig.axes_run();
  int enabling_cycles = 0;
  while (!rig.bus.all_enabled() && enabling_cycles < 10) {
    rig.cycle(0.0);
    ++enabling_cycles;
  }
  ASSERT_TRUE(rig.bus.all_enabled());
  EXPECT_LE(enabling_cycles, 1);  // the heartbeat on entering closed loop: no period to wait

  const double target = 0.2;
  for (int k = 0; k < 100; ++k) {
    bool complete = false;
    rig.cycle(target, &complete);
    ASSERT_TRUE(complete) << "cycle " << k;
    ASSERT_FALSE(rig.bus.faulted()) << rig.bus.drive_fault().what;
  }
  EXPECT_EQ(rig.bus.missed_feedback_cycles(), 0u);
  // Every joint moved most of the way to the target in its own direction, whatever its gear sign.
  rig.host_receive();  // the feedback of the last step
  Vec q, dq;
  ASSERT_TRUE(rig.bus.joint_state(q, dq));
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(q[i], 0.6 * target) << i;
    EXPECT_LT(q[i], 1.2 * target) << i;
    EXPECT_NEAR(q[i], rig.q[static_cast<std::size_t>(i)], 1e-5);  // through float32 turns and back
  }

  for (int k = 0; k < 2; ++k) {
    rig.now_us += kPeriodUs;
    rig.bus.disable(rig.now_us, rig.host_out);
    rig.flush_host();
    rig.axes_run();
  }
  for (const auto& a : rig.axes) EXPECT_EQ(a.applied_torque_Nm(), 0.0f);
  int steps = 0;
  bool done = false;
  while (!done && steps < 10) {
    done = rig.bus.safe_stop(rig.now_us, rig.host_out);
    rig.flush_host();
    rig.axes_run();
    rig.host_receive();
    ++steps;
  }
  EXPECT_EQ(steps, 6);  // zero torque, Estop, IDLE, each twice
  rig.bus.release(rig.now_us, rig.host_out);
  rig.flush_host();
  rig.axes_run();
  rig.host_receive();
  for (const auto& a : rig.axes) {
    EXPECT_EQ(a.axis_state(), axis_state::kIdle);
    EXPECT_EQ(a.applied_torque_Nm(), 0.0f);
    EXPECT_EQ(a.input_torque_Nm(), 0.0f);
    EXPECT_EQ(a.malformed_frames(), 0u);
  }
  EXPECT_FALSE(rig.bus.faulted())
      << rig.bus.drive_fault().what;  // the Estop's own error is not a fault
  EXPECT_EQ(rig.bus.malformed_frames(), 0u);
}

// Motor torque = sign * joint torque / ratio, by hand: 9 N m through 9:1 is 1 N m; sign -1: -1.
TEST(ODriveBus, SendsTheMotorTorqueThroughRatioAndSignAndClampsIt) {
  Bus bus(bus_config());
  bus::BusOutbox out;
  const Vec tau(9.0, 9.0, 30.0);  // joint 2: 30 / 6 = 5 N m, above the 2 N m limit
  EXPECT_EQ(bus.send_torques(tau, 0, out), 0b100u);
  ASSERT_EQ(out.size(), 3u);
  const float want[] = {1.0f, -1.0f, 2.0f};
  for (std::size_t i = 0; i < 3; ++i) {
    SetInputTorque t;
    ASSERT_EQ(decode(out[i], t), Status::kOk);
    EXPECT_EQ(t.node, i + 1);
    EXPECT_FLOAT_EQ(t.torque_Nm, want[i]);
    EXPECT_EQ(out[i].dlc, 8);
  }
  EXPECT_EQ(bus.joint(2).torque_clamps, 1u);
  out.clear();
  const Vec bad(std::numeric_limits<double>::quiet_NaN(), -100.0, 0.0);
  EXPECT_EQ(bus.send_torques(bad, 0, out), 0b010u);
  SetInputTorque t;
  ASSERT_EQ(decode(out[0], t), Status::kOk);
  EXPECT_EQ(t.torque_Nm, 0.0f);  // NaN: zero sent, counted
  EXPECT_EQ(bus.joint(0).invalid_torques, 1u);
  ASSERT_EQ(decode(out[1], t), Status::kOk);
  EXPECT_EQ(t.torque_Nm, 2.0f);  // -100 / 9 * -1 = +11.1: clamped to +2
}

TEST(ODriveBus, StartClearsErrorsAndSetsTorqueModeOnEveryAxis) {
  Bus bus(bus_config());
  bus::BusOutbox out;
  bus.start(0, out);
  ASSERT_EQ(out.size(), 6u);
  for (std::size_t i = 0; i < 3; ++i) {
    ClearErrors c;
    ASSERT_EQ(decode(out[2 * i], c), Status::kOk);
    EXPECT_EQ(c.node, i + 1);
    SetControllerMode m;
    ASSERT_EQ(decode(out[2 * i + 1], m), Status::kOk);
    EXPECT_EQ(m, (SetControllerMode{static_cast<std::uint8_t>(i + 1), 1, 1}));
  }
  EXPECT_EQ(bus.bring_up(), bus::BringUp::kWaiting);
}

TEST(ODriveBus, SafeStopSendsZeroTorqueThenEstopThenIdleEachTwice) {
  Bus bus(bus_config());
  bus::BusOutbox out;
  const Command want[] = {Command::kSetInputTorque, Command::kSetInputTorque,
                          Command::kEstop,          Command::kEstop,
                          Command::kSetAxisState,   Command::kSetAxisState};
  for (int step = 0; step < 6; ++step) {
    out.clear();
    EXPECT_EQ(bus.safe_stop(0, out), step == 5);
    ASSERT_EQ(out.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
      Message m;
      ASSERT_EQ(decode(out[i], m), Status::kOk);
      EXPECT_EQ(m.command(), want[step]) << step;
      if (m.command() == Command::kSetInputTorque) {
        EXPECT_EQ(m.set_input_torque.torque_Nm, 0.0f);
      }
      if (m.command() == Command::kSetAxisState) {
        EXPECT_EQ(m.set_axis_state.requested_state, axis_state::kIdle);
      }
    }
  }
  out.clear();
  EXPECT_TRUE(bus.safe_stop(0, out));
  EXPECT_EQ(out.size(), 0u);
}

// --- failures --------------------------------------------------------------------------------

TEST(ODriveBus, AnAxisThatNeverAnswersIsNoAnswerNamingIt) {
  Rig rig(bus_config(), lockstep_axes({1, 2}), kGears);  // node 3 has no axis
  EXPECT_FALSE(rig.bring_up());
  EXPECT_EQ(rig.bus.bring_up(), bus::BringUp::kFailed);
  EXPECT_EQ(rig.bus.first_silent_node(), 3);
  const bus::DriveFault f = rig.bus.drive_fault();
  EXPECT_EQ(f.kind, bus::FaultKind::kNoAnswer);
  EXPECT_EQ(f.protocol, bus::Protocol::kODrive);
  EXPECT_EQ(f.node, 3);
  EXPECT_EQ(f.code, static_cast<std::uint32_t>(ODriveFault::kNoHeartbeat));
  EXPECT_EQ(std::string_view(f.what), "no heartbeat from the axis");
  EXPECT_GT(rig.now_us, 250'000u);  // not before the heartbeat timeout
  EXPECT_LT(rig.now_us, 253'000u);
  EXPECT_GT(f.detail, 250'000u);  // the time waited, which minorctl-ctrl reports
  EXPECT_LE(f.detail, rig.now_us);
}

void run_to_cycles(Rig& rig) {
  ASSERT_TRUE(rig.bring_up()) << rig.bus.drive_fault().what;
  rig.bus.start_enabling(rig.now_us, rig.host_out);
  rig.flush_host();
  rig.axes_run();
  rig.cycle(0.0);
  ASSERT_TRUE(rig.bus.all_enabled());
}

TEST(ODriveBus, AnAxisSilencedMidRunIsFeedbackLostWithinToleranceAndOneCycles) {
  Rig rig(bus_config(), lockstep_axes({1, 2, 3}), kGears);
  run_to_cycles(rig);
  for (int k = 0; k < 20; ++k) rig.cycle(0.1);
  ASSERT_FALSE(rig.bus.faulted());
  rig.silent[1] = true;
  int cycles = 0;
  while (!rig.bus.faulted() && cycles < 20) {
    rig.cycle(0.1);
    ++cycles;
  }
  // The first cycle still uses the estimate that was on the wire when the axis went silent;
  // then tolerance 3: the fourth miss in a row.
  EXPECT_EQ(cycles, 1 + 3 + 1);
  const bus::DriveFault f = rig.bus.drive_fault();
  EXPECT_EQ(f.kind, bus::FaultKind::kFeedbackLost);
  EXPECT_EQ(f.node, 2);
  EXPECT_EQ(f.detail, 4u);
  EXPECT_EQ(rig.bus.missed_feedback_cycles(), 4u);
}

TEST(ODriveBus, WhenCommandsStopTheWatchdogIdlesTheAxisAndTheHostSeesADriveFault) {
  Rig rig(bus_config(), lockstep_axes({1, 2, 3}), kGears);
  run_to_cycles(rig);
  for (int k = 0; k < 10; ++k) rig.cycle(0.1);
  ASSERT_FALSE(rig.bus.faulted());
  // The controller hangs: no more Set_Input_Torque; the host side still reads the bus.
  for (int k = 0; k < 25; ++k) {
    rig.now_us += kPeriodUs;
    rig.axes_run();
    rig.host_receive();
    rig.bus.poll(rig.now_us, rig.host_out);
  }
  for (const auto& a : rig.axes) {
    EXPECT_EQ(a.axis_state(), axis_state::kIdle);
    EXPECT_EQ(a.axis_error() & axis_error::kWatchdogTimerExpired, 0x01000000u);
    EXPECT_EQ(a.applied_torque_Nm(), 0.0f);
  }
  const bus::DriveFault f = rig.bus.drive_fault();
  EXPECT_EQ(f.kind, bus::FaultKind::kDriveFault);
  EXPECT_EQ(f.node, 1);
  EXPECT_EQ(f.detail, 0x01000000u);
}

TEST(ODriveBus, AnEnabledAxisLeavingClosedLoopIsDroppedOut) {
  Rig rig(bus_config(), lockstep_axes({1, 2, 3}), kGears);
  run_to_cycles(rig);
  // Someone else (a second tool on the bus) puts axis 3 in IDLE, without an error.
  can::Frame f;
  ASSERT_EQ(encode(SetAxisState{3, axis_state::kIdle}, f), Status::kOk);
  ASSERT_EQ(rig.axis_ep[0].send(f), can::IoStatus::kOk);
  rig.axes_run();
  rig.cycle(0.0);
  const bus::DriveFault d = rig.bus.drive_fault();
  EXPECT_EQ(d.kind, bus::FaultKind::kDroppedOut);
  EXPECT_EQ(d.node, 3);
  EXPECT_EQ(d.detail, axis_state::kIdle);
}

TEST(ODriveBus, AnAxisThatStaysIdleIsEnableFailed) {
  Rig rig(bus_config(), lockstep_axes({1, 2, 3}), kGears);
  ASSERT_TRUE(rig.bring_up());
  rig.silent[2] = true;  // hears nothing from now on: no Set_Axis_State
  rig.bus.start_enabling(rig.now_us, rig.host_out);
  rig.flush_host();
  rig.axes_run();
  rig.silent[2] = false;  // but its heartbeats go on (IDLE)
  int cycles = 0;
  while (!rig.bus.faulted() && cycles < 100) {
    rig.cycle(0.0);
    ++cycles;
  }
  const bus::DriveFault d = rig.bus.drive_fault();
  EXPECT_EQ(d.kind, bus::FaultKind::kEnableFailed);
  EXPECT_EQ(d.node, 3);
  EXPECT_EQ(d.detail, axis_state::kIdle);
  EXPECT_EQ(cycles, 51);  // the 50 ms enabling timeout
}

TEST(ODriveBus, AHeartbeatErrorThatOutlivesClearErrorsFailsTheBringUp) {
  Rig rig(bus_config(), lockstep_axes({1, 2, 3}), kGears);
  // Axis 2 reports an undervoltage on every heartbeat (the simulator has no such fault: inject it).
  rig.bus.start(rig.now_us, rig.host_out);
  for (std::uint32_t t = 0; t <= 300'000 && !rig.bus.faulted(); t += 50'000) {
    rig.now_us = t;
    can::Frame f;
    ASSERT_EQ(encode(Heartbeat{2, axis_error::kDcBusUnderVoltage, axis_state::kIdle, 0, false}, f),
              Status::kOk);
    rig.bus.on_frame(f, t, rig.host_out);
    ASSERT_EQ(encode(Heartbeat{1, 0, axis_state::kIdle, 0, false}, f), Status::kOk);
    rig.bus.on_frame(f, t, rig.host_out);
    ASSERT_EQ(encode(Heartbeat{3, 0, axis_state::kIdle, 0, false}, f), Status::kOk);
    rig.bus.on_frame(f, t, rig.host_out);
    rig.bus.poll(t, rig.host_out);
    if (t < 250'000) {
      EXPECT_EQ(rig.bus.bring_up(), bus::BringUp::kConfiguring) << t;
    }
  }
  const bus::DriveFault d = rig.bus.drive_fault();
  EXPECT_EQ(d.kind, bus::FaultKind::kDriveFault);
  EXPECT_EQ(d.node, 2);
  EXPECT_EQ(d.detail, axis_error::kDcBusUnderVoltage);
}

TEST(ODriveBus, HeartbeatsThatStopAreLinkLost) {
  Rig rig(bus_config(), lockstep_axes({1, 2, 3}), kGears);
  ASSERT_TRUE(rig.bring_up());
  rig.silent[0] = true;
  for (int k = 0; k < 400 && !rig.bus.faulted(); ++k) {
    rig.now_us += kPeriodUs;
    rig.axes_run();
    rig.host_receive();
    rig.bus.poll(rig.now_us, rig.host_out);
  }
  EXPECT_EQ(rig.bus.drive_fault().kind, bus::FaultKind::kLinkLost);
  EXPECT_EQ(rig.bus.drive_fault().node, 1);
}

TEST(ODriveBus, TwoAxesOnOneNodeAreDuplicateFeedback) {
  Rig rig(bus_config(2), lockstep_axes({1, 2, 2}), kGears);
  run_to_cycles(rig);
  int cycles = 1;
  while (!rig.bus.faulted() && cycles < 20) {
    rig.cycle(0.0);
    ++cycles;
  }
  const bus::DriveFault d = rig.bus.drive_fault();
  EXPECT_EQ(d.kind, bus::FaultKind::kDuplicateFeedback);
  EXPECT_EQ(d.node, 2);
  EXPECT_LE(cycles, 6);
}

// docs/protocol.md, "Which cycle a reply answers": ODrive estimates carry no sequence number and are
// not replies, so the bus cannot match them to a command; an axis that sends each one twice is
// duplicate feedback, stopped naming it within the rule's window (kFeedbackWindow cycles; until then
// the second copy stands for the next cycle's estimate: docs/protocol.md says so).
TEST(ODriveBus, AnAxisSendingEachEstimateTwiceIsDuplicateFeedback) {
  Rig rig(bus_config(), lockstep_axes({1, 2, 3}), kGears);
  run_to_cycles(rig);
  rig.twice[2] = true;
  int cycles = 0;
  while (!rig.bus.faulted() && cycles < 20) {
    rig.cycle(0.0);
    ++cycles;
  }
  EXPECT_EQ(rig.bus.drive_fault().kind, bus::FaultKind::kDuplicateFeedback);
  EXPECT_EQ(rig.bus.drive_fault().node, 3);
  EXPECT_LE(cycles, static_cast<int>(Bus::kFeedbackWindow));
}

// Lockstep (minorctl-ctrl: no missed cycle tolerated): an estimate a cycle late is a lost one.
TEST(ODriveBus, EstimatesACycleLateInLockstepAreFeedbackLostNamingTheAxis) {
  Bus::Config c = bus_config();
  c.feedback_tolerance_cycles = 0;
  Rig rig(c, lockstep_axes({1, 2, 3}), kGears);
  run_to_cycles(rig);
  for (int k = 0; k < 5; ++k) rig.cycle(0.1);
  ASSERT_FALSE(rig.bus.faulted()) << rig.bus.drive_fault().what;
  rig.late[0] = true;
  int cycles = 0;
  while (!rig.bus.faulted() && cycles < 20) {
    rig.cycle(0.1);
    ++cycles;
  }
  EXPECT_EQ(cycles, 2);  // the first still has the estimate sent before the axis fell behind
  EXPECT_EQ(rig.bus.drive_fault().kind, bus::FaultKind::kFeedbackLost);
  EXPECT_EQ(rig.bus.drive_fault().node, 1);
}

TEST(ODriveBus, MalformedAndForeignFramesAreCountedAndIgnored) {
  Rig rig(bus_config(), lockstep_axes({1, 2, 3}), kGears);
  run_to_cycles(rig);
  auto inject = [&](std::uint32_t id, std::uint8_t dlc, std::array<std::uint8_t, 8> data = {}) {
    can::Frame f;
    f.id = id;
    f.dlc = dlc;
    f.data = data;
    rig.bus.on_frame(f, rig.now_us, rig.host_out);
  };
  inject(0x021, 5);                                        // heartbeat of node 1, dlc 5: malformed
  inject(0x049, 8, {0x00, 0x00, 0xC0, 0x7F, 0, 0, 0, 0});  // NaN estimate of node 2: malformed
  inject(0x03C, 3);             // Get_Torques of node 1, dlc 3: malformed
  inject(0x30 << 5 | 0x01, 8);  // heartbeat of node 0x30: foreign
  inject(0x02E, 8);             // Set_Input_Torque to node 1 from another host: foreign
  inject(0x020 | 0x1D, 8);      // a command we do not speak: foreign
  inject(0x900, 8);             // not an 11-bit id: foreign
  EXPECT_EQ(rig.bus.malformed_frames(), 3u);
  EXPECT_EQ(rig.bus.foreign_frames(), 4u);
  for (int k = 0; k < 20; ++k) {
    bool complete = false;
    rig.cycle(0.1, &complete);
    EXPECT_TRUE(complete);
  }
  EXPECT_FALSE(rig.bus.faulted()) << rig.bus.drive_fault().what;
}

TEST(ODriveBus, RefusesABadConfiguration) {
  auto expect_bad = [](Bus::Config c) {
    Bus bus(c);
    EXPECT_EQ(bus.bring_up(), bus::BringUp::kFailed);
    EXPECT_EQ(bus.drive_fault().kind, bus::FaultKind::kConfiguration);
  };
  Bus::Config c = bus_config();
  c.joints[1].node = 0;  // the seam's "none"
  expect_bad(c);
  c = bus_config();
  c.joints[1].node = 0x40;
  expect_bad(c);
  c = bus_config();
  c.joints[2].node = 1;  // twice
  expect_bad(c);
  c = bus_config();
  c.joints[0].gearing.ratio = 0;
  expect_bad(c);
  c = bus_config();
  c.joints[0].motor_torque_limit_Nm = std::numeric_limits<double>::infinity();
  expect_bad(c);
  expect_bad(Bus::Config{});  // no joints
  Bus good(bus_config());
  EXPECT_FALSE(good.faulted());
}

TEST(ODriveBus, ARaisedControllerFaultIsReportedAsRaisedAndTheFirstStays) {
  Bus bus(bus_config());
  bus.raise(
      bus::DriveFault{bus::FaultKind::kController, bus::Protocol::kODrive, 2, 0, 77, 5, "law"});
  bus.raise(ODriveFault::kBusOff, 0, 0);
  bus.on_bus_event(can::BusEvent::kBusOff);
  EXPECT_EQ(bus.drive_fault().kind, bus::FaultKind::kController);
  EXPECT_EQ(std::string_view(bus.drive_fault().what), "law");
  Bus b2(bus_config());
  b2.on_bus_event(can::BusEvent::kErrorWarning);
  EXPECT_FALSE(b2.faulted());
  EXPECT_EQ(b2.bus_warnings(), 1u);
  b2.on_bus_event(can::BusEvent::kBusOff);
  EXPECT_EQ(b2.drive_fault().kind, bus::FaultKind::kBusError);
  EXPECT_EQ(b2.drive_fault().code, static_cast<std::uint32_t>(ODriveFault::kBusOff));
}

TEST(ODriveFaultNames, EveryFaultHasAKindAndAText) {
  for (unsigned v = 1; v <= static_cast<unsigned>(ODriveFault::kController); ++v) {
    const auto f = static_cast<ODriveFault>(v);
    EXPECT_NE(kind_of(f), bus::FaultKind::kNone) << v;
    EXPECT_NE(std::string_view(to_string(f)), "unknown") << v;
  }
  EXPECT_EQ(kind_of(ODriveFault::kNone), bus::FaultKind::kNone);
}

// --- real time: the axes send on their own timers --------------------------------------------

struct RealTime {
  Rig rig;
  explicit RealTime(std::uint32_t estimate_period_us, std::uint32_t bus_estimate_period_us)
      : rig(config(bus_estimate_period_us), axes(estimate_period_us), kGears) {
    rig.lockstep = false;
  }
  static Bus::Config config(std::uint32_t estimate_period_us) {
    Bus::Config c = bus_config();
    c.max_feedback_age_us = 1'500;
    c.feedback_tolerance_cycles = 2;
    c.estimate_period_us = estimate_period_us;
    return c;
  }
  static std::vector<SimulatedAxisConfig> axes(std::uint32_t estimate_period_us) {
    std::vector<SimulatedAxisConfig> v;
    for (std::uint8_t n = 1; n <= 3; ++n)
      v.push_back(SimulatedAxisConfig{n, 100'000, estimate_period_us, 20'000});
    return v;
  }
  // 100 us steps: axes and plant every step; the host's cycle every 1 ms (or 1.1 ms: not locked).
  void run(int cycles, std::uint32_t cycle_us = 1000) {
    rig.bus.start(rig.now_us, rig.host_out);
    rig.flush_host();
    bool enabling = false;
    std::uint32_t next_cycle = rig.now_us + cycle_us;
    int done = 0;
    while (done < cycles && !rig.bus.faulted()) {
      rig.now_us += 100;
      rig.axes_run(100e-6);
      rig.host_receive();
      rig.bus.poll(rig.now_us, rig.host_out);
      if (rig.bus.bring_up() == bus::BringUp::kReady && !enabling) {
        enabling = true;
        rig.bus.start_enabling(rig.now_us, rig.host_out);
        rig.bus.begin_cycle(rig.now_us, rig.host_out);
        rig.flush_host();
        next_cycle = rig.now_us + cycle_us;
      }
      if (enabling && static_cast<std::int32_t>(rig.now_us - next_cycle) >= 0) {
        next_cycle += cycle_us;
        (void)rig.bus.end_collection(rig.now_us);
        Vec q = Vec::Zero(), dq = Vec::Zero(), tau = Vec::Zero();
        if (rig.bus.joint_state(q, dq)) {
          for (int i = 0; i < 3; ++i) tau[i] = 10.0 * (0.1 - q[i]) - 0.6 * dq[i];
        }
        (void)rig.bus.send_torques(tau, rig.now_us, rig.host_out);
        rig.bus.begin_cycle(rig.now_us, rig.host_out);
        rig.flush_host();
        ++done;
      }
    }
  }
};

TEST(ODriveBus, EstimatesFasterThanTheCycleKeepTheBusHappy) {
  RealTime rt(500, 500);  // 2 kHz estimates, 1 kHz cycle
  rt.run(300);
  EXPECT_FALSE(rt.rig.bus.faulted()) << rt.rig.bus.drive_fault().what;
  EXPECT_TRUE(rt.rig.bus.all_enabled());
  EXPECT_LE(rt.rig.bus.missed_feedback_cycles(), 3u);  // the first cycle, before any estimate
  Vec q, dq;
  ASSERT_TRUE(rt.rig.bus.joint_state(q, dq));
  for (int i = 0; i < 3; ++i) EXPECT_GT(q[i], 0.05) << i;
}

TEST(ODriveBus, EstimatesAtTheCycleRateButNotLockedAreNoDuplicates) {
  RealTime rt(
      1000, 1000);  // the same nominal rate as the cycle, a different phase and a 1.1 ms host cycle
  rt.run(300, 1100);
  EXPECT_FALSE(rt.rig.bus.faulted()) << rt.rig.bus.drive_fault().what;
}

TEST(ODriveBus, EstimatesSlowerThanTheMaximumAgeTripTheAgeRule) {
  RealTime rt(5000, 5000);  // 200 Hz estimates, 1 kHz cycle, maximum age 1.5 ms
  rt.run(300);
  const bus::DriveFault d = rt.rig.bus.drive_fault();
  EXPECT_EQ(d.kind, bus::FaultKind::kFeedbackLost);
  EXPECT_EQ(d.detail, 3u);  // tolerance 2
}

TEST(ODriveBus, TwoAxesOnOneNodeInRealTimeAreDuplicateFeedback) {
  Bus::Config c = RealTime::config(500);
  c.joint_count = 2;
  std::vector<SimulatedAxisConfig> a = RealTime::axes(500);
  a[2].node = 2;
  Rig rig(c, a, kGears);
  rig.lockstep = false;
  rig.bus.start(rig.now_us, rig.host_out);
  rig.flush_host();
  for (int k = 0; k < 20'000 && !rig.bus.faulted(); ++k) {
    rig.now_us += 100;
    rig.axes_run(100e-6);
    rig.host_receive();
    if (k % 10 == 0) {
      rig.bus.begin_cycle(rig.now_us, rig.host_out);
      rig.flush_host();
    }
  }
  EXPECT_EQ(rig.bus.drive_fault().kind, bus::FaultKind::kDuplicateFeedback);
  EXPECT_EQ(rig.bus.drive_fault().node, 2);
}

}  // namespace

namespace {
// The receive filter a program puts on the bus's socket (minorctl-ctrl).
struct RecordingFilter {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> entries;
  bool add_masked(std::uint32_t id, std::uint32_t mask) {
    entries.emplace_back(id, mask);
    return true;
  }
};
}  // namespace

// CAN Simple: node_id << 5 | cmd_id, so every message of node n is (n << 5) under the mask 0x7E0.
TEST(ODriveBus, ReceivesEveryMessageOfItsNodesAndNoOther) {
  Bus b(bus_config());
  RecordingFilter f;
  ASSERT_TRUE(b.add_receive_ids(f));
  ASSERT_EQ(f.entries.size(), 3u);
  for (std::uint32_t n = 1; n <= 3; ++n) {
    EXPECT_EQ(f.entries[n - 1], (std::pair<std::uint32_t, std::uint32_t>{n * 32u, 0x7E0u}));
    const std::uint32_t heartbeat = n * 32u + 0x01, estimates = n * 32u + 0x09;
    for (std::uint32_t id : {heartbeat, estimates})
      EXPECT_EQ(id & f.entries[n - 1].second, f.entries[n - 1].first);
  }
  const std::uint32_t other_node = 4 * 32u + 0x09;
  for (const auto& e : f.entries) EXPECT_NE(other_node & e.second, e.first);
}
