#pragma once
// Several CAN buses of one protocol serving one arm: a 7-joint arm at 1 kHz does not fit on one
// classic CAN bus (docs/protocol.md, bus load). The group holds the buses (the caller owns them)
// and a JointMap, and offers bus::ControllerSequence what one DriveBus offers, with a bus index
// where frames come in and go out: every bus steps together (one cycle serves every bus), joint
// vectors are the arm's and are gathered and scattered per bus, a fault on any bus is the
// group's (the first bus's in bus order, with DriveFault::bus saying which). No heap.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "minorctl/bus/drive_bus.hpp"
#include "minorctl/bus/joint_map.hpp"

namespace minorctl::bus {

// The buses one controller drives at most, by default.
inline constexpr std::size_t kMaxBuses = 4;
// The joints of one arm at most (clamp masks are 32 bits).
inline constexpr std::size_t kMaxArmJoints = 32;
// The joints of an arm over MaxBuses buses.
template <std::size_t MaxBuses = kMaxBuses>
using BusJointMap = JointMap<kMaxArmJoints, MaxBuses, kMaxJointsPerBus>;

template <typename Bus, std::size_t MaxBuses = kMaxBuses>
class BusGroup {
 public:
  using Map = BusJointMap<MaxBuses>;
  using Outboxes = std::array<BusOutbox, MaxBuses>;
  static constexpr Protocol kProtocol = Bus::kProtocol;
  static constexpr std::size_t kCapacity = MaxBuses;

  BusGroup() = default;
  // One bus serving every joint.
  explicit BusGroup(Bus& only) {
    buses_[0] = &only;
    valid_ = map_.assign_single(only.size()) == JointMapStatus::kOk;
  }
  // buses[b] serves the joints map gives it; each bus's size() must match. valid() says whether they did.
  BusGroup(std::span<Bus* const> buses, const Map& map) : map_(map) {
    valid_ = buses.size() == map.buses() && buses.size() <= MaxBuses && buses.size() > 0;
    for (std::size_t b = 0; valid_ && b < buses.size(); ++b) {
      buses_[b] = buses[b];
      valid_ = buses[b] != nullptr && buses[b]->size() == map.joints_on(b);
    }
  }

  bool valid() const { return valid_; }
  std::size_t buses() const { return valid_ ? map_.buses() : 0; }
  Bus& bus(std::size_t b) { return *buses_[b]; }
  const Bus& bus(std::size_t b) const { return *buses_[b]; }
  const Map& map() const { return map_; }
  std::size_t size() const { return valid_ ? map_.joints() : 0; }
  std::uint8_t node_of(std::size_t joint) const {
    return bus(map_.bus_of(joint)).node_of(map_.local(joint));
  }

  // --- bring-up --------------------------------------------------------------------------------
  void start(std::uint32_t now_us, Outboxes& out) {
    for (std::size_t b = 0; b < buses(); ++b) {
      stopped_[b] = false;
      bus(b).start(now_us, out[b]);
    }
  }
  BringUp bring_up() const {
    if (!valid_) return BringUp::kFailed;
    bool all_ready = true, any_waiting = false;
    for (std::size_t b = 0; b < buses(); ++b) {
      const BringUp s = bus(b).bring_up();
      if (s == BringUp::kFailed) return BringUp::kFailed;
      all_ready = all_ready && s == BringUp::kReady;
      any_waiting = any_waiting || s == BringUp::kWaiting;
    }
    return all_ready ? BringUp::kReady : (any_waiting ? BringUp::kWaiting : BringUp::kConfiguring);
  }
  // The first drive (in bus order) that has not answered; bus_index gets its bus. 0: all answered.
  std::uint8_t first_silent_node(std::size_t& bus_index) const {
    for (std::size_t b = 0; b < buses(); ++b) {
      const std::uint8_t n = bus(b).first_silent_node();
      if (n != 0) {
        bus_index = b;
        return n;
      }
    }
    bus_index = 0;
    return 0;
  }

  // --- frames and time -------------------------------------------------------------------------
  void on_frame(std::size_t b, const can::Frame& rx, std::uint32_t now_us, Outboxes& out) {
    bus(b).on_frame(rx, now_us, out[b]);
  }
  void on_bus_event(std::size_t b, can::BusEvent e) { bus(b).on_bus_event(e); }
  void poll(std::uint32_t now_us, Outboxes& out) {
    for (std::size_t b = 0; b < buses(); ++b) bus(b).poll(now_us, out[b]);
  }

  // --- the cycle -------------------------------------------------------------------------------
  void begin_cycle(std::uint32_t now_us, Outboxes& out) {
    for (std::size_t b = 0; b < buses(); ++b) bus(b).begin_cycle(now_us, out[b]);
  }
  bool feedback_complete() const {
    for (std::size_t b = 0; b < buses(); ++b) {
      if (!bus(b).feedback_complete()) return false;
    }
    return true;
  }
  std::size_t end_collection(std::uint32_t now_us) {
    std::size_t missing = 0;
    for (std::size_t b = 0; b < buses(); ++b) missing += bus(b).end_collection(now_us);
    return missing;
  }
  // The arm's joint state from every bus; false if any bus's is not convertible.
  template <typename Vector>
  bool joint_state(Vector& q_rad, Vector& dq_radps) const {
    bool ok = true;
    for (std::size_t b = 0; b < buses(); ++b) {
      Vector qb = q_rad, dqb = dq_radps;  // the bus's joints first; the rest unused
      ok = bus(b).joint_state(qb, dqb) && ok;
      map_.scatter(b, qb, q_rad);
      map_.scatter(b, dqb, dq_radps);
    }
    return ok;
  }
  bool state_measured() const {
    for (std::size_t b = 0; b < buses(); ++b) {
      if (!bus(b).state_measured()) return false;
    }
    return true;
  }
  void start_enabling(std::uint32_t now_us, Outboxes& out) {
    for (std::size_t b = 0; b < buses(); ++b) bus(b).start_enabling(now_us, out[b]);
  }
  bool all_enabled() const {
    for (std::size_t b = 0; b < buses(); ++b) {
      if (!bus(b).all_enabled()) return false;
    }
    return buses() > 0;
  }
  // Every bus its joints' torques; the mask of clamped joints is over the arm's joints.
  template <typename Vector>
  std::uint32_t send_torques(const Vector& torque_Nm, std::uint32_t now_us, Outboxes& out) {
    std::uint32_t clamped = 0;
    for (std::size_t b = 0; b < buses(); ++b) {
      Vector tb = torque_Nm;
      tb.setZero();
      map_.gather(b, torque_Nm, tb);
      clamped |= map_.arm_mask(b, bus(b).send_torques(tb, now_us, out[b]));
    }
    return clamped;
  }

  // --- the end ---------------------------------------------------------------------------------
  void disable(std::uint32_t now_us, Outboxes& out) {
    for (std::size_t b = 0; b < buses(); ++b) bus(b).disable(now_us, out[b]);
  }
  // One step on every bus that has not finished its stop; true once all have.
  bool safe_stop(std::uint32_t now_us, Outboxes& out) {
    bool all = true;
    for (std::size_t b = 0; b < buses(); ++b) {
      if (!stopped_[b]) stopped_[b] = bus(b).safe_stop(now_us, out[b]);
      all = all && stopped_[b];
    }
    return all;
  }
  void release(std::uint32_t now_us, Outboxes& out) {
    for (std::size_t b = 0; b < buses(); ++b) bus(b).release(now_us, out[b]);
  }

  // --- faults and counters ---------------------------------------------------------------------
  bool faulted() const {
    for (std::size_t b = 0; b < buses(); ++b) {
      if (bus(b).faulted()) return true;
    }
    return !valid_;
  }
  DriveFault drive_fault() const {
    for (std::size_t b = 0; b < buses(); ++b) {
      if (bus(b).faulted()) {
        DriveFault f = bus(b).drive_fault();
        f.bus = static_cast<std::uint8_t>(b);
        return f;
      }
    }
    if (!valid_)
      return DriveFault{
          FaultKind::kController, kProtocol, 0, 0, 0, 0, "the buses do not match the joint map"};
    return DriveFault{};
  }
  // A fault found by the caller, recorded on the bus it names (f.bus).
  void raise(const DriveFault& f) {
    if (buses() > 0) bus(f.bus < buses() ? f.bus : 0).raise(f);
  }
  std::uint32_t malformed_frames() const {
    return static_cast<std::uint32_t>(
        sum([](const Bus& x) -> std::uint64_t { return x.malformed_frames(); }));
  }
  std::uint32_t foreign_frames() const {
    return static_cast<std::uint32_t>(
        sum([](const Bus& x) -> std::uint64_t { return x.foreign_frames(); }));
  }
  std::uint64_t missed_feedback_cycles() const {
    return sum([](const Bus& x) -> std::uint64_t { return x.missed_feedback_cycles(); });
  }

 private:
  template <typename Counter>
  std::uint64_t sum(Counter c) const {
    std::uint64_t s = 0;
    for (std::size_t b = 0; b < buses(); ++b) s += c(bus(b));
    return s;
  }

  std::array<Bus*, MaxBuses> buses_{};
  Map map_{};
  bool valid_ = false;
  std::array<bool, MaxBuses> stopped_{};
};

}  // namespace minorctl::bus
