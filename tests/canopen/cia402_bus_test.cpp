// The CiA 402 host side (canopen::Cia402Bus) against SimulatedDrives over an in-memory bus: the start-up
// sequence of docs/protocol.md, the PDO conversions, the synchronous RPDO semantics and the
// faults each side must detect. The expected numbers are computed here from the protocol's
// definitions, not read back from the code under test.
#include <gtest/gtest.h>

#include <algorithm>

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "minorctl/bus/controller_sequence.hpp"
#include "minorctl/canopen/cia402_bus.hpp"
#include "minorctl/canopen/simulated_drive.hpp"

namespace {

using namespace minorctl;
using Master = canopen::Cia402Bus<double, 8>;

struct Bench {
  canopen::NodeList<8> nodes;
  std::vector<canopen::SimulatedDrive> drives;
  Master master;
  bus::BusOutbox from_master;
  can::Outbox<> from_drives;
  std::uint32_t now = 1000;
  std::vector<can::Frame> wire;   // every frame that crossed the bus
  std::vector<int> tpdo1_frames;  // TPDO1s each drive sends per SYNC in cycle() (empty: one each)
  std::size_t missing_last_cycle = 0;  // what end_collection() returned in the last cycle()

  static canopen::NodeList<8> make_nodes(std::initializer_list<int> ids) {
    canopen::NodeList<8> l;
    for (int id : ids) EXPECT_EQ(l.add(static_cast<std::uint8_t>(id)), canopen::Status::kOk);
    return l;
  }
  Bench(std::initializer_list<int> ids, std::vector<canopen::SimulatedDriveConfig> cfgs,
        canopen::Cia402BusConfig mc = {})
      : nodes(make_nodes(ids)), master(nodes, mc) {
    for (const auto& c : cfgs) drives.emplace_back(c);
  }
  void deliver() {
    for (int guard = 0; guard < 64 && (from_master.size() + from_drives.size()) > 0; ++guard) {
      std::vector<can::Frame> batch;
      for (std::size_t i = 0; i < from_master.size(); ++i) batch.push_back(from_master[i]);
      for (std::size_t i = 0; i < from_drives.size(); ++i) batch.push_back(from_drives[i]);
      from_master.clear();
      from_drives.clear();
      for (const auto& f : batch) {
        wire.push_back(f);
        for (auto& d : drives) d.on_frame(f, now, from_drives);
        master.on_frame(f, now, from_master);
      }
    }
  }
  // Through the seam (bus::DriveBus): start() configures once every node has booted, the next
  // poll() starts them once every node is configured.
  void boot_and_configure() {
    for (auto& d : drives) d.boot(now, from_drives);
    deliver();
    ASSERT_EQ(master.first_silent_node(), 0);
    master.start(now, from_master);
    deliver();
    ASSERT_EQ(master.bring_up(), bus::BringUp::kConfiguring)
        << canopen::to_string(master.fault().fault);
    master.poll(now, from_master);
    deliver();
    ASSERT_EQ(master.bring_up(), bus::BringUp::kReady) << canopen::to_string(master.fault().fault);
  }
  // One cycle: SYNC (drives latch and answer TPDO1), then the master's RPDO1s.
  void cycle(const Eigen::Vector3d& tau, std::int32_t pos_inc = 0, std::int32_t vel_inc = 0) {
    now += 2000;
    master.begin_cycle(now, from_master);
    for (std::size_t i = 0; i < drives.size(); ++i) {
      drives[i].latch(from_drives);
      const int frames = i < tpdo1_frames.size() ? tpdo1_frames[i] : 1;
      for (int k = 0; k < frames; ++k) drives[i].send_tpdo1(pos_inc, vel_inc, from_drives);
    }
    deliver();
    missing_last_cycle = master.end_collection(now);
    master.send_torques(tau, now, from_master);
    deliver();
    for (auto& d : drives) d.tick(now, from_drives);
    deliver();
    master.poll(now, from_master);
  }
  int count_id(std::uint32_t id) const {
    int n = 0;
    for (const auto& f : wire) n += f.id == id ? 1 : 0;
    return n;
  }
};

canopen::SimulatedDriveConfig drive(std::uint8_t node, std::uint32_t rated_mNm = 200'000,
                                    std::uint32_t inc = 1u << 20, std::uint32_t revs = 1) {
  canopen::SimulatedDriveConfig c;
  c.node = node;
  c.rated_torque_mNm = rated_mNm;
  c.encoder_increments = inc;
  c.motor_revolutions = revs;
  return c;
}

TEST(Cia402Bus, StartUpReadsEachDrivesOwnScaling) {
  Bench b({4, 7, 9}, {drive(4, 150'000, 4096, 3), drive(7), drive(9, 80'000, 1u << 17, 1)});
  b.boot_and_configure();
  EXPECT_EQ(b.master.node(0).scaling.rated_torque_mNm, 150'000u);
  EXPECT_EQ(b.master.node(0).scaling.encoder_increments, 4096u);
  EXPECT_EQ(b.master.node(0).scaling.motor_revolutions, 3u);
  EXPECT_EQ(b.master.node(2).scaling.rated_torque_mNm, 80'000u);
  // Boot-up messages 0x700 + node with state 0, and the SDO traffic of six transfers per node.
  EXPECT_EQ(b.count_id(0x704), 1);
  EXPECT_EQ(b.count_id(0x604), 6);
  EXPECT_EQ(b.count_id(0x584), 6);
  for (const auto& d : b.drives) EXPECT_EQ(d.nmt_state(), canopen::NmtState::kOperational);
  // TPDO2 once after NMT start.
  EXPECT_EQ(b.count_id(0x284), 1);
}

// The start-up script on the wire, against the order docs/protocol.md ("Start-up sequence") gives.
TEST(Cia402Bus, StartUpSendsTheDocumentedSdoSequenceToEachDrive) {
  canopen::Cia402BusConfig mc;
  mc.heartbeat_ms = 50;
  Bench b({5}, {drive(5)}, mc);
  b.boot_and_configure();
  struct Expected {
    canopen::SdoRequestType type;
    std::uint16_t index;
    std::uint8_t sub;
    std::uint8_t size;
    std::uint32_t value;
  };
  const Expected expected[] = {
      {canopen::SdoRequestType::kDownload, 0x1017, 0, 2, 50},  // heartbeat producer time, ms
      {canopen::SdoRequestType::kDownload, 0x6060, 0, 1, 10},  // modes of operation = CST
      {canopen::SdoRequestType::kUpload, 0x6061, 0, 0, 0},     // modes of operation display
      {canopen::SdoRequestType::kUpload, 0x6076, 0, 0, 0},     // motor rated torque
      {canopen::SdoRequestType::kUpload, 0x608F, 1, 0, 0},     // encoder increments
      {canopen::SdoRequestType::kUpload, 0x608F, 2, 0, 0},     // motor revolutions
  };
  std::vector<canopen::SdoRequest> sent;
  for (const auto& f : b.wire) {
    canopen::SdoRequest r;
    if (f.id == 0x605 && canopen::decode_sdo_request(f, r) == canopen::Status::kOk)
      sent.push_back(r);
  }
  ASSERT_EQ(sent.size(), std::size(expected));
  for (std::size_t i = 0; i < sent.size(); ++i) {
    EXPECT_EQ(sent[i].type, expected[i].type) << "step " << i;
    EXPECT_EQ(sent[i].index, expected[i].index) << "step " << i;
    EXPECT_EQ(sent[i].subindex, expected[i].sub) << "step " << i;
    if (expected[i].type == canopen::SdoRequestType::kDownload) {
      EXPECT_EQ(sent[i].size, expected[i].size) << "step " << i;
      EXPECT_EQ(sent[i].value, expected[i].value) << "step " << i;
    }
  }
}

TEST(Cia402Bus, EnablesWithShutdownSwitchOnEnableAndAppliesTorqueAtTheNextSync) {
  Bench b({1, 2, 3}, {drive(1, 150'000), drive(2), drive(3)});
  b.boot_and_configure();
  b.master.start_enabling(b.now, b.from_master);
  const Eigen::Vector3d tau(12.34, -5.0, 0.0);
  int cycles = 0;
  while (!b.master.all_enabled() && cycles < 10) {
    b.cycle(tau);
    ++cycles;
  }
  ASSERT_TRUE(b.master.all_enabled());
  EXPECT_LE(cycles, 4);  // 0x06, 0x07, 0x0F, then operation enabled seen
  for (const auto& d : b.drives) EXPECT_EQ(d.state(), canopen::DriveState::kOperationEnabled);
  // The RPDO1 of the last cycle is pending until the next SYNC latches it.
  b.cycle(tau);
  // 12.34 N m of 150 N m rated = 82.27 per mille -> 82; -5 of 200 = -25.
  EXPECT_EQ(b.drives[0].applied_torque_permille(), 82);
  EXPECT_EQ(b.drives[1].applied_torque_permille(), -25);
  EXPECT_FALSE(b.drives[0].brake_engaged());
  EXPECT_FALSE(b.master.faulted());
}

TEST(Cia402Bus, BrakeHoldsAndTorqueIsZeroUntilOperationEnabled) {
  Bench b({1, 2, 3}, {drive(1), drive(2), drive(3)});
  b.boot_and_configure();
  for (const auto& d : b.drives) {
    EXPECT_TRUE(d.brake_engaged());
    EXPECT_EQ(d.applied_torque_permille(), 0);
  }
}

TEST(Cia402Bus, JointStateFromTpdo1UsesTheDrivesScaling) {
  Bench b({1, 2, 3}, {drive(1, 200'000, 4096, 3), drive(2), drive(3)});
  b.boot_and_configure();
  b.master.start_enabling(b.now, b.from_master);
  b.cycle(Eigen::Vector3d::Zero(), 1000, -500);
  Eigen::Vector3d q, dq;
  ASSERT_TRUE(b.master.joint_state(q, dq));
  const double two_pi = 2.0 * M_PI;
  EXPECT_NEAR(q[0], 1000.0 * 3.0 * two_pi / 4096.0, 1e-12);
  EXPECT_NEAR(dq[0], -500.0 * 3.0 * two_pi / 4096.0, 1e-12);
  EXPECT_NEAR(q[1], 1000.0 * two_pi / 1048576.0, 1e-12);
}

TEST(Cia402Bus, DriveFaultsOnRpdoTimeoutWithEmcy8250AndTheMasterStops) {
  canopen::SimulatedDriveConfig c = drive(2);
  c.rpdo_timeout_us = 10'000;
  Bench b({1, 2, 3}, {drive(1), c, drive(3)});
  b.boot_and_configure();
  b.master.start_enabling(b.now, b.from_master);
  for (int i = 0; i < 5; ++i) b.cycle(Eigen::Vector3d(1, 1, 1));
  ASSERT_EQ(b.drives[1].state(), canopen::DriveState::kOperationEnabled);
  EXPECT_EQ(b.drives[1].last_fault_code(), 0);
  b.now += 10'001;  // the controller goes silent
  b.drives[1].tick(b.now, b.from_drives);
  b.deliver();
  EXPECT_EQ(b.drives[1].state(), canopen::DriveState::kFault);
  EXPECT_EQ(b.drives[1].applied_torque_permille(), 0);
  EXPECT_TRUE(b.drives[1].brake_engaged());
  EXPECT_EQ(b.drives[1].last_fault_code(),
            canopen::emcy_code::kRpdoTimeout);  // the plant reports it
  EXPECT_EQ(b.drives[0].last_fault_code(), 0);
  ASSERT_GE(b.count_id(0x082), 1);
  // EMCY bytes: 0x8250 little endian, error register with the communication bit.
  for (const auto& f : b.wire) {
    if (f.id == 0x082) {
      EXPECT_EQ(f.data[0], 0x50);
      EXPECT_EQ(f.data[1], 0x82);
      EXPECT_EQ(f.data[2] & 0x10, 0x10);
    }
  }
  EXPECT_TRUE(b.master.faulted());
  EXPECT_EQ(b.master.fault().node, 2);
  EXPECT_TRUE(b.master.fault().fault == canopen::BusFault::kEmergency ||
              b.master.fault().fault == canopen::BusFault::kDriveFault);
}

TEST(Cia402Bus, HeartbeatLossIsDetected) {
  canopen::Cia402BusConfig mc;
  mc.heartbeat_timeout_us = 125'000;
  Bench b({1, 2, 3}, {drive(1), drive(2), drive(3)}, mc);
  b.boot_and_configure();
  b.now += 50'000;
  b.master.poll(b.now, b.from_master);
  EXPECT_FALSE(b.master.faulted());
  b.now += 100'000;  // 150 ms without a heartbeat
  b.master.poll(b.now, b.from_master);
  ASSERT_TRUE(b.master.faulted());
  EXPECT_EQ(b.master.fault().fault, canopen::BusFault::kHeartbeatLost);
  EXPECT_EQ(b.master.fault().node, 1);
}

TEST(Cia402Bus, TpdoTimeoutIsDetected) {
  canopen::Cia402BusConfig mc;
  mc.tpdo_timeout_us = 20'000;
  mc.heartbeat_timeout_us = 10'000'000;
  Bench b({1, 2, 3}, {drive(1), drive(2), drive(3)}, mc);
  b.boot_and_configure();
  b.master.begin_cycle(b.now, b.from_master);  // the first SYNC starts the TPDO1 timeout clock
  b.now += 19'000;
  b.master.poll(b.now, b.from_master);
  EXPECT_FALSE(b.master.faulted());
  b.now += 2'000;
  b.master.poll(b.now, b.from_master);
  ASSERT_TRUE(b.master.faulted());
  EXPECT_EQ(b.master.fault().fault, canopen::BusFault::kTpdoTimeout);
}

// --feedback-tolerance K: a node's TPDO1 may be missing from K cycles in a row, its last values
// standing in; the (K+1)-th in a row is a TPDO1 timeout naming the node and the cycles; a frame
// in between starts the count again.
TEST(Cia402Bus, MissingFeedbackIsToleratedForTheConfiguredCyclesInARowAndNoMore) {
  constexpr std::uint32_t kTolerance = 2;
  canopen::Cia402BusConfig mc;
  mc.feedback_tolerance_cycles = kTolerance;
  mc.tpdo_timeout_us = 1'000'000;  // the time-based timeout out of the way
  Bench b({1, 2, 3}, {drive(1), drive(2), drive(3)}, mc);
  b.boot_and_configure();
  b.master.start_enabling(b.now, b.from_master);
  for (int i = 0; i < 5; ++i) b.cycle(Eigen::Vector3d::Zero(), 1000);
  ASSERT_FALSE(b.master.faulted());
  EXPECT_EQ(b.missing_last_cycle, 0u);
  // Node 2 silent for K cycles, then back: tolerated, and its last position stands in.
  b.tpdo1_frames = {1, 0, 1};
  for (std::uint32_t i = 0; i < kTolerance; ++i) {
    b.cycle(Eigen::Vector3d::Zero(), 2000);
    EXPECT_EQ(b.missing_last_cycle, 1u);
  }
  EXPECT_FALSE(b.master.faulted());
  Eigen::Vector3d q, dq;
  ASSERT_TRUE(b.master.joint_state(q, dq));
  EXPECT_DOUBLE_EQ(q[1], 1000 * 2 * M_PI / (1u << 20));  // the last TPDO1 node 2 sent
  EXPECT_DOUBLE_EQ(q[0], 2000 * 2 * M_PI / (1u << 20));
  b.tpdo1_frames = {};
  b.cycle(Eigen::Vector3d::Zero());
  EXPECT_FALSE(b.master.faulted());
  // Silent again: K cycles pass, the K+1-th faults.
  b.tpdo1_frames = {1, 0, 1};
  for (std::uint32_t i = 0; i < kTolerance; ++i) b.cycle(Eigen::Vector3d::Zero());
  EXPECT_FALSE(b.master.faulted());
  b.cycle(Eigen::Vector3d::Zero());
  ASSERT_TRUE(b.master.faulted());
  EXPECT_EQ(b.master.fault().fault, canopen::BusFault::kTpdoTimeout);
  EXPECT_EQ(b.master.fault().node, 2);
  EXPECT_EQ(b.master.fault().detail, kTolerance + 1);
  EXPECT_EQ(b.master.missed_feedback_cycles(), 2 * kTolerance + 1);
}

TEST(Cia402Bus, MalformedFramesAreCountedAndChangeNothing) {
  Bench b({1, 2, 3}, {drive(1), drive(2), drive(3)});
  b.boot_and_configure();
  const auto before = b.drives[0].state();
  can::Frame bad_tpdo1{0x181, 1, {1}};
  can::Frame bad_rpdo1{0x201, 2, {0x0F, 0}};
  can::Frame bad_nmt{0x000, 2, {0x77, 0x01}};
  b.master.on_frame(bad_tpdo1, b.now, b.from_master);
  for (const auto& f : {bad_rpdo1, bad_nmt}) b.drives[0].on_frame(f, b.now, b.from_drives);
  EXPECT_EQ(b.master.malformed_frames(), 1u);
  EXPECT_EQ(b.drives[0].malformed_frames(), 2u);
  EXPECT_EQ(b.drives[0].state(), before);
  EXPECT_FALSE(b.drives[0].has_pending_rpdo());
  EXPECT_FALSE(b.master.faulted());
}

TEST(Cia402Bus, BusOffAndErrorPassiveAreFaultsWarningsAreNot) {
  Bench b({1, 2, 3}, {drive(1), drive(2), drive(3)});
  b.master.on_bus_event(can::BusEvent::kErrorWarning);
  b.master.on_bus_event(can::BusEvent::kLostArbitration);
  EXPECT_FALSE(b.master.faulted());
  EXPECT_EQ(b.master.bus_warnings(), 2u);
  b.master.on_bus_event(can::BusEvent::kBusOff);
  ASSERT_TRUE(b.master.faulted());
  EXPECT_EQ(b.master.fault().fault, canopen::BusFault::kBusOff);
  Bench c({1, 2, 3}, {drive(1), drive(2), drive(3)});
  c.master.on_bus_event(can::BusEvent::kErrorPassive);
  EXPECT_EQ(c.master.fault().fault, canopen::BusFault::kErrorPassive);
}

TEST(Cia402Bus, DriveRefusesOtherModesThanCst) {
  canopen::SimulatedDrive d(drive(1));
  can::Outbox<> out;
  d.boot(0, out);
  out.clear();
  // Expedited download, 1 byte, 0x6060:00 = 8 (cyclic synchronous position).
  can::Frame req{0x601, 8, {0x2F, 0x60, 0x60, 0x00, 0x08, 0, 0, 0}};
  d.on_frame(req, 0, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id, 0x581u);
  EXPECT_EQ(out[0].data[0], 0x80);  // abort
}

TEST(Cia402Bus, SdoAbortDuringConfigurationNamesTheNodeAndCode) {
  Bench b({1, 2, 3}, {drive(1), drive(2), drive(3)});
  for (auto& d : b.drives) d.boot(b.now, b.from_drives);
  b.deliver();
  b.master.start(b.now, b.from_master);  // every node booted: the configuration starts
  // Node 3 answers its first request with an abort (object does not exist) before the drive does.
  can::Frame abort{0x583, 8, {0x80, 0x17, 0x10, 0x00, 0x00, 0x00, 0x02, 0x06}};
  b.master.on_frame(abort, b.now, b.from_master);
  ASSERT_TRUE(b.master.faulted());
  EXPECT_EQ(b.master.fault().fault, canopen::BusFault::kSdoAborted);
  EXPECT_EQ(b.master.fault().node, 3);
  EXPECT_EQ(b.master.fault().detail, 0x06020000u);
}

TEST(Cia402Bus, TorqueBeyondTheFrameRangeIsReportedAsSaturated) {
  Bench b({1, 2, 3}, {drive(1, 100), drive(2), drive(3)});  // 0.1 N m rated: 3.2767 N m at most
  b.boot_and_configure();
  b.master.start_enabling(b.now, b.from_master);
  const std::uint32_t mask =
      b.master.send_torques(Eigen::Vector3d(10.0, 1.0, 0.0), b.now, b.from_master);
  EXPECT_EQ(mask, 1u);
  EXPECT_EQ(b.master.node(0).torque_saturations, 1u);
}

}  // namespace

// Two drives answering to one node id send two TPDO1s per SYNC: the master counts each node's
// TPDO1s against its SYNCs over the last 8 cycles and faults at a surplus of 3, naming the node.
// Late frames (none in one cycle, two in the next) and occasional extra frames are no fault.
TEST(Cia402Bus, MoreFeedbackFramesThanSyncsFromOneNodeAreADuplicateNodeId) {
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  struct Pattern {
    const char* name;
    int (*frames_of_node_2)(int cycle);
  };
  const Pattern tolerated[] = {
      {"late every other cycle", [](int k) { return k % 2 == 0 ? 0 : 2; }},
      {"one extra frame every 4th cycle", [](int k) { return k % 4 == 0 ? 2 : 1; }},
      {"lost every 3rd cycle", [](int k) { return k % 3 == 0 ? 0 : 1; }},
  };
  for (const auto& p : tolerated) {
    Bench b({1, 2, 3}, {drive(1), drive(2), drive(3)});
    b.boot_and_configure();
    for (int k = 0; k < 40; ++k) {
      b.tpdo1_frames = {1, p.frames_of_node_2(k), 1};
      b.cycle(zero);
    }
    EXPECT_FALSE(b.master.faulted())
        << p.name << ": " << canopen::to_string(b.master.fault().fault);
  }
  Bench b({1, 2, 3}, {drive(1), drive(2), drive(3)});
  b.boot_and_configure();
  b.cycle(zero);
  b.tpdo1_frames = {1, 2, 1};
  for (int k = 0; k < 2; ++k) {
    b.cycle(zero);
    EXPECT_FALSE(b.master.faulted()) << k;
  }
  b.cycle(zero);  // the third cycle with two frames
  ASSERT_TRUE(b.master.faulted());
  EXPECT_EQ(b.master.fault().fault, canopen::BusFault::kDuplicateFeedback);
  EXPECT_EQ(b.master.fault().node, 2);
  EXPECT_EQ(b.master.fault().detail, 3u);
}

// docs/protocol.md, "Which cycle a reply answers": a TPDO1 that comes after its cycle (written off
// there) is recognised when it comes: the next cycle's feedback is not complete with it alone, and
// the state is the TPDO1 that answers that cycle's SYNC.
TEST(Cia402Bus, Tpdo1AfterItsCycleIsNotTheNextCyclesFeedback) {
  canopen::Cia402BusConfig mc;
  mc.feedback_tolerance_cycles = 2;  // real time
  mc.tpdo_timeout_us = 1'000'000;
  Bench b({1, 2, 3}, {drive(1), drive(2), drive(3)}, mc);
  b.boot_and_configure();
  for (int k = 1; k <= 5; ++k) b.cycle(Eigen::Vector3d::Zero(), 1000 * k);
  ASSERT_FALSE(b.master.faulted());
  // The drives answer a SYNC with the position it latched; node 2's answer is held back.
  auto sync_held = [&](std::int32_t pos_inc, std::vector<can::Frame>& node2) {
    b.now += 2000;
    b.master.begin_cycle(b.now, b.from_master);
    for (auto& d : b.drives) {
      d.latch(b.from_drives);
      d.send_tpdo1(pos_inc, 0, b.from_drives);
    }
    can::Outbox<> rest;
    for (std::size_t i = 0; i < b.from_drives.size(); ++i) {
      if (b.from_drives[i].id == 0x182)
        node2.push_back(b.from_drives[i]);
      else
        (void)rest.push(b.from_drives[i]);
    }
    b.from_drives = rest;
    b.deliver();
  };
  std::vector<can::Frame> late, current;
  sync_held(6000, late);
  EXPECT_EQ(b.master.end_collection(b.now), 1u);  // node 2's TPDO1 missed its cycle
  b.master.send_torques(Eigen::Vector3d::Zero(), b.now, b.from_master);
  b.deliver();
  sync_held(7000, current);
  ASSERT_EQ(late.size(), 1u);
  ASSERT_EQ(current.size(), 1u);
  b.master.on_frame(late[0], b.now, b.from_master);
  EXPECT_FALSE(b.master.feedback_complete());  // it may be the late one: it is
  b.master.on_frame(current[0], b.now, b.from_master);
  EXPECT_TRUE(b.master.feedback_complete());
  EXPECT_EQ(b.master.end_collection(b.now), 0u);
  Eigen::Vector3d q, dq;
  ASSERT_TRUE(b.master.joint_state(q, dq));
  EXPECT_DOUBLE_EQ(q[1], 7000 * 2 * M_PI / (1u << 20));  // this cycle's SYNC, not the last one's
  EXPECT_EQ(b.master.late_replies(), 1u);
  EXPECT_EQ(b.master.stale_replies(), 0u);
  EXPECT_FALSE(b.master.faulted());
}

// Lockstep (no missed cycle tolerated): a TPDO1 late by one cycle is a lost one, naming the node.
TEST(Cia402Bus, Tpdo1LateByACycleInLockstepStopsNamingTheNode) {
  canopen::Cia402BusConfig mc;
  mc.feedback_tolerance_cycles = 0;
  mc.tpdo_timeout_us = 1'000'000;
  Bench b({1, 2, 3}, {drive(1), drive(2), drive(3)}, mc);
  b.boot_and_configure();
  for (int k = 0; k < 3; ++k) b.cycle(Eigen::Vector3d::Zero());
  ASSERT_FALSE(b.master.faulted());
  b.tpdo1_frames = {1, 1, 0};  // node 3's answer to this SYNC comes in the next cycle
  b.cycle(Eigen::Vector3d::Zero());
  ASSERT_TRUE(b.master.faulted());
  EXPECT_EQ(b.master.fault().fault, canopen::BusFault::kTpdoTimeout);
  EXPECT_EQ(b.master.fault().node, 3);
}

// The receive filter a program puts on the bus's socket (minorctl-ctrl): CiA 301's pre-defined
// connection set, written out here: EMCY 0x80, TPDO1 0x180, TPDO2 0x280, SDO response 0x580 and
// heartbeat 0x700, each + node, exactly; nothing of another node, no SYNC.
TEST(Cia402Bus, ReceivesEachNodesEmcyTpdosSdoResponsesAndHeartbeatOnly) {
  struct RecordingFilter {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> entries;
    bool add_masked(std::uint32_t id, std::uint32_t mask) {
      entries.emplace_back(id, mask);
      return true;
    }
  } f;
  Master m(Bench::make_nodes({2, 5}), canopen::Cia402BusConfig{});
  ASSERT_TRUE(m.add_receive_ids(f));
  std::vector<std::pair<std::uint32_t, std::uint32_t>> want;
  for (std::uint32_t n : {2u, 5u}) {
    for (std::uint32_t base : {0x080u, 0x180u, 0x280u, 0x580u, 0x700u})
      want.emplace_back(base + n, 0x7FFu);
  }
  EXPECT_EQ(f.entries, want);
}

// --- the seam: bus::ControllerSequence over Cia402Bus and SimulatedDrives, frames on the wire ---
namespace {

static_assert(bus::DriveBus<Master, Eigen::Vector3d>);

struct SequenceBench {
  using Sequence = bus::ControllerSequence<Master, Eigen::Vector3d>;
  canopen::NodeList<8> nodes = Bench::make_nodes({1, 2, 3});
  std::vector<canopen::SimulatedDrive> drives{canopen::SimulatedDrive(drive(1)),
                                              canopen::SimulatedDrive(drive(2)),
                                              canopen::SimulatedDrive(drive(3))};
  Master master;
  Sequence seq;
  can::Outbox<> from_drives;
  std::uint32_t now = 1000;
  std::vector<can::Frame> wire;
  int hold_syncs = 0;            // the TPDO1s answering the first this many SYNCs come late...
  std::vector<can::Frame> held;  // ...after the next SYNC's
  int syncs = 0;

  explicit SequenceBench(const bus::SequenceConfig& c, canopen::Cia402BusConfig mc = {})
      : master(nodes, mc), seq(master, c) {}
  // Everything queued on either side crosses the bus; RPDO1s take effect at once (lockstep).
  void deliver() {
    for (int guard = 0; guard < 64 && seq.out().size() + from_drives.size() > 0; ++guard) {
      std::vector<can::Frame> batch;
      for (std::size_t i = 0; i < seq.out().size(); ++i) batch.push_back(seq.out()[i]);
      for (std::size_t i = 0; i < from_drives.size(); ++i) batch.push_back(from_drives[i]);
      seq.out().clear();
      from_drives.clear();
      for (const auto& f : batch) {
        wire.push_back(f);
        if (f.id == 0x080) ++syncs;
        for (auto& d : drives) {
          d.on_frame(f, now, from_drives);
          if (f.id != 0x080) continue;
          if (syncs <= hold_syncs) {
            can::Outbox<> o;
            d.send_tpdo1(syncs, 0, o);  // the position says which SYNC it answers
            for (std::size_t k = 0; k < o.size(); ++k) held.push_back(o[k]);
          } else {
            // What was held goes out first, in order: late, before this SYNC's answer.
            for (const auto& h : held) (void)from_drives.push(h);
            held.clear();
            d.send_tpdo1(syncs, 0, from_drives);
          }
        }
        seq.on_frame(f, now);
      }
      for (auto& d : drives) d.latch(from_drives);
    }
  }
  void bring_up() {
    for (auto& d : drives) d.boot(now, from_drives);
    seq.start(now);
    for (int i = 0; i < 20 && seq.poll(now) == bus::Phase::kBringUp; ++i) {
      deliver();
      now += 1000;
    }
    deliver();
  }
  // Cycles with zero torque until the sequence leaves `phase` (or a limit).
  void cycle_while(bus::Phase phase, int limit = 100) {
    for (int i = 0; i < limit && seq.phase() == phase; ++i) {
      now += 2000;
      seq.begin_cycle(now);
      deliver();
      Eigen::Vector3d q, dq;
      if (seq.end_collection(now, q, dq) == bus::Duty::kStop) return;
      seq.command(Eigen::Vector3d::Zero(), now);
      deliver();
      for (auto& d : drives) d.tick(now, from_drives);
      deliver();
    }
  }
};

bus::SequenceConfig short_run() {
  bus::SequenceConfig c;
  c.boot_timeout_us = 100'000;
  c.max_enable_cycles = 20;
  c.run_cycles = 5;
  c.ramp_cycles = 2;
  c.disable_cycles = 3;
  return c;
}

// The first TPDOs late (docs/protocol.md, "Which cycle a reply answers"): the answers to the first
// SYNC come after the second SYNC's. In real time (a tolerance of 2) the first cycle misses them,
// they are recognised as late when they come, and the second cycle's state is the second SYNC's;
// in lockstep (no tolerance) the first cycle's miss is a stop naming the node.
TEST(Cia402Bus, SeamFirstTpdosAfterTheNextSyncAreLateNotTheNextCyclesState) {
  canopen::Cia402BusConfig mc;
  mc.feedback_tolerance_cycles = 2;
  mc.tpdo_timeout_us = 1'000'000;
  SequenceBench b(short_run(), mc);
  b.hold_syncs = 1;
  b.bring_up();
  ASSERT_EQ(b.seq.phase(), bus::Phase::kEnabling) << b.seq.fault().what;
  std::vector<double> q1;  // joint 1 of each cycle's state: the SYNC it answers, in increments
  for (int i = 0; i < 6 && b.seq.cycling(); ++i) {
    b.now += 2000;
    b.seq.begin_cycle(b.now);
    b.deliver();
    Eigen::Vector3d q = Eigen::Vector3d::Zero(), dq = Eigen::Vector3d::Zero();
    if (b.seq.end_collection(b.now, q, dq) == bus::Duty::kStop) break;
    q1.push_back(q[0] / (2 * M_PI / (1u << 20)));
    b.seq.command(Eigen::Vector3d::Zero(), b.now);
    b.deliver();
  }
  ASSERT_FALSE(b.seq.faulted()) << b.seq.fault().what;
  ASSERT_GE(q1.size(), 3u);
  EXPECT_EQ(b.master.missed_feedback_cycles(), 3u);  // each node, in the first cycle
  EXPECT_EQ(b.master.late_replies(), 3u);
  for (std::size_t k = 1; k < q1.size(); ++k)
    EXPECT_NEAR(q1[k], static_cast<double>(k + 1), 1e-6) << "cycle " << k;

  canopen::Cia402BusConfig lockstep = mc;
  lockstep.feedback_tolerance_cycles = 0;
  SequenceBench l(short_run(), lockstep);
  l.hold_syncs = 1;
  l.bring_up();
  l.cycle_while(bus::Phase::kEnabling);
  ASSERT_TRUE(l.seq.faulted());
  EXPECT_EQ(l.seq.fault().kind, bus::FaultKind::kFeedbackLost);
  EXPECT_EQ(l.seq.fault().node, 1);
}

// The first cycle without a TPDO1 has no joint state: the master's position is then a default 0,
// and holding it would pull the arm to a pose it was never in. The hold is the first measured
// pose (the second SYNC's), and the torque before it is zero.
TEST(Cia402Bus, SeamHoldsTheFirstMeasuredPoseNotTheDefaultOfAMissingTpdo1) {
  canopen::Cia402BusConfig mc;
  mc.feedback_tolerance_cycles = 2;
  mc.tpdo_timeout_us = 1'000'000;
  SequenceBench b(short_run(), mc);
  b.hold_syncs = 1;
  b.bring_up();
  ASSERT_EQ(b.seq.phase(), bus::Phase::kEnabling) << b.seq.fault().what;
  std::vector<bus::Duty> duties;
  for (int i = 0; i < 2; ++i) {
    b.now += 2000;
    b.seq.begin_cycle(b.now);
    b.deliver();
    Eigen::Vector3d q = Eigen::Vector3d::Zero(), dq = Eigen::Vector3d::Zero();
    duties.push_back(b.seq.end_collection(b.now, q, dq));
    b.seq.command(Eigen::Vector3d::Constant(5.0), b.now);  // what a caller would hold with
    b.deliver();
  }
  ASSERT_FALSE(b.seq.faulted()) << b.seq.fault().what;
  EXPECT_EQ(duties, (std::vector<bus::Duty>{bus::Duty::kSequence, bus::Duty::kHold}));
  const double inc_rad = 2 * M_PI / (1u << 20);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(b.seq.hold_position_rad()[j], 2 * inc_rad, 1e-12) << j;
  // The RPDO1s: the first cycle's carry zero torque, the second's the caller's.
  std::vector<std::int16_t> torques;
  for (const auto& f : b.wire) {
    canopen::Rpdo1 r;
    if (f.id == 0x201 && canopen::decode_rpdo1(f, r) == canopen::Status::kOk)
      torques.push_back(r.target_torque_permille);
  }
  ASSERT_GE(torques.size(), 2u);
  EXPECT_EQ(torques[torques.size() - 2], 0);
  EXPECT_NE(torques.back(), 0);
}

TEST(Cia402Bus, SeamBringUpConfiguresEveryDriveThenStartsThemAll) {
  SequenceBench b(short_run());
  b.bring_up();
  ASSERT_EQ(b.seq.phase(), bus::Phase::kEnabling) << b.seq.fault().what;
  EXPECT_EQ(b.master.bring_up(), bus::BringUp::kReady);
  for (const auto& d : b.drives) EXPECT_EQ(d.nmt_state(), canopen::NmtState::kOperational);
  // NMT start (0x000, command 1) of each node, after its last SDO response.
  std::size_t last_sdo = 0, first_start = b.wire.size();
  for (std::size_t i = 0; i < b.wire.size(); ++i) {
    if ((b.wire[i].id & 0x780u) == 0x580u) last_sdo = i;
    if (b.wire[i].id == 0x000 && b.wire[i].data[0] == 0x01 && first_start == b.wire.size())
      first_start = i;
  }
  EXPECT_LT(last_sdo, first_start);
}

TEST(Cia402Bus, SeamOrderlyEndIsShutdownThenPreOperational) {
  SequenceBench b(short_run());
  b.bring_up();
  for (int guard = 0; guard < 5 && b.seq.cycling(); ++guard) b.cycle_while(b.seq.phase());
  ASSERT_EQ(b.seq.phase(), bus::Phase::kDone) << b.seq.fault().what;
  // The last RPDO1s carry shutdown (0x0006) with zero torque; then NMT enter pre-operational to all.
  ASSERT_GE(b.wire.size(), 4u);
  const can::Frame& nmt = b.wire.back();
  EXPECT_EQ(nmt.id, 0x000u);
  EXPECT_EQ(nmt.data[0], 0x80);
  EXPECT_EQ(nmt.data[1], 0x00);
  for (const auto& d : b.drives) {
    EXPECT_EQ(d.state(), canopen::DriveState::kReadyToSwitchOn);
    EXPECT_EQ(d.applied_torque_permille(), 0);
    EXPECT_TRUE(d.brake_engaged());
    EXPECT_EQ(d.nmt_state(), canopen::NmtState::kPreOperational);
  }
}

TEST(Cia402Bus, SeamSafeStopIsQuickStopTwiceThenDisableVoltageTwiceEachFollowedBySync) {
  SequenceBench b(short_run());
  b.bring_up();
  b.cycle_while(bus::Phase::kEnabling);
  b.cycle_while(bus::Phase::kRunning, 2);
  ASSERT_EQ(b.seq.phase(), bus::Phase::kRunning);
  for (const auto& d : b.drives) ASSERT_EQ(d.state(), canopen::DriveState::kOperationEnabled);
  const std::size_t from = b.wire.size();
  while (!b.seq.safe_stop(b.now)) b.deliver();
  b.deliver();
  EXPECT_EQ(b.seq.phase(), bus::Phase::kStopped);
  // What the controller sent: 4 x (RPDO1 of nodes 1-3, SYNC), then NMT pre-operational.
  std::vector<can::Frame> sent;
  for (std::size_t i = from; i < b.wire.size(); ++i) {
    const std::uint32_t fc = b.wire[i].id & 0x780u;
    if (fc == 0x200u || b.wire[i].id == 0x080u || b.wire[i].id == 0x000u) sent.push_back(b.wire[i]);
  }
  ASSERT_EQ(sent.size(), 17u);
  const std::uint16_t words[] = {0x0002, 0x0002, 0x0000, 0x0000};
  for (int step = 0; step < 4; ++step) {
    for (int n = 0; n < 3; ++n) {
      const can::Frame& f = sent[static_cast<std::size_t>(4 * step + n)];
      EXPECT_EQ(f.id, 0x201u + static_cast<std::uint32_t>(n)) << "step " << step;
      EXPECT_EQ(f.data[0] | (f.data[1] << 8), words[step]) << "step " << step;
      EXPECT_EQ(f.data[2] | (f.data[3] << 8), 0) << "zero torque, step " << step;
    }
    EXPECT_EQ(sent[static_cast<std::size_t>(4 * step + 3)].id, 0x080u)
        << "SYNC after step " << step;
  }
  EXPECT_EQ(sent[16].id, 0x000u);
  EXPECT_EQ(sent[16].data[0], 0x80);
  for (const auto& d : b.drives) {
    EXPECT_EQ(d.state(), canopen::DriveState::kSwitchOnDisabled);
    EXPECT_EQ(d.applied_torque_permille(), 0);
  }
}

TEST(Cia402Bus, SeamReportsANodeThatNeverBootsAtTheBootTimeout) {
  SequenceBench b(short_run());
  b.drives.pop_back();  // node 3 is not on the bus
  b.bring_up();
  for (int i = 0; i < 200 && b.seq.poll(b.now) == bus::Phase::kBringUp; ++i) {
    b.deliver();
    b.now += 1000;
  }
  ASSERT_EQ(b.seq.phase(), bus::Phase::kFailedToStart);
  EXPECT_EQ(b.seq.fault().kind, bus::FaultKind::kNoAnswer);
  EXPECT_EQ(b.seq.fault().node, 3);
}

TEST(Cia402Bus, SeamFaultKeepsTheProtocolsOwnCodeAndWords) {
  SequenceBench b(short_run());
  b.bring_up();
  b.cycle_while(bus::Phase::kEnabling);
  // Node 2 sends an EMCY (RPDO timeout): the master's own fault, seen through the seam.
  can::Frame emcy;
  ASSERT_EQ(canopen::encode_emcy(canopen::Emcy{2, 0x8250, canopen::error_register::kGeneric}, emcy),
            canopen::Status::kOk);
  b.seq.on_frame(emcy, b.now);
  const bus::DriveFault f = b.seq.fault();
  EXPECT_EQ(f.kind, bus::FaultKind::kDriveFault);
  EXPECT_EQ(f.protocol, bus::Protocol::kCia402);
  EXPECT_EQ(f.node, 2);
  EXPECT_EQ(f.code, static_cast<std::uint32_t>(canopen::BusFault::kEmergency));
  EXPECT_EQ(f.detail, 0x8250u);
  EXPECT_STREQ(f.what, "emergency message");
}

TEST(Cia402Bus, SeamFaultsRaisedByTheSequenceStopTheBusAndKeepTheirWords) {
  // The sequence raises with the bus's protocol but no CiA 402 code (0 would read as kNone).
  for (const bus::FaultKind k : {bus::FaultKind::kEnableFailed, bus::FaultKind::kNoAnswer,
                                 bus::FaultKind::kController, bus::FaultKind::kConfiguration}) {
    Master m(Bench::make_nodes({1, 2}), {});
    m.raise(bus::DriveFault{k, bus::Protocol::kCia402, 2, 0, 0, 7, "raised by the sequence"});
    EXPECT_TRUE(m.faulted()) << bus::to_string(k);
    EXPECT_NE(m.fault().fault, canopen::BusFault::kNone);
    EXPECT_EQ(m.drive_fault().kind, k);
    EXPECT_STREQ(m.drive_fault().what, "raised by the sequence");
    EXPECT_EQ(m.drive_fault().detail, 7u);
    // The first fault stays.
    m.on_bus_event(can::BusEvent::kBusOff);
    EXPECT_EQ(m.drive_fault().kind, k);
  }
}

TEST(Cia402Bus, SetLockstepAllowsOneLostHeartbeatPlusTheFeedbackWaits) {
  // Against the expression minorctl-ctrl evaluated in double before it moved into the library:
  // max(2.5 periods, 2 periods + 2 (tolerance + 1) wait), the waits at most 4e9 us.
  for (const std::uint32_t tolerance : {0u, 1u, 3u, 1000u, 0xFFFF'FFFFu}) {
    for (const std::uint32_t wait_us : {0u, 1'000u, 20'000u, 500'000u, 60'000'000u}) {
      for (const std::uint16_t hb_ms :
           {std::uint16_t{10}, std::uint16_t{100}, std::uint16_t{1000}}) {
        canopen::Cia402BusConfig c;
        c.heartbeat_ms = hb_ms;
        c.feedback_tolerance_cycles = tolerance;
        canopen::set_lockstep(c, wait_us);
        const double waits = std::min(4e9, 2.0 * (std::min<double>(tolerance, 1e6) + 1) * wait_us);
        const double expected =
            std::min(4294967295.0, std::max(hb_ms * 2500.0, hb_ms * 2000.0 + waits));
        EXPECT_EQ(c.heartbeat_timeout_us, static_cast<std::uint32_t>(expected))
            << "tolerance " << tolerance << ", wait " << wait_us << " us, heartbeat " << hb_ms
            << " ms";
        EXPECT_EQ(c.tpdo_timeout_us, 0xFFFF'FFFFu) << "no wall-clock TPDO1 timeout in lockstep";
        EXPECT_EQ(c.feedback_tolerance_cycles, tolerance) << "the tolerance is the caller's";
      }
    }
  }
}

}  // namespace
