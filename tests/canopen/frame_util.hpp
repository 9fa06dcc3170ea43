#pragma once
// Test helpers: frames written by hand as the bytes on the wire, and readable gtest output.
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <ostream>
#include <string>

#include "minorctl/can/frame.hpp"

namespace minorctl::can {
// candump notation: "181#0102030405060708" (this is also the gtest print of a Frame).
inline std::string to_candump(const Frame& f) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%03X#", static_cast<unsigned>(f.id));
  std::string s = buf;
  for (std::uint8_t i = 0; i < f.dlc && i < kMaxDlc; ++i) {
    std::snprintf(buf, sizeof buf, "%02X", f.data[i]);
    s += buf;
  }
  if (f.dlc > kMaxDlc) s += " (dlc " + std::to_string(f.dlc) + ")";
  return s;
}
inline void PrintTo(const Frame& f, std::ostream* os) { *os << to_candump(f); }
}  // namespace minorctl::can

namespace minorctl::canopen::test {

inline can::Frame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  can::Frame f{};
  f.id = id;
  std::uint8_t n = 0;
  for (std::uint8_t b : bytes) {
    if (n < can::kMaxDlc) f.data[n] = b;
    ++n;
  }
  f.dlc = n;
  return f;
}

inline can::Frame with_dlc(can::Frame f, std::uint8_t dlc) {
  f.dlc = dlc;
  return f;
}

}  // namespace minorctl::canopen::test
