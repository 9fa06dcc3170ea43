#pragma once
// Where a CAN controller driver plugs in on a bare-metal board. The CANopen code is written against
// minorctl::can::Transport (send + receive with a timeout), so a driver is one class with those two
// functions; nothing above it changes between QEMU (loopback), bxCAN (STM32F4) and FDCAN (STM32H7).
//
//   QEMU images : minorctl::can::LoopbackBus<N>::Endpoint (lib/include/minorctl/can/loopback.hpp),
//                 the controller on one endpoint, the simulated drives on another.
//   real board  : ControllerCan<Registers> below, with Registers the chip's register access.
//
// The skeleton shows the structure a real driver needs; it is not an implementation:
//  - send(): take a free TX mailbox (bxCAN TSR.TME0..2 / FDCAN TX FIFO put index), write id/dlc/data,
//    request transmission; no free mailbox -> retry a bounded number of times, then kBufferFull.
//  - the RX interrupt (bxCAN FIFO0 message pending / FDCAN RF0N) copies the frame and a time stamp
//    into a single-producer single-consumer queue and releases the hardware FIFO; an overrun flag
//    (FOVR / RF0L) becomes one BusEvent::kControllerProblem item; ESR/PSR changes become
//    kErrorWarning / kErrorPassive / kBusOff items.
//  - receive(): pops that queue; with timeout_us > 0 it may sleep (WFI) until the interrupt or the
//    deadline of a free-running timer, never longer.
//  - the queue's indices are std::atomic<std::uint32_t> (ISR writes head, thread writes tail);
//    can::RingBuffer (can/ring_buffer.hpp) is the single-threaded version of the same idea.
#include <concepts>
#include <cstddef>
#include <cstdint>

#include "minorctl/can/frame.hpp"
#include "minorctl/can/ring_buffer.hpp"
#include "minorctl/can/transport.hpp"

namespace minorctl::board {

// What a chip's register layer must offer the driver (a concept, so the seam is written down; a
// test double with call counters can stand in, as in the host tests of the codec).
template <typename R>
concept CanRegisters = requires(R& r, const can::Frame& frame, can::Frame& out,
                                std::uint64_t& stamp_ns) {
  { r.tx_mailbox_free() } -> std::same_as<bool>;
  { r.write_tx_mailbox(frame) } -> std::same_as<void>;      // and request transmission
  { r.read_rx_fifo(out, stamp_ns) } -> std::same_as<bool>;  // false: the hardware FIFO is empty
  { r.rx_overrun() } -> std::same_as<bool>;                 // reads and clears FOVR / RF0L
};

template <CanRegisters Registers, std::size_t RxCapacity = 32>
class ControllerCan {
 public:
  static constexpr int kSendRetries = 3;

  explicit ControllerCan(Registers& registers) noexcept : registers_(registers) {}

  can::IoStatus send(const can::Frame& frame) noexcept {
    if (frame.id > can::kMaxStandardId || frame.dlc > can::kMaxDlc) return can::IoStatus::kIoError;
    for (int attempt = 0; attempt < kSendRetries; ++attempt) {
      if (registers_.tx_mailbox_free()) {
        registers_.write_tx_mailbox(frame);
        return can::IoStatus::kOk;
      }
    }
    return can::IoStatus::kBufferFull;
  }

  // Polling form of the RX interrupt, so the skeleton runs without interrupts; a real driver calls
  // on_rx_interrupt() from the ISR and needs the atomic queue described above.
  can::IoStatus receive(can::Received& out, std::int32_t /*timeout_us*/) noexcept {
    on_rx_interrupt();
    return queue_.pop(out) ? can::IoStatus::kOk : can::IoStatus::kTimeout;
  }

  void on_rx_interrupt() noexcept {
    if (registers_.rx_overrun()) {
      can::Received event{};
      event.event = can::BusEvent::kControllerProblem;
      queue_.push(event);
    }
    can::Received item{};
    while (!queue_.full() && registers_.read_rx_fifo(item.frame, item.timestamp_ns))
      queue_.push(item);
  }

 private:
  Registers& registers_;
  can::RingBuffer<can::Received, RxCapacity> queue_{};
};

}  // namespace minorctl::board
