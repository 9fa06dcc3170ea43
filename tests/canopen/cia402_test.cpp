// The CiA 402 drive state machine (every transition of the CiA 402 figure, every other command
// leaves the state alone) and the master's enabling sequence against it.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <utility>
#include <vector>

#include "minorctl/canopen/cia402.hpp"
#include "minorctl/canopen/cia402_drive.hpp"
#include "minorctl/canopen/cia402_master.hpp"

namespace minorctl::canopen {
namespace {

using DS = DriveState;

// Controlwords labelled by hand with the CiA 402 command they carry (bits 7, 3..0).
enum class Cmd { kShutdown, kSwitchOn, kEnable, kDisableVoltage, kQuickStop, kResetEdge };
const std::vector<std::pair<std::uint16_t, Cmd>> kWords = {
    {0x0000, Cmd::kDisableVoltage},
    {0x0001, Cmd::kDisableVoltage},
    {0x0004, Cmd::kDisableVoltage},
    {0x0005, Cmd::kDisableVoltage},
    {0x000D, Cmd::kDisableVoltage},
    {0x0008, Cmd::kDisableVoltage},
    {0x0002, Cmd::kQuickStop},
    {0x0003, Cmd::kQuickStop},
    {0x000A, Cmd::kQuickStop},
    {0x000B, Cmd::kQuickStop},
    {0x0006, Cmd::kShutdown},
    {0x000E, Cmd::kShutdown},
    {0x0106, Cmd::kShutdown},
    {0x0007, Cmd::kSwitchOn},
    {0x0077, Cmd::kSwitchOn},
    {0x000F, Cmd::kEnable},
    {0x001F, Cmd::kEnable},
    {0x010F, Cmd::kEnable},
    // Bit 7 rising (the drive under test has seen bit 7 low before): fault reset, nothing else.
    {0x0080, Cmd::kResetEdge},
    {0x008F, Cmd::kResetEdge},
    {0x0086, Cmd::kResetEdge},
};

struct Edge {
  DS next;
  std::uint8_t transition;
};
// CiA 402-2 state machine, written from the standard's figure and table.
const std::map<std::pair<DS, Cmd>, Edge> kTransitions = {
    {{DS::kSwitchOnDisabled, Cmd::kShutdown}, {DS::kReadyToSwitchOn, 2}},
    {{DS::kReadyToSwitchOn, Cmd::kSwitchOn}, {DS::kSwitchedOn, 3}},
    {{DS::kReadyToSwitchOn, Cmd::kEnable},
     {DS::kOperationEnabled, 4}},  // switch on + enable: 3 then 4
    {{DS::kSwitchedOn, Cmd::kEnable}, {DS::kOperationEnabled, 4}},
    {{DS::kOperationEnabled, Cmd::kSwitchOn}, {DS::kSwitchedOn, 5}},  // disable operation
    {{DS::kSwitchedOn, Cmd::kShutdown}, {DS::kReadyToSwitchOn, 6}},
    {{DS::kReadyToSwitchOn, Cmd::kDisableVoltage}, {DS::kSwitchOnDisabled, 7}},
    {{DS::kReadyToSwitchOn, Cmd::kQuickStop}, {DS::kSwitchOnDisabled, 7}},
    {{DS::kOperationEnabled, Cmd::kShutdown}, {DS::kReadyToSwitchOn, 8}},
    {{DS::kOperationEnabled, Cmd::kDisableVoltage}, {DS::kSwitchOnDisabled, 9}},
    {{DS::kSwitchedOn, Cmd::kDisableVoltage}, {DS::kSwitchOnDisabled, 10}},
    {{DS::kSwitchedOn, Cmd::kQuickStop}, {DS::kSwitchOnDisabled, 10}},
    {{DS::kOperationEnabled, Cmd::kQuickStop}, {DS::kQuickStopActive, 11}},
    {{DS::kQuickStopActive, Cmd::kDisableVoltage}, {DS::kSwitchOnDisabled, 12}},
    {{DS::kFault, Cmd::kResetEdge}, {DS::kSwitchOnDisabled, 15}},
};

const DS kAllStates[] = {
    DS::kNotReadyToSwitchOn, DS::kSwitchOnDisabled, DS::kReadyToSwitchOn,     DS::kSwitchedOn,
    DS::kOperationEnabled,   DS::kQuickStopActive,  DS::kFaultReactionActive, DS::kFault};

// A drive brought into s through legal transitions only (each step checked).
Cia402Drive drive_in(DS s) {
  Cia402Drive d;
  auto cw = [&](std::uint16_t w) { d.on_controlword(w); };
  switch (s) {
    case DS::kNotReadyToSwitchOn: break;
    case DS::kSwitchOnDisabled: d.self_test_complete(); break;
    case DS::kReadyToSwitchOn:
      d.self_test_complete();
      cw(0x06);
      break;
    case DS::kSwitchedOn:
      d.self_test_complete();
      cw(0x06);
      cw(0x07);
      break;
    case DS::kOperationEnabled:
      d.self_test_complete();
      cw(0x06);
      cw(0x07);
      cw(0x0F);
      break;
    case DS::kQuickStopActive:
      d.self_test_complete();
      cw(0x06);
      cw(0x07);
      cw(0x0F);
      cw(0x02);
      break;
    case DS::kFaultReactionActive:
      d.self_test_complete();
      d.fault();
      break;
    case DS::kFault:
      d.self_test_complete();
      d.fault();
      d.fault_reaction_complete();
      break;
  }
  EXPECT_EQ(d.state(), s);
  return d;
}

TEST(Cia402Words, StatuswordPatterns) {
  // FACTS.md / CiA 402 table: (mask, value) per state, with unrelated bits set around them.
  const std::pair<std::uint16_t, DS> cases[] = {
      {0x0000, DS::kNotReadyToSwitchOn},
      {0x0010, DS::kNotReadyToSwitchOn},
      {0x0040, DS::kSwitchOnDisabled},
      {0x0260, DS::kSwitchOnDisabled},
      {0x0021, DS::kReadyToSwitchOn},
      {0x0231, DS::kReadyToSwitchOn},
      {0x0023, DS::kSwitchedOn},
      {0x0633, DS::kSwitchedOn},
      {0x0027, DS::kOperationEnabled},
      {0x0637, DS::kOperationEnabled},
      {0x0007, DS::kQuickStopActive},
      {0x0217, DS::kQuickStopActive},
      {0x000F, DS::kFaultReactionActive},
      {0x002F, DS::kFaultReactionActive},
      {0x0008, DS::kFault},
      {0x0228, DS::kFault},
  };
  for (const auto& [sw, expected] : cases) {
    DS s = DS::kFault;
    ASSERT_EQ(decode_statusword(sw, s), Status::kOk) << std::hex << sw;
    EXPECT_EQ(s, expected) << std::hex << sw;
    EXPECT_EQ(statusword_bits(expected) & 0x6F, statusword_bits(expected));
  }
  for (int b : {0x0001, 0x0003, 0x0041, 0x0048, 0x0061, 0x0025, 0x0004}) {
    const auto bad = static_cast<std::uint16_t>(b);
    DS s = DS::kSwitchedOn;
    EXPECT_EQ(decode_statusword(bad, s), Status::kOutOfRange) << std::hex << bad;
    EXPECT_EQ(s, DS::kSwitchedOn);
  }
}

TEST(Cia402Drive, StatuswordOfEachStateMatchesTheStandard) {
  const std::pair<DS, std::uint16_t> expected[] = {
      {DS::kNotReadyToSwitchOn, 0x00},  {DS::kSwitchOnDisabled, 0x40},
      {DS::kReadyToSwitchOn, 0x21},     {DS::kSwitchedOn, 0x23},
      {DS::kOperationEnabled, 0x27},    {DS::kQuickStopActive, 0x07},
      {DS::kFaultReactionActive, 0x0F}, {DS::kFault, 0x08}};
  for (const auto& [s, sw] : expected) {
    Cia402Drive d = drive_in(s);
    EXPECT_EQ(d.statusword(), sw);
    d.set_flags(statusword::kRemote | statusword::kVoltageEnabled |
                0x006F);  // state bits are not flags
    EXPECT_EQ(d.statusword(), sw | 0x0210);
  }
}

TEST(Cia402Drive, EveryCommandInEveryState) {
  for (DS s : kAllStates) {
    for (const auto& [word, cmd] : kWords) {
      Cia402Drive d = drive_in(s);
      const auto it = kTransitions.find({s, cmd});
      const std::uint8_t t = d.on_controlword(word);
      if (it == kTransitions.end()) {
        EXPECT_EQ(t, 0) << "state " << int(s) << " cw 0x" << std::hex << word;
        EXPECT_EQ(d.state(), s) << "illegal cw 0x" << std::hex << word << " changed state "
                                << std::dec << int(s);
      } else {
        EXPECT_EQ(t, it->second.transition) << "state " << int(s) << " cw 0x" << std::hex << word;
        EXPECT_EQ(d.state(), it->second.next) << "state " << int(s) << " cw 0x" << std::hex << word;
      }
    }
  }
}

TEST(Cia402Drive, EveryControlwordLowByteIsLegalOrIgnored) {
  // Exhaustive over bits 0..7 (and halt): a state changes only along an edge of the figure.
  const std::map<DS, std::vector<DS>> reachable = {
      {DS::kSwitchOnDisabled, {DS::kReadyToSwitchOn}},
      {DS::kReadyToSwitchOn, {DS::kSwitchedOn, DS::kOperationEnabled, DS::kSwitchOnDisabled}},
      {DS::kSwitchedOn, {DS::kOperationEnabled, DS::kReadyToSwitchOn, DS::kSwitchOnDisabled}},
      {DS::kOperationEnabled,
       {DS::kSwitchedOn, DS::kReadyToSwitchOn, DS::kSwitchOnDisabled, DS::kQuickStopActive}},
      {DS::kQuickStopActive, {DS::kSwitchOnDisabled}},
      {DS::kFault, {DS::kSwitchOnDisabled}},
      {DS::kNotReadyToSwitchOn, {}},
      {DS::kFaultReactionActive, {}},
  };
  for (DS s : kAllStates) {
    for (std::uint32_t w = 0; w < 0x200; ++w) {
      Cia402Drive d = drive_in(s);
      d.on_controlword(static_cast<std::uint16_t>(w));
      if (d.state() == s) continue;
      const auto& ok = reachable.at(s);
      EXPECT_NE(std::find(ok.begin(), ok.end(), d.state()), ok.end())
          << "state " << int(s) << " cw 0x" << std::hex << w << " -> " << std::dec
          << int(d.state());
    }
  }
}

TEST(Cia402Drive, InternalEventTransitions) {
  Cia402Drive d;
  EXPECT_EQ(d.state(), DS::kNotReadyToSwitchOn);
  EXPECT_EQ(d.fault_reaction_complete(), 0);
  EXPECT_EQ(d.quick_stop_complete(), 0);
  EXPECT_EQ(d.self_test_complete(), 1);
  EXPECT_EQ(d.state(), DS::kSwitchOnDisabled);
  EXPECT_EQ(d.self_test_complete(), 0);
  // 13 from every state but the fault states; 14; 15.
  for (DS s : kAllStates) {
    Cia402Drive e = drive_in(s);
    const bool faulted = s == DS::kFault || s == DS::kFaultReactionActive;
    EXPECT_EQ(e.fault(), faulted ? 0 : 13) << int(s);
    EXPECT_EQ(e.state(), faulted ? s : DS::kFaultReactionActive);
    EXPECT_FALSE(e.torque_enabled());
  }
  Cia402Drive q = drive_in(DS::kQuickStopActive);
  EXPECT_EQ(q.quick_stop_complete(), 12);
  EXPECT_EQ(q.state(), DS::kSwitchOnDisabled);
  Cia402Drive f = drive_in(DS::kFaultReactionActive);
  EXPECT_EQ(f.on_controlword(0x80), 0);  // no reset during the fault reaction
  EXPECT_EQ(f.fault_reaction_complete(), 14);
  EXPECT_EQ(f.state(), DS::kFault);
  EXPECT_TRUE(drive_in(DS::kOperationEnabled).torque_enabled());
}

TEST(Cia402Drive, FaultResetOnlyOnTheRisingEdgeOfBit7) {
  Cia402Drive d = drive_in(DS::kFault);
  EXPECT_EQ(d.on_controlword(0x0F), 0);
  EXPECT_EQ(d.on_controlword(0x06), 0);
  EXPECT_EQ(d.state(), DS::kFault);
  EXPECT_EQ(d.on_controlword(0x80), 15);
  EXPECT_EQ(d.state(), DS::kSwitchOnDisabled);

  // Bit 7 held high through a new fault: no edge, no reset; then 0 and 1 again resets.
  d.fault();
  d.fault_reaction_complete();
  EXPECT_EQ(d.on_controlword(0x80), 0);
  EXPECT_EQ(d.on_controlword(0x86), 0);
  EXPECT_EQ(d.state(), DS::kFault);
  EXPECT_EQ(d.on_controlword(0x00), 0);
  EXPECT_EQ(d.on_controlword(0x8F), 15);
  EXPECT_EQ(d.state(), DS::kSwitchOnDisabled);
  // While bit 7 stays set, nothing else is acted on.
  EXPECT_EQ(d.on_controlword(0x86), 0);
  EXPECT_EQ(d.state(), DS::kSwitchOnDisabled);
}

// ---- master -------------------------------------------------------------------------------------

constexpr std::uint32_t kCycle_us = 1000;

TEST(Cia402Enabler, WalksShutdownSwitchOnEnableInOrder) {
  Cia402Drive d = drive_in(DS::kSwitchOnDisabled);
  Cia402Enabler m(EnablerConfig{20'000, 1});
  EXPECT_EQ(m.step(d.statusword(), 0), controlword::kDisableVoltage);  // idle: power stage off
  m.start(0);
  std::vector<std::uint16_t> sent;
  std::uint32_t t = 0;
  for (int i = 0; i < 10 && !m.enabled(); ++i) {
    t += kCycle_us;
    const std::uint16_t cw = m.step(d.statusword(), t);
    sent.push_back(cw);
    d.on_controlword(cw);
  }
  EXPECT_EQ(sent, (std::vector<std::uint16_t>{0x06, 0x07, 0x0F, 0x0F}));
  EXPECT_EQ(m.phase(), EnablePhase::kEnabled);
  EXPECT_EQ(d.state(), DS::kOperationEnabled);
  EXPECT_EQ(m.step(d.statusword(), t + kCycle_us), 0x0F);  // holds
  m.stop();
  EXPECT_EQ(m.step(d.statusword(), t + 2 * kCycle_us), 0x00);
  EXPECT_EQ(m.phase(), EnablePhase::kIdle);
}

TEST(Cia402Enabler, ClearsAFaultWithAnEdge) {
  Cia402Drive d = drive_in(DS::kFault);
  Cia402Enabler m(EnablerConfig{20'000, 1});
  m.start(0);
  std::vector<std::uint16_t> sent;
  for (std::uint32_t t = kCycle_us; t < 20 * kCycle_us && !m.enabled(); t += kCycle_us) {
    const std::uint16_t cw = m.step(d.statusword(), t);
    sent.push_back(cw);
    d.on_controlword(cw);
  }
  EXPECT_EQ(sent, (std::vector<std::uint16_t>{0x80, 0x06, 0x07, 0x0F, 0x0F}));
  EXPECT_TRUE(m.enabled());
  EXPECT_EQ(m.fault_resets_used(), 1);
}

TEST(Cia402Enabler, FaultThatStaysIsReportedAfterTheTimeout) {
  Cia402Enabler m(EnablerConfig{10'000, 2});
  const std::uint16_t fault_sw = 0x0008;
  m.start(0);
  std::vector<std::uint16_t> sent;
  std::uint32_t t = 0;
  for (; t <= 9'000; t += kCycle_us) sent.push_back(m.step(fault_sw, t));
  // Two resets, each a fresh 0 -> 1 edge, then the word rests at 0.
  EXPECT_EQ(std::vector<std::uint16_t>(sent.begin(), sent.begin() + 5),
            (std::vector<std::uint16_t>{0x80, 0x00, 0x80, 0x00, 0x00}));
  EXPECT_EQ(m.phase(), EnablePhase::kEnabling);
  EXPECT_EQ(m.step(fault_sw, 10'000), controlword::kDisableVoltage);
  EXPECT_EQ(m.phase(), EnablePhase::kFailed);
  EXPECT_EQ(m.failure(), EnableFailure::kFaultNotCleared);
}

TEST(Cia402Enabler, TimesOutWhenTheDriveDoesNotFollow) {
  Cia402Enabler m(EnablerConfig{5'000, 1});
  m.start(100);
  // The drive stays in ready to switch on although switch on is sent.
  std::uint32_t t = 100;
  for (; t < 100 + 5'000; t += kCycle_us) {
    EXPECT_EQ(m.step(0x0021, t), controlword::kSwitchOn);
    EXPECT_EQ(m.phase(), EnablePhase::kEnabling);
  }
  EXPECT_EQ(m.step(0x0021, 100 + 5'000), controlword::kDisableVoltage);
  EXPECT_EQ(m.phase(), EnablePhase::kFailed);
  EXPECT_EQ(m.failure(), EnableFailure::kTimeout);
  EXPECT_EQ(m.state(), DS::kReadyToSwitchOn);
  // Restart works.
  m.start(t);
  EXPECT_EQ(m.step(0x0021, t + 1), controlword::kSwitchOn);
}

TEST(Cia402Enabler, TimeoutIsWrapSafe) {
  Cia402Enabler m(EnablerConfig{5'000, 1});
  m.start(0xFFFF'F000u);
  EXPECT_EQ(m.step(0x0040, 0xFFFF'F000u), controlword::kShutdown);
  EXPECT_EQ(m.step(0x0040, 0xFFFF'F000u + 4'999u), controlword::kShutdown);  // wrapped, 4.999 ms
  EXPECT_EQ(m.phase(), EnablePhase::kEnabling);
  m.step(0x0040, 0xFFFF'F000u + 5'000u);
  EXPECT_EQ(m.failure(), EnableFailure::kTimeout);
}

TEST(Cia402Enabler, DropOutAfterEnabledIsAFailure) {
  Cia402Drive d = drive_in(DS::kSwitchedOn);
  Cia402Enabler m(EnablerConfig{20'000, 1});
  m.start(0);
  d.on_controlword(m.step(d.statusword(), 1000));
  m.step(d.statusword(), 2000);
  ASSERT_TRUE(m.enabled());
  d.fault();
  EXPECT_EQ(m.step(d.statusword(), 3000), controlword::kDisableVoltage);
  EXPECT_EQ(m.phase(), EnablePhase::kFailed);
  EXPECT_EQ(m.failure(), EnableFailure::kDroppedOut);
  EXPECT_EQ(m.state(), DS::kFaultReactionActive);
}

TEST(Cia402Enabler, QuickStopActiveIsLeftThroughDisableVoltage) {
  Cia402Drive d = drive_in(DS::kQuickStopActive);
  Cia402Enabler m(EnablerConfig{20'000, 1});
  m.start(0);
  std::vector<std::uint16_t> sent;
  for (std::uint32_t t = kCycle_us; t < 10 * kCycle_us && !m.enabled(); t += kCycle_us) {
    sent.push_back(m.step(d.statusword(), t));
    d.on_controlword(sent.back());
  }
  EXPECT_EQ(sent, (std::vector<std::uint16_t>{0x00, 0x06, 0x07, 0x0F, 0x0F}));
}

TEST(Cia402Enabler, UndefinedStatuswordKeepsTheCommandThenFails) {
  Cia402Enabler m(EnablerConfig{3'000, 1});
  m.start(0);
  EXPECT_EQ(m.step(0x0040, 0), controlword::kShutdown);
  EXPECT_EQ(m.step(0x0001, 1000), controlword::kShutdown);  // garbage: keep the last command
  EXPECT_EQ(m.step(0x0001, 3000), controlword::kDisableVoltage);
  EXPECT_EQ(m.failure(), EnableFailure::kBadStatusword);
}

}  // namespace
}  // namespace minorctl::canopen
