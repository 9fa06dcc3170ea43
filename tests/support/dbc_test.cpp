// The DBC reader itself, on hand-made DBC lines and frames whose expected values are worked out
// by hand from the bit numbering cantools documents (cantools docs, "Signal layout": Intel counts
// up from the lsb, Motorola down from the msb with the sawtooth numbering).
#include "support/dbc.hpp"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

namespace minorctl::test::dbc {
namespace {

can::Frame frame(std::uint32_t id, std::vector<std::uint8_t> bytes) {
  can::Frame f{};
  f.id = id;
  f.dlc = static_cast<std::uint8_t>(bytes.size());
  for (std::size_t i = 0; i < bytes.size() && i < can::kMaxDlc; ++i) f.data[i] = bytes[i];
  return f;
}

// The MIT-mode command layout (big endian, 16/12-bit fields) as a plain Motorola test case.
const char* const kMotorola =
    "BU_: Host Motor\n"
    "BO_ 1 Cmd: 8 Host\n"
    " SG_ P : 7|16@0+ (1,0) [0|65535] \"\" Motor\n"
    " SG_ V : 23|12@0+ (1,0) [0|4095] \"\" Motor\n"
    " SG_ Kp : 27|12@0+ (1,0) [0|4095] \"\" Motor\n"
    " SG_ Signed12 : 47|12@0- (0.5,10) [-1014|1033.5] \"Nm\" Motor,Host\n"
    " SG_ Low4 : 51|4@0+ (1,0) [0|15] \"\" Motor\n";

TEST(DbcParser, ReadsAMotorolaSignalMsbFirstAcrossBytes) {
  const Database db = parse(kMotorola);
  const Message& m = message(db, "Cmd");
  // P = bytes 0..1 big endian; V = byte 2 and the high nibble of byte 3; Kp = the low nibble of
  // byte 3 and byte 4 (the MIT packing [p 15:8][p 7:0][v 11:4][v 3:0|kp 11:8][kp 7:0]).
  const can::Frame f = frame(1, {0x12, 0x34, 0xAB, 0xCD, 0xEF, 0x80, 0x0F, 0x00});
  EXPECT_EQ(raw(f, signal(m, "P")), 0x1234);
  EXPECT_EQ(raw(f, signal(m, "V")), 0xABC);
  EXPECT_EQ(raw(f, signal(m, "Kp")), 0xDEF);
  EXPECT_EQ(bit_positions(signal(m, "V")),
            (std::vector<int>{23, 22, 21, 20, 19, 18, 17, 16, 31, 30, 29, 28}));
  EXPECT_TRUE(layout_errors(m).empty());
}

TEST(DbcParser, SignExtendsAndScalesAMotorolaSignal) {
  const Database db = parse(kMotorola);
  const Signal& s = signal(message(db, "Cmd"), "Signed12");
  EXPECT_TRUE(s.is_signed);
  EXPECT_EQ(s.byte_order, ByteOrder::kMotorola);
  EXPECT_EQ(s.unit, "Nm");
  EXPECT_EQ(s.receivers, (std::vector<std::string>{"Motor", "Host"}));
  EXPECT_EQ(s.min, -1014.0);
  EXPECT_EQ(s.max, 1033.5);
  // Bits 47..40 are byte 5, then bits 55..52 the high nibble of byte 6: 0x800 = -2048.
  const can::Frame f = frame(1, {0, 0, 0, 0, 0, 0x80, 0x0F, 0});
  EXPECT_EQ(raw_bits(f, s), 0x800u);
  EXPECT_EQ(raw(f, s), -2048);
  EXPECT_EQ(physical(f, s), -2048 * 0.5 + 10);
  EXPECT_EQ(raw(f, signal(message(db, "Cmd"), "Low4")), 0xF);  // the low nibble of byte 6
}

TEST(DbcParser, ReadsAnIntelSignalAtAnOddOffset) {
  const Database db = parse(
      "BO_ 2 Odd: 3 Host\n"
      " SG_ A : 4|12@1+ (1,0) [0|4095] \"\" Motor\n"
      " SG_ B : 16|8@1- (2,-1) [0|0] \"\" Motor\n");
  const Message& m = message(db, "Odd");
  // A: the high nibble of byte 0 is its low nibble, byte 1 its high byte.
  const can::Frame f = frame(2, {0xC5, 0xAB, 0xFE});
  EXPECT_EQ(raw(f, signal(m, "A")), 0xABC);
  EXPECT_EQ(raw(f, signal(m, "B")), -2);
  EXPECT_EQ(physical(f, signal(m, "B")), -5.0);
  EXPECT_EQ(covered_bits(m), 20);
}

TEST(DbcParser, ReadsAFloatSignalOnlyWhenSigValtypeSaysSo) {
  const std::string body =
      "BO_ 14 Axis0_Set_Input_Torque: 8 Master\n"
      " SG_ Input_Torque : 0|32@1- (1,0) [0|0] \"Nm\" ODrive_Axis0\n"
      " SG_ Scaled : 32|32@1- (2,1) [0|0] \"\" ODrive_Axis0\n";
  // 1.5f = 0x3FC00000, -0.25f = 0xBE800000 (IEEE-754 binary32), little endian.
  const can::Frame f = frame(14, {0x00, 0x00, 0xC0, 0x3F, 0x00, 0x00, 0x80, 0xBE});
  const Database as_float =
      parse(body + "SIG_VALTYPE_ 14 Input_Torque : 1;\nSIG_VALTYPE_ 14 Scaled : 1;\n");
  const Message& m = message(as_float, "Axis0_Set_Input_Torque");
  EXPECT_EQ(signal(m, "Input_Torque").value_type, ValueType::kFloat32);
  EXPECT_EQ(physical(f, signal(m, "Input_Torque")), 1.5);
  EXPECT_EQ(physical(f, signal(m, "Scaled")), -0.25 * 2 + 1);
  // Without SIG_VALTYPE_ the same bits are an integer: a DBC that forgets it is caught.
  const Database as_int = parse(body);
  EXPECT_EQ(physical(f, signal(message(as_int, "Axis0_Set_Input_Torque"), "Input_Torque")),
            0x3FC00000);
}

TEST(DbcParser, ReadsMultiplexedSignalsAndValueTablesAndExtendedIds) {
  const Database db = parse(
      "BO_ 2147483905 Ext: 8 Host\n"  // 0x80000000 | 0x101
      " SG_ Mux M : 0|8@1+ (1,0) [0|255] \"\" Motor\n"
      " SG_ A m1 : 8|16@1+ (1,0) [0|65535] \"\" Motor\n"
      " SG_ B m2 : 8|8@1+ (1,0) [0|255] \"\" Motor\n"
      "VAL_ 2147483905 Mux 1 \"ONE\" 2 \"TWO\" ;\n");
  const Message& m = message(db, "Ext");
  EXPECT_TRUE(m.is_extended());
  EXPECT_EQ(m.frame_id(), 0x101u);
  EXPECT_TRUE(signal(m, "Mux").is_multiplexer);
  EXPECT_EQ(signal(m, "A").multiplexer_value, 1);
  EXPECT_EQ(signal(m, "B").multiplexer_value, 2);
  EXPECT_EQ(signal(m, "Mux").choices.at(2), "TWO");
  EXPECT_TRUE(layout_errors(m).empty()) << "A and B are never present together";
}

TEST(DbcParser, FindsOverlapsAndBitsBeyondTheDlc) {
  const Database db = parse(
      "BO_ 3 Bad: 2 Host\n"
      " SG_ A : 0|12@1+ (1,0) [0|0] \"\" Motor\n"
      " SG_ B : 8|12@1+ (1,0) [0|0] \"\" Motor\n");
  const std::vector<std::string> errors = layout_errors(message(db, "Bad"));
  // Bits 8..11 overlap, bits 16..19 of B are beyond the 2 bytes.
  EXPECT_EQ(errors.size(), 8u);
}

TEST(DbcParser, ReportsLinesItCannotRead) {
  EXPECT_NONFATAL_FAILURE(parse("BO_ 1 Name 8 Host\n"), "unparsed DBC line");
  EXPECT_NONFATAL_FAILURE(parse("BO_ 1 M: 8 Host\n SG_ A : 0|8@2+ (1,0) [0|0] \"\" X\n"),
                          "unparsed DBC line");
  EXPECT_NONFATAL_FAILURE(
      parse("BO_ 1 M: 8 Host\n SG_ A : 0|8@1+ (1,0) [0|0] \"\" X\nSIG_VALTYPE_ 1 B : 1;\n"),
      "names no signal");
  EXPECT_NONFATAL_FAILURE(
      parse("BO_ 1 M: 8 Host\n SG_ A : 0|16@1+ (1,0) [0|0] \"\" X\nSIG_VALTYPE_ 1 A : 1;\n"),
      "float32 signal has 32 bits");
}

}  // namespace
}  // namespace minorctl::test::dbc
