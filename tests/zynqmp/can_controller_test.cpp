// The ZynqMP CAN driver (platform/zynqmp/include/minorctl/zynqmp/can_controller.hpp) against a
// register model written from UG1085 (fake_can_registers.hpp), in both word layouts. Golden
// register words are derived by hand from UG1085's bit positions; the bit timing is checked by
// recomputing the bitrate and by a brute-force search.
#include "minorctl/zynqmp/can_controller.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <utility>
#include <vector>

#include "minorctl/zynqmp/can_registers.hpp"
#include "minorctl/zynqmp/mmio.hpp"
#include "zynqmp/fake_can_registers.hpp"

namespace minorctl::zynqmp {
namespace {

using test::BusFrame;
using test::FakeCanRegisters;
using test::FakeClock;
using test::FakeLayout;
using test::Words;
using Controller = CanController<FakeCanRegisters, FakeClock>;

static_assert(can::Transport<CanController<Mmio, FakeClock>>);
static_assert(can::Transport<Controller>);
static_assert(CanRegisterAccess<FakeCanRegisters>);

// ---------------------------------------------------------------------------------------------
// Bit timing

struct Timing {
  std::uint32_t prescaler, tseg1, tseg2, sjw;
};
Timing quanta(const BitTiming& t) { return {t.brp + 1, t.ts1 + 1, t.ts2 + 1, t.sjw + 1}; }

// The constraints of the brief and of UG1085, checked from the register fields alone.
void expect_valid(std::uint32_t ref_hz, std::uint32_t bitrate_bps, const BitTiming& t) {
  const Timing q = quanta(t);
  const std::uint32_t tq_per_bit = 1 + q.tseg1 + q.tseg2;
  EXPECT_LE(t.brp, 255u);
  EXPECT_LE(t.ts1, 15u);
  EXPECT_LE(t.ts2, 7u);
  EXPECT_LE(t.sjw, 3u);
  EXPECT_LE(q.sjw, q.tseg2);
  EXPECT_GE(tq_per_bit, 8u);
  EXPECT_LE(tq_per_bit, 25u);
  // Bitrate recomputed: ref / (prescaler * tq per bit), exact.
  EXPECT_EQ(ref_hz % (q.prescaler * tq_per_bit), 0u)
      << ref_hz << " Hz, " << bitrate_bps << " bit/s";
  EXPECT_EQ(ref_hz / (q.prescaler * tq_per_bit), bitrate_bps) << ref_hz << " Hz";
  const double sample_point = static_cast<double>(1 + q.tseg1) / tq_per_bit;
  EXPECT_GE(sample_point, 0.75) << ref_hz << " Hz, " << bitrate_bps << " bit/s";
  EXPECT_LE(sample_point, 0.875) << ref_hz << " Hz, " << bitrate_bps << " bit/s";
}

// 100 MHz: the CAN_REF_CLK the ZCU102 preset configures (IOPLL 1500 MHz / 15); 80 MHz another
// common PS setting; 24 MHz QEMU's default ext_clk_freq for this model.
TEST(CanBitTiming, HitsCommonBitratesExactlyWithSamplePointInRange) {
  for (std::uint32_t ref_hz : {100'000'000u, 80'000'000u, 24'000'000u}) {
    for (std::uint32_t bitrate : {1'000'000u, 500'000u, 250'000u}) {
      BitTiming t{};
      ASSERT_EQ(bit_timing(ref_hz, bitrate, t), CanStatus::kOk) << ref_hz << " Hz, " << bitrate;
      expect_valid(ref_hz, bitrate, t);
    }
  }
}

// By hand, 100 MHz / 1 Mbit/s = 100 clocks per bit. Prescaler 4 gives 25 tq, but tseg1 <= 16 then
// forces tseg2 = 8 and a 68 % sample point; prescaler 5 gives 20 tq: tseg1 = 7*20/8 - 1 = 16,
// tseg2 = 3, sample point 17/20 = 85 %, sjw = 3. Fields: BRPR = 4, BTR = 15 | 2 << 4 | 2 << 7 = 0x12F.
TEST(CanBitTiming, HandDerivedSettingFor100MHz1Mbit) {
  BitTiming t{};
  ASSERT_EQ(bit_timing(100'000'000, 1'000'000, t), CanStatus::kOk);
  EXPECT_EQ(t.brpr_value(), 4u);
  EXPECT_EQ(t.btr_value(), 0x12Fu);
}

// Independent: does any (prescaler, tseg1, tseg2) meet the constraints? Also the smallest such
// prescaler, which the driver claims to pick.
bool brute_force(std::uint32_t ref_hz, std::uint32_t bitrate, std::uint32_t& smallest_prescaler) {
  for (std::uint32_t p = 1; p <= 256; ++p) {
    for (std::uint32_t t1 = 1; t1 <= 16; ++t1) {
      for (std::uint32_t t2 = 1; t2 <= 8; ++t2) {
        const std::uint64_t tq = 1 + t1 + t2;
        if (tq < 8 || tq > 25) continue;
        if (std::uint64_t{p} * tq * bitrate != ref_hz) continue;
        if (4 * (1 + t1) < 3 * tq || 8 * (1 + t1) > 7 * tq) continue;
        smallest_prescaler = p;
        return true;
      }
    }
  }
  return false;
}

TEST(CanBitTiming, AgreesWithBruteForceOnWhenASolutionExists) {
  int solved = 0, unsolved = 0;
  for (std::uint32_t ref_hz :
       {7'000'000u, 8'000'000u, 10'000'000u, 16'000'000u, 20'000'000u, 24'000'000u, 33'333'333u,
        40'000'000u, 48'000'000u, 50'000'000u, 80'000'000u, 100'000'000u}) {
    for (std::uint32_t bitrate : {10'000u, 20'000u, 50'000u, 83'333u, 100'000u, 125'000u, 250'000u,
                                  333'333u, 500'000u, 800'000u, 1'000'000u}) {
      std::uint32_t prescaler = 0;
      const bool exists = brute_force(ref_hz, bitrate, prescaler);
      BitTiming t{};
      const CanStatus status = bit_timing(ref_hz, bitrate, t);
      ASSERT_EQ(status == CanStatus::kOk, exists) << ref_hz << " Hz, " << bitrate << " bit/s";
      if (exists) {
        expect_valid(ref_hz, bitrate, t);
        EXPECT_EQ(t.brp + 1, prescaler) << ref_hz << " Hz, " << bitrate << " bit/s";
        ++solved;
      } else {
        ++unsolved;
      }
    }
  }
  EXPECT_GT(solved, 50);  // the grid exercises both outcomes
  EXPECT_GT(unsolved, 10);
}

TEST(CanBitTiming, RefusesImpossibleRequestsAndLeavesTheOutputAlone) {
  const BitTiming sentinel{1, 2, 3, 0};
  for (auto [ref_hz, bitrate] :
       {std::pair{7'000'000u, 1'000'000u},    // 7 tq per bit at most
        std::pair{100'000'001u, 1'000'000u},  // not a whole number of clocks
        std::pair{100'000'000u, 0u}, std::pair{0u, 500'000u}}) {
    BitTiming t = sentinel;
    EXPECT_EQ(bit_timing(ref_hz, bitrate, t), CanStatus::kNoBitTiming)
        << ref_hz << " Hz, " << bitrate;
    EXPECT_EQ(t.btr_value(), sentinel.btr_value());
    EXPECT_EQ(t.brp, sentinel.brp);
  }
}

// ---------------------------------------------------------------------------------------------
// Word layouts (pure functions)

constexpr can::Frame make_frame(std::uint32_t id, std::uint8_t dlc, std::uint8_t first_byte = 1) {
  can::Frame f{};
  f.id = id;
  f.dlc = dlc;
  for (std::uint8_t i = 0; i < can::kMaxDlc; ++i)
    f.data[i] = static_cast<std::uint8_t>(first_byte + i);
  return f;
}

// dlc 3 with bytes AA BB CC; bytes 3..7 hold junk that is not part of the frame and goes out as 0.
constexpr can::Frame short_frame() {
  can::Frame f{};
  f.id = 0x10;
  f.dlc = 3;
  f.data = {0xAA, 0xBB, 0xCC, 0xEE, 0xEE, 0xEE, 0xEE, 0xEE};
  return f;
}

// UG1085: id 0x123 in IDH 31:21 -> 0x123 << 21 = 0x12300000 << 1 = 0x24600000 (SRR, IDE, IDL,
// RTR 0); dlc 8 in 31:28 -> 0x80000000; DB0..DB3 = 01 02 03 04 from bit 31 down -> 0x01020304,
// DB4..DB7 -> 0x05060708. id 0x7FF -> 0x7FF << 21 = 0xFFE00000.
// QEMU model: ID word = can_id = 0x00000123; byte 0 in bits 7:0 -> DATA1 0x04030201, DATA2 0x08070605.
TEST(CanWordLayout, Ug1085GoldenWords) {
  constexpr FrameWords w = pack(make_frame(0x123, 8), WordLayout::kUg1085);
  static_assert(w.id == 0x24600000u && w.dlc == 0x80000000u);
  static_assert(w.data1 == 0x01020304u && w.data2 == 0x05060708u);
  EXPECT_EQ(pack(make_frame(0x7FF, 0), WordLayout::kUg1085).id, 0xFFE00000u);
  EXPECT_EQ(pack(make_frame(0x001, 1), WordLayout::kUg1085).id, 0x00200000u);
  const FrameWords short_words = pack(short_frame(), WordLayout::kUg1085);
  EXPECT_EQ(short_words.dlc, 0x30000000u);
  EXPECT_EQ(short_words.data1, 0xAABBCC00u);
  EXPECT_EQ(short_words.data2, 0u);
}

TEST(CanWordLayout, Qemu72ModelGoldenWords) {
  constexpr FrameWords w = pack(make_frame(0x123, 8), WordLayout::kQemu72Model);
  static_assert(w.id == 0x00000123u && w.dlc == 0x80000000u);
  static_assert(w.data1 == 0x04030201u && w.data2 == 0x08070605u);
  EXPECT_EQ(pack(make_frame(0x7FF, 0), WordLayout::kQemu72Model).id, 0x7FFu);
  const FrameWords short_words = pack(short_frame(), WordLayout::kQemu72Model);
  EXPECT_EQ(short_words.data1, 0x00CCBBAAu);
  EXPECT_EQ(short_words.data2, 0u);
}

TEST(CanWordLayout, UnpackRefusesExtendedRemoteAndClampsDlc) {
  can::Frame out = make_frame(0x42, 2);
  // UG1085: IDE (bit 19) set = extended; SRR/RTR (bit 20) of a standard frame = remote.
  EXPECT_FALSE(unpack({0x24600000u | (1u << 19), 0, 0, 0}, WordLayout::kUg1085, out));
  EXPECT_FALSE(unpack({0x24600000u | (1u << 20), 0, 0, 0}, WordLayout::kUg1085, out));
  // QEMU: the SocketCAN flags EFF (bit 31), RTR (bit 30), ERR (bit 29).
  EXPECT_FALSE(unpack({0x80000123u, 0, 0, 0}, WordLayout::kQemu72Model, out));
  EXPECT_FALSE(unpack({0x40000123u, 0, 0, 0}, WordLayout::kQemu72Model, out));
  EXPECT_FALSE(unpack({0x20000123u, 0, 0, 0}, WordLayout::kQemu72Model, out));
  EXPECT_EQ(out, make_frame(0x42, 2));  // untouched
  // DLC field 15 means 8 bytes in CAN 2.0.
  ASSERT_TRUE(
      unpack({0x24600000u, 0xF0000000u, 0x01020304u, 0x05060708u}, WordLayout::kUg1085, out));
  EXPECT_EQ(out, make_frame(0x123, 8));
}

FakeLayout fake_layout(WordLayout layout) {
  return layout == WordLayout::kUg1085 ? FakeLayout::kUg1085 : FakeLayout::kQemuModel;
}

BusFrame to_bus(const can::Frame& f) {
  BusFrame b{};
  b.id = f.id;
  b.dlc = f.dlc;
  for (std::uint8_t i = 0; i < f.dlc; ++i) b.data[i] = f.data[i];
  return b;
}

// Every standard id and dlc: the driver's words equal the fake's independent encoding, and unpack
// inverts pack.
TEST(CanWordLayout, AllIdsAndDlcsMatchTheIndependentEncoding) {
  for (WordLayout layout : {WordLayout::kUg1085, WordLayout::kQemu72Model}) {
    for (std::uint32_t id = 0; id <= can::kMaxStandardId; ++id) {
      for (std::uint8_t dlc = 0; dlc <= can::kMaxDlc; ++dlc) {
        const can::Frame f = make_frame(id, dlc, static_cast<std::uint8_t>(id * 7u + dlc));
        const FrameWords w = pack(f, layout);
        const Words expected = test::encode(to_bus(f), fake_layout(layout));
        ASSERT_EQ(w.id, expected.id) << id;
        ASSERT_EQ(w.dlc, expected.dlc) << id;
        ASSERT_EQ(w.data1, expected.data1) << id << " dlc " << int{dlc};
        ASSERT_EQ(w.data2, expected.data2) << id << " dlc " << int{dlc};
        can::Frame back{};
        ASSERT_TRUE(unpack(w, layout, back));
        ASSERT_EQ(back, f);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The controller against the register model

CanConfig config_for(WordLayout layout) {
  CanConfig c{};
  c.ref_clock_hz = 100'000'000;
  c.bitrate_bps = 1'000'000;
  c.layout = layout;
  return c;
}

bool is_tx_word(std::uint32_t offset) { return offset >= 0x30 && offset <= 0x3C; }
int tx_word_writes(const FakeCanRegisters& regs) {
  int n = 0;
  for (const auto& w : regs.writes) n += is_tx_word(w.first) ? 1 : 0;
  return n;
}

TEST(CanController, NotOpenBeforeInit) {
  FakeCanRegisters regs;
  FakeClock clock;
  Controller can(regs, clock);
  can::Received rx{};
  EXPECT_EQ(can.send(make_frame(0x10, 1)), can::IoStatus::kNotOpen);
  EXPECT_EQ(can.receive(rx, 100), can::IoStatus::kNotOpen);
  EXPECT_TRUE(regs.writes.empty());
}

TEST(CanController, InitFailsOnADeadControllerWithinTheWait) {
  for (std::uint32_t dead : {0xFFFFFFFFu, 0u}) {
    FakeCanRegisters regs;
    regs.dead = dead;
    FakeClock clock;
    clock.step_us = 5;
    Controller can(regs, clock);
    CanConfig config = config_for(WordLayout::kUg1085);
    config.mode_wait_us = 2000;
    const std::uint64_t start = clock.now;
    EXPECT_EQ(can.init(config), CanStatus::kConfigModeTimeout) << std::hex << dead;
    EXPECT_GE(clock.now - start, 2000u);
    EXPECT_LE(clock.now - start, 2000u + 3 * clock.step_us);
    EXPECT_FALSE(can.is_open());
    EXPECT_EQ(can.send(make_frame(0x10, 1)), can::IoStatus::kNotOpen);
  }
}

TEST(CanController, InitFailsWhenTheCoreNeverLeavesConfigMode) {
  FakeCanRegisters regs;
  regs.stuck_in_config = true;
  FakeClock clock;
  Controller can(regs, clock);
  EXPECT_EQ(can.init(config_for(WordLayout::kUg1085)), CanStatus::kEnableTimeout);
  can::Received rx{};
  EXPECT_EQ(can.receive(rx, 0), can::IoStatus::kNotOpen);
}

TEST(CanController, InitAcceptsQemusConfigNormalStatus) {
  FakeCanRegisters regs;
  regs.config_shows_normal = true;  // QEMU: SR = CONFIG | NORMAL after SRST
  FakeClock clock;
  Controller can(regs, clock);
  EXPECT_EQ(can.init(config_for(WordLayout::kQemu72Model)), CanStatus::kOk);
}

TEST(CanController, InitRefusesBadConfigBeforeTouchingTheCore) {
  FakeCanRegisters regs;
  FakeClock clock;
  Controller can(regs, clock);
  CanConfig config = config_for(WordLayout::kUg1085);
  config.filter_count = 5;
  EXPECT_EQ(can.init(config), CanStatus::kBadConfig);
  config.filter_count = 1;
  config.filters[0] = {0x800, 0x7FF};
  EXPECT_EQ(can.init(config), CanStatus::kBadConfig);
  config = config_for(WordLayout::kUg1085);
  config.ref_clock_hz = 0;  // the default: no clock given
  EXPECT_EQ(can.init(config), CanStatus::kNoBitTiming);
  EXPECT_TRUE(regs.writes.empty());
}

TEST(CanController, InitReportsAStuckAcceptanceFilter) {
  FakeCanRegisters regs;
  regs.filter_busy = true;
  FakeClock clock;
  Controller can(regs, clock);
  CanConfig config = config_for(WordLayout::kUg1085);
  config.filter_count = 1;
  EXPECT_EQ(can.init(config), CanStatus::kFilterBusyTimeout);
  EXPECT_EQ(regs.rejected_writes, 0);  // it never wrote a filter register while busy
}

class CanControllerLayout : public ::testing::TestWithParam<WordLayout> {
 protected:
  void SetUp() override {
    regs.layout = fake_layout(GetParam());
    regs.pop_on_id_read = GetParam() == WordLayout::kQemu72Model;  // each with its own RX semantics
  }
  CanStatus open(CanConfig config) { return can.init(config); }
  CanStatus open() { return can.init(config_for(GetParam())); }

  FakeCanRegisters regs;
  FakeClock clock;
  Controller can{regs, clock};
  can::Received rx{};
};

INSTANTIATE_TEST_SUITE_P(Layouts, CanControllerLayout,
                         ::testing::Values(WordLayout::kUg1085, WordLayout::kQemu72Model),
                         [](const auto& param_info) {
                           return param_info.param == WordLayout::kUg1085 ? "Ug1085"
                                                                          : "Qemu72Model";
                         });

TEST_P(CanControllerLayout, InitResetsProgramsTimingAndEnables) {
  ASSERT_EQ(open(), CanStatus::kOk);
  EXPECT_TRUE(regs.enabled());
  EXPECT_EQ(regs.sr_peek() & 0x1Fu, 0x8u);  // NORMAL only
  EXPECT_EQ(regs.brpr(), 4u);               // the hand-derived 100 MHz / 1 Mbit/s setting
  EXPECT_EQ(regs.btr(), 0x12Fu);
  EXPECT_EQ(regs.afr(), 0u);
  EXPECT_EQ(regs.msr(), 0u);
  EXPECT_EQ(regs.rejected_writes, 0);
  ASSERT_FALSE(regs.writes.empty());
  EXPECT_EQ(regs.writes.front(),
            (std::pair<std::uint32_t, std::uint32_t>{0x00, 0x1}));  // SRST first
  EXPECT_EQ(regs.writes.back(), (std::pair<std::uint32_t, std::uint32_t>{0x00, 0x2}));  // CEN last
}

// The golden words of CanWordLayout, now through the write sequence: ID, DLC, DATA1, DATA2.
TEST_P(CanControllerLayout, SendWritesTheGoldenWordsInOrder) {
  ASSERT_EQ(open(), CanStatus::kOk);
  regs.writes.clear();
  ASSERT_EQ(can.send(make_frame(0x123, 8)), can::IoStatus::kOk);
  const bool hw = GetParam() == WordLayout::kUg1085;
  const std::vector<std::pair<std::uint32_t, std::uint32_t>> expected{
      {0x30, hw ? 0x24600000u : 0x00000123u},
      {0x34, 0x80000000u},
      {0x38, hw ? 0x01020304u : 0x04030201u},
      {0x3C, hw ? 0x05060708u : 0x08070605u}};
  std::vector<std::pair<std::uint32_t, std::uint32_t>> tx_writes;
  for (const auto& w : regs.writes) {
    if (is_tx_word(w.first)) tx_writes.push_back(w);
  }
  EXPECT_EQ(tx_writes, expected);
  ASSERT_EQ(regs.sent.size(), 1u);
  EXPECT_EQ(regs.sent[0].id, 0x123u);
  EXPECT_FALSE(regs.sent[0].extended);
  EXPECT_FALSE(regs.sent[0].remote);
}

TEST_P(CanControllerLayout, SendsEveryDlcAsTheFakeDecodesIt) {
  ASSERT_EQ(open(), CanStatus::kOk);
  std::vector<can::Frame> frames;
  for (std::uint32_t id : {0x000u, 0x001u, 0x123u, 0x400u, 0x555u, 0x7FFu}) {
    for (std::uint8_t dlc = 0; dlc <= 8; ++dlc) {
      frames.push_back(make_frame(id, dlc, static_cast<std::uint8_t>(0xF0 + dlc)));
    }
  }
  for (const can::Frame& f : frames) ASSERT_EQ(can.send(f), can::IoStatus::kOk);
  ASSERT_EQ(regs.sent.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const BusFrame& b = regs.sent[i];
    EXPECT_EQ(b.id, frames[i].id);
    EXPECT_EQ(b.dlc, frames[i].dlc);
    EXPECT_FALSE(b.extended || b.remote);
    for (std::uint8_t k = 0; k < 8; ++k) {
      EXPECT_EQ(b.data[k], k < frames[i].dlc ? frames[i].data[k] : 0u)
          << "frame " << i << " byte " << int{k};
    }
  }
  EXPECT_EQ(can.counters().frames_sent, frames.size());
}

TEST_P(CanControllerLayout, ReceivesEveryDlcWithAClockTimestamp) {
  ASSERT_EQ(open(), CanStatus::kOk);
  for (std::uint8_t dlc = 0; dlc <= 8; ++dlc) {
    const can::Frame f = make_frame(0x700u + dlc, dlc, static_cast<std::uint8_t>(0x30 + dlc));
    ASSERT_TRUE(regs.inject(to_bus(f)));
    const std::uint64_t before_ns = clock.now * 1000;
    ASSERT_EQ(can.receive(rx, 0), can::IoStatus::kOk);
    EXPECT_EQ(rx.event, can::BusEvent::kNone);
    EXPECT_EQ(rx.frame, f);
    EXPECT_GT(rx.timestamp_ns, before_ns);
    EXPECT_LE(rx.timestamp_ns, clock.now * 1000);
  }
  EXPECT_EQ(regs.rx_pending(), 0u);
  EXPECT_EQ(regs.isr() & (1u << 5), 0u);  // never read an empty FIFO (RXUFLW)
  EXPECT_EQ(can.counters().frames_received, 9u);
}

TEST_P(CanControllerLayout, ReadsAllFourRxWordsInOrderThenClearsRxnemp) {
  ASSERT_EQ(open(), CanStatus::kOk);
  ASSERT_TRUE(regs.inject(to_bus(make_frame(0x55, 2))));
  regs.reads.clear();
  regs.writes.clear();
  ASSERT_EQ(can.receive(rx, 0), can::IoStatus::kOk);
  std::vector<std::uint32_t> rx_reads;
  for (std::uint32_t offset : regs.reads) {
    if (offset >= 0x50 && offset <= 0x5C) rx_reads.push_back(offset);
  }
  EXPECT_EQ(rx_reads, (std::vector<std::uint32_t>{0x50, 0x54, 0x58, 0x5C}));
  ASSERT_FALSE(regs.writes.empty());
  EXPECT_EQ(regs.writes.back(), (std::pair<std::uint32_t, std::uint32_t>{0x24, 1u << 7}));
  EXPECT_EQ(regs.isr() & (1u << 7), 0u);  // RXNEMP gone: the FIFO is empty
}

TEST_P(CanControllerLayout, RejectsInvalidFramesWithoutTouchingTheFifo) {
  ASSERT_EQ(open(), CanStatus::kOk);
  EXPECT_EQ(can.send(make_frame(0x800, 1)), can::IoStatus::kIoError);  // extended ids not carried
  can::Frame long_frame = make_frame(0x10, 8);
  long_frame.dlc = 9;
  EXPECT_EQ(can.send(long_frame), can::IoStatus::kIoError);
  EXPECT_EQ(tx_word_writes(regs), 0);
  EXPECT_TRUE(regs.sent.empty());
  EXPECT_EQ(can.counters().frames_sent, 0u);
}

TEST_P(CanControllerLayout, FullTxFifoGivesBufferFullAfterABoundedWait) {
  CanConfig config = config_for(GetParam());
  config.tx_wait_us = 1000;
  ASSERT_EQ(open(config), CanStatus::kOk);
  regs.hold_tx = true;  // stalled bus
  clock.step_us = 7;
  for (std::uint32_t i = 0; i < 64; ++i)
    ASSERT_EQ(can.send(make_frame(i, 1)), can::IoStatus::kOk) << i;
  EXPECT_EQ(regs.tx_pending(), 64u);
  const int words_before = tx_word_writes(regs);
  const std::uint64_t start = clock.now;
  EXPECT_EQ(can.send(make_frame(0x64, 1)), can::IoStatus::kBufferFull);
  EXPECT_GE(clock.now - start, 1000u);                      // it did wait ...
  EXPECT_LE(clock.now - start, 1000u + 3 * clock.step_us);  // ... and no longer than asked
  EXPECT_EQ(tx_word_writes(regs), words_before);            // nothing written to the full FIFO
  EXPECT_EQ(regs.lost_tx_writes, 0);
  EXPECT_EQ(can.counters().tx_full_waits, 1u);
  EXPECT_EQ(can.counters().tx_buffer_full, 1u);
  regs.release_tx();
  ASSERT_EQ(regs.sent.size(), 64u);
  for (std::uint32_t i = 0; i < 64; ++i) EXPECT_EQ(regs.sent[i].id, i);
  EXPECT_EQ(can.send(make_frame(0x64, 1)), can::IoStatus::kOk);
}

TEST_P(CanControllerLayout, WaitsForRoomWhenTheFifoDrainsInTime) {
  ASSERT_EQ(open(), CanStatus::kOk);
  regs.hold_tx = true;
  for (std::uint32_t i = 0; i < 64; ++i) ASSERT_EQ(can.send(make_frame(i, 0)), can::IoStatus::kOk);
  regs.send_one_after_sr_reads = 5;  // one frame leaves while send() polls
  EXPECT_EQ(can.send(make_frame(0x99, 0)), can::IoStatus::kOk);
  EXPECT_EQ(regs.lost_tx_writes, 0);
  EXPECT_EQ(regs.tx_pending(), 64u);
  EXPECT_EQ(can.counters().tx_full_waits, 1u);
  EXPECT_EQ(can.counters().tx_buffer_full, 0u);
}

TEST_P(CanControllerLayout, ReceiveTimeoutIsHonoured) {
  ASSERT_EQ(open(), CanStatus::kOk);
  clock.step_us = 3;
  const std::uint64_t start = clock.now;
  EXPECT_EQ(can.receive(rx, 500), can::IoStatus::kTimeout);
  EXPECT_GE(clock.now - start, 500u);
  EXPECT_LE(clock.now - start, 500u + 3 * clock.step_us);
  for (std::int32_t timeout : {0, -5}) {  // one poll
    const std::uint64_t calls = clock.calls;
    EXPECT_EQ(can.receive(rx, timeout), can::IoStatus::kTimeout);
    EXPECT_LE(clock.calls - calls, 2u);
  }
}

TEST_P(CanControllerLayout, RxOverflowIsReportedOnce) {
  ASSERT_EQ(open(), CanStatus::kOk);
  for (std::uint32_t i = 0; i < 64; ++i) ASSERT_TRUE(regs.inject(to_bus(make_frame(i, 1))));
  EXPECT_FALSE(regs.inject(to_bus(make_frame(0x40, 1))));  // the 65th overflows
  ASSERT_EQ(can.receive(rx, 0), can::IoStatus::kOk);
  EXPECT_EQ(rx.event, can::BusEvent::kControllerProblem);  // the loss before what is queued
  for (std::uint32_t i = 0; i < 64; ++i) {
    ASSERT_EQ(can.receive(rx, 0), can::IoStatus::kOk) << i;
    EXPECT_EQ(rx.event, can::BusEvent::kNone);
    EXPECT_EQ(rx.frame.id, i);
  }
  EXPECT_EQ(can.receive(rx, 10), can::IoStatus::kTimeout);
  EXPECT_EQ(can.counters().rx_overflows, 1u);
  EXPECT_EQ(can.counters().bus_events, 1u);
}

TEST_P(CanControllerLayout, ErrorStatesAreReportedOncePerTransition) {
  ASSERT_EQ(open(), CanStatus::kOk);
  auto next_event = [&] {
    rx = {};
    return can.receive(rx, 0) == can::IoStatus::kOk ? rx.event
                                                    : can::BusEvent::kOther;  // kOther: nothing
  };
  EXPECT_EQ(next_event(), can::BusEvent::kOther);
  regs.set_error_warning(true);
  EXPECT_EQ(next_event(), can::BusEvent::kErrorWarning);
  EXPECT_EQ(next_event(), can::BusEvent::kOther);
  regs.set_error_passive();
  EXPECT_EQ(next_event(), can::BusEvent::kErrorPassive);
  EXPECT_EQ(next_event(), can::BusEvent::kOther);
  regs.set_error_active();  // ERRWRN still set: back to warning
  EXPECT_EQ(next_event(), can::BusEvent::kErrorWarning);
  regs.set_error_warning(false);  // fully error active: nothing to report
  EXPECT_EQ(next_event(), can::BusEvent::kOther);
  regs.set_error_warning(true);
  EXPECT_EQ(next_event(), can::BusEvent::kErrorWarning);
  EXPECT_EQ(can.counters().bus_events, 4u);
  EXPECT_EQ(can.send(make_frame(0x1, 0)), can::IoStatus::kOk);  // warning and passive still send
}

TEST_P(CanControllerLayout, BusOffIsReportedOnceAndTakesTheCoreOffTheBus) {
  ASSERT_EQ(open(), CanStatus::kOk);
  regs.enter_bus_off();
  ASSERT_EQ(can.receive(rx, 0), can::IoStatus::kOk);
  EXPECT_EQ(rx.event, can::BusEvent::kBusOff);
  EXPECT_EQ(can.receive(rx, 0), can::IoStatus::kNotOpen);
  const int words_before = tx_word_writes(regs);
  EXPECT_EQ(can.send(make_frame(0x10, 1)), can::IoStatus::kNotOpen);
  EXPECT_EQ(tx_word_writes(regs), words_before);
  EXPECT_FALSE(regs.enabled());           // CEN cleared
  EXPECT_EQ(regs.isr() & (1u << 9), 0u);  // BSOFF cleared
  EXPECT_TRUE(can.bus_off());
  ASSERT_EQ(open(), CanStatus::kOk);  // init() is the restart
  EXPECT_FALSE(can.bus_off());
  EXPECT_EQ(can.send(make_frame(0x10, 1)), can::IoStatus::kOk);
}

TEST_P(CanControllerLayout, BusOffSeenBySendIsStillReportedByReceive) {
  ASSERT_EQ(open(), CanStatus::kOk);
  regs.enter_bus_off();
  EXPECT_EQ(can.send(make_frame(0x10, 1)), can::IoStatus::kNotOpen);
  EXPECT_EQ(tx_word_writes(regs), 0);
  ASSERT_EQ(can.receive(rx, 0), can::IoStatus::kOk);
  EXPECT_EQ(rx.event, can::BusEvent::kBusOff);
  EXPECT_EQ(can.receive(rx, 0), can::IoStatus::kNotOpen);
}

TEST_P(CanControllerLayout, EventsComeBeforeFramesInPriorityOrder) {
  ASSERT_EQ(open(), CanStatus::kOk);
  for (std::uint32_t i = 0; i < 65; ++i)
    regs.inject(to_bus(make_frame(i, 1)));  // the 65th overflows
  regs.set_error_warning(true);
  regs.set_error_passive();  // passive outranks the warning
  ASSERT_EQ(can.receive(rx, 0), can::IoStatus::kOk);
  EXPECT_EQ(rx.event, can::BusEvent::kErrorPassive);
  ASSERT_EQ(can.receive(rx, 0), can::IoStatus::kOk);
  EXPECT_EQ(rx.event, can::BusEvent::kControllerProblem);
  ASSERT_EQ(can.receive(rx, 0), can::IoStatus::kOk);
  EXPECT_EQ(rx.event, can::BusEvent::kNone);
  EXPECT_EQ(rx.frame.id, 0u);
  // Bus-off with an overflow pending: bus-off first, the overflow still delivered, then closed.
  // One frame was read, so one more fits; the next overflows again.
  EXPECT_TRUE(regs.inject(to_bus(make_frame(0x7, 1))));
  EXPECT_FALSE(regs.inject(to_bus(make_frame(0x8, 1))));
  regs.enter_bus_off();
  ASSERT_EQ(can.receive(rx, 0), can::IoStatus::kOk);
  EXPECT_EQ(rx.event, can::BusEvent::kBusOff);
  ASSERT_EQ(can.receive(rx, 0), can::IoStatus::kOk);
  EXPECT_EQ(rx.event, can::BusEvent::kControllerProblem);
  EXPECT_EQ(can.receive(rx, 0), can::IoStatus::kNotOpen);
}

TEST_P(CanControllerLayout, AcceptanceFilterPassesOnlyMatchingIds) {
  CanConfig config = config_for(GetParam());
  config.filter_count = 2;
  config.filters[0] = {0x100, 0x7F0};  // 0x100..0x10F
  config.filters[1] = {0x555, 0x7FF};  // exactly 0x555
  ASSERT_EQ(open(config), CanStatus::kOk);
  EXPECT_EQ(regs.afr(), 0x3u);
  EXPECT_EQ(regs.rejected_writes, 0);
  int passed = 0;
  for (std::uint32_t id = 0; id <= can::kMaxStandardId; ++id) {
    const bool expected = (id & 0x7F0u) == 0x100u || id == 0x555u;
    const bool stored = regs.inject(to_bus(make_frame(id, 1)));
    ASSERT_EQ(stored, expected) << std::hex << id;
    if (!expected) continue;
    ASSERT_EQ(can.receive(rx, 0), can::IoStatus::kOk);
    EXPECT_EQ(rx.frame.id, id);
    ++passed;
  }
  EXPECT_EQ(passed, 17);
  // Extended and remote frames whose id bits would match are kept out by the IDE/RTR mask bits.
  BusFrame ext{};
  ext.extended = true;
  ext.id = GetParam() == WordLayout::kUg1085 ? (0x100u << 18) : 0x100u;
  EXPECT_FALSE(regs.inject(ext));
  BusFrame remote{};
  remote.id = 0x555;
  remote.remote = true;
  EXPECT_FALSE(regs.inject(remote));
}

TEST_P(CanControllerLayout, LoopbackRoundTrip) {
  CanConfig config = config_for(GetParam());
  config.loopback = true;
  ASSERT_EQ(open(config), CanStatus::kOk);
  EXPECT_EQ(regs.sr_peek() & 0x1Fu, 0x2u);  // LBACK only
  for (std::uint8_t dlc = 0; dlc <= 8; ++dlc) {
    const can::Frame f = make_frame(0x300u + dlc, dlc, static_cast<std::uint8_t>(dlc * 16));
    ASSERT_EQ(can.send(f), can::IoStatus::kOk);
    ASSERT_EQ(can.receive(rx, 100), can::IoStatus::kOk);
    EXPECT_EQ(rx.event, can::BusEvent::kNone);
    EXPECT_EQ(rx.frame, f);
  }
}

TEST_P(CanControllerLayout, SkipsAndCountsExtendedAndRemoteFrames) {
  ASSERT_EQ(open(), CanStatus::kOk);
  BusFrame ext{};
  ext.extended = true;
  ext.id = 0x1ABCDEF;
  ext.dlc = 2;
  BusFrame remote{};
  remote.id = 0x123;
  remote.remote = true;
  BusFrame ext_remote = ext;
  ext_remote.remote = true;
  ASSERT_TRUE(regs.inject(ext));
  ASSERT_TRUE(regs.inject(to_bus(make_frame(0x11, 2))));
  ASSERT_TRUE(regs.inject(remote));
  ASSERT_TRUE(regs.inject(ext_remote));
  ASSERT_TRUE(regs.inject(to_bus(make_frame(0x22, 3))));
  ASSERT_EQ(can.receive(rx, 0), can::IoStatus::kOk);
  EXPECT_EQ(rx.frame, make_frame(0x11, 2));
  ASSERT_EQ(can.receive(rx, 0), can::IoStatus::kOk);  // one poll skips both foreign frames
  EXPECT_EQ(rx.frame, make_frame(0x22, 3));
  EXPECT_EQ(can.receive(rx, 0), can::IoStatus::kTimeout);
  EXPECT_EQ(can.counters().foreign_frames, 3u);
  EXPECT_EQ(can.counters().frames_received, 2u);
}

TEST_P(CanControllerLayout, ErrorCountersComeFromEcr) {
  ASSERT_EQ(open(), CanStatus::kOk);
  regs.set_error_counters(97, 130);
  const ErrorCounters e = can.error_counters();
  EXPECT_EQ(e.tec, 97u);
  EXPECT_EQ(e.rec, 130u);
}

}  // namespace
}  // namespace minorctl::zynqmp
