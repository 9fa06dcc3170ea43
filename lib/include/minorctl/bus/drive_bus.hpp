#pragma once
// The seam between the controller sequence and a drive protocol: what every protocol's host side
// (CiA 402, ODrive CAN Simple, MIT mode) offers for the joints on one CAN bus. Stepped by frames and
// time only: the caller feeds received frames and a free-running u32 microsecond clock (wrap-safe)
// and sends what lands in the outbox. No clock, no transport, no heap.
//
// The life of a bus, driven by bus::ControllerSequence:
//   start()            begin bring-up (wait for the drives, configure them)
//   on_frame() / poll() until bring_up() is kReady or kFailed
//   per cycle:         begin_cycle()  (CiA 402 sends SYNC here; the others nothing)
//                      on_frame() until feedback_complete() or the caller's deadline
//                      end_collection(); joint_state(); send_torques()
//   start_enabling()   before the first cycle; all_enabled() once the drives take torque
//   disable()          each cycle of the orderly end: zero torque, power stage off
//   safe_stop()        zero torque and the protocol's stop, stepped until it returns true
//   release()          at the very end: the drives back to their idle (pre-operational) state
// Joints are the bus's own, 0..size()-1; a vector argument holds at least size() entries.
#include <concepts>
#include <cstddef>
#include <cstdint>

#include "minorctl/bus/drive_fault.hpp"
#include "minorctl/can/frame.hpp"
#include "minorctl/can/outbox.hpp"
#include "minorctl/can/transport.hpp"

namespace minorctl::bus {

enum class BringUp : std::uint8_t {
  kWaiting,      // not every drive has answered yet
  kConfiguring,  // every drive answered; the start-up configuration runs
  kReady,        // configured and started: cycles may begin
  kFailed,       // fault() says why
};

// The joints one bus serves by default: the capacity parameter of every protocol's host side.
inline constexpr std::size_t kMaxJointsPerBus = 8;

// The frames a drive bus may queue between two flushes; every protocol fits its safe-stop step
// and its cycle for MaxJoints joints into this.
inline constexpr std::size_t kOutboxCapacity = 32;
using BusOutbox = can::Outbox<kOutboxCapacity>;

template <typename B, typename Vector>
concept DriveBus = requires(B& b, const B& cb, const can::Frame& rx, can::BusEvent event,
                            std::uint32_t now_us, BusOutbox& out, const Vector& tau, Vector& q,
                            Vector& dq, const DriveFault& f) {
  { B::kProtocol } -> std::convertible_to<Protocol>;
  { cb.size() } -> std::convertible_to<std::size_t>;
  { cb.node_of(std::size_t{}) } -> std::convertible_to<std::uint8_t>;
  // Bring-up.
  { b.start(now_us, out) } -> std::same_as<void>;
  { cb.bring_up() } -> std::same_as<BringUp>;
  { cb.first_silent_node() } -> std::convertible_to<std::uint8_t>;  // 0 once every drive answered
  // Every received frame and bus event; time-driven checks (timeouts, retries).
  { b.on_frame(rx, now_us, out) } -> std::same_as<void>;
  { b.on_bus_event(event) } -> std::same_as<void>;
  { b.poll(now_us, out) } -> std::same_as<void>;
  // The cycle.
  { b.begin_cycle(now_us, out) } -> std::same_as<void>;
  { cb.feedback_complete() } -> std::same_as<bool>;
  {
    b.end_collection(now_us)
    } -> std::convertible_to<std::size_t>;          // joints without fresh feedback
  { cb.joint_state(q, dq) } -> std::same_as<bool>;  // rad, rad/s; false: not convertible
  { cb.state_measured() } -> std::same_as<bool>;    // every joint has reported its state once
  { b.start_enabling(now_us, out) } -> std::same_as<void>;
  { cb.all_enabled() } -> std::same_as<bool>;
  {
    b.send_torques(tau, now_us, out)
    } -> std::convertible_to<std::uint32_t>;  // mask of clamped joints
  // The end.
  { b.disable(now_us, out) } -> std::same_as<void>;
  { b.safe_stop(now_us, out) } -> std::same_as<bool>;  // true when its last frame is queued
  { b.release(now_us, out) } -> std::same_as<void>;
  // Faults, in the neutral type; raise() records a controller-side one (the first one stays).
  { cb.drive_fault() } -> std::same_as<DriveFault>;
  { cb.faulted() } -> std::same_as<bool>;
  { b.raise(f) } -> std::same_as<void>;
  // Counters for the summary.
  { cb.malformed_frames() } -> std::convertible_to<std::uint32_t>;
  { cb.foreign_frames() } -> std::convertible_to<std::uint32_t>;
  { cb.missed_feedback_cycles() } -> std::convertible_to<std::uint64_t>;
};

}  // namespace minorctl::bus
