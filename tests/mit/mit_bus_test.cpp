// mit::MitBus against mit::SimulatedMotors on a can::LoopbackBus, with a trivial plant: one
// inertia per joint, stepped in lockstep once every motor holds a command.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "minorctl/can/loopback.hpp"
#include "minorctl/mit/mit_bus.hpp"
#include "minorctl/mit/simulated_motor.hpp"

namespace {

using namespace minorctl;
using namespace minorctl::mit;
using Vec3 = Eigen::Matrix<double, 3, 1>;
using Bus = MitBus<double, 8>;

static_assert(bus::DriveBus<MitBus<double, 8>, Eigen::Matrix<double, 3, 1>>);

constexpr std::uint32_t kPeriodUs = 1000;
constexpr double kInertia = 0.005;  // kg m^2 at the joint

std::vector<JointConfig> three_joints() {
  JointConfig a{1, kAk80_9};
  JointConfig b{2, kAk60_6};
  b.gear_ratio = 2.0f;  // exercises joint = sign * motor / ratio
  b.sign = -1;
  JointConfig c{3, kAk70_10};
  return {a, b, c};
}

struct Rig {
  explicit Rig(std::vector<JointConfig> joints, MitBusConfig bcfg = {},
               std::vector<SimulatedMotorConfig> motors = {})
      : cfgs(joints), mit(std::span<const JointConfig>(cfgs), bcfg) {
    if (motors.empty()) {
      for (const JointConfig& j : cfgs) {
        SimulatedMotorConfig m;
        m.motor_id = j.motor_id;
        m.ranges = j.ranges;
        motors.push_back(m);
      }
    }
    for (const auto& m : motors) motor.emplace_back(m);
    for (const auto& m : motors) {
      std::size_t k = 0;
      while (k < cfgs.size() && cfgs[k].motor_id != m.motor_id) ++k;
      joint_of.push_back(k < cfgs.size() ? k : 0);
    }
  }

  // Frames to the motors; in lockstep, once each motor holds a command, one plant step and the replies.
  void motors_side() {
    can::Received rx;
    while (side.receive(rx, 0) == can::IoStatus::kOk) {
      for (auto& m : motor) m.on_frame(rx.frame, now_us, mout);
    }
    bool all = !motor.empty();
    for (const auto& m : motor) all = all && m.has_pending_command();
    if (all) {
      std::array<double, 8> tau{};
      for (std::size_t i = 0; i < motor.size(); ++i) {
        const std::size_t j = joint_of[i];
        const double k = cfgs[j].sign * static_cast<double>(cfgs[j].gear_ratio);
        tau[j] += k * motor[i].applied_torque_Nm(static_cast<float>(k * q[j]),
                                                 static_cast<float>(k * dq[j]));
      }
      for (std::size_t j = 0; j < cfgs.size(); ++j) {
        dq[j] += tau[j] / kInertia * kPeriodUs * 1e-6;  // semi-implicit Euler
        q[j] += dq[j] * kPeriodUs * 1e-6;
      }
      for (std::size_t i = 0; i < motor.size(); ++i) {
        const std::size_t j = joint_of[i];
        const double k = cfgs[j].sign * static_cast<double>(cfgs[j].gear_ratio);
        motor[i].send_feedback(static_cast<float>(k * q[j]), static_cast<float>(k * dq[j]), mout);
      }
      dq_after_step.push_back(dq);
    }
    for (auto& m : motor) m.tick(now_us);
    deliver();
  }
  // The motors' replies onto the wire, as the test scripts them: all held until
  // hold_replies_until_us, those of late_id one motors_side() later, those of twice_id twice.
  void deliver() {
    if (now_us < hold_replies_until_us) return;  // they wait in mout, in order
    can::Outbox<128> wire_now;
    for (std::size_t i = 0; i < late.size(); ++i) (void)wire_now.push(late[i]);
    late.clear();
    for (std::size_t i = 0; i < mout.size(); ++i) {
      const can::Frame& f = mout[i];
      if (f.data[0] == late_id) {
        (void)late.push(f);
        continue;
      }
      (void)wire_now.push(f);
      if (f.data[0] == twice_id) (void)wire_now.push(f);
    }
    mout.clear();
    wire_now.flush(side);
  }
  // One received frame to the bus, as minorctl-ctrl's pump takes them; false when none is waiting.
  bool host_one() {
    can::Received rx;
    if (host.receive(rx, 0) != can::IoStatus::kOk) return false;
    mit.on_frame(rx.frame, now_us, out);
    return true;
  }
  void host_side() {
    can::Received rx;
    while (host.receive(rx, 0) == can::IoStatus::kOk) {
      if (rx.event == can::BusEvent::kNone)
        mit.on_frame(rx.frame, now_us, out);
      else
        mit.on_bus_event(rx.event);
    }
  }
  void exchange() {
    out.flush(host);
    motors_side();
    host_side();
  }
  bus::BringUp bring_up(std::uint32_t max_ms = 1000) {
    mit.start(now_us, out);
    for (std::uint32_t t = 0; t < max_ms && mit.bring_up() == bus::BringUp::kWaiting; ++t) {
      if (one_at_a_time) {
        // minorctl-ctrl: one frame, then the bus is polled; the rest wait in the socket.
        out.flush(host);
        motors_side();
        if (host_one()) {
          mit.poll(now_us, out);
          continue;
        }
      } else {
        exchange();
      }
      now_us += kPeriodUs;
      mit.poll(now_us, out);
    }
    return mit.bring_up();
  }
  // One controller cycle; returns the clamp mask.
  std::uint32_t cycle(const Vec3& tau) {
    mit.begin_cycle(now_us, out);
    out.flush(host);
    if (one_at_a_time) {
      while (!mit.feedback_complete() && host_one()) {  // minorctl-ctrl: until complete
      }
    } else {
      host_side();
    }
    last_missing = mit.end_collection(now_us);
    (void)mit.joint_state(jq, jdq);
    const std::uint32_t mask = mit.send_torques(tau, now_us, out);
    out.flush(host);
    motors_side();
    now_us += kPeriodUs;
    return mask;
  }
  // Zero-torque cycles until the bus faults; how many ran (at most limit).
  int cycles_until_fault(int limit = 20) {
    int cycles = 0;
    while (!mit.faulted() && cycles < limit) {
      cycle(Vec3::Zero());
      ++cycles;
    }
    return cycles;
  }
  void enable(int max_cycles = 20) {
    mit.start_enabling(now_us, out);
    out.flush(host);
    motors_side();
    for (int i = 0; i < max_cycles && !mit.all_enabled() && !mit.faulted(); ++i)
      cycle(Vec3::Zero());
  }

  std::vector<JointConfig> cfgs;
  Bus mit;
  std::vector<SimulatedMotor> motor;
  std::vector<std::size_t> joint_of;
  can::LoopbackBus<64, 2> wire;
  can::LoopbackBus<64, 2>::Endpoint host = wire.endpoint<0>();
  can::LoopbackBus<64, 2>::Endpoint side = wire.endpoint<1>();
  bus::BusOutbox out;
  can::Outbox<32> mout;
  std::uint32_t now_us = 5000;
  std::array<double, 8> q{}, dq{};
  Vec3 jq = Vec3::Zero(), jdq = Vec3::Zero();
  std::size_t last_missing = 0;
  // Scripted delivery (deliver()) and reading (host_one()).
  std::uint32_t hold_replies_until_us = 0;
  std::uint8_t late_id = 0, twice_id = 0;
  can::Outbox<32> late;
  bool one_at_a_time = false;
  std::vector<std::array<double, 8>> dq_after_step;  // the plant's joint velocities, per step
};

TEST(MitBus, BringUpSendsTheZeroCommandFirst) {
  const auto joints = three_joints();
  Bus b(std::span<const JointConfig>(joints), MitBusConfig{});
  bus::BusOutbox out;
  b.start(0, out);
  ASSERT_EQ(out.size(), 3u);
  // p = v = kp = kd = t = 0 (see codec_test): 7F FF 7F F0 00 00 07 FF on each motor's id.
  for (std::uint32_t i = 0; i < 3; ++i) {
    EXPECT_EQ(out[i], (can::Frame{i + 1, 8, {0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x07, 0xFF}}));
  }
  EXPECT_EQ(b.bring_up(), bus::BringUp::kWaiting);
  EXPECT_EQ(b.first_silent_node(), 1);
}

TEST(MitBus, ClosedLoopThroughBringUpEnablingHundredCyclesAndSafeStop) {
  Rig r(three_joints());
  ASSERT_EQ(r.bring_up(), bus::BringUp::kReady);
  EXPECT_EQ(r.mit.first_silent_node(), 0);
  for (const auto& m : r.motor) EXPECT_EQ(m.mode(), MotorMode::kRest);
  r.enable();
  ASSERT_TRUE(r.mit.all_enabled());
  for (const auto& m : r.motor) EXPECT_EQ(m.mode(), MotorMode::kMotor);
  const Vec3 target(0.5, -0.3, 0.2);
  for (int k = 0; k < 100; ++k) {
    Vec3 tau = Vec3::Zero();
    for (int i = 0; i < 3; ++i) tau[i] = 20.0 * (target[i] - r.jq[i]) - 0.6 * r.jdq[i];
    EXPECT_EQ(r.cycle(tau), 0u) << k;
    EXPECT_EQ(r.last_missing, 0u) << k;
    ASSERT_FALSE(r.mit.faulted()) << k << " " << r.mit.drive_fault().what;
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(r.q[static_cast<std::size_t>(i)], target[i], 0.02) << i;
    // the reported state, one reply old and quantised (v steps of 100/4095 rad/s at the motor)
    EXPECT_NEAR(r.jq[i], r.q[static_cast<std::size_t>(i)], 0.01) << i;
  }
  EXPECT_EQ(r.mit.missed_feedback_cycles(), 0u);
  int steps = 0;
  bool done = false;
  while (!done && steps < 10) {
    done = r.mit.safe_stop(r.now_us, r.out);
    ++steps;
    r.exchange();
  }
  EXPECT_EQ(steps, 4);
  for (const auto& m : r.motor) {
    EXPECT_EQ(m.mode(), MotorMode::kRest);
    EXPECT_EQ(m.applied_torque_Nm(1.0f, 1.0f), 0.0f);
  }
  r.mit.release(r.now_us, r.out);
  EXPECT_EQ(r.out.size(), 3u);
  EXPECT_EQ(r.mit.malformed_frames(), 0u);
  EXPECT_EQ(r.mit.foreign_frames(), 0u);
}

TEST(MitBus, MotorThatNeverAnswersIsNamed) {
  Rig r(three_joints());
  r.motor[1].set_silent(true);
  EXPECT_EQ(r.bring_up(), bus::BringUp::kFailed);
  EXPECT_EQ(r.mit.first_silent_node(), 2);
  const bus::DriveFault f = r.mit.drive_fault();
  EXPECT_EQ(f.kind, bus::FaultKind::kNoAnswer);
  EXPECT_EQ(f.protocol, bus::Protocol::kMit);
  EXPECT_EQ(f.node, 2);
  EXPECT_EQ(f.code, static_cast<std::uint32_t>(MitFault::kNoAnswer));
  EXPECT_STREQ(f.what, "motor did not answer");
  EXPECT_GT(r.motor[1].commands_received(), 1u);  // the zero command was retried
}

TEST(MitBus, MotorSilentInRestModeIsAwaitedInEnabling) {
  MitBusConfig bcfg;
  bcfg.motors_answer_in_rest_mode = false;
  bcfg.answer_timeout_us = 50'000;
  std::vector<SimulatedMotorConfig> motors;
  for (std::uint8_t id = 1; id <= 3; ++id) {
    SimulatedMotorConfig m;
    m.motor_id = id;
    m.reply_in_rest_mode = false;
    motors.push_back(m);
  }
  auto joints = three_joints();
  for (auto& j : joints) j.ranges = kAk80_9;
  {
    Rig r(joints, bcfg, motors);
    ASSERT_EQ(r.bring_up(), bus::BringUp::kReady);
    r.enable();
    EXPECT_TRUE(r.mit.all_enabled());
  }
  Rig r(joints, bcfg, motors);
  r.motor[2].set_silent(true);
  ASSERT_EQ(r.bring_up(), bus::BringUp::kReady);
  r.enable(100);
  EXPECT_FALSE(r.mit.all_enabled());
  EXPECT_EQ(r.mit.drive_fault().kind, bus::FaultKind::kNoAnswer);
  EXPECT_EQ(r.mit.drive_fault().node, 3);
}

TEST(MitBus, SilencedMotorIsLostWithinToleranceAndOneCycles) {
  MitBusConfig bcfg;
  bcfg.feedback_tolerance_cycles = 3;
  Rig r(three_joints(), bcfg);
  ASSERT_EQ(r.bring_up(), bus::BringUp::kReady);
  r.enable();
  for (int k = 0; k < 10; ++k) r.cycle(Vec3::Zero());
  ASSERT_FALSE(r.mit.faulted());
  r.motor[2].set_silent(true);
  // The reply to the last command before the silence is already out: the next cycle has it; then
  // tolerance + 1 cycles without one.
  const int cycles = r.cycles_until_fault();
  EXPECT_EQ(cycles, 1 + 4);
  const bus::DriveFault f = r.mit.drive_fault();
  EXPECT_EQ(f.kind, bus::FaultKind::kFeedbackLost);
  EXPECT_EQ(f.node, 3);
  EXPECT_EQ(f.detail, 4u);
  EXPECT_EQ(r.mit.missed_feedback_cycles(), 4u);
}

TEST(MitBus, MotorGoesLimpWhenTheCommandsStop) {
  Rig r(three_joints());
  ASSERT_EQ(r.bring_up(), bus::BringUp::kReady);
  r.enable();
  for (int k = 0; k < 5; ++k) r.cycle(Vec3(1.0, 1.0, 1.0));
  EXPECT_GT(std::abs(r.motor[0].applied_torque_Nm(0, 0)), 0.9f);
  const std::uint32_t timeout = r.motor[0].config().command_timeout_us;
  const std::uint32_t last_command_us = r.now_us - kPeriodUs;  // cycle() sent it, then advanced
  r.now_us = last_command_us + timeout - 1;
  for (auto& m : r.motor) m.tick(r.now_us);
  EXPECT_FALSE(r.motor[0].limp());
  r.now_us += 1;
  for (auto& m : r.motor) {
    m.tick(r.now_us);
    EXPECT_TRUE(m.limp());
    EXPECT_EQ(m.mode(), MotorMode::kMotor);
    EXPECT_EQ(m.applied_torque_Nm(0.3f, 2.0f), 0.0f);
  }
}

TEST(MitBus, TwoMotorsOnOneIdAreDuplicateFeedback) {
  std::vector<SimulatedMotorConfig> motors(4);
  const std::uint8_t ids[] = {1, 2, 2, 3};
  const Ranges ranges[] = {kAk80_9, kAk60_6, kAk60_6, kAk70_10};
  for (std::size_t i = 0; i < 4; ++i) {
    motors[i].motor_id = ids[i];
    motors[i].ranges = ranges[i];
  }
  Rig r(three_joints(), MitBusConfig{}, motors);
  ASSERT_EQ(r.bring_up(), bus::BringUp::kReady);  // not counted before the cycles
  r.enable();
  const int cycles = r.cycles_until_fault();
  EXPECT_LE(cycles, 4);
  EXPECT_EQ(r.mit.drive_fault().kind, bus::FaultKind::kDuplicateFeedback);
  EXPECT_EQ(r.mit.drive_fault().node, 2);
}

TEST(MitBus, LateRepliesAreNotDuplicates) {
  Rig r(three_joints());
  ASSERT_EQ(r.bring_up(), bus::BringUp::kReady);
  r.enable();
  for (int k = 0; k < 50; ++k) {
    if (k % 3 == 0) {
      r.motor[0].set_silent(true);  // this cycle's reply lost...
      r.cycle(Vec3::Zero());
      r.motor[0].set_silent(false);
    } else {
      r.cycle(Vec3::Zero());
    }
  }
  EXPECT_FALSE(r.mit.faulted()) << r.mit.drive_fault().what;
}

TEST(MitBus, MalformedAndForeignFramesAreCountedAndIgnored) {
  Rig r(three_joints());
  ASSERT_EQ(r.bring_up(), bus::BringUp::kReady);
  r.enable();
  r.cycle(Vec3::Zero());
  r.side.send(can::Frame{0, 3, {1, 2, 3}});                             // our reply id, bad dlc
  r.side.send(can::Frame{0, 6, {0x00, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF}});  // motor id 0
  r.side.send(can::Frame{0, 6, {0x09, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF}});  // a motor not ours
  r.side.send(can::Frame{0x123, 8, {}});                                // another protocol
  r.side.send(can::Frame{0x701, 1, {0x05}});                            // a CANopen heartbeat
  for (int k = 0; k < 5; ++k) r.cycle(Vec3::Zero());
  EXPECT_EQ(r.mit.malformed_frames(), 2u);
  EXPECT_EQ(r.mit.foreign_frames(), 3u);
  EXPECT_FALSE(r.mit.faulted());
  EXPECT_EQ(r.mit.missed_feedback_cycles(), 0u);
}

TEST(MitBus, ClampsTorqueAboveTheRangeAndCountsIt) {
  Rig r(three_joints());
  ASSERT_EQ(r.bring_up(), bus::BringUp::kReady);
  r.enable();
  // joint 1: motor torque = -1 * tau / 2: 40 N m at the joint is 20 at the motor, beyond 15.
  EXPECT_EQ(r.cycle(Vec3(18.5, 40.0, -24.9)), 0b011u);
  EXPECT_EQ(r.cycle(Vec3(0.0, 29.0, -26.0)), 0b100u);
  EXPECT_EQ(r.mit.joint(0).torque_clamps, 1u);
  EXPECT_EQ(r.mit.joint(1).torque_clamps, 1u);
  EXPECT_EQ(r.mit.joint(2).torque_clamps, 1u);
  EXPECT_NEAR(r.motor[2].command().t_ff_Nm, -25.0f, 50.0 / 4095);
  EXPECT_EQ(r.cycle(Vec3(std::nan(""), 0.0, 0.0)), 0u);  // NaN: zero torque, not a clamp
  EXPECT_NEAR(r.motor[0].command().t_ff_Nm, 0.0f, 36.0 / 4095);
}

TEST(MitBus, MotorErrorCodeIsADriveFault) {
  std::vector<SimulatedMotorConfig> motors;
  const auto joints = three_joints();
  for (const auto& j : joints) {
    SimulatedMotorConfig m;
    m.motor_id = j.motor_id;
    m.ranges = j.ranges;
    m.reply_format = ReplyFormat::kCubeMars;
    motors.push_back(m);
  }
  Rig r(joints, MitBusConfig{}, motors);
  ASSERT_EQ(r.bring_up(), bus::BringUp::kReady);
  r.enable();
  for (int k = 0; k < 3; ++k) r.cycle(Vec3::Zero());
  ASSERT_FALSE(r.mit.faulted());
  r.motor[1].set_error_code(2);
  r.cycle(Vec3::Zero());
  r.cycle(Vec3::Zero());
  const bus::DriveFault f = r.mit.drive_fault();
  EXPECT_EQ(f.kind, bus::FaultKind::kDriveFault);
  EXPECT_EQ(f.node, 2);
  EXPECT_EQ(f.detail, 2u);
  EXPECT_EQ(f.code, static_cast<std::uint32_t>(MitFault::kMotorError));
}

TEST(MitBus, RefusesABadConfiguration) {
  auto joints = three_joints();
  joints[2].motor_id = 1;  // twice
  Bus dup(std::span<const JointConfig>(joints), MitBusConfig{});
  EXPECT_EQ(dup.bring_up(), bus::BringUp::kFailed);
  EXPECT_EQ(dup.drive_fault().kind, bus::FaultKind::kConfiguration);
  joints = three_joints();
  joints[0].gear_ratio = 0.0f;
  EXPECT_EQ(Bus(std::span<const JointConfig>(joints), MitBusConfig{}).fault(),
            MitFault::kBadConfig);
  joints = three_joints();
  joints[0].motor_id = 0x80;
  EXPECT_EQ(Bus(std::span<const JointConfig>(joints), MitBusConfig{}).fault(),
            MitFault::kBadConfig);
  joints = three_joints();
  MitBusConfig on_motor_id;
  on_motor_id.master_id = 2;
  EXPECT_EQ(Bus(std::span<const JointConfig>(joints), on_motor_id).fault(), MitFault::kBadConfig);
  std::vector<JointConfig> nine(9, JointConfig{});
  for (std::size_t i = 0; i < 9; ++i) nine[i].motor_id = static_cast<std::uint8_t>(i + 1);
  EXPECT_EQ(Bus(std::span<const JointConfig>(nine), MitBusConfig{}).fault(), MitFault::kBadConfig);
}

TEST(MitBus, BusOffIsABusErrorAndTheFirstFaultStays) {
  Rig r(three_joints());
  ASSERT_EQ(r.bring_up(), bus::BringUp::kReady);
  r.mit.on_bus_event(can::BusEvent::kErrorWarning);
  EXPECT_FALSE(r.mit.faulted());
  EXPECT_EQ(r.mit.bus_warnings(), 1u);
  r.mit.on_bus_event(can::BusEvent::kBusOff);
  r.mit.raise(
      bus::DriveFault{bus::FaultKind::kController, bus::Protocol::kMit, 0, 0, 0, 0, "controller"});
  EXPECT_EQ(r.mit.drive_fault().kind, bus::FaultKind::kBusError);
  Rig s(three_joints());
  s.mit.raise(bus::DriveFault{bus::FaultKind::kController, bus::Protocol::kMit, 0, 0, 7, 9, "law"});
  EXPECT_EQ(s.mit.drive_fault().kind, bus::FaultKind::kController);
  EXPECT_EQ(s.mit.drive_fault().detail, 9u);
  EXPECT_TRUE(s.mit.faulted());
}

TEST(MitBus, DisableSendsZeroCommands) {
  const auto joints = three_joints();
  Bus b(std::span<const JointConfig>(joints), MitBusConfig{});
  bus::BusOutbox out;
  b.disable(0, out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0], (can::Frame{1, 8, {0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x07, 0xFF}}));
  out.clear();
  b.release(0, out);
  EXPECT_EQ(out[2], (can::Frame{3, 8, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFD}}));
}

}  // namespace

// docs/protocol.md, "Which cycle a reply answers": the motors' first replies come 30 ms after the
// first zero command, after its retry (20 ms). The reply to the retry is stale: not the motor-mode
// acknowledgement, not a cycle's state; the run is the run without the delay, to the bit.
TEST(MitBus, FirstReplyAfterTheRetryLeavesTheRunAsWithoutTheDelay) {
  auto run = [](bool delayed, std::vector<Vec3>& jq, std::uint32_t& stale) {
    Rig r(three_joints());
    r.one_at_a_time = true;
    if (delayed) r.hold_replies_until_us = r.now_us + 30'000;
    ASSERT_EQ(r.bring_up(), bus::BringUp::kReady);
    r.enable();
    ASSERT_TRUE(r.mit.all_enabled());
    const Vec3 target(0.5, -0.3, 0.2);
    for (int k = 0; k < 60; ++k) {
      Vec3 tau = Vec3::Zero();
      for (int i = 0; i < 3; ++i) tau[i] = 2.0 * (target[i] - r.jq[i]) - 0.1 * r.jdq[i];
      r.cycle(tau);
      ASSERT_FALSE(r.mit.faulted()) << k << " " << r.mit.drive_fault().what;
      jq.push_back(r.jq);
    }
    EXPECT_EQ(r.mit.missed_feedback_cycles(), 0u);
    EXPECT_EQ(r.mit.late_replies(), 0u);
    stale = r.mit.stale_replies();
  };
  std::vector<Vec3> plain, delayed;
  std::uint32_t stale_plain = 0, stale_delayed = 0;
  run(false, plain, stale_plain);
  run(true, delayed, stale_delayed);
  ASSERT_EQ(plain.size(), delayed.size());
  for (std::size_t k = 0; k < plain.size(); ++k) EXPECT_EQ(plain[k], delayed[k]) << "cycle " << k;
  EXPECT_GT((plain.back() - plain.front()).norm(), 0.1);  // the arm moved: a shift would show
  EXPECT_EQ(stale_plain, 0u);
  EXPECT_EQ(stale_delayed, 3u);  // each motor's reply to the retry
}

TEST(MitBus, MotorThatAnswersEveryFrameTwiceIsNamed) {
  Rig r(three_joints());
  r.one_at_a_time = true;
  ASSERT_EQ(r.bring_up(), bus::BringUp::kReady);
  r.enable();
  r.twice_id = 2;
  const int cycles = r.cycles_until_fault();
  EXPECT_LE(cycles, 5);
  EXPECT_EQ(r.mit.drive_fault().kind, bus::FaultKind::kDuplicateFeedback);
  EXPECT_EQ(r.mit.drive_fault().node, 2);
}

// One reply a cycle late, in real time (a tolerance of 2): written off in its cycle, recognised
// when it comes, and the state of the cycle after is the newest reply, not the late one.
TEST(MitBus, ReplyOneCycleLateIsMatchedNotShifted) {
  Rig r(three_joints());
  r.one_at_a_time = true;
  ASSERT_EQ(r.bring_up(), bus::BringUp::kReady);
  r.enable();
  const Vec3 tau(0.5, 0.0, 0.0);  // joint 1 accelerates: each step's velocity is ~0.1 rad/s apart
  for (int k = 0; k < 40; ++k) {
    r.late_id = k == 20 ? 1 : 0;  // the reply to cycle 20's command comes after cycle 21's
    r.cycle(tau);
    ASSERT_FALSE(r.mit.faulted()) << k << " " << r.mit.drive_fault().what;
    if (k == 21) {
      EXPECT_EQ(r.last_missing, 1u);
    } else if (k > 21) {
      // This cycle's state is the reply to the last command: the velocity after the last step.
      const double want = r.dq_after_step[r.dq_after_step.size() - 2][0];
      const double older = r.dq_after_step[r.dq_after_step.size() - 3][0];
      EXPECT_NEAR(r.jdq[0], want, 0.03) << "cycle " << k;
      EXPECT_GT(std::abs(r.jdq[0] - older), 0.05) << "cycle " << k;
    }
  }
  EXPECT_EQ(r.mit.late_replies(), 1u);
  EXPECT_EQ(r.mit.missed_feedback_cycles(), 1u);
}

// In lockstep no cycle is missed: a reply a cycle late is a lost one, and the stop names the motor.
TEST(MitBus, RepliesOneCycleLateInLockstepStopNamingTheMotor) {
  MitBusConfig bcfg;
  bcfg.feedback_tolerance_cycles = 0;  // minorctl-ctrl --lockstep
  Rig r(three_joints(), bcfg);
  r.one_at_a_time = true;
  ASSERT_EQ(r.bring_up(), bus::BringUp::kReady);
  r.enable();
  for (int k = 0; k < 10; ++k) r.cycle(Vec3::Zero());
  ASSERT_FALSE(r.mit.faulted());
  r.late_id = 3;
  const int cycles = r.cycles_until_fault();
  EXPECT_EQ(cycles, 2);  // the first late reply is due in the cycle after
  EXPECT_EQ(r.mit.drive_fault().kind, bus::FaultKind::kFeedbackLost);
  EXPECT_EQ(r.mit.drive_fault().node, 3);
}

// The receive filter a program puts on the bus's socket (minorctl-ctrl): the replies only.
struct RecordingFilter {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> entries;
  bool add_masked(std::uint32_t id, std::uint32_t mask) {
    entries.emplace_back(id, mask);
    return true;
  }
};

TEST(MitBus, ReceivesOnlyTheMasterId) {
  const auto joints = three_joints();
  MitBusConfig cfg;
  cfg.master_id = 0x7F;
  Bus b(std::span<const JointConfig>(joints), cfg);
  RecordingFilter f;
  ASSERT_TRUE(b.add_receive_ids(f));
  ASSERT_EQ(f.entries.size(), 1u);
  EXPECT_EQ(f.entries[0], (std::pair<std::uint32_t, std::uint32_t>{0x7F, 0x7FF}));
}
