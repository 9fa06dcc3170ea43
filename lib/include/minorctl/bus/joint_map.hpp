#pragma once
// Which bus serves which joint of the arm, where the joints are spread over several CAN buses:
// joint j of the arm is joint local(j) of bus bus_of(j); a bus's own joints keep the arm's order.
// The controller (bus::BusGroup) and the plant (minorctl-plant) both gather a bus's joints out of
// the arm's vectors and scatter them back through this one map.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace minorctl::bus {

enum class JointMapStatus : std::uint8_t {
  kOk = 0,
  kTooManyJoints,     // more joints than MaxJoints
  kBusOutOfRange,     // a bus index at or beyond MaxBuses
  kBusWithoutJoints,  // a bus below the highest index serves no joint
  kTooManyOnOneBus,   // more joints on one bus than MaxPerBus
};

constexpr const char* to_string(JointMapStatus s) {
  switch (s) {
    case JointMapStatus::kOk: return "ok";
    case JointMapStatus::kTooManyJoints: return "too many joints";
    case JointMapStatus::kBusOutOfRange: return "bus index out of range";
    case JointMapStatus::kBusWithoutJoints: return "a bus serves no joint";
    case JointMapStatus::kTooManyOnOneBus: return "too many joints on one bus";
  }
  return "unknown";
}

template <std::size_t MaxJoints, std::size_t MaxBuses, std::size_t MaxPerBus>
class JointMap {
 public:
  static_assert(MaxJoints <= 32, "clamp masks are 32 bits wide");

  // Every joint on bus 0.
  JointMapStatus assign_single(std::size_t joints) {
    if (joints > MaxJoints) return JointMapStatus::kTooManyJoints;
    const std::array<std::uint8_t, MaxJoints> zeros{};
    return assign(std::span<const std::uint8_t>(zeros.data(), joints));
  }

  // bus_of_joint[j]: the bus of joint j. Buses are numbered 0..buses()-1 without gaps.
  JointMapStatus assign(std::span<const std::uint8_t> bus_of_joint) {
    *this = JointMap{};
    if (bus_of_joint.size() > MaxJoints) return JointMapStatus::kTooManyJoints;
    std::size_t buses = 0;
    for (std::size_t j = 0; j < bus_of_joint.size(); ++j) {
      const std::size_t b = bus_of_joint[j];
      if (b >= MaxBuses) return JointMapStatus::kBusOutOfRange;
      if (per_bus_[b] >= MaxPerBus) return JointMapStatus::kTooManyOnOneBus;
      bus_[j] = static_cast<std::uint8_t>(b);
      local_[j] = static_cast<std::uint8_t>(per_bus_[b]);
      joint_[b][per_bus_[b]++] = static_cast<std::uint8_t>(j);
      if (b + 1 > buses) buses = b + 1;
    }
    for (std::size_t b = 0; b < buses; ++b) {
      if (per_bus_[b] == 0) return JointMapStatus::kBusWithoutJoints;
    }
    joints_ = bus_of_joint.size();
    buses_ = buses;
    return JointMapStatus::kOk;
  }

  std::size_t joints() const { return joints_; }
  std::size_t buses() const { return buses_; }
  std::size_t joints_on(std::size_t bus) const { return per_bus_[bus]; }
  std::size_t bus_of(std::size_t joint) const { return bus_[joint]; }
  std::size_t local(std::size_t joint) const { return local_[joint]; }
  std::size_t joint(std::size_t bus, std::size_t local) const { return joint_[bus][local]; }

  // The bus's joints out of the arm's vector, in the bus's order.
  template <typename ArmVector, typename BusVector>
  void gather(std::size_t bus, const ArmVector& arm, BusVector& on_bus) const {
    for (std::size_t l = 0; l < per_bus_[bus]; ++l)
      on_bus[static_cast<int>(l)] = arm[static_cast<int>(joint_[bus][l])];
  }
  // The bus's joints back into the arm's vector.
  template <typename BusVector, typename ArmVector>
  void scatter(std::size_t bus, const BusVector& on_bus, ArmVector& arm) const {
    for (std::size_t l = 0; l < per_bus_[bus]; ++l)
      arm[static_cast<int>(joint_[bus][l])] = on_bus[static_cast<int>(l)];
  }
  // A mask over the bus's joints as a mask over the arm's.
  std::uint32_t arm_mask(std::size_t bus, std::uint32_t bus_mask) const {
    std::uint32_t m = 0;
    for (std::size_t l = 0; l < per_bus_[bus]; ++l) {
      if (bus_mask & (1u << l)) m |= 1u << joint_[bus][l];
    }
    return m;
  }

 private:
  std::size_t joints_ = 0, buses_ = 0;
  std::array<std::uint8_t, MaxJoints> bus_{}, local_{};
  std::array<std::size_t, MaxBuses> per_bus_{};
  std::array<std::array<std::uint8_t, MaxPerBus>, MaxBuses> joint_{};
};

}  // namespace minorctl::bus
