#include "minorctl/board/format.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

namespace minorctl::board {
namespace {

template <typename T>
std::string real(T value, int digits = std::numeric_limits<T>::max_digits10) {
  TextBuffer<64> text;
  text.put_real(value, digits);
  return text.c_str();
}

TEST(TextBuffer, FormatsIntegersAtTheirLimits) {
  TextBuffer<64> text;
  text.put_int(std::numeric_limits<std::int64_t>::min()).put(' ').put_uint(0).put(' ').put_int(-42);
  EXPECT_STREQ(text.c_str(), "-9223372036854775808 0 -42");
}

TEST(TextBuffer, FormatsHexWithFixedWidth) {
  TextBuffer<64> text;
  text.put_hex(0xAB, 4).put(' ').put_bits(1.0).put(' ').put_bits(-2.0f);
  EXPECT_STREQ(text.c_str(), "0x00ab 0x3ff0000000000000 0xc0000000");
}

TEST(TextBuffer, CutsOffWhatDoesNotFitAndSaysSo) {
  TextBuffer<4> text;
  text.put("abcdef");
  EXPECT_STREQ(text.c_str(), "abc");
  EXPECT_TRUE(text.truncated());
}

TEST(TextBuffer, FormatsSpecialValues) {
  EXPECT_EQ(real(0.0), "0");
  EXPECT_EQ(real(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(real(std::numeric_limits<float>::quiet_NaN()), "nan");
}

TEST(TextBuffer, FormatsExactDecimalsExactly) {
  EXPECT_EQ(real(1.0, 3), "1.00e+00");
  EXPECT_EQ(real(-2.5, 2), "-2.5e+00");
  EXPECT_EQ(real(9.999, 3), "1.00e+01");  // the rounding carry moves the exponent
  EXPECT_EQ(real(1.5e-3f, 2), "1.5e-03");
  EXPECT_EQ(real(1.0e300, 1), "1e+300");
}

// The decimal is computed in the value's own arithmetic: it must read back to within a few ulp.
template <typename T>
void expect_reads_back(T value) {
  const std::string text = real(value);
  const double back = std::strtod(text.c_str(), nullptr);
  const double tolerance = 8.0 * static_cast<double>(std::numeric_limits<T>::epsilon()) *
                           std::abs(static_cast<double>(value));
  EXPECT_NEAR(back, static_cast<double>(value), tolerance) << text;
}

TEST(TextBuffer, DecimalReadsBackWithinAFewUlp) {
  for (double v : {0.30535807521024096, -3.7285594022293944e-01, 6.02214076e23, 1.602176634e-19,
                   4.9e-324, std::numeric_limits<double>::max()}) {
    expect_reads_back(v);
  }
  for (float v : {0.305358f, -1.0e-30f, 3.0e38f, 1.0e-45f}) expect_reads_back(v);
}

// put_fixed against glibc's printf, the independent reference: exact ties, signs, widths, and a
// fixed-seed sweep of magnitudes and decimals.
std::string fixed(double value, int decimals, int width = 0) {
  TextBuffer<64> text;
  text.put_fixed(value, decimals, width);
  return text.c_str();
}
std::string printf_fixed(double value, int decimals, int width = 0) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%*.*f", width, decimals, value);
  return buf;
}

TEST(TextBuffer, FixedRoundsExactTiesToEvenAsPrintf) {
  for (double v : {0.125, 0.375, 2.5, 3.5, 0.5, 1.5, -2.5, 1e-9, -0.01, -0.0, 0.0,
                   458.14939792528256, 0.013271572157156326}) {
    for (int d = 0; d <= 6; ++d)
      EXPECT_EQ(fixed(v, d), printf_fixed(v, d)) << v << " with " << d << " decimals";
  }
  EXPECT_EQ(fixed(0.125, 2), "0.12");
  EXPECT_EQ(fixed(0.375, 2), "0.38");
  EXPECT_EQ(fixed(-0.01, 1), "-0.0");
}

TEST(TextBuffer, FixedPadsToTheWidthAsPrintf) {
  EXPECT_EQ(fixed(458.149, 1, 10), printf_fixed(458.149, 1, 10));
  EXPECT_EQ(fixed(-3.25, 4, 9), printf_fixed(-3.25, 4, 9));
  EXPECT_EQ(fixed(123456.0, 1, 3), "123456.0") << "a width too small cuts nothing";
  TextBuffer<32> t;
  t.put_padded("ab", 5).put('|').put_padded("cd", -4);
  EXPECT_STREQ(t.c_str(), "ab   |  cd");
}

TEST(TextBuffer, FixedEqualsPrintfOverASweep) {
  std::uint64_t x = 0x9E3779B97F4A7C15u;
  int compared = 0, differing = 0;
  for (int i = 0; i < 200000; ++i) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    const double mantissa = static_cast<double>(x >> 11) / 9007199254740992.0;  // [0, 1)
    const int exponent = static_cast<int>((x >> 3) % 10) - 4;                   // 1e-4 .. 1e5
    double v = mantissa;
    for (int e = 0; e < (exponent < 0 ? -exponent : exponent); ++e)
      v = exponent < 0 ? v / 10 : v * 10;
    if (x & 1u) v = -v;
    const int d = static_cast<int>((x >> 20) % 7);
    ++compared;
    if (fixed(v, d) != printf_fixed(v, d)) {
      ++differing;
      ADD_FAILURE() << "put_fixed(" << v << ", " << d << ") = " << fixed(v, d)
                    << ", printf: " << printf_fixed(v, d);
      if (differing > 5) break;
    }
  }
  EXPECT_EQ(differing, 0) << "of " << compared;
}

TEST(TextBuffer, FixedFallsBackToScientificWhereItCannotBeExact) {
  EXPECT_EQ(fixed(std::numeric_limits<double>::quiet_NaN(), 2), "nan");
  EXPECT_EQ(fixed(1e300, 1).find('e') != std::string::npos, true);
}

}  // namespace
}  // namespace minorctl::board
