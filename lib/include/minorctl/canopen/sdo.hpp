#pragma once
// Expedited SDO (CiA 301 7.2.4.3): the frames of the default SDO, client -> server on 0x600 + node,
// server -> client on 0x580 + node, always 8 bytes [command, index u16 LE, subindex, data 4 bytes].
//   download request  0x23 / 0x27 / 0x2B / 0x2F (4 / 3 / 2 / 1 bytes, size indicated), 0x22 (size not indicated)
//   download response 0x60
//   upload request    0x40
//   upload response   0x43 / 0x47 / 0x4B / 0x4F (size indicated), 0x42 (size not indicated)
//   abort             0x80, data = abort code u32 LE (either direction)
// Segmented and block transfers are not implemented: their command specifiers decode to
// kUnsupportedTransfer (a server answers them with abort 0x05040001).
#include <cstdint>

#include "minorctl/can/bytes.hpp"
#include "minorctl/can/frame.hpp"
#include "minorctl/canopen/cob_id.hpp"
#include "minorctl/canopen/sdo_abort.hpp"
#include "minorctl/canopen/status.hpp"

namespace minorctl::canopen {

inline constexpr std::uint8_t kSdoDlc = 8;
inline constexpr std::uint8_t kSdoMaxExpeditedSize = 4;

enum class SdoRequestType : std::uint8_t { kDownload, kUpload, kAbort };
enum class SdoResponseType : std::uint8_t { kDownloadAck, kUploadData, kAbort };

// Client -> server.
struct SdoRequest {
  std::uint8_t node = kMinNodeId;  // the server's node-id
  SdoRequestType type = SdoRequestType::kUpload;
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  std::uint8_t size = 0;    // download: 1..4 bytes, 0 = size not indicated (4 data bytes sent)
  std::uint32_t value = 0;  // download data, zero-extended
  SdoAbortCode abort_code = SdoAbortCode::kNone;  // abort only

  constexpr bool operator==(const SdoRequest&) const = default;
};

// Server -> client.
struct SdoResponse {
  std::uint8_t node = kMinNodeId;  // the server's node-id
  SdoResponseType type = SdoResponseType::kDownloadAck;
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  std::uint8_t size = 0;                          // upload data: 1..4 bytes, 0 = size not indicated
  std::uint32_t value = 0;                        // upload data, zero-extended
  SdoAbortCode abort_code = SdoAbortCode::kNone;  // abort only

  constexpr bool operator==(const SdoResponse&) const = default;
};

namespace sdo_detail {
// Command specifier field (bits 5..7).
inline constexpr std::uint8_t kCcsDownloadSegment = 0, kCcsInitiateDownload = 1,
                              kCcsInitiateUpload = 2, kCcsUploadSegment = 3, kCsAbort = 4,
                              kCcsBlockUpload = 5, kCcsBlockDownload = 6;
inline constexpr std::uint8_t kScsUploadSegment = 0, kScsDownloadSegment = 1,
                              kScsInitiateUpload = 2, kScsInitiateDownload = 3,
                              kScsBlockDownload = 5, kScsBlockUpload = 6;
inline constexpr std::uint8_t kExpedited = 0x02, kSizeIndicated = 0x01;

// Command byte of an expedited initiate with the given size (0 = not indicated).
constexpr std::uint8_t expedited_command(std::uint8_t cs, std::uint8_t size) {
  std::uint8_t cmd = static_cast<std::uint8_t>((cs << 5) | kExpedited);
  if (size != 0)
    cmd = static_cast<std::uint8_t>(cmd | ((kSdoMaxExpeditedSize - size) << 2) | kSizeIndicated);
  return cmd;
}

constexpr bool fits(std::uint32_t value, std::uint8_t size) {
  return size == 0 || size >= 4 || (value >> (8u * size)) == 0;
}

constexpr can::Frame header(std::uint32_t id, std::uint8_t cmd, std::uint16_t index,
                            std::uint8_t sub) {
  can::Frame f{};
  f.id = id;
  f.dlc = kSdoDlc;
  f.data[0] = cmd;
  can::le::put_u16(f.data, 1, index);
  f.data[3] = sub;
  return f;
}

// Expedited data size from a command byte with the e bit set: 4 - n when s is set, else 0.
constexpr std::uint8_t expedited_size(std::uint8_t cmd) {
  return (cmd & kSizeIndicated)
             ? static_cast<std::uint8_t>(kSdoMaxExpeditedSize - ((cmd >> 2) & 0x03u))
             : 0;
}
}  // namespace sdo_detail

constexpr Status encode_sdo_request(const SdoRequest& r, can::Frame& frame) {
  using namespace sdo_detail;
  std::uint32_t id = 0;
  if (const Status s = make_cob_id(FunctionCode::kSdoRx, r.node, id); s != Status::kOk) return s;
  can::Frame f{};
  switch (r.type) {
    case SdoRequestType::kDownload:
      if (r.size > kSdoMaxExpeditedSize || !fits(r.value, r.size)) return Status::kOutOfRange;
      f = header(id, expedited_command(kCcsInitiateDownload, r.size), r.index, r.subindex);
      can::le::put_u32(f.data, 4, r.value);
      break;
    case SdoRequestType::kUpload:
      f = header(id, static_cast<std::uint8_t>(kCcsInitiateUpload << 5), r.index, r.subindex);
      break;
    case SdoRequestType::kAbort:
      f = header(id, static_cast<std::uint8_t>(kCsAbort << 5), r.index, r.subindex);
      can::le::put_u32(f.data, 4, static_cast<std::uint32_t>(r.abort_code));
      break;
    default: return Status::kOutOfRange;
  }
  frame = f;
  return Status::kOk;
}

constexpr Status encode_sdo_response(const SdoResponse& r, can::Frame& frame) {
  using namespace sdo_detail;
  std::uint32_t id = 0;
  if (const Status s = make_cob_id(FunctionCode::kSdoTx, r.node, id); s != Status::kOk) return s;
  can::Frame f{};
  switch (r.type) {
    case SdoResponseType::kDownloadAck:
      f = header(id, static_cast<std::uint8_t>(kScsInitiateDownload << 5), r.index, r.subindex);
      break;
    case SdoResponseType::kUploadData:
      if (r.size > kSdoMaxExpeditedSize || !fits(r.value, r.size)) return Status::kOutOfRange;
      f = header(id, expedited_command(kScsInitiateUpload, r.size), r.index, r.subindex);
      can::le::put_u32(f.data, 4, r.value);
      break;
    case SdoResponseType::kAbort:
      f = header(id, static_cast<std::uint8_t>(kCsAbort << 5), r.index, r.subindex);
      can::le::put_u32(f.data, 4, static_cast<std::uint32_t>(r.abort_code));
      break;
    default: return Status::kOutOfRange;
  }
  frame = f;
  return Status::kOk;
}

// Decodes a client -> server frame (0x600 + node). Reserved bits of the command byte and the
// unused data bytes are ignored, as CiA 301 leaves them unspecified.
constexpr Status decode_sdo_request(const can::Frame& frame, SdoRequest& r) {
  using namespace sdo_detail;
  std::uint8_t node = 0;
  if (const Status s = check_node_frame(frame, FunctionCode::kSdoRx, kSdoDlc, node);
      s != Status::kOk)
    return s;
  const std::uint8_t cmd = frame.data[0];
  SdoRequest out{};
  out.node = node;
  out.index = can::le::get_u16(frame.data, 1);
  out.subindex = frame.data[3];
  switch (cmd >> 5) {
    case kCcsInitiateDownload:
      if (!(cmd & kExpedited)) return Status::kUnsupportedTransfer;  // segmented download
      out.type = SdoRequestType::kDownload;
      out.size = expedited_size(cmd);
      out.value = can::le::get_uN(frame.data, 4, out.size == 0 ? 4 : out.size);
      break;
    case kCcsInitiateUpload: out.type = SdoRequestType::kUpload; break;
    case kCsAbort:
      out.type = SdoRequestType::kAbort;
      out.abort_code = static_cast<SdoAbortCode>(can::le::get_u32(frame.data, 4));
      break;
    case kCcsDownloadSegment:
    case kCcsUploadSegment:
    case kCcsBlockUpload:
    case kCcsBlockDownload: return Status::kUnsupportedTransfer;
    default: return Status::kBadCommandSpecifier;  // ccs 7
  }
  r = out;
  return Status::kOk;
}

// Decodes a server -> client frame (0x580 + node).
constexpr Status decode_sdo_response(const can::Frame& frame, SdoResponse& r) {
  using namespace sdo_detail;
  std::uint8_t node = 0;
  if (const Status s = check_node_frame(frame, FunctionCode::kSdoTx, kSdoDlc, node);
      s != Status::kOk)
    return s;
  const std::uint8_t cmd = frame.data[0];
  SdoResponse out{};
  out.node = node;
  out.index = can::le::get_u16(frame.data, 1);
  out.subindex = frame.data[3];
  switch (cmd >> 5) {
    case kScsInitiateDownload: out.type = SdoResponseType::kDownloadAck; break;
    case kScsInitiateUpload:
      if (!(cmd & kExpedited)) return Status::kUnsupportedTransfer;  // segmented upload
      out.type = SdoResponseType::kUploadData;
      out.size = expedited_size(cmd);
      out.value = can::le::get_uN(frame.data, 4, out.size == 0 ? 4 : out.size);
      break;
    case kCsAbort:
      out.type = SdoResponseType::kAbort;
      out.abort_code = static_cast<SdoAbortCode>(can::le::get_u32(frame.data, 4));
      break;
    case kScsUploadSegment:
    case kScsDownloadSegment:
    case kScsBlockDownload:
    case kScsBlockUpload: return Status::kUnsupportedTransfer;
    default: return Status::kBadCommandSpecifier;  // scs 7
  }
  r = out;
  return Status::kOk;
}

}  // namespace minorctl::canopen
