#pragma once
// 32-bit register access to a memory-mapped peripheral, and the concept a driver is written
// against, so a host test can put a register model where the hardware would be.
// The MPU must map the peripheral as Device (or Strongly-ordered) memory: then the core keeps the
// order of accesses to it, and volatile keeps the compiler from merging or reordering them.
#include <concepts>
#include <cstdint>

namespace minorctl::zynqmp {

// Reads may have side effects (reading a FIFO word pops it), so the concept asks for read() on a
// mutable object; Mmio's read() is const because the C++ object itself does not change.
template <typename R>
concept CanRegisterAccess = requires(R& r, std::uint32_t offset, std::uint32_t value) {
  { r.read(offset) } -> std::same_as<std::uint32_t>;
  { r.write(offset, value) } -> std::same_as<void>;
};

struct Mmio {
  std::uintptr_t base = 0;

  std::uint32_t read(std::uint32_t offset) const {
    return *reinterpret_cast<const volatile std::uint32_t*>(base + offset);
  }
  void write(std::uint32_t offset, std::uint32_t value) {
    *reinterpret_cast<volatile std::uint32_t*>(base + offset) = value;
  }
};

static_assert(CanRegisterAccess<Mmio>);

}  // namespace minorctl::zynqmp
