#pragma once
// A drive bus whose answers the test sets, and which logs every call by name: the seam's tests
// (controller_sequence_test.cpp, bus_group_test.cpp) drive bus::ControllerSequence and
// bus::BusGroup against it.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "minorctl/bus/drive_bus.hpp"

namespace minorctl::test {

using V = Eigen::Vector3d;

struct ScriptedBus {
  static constexpr bus::Protocol kProtocol = bus::Protocol::kMit;
  std::vector<std::string> calls;
  std::vector<V> torques;     // every send_torques()
  int polls_until_ready = 2;  // -1: never ready
  int sends_until_enabled = 3;
  int safe_stop_steps = 2;
  bool convertible = true;
  V q = V(0.1, 0.2, 0.3), dq = V::Zero();
  bus::DriveFault fault{};
  int polls = 0, sends = 0, stop_steps_done = 0;

  std::size_t joints = 3;        // size()
  std::uint8_t first_node = 1;   // node_of(i) = first_node + i
  std::uint8_t silent_node = 2;  // first_silent_node() until ready
  std::uint32_t malformed = 0, foreign = 0;
  std::uint64_t missed = 0;

  std::size_t size() const { return joints; }
  std::uint8_t node_of(std::size_t i) const { return static_cast<std::uint8_t>(first_node + i); }
  void start(std::uint32_t, bus::BusOutbox&) { calls.push_back("start"); }
  bus::BringUp bring_up() const {
    if (fault.kind != bus::FaultKind::kNone) return bus::BringUp::kFailed;
    return polls_until_ready >= 0 && polls >= polls_until_ready ? bus::BringUp::kReady
                                                                : bus::BringUp::kWaiting;
  }
  std::uint8_t first_silent_node() const {
    return bring_up() == bus::BringUp::kReady ? 0 : silent_node;
  }
  // A timeout the bus keeps: a poll at or after timeout_at_us (0: none) raises kLinkLost.
  std::uint32_t timeout_at_us = 0;
  int frames_until_complete = 0;  // feedback_complete() after this many frames in a cycle
  int cycle_frames = 0;
  void on_frame(const can::Frame&, std::uint32_t, bus::BusOutbox&) {
    ++cycle_frames;
    calls.push_back(faulted() ? "frame (faulted)" : "frame");
  }
  void on_bus_event(can::BusEvent) {}
  void poll(std::uint32_t now_us, bus::BusOutbox&) {
    ++polls;
    if (timeout_at_us != 0 && now_us >= timeout_at_us)
      raise(bus::DriveFault{bus::FaultKind::kLinkLost, kProtocol, 2, 0, 0, now_us, "timed out"});
  }
  void begin_cycle(std::uint32_t, bus::BusOutbox& out) {
    cycle_frames = 0;
    (void)out.push(can::Frame{});  // a SYNC
    calls.push_back("begin");
  }
  bool feedback_complete() const { return cycle_frames >= frames_until_complete; }
  std::size_t end_collection(std::uint32_t) {
    calls.push_back("end");
    return 0;
  }
  bool measured = true;  // state_measured()
  bool state_measured() const { return measured; }
  bool joint_state(V& q_out, V& dq_out) const {
    if (!convertible) return false;
    q_out = q;
    dq_out = dq;
    return true;
  }
  void start_enabling(std::uint32_t, bus::BusOutbox&) { calls.push_back("enable"); }
  bool all_enabled() const { return sends >= sends_until_enabled; }
  std::uint32_t send_torques(const V& tau, std::uint32_t, bus::BusOutbox&) {
    ++sends;
    torques.push_back(tau);
    calls.push_back("torque");
    return tau[0] > 100 ? 1u : 0u;
  }
  void disable(std::uint32_t, bus::BusOutbox&) { calls.push_back("disable"); }
  bool safe_stop(std::uint32_t, bus::BusOutbox&) {
    calls.push_back("stop");
    return ++stop_steps_done >= safe_stop_steps;
  }
  void release(std::uint32_t, bus::BusOutbox&) { calls.push_back("release"); }
  bus::DriveFault drive_fault() const { return fault; }
  bool faulted() const { return fault.kind != bus::FaultKind::kNone; }
  void raise(const bus::DriveFault& f) {
    if (!faulted()) fault = f;
  }
  std::uint32_t malformed_frames() const { return malformed; }
  std::uint32_t foreign_frames() const { return foreign; }
  std::uint64_t missed_feedback_cycles() const { return missed; }
};
static_assert(bus::DriveBus<ScriptedBus, V>);

}  // namespace minorctl::test
