#pragma once
// The server side of expedited SDO (the simulated drive answers the controller with it): one
// request frame in, at most one response frame out. The objects are reached through the
// ObjectDictionary concept. Checks, in order (CiA 301 abort codes):
//   command specifier (0x05040001, also for segmented/block requests), object (0x06020000),
//   subindex (0x06090011), access (0x06010002 read-only, 0x06010001 write-only),
//   indicated size against the object's size (0x06070010), then the dictionary's own write checks.
#include <cstdint>

#include "minorctl/can/bytes.hpp"
#include "minorctl/can/frame.hpp"
#include "minorctl/canopen/cob_id.hpp"
#include "minorctl/canopen/object_dictionary.hpp"
#include "minorctl/canopen/sdo.hpp"
#include "minorctl/canopen/sdo_abort.hpp"
#include "minorctl/canopen/status.hpp"

namespace minorctl::canopen {

struct SdoServeResult {
  Status status = Status::kOk;  // how the request decoded (kOk also when the answer is an abort)
  bool send = false;            // tx holds the response (or abort) to send
  SdoAbortCode abort_code = SdoAbortCode::kNone;  // the abort sent, if any
};

namespace sdo_server_detail {
constexpr SdoServeResult respond_abort(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                                       SdoAbortCode code, Status status, can::Frame& tx) {
  SdoResponse r{node, SdoResponseType::kAbort, index, sub, 0, 0, code};
  (void)encode_sdo_response(r, tx);  // node validated by the caller
  return SdoServeResult{status, true, code};
}
}  // namespace sdo_server_detail

// Handles one frame received by the SDO server of node. Frames that are not for this server, have
// a wrong DLC, or are a client abort produce no answer (send == false).
template <ObjectDictionary Od>
constexpr SdoServeResult sdo_serve(std::uint8_t node, const can::Frame& rx, Od& od,
                                   can::Frame& tx) {
  using sdo_server_detail::respond_abort;
  if (!is_valid_node_id(node))
    return SdoServeResult{Status::kInvalidNodeId, false, SdoAbortCode::kNone};
  if (rx.id != static_cast<std::uint32_t>(FunctionCode::kSdoRx) + node) {
    return SdoServeResult{Status::kUnexpectedCobId, false, SdoAbortCode::kNone};
  }
  SdoRequest req{};
  const Status s = decode_sdo_request(rx, req);
  if (s == Status::kBadCommandSpecifier || s == Status::kUnsupportedTransfer) {
    return respond_abort(node, can::le::get_u16(rx.data, 1), rx.data[3],
                         SdoAbortCode::kBadCommandSpecifier, s, tx);
  }
  if (s != Status::kOk) return SdoServeResult{s, false, SdoAbortCode::kNone};
  if (req.type == SdoRequestType::kAbort)
    return SdoServeResult{Status::kOk, false, SdoAbortCode::kNone};

  ObjectInfo info{};
  if (const SdoAbortCode c = od.find(req.index, req.subindex, info); c != SdoAbortCode::kNone) {
    return respond_abort(node, req.index, req.subindex, c, Status::kOk, tx);
  }
  const std::uint8_t object_size = size_of(info.type);

  if (req.type == SdoRequestType::kUpload) {
    if (info.access == ObjectAccess::kWriteOnly) {
      return respond_abort(node, req.index, req.subindex, SdoAbortCode::kWriteOnly, Status::kOk,
                           tx);
    }
    std::uint32_t value = 0;
    if (const SdoAbortCode c = od.read(req.index, req.subindex, value); c != SdoAbortCode::kNone) {
      return respond_abort(node, req.index, req.subindex, c, Status::kOk, tx);
    }
    if (object_size < 4) value &= (1u << (8u * object_size)) - 1u;
    SdoResponse r{node,  SdoResponseType::kUploadData, req.index, req.subindex, object_size,
                  value, SdoAbortCode::kNone};
    (void)encode_sdo_response(r, tx);
    return SdoServeResult{Status::kOk, true, SdoAbortCode::kNone};
  }

  // Download.
  if (info.access == ObjectAccess::kReadOnly) {
    return respond_abort(node, req.index, req.subindex, SdoAbortCode::kReadOnly, Status::kOk, tx);
  }
  if (req.size != 0 && req.size != object_size) {
    return respond_abort(node, req.index, req.subindex, SdoAbortCode::kLengthMismatch, Status::kOk,
                         tx);
  }
  std::uint32_t value = req.value;
  if (object_size < 4)
    value &= (1u << (8u * object_size)) - 1u;  // size not indicated: object's size
  if (const SdoAbortCode c = od.write(req.index, req.subindex, value); c != SdoAbortCode::kNone) {
    return respond_abort(node, req.index, req.subindex, c, Status::kOk, tx);
  }
  SdoResponse r{
      node, SdoResponseType::kDownloadAck, req.index, req.subindex, 0, 0, SdoAbortCode::kNone};
  (void)encode_sdo_response(r, tx);
  return SdoServeResult{Status::kOk, true, SdoAbortCode::kNone};
}

}  // namespace minorctl::canopen
