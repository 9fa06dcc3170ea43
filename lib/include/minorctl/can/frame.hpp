#pragma once
// A classic CAN 2.0A data frame as the codec sees it: 11-bit identifier, 0..8 data bytes.
// Plain data so that a bare-metal driver and SocketCAN can both fill it without conversion cost.
#include <array>
#include <cstdint>

namespace minorctl::can {

inline constexpr std::uint32_t kMaxStandardId = 0x7FFu;
inline constexpr std::uint8_t kMaxDlc = 8u;

struct Frame {
  std::uint32_t id = 0;  // 11-bit COB-ID
  std::uint8_t dlc = 0;  // number of valid bytes in data
  std::array<std::uint8_t, kMaxDlc> data{};
};

constexpr bool operator==(const Frame& a, const Frame& b) {
  if (a.id != b.id || a.dlc != b.dlc) return false;
  for (std::uint8_t i = 0; i < a.dlc && i < kMaxDlc; ++i) {
    if (a.data[i] != b.data[i]) return false;
  }
  return true;
}

}  // namespace minorctl::can
