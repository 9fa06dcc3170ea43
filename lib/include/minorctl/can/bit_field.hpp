#pragma once
// Big-endian (network order) bit fields in the 8 data bytes of a frame, as MIT mode and most
// "packed" protocols lay them out: bit 0 is the most significant bit of byte 0, bit 63 the least
// significant bit of byte 7, and a field's most significant bit comes first.
// A field that does not fit the 64 bits of payload (or has width 0 or above 64) is refused: the
// checked functions return false and write nothing; the templated ones do not compile.
#include <array>
#include <cstddef>
#include <cstdint>

#include "minorctl/can/frame.hpp"

namespace minorctl::can {

using Payload = std::array<std::uint8_t, kMaxDlc>;
inline constexpr std::size_t kPayloadBits = 8u * kMaxDlc;

constexpr bool be_field_fits(std::size_t first_bit, std::size_t width) {
  return width >= 1 && width <= kPayloadBits && first_bit < kPayloadBits &&
         width <= kPayloadBits - first_bit;
}

namespace detail {
constexpr std::uint64_t payload_word(const Payload& d) {
  std::uint64_t w = 0;
  for (std::size_t i = 0; i < kMaxDlc; ++i) w = (w << 8) | d[i];
  return w;
}
constexpr void store_word(Payload& d, std::uint64_t w) {
  for (std::size_t i = kMaxDlc; i-- > 0;) {
    d[i] = static_cast<std::uint8_t>(w & 0xFFu);
    w >>= 8;
  }
}
constexpr std::uint64_t low_mask(std::size_t width) {
  return width >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << width) - 1u;
}
}  // namespace detail

// Reads the field [first_bit, first_bit + width) into out (zero-extended). False: it does not fit.
constexpr bool get_be_bits(const Payload& d, std::size_t first_bit, std::size_t width,
                           std::uint64_t& out) {
  if (!be_field_fits(first_bit, width)) return false;
  const std::size_t shift = kPayloadBits - first_bit - width;
  out = (detail::payload_word(d) >> shift) & detail::low_mask(width);
  return true;
}

// Writes the low `width` bits of value into the field (the bits above are dropped: modular, as a
// C shift-and-mask packer does); the other bits of d stay. False: it does not fit, d unchanged.
constexpr bool put_be_bits(Payload& d, std::size_t first_bit, std::size_t width,
                           std::uint64_t value) {
  if (!be_field_fits(first_bit, width)) return false;
  const std::size_t shift = kPayloadBits - first_bit - width;
  const std::uint64_t mask = detail::low_mask(width) << shift;
  detail::store_word(d, (detail::payload_word(d) & ~mask) | ((value << shift) & mask));
  return true;
}

// The same with the field fixed at compile time, for codecs whose layout is a constant.
template <std::size_t FirstBit, std::size_t Width>
constexpr std::uint64_t get_be(const Payload& d) {
  static_assert(be_field_fits(FirstBit, Width), "bit field beyond the 64 bits of payload");
  return (detail::payload_word(d) >> (kPayloadBits - FirstBit - Width)) & detail::low_mask(Width);
}
template <std::size_t FirstBit, std::size_t Width>
constexpr void put_be(Payload& d, std::uint64_t value) {
  static_assert(be_field_fits(FirstBit, Width), "bit field beyond the 64 bits of payload");
  (void)put_be_bits(d, FirstBit, Width, value);
}

}  // namespace minorctl::can
