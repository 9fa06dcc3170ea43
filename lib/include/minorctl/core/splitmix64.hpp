#pragma once
// SplitMix64 (Steele, Lea and Flood 2014; the seeding generator of xoshiro): a tiny generator whose
// stream is the same on every platform and compiler, as the standard distributions are not. For
// reproducible sampling (poses, tasks, bus impairments), not for anything secret. No heap, no OS.
#include <cstdint>

namespace minorctl {

class SplitMix64 {
 public:
  explicit constexpr SplitMix64(std::uint64_t seed = 0) : state_(seed) {}
  constexpr std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1): the top 53 bits.
  constexpr double uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // Uniform in [0, n) for n > 0 (the modulo bias is below 2^-32 for the small n used here).
  constexpr std::uint32_t below(std::uint32_t n) { return static_cast<std::uint32_t>(next() % n); }

 private:
  std::uint64_t state_;
};

}  // namespace minorctl
