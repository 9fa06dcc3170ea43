#pragma once
// The rule every protocol's host side applies to a joint's cyclic feedback: a cycle without it is
// missed, its last values stand in, and more than the tolerance of misses in a row is the joint's
// feedback lost (the protocol raises its own fault with in_row as the detail).
#include <cstdint>

namespace minorctl::bus {

struct MissedCycles {
  std::uint32_t in_row = 0;  // cycles in a row without feedback
  std::uint32_t total = 0;   // every cycle without it

  // One cycle's outcome; true when the misses in a row now exceed the tolerance.
  bool count(bool fed, std::uint32_t tolerance_cycles) {
    if (fed) {
      in_row = 0;
      return false;
    }
    ++total;
    return ++in_row > tolerance_cycles;
  }
};

}  // namespace minorctl::bus
