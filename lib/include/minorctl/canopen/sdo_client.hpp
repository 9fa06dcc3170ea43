#pragma once
// The client side of one expedited SDO transfer at a time (the controller reads and writes drive
// parameters with it at start-up). Stepped by the caller: start_*() builds the request, on_frame()
// takes every received frame, poll() checks the timeout against the caller's microsecond clock.
// The clock is a free-running u32 (wraps after 71 min); elapsed time is computed modulo 2^32.
//
//   kIdle --start--> kWaitingDownload / kWaitingUpload --response--> kDone
//                                                      --server abort--> kServerAborted
//                                                      --timeout or protocol error--> kClientAborted
// On kClientAborted the client has sent (through tx) an abort frame naming the reason.
#include <cstdint>

#include "minorctl/can/frame.hpp"
#include "minorctl/canopen/cob_id.hpp"
#include "minorctl/canopen/sdo.hpp"
#include "minorctl/canopen/sdo_abort.hpp"
#include "minorctl/canopen/status.hpp"

namespace minorctl::canopen {

enum class SdoClientState : std::uint8_t {
  kIdle,
  kWaitingDownload,
  kWaitingUpload,
  kDone,           // success; for an upload, value() and size() hold the data
  kServerAborted,  // the server sent an abort: abort_code()
  kClientAborted,  // timeout or bad response: this client sent abort_code()
};

// What a step did: whether the frame belonged to this transfer, and whether tx holds a frame to send.
struct SdoClientStep {
  bool consumed = false;
  bool send = false;
};

inline constexpr std::uint32_t kDefaultSdoTimeout_us = 100'000;

class SdoClient {
 public:
  constexpr SdoClient() = default;
  constexpr explicit SdoClient(std::uint32_t timeout_us) : timeout_us_(timeout_us) {}

  // Starts a download of value (size 1..4 bytes) to node's object index:subindex; tx = the request.
  constexpr Status start_download(std::uint8_t node, std::uint16_t index, std::uint8_t subindex,
                                  std::uint32_t value, std::uint8_t size, std::uint32_t now_us,
                                  can::Frame& tx) {
    if (busy()) return Status::kBusy;
    if (size == 0) return Status::kOutOfRange;
    SdoRequest req{node,  SdoRequestType::kDownload, index, subindex, size,
                   value, SdoAbortCode::kNone};
    if (const Status s = encode_sdo_request(req, tx); s != Status::kOk) return s;
    begin(SdoClientState::kWaitingDownload, node, index, subindex, size, now_us);
    return Status::kOk;
  }

  // Starts an upload of node's object index:subindex; expected_size 1..4 makes a response of
  // another indicated size a length mismatch (client abort 0x06070010); 0 accepts any size.
  constexpr Status start_upload(std::uint8_t node, std::uint16_t index, std::uint8_t subindex,
                                std::uint8_t expected_size, std::uint32_t now_us, can::Frame& tx) {
    if (busy()) return Status::kBusy;
    if (expected_size > kSdoMaxExpeditedSize) return Status::kOutOfRange;
    SdoRequest req{node, SdoRequestType::kUpload, index, subindex, 0, 0, SdoAbortCode::kNone};
    if (const Status s = encode_sdo_request(req, tx); s != Status::kOk) return s;
    begin(SdoClientState::kWaitingUpload, node, index, subindex, expected_size, now_us);
    return Status::kOk;
  }

  // Feeds one received frame. Frames that are not the awaited response are ignored (consumed ==
  // false); so are SDO frames of the server with a wrong DLC, which CiA 301 does not allow.
  constexpr SdoClientStep on_frame(const can::Frame& rx, can::Frame& tx) {
    SdoClientStep step{};
    if (!busy()) return step;
    if (rx.id != static_cast<std::uint32_t>(FunctionCode::kSdoTx) + node_) return step;
    SdoResponse r{};
    const Status s = decode_sdo_response(rx, r);
    if (s == Status::kWrongDlc || s == Status::kUnknownCobId) return step;
    step.consumed = true;
    if (s != Status::kOk) return abort(SdoAbortCode::kBadCommandSpecifier, tx);
    if (r.type == SdoResponseType::kAbort) {
      // An abort of another object is still the end of this transfer: one transfer per server.
      abort_code_ = r.abort_code;
      state_ = SdoClientState::kServerAborted;
      return step;
    }
    if (r.index != index_ || r.subindex != subindex_)
      return abort(SdoAbortCode::kParameterIncompatible, tx);
    if (state_ == SdoClientState::kWaitingDownload) {
      if (r.type != SdoResponseType::kDownloadAck)
        return abort(SdoAbortCode::kBadCommandSpecifier, tx);
      state_ = SdoClientState::kDone;
      return step;
    }
    if (r.type != SdoResponseType::kUploadData)
      return abort(SdoAbortCode::kBadCommandSpecifier, tx);
    if (size_ != 0 && r.size != 0 && r.size != size_)
      return abort(SdoAbortCode::kLengthMismatch, tx);
    value_ = r.value;
    if (size_ != 0 && r.size == 0)
      value_ = size_ >= 4 ? r.value : (r.value & ((1u << (8u * size_)) - 1u));
    size_ = r.size != 0 ? r.size : size_;
    state_ = SdoClientState::kDone;
    return step;
  }

  // Checks the timeout; on expiry the client aborts with 0x05040000 (tx = the abort frame).
  constexpr SdoClientStep poll(std::uint32_t now_us, can::Frame& tx) {
    if (!busy()) return SdoClientStep{};
    if (static_cast<std::uint32_t>(now_us - start_us_) < timeout_us_) return SdoClientStep{};
    SdoClientStep step = abort(SdoAbortCode::kTimeout, tx);
    step.consumed = false;
    return step;
  }

  // Abandons a transfer in progress (no frame sent) or clears a finished one.
  constexpr void reset() { *this = SdoClient(timeout_us_); }

  constexpr SdoClientState state() const { return state_; }
  constexpr bool busy() const {
    return state_ == SdoClientState::kWaitingDownload || state_ == SdoClientState::kWaitingUpload;
  }
  constexpr bool done() const { return state_ == SdoClientState::kDone; }
  constexpr std::uint32_t value() const { return value_; }
  constexpr std::uint8_t size() const { return size_; }
  constexpr SdoAbortCode abort_code() const { return abort_code_; }
  constexpr std::uint8_t node() const { return node_; }
  constexpr std::uint16_t index() const { return index_; }
  constexpr std::uint8_t subindex() const { return subindex_; }
  constexpr std::uint32_t timeout_us() const { return timeout_us_; }

 private:
  constexpr void begin(SdoClientState st, std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                       std::uint8_t size, std::uint32_t now_us) {
    state_ = st;
    node_ = node;
    index_ = index;
    subindex_ = sub;
    size_ = size;
    value_ = 0;
    abort_code_ = SdoAbortCode::kNone;
    start_us_ = now_us;
  }

  constexpr SdoClientStep abort(SdoAbortCode code, can::Frame& tx) {
    SdoRequest req{node_, SdoRequestType::kAbort, index_, subindex_, 0, 0, code};
    (void)encode_sdo_request(req, tx);  // cannot fail: node_ was validated by start_*()
    abort_code_ = code;
    state_ = SdoClientState::kClientAborted;
    return SdoClientStep{true, true};
  }

  std::uint32_t timeout_us_ = kDefaultSdoTimeout_us;
  SdoClientState state_ = SdoClientState::kIdle;
  std::uint8_t node_ = 0;
  std::uint16_t index_ = 0;
  std::uint8_t subindex_ = 0;
  std::uint8_t size_ = 0;
  std::uint32_t value_ = 0;
  SdoAbortCode abort_code_ = SdoAbortCode::kNone;
  std::uint32_t start_us_ = 0;
};

}  // namespace minorctl::canopen
