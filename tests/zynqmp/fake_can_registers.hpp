#pragma once
// A register-level model of the ZynqMP CAN controller for host tests, written from the register
// description (UG1085 / UG1087 and QEMU's xlnx-zynqmp-can.c) and NOT from the driver: it has its
// own offsets, its own bit positions and its own frame encoding, so a driver bug in a shared
// constant or in the packing shows up as a mismatch instead of cancelling out.
//
// Modelled: SRR reset / CEN and the SR mode bits; BRPR, BTR and MSR writable only in config mode;
// a 64-frame TX FIFO that transmits at once or is held (a stalled bus), SR.TXFLL when full; a
// 64-frame RX FIFO with RXNEMP / RXOK / RXOFLW / RXUFLW; ECR, SR.ESTAT / ERRWRN and ISR.BSOFF set
// by the test; ICR clearing ISR bits (RXNEMP re-asserts while frames remain); AFR / AFMR / AFIR
// acceptance filtering; loopback. Host-only: it uses std::vector and std::deque freely.
#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <utility>
#include <vector>

namespace minorctl::zynqmp::test {

enum class FakeLayout {
  kUg1085,     // the silicon: standard id in bits 31:21, byte 0 in DATA1 bits 31:24
  kQemuModel,  // QEMU's model: the ID word is the SocketCAN can_id, byte 0 in DATA1 bits 7:0
};

// A frame as it is on the bus.
struct BusFrame {
  std::uint32_t id = 0;  // 11 or 29 bits
  bool extended = false;
  bool remote = false;
  std::uint8_t dlc = 0;  // the DLC field, 0..15
  std::array<std::uint8_t, 8> data{};
};

struct Words {
  std::uint32_t id = 0, dlc = 0, data1 = 0, data2 = 0;
};

// The frame encoding, per layout, from the bit tables (not from the driver's pack functions).
inline Words encode(const BusFrame& f, FakeLayout layout) {
  Words w{};
  if (layout == FakeLayout::kUg1085) {
    if (f.extended) {
      const std::uint32_t base_id = (f.id >> 18) & 0x7FF;  // first 11 bits on the wire
      const std::uint32_t ext_id = f.id & 0x3FFFF;         // the 18 that follow
      w.id = (base_id << 21) | (1u << 20) /*SRR*/ | (1u << 19) /*IDE*/ | (ext_id << 1) |
             (f.remote ? 1u : 0u);
    } else {
      w.id = ((f.id & 0x7FF) << 21) | (f.remote ? (1u << 20) : 0u);
    }
  } else {
    w.id = f.extended ? (f.id & 0x1FFFFFFF) | 0x80000000u : (f.id & 0x7FF);
    if (f.remote) w.id |= 0x40000000u;
  }
  w.dlc = std::uint32_t{f.dlc} << 28;
  for (int i = 0; i < 4; ++i) {
    const int shift = layout == FakeLayout::kUg1085 ? 8 * (3 - i) : 8 * i;
    w.data1 |= std::uint32_t{f.data[static_cast<std::size_t>(i)]} << shift;
    w.data2 |= std::uint32_t{f.data[static_cast<std::size_t>(i + 4)]} << shift;
  }
  return w;
}

inline BusFrame decode(const Words& w, FakeLayout layout) {
  BusFrame f{};
  if (layout == FakeLayout::kUg1085) {
    f.extended = ((w.id >> 19) & 1u) != 0;
    if (f.extended) {
      f.id = (((w.id >> 21) & 0x7FF) << 18) | ((w.id >> 1) & 0x3FFFF);
      f.remote = (w.id & 1u) != 0;
    } else {
      f.id = (w.id >> 21) & 0x7FF;
      f.remote = ((w.id >> 20) & 1u) != 0;
    }
  } else {
    f.extended = (w.id & 0x80000000u) != 0;
    f.remote = (w.id & 0x40000000u) != 0;
    f.id = f.extended ? (w.id & 0x1FFFFFFF) : (w.id & 0x7FF);
  }
  f.dlc = static_cast<std::uint8_t>(w.dlc >> 28);
  for (int i = 0; i < 4; ++i) {
    const int shift = layout == FakeLayout::kUg1085 ? 8 * (3 - i) : 8 * i;
    f.data[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(w.data1 >> shift);
    f.data[static_cast<std::size_t>(i + 4)] = static_cast<std::uint8_t>(w.data2 >> shift);
  }
  return f;
}

class FakeCanRegisters {
 public:
  static constexpr std::size_t kFifoFrames = 64;

  // --- what the test sets up ---
  FakeLayout layout = FakeLayout::kUg1085;
  bool hold_tx = false;               // stalled bus: frames stay in the TX FIFO
  bool pop_on_id_read = false;        // QEMU: reading RXFIFO_ID pops; silicon: reading DATA2
  bool config_shows_normal = false;   // QEMU: SR reads CONFIG | NORMAL after a reset
  bool stuck_in_config = false;       // CEN never takes effect
  bool filter_busy = false;           // SR.ACFBSY stays set
  std::optional<std::uint32_t> dead;  // absent core: every read returns this, writes are lost
  int send_one_after_sr_reads = -1;   // with hold_tx: one frame leaves after this many SR reads

  // --- what the test observes ---
  std::vector<std::pair<std::uint32_t, std::uint32_t>> writes;  // (offset, value), in order
  std::vector<std::uint32_t> reads;                             // offsets, in order
  std::vector<Words> sent_words;
  std::vector<BusFrame> sent;  // decoded per layout
  int lost_tx_writes = 0;      // frames written while the TX FIFO was full
  int rejected_writes = 0;     // writes the register refused (mode or UAF/ACFBSY rules)
  int filtered_out = 0;        // frames the acceptance filters dropped
  int dropped_disabled = 0;    // frames from the bus while not in normal mode

  FakeCanRegisters() { reset(); }

  std::uint32_t read(std::uint32_t offset) {
    reads.push_back(offset);
    if (dead) return *dead;
    switch (offset) {
      case 0x00: return cen_ ? 0x2u : 0u;
      case 0x04: return msr_;
      case 0x08: return brpr_;
      case 0x0C: return btr_;
      case 0x10: return ecr_;
      case 0x14: return esr_;
      case 0x18: return read_sr();
      case 0x1C: return isr_;
      case 0x20: return ier_;
      case 0x50:
      case 0x54:
      case 0x58:
      case 0x5C: return read_rx(offset);
      case 0x60: return afr_;
      default: break;
    }
    if (offset >= 0x64 && offset <= 0x80) return filter_regs_[(offset - 0x64) / 4];
    return 0;
  }

  void write(std::uint32_t offset, std::uint32_t value) {
    writes.emplace_back(offset, value);
    if (dead) return;
    switch (offset) {
      case 0x00: write_srr(value); return;
      case 0x04: config_only(msr_, value & 0x7u); return;
      case 0x08: config_only(brpr_, value & 0xFFu); return;
      case 0x0C: config_only(btr_, value & 0x1FFu); return;
      case 0x14: esr_ &= ~value; return;  // write 1 to clear
      case 0x20: ier_ = value & 0x7FFFu; return;
      case 0x24:
        isr_ &= ~value;
        if (!rx_.empty()) isr_ |= kRxnemp;  // a level: stays while frames remain
        return;
      case 0x30: staged_.id = value; return;
      case 0x34: staged_.dlc = value; return;
      case 0x38: staged_.data1 = value; return;
      case 0x3C:
        staged_.data2 = value;
        queue_tx(staged_);
        return;
      case 0x60: afr_ = value & 0xFu; return;
      default: break;
    }
    if (offset >= 0x64 && offset <= 0x80) {
      const std::uint32_t filter = (offset - 0x64) / 8;  // AFMRn, AFIRn pairs
      if ((afr_ & (1u << filter)) != 0 || filter_busy) {
        ++rejected_writes;
        return;
      }
      filter_regs_[(offset - 0x64) / 4] = value;
    }
  }

  // --- the bus side ---
  // A frame arrives from the bus; false if it did not reach the RX FIFO.
  bool inject(const BusFrame& frame) { return arrive(encode(frame, layout), false); }
  bool inject_words(const Words& words) { return arrive(words, false); }

  void release_tx() {
    while (!tx_.empty()) transmit_one();
  }
  std::size_t tx_pending() const { return tx_.size(); }
  std::size_t rx_pending() const { return rx_.size(); }

  // --- error states ---
  void set_error_counters(std::uint8_t tec, std::uint8_t rec) {
    ecr_ = std::uint32_t{tec} | (std::uint32_t{rec} << 8);
  }
  void set_error_warning(bool on) { errwrn_ = on; }
  void set_error_active() { estat_ = 1; }
  void set_error_passive() { estat_ = 3; }
  void enter_bus_off() {
    estat_ = 2;
    isr_ |= kBsoff;
  }

  // --- peeks without side effects ---
  bool enabled() const { return cen_ && !stuck_in_config; }
  std::uint32_t isr() const { return isr_; }
  std::uint32_t brpr() const { return brpr_; }
  std::uint32_t btr() const { return btr_; }
  std::uint32_t msr() const { return msr_; }
  std::uint32_t afr() const { return afr_; }
  std::uint32_t sr_peek() const { return sr_value(); }
  int count_writes(std::uint32_t offset) const {
    int n = 0;
    for (const auto& w : writes) n += w.first == offset ? 1 : 0;
    return n;
  }

 private:
  static constexpr std::uint32_t kTxok = 1u << 1, kTxfllIrq = 1u << 2, kRxok = 1u << 4,
                                 kRxuflw = 1u << 5, kRxoflw = 1u << 6, kRxnemp = 1u << 7,
                                 kBsoff = 1u << 9;

  void reset() {
    cen_ = false;
    msr_ = brpr_ = btr_ = ecr_ = esr_ = ier_ = afr_ = 0;
    isr_ = 0x6000;  // TXFEMP | TXFWMEMP, the reset value
    estat_ = 0;
    errwrn_ = false;
    tx_.clear();
    rx_.clear();
    staged_ = {};
    latched_ = {};
  }

  void write_srr(std::uint32_t value) {
    if ((value & 0x1u) != 0) {  // SRST: everything back to reset, config mode
      reset();
      return;
    }
    const bool was_enabled = enabled();
    cen_ = (value & 0x2u) != 0;
    if (!was_enabled && enabled()) {
      estat_ = 1;  // error active once on the bus
      if (!hold_tx) release_tx();
    } else if (was_enabled && !enabled()) {
      estat_ = 0;  // back in config mode
      errwrn_ = false;
    }
  }

  void config_only(std::uint32_t& reg, std::uint32_t value) {
    if (cen_) {
      ++rejected_writes;
      return;
    }
    reg = value;
  }

  std::uint32_t sr_value() const {
    std::uint32_t s = 0;
    if (!enabled()) {
      s |= 0x1u;                           // CONFIG
      if (config_shows_normal) s |= 0x8u;  // NORMAL as well (QEMU)
    } else if ((msr_ & 0x2u) != 0) {
      s |= 0x2u;  // LBACK
    } else if ((msr_ & 0x1u) != 0) {
      s |= 0x4u;  // SLEEP
    } else if ((msr_ & 0x4u) != 0) {
      s |= 0x1000u;  // SNOOP
    } else {
      s |= 0x8u;  // NORMAL
    }
    if (enabled()) s |= estat_ << 7;
    if (errwrn_) s |= 0x40u;
    if (tx_.size() >= kFifoFrames) s |= 0x400u;  // TXFLL
    if (filter_busy) s |= 0x800u;                // ACFBSY
    return s;
  }

  std::uint32_t read_sr() {
    if (hold_tx && send_one_after_sr_reads >= 0 && !tx_.empty()) {
      if (send_one_after_sr_reads == 0) {
        transmit_one();
        send_one_after_sr_reads = -1;
      } else {
        --send_one_after_sr_reads;
      }
    }
    return sr_value();
  }

  std::uint32_t read_rx(std::uint32_t offset) {
    if (pop_on_id_read) {  // QEMU: the ID read moves the head frame into the four registers
      if (offset == 0x50) {
        if (rx_.empty()) {
          isr_ |= kRxuflw;
          return 0;
        }
        latched_ = rx_.front();
        rx_.pop_front();
      }
      return word_of(latched_, offset);
    }
    if (rx_.empty()) {  // silicon: the head frame is read in place, the DATA2 read pops it
      isr_ |= kRxuflw;
      return 0;
    }
    const std::uint32_t value = word_of(rx_.front(), offset);
    if (offset == 0x5C) rx_.pop_front();
    return value;
  }

  static std::uint32_t word_of(const Words& w, std::uint32_t offset) {
    switch (offset) {
      case 0x50: return w.id;
      case 0x54: return w.dlc;
      case 0x58: return w.data1;
      default: return w.data2;
    }
  }

  void queue_tx(const Words& words) {
    if (tx_.size() >= kFifoFrames) {
      ++lost_tx_writes;
      isr_ |= kTxfllIrq;
      return;
    }
    tx_.push_back(words);
    if (tx_.size() >= kFifoFrames) isr_ |= kTxfllIrq;
    if (enabled() && !hold_tx) release_tx();
  }

  void transmit_one() {
    const Words words = tx_.front();
    tx_.pop_front();
    sent_words.push_back(words);
    sent.push_back(decode(words, layout));
    isr_ |= kTxok;
    if ((msr_ & 0x2u) != 0) arrive(words, true);  // loopback: straight into our own RX FIFO
  }

  bool passes_filters(std::uint32_t id_word) const {
    if (afr_ == 0) return true;
    for (std::uint32_t n = 0; n < 4; ++n) {
      if ((afr_ & (1u << n)) == 0) continue;
      const std::uint32_t mask = filter_regs_[2 * n];
      const std::uint32_t id = filter_regs_[2 * n + 1];
      if ((id_word & mask) == (id & mask)) return true;
    }
    return false;
  }

  bool arrive(const Words& words, bool looped_back) {
    const bool loopback_mode = (msr_ & 0x2u) != 0;
    if (!enabled() || (loopback_mode && !looped_back)) {  // loopback ignores the bus
      ++dropped_disabled;
      return false;
    }
    if (!passes_filters(words.id)) {
      ++filtered_out;
      return false;
    }
    if (rx_.size() >= kFifoFrames) {
      isr_ |= kRxoflw;
      return false;
    }
    rx_.push_back(words);
    isr_ |= kRxok | kRxnemp;
    return true;
  }

  bool cen_ = false;
  std::uint32_t msr_ = 0, brpr_ = 0, btr_ = 0, ecr_ = 0, esr_ = 0, isr_ = 0, ier_ = 0, afr_ = 0;
  std::uint32_t estat_ = 0;
  bool errwrn_ = false;
  std::array<std::uint32_t, 8> filter_regs_{};  // AFMR1, AFIR1, ..., AFMR4, AFIR4
  std::deque<Words> tx_;
  std::deque<Words> rx_;
  Words staged_{};
  Words latched_{};
};

// Advances step_us on every call, so every bounded wait ends; set `now` to jump.
struct FakeClock {
  std::uint64_t now = 1000;
  std::uint64_t step_us = 1;
  std::uint64_t calls = 0;
  std::uint64_t now_us() {
    ++calls;
    now += step_us;
    return now;
  }
};

}  // namespace minorctl::zynqmp::test
