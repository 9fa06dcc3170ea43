#pragma once
// The loop around bus::ControllerSequence, written once for minorctl-ctrl, the R5F CAN master and
// the Cortex-M closed loop: the bring-up pump, each cycle's collection of feedback, the command,
// and the safe stop, with every flush inside, so no caller can forget one. Each caller keeps only
// its clock, its transport and its output, in an Io:
//   now_us()       the bus layer's u32 microseconds (wrap-safe);
//   pump(t_us)     at most t_us for a frame or bus event, handed to the sequence (seq.on_frame(),
//                  seq.on_bus_event()); false when nothing more can come in this wait (a failed
//                  transport; an in-memory bus that has delivered everything queued);
//   flush()        sends what the sequence queued;
//   optional: cycle_begun() after begin_cycle() (a caller that counts a cycle's traffic),
//   collection_ended() before end_collection(), settle() after each step of the safe stop is sent
//   (an in-memory bus: the drives act on it before the next).
// Per cycle: Duty d = collect(io, wait_us, q, dq); compute the torque for d; command(io, tau), or
// withhold() when it came too late; kStop -> safe_stop(io). No heap, no clock of its own.
#include <algorithm>
#include <concepts>
#include <cstdint>

#include "minorctl/bus/controller_sequence.hpp"

namespace minorctl::bus {

template <typename Io>
concept LoopIo = requires(Io& io, std::int32_t timeout_us) {
  { io.now_us() } -> std::convertible_to<std::uint32_t>;
  { io.pump(timeout_us) } -> std::same_as<bool>;
  { io.flush() } -> std::same_as<void>;
};

template <typename Sequence>
class ControllerLoop {
 public:
  static constexpr std::int32_t kBringUpPump_us = 10'000;  // bring-up polls at least this often
  static constexpr std::int32_t kCollectPump_us = 100'000;

  explicit ControllerLoop(Sequence& seq) : seq_(seq) {}

  // start(), then the sequence's time-driven bring-up between frames: returns kEnabling, or
  // kFailedToStart (seq.fault()), or kBringUp when the transport failed during it.
  template <LoopIo Io>
  Phase bring_up(Io& io) {
    seq_.start(static_cast<std::uint32_t>(io.now_us()));
    io.flush();
    while (seq_.poll(static_cast<std::uint32_t>(io.now_us())) == Phase::kBringUp) {
      if (!io.pump(kBringUpPump_us)) break;
    }
    io.flush();
    return seq_.phase();
  }

  // Opens the cycle (SYNC, where the protocol has one), feeds frames until every joint's feedback
  // came, a fault, or wait_us, and ends the collection: the duty of the cycle.
  template <LoopIo Io, typename Vector>
  Duty collect(Io& io, std::uint32_t wait_us, Vector& q_rad, Vector& dq_radps) {
    seq_.begin_cycle(static_cast<std::uint32_t>(io.now_us()));
    if constexpr (requires { io.cycle_begun(); }) io.cycle_begun();
    io.flush();
    const std::uint32_t start_us = static_cast<std::uint32_t>(io.now_us());
    while (!seq_.feedback_complete() && !seq_.faulted()) {
      const std::uint32_t waited_us = static_cast<std::uint32_t>(io.now_us()) - start_us;
      if (waited_us >= wait_us) break;
      const std::uint32_t left_us = std::min<std::uint32_t>(wait_us - waited_us, kCollectPump_us);
      if (!io.pump(static_cast<std::int32_t>(left_us))) break;
    }
    if constexpr (requires { io.collection_ended(); }) io.collection_ended();
    return seq_.end_collection(static_cast<std::uint32_t>(io.now_us()), q_rad, dq_radps);
  }

  // The cycle's torque on the wire (kHold, kRun: the caller's; kSequence: the sequence's own).
  // Returns the mask of the joints the bus clamped.
  template <LoopIo Io, typename Vector>
  std::uint32_t command(Io& io, const Vector& torque_Nm) {
    const std::uint32_t clamped = seq_.command(torque_Nm, static_cast<std::uint32_t>(io.now_us()));
    io.flush();
    return clamped;
  }
  // The torque came too late to be sent: the drives keep the last one until their own timeout.
  void withhold() { seq_.withhold(); }

  // The sequence's safe stop, each step on the wire (and settled) before the next.
  template <LoopIo Io>
  void safe_stop(Io& io) {
    bool done = false;
    while (!done) {
      done = seq_.safe_stop(static_cast<std::uint32_t>(io.now_us()));
      io.flush();
      if constexpr (requires { io.settle(); }) io.settle();
    }
  }

  Sequence& sequence() { return seq_; }
  const Sequence& sequence() const { return seq_; }

 private:
  Sequence& seq_;
};

}  // namespace minorctl::bus
