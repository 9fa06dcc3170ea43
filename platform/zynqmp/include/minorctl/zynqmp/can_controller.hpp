#pragma once
// A polled register-level driver for the ZynqMP CAN controller (UG1085 "CAN Controller"), as a
// minorctl::can::Transport. It carries CAN 2.0A data frames only: send() refuses extended ids,
// receive() skips extended and remote frames and counts them.
//
// No interrupts: receive() polls SR/ISR and the RX FIFO until its deadline, send() waits a bounded
// time for room in the TX FIFO. The hardware's 64-frame RX FIFO is the receive queue, so there is
// no second one here; an interrupt-fed variant would add one (see board/board_can.hpp).
// After bus-off the driver takes the controller off the bus (CEN = 0, as Linux's xilinx_can does
// instead of letting the core recover by itself); init() is the restart.
#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>

#include "minorctl/can/frame.hpp"
#include "minorctl/can/transport.hpp"
#include "minorctl/zynqmp/can_registers.hpp"
#include "minorctl/zynqmp/mmio.hpp"

namespace minorctl::zynqmp {

// A free-running microsecond time base (the R5's TTC or the global timer, a test's fake clock).
template <typename C>
concept MicrosecondClock = requires(C& c) {
  { c.now_us() } -> std::same_as<std::uint64_t>;
};

enum class CanStatus : std::uint8_t {
  kOk = 0,
  kBadConfig,          // more than four filters, or a filter id or mask above 0x7FF
  kNoBitTiming,        // no exact prescaler / time quanta split for this clock and bitrate
  kConfigModeTimeout,  // SR never showed configuration mode after the reset: dead or absent core
  kTimingNotAccepted,  // BRPR/BTR did not read back as written
  kFilterBusyTimeout,  // SR.ACFBSY stayed set, the filter registers could not be written
  kEnableTimeout,      // SR never showed normal (or loopback) mode after CEN
};

constexpr const char* to_string(CanStatus s) {
  switch (s) {
    case CanStatus::kOk: return "ok";
    case CanStatus::kBadConfig: return "bad configuration (filters)";
    case CanStatus::kNoBitTiming: return "no exact bit timing for this reference clock and bitrate";
    case CanStatus::kConfigModeTimeout:
      return "no configuration mode after the reset (dead or absent controller)";
    case CanStatus::kTimingNotAccepted: return "bit timing registers did not read back as written";
    case CanStatus::kFilterBusyTimeout: return "acceptance filters stayed busy";
    case CanStatus::kEnableTimeout: return "no normal mode after enabling";
  }
  return "unknown";
}

// Register fields as written: each is the value minus one (UG1085 BRPR, BTR).
struct BitTiming {
  std::uint32_t brp = 0;  // prescaler - 1 (1..256)
  std::uint32_t ts1 = 0;  // tseg1 - 1, tseg1 = propagation + phase 1 (1..16 tq)
  std::uint32_t ts2 = 0;  // tseg2 - 1 (1..8 tq)
  std::uint32_t sjw = 0;  // sjw - 1 (1..4 tq)

  constexpr std::uint32_t brpr_value() const { return brp & brpr::kBrpMask; }
  constexpr std::uint32_t btr_value() const {
    return ((ts1 << btr::kTs1Shift) & btr::kTs1Mask) | ((ts2 << btr::kTs2Shift) & btr::kTs2Mask) |
           ((sjw << btr::kSjwShift) & btr::kSjwMask);
  }
};

// Picks the smallest prescaler (the most time quanta, 8..25 per bit) that divides the reference
// clock into exactly bitrate_bps with a sample point between 75 % and 87.5 % (CiA 301 asks for
// 87.5 %; the latest point not above it is taken). One bit = 1 (sync) + tseg1 + tseg2 tq;
// SJW = min(4, tseg2). kNoBitTiming when no exact split exists.
constexpr CanStatus bit_timing(std::uint32_t ref_clock_hz, std::uint32_t bitrate_bps,
                               BitTiming& out) {
  if (ref_clock_hz == 0 || bitrate_bps == 0 || ref_clock_hz % bitrate_bps != 0) {
    return CanStatus::kNoBitTiming;
  }
  const std::uint32_t clocks_per_bit = ref_clock_hz / bitrate_bps;
  for (std::uint32_t prescaler = 1; prescaler <= 256; ++prescaler) {
    if (clocks_per_bit % prescaler != 0) continue;
    const std::uint32_t tq = clocks_per_bit / prescaler;
    if (tq > 25) continue;
    if (tq < 8) break;                          // a larger prescaler only gives fewer quanta
    std::uint32_t tseg1 = (7u * tq) / 8u - 1u;  // sample point 1 + tseg1 <= 7/8 of the bit
    if (tseg1 > 16u) tseg1 = 16u;
    const std::uint32_t tseg2 = tq - 1u - tseg1;
    if (tseg1 < 1u || tseg2 < 1u || tseg2 > 8u) continue;
    if (4u * (1u + tseg1) < 3u * tq) continue;  // sample point below 75 %
    const std::uint32_t sjw = tseg2 < 4u ? tseg2 : 4u;
    out = BitTiming{prescaler - 1u, tseg1 - 1u, tseg2 - 1u, sjw - 1u};
    return CanStatus::kOk;
  }
  return CanStatus::kNoBitTiming;
}

// Passes standard data frames with (id & id_mask) == (filter id & id_mask).
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t id_mask = can::kMaxStandardId;
};

struct CanConfig {
  // CAN_REF_CLK of this controller (CRL_APB CANx_REF_CTRL). No default on purpose: a wrong clock
  // gives a wrong bitrate silently; 0 makes init() fail with kNoBitTiming.
  std::uint32_t ref_clock_hz = 0;
  std::uint32_t bitrate_bps = 1'000'000;
  WordLayout layout = WordLayout::kUg1085;
  bool loopback = false;  // MSR.LBACK: frames sent are received back, nothing reaches the bus
  std::array<CanFilter, reg::kFilterCount> filters{};
  std::uint8_t filter_count = 0;    // 0: every frame is accepted (AFR = 0)
  std::uint32_t tx_wait_us = 1000;  // longest wait for room in a full TX FIFO
  // Longest wait for a mode change; leaving config mode takes 11 recessive bits (1.1 ms at
  // 10 kbit/s).
  std::uint32_t mode_wait_us = 10'000;
};

struct CanCounters {
  std::uint32_t frames_sent = 0;
  std::uint32_t frames_received = 0;
  std::uint32_t tx_full_waits = 0;   // send() found the TX FIFO full and waited
  std::uint32_t tx_buffer_full = 0;  // ... and gave up (kBufferFull)
  std::uint32_t rx_overflows = 0;    // ISR.RXOFLW seen: frames were lost
  std::uint32_t bus_events = 0;      // items with event != kNone handed out
  std::uint32_t foreign_frames = 0;  // extended or remote frames skipped
};

struct ErrorCounters {
  std::uint8_t tec = 0;  // transmit error counter
  std::uint8_t rec = 0;  // receive error counter
};

template <CanRegisterAccess R, MicrosecondClock Clock>
class CanController {
 public:
  CanController(R& registers, Clock& clock) noexcept : regs_(registers), clock_(clock) {}

  // Reset, bit timing, filters, mode, enable (UG1085 "Programming Model"). On any failure the
  // driver stays closed (send/receive return kNotOpen).
  CanStatus init(const CanConfig& config) noexcept {
    open_ = false;
    bus_off_ = false;
    state_ = reported_state_ = ErrorState::kActive;
    overflow_pending_ = false;
    if (config.filter_count > reg::kFilterCount) return CanStatus::kBadConfig;
    for (std::size_t i = 0; i < config.filter_count; ++i) {
      if (config.filters[i].id > can::kMaxStandardId ||
          config.filters[i].id_mask > can::kMaxStandardId) {
        return CanStatus::kBadConfig;
      }
    }
    BitTiming timing{};
    if (bit_timing(config.ref_clock_hz, config.bitrate_bps, timing) != CanStatus::kOk) {
      return CanStatus::kNoBitTiming;
    }

    regs_.write(reg::kSrr, srr::kSrst);
    if (!wait_for_sr(config.mode_wait_us, [](std::uint32_t s) { return in_config_mode(s); })) {
      return CanStatus::kConfigModeTimeout;
    }
    regs_.write(reg::kBrpr, timing.brpr_value());
    regs_.write(reg::kBtr, timing.btr_value());
    constexpr std::uint32_t kBtrFields = btr::kTs1Mask | btr::kTs2Mask | btr::kSjwMask;
    if ((regs_.read(reg::kBrpr) & brpr::kBrpMask) != timing.brpr_value() ||
        (regs_.read(reg::kBtr) & kBtrFields) != timing.btr_value()) {
      return CanStatus::kTimingNotAccepted;
    }
    regs_.write(reg::kMsr, config.loopback ? msr::kLback : 0u);

    // Filter registers take writes only while their UAF bit is 0 and ACFBSY is clear.
    regs_.write(reg::kAfr, 0u);
    if (config.filter_count > 0) {
      if (!wait_for_sr(config.mode_wait_us,
                       [](std::uint32_t s) { return (s & sr::kAcfbsy) == 0; })) {
        return CanStatus::kFilterBusyTimeout;
      }
      std::uint32_t enable = 0;
      for (std::uint32_t i = 0; i < config.filter_count; ++i) {
        const CanFilter& filter = config.filters[i];
        const FilterWords words = filter_words(filter.id, filter.id_mask, config.layout);
        regs_.write(reg::afmr(i), words.mask);
        regs_.write(reg::afir(i), words.id);
        enable |= 1u << i;
      }
      regs_.write(reg::kAfr, enable);
    }

    regs_.write(reg::kIer, 0u);  // polled driver: the interrupt line stays quiet
    regs_.write(reg::kIcr, irq::kAll);
    regs_.write(reg::kSrr, srr::kCen);
    const std::uint32_t mode = config.loopback ? sr::kLback : sr::kNormal;
    if (!wait_for_sr(config.mode_wait_us, [mode](std::uint32_t s) {
          return (s & sr::kReservedMask) == 0 && (s & sr::kModeMask) == mode;
        })) {
      return CanStatus::kEnableTimeout;
    }
    layout_ = config.layout;
    tx_wait_us_ = config.tx_wait_us;
    open_ = true;
    return CanStatus::kOk;
  }

  // Queues one standard data frame. kIoError: id > 0x7FF or dlc > 8 (nothing written);
  // kBufferFull: the TX FIFO stayed full for tx_wait_us; kNotOpen: not initialised or bus-off.
  can::IoStatus send(const can::Frame& frame) noexcept {
    if (!open_) return can::IoStatus::kNotOpen;
    if (frame.id > can::kMaxStandardId || frame.dlc > can::kMaxDlc) return can::IoStatus::kIoError;
    update_status();
    if (!open_) return can::IoStatus::kNotOpen;
    if (!wait_for_tx_room()) return can::IoStatus::kBufferFull;
    const FrameWords words = pack(frame, layout_);
    // In this order: writing DATA2 queues the frame.
    regs_.write(reg::kTxFifoId, words.id);
    regs_.write(reg::kTxFifoDlc, words.dlc);
    regs_.write(reg::kTxFifoData1, words.data1);
    regs_.write(reg::kTxFifoData2, words.data2);
    ++counters_.frames_sent;
    return can::IoStatus::kOk;
  }

  // Waits at most timeout_us (0 or negative: one poll) for a bus event or a data frame. Events come
  // first, each once per transition: bus-off, error passive, error warning, then RX overflow
  // (kControllerProblem). After bus-off the pending events are handed out, then kNotOpen.
  can::IoStatus receive(can::Received& out, std::int32_t timeout_us) noexcept {
    if (!open_ && !event_pending()) return can::IoStatus::kNotOpen;
    const std::uint64_t wait_us = timeout_us > 0 ? static_cast<std::uint64_t>(timeout_us) : 0u;
    const std::uint64_t deadline = clock_.now_us() + wait_us;
    while (true) {
      if (open_) update_status();
      if (take_event(out)) return can::IoStatus::kOk;
      if (!open_) return can::IoStatus::kNotOpen;
      if (read_frame(out)) return can::IoStatus::kOk;
      if (clock_.now_us() >= deadline) return can::IoStatus::kTimeout;
    }
  }

  ErrorCounters error_counters() noexcept {
    const std::uint32_t ecr_value = regs_.read(reg::kEcr);
    return {static_cast<std::uint8_t>((ecr_value & ecr::kTecMask) >> ecr::kTecShift),
            static_cast<std::uint8_t>((ecr_value & ecr::kRecMask) >> ecr::kRecShift)};
  }
  const CanCounters& counters() const noexcept { return counters_; }
  bool is_open() const noexcept { return open_; }
  bool bus_off() const noexcept { return bus_off_; }  // until the next init()

 private:
  enum class ErrorState : std::uint8_t { kActive, kWarning, kPassive, kBusOff };

  // Config mode: CONFIG set, no other mode but NORMAL (QEMU's model shows CONFIG | NORMAL after a
  // reset), reserved bits 0, so an absent core reading 0 or 0xFFFFFFFF does not pass.
  static constexpr bool in_config_mode(std::uint32_t s) {
    return (s & sr::kReservedMask) == 0 && (s & sr::kConfig) != 0 &&
           (s & (sr::kLback | sr::kSleep | sr::kSnoop)) == 0;
  }

  template <typename Predicate>
  bool wait_for_sr(std::uint32_t wait_us, Predicate done) noexcept {
    const std::uint64_t deadline = clock_.now_us() + wait_us;
    while (true) {
      if (done(regs_.read(reg::kSr))) return true;
      if (clock_.now_us() >= deadline) return false;
    }
  }

  bool wait_for_tx_room() noexcept {
    if ((regs_.read(reg::kSr) & sr::kTxfll) == 0) return true;
    ++counters_.tx_full_waits;
    if (wait_for_sr(tx_wait_us_, [](std::uint32_t s) { return (s & sr::kTxfll) == 0; }))
      return true;
    ++counters_.tx_buffer_full;
    return false;
  }

  // Samples ISR and SR into the error state and the overflow flag; takes the core off the bus on
  // bus-off.
  void update_status() noexcept {
    const std::uint32_t isr_value = regs_.read(reg::kIsr);
    const std::uint32_t sr_value = regs_.read(reg::kSr);
    if ((isr_value & irq::kRxoflw) != 0) {
      regs_.write(reg::kIcr, irq::kRxoflw);
      ++counters_.rx_overflows;
      overflow_pending_ = true;
    }
    const std::uint32_t estat = sr::estat(sr_value);
    if ((isr_value & irq::kBsoff) != 0 || estat == sr::kEstatBusOff) {
      state_ = ErrorState::kBusOff;
      regs_.write(reg::kIcr, irq::kBsoff);
      regs_.write(reg::kSrr, 0u);  // CEN = 0: configuration mode, off the bus
      bus_off_ = true;
      open_ = false;
    } else if (estat == sr::kEstatErrorPassive) {
      state_ = ErrorState::kPassive;
    } else if ((sr_value & sr::kErrwrn) != 0) {
      state_ = ErrorState::kWarning;
    } else {
      state_ = ErrorState::kActive;  // QEMU's model leaves ESTAT at 00 while running
    }
  }

  bool event_pending() const noexcept { return state_ != reported_state_ || overflow_pending_; }

  bool take_event(can::Received& out) noexcept {
    if (state_ != reported_state_) {
      reported_state_ = state_;
      switch (state_) {
        case ErrorState::kBusOff: return emit(out, can::BusEvent::kBusOff);
        case ErrorState::kPassive: return emit(out, can::BusEvent::kErrorPassive);
        case ErrorState::kWarning: return emit(out, can::BusEvent::kErrorWarning);
        case ErrorState::kActive: break;  // back to error active: nothing to report
      }
    }
    if (overflow_pending_) {
      overflow_pending_ = false;
      return emit(out, can::BusEvent::kControllerProblem);
    }
    return false;
  }

  bool emit(can::Received& out, can::BusEvent event) noexcept {
    out = can::Received{};
    out.event = event;
    out.timestamp_ns = now_ns();
    ++counters_.bus_events;
    return true;
  }

  // Pops frames until a standard data frame turns up; at most one FIFO's worth per call, so a
  // stream of foreign frames cannot hold the caller past its deadline by much.
  bool read_frame(can::Received& out) noexcept {
    for (std::uint32_t n = 0; n < kFifoFrames; ++n) {
      if ((regs_.read(reg::kIsr) & irq::kRxnemp) == 0) return false;
      // All four words in order: QEMU pops on the ID read, the silicon on the DATA2 read.
      FrameWords words{};
      words.id = regs_.read(reg::kRxFifoId);
      words.dlc = regs_.read(reg::kRxFifoDlc);
      words.data1 = regs_.read(reg::kRxFifoData1);
      words.data2 = regs_.read(reg::kRxFifoData2);
      regs_.write(reg::kIcr, irq::kRxnemp);  // re-asserts while frames remain
      can::Frame frame{};
      if (unpack(words, layout_, frame)) {
        out = can::Received{};
        out.frame = frame;
        out.timestamp_ns = now_ns();
        ++counters_.frames_received;
        return true;
      }
      ++counters_.foreign_frames;
    }
    return false;
  }

  std::uint64_t now_ns() noexcept { return clock_.now_us() * 1000u; }

  R& regs_;
  Clock& clock_;
  WordLayout layout_ = WordLayout::kUg1085;
  std::uint32_t tx_wait_us_ = 0;
  bool open_ = false;
  bool bus_off_ = false;
  ErrorState state_ = ErrorState::kActive;
  ErrorState reported_state_ = ErrorState::kActive;
  bool overflow_pending_ = false;
  CanCounters counters_{};
};

namespace detail {
struct ClockArchetype {
  std::uint64_t now_us();
};
}  // namespace detail

static_assert(can::Transport<CanController<Mmio, detail::ClockArchetype>>);

}  // namespace minorctl::zynqmp
