// can/bit_field.hpp against a naive bit-by-bit reference and hand-written byte patterns.
#include <gtest/gtest.h>

#include "minorctl/can/bit_field.hpp"

namespace {

using minorctl::can::Payload;

// Reference: bit b of the payload is bit (7 - b % 8) of byte b / 8; a field's MSB comes first.
std::uint64_t naive_get(const Payload& d, std::size_t first, std::size_t width) {
  std::uint64_t v = 0;
  for (std::size_t b = first; b < first + width; ++b)
    v = (v << 1) | ((d[b / 8] >> (7 - b % 8)) & 1u);
  return v;
}
void naive_put(Payload& d, std::size_t first, std::size_t width, std::uint64_t value) {
  for (std::size_t k = 0; k < width; ++k) {
    const std::size_t b = first + width - 1 - k;  // value bit k, from the least significant
    const auto bit = static_cast<std::uint8_t>(1u << (7 - b % 8));
    if ((value >> k) & 1u)
      d[b / 8] = static_cast<std::uint8_t>(d[b / 8] | bit);
    else
      d[b / 8] = static_cast<std::uint8_t>(d[b / 8] & ~bit);
  }
}

// A small deterministic generator (xorshift64) for the cross-check.
std::uint64_t next(std::uint64_t& s) {
  s ^= s << 13;
  s ^= s >> 7;
  s ^= s << 17;
  return s;
}

TEST(BitField, MatchesTheBitByBitReferenceForEveryFieldThatFits) {
  std::uint64_t seed = 0x9E3779B97F4A7C15ull;
  for (std::size_t first = 0; first < 64; ++first) {
    for (std::size_t width = 1; first + width <= 64; ++width) {
      for (int rep = 0; rep < 3; ++rep) {
        Payload d{};
        for (auto& b : d) b = static_cast<std::uint8_t>(next(seed));
        std::uint64_t got = 0;
        ASSERT_TRUE(minorctl::can::get_be_bits(d, first, width, got));
        ASSERT_EQ(got, naive_get(d, first, width)) << first << "+" << width;
        const std::uint64_t value = next(seed);
        Payload a = d, b = d;
        ASSERT_TRUE(minorctl::can::put_be_bits(a, first, width, value));
        naive_put(b, first, width, value);
        ASSERT_EQ(a, b) << first << "+" << width;
      }
    }
  }
}

TEST(BitField, ReadsHandWrittenPatterns) {
  const Payload d{0x12, 0x34, 0x56, 0x78, 0x9A, 0xBC, 0xDE, 0xF0};
  EXPECT_EQ((minorctl::can::get_be<0, 8>(d)), 0x12u);
  EXPECT_EQ((minorctl::can::get_be<0, 16>(d)), 0x1234u);
  EXPECT_EQ((minorctl::can::get_be<4, 8>(d)),
            0x23u);  // low nibble of byte 0, high nibble of byte 1
  EXPECT_EQ((minorctl::can::get_be<16, 12>(d)), 0x567u);  // MIT velocity position
  EXPECT_EQ((minorctl::can::get_be<28, 12>(d)), 0x89Au);  // MIT kp position
  EXPECT_EQ((minorctl::can::get_be<0, 1>(d)), 0u);        // 0x12 = 0b0001'0010
  EXPECT_EQ((minorctl::can::get_be<3, 1>(d)), 1u);
  EXPECT_EQ((minorctl::can::get_be<63, 1>(d)), 0u);
  EXPECT_EQ((minorctl::can::get_be<0, 64>(d)), 0x123456789ABCDEF0ull);
}

TEST(BitField, WritesHandWrittenPatternsAndKeepsTheOtherBits) {
  Payload d{};
  minorctl::can::put_be<16, 12>(d, 0xABC);
  EXPECT_EQ(d, (Payload{0, 0, 0xAB, 0xC0, 0, 0, 0, 0}));
  minorctl::can::put_be<28, 12>(d, 0x123);
  EXPECT_EQ(d, (Payload{0, 0, 0xAB, 0xC1, 0x23, 0, 0, 0}));
  Payload ones{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};
  minorctl::can::put_be<60, 4>(ones, 0x0);
  EXPECT_EQ(ones, (Payload{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xF0}));
  minorctl::can::put_be<0, 64>(ones, 0x0102030405060708ull);
  EXPECT_EQ(ones, (Payload{1, 2, 3, 4, 5, 6, 7, 8}));
}

TEST(BitField, DropsValueBitsAboveTheWidth) {
  Payload d{};
  minorctl::can::put_be<8, 4>(d, 0x1F);  // only 0xF fits
  EXPECT_EQ(d, (Payload{0, 0xF0, 0, 0, 0, 0, 0, 0}));
}

TEST(BitField, RefusesFieldsBeyondThePayloadAndWritesNothing) {
  Payload d{1, 2, 3, 4, 5, 6, 7, 8};
  const Payload before = d;
  std::uint64_t out = 77;
  EXPECT_FALSE(minorctl::can::get_be_bits(d, 60, 5, out));
  EXPECT_FALSE(minorctl::can::get_be_bits(d, 0, 65, out));
  EXPECT_FALSE(minorctl::can::get_be_bits(d, 0, 0, out));
  EXPECT_FALSE(minorctl::can::get_be_bits(d, 64, 1, out));
  EXPECT_FALSE(
      minorctl::can::get_be_bits(d, ~std::size_t{0}, 2, out));  // no wrap-around of first + width
  EXPECT_EQ(out, 77u);
  EXPECT_FALSE(minorctl::can::put_be_bits(d, 57, 8, 0));
  EXPECT_FALSE(minorctl::can::put_be_bits(d, 1, ~std::size_t{0}, 0));
  EXPECT_EQ(d, before);
}

TEST(BitField, WorksAtCompileTime) {
  constexpr Payload d = [] {
    Payload p{};
    minorctl::can::put_be<0, 16>(p, 0x7FFF);
    return p;
  }();
  static_assert(d[0] == 0x7F && d[1] == 0xFF);
  static_assert(minorctl::can::get_be<0, 16>(d) == 0x7FFF);
  static_assert(!minorctl::can::be_field_fits(56, 9));
  SUCCEED();
}

}  // namespace
