#pragma once
// The seam between the CANopen code and a CAN controller. SocketCAN (platform/linux) and the
// bare-metal drivers (platform/cortex_m, the in-memory loopback) implement it; the codec, the
// controller and the simulated drives above it are written once against this concept.
#include <concepts>
#include <cstdint>

#include "minorctl/can/frame.hpp"

namespace minorctl::can {

enum class IoStatus : std::uint8_t {
  kOk = 0,
  kTimeout,     // nothing arrived within the timeout: not an error by itself
  kBufferFull,  // transmit queue full after the bounded retries
  kNotOpen,     // interface missing, down or never opened
  kIoError,     // any other driver or OS error
};

constexpr const char* to_string(IoStatus s) {
  switch (s) {
    case IoStatus::kOk: return "ok";
    case IoStatus::kTimeout: return "timeout";
    case IoStatus::kBufferFull: return "transmit queue full";
    case IoStatus::kNotOpen: return "interface not open (missing, down, or bus-off)";
    case IoStatus::kIoError: return "I/O error";
  }
  return "unknown";
}

// What a controller reports besides data frames (SocketCAN error frames, a bxCAN ESR change).
enum class BusEvent : std::uint8_t {
  kNone = 0,
  kErrorWarning,
  kErrorPassive,
  kBusOff,
  kRestarted,
  kControllerProblem,
  kLostArbitration,
  kProtocolViolation,
  kTransceiver,
  kNoAck,
  kOther,
};

constexpr const char* to_string(BusEvent e) {
  switch (e) {
    case BusEvent::kNone: return "none";
    case BusEvent::kErrorWarning: return "error warning";
    case BusEvent::kErrorPassive: return "error passive";
    case BusEvent::kBusOff: return "bus-off";
    case BusEvent::kRestarted: return "restarted";
    case BusEvent::kControllerProblem: return "controller problem";
    case BusEvent::kLostArbitration: return "lost arbitration";
    case BusEvent::kProtocolViolation: return "protocol violation";
    case BusEvent::kTransceiver: return "transceiver";
    case BusEvent::kNoAck: return "no acknowledgement";
    case BusEvent::kOther: return "other";
  }
  return "unknown";
}

// One received item: a data frame (event == kNone) or a bus event (the frame then holds the
// raw error frame where the driver has one).
struct Received {
  Frame frame{};
  std::uint64_t timestamp_ns = 0;  // receive time stamp of the driver (kernel time on Linux)
  BusEvent event = BusEvent::kNone;
};

template <typename T>
concept Transport = requires(T& t, const Frame& tx, Received& rx, std::int32_t timeout_us) {
  // Queues one frame for sending; never blocks unboundedly.
  { t.send(tx) } -> std::same_as<IoStatus>;
  // Waits at most timeout_us (0 = poll) for one frame or bus event.
  { t.receive(rx, timeout_us) } -> std::same_as<IoStatus>;
};

}  // namespace minorctl::can
