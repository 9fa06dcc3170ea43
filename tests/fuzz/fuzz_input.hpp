#pragma once
// What every fuzz target here shares: the fuzzer's bytes read as little-endian fields (zeros once
// they run out, so any input length is a valid input), and the invariant check that libFuzzer
// reports as a crash.
#include <cstddef>
#include <cstdint>

namespace minorctl::fuzz {

inline void check(bool ok) {
  if (!ok) __builtin_trap();
}

struct Reader {
  const std::uint8_t* p;
  std::size_t n;
  std::uint8_t u8() {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
  std::uint16_t u16() { return static_cast<std::uint16_t>(u8() | (u8() << 8)); }
  std::uint32_t u32() {
    return static_cast<std::uint32_t>(u16()) | (static_cast<std::uint32_t>(u16()) << 16);
  }
  std::uint64_t u64() {
    return static_cast<std::uint64_t>(u32()) | (static_cast<std::uint64_t>(u32()) << 32);
  }
};

}  // namespace minorctl::fuzz
