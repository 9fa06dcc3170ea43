// libFuzzer over every ODrive CAN Simple decoder (0.6 layout) and an ODriveBus fed arbitrary frames.
// Input: id u16 LE, dlc u8 (unmasked, so dlc > 8 is exercised), 8 data bytes; then a stream of
// operations on a 3-joint ODriveBus: u8 opcode, u16 time step, then a frame as above where the
// operation needs one. A broken invariant calls __builtin_trap() (fuzz_input.hpp); the sanitizers
// abort on any memory or undefined-behaviour error, _GLIBCXX_ASSERTIONS on an index past an array.
#include <array>
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "minorctl/odrive/messages.hpp"
#include "minorctl/odrive/odrive_bus.hpp"
#include "minorctl/odrive/units.hpp"

namespace {

using namespace minorctl::odrive;
using minorctl::can::Frame;
using minorctl::fuzz::check;
using minorctl::fuzz::Reader;

Frame read_frame(Reader& r) {
  Frame f;
  f.id = r.u16();
  f.dlc = r.u8();
  for (auto& b : f.data) b = r.u8();
  return f;
}

// A decoder either succeeds or leaves its output as it was; what decodes re-encodes, with the
// same id, and decodes again to the same message.
template <typename Msg>
void check_decoder(const Frame& f) {
  const Msg sentinel{0x2A};
  Msg out = sentinel;
  const Status s = decode(f, out);
  if (s != Status::kOk) {
    check(out == sentinel);
    return;
  }
  check(out.node <= kMaxNodeId);
  Frame again{};
  check(encode(out, again) == Status::kOk);
  check(again.id == f.id);
  Msg twice{};
  check(decode(again, twice) == Status::kOk);
  check(twice == out);
}

struct Vec3 {
  std::array<double, 3> v{};
  double& operator[](int i) { return v[static_cast<std::size_t>(i)]; }
  double operator[](int i) const { return v[static_cast<std::size_t>(i)]; }
};

using Bus = ODriveBus<double, 8>;

Bus::Config config() {
  Bus::Config c;
  (void)c.add(JointConfig<double>{1, {9.0, 1}, 2.0});
  (void)c.add(JointConfig<double>{2, {9.0, -1}, 2.0});
  (void)c.add(JointConfig<double>{0x3F, {0.5, 1}, 1.0});
  c.heartbeat_timeout_us = 10'000;
  c.max_feedback_age_us = 2'000;
  c.feedback_tolerance_cycles = 2;
  c.enabling_timeout_us = 20'000;
  return c;
}

void check_bus_invariants(const Bus& bus) {
  check(bus.size() == 3);
  const minorctl::bus::DriveFault f = bus.drive_fault();
  check(bus.faulted() == (f.kind != minorctl::bus::FaultKind::kNone));
  check(f.what != nullptr);
  if (bus.faulted()) check(f.protocol == minorctl::bus::Protocol::kODrive);
  const std::uint8_t silent = bus.first_silent_node();
  check(silent == 0 || silent == 1 || silent == 2 || silent == 0x3F);
}

void fuzz_bus(Reader& r) {
  Bus bus(config());
  minorctl::bus::BusOutbox out;
  std::uint32_t now_us = r.u32();
  std::uint32_t frames_fed = 0;
  for (int op = 0; op < 64 && r.n > 0; ++op) {
    out.clear();
    now_us += r.u16();
    const std::uint8_t code = r.u8();
    switch (code % 12) {
      case 0: bus.start(now_us, out); break;
      case 1: bus.poll(now_us, out); break;
      case 2: bus.begin_cycle(now_us, out); break;
      case 3: check(bus.end_collection(now_us) <= bus.size()); break;
      case 4: bus.start_enabling(now_us, out); break;
      case 5: {
        Vec3 tau;
        for (int i = 0; i < 3; ++i)
          tau[i] = static_cast<double>(static_cast<std::int16_t>(r.u16())) / 100.0;
        const std::uint32_t mask = bus.send_torques(tau, now_us, out);
        check((mask & ~0b111u) == 0);
        check(out.size() == 3);
        for (std::size_t i = 0; i < out.size();
             ++i) {  // never more than the joint's limit on the wire
          SetInputTorque t;
          check(decode(out[i], t) == Status::kOk);
          check(t.torque_Nm <= 2.0f && t.torque_Nm >= -2.0f);
        }
        break;
      }
      case 6: bus.disable(now_us, out); break;
      case 7: (void)bus.safe_stop(now_us, out); break;
      case 8: bus.release(now_us, out); break;
      case 9: bus.on_bus_event(static_cast<minorctl::can::BusEvent>(r.u8() % 11)); break;
      default: {  // a frame, arbitrary or of a configured node
        Frame f = read_frame(r);
        if (code & 0x80) f.id = (f.id & 0x1Fu) | (std::uint32_t{(code >> 5) & 1u ? 2u : 1u} << 5);
        bus.on_frame(f, now_us, out);
        ++frames_fed;
        break;
      }
    }
    check(out.dropped() == 0);
    check(bus.malformed_frames() + bus.foreign_frames() <= frames_fed);
    Vec3 q, dq;
    if (bus.joint_state(q, dq)) {
      for (int i = 0; i < 3; ++i) check(q[i] == q[i] && dq[i] == dq[i]);
    }
    check_bus_invariants(bus);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reader r{data, size};
  const Frame f = read_frame(r);
  check_decoder<Heartbeat>(f);
  check_decoder<Estop>(f);
  check_decoder<SetAxisState>(f);
  check_decoder<EncoderEstimates>(f);
  check_decoder<SetControllerMode>(f);
  check_decoder<SetInputTorque>(f);
  check_decoder<ClearErrors>(f);
  check_decoder<Torques>(f);
  {
    Message m;
    m.id = ArbitrationId{0x11, 0x11};
    const Message sentinel = m;
    const Status s = decode(f, m);
    if (s != Status::kOk)
      check(m == sentinel);
    else
      check(m.id.node <= kMaxNodeId && is_known_command(m.id.command));
    ArbitrationId a;
    if (split_id(f.id, a) == Status::kOk) {
      std::uint32_t back = 0;
      check(make_id(a.node, a.command, back) == Status::kOk && back == f.id);
    }
  }
  {  // units: a decoded float through an arbitrary gearing
    const float x = std::bit_cast<float>(minorctl::can::le::get_u32(f.data, 0));
    const Gearing<double> g{
        static_cast<double>(std::bit_cast<float>(minorctl::can::le::get_u32(f.data, 4))),
        static_cast<std::int8_t>(f.dlc % 4)};
    double y = 7, back = 7;
    const Status s = motor_turns_to_joint_rad(static_cast<double>(x), g, y);
    if (s != Status::kOk)
      check(y == 7);
    else if (joint_rad_to_motor_turns(y, g, back) == Status::kOk) {
      const double d = back - static_cast<double>(x);
      const double ax = x < 0 ? -static_cast<double>(x) : static_cast<double>(x);
      check((d < 0 ? -d : d) <= 1e-9 * (1 + ax));
    }
  }
  fuzz_bus(r);
  return 0;
}
