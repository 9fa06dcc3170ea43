#pragma once
// Bits a classic CAN 2.0A data frame takes on the wire (FACTS.md), for bus-load figures:
//   nominal     47 + 8n bits (including the 3-bit interframe space)
//   worst case  47 + 8n + floor((34 + 8n - 1) / 4) bits (maximum bit stuffing)
// for n data bytes. tools/scripts/busload.py plans with the same two formulas; the programs report
// what a run actually carried with these.
#include <cstdint>

namespace minorctl::can {

constexpr std::uint32_t nominal_bits(std::uint8_t data_bytes) { return 47u + 8u * data_bytes; }
constexpr std::uint32_t worst_case_bits(std::uint8_t data_bytes) {
  return 47u + 8u * data_bytes + (34u + 8u * data_bytes - 1u) / 4u;
}

}  // namespace minorctl::can
