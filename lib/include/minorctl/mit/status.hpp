#pragma once
// Why an MIT-mode frame or value was refused. Encoders and decoders write their output only on kOk.
#include <cstdint>

namespace minorctl::mit {

enum class Status : std::uint8_t {
  kOk = 0,
  kWrongDlc,         // a command or special frame not of 8 bytes, a reply not of 6, 7 or 8
  kWrongId,          // a CAN id or a motor id outside 1..0x7F, or not the one expected
  kNotFinite,        // NaN or infinity
  kOutOfRange,       // a value outside its range (the encoder does not clamp: clamp_command() does)
  kBadRanges,        // a Ranges with a non-positive or non-finite bound
  kSpecialFrame,     // an enter / exit / set-zero frame where a command was expected
  kNotSpecial,       // a frame that is not one of the special frames
  kReservedPattern,  // a command whose bytes would read as a special frame (all limits at once)
};

constexpr const char* to_string(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kWrongDlc: return "wrong dlc";
    case Status::kWrongId: return "wrong id";
    case Status::kNotFinite: return "not finite";
    case Status::kOutOfRange: return "out of range";
    case Status::kBadRanges: return "bad ranges";
    case Status::kSpecialFrame: return "special frame, not a command";
    case Status::kNotSpecial: return "not a special frame";
    case Status::kReservedPattern: return "command would read as a special frame";
  }
  return "unknown";
}

}  // namespace minorctl::mit
