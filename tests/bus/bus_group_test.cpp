// bus::BusGroup under bus::ControllerSequence: several buses as one arm. Against scripted buses
// (what each bus is asked, which joints it gets, faults and the safe stop per bus) and against
// MIT-mode motors on two in-memory wires, which must drive an arm exactly as the same motors on
// one wire do.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "minorctl/bus/bus_group.hpp"
#include "minorctl/bus/controller_sequence.hpp"
#include "minorctl/can/loopback.hpp"
#include "minorctl/mit/mit_bus.hpp"
#include "minorctl/mit/simulated_motors.hpp"
#include "scripted_bus.hpp"

namespace {

using namespace minorctl;
using test::ScriptedBus;
using test::V;
using Group = bus::BusGroup<ScriptedBus, 4>;
using Sequence = bus::ControllerSequence<ScriptedBus, V, 4>;

bus::SequenceConfig config(int run) {
  bus::SequenceConfig c;
  c.boot_timeout_us = 1000;
  c.max_enable_cycles = 10;
  c.run_cycles = run;
  c.ramp_cycles = 0;
  c.disable_cycles = 1;
  return c;
}

Group::Map map_of(std::vector<std::uint8_t> bus_of_joint) {
  Group::Map m;
  EXPECT_EQ(m.assign(std::span<const std::uint8_t>(bus_of_joint)), bus::JointMapStatus::kOk);
  return m;
}

// Joints 0 and 2 on bus 0 (nodes 1, 2), joint 1 on bus 1 (node 1 again: the buses are separate).
struct TwoScriptedBuses {
  TwoScriptedBuses() {
    a.joints = 2;
    a.q = V(0.1, 0.2, 99);
    b.joints = 1;
    b.q = V(0.7, 99, 99);
  }
  Group group() {
    std::array<ScriptedBus*, 2> buses{&a, &b};
    return Group(std::span<ScriptedBus* const>(buses), map_of({0, 1, 0}));
  }
  ScriptedBus a, b;
};

void bring_up(Sequence& seq, std::uint32_t& now) {
  seq.start(now);
  for (int i = 0; i < 10 && seq.poll(now) == bus::Phase::kBringUp; ++i) now += 100;
}

int count(const std::vector<std::string>& calls, const char* what) {
  return static_cast<int>(std::count(calls.begin(), calls.end(), std::string(what)));
}

TEST(BusGroup, EachBusGetsItsOwnJointsAndTheArmStateIsGatheredFromAll) {
  TwoScriptedBuses r;
  Sequence seq(r.group(), config(2));
  ASSERT_TRUE(seq.group().valid());
  EXPECT_EQ(seq.group().size(), 3u);
  EXPECT_EQ(seq.group().node_of(1), 1u);  // joint 1: bus 1's first node
  EXPECT_EQ(seq.group().node_of(2), 2u);
  std::uint32_t now = 0;
  bring_up(seq, now);
  ASSERT_EQ(seq.phase(), bus::Phase::kEnabling);
  V q, dq;
  ASSERT_EQ(seq.end_collection(now, q, dq), bus::Duty::kHold);
  EXPECT_EQ(q, V(0.1, 0.7, 0.2));
  (void)seq.command(V(10, 11, 12), now);
  ASSERT_EQ(r.a.torques.size(), 1u);
  ASSERT_EQ(r.b.torques.size(), 1u);
  EXPECT_EQ(r.a.torques[0].head<2>(), Eigen::Vector2d(10, 12));
  EXPECT_EQ(r.b.torques[0][0], 11);
  // Every bus is started, enabled and cycled once per cycle.
  for (const ScriptedBus* s : {&r.a, &r.b}) {
    EXPECT_EQ(count(s->calls, "start"), 1);
    EXPECT_EQ(count(s->calls, "enable"), 1);
    EXPECT_EQ(count(s->calls, "end"), 1);
  }
}

TEST(BusGroup, ClampMasksAreOverTheArmsJoints) {
  TwoScriptedBuses r;
  Sequence seq(r.group(), config(2));
  std::uint32_t now = 0;
  bring_up(seq, now);
  V q, dq;
  (void)seq.end_collection(now, q, dq);
  // A scripted bus reports its first joint clamped above 100 N m: bus 1's first joint is joint 1.
  EXPECT_EQ(seq.command(V(0, 500, 0), now), 1u << 1);
  (void)seq.end_collection(now, q, dq);
  EXPECT_EQ(seq.command(V(500, 0, 0), now), 1u << 0);
}

TEST(BusGroup, TheSequenceRunsToTheEndOnlyWhenEveryBusIsEnabled) {
  TwoScriptedBuses r;
  r.b.sends_until_enabled = 5;  // bus 1 takes longer
  Sequence seq(r.group(), config(1));
  std::uint32_t now = 0;
  bring_up(seq, now);
  int holds = 0;
  for (int guard = 0; guard < 50 && seq.cycling(); ++guard) {
    V q, dq;
    const bus::Duty d = seq.end_collection(now, q, dq);
    holds += d == bus::Duty::kHold ? 1 : 0;
    (void)seq.command(V::Zero(), now);
  }
  EXPECT_EQ(holds, 5);
  EXPECT_EQ(seq.phase(), bus::Phase::kDone);
  EXPECT_EQ(count(r.a.calls, "release"), 1);
  EXPECT_EQ(count(r.b.calls, "release"), 1);
}

TEST(BusGroup, AFaultOnTheSecondBusStopsTheRunAndNamesThatBus) {
  TwoScriptedBuses r;
  Sequence seq(r.group(), config(10));
  std::uint32_t now = 0;
  bring_up(seq, now);
  V q, dq;
  (void)seq.end_collection(now, q, dq);
  (void)seq.command(V::Zero(), now);
  r.b.fault = bus::DriveFault{
      bus::FaultKind::kFeedbackLost, bus::Protocol::kMit, 1, 0, 0, 3, "feedback lost"};
  EXPECT_EQ(seq.end_collection(now, q, dq), bus::Duty::kStop);
  EXPECT_TRUE(seq.faulted());
  EXPECT_EQ(seq.fault().kind, bus::FaultKind::kFeedbackLost);
  EXPECT_EQ(seq.fault().bus, 1u);
  EXPECT_EQ(seq.fault().node, 1u);
  // The safe stop goes to both buses: each is stepped until it is done, no more.
  r.a.safe_stop_steps = 2;
  r.b.safe_stop_steps = 4;
  int steps = 0;
  while (!seq.safe_stop(now) && steps < 20) ++steps;
  EXPECT_EQ(count(r.a.calls, "stop"), 2);
  EXPECT_EQ(count(r.b.calls, "stop"), 4);
  EXPECT_EQ(count(r.a.calls, "release"), 1);
  EXPECT_EQ(count(r.b.calls, "release"), 1);
  EXPECT_EQ(seq.phase(), bus::Phase::kStopped);
}

TEST(BusGroup, ABusThatNeverAnswersIsNamedWithItsBus) {
  TwoScriptedBuses r;
  r.b.polls_until_ready = -1;
  r.b.silent_node = 1;
  Sequence seq(r.group(), config(1));
  std::uint32_t now = 0;
  seq.start(now);
  while (seq.poll(now) == bus::Phase::kBringUp && now < 10'000) now += 100;
  ASSERT_EQ(seq.phase(), bus::Phase::kFailedToStart);
  EXPECT_EQ(seq.fault().kind, bus::FaultKind::kNoAnswer);
  EXPECT_EQ(seq.fault().node, 1u);
  EXPECT_EQ(seq.fault().bus, 1u);
}

TEST(BusGroup, BusesThatDoNotMatchTheMapFailToStart) {
  TwoScriptedBuses r;
  r.b.joints = 2;  // the map gives bus 1 one joint
  Sequence seq(r.group(), config(1));
  EXPECT_FALSE(seq.group().valid());
  std::uint32_t now = 0;
  seq.start(now);
  EXPECT_EQ(seq.poll(now), bus::Phase::kFailedToStart);
  EXPECT_EQ(seq.fault().kind, bus::FaultKind::kController);
  // No bus was asked for anything.
  EXPECT_TRUE(r.a.calls.empty());
  EXPECT_TRUE(r.b.calls.empty());
}

TEST(BusGroup, CountersAreSummedOverTheBuses) {
  TwoScriptedBuses r;
  r.a.malformed = 2;
  r.b.malformed = 3;
  r.a.foreign = 5;
  r.b.missed = 7;
  const Group g = r.group();
  EXPECT_EQ(g.malformed_frames(), 5u);
  EXPECT_EQ(g.foreign_frames(), 5u);
  EXPECT_EQ(g.missed_feedback_cycles(), 7u);
}

// --- MIT-mode motors on in-memory wires ------------------------------------------------------
// A toy arm (one inertia per joint, held where its motor rests), a PD law in the cycle, the
// lockstep of docs/protocol.md: once every motor on every bus holds a command, the arm steps and
// every motor replies.
using Vec3 = Eigen::Matrix<double, 3, 1>;
using MitBus = mit::MitBus<double>;
using MitSequence = bus::ControllerSequence<MitBus, Vec3, 4>;
using Wire = can::LoopbackBus<64, 2>;

struct MitRig {
  // bus_of_joint and the motor id of each joint (ids may repeat across buses).
  MitRig(std::vector<std::uint8_t> bus_of_joint, std::vector<std::uint8_t> ids)
      : wires(bus_of_joint.size()) {
    std::size_t buses = 0;
    for (auto b : bus_of_joint) buses = std::max<std::size_t>(buses, b + 1u);
    std::vector<std::vector<mit::JointConfig>> cfgs(buses);
    for (std::size_t j = 0; j < bus_of_joint.size(); ++j) {
      mit::JointConfig c{ids[j], mit::kAk80_9};
      c.gear_ratio = j == 1 ? 2.0f : 1.0f;
      c.sign = j == 2 ? -1 : 1;
      cfgs[bus_of_joint[j]].push_back(c);
    }
    for (std::size_t b = 0; b < buses; ++b) {
      mits.emplace_back(std::span<const mit::JointConfig>(cfgs[b]), mit::MitBusConfig{});
      motors.emplace_back();
      for (const auto& c : cfgs[b]) {
        mit::SimulatedMotorConfig mc;
        mc.motor_id = c.motor_id;
        mc.ranges = c.ranges;
        mc.lockstep = true;
        (void)motors.back().add(mc, mit::MotorGearing{c.gear_ratio, c.sign});
      }
    }
    std::vector<MitBus*> ptrs;
    for (auto& m : mits) ptrs.push_back(&m);
    bus::BusGroup<MitBus, 4>::Map map;
    EXPECT_EQ(map.assign(std::span<const std::uint8_t>(bus_of_joint)), bus::JointMapStatus::kOk);
    bus::SequenceConfig sc;
    sc.boot_timeout_us = 1'000'000;
    sc.max_enable_cycles = 50;
    sc.run_cycles = 200;
    sc.ramp_cycles = 5;
    sc.disable_cycles = 2;
    seq.emplace_back(bus::BusGroup<MitBus, 4>(std::span<MitBus* const>(ptrs), map), sc);
    buses_ = buses;
  }

  Wire::Endpoint host(std::size_t b) { return wires[b].endpoint<0>(); }
  Wire::Endpoint side(std::size_t b) { return wires[b].endpoint<1>(); }
  MitSequence& s() { return seq.front(); }

  bool all_commanded() const {
    for (std::size_t b = 0; b < buses_; ++b) {
      if (!motors[b].all_commanded()) return false;
    }
    return true;
  }
  // Everything in flight until the wires are quiet; the host reads its frames only if asked (after
  // a command the replies wait in its queue until the next cycle's collection, as on a socket).
  void exchange(bool host_reads = true) {
    for (int round = 0; round < 8; ++round) {
      for (std::size_t b = 0; b < buses_; ++b) {
        auto h = host(b);
        (void)s().out(b).flush(h);
      }
      for (std::size_t b = 0; b < buses_; ++b) {
        can::Received rx;
        auto sd = side(b);
        while (sd.receive(rx, 0) == can::IoStatus::kOk) {
          motors[b].on_frame(rx.frame, now_us, mout[b]);
          Vec3 qb, dqb;
          gather(b, qb, dqb);
          motors[b].answer_at_rest(qb, dqb, mout[b]);
        }
      }
      if (all_commanded()) {
        step();
        for (std::size_t b = 0; b < buses_; ++b) {
          Vec3 qb, dqb;
          gather(b, qb, dqb);
          motors[b].send_feedback(qb, dqb, mout[b]);
        }
      }
      for (std::size_t b = 0; b < buses_; ++b) {
        auto sd = side(b);
        (void)mout[b].flush(sd);
        can::Received rx;
        auto h = host(b);
        while (host_reads && h.receive(rx, 0) == can::IoStatus::kOk)
          s().on_frame(b, rx.frame, now_us);
      }
    }
  }
  void gather(std::size_t b, Vec3& qb, Vec3& dqb) const {
    qb.setZero();
    dqb.setZero();
    s_map().gather(b, q, qb);
    s_map().gather(b, dq, dqb);
  }
  const bus::BusGroup<MitBus, 4>::Map& s_map() const { return seq.front().group().map(); }
  void step() {
    Vec3 tau = Vec3::Zero();
    unsigned braked = 0;
    for (std::size_t b = 0; b < buses_; ++b) {
      Vec3 qb, dqb, tb = Vec3::Zero();
      gather(b, qb, dqb);
      motors[b].torques_Nm(qb, dqb, tb);
      s_map().scatter(b, tb, tau);
      braked |= s_map().arm_mask(b, motors[b].braked_mask());
    }
    applied.push_back(tau);
    for (int j = 0; j < 3; ++j) {
      if (braked & (1u << j)) {
        dq[j] = 0;
        continue;
      }
      dq[j] += tau[j] / 0.05 * 1e-3;
      q[j] += dq[j] * 1e-3;
    }
  }

  // The whole run: bring-up, the sequence's cycles with a PD law to q = (0.3, -0.2, 0.1).
  void run() {
    s().start(now_us);
    for (int i = 0; i < 2000 && s().poll(now_us) == bus::Phase::kBringUp; ++i) {
      exchange();
      now_us += 1000;
    }
    ASSERT_EQ(s().phase(), bus::Phase::kEnabling) << s().fault().what;
    exchange();
    for (int guard = 0; guard < 1000 && s().cycling(); ++guard) {
      s().begin_cycle(now_us);
      exchange();
      Vec3 qm, dqm;
      const bus::Duty d = s().end_collection(now_us, qm, dqm);
      ASSERT_NE(d, bus::Duty::kStop) << s().fault().what;
      measured.push_back(qm);
      const Vec3 tau = 40.0 * (Vec3(0.3, -0.2, 0.1) - qm) - 2.5 * dqm;
      (void)s().command(tau, now_us);
      exchange(false);
      now_us += 1000;
    }
  }

  std::vector<Wire> wires;
  std::vector<MitBus> mits;
  std::vector<mit::SimulatedMotors<>> motors;
  std::array<can::Outbox<32>, 4> mout{};
  std::vector<MitSequence> seq;
  std::size_t buses_ = 0;
  std::uint32_t now_us = 1000;
  Vec3 q = Vec3(0.05, 0.1, -0.1), dq = Vec3::Zero();
  std::vector<Vec3> applied, measured;
};

TEST(BusGroup, MitMotorsOnTwoBusesDriveTheArmExactlyAsOnOne) {
  MitRig one({0, 0, 0}, {1, 2, 3});
  MitRig two({0, 1, 0}, {1, 1, 2});  // motor id 1 on both buses: they are separate
  one.run();
  two.run();
  ASSERT_EQ(one.s().phase(), bus::Phase::kDone);
  ASSERT_EQ(two.s().phase(), bus::Phase::kDone);
  ASSERT_GT(one.applied.size(), 200u);
  ASSERT_EQ(one.applied.size(), two.applied.size());
  ASSERT_EQ(one.measured.size(), two.measured.size());
  for (std::size_t k = 0; k < one.applied.size(); ++k)
    ASSERT_EQ(one.applied[k], two.applied[k]) << "step " << k;
  for (std::size_t k = 0; k < one.measured.size(); ++k)
    ASSERT_EQ(one.measured[k], two.measured[k]) << "cycle " << k;
  // The law moved the arm towards its target, so the equality is not that of two idle runs.
  EXPECT_NEAR(two.q[0], 0.3, 0.05);
  EXPECT_NEAR(two.q[1], -0.2, 0.05);
  // Each bus carried only its own motors: the motor on bus 1 saw no frame for bus 0's motor 2.
  EXPECT_EQ(two.motors[1].unexpected_frames(), 0u);
  EXPECT_EQ(two.s().group().foreign_frames(), 0u);
}

}  // namespace
