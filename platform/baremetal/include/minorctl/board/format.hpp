#pragma once
// Text formatting for the firmware's output, without newlib's printf (which links the heap) and without
// double arithmetic (on the Cortex-M4F a float is formatted with float arithmetic only). Portable:
// the host unit tests check it too.
#include <array>
#include <bit>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace minorctl::board {

// A line of text in a fixed buffer, always NUL-terminated; what does not fit is cut off.
template <std::size_t Capacity>
class TextBuffer {
  static_assert(Capacity >= 2, "room for one character and the terminator");

 public:
  const char* c_str() const noexcept { return text_.data(); }
  std::size_t size() const noexcept { return size_; }
  bool truncated() const noexcept { return truncated_; }
  void clear() noexcept {
    size_ = 0;
    text_[0] = '\0';
    truncated_ = false;
  }

  TextBuffer& put(char c) noexcept {
    if (size_ + 1 < Capacity) {
      text_[size_++] = c;
      text_[size_] = '\0';
    } else {
      truncated_ = true;
    }
    return *this;
  }
  TextBuffer& put(const char* s) noexcept {
    while (s != nullptr && *s != '\0') put(*s++);
    return *this;
  }

  TextBuffer& put_uint(std::uint64_t value) noexcept {
    std::array<char, 20> digits{};  // 2^64 has 20 decimal digits
    std::size_t n = 0;
    do {
      digits[n++] = static_cast<char>('0' + value % 10u);
      value /= 10u;
    } while (value != 0);
    while (n > 0) put(digits[--n]);
    return *this;
  }
  TextBuffer& put_int(std::int64_t value) noexcept {
    if (value < 0) {
      put('-');
      // -(INT64_MIN) does not fit: negate in unsigned arithmetic
      return put_uint(~static_cast<std::uint64_t>(value) + 1u);
    }
    return put_uint(static_cast<std::uint64_t>(value));
  }
  // "0x" and exactly hex_digits digits (leading zeros kept, so bit patterns line up).
  TextBuffer& put_hex(std::uint64_t value, int hex_digits = 8) noexcept {
    put("0x");
    for (int i = hex_digits - 1; i >= 0; --i) {
      put("0123456789abcdef"[(value >> (4 * i)) & 0xFu]);
    }
    return *this;
  }

  // Scientific notation with significant_digits digits, computed in T's own arithmetic: close to, not
  // always exactly, the correctly rounded decimal (a few units in the last digit). put_bits() is exact.
  template <std::floating_point T>
  TextBuffer& put_real(T value,
                       int significant_digits = std::numeric_limits<T>::max_digits10) noexcept {
    if (value != value) return put("nan");
    if (sign_bit(value)) {
      put('-');
      value = -value;
    }
    if (value > std::numeric_limits<T>::max()) return put("inf");
    if (value == T(0)) return put("0");
    const int digits =
        significant_digits < 1 ? 1 : (significant_digits > 17 ? 17 : significant_digits);

    // Normalise to 1 <= value < 10 with binary powers of ten: at most ~9 roundings.
    int exponent10 = 0;
    constexpr int kPowers = std::numeric_limits<T>::max_exponent10 >= 256 ? 9 : 6;
    T powers[kPowers]{};
    powers[0] = T(10);
    for (int i = 1; i < kPowers; ++i) powers[i] = powers[i - 1] * powers[i - 1];
    for (int i = kPowers - 1; i >= 0; --i) {
      if (value >= powers[i]) {
        value /= powers[i];
        exponent10 += 1 << i;
      }
    }
    for (int i = kPowers - 1; i >= 0; --i) {
      if (value * powers[i] < T(10)) {
        value *= powers[i];
        exponent10 -= 1 << i;
      }
    }
    if (value < T(1)) {  // subnormals: one more step
      value *= T(10);
      exponent10 -= 1;
    }

    // Integer mantissa of `digits` digits, rounded; a carry to 10^digits moves the exponent.
    std::uint64_t scale = 1;
    T scale_real =
        T(1);  // the same power of ten, exact in T (10^16 < 2^53; floats use at most 10^8)
    for (int i = 1; i < digits; ++i) {
      scale *= 10u;
      scale_real *= T(10);
    }
    std::uint64_t mantissa = to_uint(value * scale_real + T(0.5));
    if (mantissa >= scale * 10u) {
      mantissa /= 10u;
      exponent10 += 1;
    }
    std::array<char, 17> text{};
    for (int i = digits - 1; i >= 0; --i) {
      text[static_cast<std::size_t>(i)] = static_cast<char>('0' + mantissa % 10u);
      mantissa /= 10u;
    }
    put(text[0]);
    if (digits > 1) put('.');
    for (int i = 1; i < digits; ++i) put(text[static_cast<std::size_t>(i)]);
    put('e');
    put(exponent10 < 0 ? '-' : '+');
    const int magnitude = exponent10 < 0 ? -exponent10 : exponent10;
    if (magnitude < 10) put('0');
    return put_uint(static_cast<std::uint64_t>(magnitude));
  }

  // printf's "%<width>.<decimals>f" (decimals 0..9): rounded to nearest, a value whose scaled form
  // is exactly halfway to even, as glibc does; right-aligned in `width` characters. Computed in T's
  // own arithmetic, so a value within an ulp of a rounding boundary may come out one unit off in the
  // last digit. NaN, Inf and magnitudes whose scaled form reaches 2^53 fall back to put_real.
  template <std::floating_point T>
  TextBuffer& put_fixed(T value, int decimals, int width = 0) noexcept {
    TextBuffer<48> t;
    t.fixed(value, decimals < 0 ? 0 : (decimals > 9 ? 9 : decimals));
    for (int i = static_cast<int>(t.size()); i < width; ++i) put(' ');
    return put(t.c_str());
  }
  // Text left-aligned in `width` characters (printf's "%-<width>s"), or right-aligned if width < 0.
  TextBuffer& put_padded(const char* s, int width) noexcept {
    int n = 0;
    while (s != nullptr && s[n] != '\0') ++n;
    for (int i = n; i < -width; ++i) put(' ');
    put(s);
    for (int i = n; i < width; ++i) put(' ');
    return *this;
  }

  // The IEEE 754 bit pattern: exact, for comparing target and host results.
  TextBuffer& put_bits(float value) noexcept {
    return put_hex(std::bit_cast<std::uint32_t>(value), 8);
  }
  TextBuffer& put_bits(double value) noexcept {
    return put_hex(std::bit_cast<std::uint64_t>(value), 16);
  }

 private:
  template <std::size_t>
  friend class TextBuffer;  // put_fixed formats into a buffer of another capacity first

  template <std::floating_point T>
  void fixed(T value, int decimals) noexcept {
    const bool negative = sign_bit(value);
    const T magnitude = negative ? -value : value;
    std::uint64_t scale = 1;
    T scale_real = T(1);
    for (int i = 0; i < decimals; ++i) {
      scale *= 10u;
      scale_real *= T(10);
    }
    const T scaled = magnitude * scale_real;
    constexpr T kExactLimit = T(std::uint64_t{1} << (std::numeric_limits<T>::digits));
    if (value != value || !(scaled < kExactLimit)) {
      put_real(value, 6);
      return;
    }
    std::uint64_t n = to_uint(scaled);
    const T fraction = scaled - to_real<T>(n);  // exact: both below 2^digits
    if (fraction > T(0.5) || (fraction == T(0.5) && (n & 1u) != 0)) ++n;
    if (negative) put('-');  // as printf: -0.0 for a negative value that rounds to zero
    put_uint(n / scale);
    if (decimals == 0) return;
    put('.');
    const std::uint64_t frac_digits = n % scale;
    for (std::uint64_t d = scale / 10u; d > 0; d /= 10u)
      put(static_cast<char>('0' + (frac_digits / d) % 10u));
  }
  // 0 <= n < 2^53 to T without the 64-bit conversion helpers (as to_uint).
  template <std::floating_point T>
  static T to_real(std::uint64_t n) noexcept {
    return T(static_cast<std::uint32_t>(n >> 32)) * T(4294967296.0) +
           T(static_cast<std::uint32_t>(n));
  }

  static bool sign_bit(float v) noexcept { return (std::bit_cast<std::uint32_t>(v) >> 31) != 0; }
  static bool sign_bit(double v) noexcept { return (std::bit_cast<std::uint64_t>(v) >> 63) != 0; }

  // Truncating conversion of 0 <= value < 2^64 without the 64-bit conversion helpers of libgcc
  // (__aeabi_d2ulz / __aeabi_f2ulz are soft-float code even on an FPU core): a float fits a
  // 32-bit VCVT, a double is taken apart bit by bit.
  static std::uint64_t to_uint(float value) noexcept { return static_cast<std::uint32_t>(value); }
  static std::uint64_t to_uint(double value) noexcept {
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(value);
    const int exponent = static_cast<int>((bits >> 52) & 0x7FFu) - 1023;
    if (exponent < 0) return 0;
    const std::uint64_t significand =
        (bits & ((std::uint64_t{1} << 52) - 1u)) | (std::uint64_t{1} << 52);
    return exponent <= 52 ? significand >> (52 - exponent) : significand << (exponent - 52);
  }

  std::array<char, Capacity> text_{'\0'};
  std::size_t size_ = 0;
  bool truncated_ = false;
};

}  // namespace minorctl::board
