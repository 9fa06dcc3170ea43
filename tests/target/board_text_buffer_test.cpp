#include "minorctl/board/format.hpp"

#include <gtest/gtest.h>

#include <cstdint>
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
  const double tolerance = 8.0 * static_cast<double>(std::numeric_limits<T>::epsilon()) * std::abs(static_cast<double>(value));
  EXPECT_NEAR(back, static_cast<double>(value), tolerance) << text;
}

TEST(TextBuffer, DecimalReadsBackWithinAFewUlp) {
  for (double v : {0.30535807521024096, -3.7285594022293944e-01, 6.02214076e23, 1.602176634e-19, 4.9e-324,
                   std::numeric_limits<double>::max()}) {
    expect_reads_back(v);
  }
  for (float v : {0.305358f, -1.0e-30f, 3.0e38f, 1.0e-45f}) expect_reads_back(v);
}

}  // namespace
}  // namespace minorctl::board
