#pragma once
// SYNC (CiA 301 7.2.5): COB-ID 0x080, no data; with a synchronous counter overflow value (0x1019)
// above 1 it carries one byte, the counter 1..240.
#include <cstdint>

#include "minorctl/can/frame.hpp"
#include "minorctl/canopen/cob_id.hpp"
#include "minorctl/canopen/status.hpp"

namespace minorctl::canopen {

inline constexpr std::uint8_t kSyncCounterMax = 240;

struct Sync {
  std::uint8_t counter = 0;  // 0 = no counter (DLC 0), else 1..240 (DLC 1)

  constexpr bool operator==(const Sync&) const = default;
};

constexpr Status encode_sync(const Sync& sync, can::Frame& frame) {
  if (sync.counter > kSyncCounterMax) return Status::kOutOfRange;
  can::Frame f{};
  f.id = static_cast<std::uint32_t>(FunctionCode::kSync);
  f.dlc = sync.counter == 0 ? 0 : 1;
  f.data[0] = sync.counter;
  frame = f;
  return Status::kOk;
}

constexpr can::Frame sync_frame() {
  can::Frame f{};
  f.id = static_cast<std::uint32_t>(FunctionCode::kSync);
  return f;
}

constexpr Status decode_sync(const can::Frame& frame, Sync& sync) {
  if (frame.id > can::kMaxStandardId) return Status::kUnknownCobId;
  if (frame.dlc > can::kMaxDlc) return Status::kWrongDlc;
  if (frame.id != static_cast<std::uint32_t>(FunctionCode::kSync)) return Status::kUnexpectedCobId;
  if (frame.dlc == 0) {
    sync = Sync{};
    return Status::kOk;
  }
  if (frame.dlc != 1) return Status::kWrongDlc;
  if (frame.data[0] == 0 || frame.data[0] > kSyncCounterMax) return Status::kOutOfRange;
  sync = Sync{frame.data[0]};
  return Status::kOk;
}

}  // namespace minorctl::canopen
