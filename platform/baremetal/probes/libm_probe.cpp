// libm probe (tools/scripts/embedded-costs, docs/embedded.md): is the target's libm (newlib) bit-identical
// to the host's (glibc) for the functions the core calls? For sin, cos, log and exp over the argument
// ranges the experiment uses, prints a 32-bit FNV-1a digest of the IEEE bits of the results for each
// block of kBlock arguments, and the block's first result; the host reference build prints the same
// lines, so a differing digest names a block of arguments where the two libraries round differently.
#include <bit>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "minorctl/board/board.hpp"

namespace {

using Scalar = minorctl::board::Scalar;
constexpr int kBlocks = 8;
constexpr int kBlock = 4096;

std::uint32_t fnv(std::uint32_t h, std::uint64_t bits) {
  for (int i = 0; i < 8; ++i) {
    h ^= static_cast<std::uint32_t>((bits >> (8 * i)) & 0xFFu);
    h *= 16777619u;
  }
  return h;
}
using Bits = std::conditional_t<sizeof(Scalar) == 4, std::uint32_t, std::uint64_t>;
std::uint64_t bits_of(Scalar v) { return std::bit_cast<Bits>(v); }

template <typename F>
void probe(const char* name, Scalar lo, Scalar hi, F f) {
  for (int b = 0; b < kBlocks; ++b) {
    std::uint32_t h = 2166136261u;
    for (int i = 0; i < kBlock; ++i) {
      const int k = b * kBlock + i;
      const Scalar x = lo + (hi - lo) * (Scalar(k) / Scalar(kBlocks * kBlock));
      const Scalar y = f(x);
      h = fnv(h, bits_of(y));
    }
    minorctl::board::TextBuffer<48> n;
    n.put(name).put(".block").put_uint(static_cast<std::uint64_t>(b));
    minorctl::board::print_hex(n.c_str(), h);
  }
}

}  // namespace

int main() {
  using std::cos;
  using std::exp;
  using std::log;
  using std::sin;
  probe("sin", Scalar(-7), Scalar(7), [](Scalar x) { return sin(x); });
  probe("cos", Scalar(-7), Scalar(7), [](Scalar x) { return cos(x); });
  probe("log", Scalar(1e-9f), Scalar(16), [](Scalar x) { return log(x); });
  probe("exp", Scalar(-20), Scalar(5), [](Scalar x) { return exp(x); });
  minorctl::board::print("LIBM PROBE DONE\n");
  return 0;
}
