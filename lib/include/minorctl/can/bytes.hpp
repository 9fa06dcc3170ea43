#pragma once
// Little-endian field access in the 8 data bytes of a frame (CANopen, ODrive and most CAN protocols
// are little-endian on the wire).
// Signed values go through the unsigned type: the conversion is modular and well defined in C++20.
#include <array>
#include <cstddef>
#include <cstdint>

#include "minorctl/can/frame.hpp"

namespace minorctl::can::le {

using Bytes = std::array<std::uint8_t, can::kMaxDlc>;

constexpr std::uint16_t get_u16(const Bytes& d, std::size_t at) {
  return static_cast<std::uint16_t>(d[at] | (d[at + 1] << 8));
}
constexpr std::uint32_t get_u32(const Bytes& d, std::size_t at) {
  return static_cast<std::uint32_t>(d[at]) | (static_cast<std::uint32_t>(d[at + 1]) << 8) |
         (static_cast<std::uint32_t>(d[at + 2]) << 16) |
         (static_cast<std::uint32_t>(d[at + 3]) << 24);
}
// The first n (0..4) bytes from at, zero-extended.
constexpr std::uint32_t get_uN(const Bytes& d, std::size_t at, std::size_t n) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < n && i < 4; ++i)
    v |= static_cast<std::uint32_t>(d[at + i]) << (8 * i);
  return v;
}
constexpr std::int16_t get_i16(const Bytes& d, std::size_t at) {
  return static_cast<std::int16_t>(get_u16(d, at));
}
constexpr std::int32_t get_i32(const Bytes& d, std::size_t at) {
  return static_cast<std::int32_t>(get_u32(d, at));
}

constexpr void put_u16(Bytes& d, std::size_t at, std::uint16_t v) {
  d[at] = static_cast<std::uint8_t>(v & 0xFFu);
  d[at + 1] = static_cast<std::uint8_t>(v >> 8);
}
constexpr void put_u32(Bytes& d, std::size_t at, std::uint32_t v) {
  for (std::size_t i = 0; i < 4; ++i) d[at + i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFu);
}
constexpr void put_i16(Bytes& d, std::size_t at, std::int16_t v) {
  put_u16(d, at, static_cast<std::uint16_t>(v));
}
constexpr void put_i32(Bytes& d, std::size_t at, std::int32_t v) {
  put_u32(d, at, static_cast<std::uint32_t>(v));
}

}  // namespace minorctl::can::le
