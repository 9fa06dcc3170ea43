// libFuzzer over every decoder of the CANopen codec and the state machines that take wire input.
// Input: id u16 LE, dlc u8 (unmasked, so DLC > 8 is exercised), 8 data bytes, then a stream of
// u16 words fed to the SDO client/server, the CiA 402 drive and master, and the unit conversions.
// A broken invariant calls __builtin_trap(), which libFuzzer reports as a crash; the sanitizers
// (ASan, UBSan with -fno-sanitize-recover=all) abort on any memory or undefined-behaviour error.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

#include "fuzz_input.hpp"
#include "minorctl/canopen/canopen.hpp"

namespace {

using namespace minorctl::canopen;
using minorctl::can::Frame;

using minorctl::fuzz::check;
using minorctl::fuzz::Reader;

// A decoder must either succeed or leave its output exactly as it was; a success must re-encode.
template <typename Msg, typename Dec, typename Enc>
Status check_decoder(const Frame& f, Dec dec, Enc enc, bool canonical) {
  const Msg sentinel{};
  Msg out = sentinel;
  const Status s = dec(f, out);
  if (s != Status::kOk) {
    check(out == sentinel);
    return s;
  }
  Frame again{};
  check(enc(out, again) == Status::kOk);
  if (canonical) check(again == f && again.dlc == f.dlc);
  Msg twice{};
  check(dec(again, twice) == Status::kOk);
  check(twice == out);
  return s;
}

FixedObjectDictionary<8> make_objects() {
  FixedObjectDictionary<8> od;
  using enum ObjectType;
  (void)od.add({object::kModesOfOperation, 0, {kI8, ObjectAccess::kReadWrite}, 0, 10, 10});
  (void)od.add({object::kModesOfOperationDisplay, 0, {kI8, ObjectAccess::kReadOnly}, 10});
  (void)od.add({object::kMotorRatedTorque, 0, {kU32, ObjectAccess::kReadOnly}, 1500});
  (void)od.add({object::kPositionEncoderResolution, 1, {kU32, ObjectAccess::kReadOnly}, 1u << 20});
  (void)od.add({object::kPositionEncoderResolution, 2, {kU32, ObjectAccess::kReadOnly}, 1});
  (void)od.add({object::kControlword, 0, {kU16, ObjectAccess::kWriteOnly}, 0});
  (void)od.add({object::kTargetTorque, 0, {kI16, ObjectAccess::kReadWrite}, 0, -1000, 1000});
  (void)od.add({object::kProducerHeartbeatTime, 0, {kU16, ObjectAccess::kReadWrite}, 100});
  return od;
}

template <typename T>
void check_units(Reader& r) {
  T x{};
  if constexpr (sizeof(T) == 4) {
    const std::uint32_t bits = r.u32();
    std::memcpy(&x, &bits, sizeof x);
  } else {
    const std::uint64_t bits = r.u64();
    std::memcpy(&x, &bits, sizeof x);
  }
  const DriveScaling s{r.u32(), r.u32(), r.u16()};
  Saturating<std::int16_t> p{7, true};
  const Status st = torque_Nm_to_permille(x, s, p);
  if (s.rated_torque_mNm == 0)
    check(st == Status::kInvalidScaling && p.value == 7);
  else if (x != x)
    check(st == Status::kNotFinite && p.value == 7);
  else
    check(st == Status::kOk);
  Saturating<std::int32_t> inc{};
  (void)rad_to_increments(x, s, inc);
  T back{};
  (void)increments_to_rad(inc.value, s, back);
  (void)permille_to_torque_Nm(p.value, s, back);
  if (x == x) {
    const auto r16 = round_saturate<std::int16_t>(x);
    const double d = static_cast<double>(x);
    if (!r16.saturated) {
      const double diff = static_cast<double>(r16.value) - d;
      check(diff <= 0.5 && diff >= -0.5);
    } else {
      check(d > 32767.0 || d < -32768.0);
    }
    const auto r32 = round_saturate<std::int32_t>(x);
    if (!r32.saturated) {
      const double diff = static_cast<double>(r32.value) - d;
      check(diff <= 0.5 && diff >= -0.5);
    } else {
      check(d > 2147483647.0 || d < -2147483648.0);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reader r{data, size};
  Frame f{};
  f.id = r.u16();
  f.dlc = r.u8();
  for (auto& b : f.data) b = r.u8();

  // Every decoder, one by one.
  check_decoder<NmtMessage>(
      f, [](const Frame& a, NmtMessage& m) { return decode_nmt(a, m); },
      [](const NmtMessage& m, Frame& a) { return encode_nmt(m, a); }, true);
  check_decoder<Sync>(
      f, [](const Frame& a, Sync& m) { return decode_sync(a, m); },
      [](const Sync& m, Frame& a) { return encode_sync(m, a); }, true);
  check_decoder<Heartbeat>(
      f, [](const Frame& a, Heartbeat& m) { return decode_heartbeat(a, m); },
      [](const Heartbeat& m, Frame& a) { return encode_heartbeat(m, a); }, true);
  check_decoder<Emcy>(
      f, [](const Frame& a, Emcy& m) { return decode_emcy(a, m); },
      [](const Emcy& m, Frame& a) { return encode_emcy(m, a); }, true);
  check_decoder<Rpdo1>(
      f, [](const Frame& a, Rpdo1& m) { return decode_rpdo1(a, m); },
      [](const Rpdo1& m, Frame& a) { return encode_rpdo1(m, a); }, true);
  check_decoder<Tpdo1>(
      f, [](const Frame& a, Tpdo1& m) { return decode_tpdo1(a, m); },
      [](const Tpdo1& m, Frame& a) { return encode_tpdo1(m, a); }, true);
  check_decoder<Tpdo2>(
      f, [](const Frame& a, Tpdo2& m) { return decode_tpdo2(a, m); },
      [](const Tpdo2& m, Frame& a) { return encode_tpdo2(m, a); }, true);
  // SDO decoders ignore unspecified bytes, so the re-encoded frame may differ in them.
  check_decoder<SdoRequest>(
      f, [](const Frame& a, SdoRequest& m) { return decode_sdo_request(a, m); },
      [](const SdoRequest& m, Frame& a) { return encode_sdo_request(m, a); }, false);
  check_decoder<SdoResponse>(
      f, [](const Frame& a, SdoResponse& m) { return decode_sdo_response(a, m); },
      [](const SdoResponse& m, Frame& a) { return encode_sdo_response(m, a); }, false);

  // classify / decode agree with each other and leave the output alone on failure.
  NodeList<> nodes;
  (void)NodeList<>::make_default(3, nodes);
  const std::uint8_t extra = static_cast<std::uint8_t>(r.u8() & 0x7F);
  (void)nodes.add(extra);
  Classified c{MessageType::kHeartbeat, 200, 100};
  const Classified c_sentinel = c;
  const Status cs = classify(f, nodes, c);
  if (cs != Status::kOk) check(c == c_sentinel);
  Message m{};
  m.what = c_sentinel;
  const Message m_sentinel = m;
  const Status ds = decode(f, nodes, m);
  if (ds == Status::kOk) {
    check(cs == Status::kOk && m.what == c);
    check(m.what.node_index >= -1 && m.what.node_index < static_cast<int>(nodes.size()));
  } else {
    check(m == m_sentinel);
  }
  if (cs != Status::kOk) check(ds == cs);

  // SDO server: any answer it sends is a valid response of its own node.
  auto od = make_objects();
  const std::uint8_t node = static_cast<std::uint8_t>(f.id & 0x7F);
  Frame tx{};
  const SdoServeResult served = sdo_serve(node, f, od, tx);
  if (served.send) {
    SdoResponse rsp{};
    check(decode_sdo_response(tx, rsp) == Status::kOk);
    check(rsp.node == node);
  }

  // SDO client: a transfer fed the frame either ignores it or ends in a defined state.
  SdoClient client(1000);
  Frame req{};
  const std::uint8_t expected = static_cast<std::uint8_t>(r.u8() % 5);
  const bool upload = (expected & 1) != 0;
  const Status started =
      upload ? client.start_upload(node == 0 ? 1 : node, minorctl::can::le::get_u16(f.data, 1),
                                   f.data[3], expected, 0, req)
             : client.start_download(node == 0 ? 1 : node, minorctl::can::le::get_u16(f.data, 1),
                                     f.data[3], f.data[4], 1, 0, req);
  check(started == Status::kOk);
  const SdoClientStep step = client.on_frame(f, tx);
  if (step.send) {
    SdoRequest abort{};
    check(decode_sdo_request(tx, abort) == Status::kOk && abort.type == SdoRequestType::kAbort);
    check(client.state() == SdoClientState::kClientAborted);
  }
  if (!step.consumed) check(client.busy());
  (void)client.poll(r.u32(), tx);

  // CiA 402 drive and master, driven by the rest of the input.
  Cia402Drive drive;
  Cia402Enabler master(EnablerConfig{r.u16(), static_cast<std::uint8_t>(r.u8() % 4)});
  master.start(0);
  std::uint32_t now = 0;
  while (r.n >= 3) {
    const std::uint8_t op = r.u8();
    const std::uint16_t word = r.u16();
    switch (op & 7) {
      case 0: drive.self_test_complete(); break;
      case 1: drive.fault(); break;
      case 2: drive.fault_reaction_complete(); break;
      case 3: drive.quick_stop_complete(); break;
      default: {
        const DriveState before = drive.state();
        const std::uint8_t t = drive.on_controlword(word);
        check((t == 0) == (drive.state() == before));
        check(t <= 15);
        break;
      }
    }
    DriveState decoded{};
    check(decode_statusword(drive.statusword(), decoded) == Status::kOk &&
          decoded == drive.state());
    now += static_cast<std::uint32_t>(op) * 97u;
    const std::uint16_t cw = master.step((op & 8) ? word : drive.statusword(), now);
    check(cw == 0x0000 || cw == 0x0006 || cw == 0x0007 || cw == 0x000F || cw == 0x0080);
    if (master.phase() == EnablePhase::kFailed) check(cw == 0x0000);
    if (!(op & 0x10)) drive.on_controlword(cw);
  }

  Reader units{data, size};
  check_units<float>(units);
  check_units<double>(units);
  return 0;
}
