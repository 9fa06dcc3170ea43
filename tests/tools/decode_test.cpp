// minorctl-decode's two headers: the candump line parser (minorctl/tools/candump_line.hpp, both of
// candump's text formats, can-utils lib.c) and the text of a decoded frame
// (minorctl/tools/frame_text.hpp) for golden frames of each protocol, whose meaning is computed by
// hand beside each frame from the protocol's own documents:
//   CiA 402: CiA 301 (NMT, SYNC, EMCY, SDO, heartbeat) and the project's PDO mapping (docs/protocol.md);
//   ODrive: odriverobotics/ODrive docs/can-protocol.md (id = node << 5 | cmd, little-endian float32);
//   MIT: bgkatz/motorcontrol Core/Src/can.c (bit layout) and Core/Src/math_ops.c
//        (uint_to_float(x) = x * (max - min) / (2^bits - 1) + min), AK ranges from
//        neurobionics/TMotorCANControl mit_can.py.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "minorctl/tools/candump_line.hpp"
#include "minorctl/tools/frame_text.hpp"

namespace {

using namespace minorctl;
using tools::LineKind;
using tools::LoggedFrame;
using tools::LoggedKind;
using tools::Protocol;
using tools::Verdict;

LoggedFrame parse_ok(const std::string& line) {
  LoggedFrame f;
  std::string error;
  EXPECT_EQ(tools::parse_candump_line(line, f, error), LineKind::kFrame) << line << ": " << error;
  return f;
}

// --- the line parser ----------------------------------------------------------------------------

TEST(CandumpLine, ParsesALogLineIntoTimestampInterfaceAndFrame) {
  const LoggedFrame f = parse_ok("(1702823401.123456) vcan0 181#0000100000000000\n");
  EXPECT_EQ(f.timestamp, "1702823401.123456");
  EXPECT_EQ(f.interface, "vcan0");
  EXPECT_EQ(f.kind, LoggedKind::kData);
  EXPECT_EQ(f.frame, (can::Frame{0x181, 8, {0x00, 0x00, 0x10, 0x00, 0x00, 0x00, 0x00, 0x00}}));
  EXPECT_EQ(f.raw, "181#0000100000000000");
}

TEST(CandumpLine, ParsesAFrameWithoutDataAndLowerCaseHex) {
  const LoggedFrame a = parse_ok("(1.5) can0 080#");
  EXPECT_EQ(a.frame.id, 0x080u);
  EXPECT_EQ(a.frame.dlc, 0);
  EXPECT_EQ(a.raw, "080#");
  const LoggedFrame b = parse_ok("(1.5) can0 06e#0000c03f");
  EXPECT_EQ(b.frame, (can::Frame{0x06E, 4, {0x00, 0x00, 0xC0, 0x3F}}));
  EXPECT_EQ(b.raw, "06E#0000C03F");  // shown the way candump -l writes it
}

TEST(CandumpLine, ParsesCandumpsDefaultFormat) {
  const LoggedFrame f = parse_ok("  vcan0  181   [8]  00 00 10 00 00 00 00 00");
  EXPECT_EQ(f.timestamp, "");
  EXPECT_EQ(f.interface, "vcan0");
  EXPECT_EQ(f.frame, (can::Frame{0x181, 8, {0x00, 0x00, 0x10, 0x00, 0x00, 0x00, 0x00, 0x00}}));
  EXPECT_EQ(f.raw, "181#0000100000000000");
  // -t a (a timestamp), -t A (a date, with a space inside the parentheses), -a (the ascii column).
  const LoggedFrame g = parse_ok("(1702823401.123456)  vcan0  202   [4]  0F 00 F4 01   '....'");
  EXPECT_EQ(g.timestamp, "1702823401.123456");
  EXPECT_EQ(g.frame, (can::Frame{0x202, 4, {0x0F, 0x00, 0xF4, 0x01}}));
  const LoggedFrame h = parse_ok("(2023-12-17 14:30:01.123456)  can1  080   [0] ");
  EXPECT_EQ(h.timestamp, "2023-12-17 14:30:01.123456");
  EXPECT_EQ(h.interface, "can1");
  EXPECT_EQ(h.frame, (can::Frame{0x080, 0, {}}));
}

TEST(CandumpLine, ParsesRemoteFramesInBothFormats) {
  const LoggedFrame a = parse_ok("(1.0) can0 069#R");
  EXPECT_EQ(a.kind, LoggedKind::kRemote);
  EXPECT_EQ(a.frame.id, 0x069u);
  EXPECT_EQ(a.frame.dlc, 0);
  EXPECT_EQ(a.raw, "069#R");
  const LoggedFrame b = parse_ok("(1.0) can0 069#R8");
  EXPECT_EQ(b.kind, LoggedKind::kRemote);
  EXPECT_EQ(b.frame.dlc, 8);
  EXPECT_EQ(b.raw, "069#R8");
  const LoggedFrame c = parse_ok("  can0  069   [8]  remote request");
  EXPECT_EQ(c.kind, LoggedKind::kRemote);
  EXPECT_EQ(c.frame.dlc, 8);
  EXPECT_EQ(c.raw, "069#R8");
}

TEST(CandumpLine, RecognisesExtendedFdAndErrorFrames) {
  const LoggedFrame x = parse_ok("(1.0) can0 12345678#00FF");
  EXPECT_EQ(x.kind, LoggedKind::kExtended);
  EXPECT_EQ(x.id, 0x12345678u);
  EXPECT_EQ(x.raw, "12345678#00FF");
  const LoggedFrame fd =
      parse_ok("(1.0) can0 123##1001122334455667788990011");  // 12 bytes, flags 1 (BRS)
  EXPECT_EQ(fd.kind, LoggedKind::kFd);
  EXPECT_EQ(fd.data.size(), 12u);
  EXPECT_EQ(fd.raw, "123##1001122334455667788990011");
  const LoggedFrame fd2 = parse_ok("  can0  123  [12]  00 11 22 33 44 55 66 77 88 99 00 11");
  EXPECT_EQ(fd2.kind, LoggedKind::kFd);
  EXPECT_EQ(fd2.data.size(), 12u);
  // CAN_ERR_FLAG (0x20000000) | CAN_ERR_CRTL (0x4): candump prints the id with 8 digits.
  const LoggedFrame e = parse_ok("(1.0) can0 20000004#0004000000000000");
  EXPECT_EQ(e.kind, LoggedKind::kError);
  // candump -l -x appends the direction.
  EXPECT_EQ(parse_ok("(1.0) can0 181#00 R").frame, (can::Frame{0x181, 1, {0x00}}));
  // len8_dlc (candump -8): the 8 bytes count.
  EXPECT_EQ(parse_ok("(1.0) can0 181#0011223344556677_9").frame.dlc, 8);
}

TEST(CandumpLine, AnEmptyLineIsBlankNotMalformed) {
  LoggedFrame f;
  std::string error;
  EXPECT_EQ(tools::parse_candump_line("", f, error), LineKind::kBlank);
  EXPECT_EQ(tools::parse_candump_line("  \t\r\n", f, error), LineKind::kBlank);
}

TEST(CandumpLine, RefusesMalformedLinesWithAReasonAndLeavesTheOutputAlone) {
  for (const char* line : {
           "garbage here",
           "(1.0) can0",                           // no frame
           "(1.0 can0 181#00",                     // no ')'
           "() can0 181#00",                       // empty timestamp
           "(1.0) can0 1811#00",                   // 4-digit id
           "(1.0) can0 800#00",                    // 3 digits above 0x7FF
           "(1.0) can0 40000000#00",               // 8 digits, neither 29-bit nor error frame
           "(1.0) can0 18G#00",                    // not hex
           "(1.0) can0 181#0",                     // half a byte
           "(1.0) can0 181#GG",                    // not hex data
           "(1.0) can0 181#001122334455667788",    // 9 bytes on classic CAN
           "(1.0) can0 181#R9",                    // remote length above 8
           "(1.0) can0 181#00 X",                  // trailing word
           "(1.0) can0 181#00_5",                  // len8_dlc below 9
           "(1.0) can0 123##",                     // FD without flags
           "(1.0) can0 123##1001122334455667788",  // FD of 9 bytes
           "  can0  181   [8]  00 00",             // fewer bytes than announced
           "  can0  181   [9]  00 00 00 00 00 00 00 00 00",  // classic length 9
           "  can0  181   8  00",                            // no brackets
           "  can0  181   [2]  00 00 zz",                    // trailing word
       }) {
    LoggedFrame f;
    f.interface = "untouched";
    std::string error;
    EXPECT_EQ(tools::parse_candump_line(line, f, error), LineKind::kMalformed) << line;
    EXPECT_FALSE(error.empty()) << line;
    EXPECT_EQ(f.interface, "untouched") << line;
  }
}

// --- the decode configuration ---------------------------------------------------------------------

tools::DecodeConfig config(Protocol p, std::vector<int> nodes, mit::Ranges r = mit::kAk80_9,
                           std::uint32_t master = 0) {
  tools::DecodeConfig c;
  std::string error;
  EXPECT_TRUE(tools::make_decode_config(p, nodes, r, master, c, error)) << error;
  return c;
}

TEST(DecodeConfig, ChecksTheNodeIdsOfEachProtocol) {
  tools::DecodeConfig c;
  std::string error;
  EXPECT_TRUE(tools::make_decode_config(Protocol::kODrive, {0, 63}, mit::kAk80_9, 0, c, error));
  EXPECT_FALSE(tools::make_decode_config(Protocol::kODrive, {64}, mit::kAk80_9, 0, c, error));
  EXPECT_FALSE(tools::make_decode_config(Protocol::kCia402, {0}, mit::kAk80_9, 0, c, error));
  EXPECT_FALSE(tools::make_decode_config(Protocol::kCia402, {128}, mit::kAk80_9, 0, c, error));
  EXPECT_TRUE(tools::make_decode_config(Protocol::kCia402, {127}, mit::kAk80_9, 0, c, error));
  EXPECT_FALSE(tools::make_decode_config(Protocol::kCia402, {2, 2}, mit::kAk80_9, 0, c, error));
  EXPECT_NE(error.find("twice"), std::string::npos);
  EXPECT_FALSE(tools::make_decode_config(Protocol::kMit, {0}, mit::kAk80_9, 0x10, c, error));
  EXPECT_FALSE(tools::make_decode_config(Protocol::kMit, {1, 2}, mit::kAk80_9, 2, c,
                                         error));  // a motor's id
  EXPECT_FALSE(tools::make_decode_config(Protocol::kMit, {1}, mit::kAk80_9, 0x800, c, error));
  EXPECT_FALSE(tools::make_decode_config(
      Protocol::kMit, {1}, mit::Ranges{0.0f, 50.0f, 18.0f, 500.0f, 5.0f}, 0, c, error));
}

// --- the text of golden frames -------------------------------------------------------------------

std::string text(const std::string& line, const tools::DecodeConfig& c, Verdict expected) {
  const LoggedFrame f = parse_ok(line);
  const tools::FrameText t = tools::describe_frame(f, c);
  EXPECT_EQ(t.verdict, expected) << line << " -> " << t.text;
  return t.text;
}

std::string decoded(const std::string& frame, const tools::DecodeConfig& c) {
  return text("(0) can0 " + frame, c, Verdict::kDecoded);
}
std::string malformed(const std::string& frame, const tools::DecodeConfig& c) {
  return text("(0) can0 " + frame, c, Verdict::kMalformed);
}
std::string foreign(const std::string& frame, const tools::DecodeConfig& c) {
  return text("(0) can0 " + frame, c, Verdict::kForeign);
}

TEST(FrameText, PrintsTimestampInterfaceAndText) {
  const tools::DecodeConfig c = config(Protocol::kCia402, {1});
  const LoggedFrame f = parse_ok("(1702823401.123456) vcan0 080#");
  EXPECT_EQ(tools::format_line(f, tools::describe_frame(f, c)),
            "1702823401.123456 vcan0 cia402 SYNC");
  const LoggedFrame g = parse_ok("  vcan0  080   [0]");
  EXPECT_EQ(tools::format_line(g, tools::describe_frame(g, c)),
            "vcan0 cia402 SYNC");  // the log has no time
}

TEST(FrameText, DecodesCia402GoldenFrames) {
  const tools::DecodeConfig c = config(Protocol::kCia402, {1, 2});
  // TPDO1 0x180 + 1: position i32 LE 0x00100000 = 2^20 = 1048576, velocity 0xFFFFFC18 = -1000.
  EXPECT_EQ(decoded("181#0000100018FCFFFF", c),
            "cia402 node 1 TPDO1 position 1048576 inc velocity -1000 inc/s");
  // RPDO1 0x200 + 2: controlword 0x000F (bits 0-3 set: enable operation), torque 0x01F4 = 500.
  EXPECT_EQ(decoded("202#0F00F401", c),
            "cia402 node 2 RPDO1 controlword 0x000F (enable operation) target torque 500 permille");
  // RPDO1 controlword 0x0006 (x 1 1 0: shutdown), torque 0xFF38 = -200.
  EXPECT_EQ(decoded("202#060038FF", c),
            "cia402 node 2 RPDO1 controlword 0x0006 (shutdown) target torque -200 permille");
  // TPDO2 0x280 + 1: statusword 0x0627 (& 0x6F = 0x27: operation enabled), torque 0xFFF4 = -12.
  EXPECT_EQ(decoded("281#2706F4FF", c),
            "cia402 node 1 TPDO2 statusword 0x0627 (operation enabled) torque -12 permille");
  // statusword 0x0008 (& 0x4F = 0x08: fault).
  EXPECT_EQ(decoded("281#08000000", c),
            "cia402 node 1 TPDO2 statusword 0x0008 (fault) torque 0 permille");
  // NMT: command 0x01 start, node 0 = all; 0x81 reset node, node 3 (NMT is broadcast: any node).
  EXPECT_EQ(decoded("000#0100", c), "cia402 NMT start all nodes");
  EXPECT_EQ(decoded("000#8103", c), "cia402 NMT reset node node 3");
  EXPECT_EQ(decoded("080#", c), "cia402 SYNC");
  EXPECT_EQ(decoded("080#05", c), "cia402 SYNC counter 5");
  // Heartbeat 0x700 + 1: 0x05 operational, 0x7F pre-operational, 0x00 boot-up.
  EXPECT_EQ(decoded("701#05", c), "cia402 node 1 heartbeat operational");
  EXPECT_EQ(decoded("702#7F", c), "cia402 node 2 heartbeat pre-operational");
  EXPECT_EQ(decoded("701#00", c), "cia402 node 1 heartbeat boot-up");
  // EMCY 0x080 + 1: code u16 LE 0x8130 (heartbeat error), register 0x11 (generic | communication).
  EXPECT_EQ(decoded("081#30811101020304FF", c),
            "cia402 node 1 EMCY code 0x8130 (heartbeat error) register 0x11 vendor 01 02 03 04 FF");
  // SDO 0x600 + 1: 0x2B = ccs 1, n 2, e, s: download 2 bytes to 0x6040:00, value 0x000F.
  EXPECT_EQ(decoded("601#2B4060000F000000", c),
            "cia402 node 1 SDO request download 0x6040:00 value 0x000F (2 bytes)");
  EXPECT_EQ(decoded("601#4041600000000000", c),
            "cia402 node 1 SDO request upload 0x6041:00");  // 0x40 = ccs 2
  // SDO 0x580 + 1: 0x4B = scs 2, n 2: upload of 2 bytes 0x0637; 0x60 = download done; 0x80 abort,
  // code u32 LE 0x06020000 (object does not exist).
  EXPECT_EQ(decoded("581#4B41600037060000", c),
            "cia402 node 1 SDO response upload 0x6041:00 value 0x0637 (2 bytes)");
  EXPECT_EQ(decoded("581#6040600000000000", c),
            "cia402 node 1 SDO response download done 0x6040:00");
  EXPECT_EQ(decoded("581#8000200000000206", c),
            "cia402 node 1 SDO response abort 0x2000:00 code 0x06020000");
}

TEST(FrameText, ShowsRefusedCia402FramesRawWithTheCodecsReason) {
  const tools::DecodeConfig c = config(Protocol::kCia402, {1, 2});
  EXPECT_EQ(malformed("202#0F00", c), "cia402 202#0F00 malformed: wrong DLC");  // RPDO1 is 4 bytes
  EXPECT_EQ(malformed("181#0000", c), "cia402 181#0000 malformed: wrong DLC");
  EXPECT_EQ(malformed("701#06", c), "cia402 701#06 malformed: reserved NMT state");
  EXPECT_EQ(malformed("000#0300", c), "cia402 000#0300 malformed: reserved NMT command");
  EXPECT_EQ(malformed("180#0000000000000000", c),
            "cia402 180#0000000000000000 malformed: invalid node-id");
  EXPECT_EQ(malformed("080#F5", c),
            "cia402 080#F5 malformed: value out of range");  // SYNC counter above 240
  EXPECT_EQ(malformed("601#0040600000000000", c),
            "cia402 601#0040600000000000 malformed: unsupported SDO transfer");
  // Another node's frame, a function the project does not use (RPDO2), non-classic frames.
  EXPECT_EQ(foreign("185#0000100000000000", c),
            "cia402 185#0000100000000000 foreign: node 5 not in --nodes");
  EXPECT_EQ(foreign("185#00", c),
            "cia402 185#00 foreign: node 5 not in --nodes");  // not judged: not ours
  EXPECT_EQ(foreign("301#00", c), "cia402 301#00 foreign: unknown COB-ID");
  EXPECT_EQ(foreign("701#R1", c), "cia402 701#R1 foreign: remote frame");
  EXPECT_EQ(foreign("00000181#00", c), "cia402 00000181#00 foreign: 29-bit id");
  EXPECT_EQ(foreign("181##100", c), "cia402 181##100 foreign: CAN FD frame");
  EXPECT_EQ(foreign("20000004#0004000000000000", c),
            "cia402 20000004#0004000000000000 foreign: error frame");
}

TEST(FrameText, DecodesOdriveGoldenFrames) {
  const tools::DecodeConfig c = config(Protocol::kODrive, {1, 3});
  // Set_Input_Torque 0x0E on node 3: id 3 << 5 | 0x0E = 0x06E; 1.5f = 0x3FC00000 (exponent 127,
  // mantissa .1b), little endian 00 00 C0 3F; sent with dlc 8 (the DBC) or 4 (many hosts).
  EXPECT_EQ(decoded("06E#0000C03F00000000", c), "odrive node 3 Set_Input_Torque 1.500 N m");
  EXPECT_EQ(decoded("06E#0000C0BF", c),
            "odrive node 3 Set_Input_Torque -1.500 N m");  // sign bit: 0xBFC00000
  // Get_Encoder_Estimates 0x09 on node 1: id 0x029; 0.25f = 0x3E800000, -1.0f = 0xBF800000.
  EXPECT_EQ(decoded("029#0000803E000080BF", c),
            "odrive node 1 Get_Encoder_Estimates position 0.2500 turn velocity -1.0000 turn/s");
  // Heartbeat 0x01: axis_error u32 LE 0x01000000 (WATCHDOG_TIMER_EXPIRED, 0.6), state 8, result 0.
  EXPECT_EQ(decoded("021#0000000108000000", c),
            "odrive node 1 Heartbeat axis_error 0x01000000 (watchdog timer expired) state 8 "
            "(closed loop control) "
            "procedure_result 0 (success) trajectory_done 0");
  // axis_error 0x00000241 = missing input 0x40 | dc bus under voltage 0x200 | initializing 0x1,
  // state 1 idle, result 1 busy, byte 6 bit 0 trajectory_done; and a bit the codec does not name.
  EXPECT_EQ(decoded("021#4102000001010100", c),
            "odrive node 1 Heartbeat axis_error 0x00000241 (initializing, missing input, dc bus "
            "under voltage) state 1 (idle) "
            "procedure_result 1 (busy) trajectory_done 1");
  EXPECT_EQ(decoded("021#0000000400000000", c),
            "odrive node 1 Heartbeat axis_error 0x04000000 (0x04000000 unnamed) state 0 "
            "(undefined) procedure_result 0 (success) "
            "trajectory_done 0");
  // Set_Controller_Mode 0x0B: control_mode 1 (TORQUE_CONTROL), input_mode 1 (PASSTHROUGH).
  EXPECT_EQ(decoded("02B#0100000001000000", c),
            "odrive node 1 Set_Controller_Mode control_mode 1 (torque control) input_mode 1 "
            "(passthrough)");
  EXPECT_EQ(decoded("027#08000000", c),
            "odrive node 1 Set_Axis_State 8 (closed loop control)");  // 0x07, dlc 4
  // Get_Torques 0x1C on node 1 (id 0x03C): 1.5f, 1.4f = 0x3FB33333.
  EXPECT_EQ(decoded("03C#0000C03F3333B33F", c),
            "odrive node 1 Get_Torques target 1.500 N m estimate 1.400 N m");
  EXPECT_EQ(decoded("022#", c), "odrive node 1 Estop");                      // 0x02, dlc 0
  EXPECT_EQ(decoded("038#01", c), "odrive node 1 Clear_Errors identify 1");  // 0x18, dlc 1 (0.6)
  // A remote frame asks for the message (RTR Get_Encoder_Estimates on node 3: 0x069).
  EXPECT_EQ(decoded("069#R", c), "odrive node 3 Get_Encoder_Estimates request (remote frame)");
  // Node 0 exists in ODrive (not in CANopen): with all nodes, 0x00E is node 0's Set_Input_Torque.
  EXPECT_EQ(decoded("00E#0000C03F", config(Protocol::kODrive, {})),
            "odrive node 0 Set_Input_Torque 1.500 N m");
}

TEST(FrameText, ShowsRefusedOdriveFramesRawWithTheCodecsReason) {
  const tools::DecodeConfig c = config(Protocol::kODrive, {1, 3});
  EXPECT_EQ(malformed("06E#0000", c), "odrive 06E#0000 malformed: wrong data length");
  EXPECT_EQ(malformed("06E#0000C07F", c),
            "odrive 06E#0000C07F malformed: value not finite");  // 0x7FC00000 is NaN
  EXPECT_EQ(malformed("021#00", c), "odrive 021#00 malformed: wrong data length");
  EXPECT_EQ(malformed("029#0000807F000080BF", c),
            "odrive 029#0000807F000080BF malformed: value not finite");  // +inf
  // Node 5 (0xA0 | 0x0E = 0x0AE) is not configured; 0x0C Set_Input_Pos is not spoken by the codec.
  EXPECT_EQ(foreign("0AE#0000C03F", c), "odrive 0AE#0000C03F foreign: node 5 not in --nodes");
  EXPECT_EQ(foreign("06C#00", c), "odrive 06C#00 foreign: unknown command 0x0C");
}

TEST(FrameText, DecodesMitGoldenFramesWithTheAk809Ranges) {
  const tools::DecodeConfig c = config(Protocol::kMit, {1, 2});
  // The "zero" command [p 7FFF][v 7FF][kp 000][kd 000][t 7FF] = 7F FF 7F F0 00 00 07 FF. AK80-9:
  // p = 32767 * 25 / 65535 - 12.5 = -0.00019 (prints 0.000), v = 2047 * 100 / 4095 - 50 = -0.0122,
  // t = 2047 * 36 / 4095 - 18 = -0.0044.
  EXPECT_EQ(decoded("001#7FFF7FF0000007FF", c),
            "mit motor 1 command p 0.000 rad v -0.012 rad/s kp 0 kd 0 t -0.004 N m");
  // [p 7FFF][v 7FF][kp 800][kd 199][t 88D] = 7F FF 7F F8 00 19 98 8D:
  // kp = 2048 * 500 / 4095 = 250.06, kd = 409 * 5 / 4095 = 0.49939, t = 2189 * 36 / 4095 - 18 = 1.24396.
  EXPECT_EQ(decoded("002#7FFF7FF80019988D", c),
            "mit motor 2 command p 0.000 rad v -0.012 rad/s kp 250.1 kd 0.4994 t 1.244 N m");
  // [p FFFF][v 000][kp FFF][kd FFF][t 000]: p = 12.5, v = -50, kp = 500, kd = 5, t = -18.
  EXPECT_EQ(decoded("001#FFFF000FFFFFF000", c),
            "mit motor 1 command p 12.500 rad v -50.000 rad/s kp 500 kd 5 t -18.000 N m");
  EXPECT_EQ(decoded("002#FFFFFFFFFFFFFFFC", c), "mit motor 2 enter motor mode");
  EXPECT_EQ(decoded("002#FFFFFFFFFFFFFFFD", c), "mit motor 2 exit motor mode");
  EXPECT_EQ(decoded("001#FFFFFFFFFFFFFFFE", c), "mit motor 1 set zero");
  // Reply to master 0: [id 01][p FFFF][v FFF][t 000] = 01 FF FF FF F0 00: p 12.5, v 50, t -18.
  EXPECT_EQ(decoded("000#01FFFFFFF000", c),
            "mit reply motor 1 p 12.500 rad v 50.000 rad/s t -18.000 N m (dlc 6)");
  // dlc 7: byte 6 bus voltage, 8 bits over 0..40 V: 0x99 = 153 -> 153 * 40 / 255 = 24.0 V.
  EXPECT_EQ(decoded("000#01FFFFFFF00099", c),
            "mit reply motor 1 p 12.500 rad v 50.000 rad/s t -18.000 N m bus 24.0 V (dlc 7)");
  // dlc 8 (CubeMars): byte 6 temperature 0x23 = 35 C, byte 7 error code 1 (over temperature).
  EXPECT_EQ(decoded("000#02FFFFFFF0002301", c),
            "mit reply motor 2 p 12.500 rad v 50.000 rad/s t -18.000 N m temperature 35 C error 1 "
            "(over temperature) (dlc 8)");
}

TEST(FrameText, UsesThePresetsRangesAndTheMasterId) {
  // AK70-10: t within +-25, so raw 0x88D = 2189 is 2189 * 50 / 4095 - 25 = 1.7277 N m.
  EXPECT_EQ(decoded("002#7FFF7FF80019988D", config(Protocol::kMit, {2}, mit::kAk70_10)),
            "mit motor 2 command p 0.000 rad v -0.012 rad/s kp 250.1 kd 0.4994 t 1.728 N m");
  // AK60-6: t within +-15, raw 0 is -15.
  EXPECT_EQ(decoded("001#FFFF000FFFFFF000", config(Protocol::kMit, {1}, mit::kAk60_6)),
            "mit motor 1 command p 12.500 rad v -50.000 rad/s kp 500 kd 5 t -15.000 N m");
  // Master 0x100: [id 02][p 8000][v 800][t 800] = 02 80 00 80 08 00: p = 32768 * 25 / 65535 - 12.5
  // = 0.00019, v = 2048 * 100 / 4095 - 50 = 0.0122, t = 2048 * 36 / 4095 - 18 = 0.0044.
  const tools::DecodeConfig c = config(Protocol::kMit, {1, 2}, mit::kAk80_9, 0x100);
  EXPECT_EQ(decoded("100#028000800800", c),
            "mit reply motor 2 p 0.000 rad v 0.012 rad/s t 0.004 N m (dlc 6)");
  EXPECT_EQ(foreign("000#01FFFFFFF000", c),
            "mit 000#01FFFFFFF000 foreign: id 0x000 is neither a motor in --nodes nor --master-id");
}

TEST(FrameText, ShowsRefusedMitFramesRawWithTheCodecsReason) {
  const tools::DecodeConfig c = config(Protocol::kMit, {1, 2});
  EXPECT_EQ(malformed("001#7FFF", c), "mit 001#7FFF malformed: wrong dlc");  // a command is 8 bytes
  EXPECT_EQ(malformed("002#FFFFFFFFFFFFFF", c), "mit 002#FFFFFFFFFFFFFF malformed: wrong dlc");
  EXPECT_EQ(malformed("000#01FFFF", c),
            "mit 000#01FFFF malformed: wrong dlc");  // a reply is 6, 7 or 8
  EXPECT_EQ(malformed("000#00FFFFFFF000", c),
            "mit 000#00FFFFFFF000 malformed: wrong id");  // motor id 0
  EXPECT_EQ(
      foreign("005#7FFF7FF0000007FF", c),
      "mit 005#7FFF7FF0000007FF foreign: id 0x005 is neither a motor in --nodes nor --master-id");
  EXPECT_EQ(foreign("000#09FFFFFFF000", c),
            "mit 000#09FFFFFFF000 foreign: reply of motor 9 not in --nodes");
  EXPECT_EQ(foreign("001#R", c), "mit 001#R foreign: remote frame");
}

}  // namespace
