#pragma once
// Emergency (CiA 301 7.2.7): COB-ID 0x080 + node, 8 bytes
// [error code u16 LE, error register (0x1001) u8, 5 manufacturer-specific bytes].
#include <array>
#include <cstdint>

#include "minorctl/can/bytes.hpp"
#include "minorctl/can/frame.hpp"
#include "minorctl/canopen/cob_id.hpp"
#include "minorctl/canopen/status.hpp"

namespace minorctl::canopen {

inline constexpr std::uint8_t kEmcyDlc = 8;

// Error codes (CiA 301 table 21; the codes are an open set, so plain constants, not an enum).
namespace emcy_code {
inline constexpr std::uint16_t kNoError = 0x0000;  // error reset
inline constexpr std::uint16_t kGeneric = 0x1000;
inline constexpr std::uint16_t kCanOverrun = 0x8110;
inline constexpr std::uint16_t kCanErrorPassive = 0x8120;
inline constexpr std::uint16_t kHeartbeatError = 0x8130;  // life guard or heartbeat error
inline constexpr std::uint16_t kRecoveredFromBusOff = 0x8140;
inline constexpr std::uint16_t kRpdoTimeout = 0x8250;
}  // namespace emcy_code

// Error register bits (object 0x1001).
namespace error_register {
inline constexpr std::uint8_t kGeneric = 0x01;
inline constexpr std::uint8_t kCurrent = 0x02;
inline constexpr std::uint8_t kVoltage = 0x04;
inline constexpr std::uint8_t kTemperature = 0x08;
inline constexpr std::uint8_t kCommunication = 0x10;
inline constexpr std::uint8_t kDeviceProfile = 0x20;
inline constexpr std::uint8_t kManufacturer = 0x80;
}  // namespace error_register

struct Emcy {
  std::uint8_t node = kMinNodeId;
  std::uint16_t error_code = emcy_code::kNoError;
  std::uint8_t error_register = 0;
  std::array<std::uint8_t, 5> vendor{};

  constexpr bool operator==(const Emcy&) const = default;
};

constexpr Status encode_emcy(const Emcy& e, can::Frame& frame) {
  std::uint32_t id = 0;
  if (const Status s = make_cob_id(FunctionCode::kEmcy, e.node, id); s != Status::kOk) return s;
  can::Frame f{};
  f.id = id;
  f.dlc = kEmcyDlc;
  can::le::put_u16(f.data, 0, e.error_code);
  f.data[2] = e.error_register;
  for (std::size_t i = 0; i < e.vendor.size(); ++i) f.data[3 + i] = e.vendor[i];
  frame = f;
  return Status::kOk;
}

constexpr Status decode_emcy(const can::Frame& frame, Emcy& e) {
  std::uint8_t node = 0;
  if (const Status s = check_node_frame(frame, FunctionCode::kEmcy, kEmcyDlc, node);
      s != Status::kOk)
    return s;
  Emcy out{};
  out.node = node;
  out.error_code = can::le::get_u16(frame.data, 0);
  out.error_register = frame.data[2];
  for (std::size_t i = 0; i < out.vendor.size(); ++i) out.vendor[i] = frame.data[3 + i];
  e = out;
  return Status::kOk;
}

}  // namespace minorctl::canopen
