#pragma once
// The default PDO mapping of this project (docs/protocol.md states it; docs/minorctl.dbc mirrors it):
//   RPDO1 0x200 + node, 4 bytes, synchronous: controlword 0x6040 u16 LE, target torque 0x6071 i16 LE (per-mille of 0x6076)
//   TPDO1 0x180 + node, 8 bytes, every SYNC:  position actual 0x6064 i32 LE (increments), velocity actual 0x606C i32 LE (increments/s)
//   TPDO2 0x280 + node, 4 bytes, on change:   statusword 0x6041 u16 LE, torque actual 0x6077 i16 LE (per-mille)
// Decoders want the exact DLC: a shorter PDO is a mapping error (CiA 301 EMCY 0x8210), and a longer
// one means the two ends disagree on the mapping, which this project treats as an error too.
#include <cstdint>

#include "minorctl/can/bytes.hpp"
#include "minorctl/can/frame.hpp"
#include "minorctl/canopen/cob_id.hpp"
#include "minorctl/canopen/status.hpp"

namespace minorctl::canopen {

inline constexpr std::uint8_t kRpdo1Dlc = 4;
inline constexpr std::uint8_t kTpdo1Dlc = 8;
inline constexpr std::uint8_t kTpdo2Dlc = 4;

struct Rpdo1 {
  std::uint8_t node = kMinNodeId;
  std::uint16_t controlword = 0;
  std::int16_t target_torque_permille = 0;

  constexpr bool operator==(const Rpdo1&) const = default;
};

struct Tpdo1 {
  std::uint8_t node = kMinNodeId;
  std::int32_t position_actual_inc = 0;
  std::int32_t velocity_actual_inc_per_s = 0;

  constexpr bool operator==(const Tpdo1&) const = default;
};

struct Tpdo2 {
  std::uint8_t node = kMinNodeId;
  std::uint16_t statusword = 0;
  std::int16_t torque_actual_permille = 0;

  constexpr bool operator==(const Tpdo2&) const = default;
};

constexpr Status encode_rpdo1(const Rpdo1& p, can::Frame& frame) {
  std::uint32_t id = 0;
  if (const Status s = make_cob_id(FunctionCode::kRpdo1, p.node, id); s != Status::kOk) return s;
  can::Frame f{};
  f.id = id;
  f.dlc = kRpdo1Dlc;
  can::le::put_u16(f.data, 0, p.controlword);
  can::le::put_i16(f.data, 2, p.target_torque_permille);
  frame = f;
  return Status::kOk;
}

constexpr Status decode_rpdo1(const can::Frame& frame, Rpdo1& p) {
  std::uint8_t node = 0;
  if (const Status s = check_node_frame(frame, FunctionCode::kRpdo1, kRpdo1Dlc, node);
      s != Status::kOk)
    return s;
  p = Rpdo1{node, can::le::get_u16(frame.data, 0), can::le::get_i16(frame.data, 2)};
  return Status::kOk;
}

constexpr Status encode_tpdo1(const Tpdo1& p, can::Frame& frame) {
  std::uint32_t id = 0;
  if (const Status s = make_cob_id(FunctionCode::kTpdo1, p.node, id); s != Status::kOk) return s;
  can::Frame f{};
  f.id = id;
  f.dlc = kTpdo1Dlc;
  can::le::put_i32(f.data, 0, p.position_actual_inc);
  can::le::put_i32(f.data, 4, p.velocity_actual_inc_per_s);
  frame = f;
  return Status::kOk;
}

constexpr Status decode_tpdo1(const can::Frame& frame, Tpdo1& p) {
  std::uint8_t node = 0;
  if (const Status s = check_node_frame(frame, FunctionCode::kTpdo1, kTpdo1Dlc, node);
      s != Status::kOk)
    return s;
  p = Tpdo1{node, can::le::get_i32(frame.data, 0), can::le::get_i32(frame.data, 4)};
  return Status::kOk;
}

constexpr Status encode_tpdo2(const Tpdo2& p, can::Frame& frame) {
  std::uint32_t id = 0;
  if (const Status s = make_cob_id(FunctionCode::kTpdo2, p.node, id); s != Status::kOk) return s;
  can::Frame f{};
  f.id = id;
  f.dlc = kTpdo2Dlc;
  can::le::put_u16(f.data, 0, p.statusword);
  can::le::put_i16(f.data, 2, p.torque_actual_permille);
  frame = f;
  return Status::kOk;
}

constexpr Status decode_tpdo2(const can::Frame& frame, Tpdo2& p) {
  std::uint8_t node = 0;
  if (const Status s = check_node_frame(frame, FunctionCode::kTpdo2, kTpdo2Dlc, node);
      s != Status::kOk)
    return s;
  p = Tpdo2{node, can::le::get_u16(frame.data, 0), can::le::get_i16(frame.data, 2)};
  return Status::kOk;
}

}  // namespace minorctl::canopen
