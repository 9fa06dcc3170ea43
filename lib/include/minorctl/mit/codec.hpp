#pragma once
// MIT-mode frames (mini-cheetah motor controller, bgkatz/motorcontrol; CubeMars AK in MIT mode):
// the scaling of math_ops.c, the 8-byte command, the 6/7/8-byte reply and the three special frames.
// Two layers: raw (the integers on the wire, exact) and scaled (floats in SI units, through the
// firmware's float_to_uint / uint_to_float). Encoders and decoders write their output only on kOk.
//
// Ids (our choice, as the firmware's filter compares only the low 7 bits of the id):
//   command and special frames: CAN id = motor id, 1..0x7F;
//   replies: CAN id = the master id (CAN_MASTER, configurable, default 0), motor id in byte 0.
// Layouts (big-endian bit fields, bit 0 = MSB of byte 0; firmware Core/Src/can.c):
//   command  [p 16][v 12][kp 12][kd 12][t 12]               dlc 8
//   reply    [id 8][p 16][v 12][t 12]                        dlc 6 (Katz, older firmware)
//            ... + [bus voltage 8, 0..40 V]                  dlc 7 (Katz, motorcontrol 3586419)
//            ... + [temperature 8, deg C][error code 8]      dlc 8 (CubeMars)
//   special  FF FF FF FF FF FF FF FC / FD / FE               enter motor mode / exit / set zero
#include <cstdint>

#include "minorctl/can/bit_field.hpp"
#include "minorctl/can/frame.hpp"
#include "minorctl/mit/ranges.hpp"
#include "minorctl/mit/status.hpp"

namespace minorctl::mit {

inline constexpr std::uint8_t kMinMotorId = 1;
inline constexpr std::uint8_t kMaxMotorId = 0x7F;
inline constexpr std::uint32_t kDefaultMasterId = 0;
inline constexpr int kPositionBits = 16;
inline constexpr int kVelocityBits = 12;
inline constexpr int kGainBits = 12;
inline constexpr int kTorqueBits = 12;
inline constexpr int kBusVoltageBits = 8;
inline constexpr float kBusVoltageMax_V = 40.0f;  // VB_MAX in Core/Inc/can.h (VB_MIN 0)

constexpr bool valid_motor_id(std::uint32_t id) { return id >= kMinMotorId && id <= kMaxMotorId; }

// math_ops.c float_to_uint: (x - min) * (2^bits - 1) / (max - min) in float, truncated toward zero
// by the (int) cast and NOT clamped, so a value outside the range gives an integer outside
// 0..2^bits-1 (which the packer then wraps). Where the firmware's cast is undefined (NaN, beyond
// int) this saturates (NaN -> 0); bits outside 1..30 give 0.
constexpr std::int32_t float_to_uint(float x, float x_min, float x_max, int bits) {
  if (bits < 1 || bits > 30) return 0;
  const float span = x_max - x_min;
  const float scaled = (x - x_min) * static_cast<float>((1 << bits) - 1) / span;
  if (!(scaled == scaled)) return 0;
  if (scaled >= 2147483648.0f) return 2147483647;
  if (scaled <= -2147483648.0f) return -2147483647 - 1;
  return static_cast<std::int32_t>(scaled);
}

// math_ops.c uint_to_float: x * (max - min) / (2^bits - 1) + min, in float.
constexpr float uint_to_float(std::int32_t x, float x_min, float x_max, int bits) {
  if (bits < 1 || bits > 30) return x_min;
  const float span = x_max - x_min;
  return static_cast<float>(x) * span / static_cast<float>((1 << bits) - 1) + x_min;
}

// The integer as the firmware's shift-and-mask packer puts it on the wire: modulo 2^bits.
constexpr std::uint16_t wire_bits(std::int32_t v, int bits) {
  return static_cast<std::uint16_t>(static_cast<std::uint32_t>(v) & ((1u << bits) - 1u));
}

// --- command ------------------------------------------------------------------------------------

struct Command {
  float p_des_rad = 0.0f;
  float v_des_radps = 0.0f;
  float kp_Nm_per_rad = 0.0f;
  float kd_Nm_s_per_rad = 0.0f;
  float t_ff_Nm = 0.0f;
  friend constexpr bool operator==(const Command&, const Command&) = default;
};

struct RawCommand {
  std::uint16_t p = 0, v = 0, kp = 0, kd = 0, t = 0;  // 16, 12, 12, 12, 12 bits
  friend constexpr bool operator==(const RawCommand&, const RawCommand&) = default;
};

// Which fields clamp_command() changed, a bit each.
namespace clamp_bit {
inline constexpr std::uint8_t kP = 1u << 0, kV = 1u << 1, kKp = 1u << 2, kKd = 1u << 3,
                              kT = 1u << 4;
}

// The payload of a raw command (fields above their width are wrapped, as the firmware's packer).
constexpr can::Payload pack_command(const RawCommand& c) {
  can::Payload d{};
  can::put_be<0, 16>(d, c.p);
  can::put_be<16, 12>(d, c.v);
  can::put_be<28, 12>(d, c.kp);
  can::put_be<40, 12>(d, c.kd);
  can::put_be<52, 12>(d, c.t);
  return d;
}
constexpr RawCommand unpack_command(const can::Payload& d) {
  return RawCommand{static_cast<std::uint16_t>(can::get_be<0, 16>(d)),
                    static_cast<std::uint16_t>(can::get_be<16, 12>(d)),
                    static_cast<std::uint16_t>(can::get_be<28, 12>(d)),
                    static_cast<std::uint16_t>(can::get_be<40, 12>(d)),
                    static_cast<std::uint16_t>(can::get_be<52, 12>(d))};
}

// The host's clamp before encoding (the firmware does not clamp). NaN or infinity is refused
// (kNotFinite): a clamp cannot say what was meant. clamped: clamp_bit of each field changed.
constexpr Status clamp_command(const Command& in, const Ranges& r, Command& out,
                               std::uint8_t& clamped) {
  if (validate(r) != Status::kOk) return Status::kBadRanges;
  const float v[5] = {in.p_des_rad, in.v_des_radps, in.kp_Nm_per_rad, in.kd_Nm_s_per_rad,
                      in.t_ff_Nm};
  const float lo[5] = {-r.p_max_rad, -r.v_max_radps, kKpMin, kKdMin, -r.t_max_Nm};
  const float hi[5] = {r.p_max_rad, r.v_max_radps, r.kp_max_Nm_per_rad, r.kd_max_Nm_s_per_rad,
                       r.t_max_Nm};
  float c[5] = {};
  std::uint8_t mask = 0;
  for (int i = 0; i < 5; ++i) {
    if (!(v[i] - v[i] == 0.0f)) return Status::kNotFinite;
    c[i] = v[i] < lo[i] ? lo[i] : (v[i] > hi[i] ? hi[i] : v[i]);
    if (c[i] != v[i]) mask = static_cast<std::uint8_t>(mask | (1u << i));
  }
  out = Command{c[0], c[1], c[2], c[3], c[4]};
  clamped = mask;
  return Status::kOk;
}

// True if the payload is one of the special frames (whatever the dlc; see decode_special()).
constexpr bool special_pattern(const can::Payload& d) {
  for (int i = 0; i < 7; ++i) {
    if (d[static_cast<std::size_t>(i)] != 0xFF) return false;
  }
  return d[7] >= 0xFC && d[7] <= 0xFE;
}

constexpr Status encode_command_raw(std::uint8_t motor_id, const RawCommand& c, can::Frame& out) {
  if (!valid_motor_id(motor_id)) return Status::kWrongId;
  if (c.v > 0xFFF || c.kp > 0xFFF || c.kd > 0xFFF || c.t > 0xFFF) return Status::kOutOfRange;
  const can::Payload d = pack_command(c);
  if (special_pattern(d)) return Status::kReservedPattern;
  out = can::Frame{motor_id, 8, d};
  return Status::kOk;
}

// A command within the ranges (clamp first); quantised by float_to_uint (truncation).
constexpr Status encode_command(std::uint8_t motor_id, const Command& c, const Ranges& r,
                                can::Frame& out) {
  if (validate(r) != Status::kOk) return Status::kBadRanges;
  if (!valid_motor_id(motor_id)) return Status::kWrongId;
  Command clamped{};
  std::uint8_t mask = 0;
  const Status s = clamp_command(c, r, clamped, mask);
  if (s != Status::kOk) return s;
  if (mask != 0) return Status::kOutOfRange;
  const RawCommand raw{
      wire_bits(float_to_uint(c.p_des_rad, -r.p_max_rad, r.p_max_rad, kPositionBits),
                kPositionBits),
      wire_bits(float_to_uint(c.v_des_radps, -r.v_max_radps, r.v_max_radps, kVelocityBits),
                kVelocityBits),
      wire_bits(float_to_uint(c.kp_Nm_per_rad, kKpMin, r.kp_max_Nm_per_rad, kGainBits), kGainBits),
      wire_bits(float_to_uint(c.kd_Nm_s_per_rad, kKdMin, r.kd_max_Nm_s_per_rad, kGainBits),
                kGainBits),
      wire_bits(float_to_uint(c.t_ff_Nm, -r.t_max_Nm, r.t_max_Nm, kTorqueBits), kTorqueBits)};
  return encode_command_raw(motor_id, raw, out);
}

// A command frame addressed to motor_id (the firmware ignores the dlc; we want all 8 bytes).
constexpr Status decode_command_raw(const can::Frame& f, std::uint8_t motor_id, RawCommand& out) {
  if (!valid_motor_id(motor_id) || f.id != motor_id) return Status::kWrongId;
  if (f.dlc != 8) return Status::kWrongDlc;
  if (special_pattern(f.data)) return Status::kSpecialFrame;
  out = unpack_command(f.data);
  return Status::kOk;
}

constexpr Command to_command(const RawCommand& c, const Ranges& r) {
  return Command{uint_to_float(c.p, -r.p_max_rad, r.p_max_rad, kPositionBits),
                 uint_to_float(c.v, -r.v_max_radps, r.v_max_radps, kVelocityBits),
                 uint_to_float(c.kp, kKpMin, r.kp_max_Nm_per_rad, kGainBits),
                 uint_to_float(c.kd, kKdMin, r.kd_max_Nm_s_per_rad, kGainBits),
                 uint_to_float(c.t, -r.t_max_Nm, r.t_max_Nm, kTorqueBits)};
}

constexpr Status decode_command(const can::Frame& f, std::uint8_t motor_id, const Ranges& r,
                                Command& out) {
  if (validate(r) != Status::kOk) return Status::kBadRanges;
  RawCommand raw{};
  const Status s = decode_command_raw(f, motor_id, raw);
  if (s != Status::kOk) return s;
  out = to_command(raw, r);
  return Status::kOk;
}

// --- special frames -----------------------------------------------------------------------------

enum class Special : std::uint8_t {
  kEnterMotorMode = 0xFC,
  kExitMotorMode = 0xFD,
  kSetZero = 0xFE
};

constexpr Status encode_special(std::uint8_t motor_id, Special s, can::Frame& out) {
  if (!valid_motor_id(motor_id)) return Status::kWrongId;
  const auto last = static_cast<std::uint8_t>(s);
  if (last < 0xFC || last > 0xFE) return Status::kNotSpecial;
  out = can::Frame{motor_id, 8, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, last}};
  return Status::kOk;
}

constexpr Status decode_special(const can::Frame& f, std::uint8_t motor_id, Special& out) {
  if (!valid_motor_id(motor_id) || f.id != motor_id) return Status::kWrongId;
  if (f.dlc != 8) return Status::kWrongDlc;
  if (!special_pattern(f.data)) return Status::kNotSpecial;
  out = static_cast<Special>(f.data[7]);
  return Status::kOk;
}

// --- reply --------------------------------------------------------------------------------------

enum class ReplyFormat : std::uint8_t { kKatz = 6, kKatzBusVoltage = 7, kCubeMars = 8 };  // = dlc

constexpr bool valid_format(ReplyFormat f) {
  return f == ReplyFormat::kKatz || f == ReplyFormat::kKatzBusVoltage ||
         f == ReplyFormat::kCubeMars;
}

struct RawReply {
  std::uint8_t motor_id = 0;
  std::uint16_t p = 0, v = 0, t = 0;  // 16, 12, 12 bits
  ReplyFormat format = ReplyFormat::kKatz;
  std::uint8_t byte6 = 0, byte7 = 0;  // by format: bus voltage / temperature, error code
  friend constexpr bool operator==(const RawReply&, const RawReply&) = default;
};

struct Reply {
  std::uint8_t motor_id = 0;
  float p_rad = 0.0f;
  float v_radps = 0.0f;
  float t_Nm = 0.0f;  // the firmware's estimate: current x Kt x gear ratio
  ReplyFormat format = ReplyFormat::kKatz;
  float bus_voltage_V = 0.0f;      // kKatzBusVoltage only
  std::uint8_t temperature_C = 0;  // kCubeMars only
  std::uint8_t error_code = 0;     // kCubeMars only, 0 = no error (cubemars_error_text())
  friend constexpr bool operator==(const Reply&, const Reply&) = default;
};

constexpr Status encode_reply_raw(const RawReply& r, std::uint32_t master_id, can::Frame& out) {
  if (master_id > can::kMaxStandardId || !valid_motor_id(r.motor_id)) return Status::kWrongId;
  if (!valid_format(r.format)) return Status::kWrongDlc;
  if (r.v > 0xFFF || r.t > 0xFFF) return Status::kOutOfRange;
  can::Payload d{};
  can::put_be<0, 8>(d, r.motor_id);
  can::put_be<8, 16>(d, r.p);
  can::put_be<24, 12>(d, r.v);
  can::put_be<36, 12>(d, r.t);
  const auto dlc = static_cast<std::uint8_t>(r.format);
  if (dlc >= 7) d[6] = r.byte6;
  if (dlc >= 8) d[7] = r.byte7;
  out = can::Frame{master_id, dlc, d};
  return Status::kOk;
}

// A reply on master_id. Bytes beyond the dlc are not read.
constexpr Status decode_reply_raw(const can::Frame& f, std::uint32_t master_id, RawReply& out) {
  if (f.id != master_id || f.id > can::kMaxStandardId) return Status::kWrongId;
  if (f.dlc < 6 || f.dlc > 8) return Status::kWrongDlc;
  if (!valid_motor_id(f.data[0])) return Status::kWrongId;
  RawReply r{};
  r.motor_id = f.data[0];
  r.p = static_cast<std::uint16_t>(can::get_be<8, 16>(f.data));
  r.v = static_cast<std::uint16_t>(can::get_be<24, 12>(f.data));
  r.t = static_cast<std::uint16_t>(can::get_be<36, 12>(f.data));
  r.format = static_cast<ReplyFormat>(f.dlc);
  if (f.dlc >= 7) r.byte6 = f.data[6];
  if (f.dlc >= 8) r.byte7 = f.data[7];
  out = r;
  return Status::kOk;
}

constexpr Reply to_reply(const RawReply& r, const Ranges& g) {
  Reply y{};
  y.motor_id = r.motor_id;
  y.p_rad = uint_to_float(r.p, -g.p_max_rad, g.p_max_rad, kPositionBits);
  y.v_radps = uint_to_float(r.v, -g.v_max_radps, g.v_max_radps, kVelocityBits);
  y.t_Nm = uint_to_float(r.t, -g.t_max_Nm, g.t_max_Nm, kTorqueBits);
  y.format = r.format;
  if (r.format == ReplyFormat::kKatzBusVoltage)
    y.bus_voltage_V = uint_to_float(r.byte6, 0.0f, kBusVoltageMax_V, kBusVoltageBits);
  if (r.format == ReplyFormat::kCubeMars) {
    y.temperature_C = r.byte6;
    y.error_code = r.byte7;
  }
  return y;
}

constexpr Status decode_reply(const can::Frame& f, std::uint32_t master_id, const Ranges& g,
                              Reply& out) {
  if (validate(g) != Status::kOk) return Status::kBadRanges;
  RawReply raw{};
  const Status s = decode_reply_raw(f, master_id, raw);
  if (s != Status::kOk) return s;
  out = to_reply(raw, g);
  return Status::kOk;
}

// A reply with its values within the ranges (a motor reporting beyond them wraps: see
// SimulatedMotor; this host-side encoder refuses instead).
constexpr Status encode_reply(const Reply& y, const Ranges& g, std::uint32_t master_id,
                              can::Frame& out) {
  if (validate(g) != Status::kOk) return Status::kBadRanges;
  for (const float x : {y.p_rad, y.v_radps, y.t_Nm, y.bus_voltage_V}) {
    if (!(x - x == 0.0f)) return Status::kNotFinite;
  }
  if (!(y.p_rad >= -g.p_max_rad && y.p_rad <= g.p_max_rad) ||
      !(y.v_radps >= -g.v_max_radps && y.v_radps <= g.v_max_radps) ||
      !(y.t_Nm >= -g.t_max_Nm && y.t_Nm <= g.t_max_Nm) ||
      !(y.bus_voltage_V >= 0.0f && y.bus_voltage_V <= kBusVoltageMax_V)) {
    return Status::kOutOfRange;
  }
  RawReply r{};
  r.motor_id = y.motor_id;
  r.p = wire_bits(float_to_uint(y.p_rad, -g.p_max_rad, g.p_max_rad, kPositionBits), kPositionBits);
  r.v = wire_bits(float_to_uint(y.v_radps, -g.v_max_radps, g.v_max_radps, kVelocityBits),
                  kVelocityBits);
  r.t = wire_bits(float_to_uint(y.t_Nm, -g.t_max_Nm, g.t_max_Nm, kTorqueBits), kTorqueBits);
  r.format = y.format;
  if (y.format == ReplyFormat::kKatzBusVoltage) {
    r.byte6 = static_cast<std::uint8_t>(wire_bits(
        float_to_uint(y.bus_voltage_V, 0.0f, kBusVoltageMax_V, kBusVoltageBits), kBusVoltageBits));
  }
  if (y.format == ReplyFormat::kCubeMars) {
    r.byte6 = y.temperature_C;
    r.byte7 = y.error_code;
  }
  return encode_reply_raw(r, master_id, out);
}

// CubeMars error codes in byte 7 of the 8-byte reply (neurobionics/TMotorCANControl mit_can.py).
constexpr const char* cubemars_error_text(std::uint8_t code) {
  switch (code) {
    case 0: return "no error";
    case 1: return "over temperature";
    case 2: return "over current";
    case 3: return "over voltage";
    case 4: return "under voltage";
    case 5: return "encoder fault";
    case 6: return "phase current unbalance";
    default: return "unknown error code";
  }
}

}  // namespace minorctl::mit
