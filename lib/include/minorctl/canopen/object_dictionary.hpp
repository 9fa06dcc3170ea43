#pragma once
// The seam between the SDO server and a device's objects: a concept the simulated drive (or a real
// drive's firmware) implements, and a ready-made fixed-capacity table that implements it.
// Objects are at most 4 bytes (expedited SDO), held as a zero-extended u32.
#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "minorctl/canopen/sdo_abort.hpp"
#include "minorctl/canopen/status.hpp"

namespace minorctl::canopen {

enum class ObjectType : std::uint8_t { kU8, kI8, kU16, kI16, kU32, kI32 };
enum class ObjectAccess : std::uint8_t { kReadOnly, kWriteOnly, kReadWrite };

constexpr std::uint8_t size_of(ObjectType t) {
  switch (t) {
    case ObjectType::kU8:
    case ObjectType::kI8: return 1;
    case ObjectType::kU16:
    case ObjectType::kI16: return 2;
    case ObjectType::kU32:
    case ObjectType::kI32: return 4;
  }
  return 0;
}
constexpr bool is_signed(ObjectType t) {
  return t == ObjectType::kI8 || t == ObjectType::kI16 || t == ObjectType::kI32;
}
// The value of raw (zero-extended, size_of(t) bytes) as a number.
constexpr std::int64_t numeric_value(ObjectType t, std::uint32_t raw) {
  switch (t) {
    case ObjectType::kI8: return static_cast<std::int8_t>(static_cast<std::uint8_t>(raw));
    case ObjectType::kI16: return static_cast<std::int16_t>(static_cast<std::uint16_t>(raw));
    case ObjectType::kI32: return static_cast<std::int32_t>(raw);
    case ObjectType::kU8: return static_cast<std::uint8_t>(raw);
    case ObjectType::kU16: return static_cast<std::uint16_t>(raw);
    case ObjectType::kU32: return raw;
  }
  return 0;
}

struct ObjectInfo {
  ObjectType type = ObjectType::kU32;
  ObjectAccess access = ObjectAccess::kReadOnly;

  constexpr bool operator==(const ObjectInfo&) const = default;
};

// find: kNone, kObjectDoesNotExist (no such index) or kSubindexDoesNotExist (index exists).
// read / write: called by the SDO server only after find succeeded and the access allowed it;
// write gets the value zero-extended from size_of(info.type) bytes and may refuse it with an abort
// code (value range, device state).
template <typename T>
concept ObjectDictionary = requires(T& od, const T& cod, std::uint16_t index, std::uint8_t sub,
                                    std::uint32_t value, std::uint32_t& out, ObjectInfo& info) {
  { cod.find(index, sub, info) } -> std::same_as<SdoAbortCode>;
  { cod.read(index, sub, out) } -> std::same_as<SdoAbortCode>;
  { od.write(index, sub, value) } -> std::same_as<SdoAbortCode>;
};

struct ObjectEntry {
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  ObjectInfo info{};
  std::uint32_t raw = 0;                                        // zero-extended value
  std::int64_t min = std::numeric_limits<std::int64_t>::min();  // accepted range of SDO writes
  std::int64_t max = std::numeric_limits<std::int64_t>::max();
};

// A fixed-capacity object table. The device reads and writes its own objects with get()/set()
// (no access check); SDO writes are checked against [min, max].
template <std::size_t Capacity>
class FixedObjectDictionary {
  static_assert(Capacity > 0, "an object dictionary holds at least one object");

 public:
  constexpr Status add(const ObjectEntry& e) {
    if (count_ == Capacity) return Status::kCapacityExceeded;
    if (locate(e.index, e.subindex) != nullptr) return Status::kDuplicate;
    ObjectEntry stored = e;
    stored.raw = mask(e.info.type, e.raw);
    entries_[count_++] = stored;
    return Status::kOk;
  }

  constexpr SdoAbortCode find(std::uint16_t index, std::uint8_t sub, ObjectInfo& info) const {
    bool index_seen = false;
    for (std::size_t i = 0; i < count_; ++i) {
      if (entries_[i].index != index) continue;
      index_seen = true;
      if (entries_[i].subindex == sub) {
        info = entries_[i].info;
        return SdoAbortCode::kNone;
      }
    }
    return index_seen ? SdoAbortCode::kSubindexDoesNotExist : SdoAbortCode::kObjectDoesNotExist;
  }

  constexpr SdoAbortCode read(std::uint16_t index, std::uint8_t sub, std::uint32_t& out) const {
    const ObjectEntry* e = locate(index, sub);
    if (e == nullptr) return SdoAbortCode::kObjectDoesNotExist;
    out = e->raw;
    return SdoAbortCode::kNone;
  }

  constexpr SdoAbortCode write(std::uint16_t index, std::uint8_t sub, std::uint32_t value) {
    ObjectEntry* e = locate(index, sub);
    if (e == nullptr) return SdoAbortCode::kObjectDoesNotExist;
    const std::uint32_t raw = mask(e->info.type, value);
    const std::int64_t v = numeric_value(e->info.type, raw);
    if (v > e->max) return SdoAbortCode::kValueTooHigh;
    if (v < e->min) return SdoAbortCode::kValueTooLow;
    e->raw = raw;
    return SdoAbortCode::kNone;
  }

  // Device-side access (no range or access check). get() returns false for a missing object.
  constexpr bool get(std::uint16_t index, std::uint8_t sub, std::uint32_t& raw) const {
    const ObjectEntry* e = locate(index, sub);
    if (e == nullptr) return false;
    raw = e->raw;
    return true;
  }
  constexpr bool set(std::uint16_t index, std::uint8_t sub, std::uint32_t raw) {
    ObjectEntry* e = locate(index, sub);
    if (e == nullptr) return false;
    e->raw = mask(e->info.type, raw);
    return true;
  }

  constexpr std::size_t size() const { return count_; }
  static constexpr std::size_t capacity() { return Capacity; }

 private:
  static constexpr std::uint32_t mask(ObjectType t, std::uint32_t v) {
    const std::uint8_t n = size_of(t);
    return n >= 4 ? v : (v & ((1u << (8u * n)) - 1u));
  }
  constexpr const ObjectEntry* locate(std::uint16_t index, std::uint8_t sub) const {
    for (std::size_t i = 0; i < count_; ++i) {
      if (entries_[i].index == index && entries_[i].subindex == sub) return &entries_[i];
    }
    return nullptr;
  }
  constexpr ObjectEntry* locate(std::uint16_t index, std::uint8_t sub) {
    for (std::size_t i = 0; i < count_; ++i) {
      if (entries_[i].index == index && entries_[i].subindex == sub) return &entries_[i];
    }
    return nullptr;
  }

  std::array<ObjectEntry, Capacity> entries_{};
  std::size_t count_ = 0;
};

}  // namespace minorctl::canopen
