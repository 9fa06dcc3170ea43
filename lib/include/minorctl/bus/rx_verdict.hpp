#pragma once
// What a simulated drive made of a received frame, whatever its protocol: the plant counts them.
#include <cstdint>

namespace minorctl::bus {

// Why a received frame was not used.
enum class RxVerdict : std::uint8_t {
  kUsed = 0,
  kNotForMe,  // a valid frame addressed elsewhere or of no concern to a drive (TPDOs of others, ...)
  kMalformed,   // a frame of a COB-ID this drive listens to that does not decode
  kUnexpected,  // a valid frame this drive cannot use in its state (an RPDO1 while not operational)
};

}  // namespace minorctl::bus
