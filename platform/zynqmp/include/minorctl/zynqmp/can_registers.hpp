#pragma once
// The ZynqMP CAN controller's registers (UG1085 "CAN Controller", register reference UG1087) and
// the layout of its four-word frame (ID, DLC, DATA1, DATA2), in one place.
//
// Two word layouts exist, because QEMU's model (hw/net/can/xlnx-zynqmp-can.c, checked in 7.2 and
// in current upstream) departs from UG1085 on the bus side (reported as Xilinx/qemu issue #74):
//  - kUg1085 (the silicon): ID word IDH 31:21, SRR/RTR 20, IDE 19, IDL 18:1, RTR 0;
//    DATA1 = DB0 31:24 .. DB3 7:0, DATA2 = DB4 31:24 .. DB7 7:0.
//  - kQemu72Model: the TX ID word goes out as the raw SocketCAN can_id (0x123 sends id 0x123,
//    bit 31 EFF, bit 30 RTR) and data byte 0 is DATA1 bits 7:0 (byte 3 bits 31:24; DATA2 the
//    same for bytes 4..7); received frames come back in the same form, and the acceptance filters
//    compare against that raw can_id. The DLC word (DLC 31:28) is the same in both.
#include <cstdint>

#include "minorctl/can/frame.hpp"

namespace minorctl::zynqmp {

inline constexpr std::uintptr_t kCan0Base = 0xFF060000u;
inline constexpr std::uintptr_t kCan1Base = 0xFF070000u;

// Depth of the TX FIFO and of the RX FIFO in frames (four words each).
inline constexpr std::uint32_t kFifoFrames = 64u;

namespace reg {
inline constexpr std::uint32_t kSrr = 0x00;   // software reset
inline constexpr std::uint32_t kMsr = 0x04;   // mode select
inline constexpr std::uint32_t kBrpr = 0x08;  // baud rate prescaler
inline constexpr std::uint32_t kBtr = 0x0C;   // bit timing
inline constexpr std::uint32_t kEcr = 0x10;   // error counters
inline constexpr std::uint32_t kEsr = 0x14;   // error status (write 1 to clear)
inline constexpr std::uint32_t kSr = 0x18;    // status
inline constexpr std::uint32_t kIsr = 0x1C;   // interrupt status
inline constexpr std::uint32_t kIer = 0x20;   // interrupt enable
inline constexpr std::uint32_t kIcr = 0x24;   // interrupt clear
inline constexpr std::uint32_t kTcr = 0x28;   // timestamp control
inline constexpr std::uint32_t kWir = 0x2C;   // FIFO watermarks
inline constexpr std::uint32_t kTxFifoId = 0x30;
inline constexpr std::uint32_t kTxFifoDlc = 0x34;
inline constexpr std::uint32_t kTxFifoData1 = 0x38;
inline constexpr std::uint32_t kTxFifoData2 = 0x3C;  // writing it queues the frame
inline constexpr std::uint32_t kTxHpbId = 0x40;      // high-priority buffer (unused here)
inline constexpr std::uint32_t kTxHpbDlc = 0x44;
inline constexpr std::uint32_t kTxHpbData1 = 0x48;
inline constexpr std::uint32_t kTxHpbData2 = 0x4C;
inline constexpr std::uint32_t kRxFifoId = 0x50;
inline constexpr std::uint32_t kRxFifoDlc = 0x54;
inline constexpr std::uint32_t kRxFifoData1 = 0x58;
inline constexpr std::uint32_t kRxFifoData2 = 0x5C;
inline constexpr std::uint32_t kAfr = 0x60;  // acceptance filter enables UAF1..4
// Mask and id registers of filter n (0..3) are interleaved: AFMR1 0x64, AFIR1 0x68, AFMR2 0x6C...
constexpr std::uint32_t afmr(std::uint32_t n) { return 0x64u + 8u * n; }
constexpr std::uint32_t afir(std::uint32_t n) { return 0x68u + 8u * n; }
inline constexpr std::uint32_t kFilterCount = 4u;
}  // namespace reg

namespace srr {
inline constexpr std::uint32_t kSrst = 1u << 0;
inline constexpr std::uint32_t kCen = 1u << 1;
}  // namespace srr

namespace msr {
inline constexpr std::uint32_t kSleep = 1u << 0;
inline constexpr std::uint32_t kLback = 1u << 1;
inline constexpr std::uint32_t kSnoop = 1u << 2;
}  // namespace msr

namespace brpr {
inline constexpr std::uint32_t kBrpMask = 0xFFu;  // prescaler - 1
}  // namespace brpr

namespace btr {
inline constexpr std::uint32_t kTs1Shift = 0, kTs1Mask = 0xFu << kTs1Shift;  // tseg1 - 1
inline constexpr std::uint32_t kTs2Shift = 4, kTs2Mask = 0x7u << kTs2Shift;  // tseg2 - 1
inline constexpr std::uint32_t kSjwShift = 7, kSjwMask = 0x3u << kSjwShift;  // sjw - 1
}  // namespace btr

namespace ecr {
inline constexpr std::uint32_t kTecShift = 0, kTecMask = 0xFFu << kTecShift;
inline constexpr std::uint32_t kRecShift = 8, kRecMask = 0xFFu << kRecShift;
}  // namespace ecr

namespace esr {
inline constexpr std::uint32_t kCrcer = 1u << 0;
inline constexpr std::uint32_t kFmer = 1u << 1;
inline constexpr std::uint32_t kSter = 1u << 2;
inline constexpr std::uint32_t kBerr = 1u << 3;
inline constexpr std::uint32_t kAcker = 1u << 4;
}  // namespace esr

namespace sr {
inline constexpr std::uint32_t kConfig = 1u << 0;
inline constexpr std::uint32_t kLback = 1u << 1;
inline constexpr std::uint32_t kSleep = 1u << 2;
inline constexpr std::uint32_t kNormal = 1u << 3;
inline constexpr std::uint32_t kBidle = 1u << 4;
inline constexpr std::uint32_t kBbsy = 1u << 5;
inline constexpr std::uint32_t kErrwrn = 1u << 6;
inline constexpr std::uint32_t kEstatShift = 7, kEstatMask = 0x3u << kEstatShift;
inline constexpr std::uint32_t kEstatConfig = 0u, kEstatErrorActive = 1u, kEstatBusOff = 2u,
                               kEstatErrorPassive = 3u;
inline constexpr std::uint32_t kTxbfll = 1u << 9;
inline constexpr std::uint32_t kTxfll = 1u << 10;
inline constexpr std::uint32_t kAcfbsy = 1u << 11;
inline constexpr std::uint32_t kSnoop = 1u << 12;
inline constexpr std::uint32_t kModeMask = kConfig | kLback | kSleep | kNormal | kSnoop;
inline constexpr std::uint32_t kReservedMask = ~((1u << 13) - 1u);  // bits 31:13 read 0
constexpr std::uint32_t estat(std::uint32_t sr_value) {
  return (sr_value & kEstatMask) >> kEstatShift;
}
}  // namespace sr

// ISR, IER and ICR share these bit positions.
namespace irq {
inline constexpr std::uint32_t kArblst = 1u << 0;
inline constexpr std::uint32_t kTxok = 1u << 1;
inline constexpr std::uint32_t kTxfll = 1u << 2;
inline constexpr std::uint32_t kTxbfll = 1u << 3;
inline constexpr std::uint32_t kRxok = 1u << 4;
inline constexpr std::uint32_t kRxuflw = 1u << 5;
inline constexpr std::uint32_t kRxoflw = 1u << 6;
inline constexpr std::uint32_t kRxnemp = 1u << 7;
inline constexpr std::uint32_t kError = 1u << 8;
inline constexpr std::uint32_t kBsoff = 1u << 9;
inline constexpr std::uint32_t kSlp = 1u << 10;
inline constexpr std::uint32_t kWkup = 1u << 11;
inline constexpr std::uint32_t kRxfwmfll = 1u << 12;
inline constexpr std::uint32_t kTxfwmemp = 1u << 13;
inline constexpr std::uint32_t kTxfemp = 1u << 14;
inline constexpr std::uint32_t kAll = (1u << 15) - 1u;
}  // namespace irq

// The ID word in UG1085 form (also the AFMR/AFIR layout).
namespace id_word {
inline constexpr std::uint32_t kIdhShift = 21, kIdhMask = 0x7FFu << kIdhShift;  // standard id
inline constexpr std::uint32_t kSrrRtr = 1u
                                         << 20;  // RTR of a standard frame, SRR of an extended one
inline constexpr std::uint32_t kIde = 1u << 19;  // extended frame
inline constexpr std::uint32_t kIdlShift = 1, kIdlMask = 0x3FFFFu << kIdlShift;
inline constexpr std::uint32_t kRtr = 1u << 0;  // RTR of an extended frame
}  // namespace id_word

// The raw SocketCAN can_id flags that QEMU's model carries in the ID word.
namespace qemu_id {
inline constexpr std::uint32_t kEff = 1u << 31;
inline constexpr std::uint32_t kRtr = 1u << 30;
inline constexpr std::uint32_t kErr = 1u << 29;
}  // namespace qemu_id

namespace dlc_word {
inline constexpr std::uint32_t kDlcShift = 28, kDlcMask = 0xFu << kDlcShift;
inline constexpr std::uint32_t kRxTimestampMask = 0xFFFFu;  // RX only; the driver ignores it
}  // namespace dlc_word

enum class WordLayout : std::uint8_t {
  kUg1085 = 0,   // the silicon (UG1085); the default
  kQemu72Model,  // QEMU's model, see the header comment; for QEMU images only
};

// One frame as the controller holds it: the four FIFO words in access order.
struct FrameWords {
  std::uint32_t id = 0;
  std::uint32_t dlc = 0;
  std::uint32_t data1 = 0;
  std::uint32_t data2 = 0;
};

namespace detail {
// Four bytes into a word, byte 0 in the most significant position (UG1085) or the least (QEMU).
constexpr std::uint32_t pack4(const std::uint8_t* b, WordLayout layout) {
  if (layout == WordLayout::kUg1085) {
    return (std::uint32_t{b[0]} << 24) | (std::uint32_t{b[1]} << 16) | (std::uint32_t{b[2]} << 8) |
           std::uint32_t{b[3]};
  }
  return (std::uint32_t{b[3]} << 24) | (std::uint32_t{b[2]} << 16) | (std::uint32_t{b[1]} << 8) |
         std::uint32_t{b[0]};
}
constexpr void unpack4(std::uint32_t word, WordLayout layout, std::uint8_t* b) {
  for (std::uint32_t i = 0; i < 4; ++i) {
    const std::uint32_t shift = layout == WordLayout::kUg1085 ? 24u - 8u * i : 8u * i;
    b[i] = static_cast<std::uint8_t>((word >> shift) & 0xFFu);
  }
}
}  // namespace detail

// ID word of a standard data frame; id must be <= 0x7FF (the caller checks).
constexpr std::uint32_t pack_standard_id(std::uint32_t id, WordLayout layout) {
  return layout == WordLayout::kUg1085 ? (id << id_word::kIdhShift) & id_word::kIdhMask
                                       : id & can::kMaxStandardId;
}

// False: the word is not a standard data frame (extended, remote or, in QEMU, an error frame).
constexpr bool unpack_standard_id(std::uint32_t word, WordLayout layout, std::uint32_t& id) {
  if (layout == WordLayout::kUg1085) {
    if ((word & (id_word::kIde | id_word::kSrrRtr)) != 0) return false;
    id = (word & id_word::kIdhMask) >> id_word::kIdhShift;
    return true;
  }
  if ((word & ~can::kMaxStandardId) != 0) return false;  // EFF/RTR/ERR flags or bits above 10
  id = word;
  return true;
}

// Bytes past dlc are written as zero, so the words depend only on what the frame says.
constexpr FrameWords pack(const can::Frame& frame, WordLayout layout) {
  std::uint8_t bytes[can::kMaxDlc] = {};
  for (std::uint8_t i = 0; i < frame.dlc && i < can::kMaxDlc; ++i) bytes[i] = frame.data[i];
  FrameWords w{};
  w.id = pack_standard_id(frame.id, layout);
  w.dlc = (std::uint32_t{frame.dlc} << dlc_word::kDlcShift) & dlc_word::kDlcMask;
  w.data1 = detail::pack4(bytes, layout);
  w.data2 = detail::pack4(bytes + 4, layout);
  return w;
}

// False (out untouched): not a standard data frame. A DLC field of 9..15 means 8 bytes (CAN 2.0).
constexpr bool unpack(const FrameWords& w, WordLayout layout, can::Frame& out) {
  std::uint32_t id = 0;
  if (!unpack_standard_id(w.id, layout, id)) return false;
  const std::uint32_t dlc_field = (w.dlc & dlc_word::kDlcMask) >> dlc_word::kDlcShift;
  std::uint8_t bytes[can::kMaxDlc] = {};
  detail::unpack4(w.data1, layout, bytes);
  detail::unpack4(w.data2, layout, bytes + 4);
  can::Frame f{};
  f.id = id;
  f.dlc = static_cast<std::uint8_t>(dlc_field > can::kMaxDlc ? can::kMaxDlc : dlc_field);
  for (std::uint8_t i = 0; i < f.dlc; ++i) f.data[i] = bytes[i];
  out = f;
  return true;
}

// AFMR/AFIR words of a filter that passes standard data frames whose (id & id_mask) matches
// (filter_id & id_mask); both 11-bit. The IDE and RTR bits are in the mask, so extended and remote
// frames never pass.
struct FilterWords {
  std::uint32_t mask = 0;  // AFMR
  std::uint32_t id = 0;    // AFIR
};
constexpr FilterWords filter_words(std::uint32_t filter_id, std::uint32_t id_mask,
                                   WordLayout layout) {
  if (layout == WordLayout::kUg1085) {
    return {pack_standard_id(id_mask, layout) | id_word::kIde | id_word::kSrrRtr,
            pack_standard_id(filter_id, layout)};
  }
  return {(id_mask & can::kMaxStandardId) | qemu_id::kEff | qemu_id::kRtr,
          filter_id & can::kMaxStandardId};
}

}  // namespace minorctl::zynqmp
