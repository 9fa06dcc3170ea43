// libFuzzer over every MIT-mode decoder and over a MitBus and a SimulatedMotor fed arbitrary frames.
// Input: id u16 LE, dlc u8 (unmasked, so dlc > 8 is exercised), 8 data bytes, a motor id u8, then a
// stream of operations (u8 each, with their operands) on the bus and the motor.
// Invariants: a decoder that fails writes nothing; what decodes re-encodes to the same bytes (raw)
// and within one quantisation step (scaled); no outbox overflows; masks and nodes name only
// configured joints; reported states and applied torques are finite and within their ranges.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>

#include "fuzz_input.hpp"
#include "minorctl/mit/mit_bus.hpp"
#include "minorctl/mit/simulated_motor.hpp"

namespace {

using namespace minorctl;
using namespace minorctl::mit;
using minorctl::fuzz::check;
using minorctl::fuzz::Reader;

struct JointVector {
  std::array<double, 8> v{};
  double& operator[](int i) { return v[static_cast<std::size_t>(i)]; }
  double operator[](int i) const { return v[static_cast<std::size_t>(i)]; }
};

can::Frame read_frame(Reader& r) {
  can::Frame f{};
  f.id = r.u16();
  f.dlc = r.u8();
  for (auto& b : f.data) b = r.u8();
  return f;
}

// Bytes the decoder reads: the first dlc (at most 8).
bool same_bytes(const can::Frame& a, const can::Frame& b) {
  if (a.id != b.id || a.dlc != b.dlc) return false;
  for (std::size_t i = 0; i < a.dlc && i < can::kMaxDlc; ++i) {
    if (a.data[i] != b.data[i]) return false;
  }
  return true;
}

bool near_step(float a, float b, float span, int bits) {
  const float step = span / static_cast<float>((1 << bits) - 1);
  return std::fabs(a - b) <= 1.01f * step + 1e-5f * span;
}

void check_decoders(const can::Frame& f, std::uint8_t motor_id, const Ranges& g) {
  {  // raw command: exact round trip
    const RawCommand sentinel{1, 2, 3, 4, 5};
    RawCommand c = sentinel;
    const Status s = decode_command_raw(f, motor_id, c);
    if (s != Status::kOk) {
      check(c == sentinel);
    } else {
      can::Frame again{};
      check(encode_command_raw(motor_id, c, again) == Status::kOk);
      check(same_bytes(again, f));
    }
  }
  {  // scaled command: within one step of the raw
    const Command sentinel{1, 2, 3, 4, 5};
    Command c = sentinel;
    const Status s = decode_command(f, motor_id, g, c);
    if (s != Status::kOk) {
      check(c == sentinel);
    } else {
      check(c.p_des_rad >= -g.p_max_rad && c.p_des_rad <= g.p_max_rad);
      check(c.kp_Nm_per_rad >= 0.0f && c.kp_Nm_per_rad <= g.kp_max_Nm_per_rad * 1.0001f);
      can::Frame again{};
      const Status e = encode_command(motor_id, c, g, again);
      check(e == Status::kOk || e == Status::kReservedPattern);
      if (e == Status::kOk) {
        Command twice{};
        check(decode_command(again, motor_id, g, twice) == Status::kOk);
        check(near_step(twice.p_des_rad, c.p_des_rad, 2 * g.p_max_rad, 16));
        check(near_step(twice.v_des_radps, c.v_des_radps, 2 * g.v_max_radps, 12));
        check(near_step(twice.kp_Nm_per_rad, c.kp_Nm_per_rad, g.kp_max_Nm_per_rad, 12));
        check(near_step(twice.kd_Nm_s_per_rad, c.kd_Nm_s_per_rad, g.kd_max_Nm_s_per_rad, 12));
        check(near_step(twice.t_ff_Nm, c.t_ff_Nm, 2 * g.t_max_Nm, 12));
      }
    }
  }
  {  // special frames
    Special s = Special::kSetZero;
    const Status st = decode_special(f, motor_id, s);
    if (st != Status::kOk) {
      check(s == Special::kSetZero);
    } else {
      can::Frame again{};
      check(encode_special(motor_id, s, again) == Status::kOk);
      check(same_bytes(again, f));
    }
  }
  {  // replies, raw and scaled, on the frame's own id as master
    const RawReply sentinel{9, 1, 2, 3, ReplyFormat::kCubeMars, 4, 5};
    RawReply r = sentinel;
    const Status s = decode_reply_raw(f, f.id, r);
    if (s != Status::kOk) {
      check(r == sentinel);
    } else {
      can::Frame again{};
      check(encode_reply_raw(r, f.id, again) == Status::kOk);
      check(same_bytes(again, f));
    }
    const Reply ysent{9, 1, 2, 3, ReplyFormat::kCubeMars, 4, 5, 6};
    Reply y = ysent;
    const Status ys = decode_reply(f, f.id, g, y);
    check(ys == s);
    if (ys != Status::kOk) {
      check(y == ysent);
    } else {
      check(y.p_rad >= -g.p_max_rad && y.p_rad <= g.p_max_rad);
      check(y.t_Nm >= -g.t_max_Nm && y.t_Nm <= g.t_max_Nm);
    }
  }
}

enum Op : std::uint8_t {
  kFrameToBus,    // a frame from the reader
  kFrameToMotor,  // a frame from the reader
  kRoute,         // the motor's replies to the bus, the bus's frames to the motor
  kAdvance,       // u16 us
  kCycle,         // begin_cycle, end_collection, joint_state, send_torques (3 torque codes)
  kStart,
  kEnable,
  kSafeStop,
  kDisable,
  kRelease,
  kFeedback,  // motor send_feedback: p, v codes
  kBusEvent,  // u8
  kOpCount,
};

double torque_from_code(std::uint8_t c) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr std::array<double, 8> special{
      std::numeric_limits<double>::quiet_NaN(),  kInf, -kInf, 1e300, -1e300,
      std::numeric_limits<double>::denorm_min(), -0.0, 6553.5};
  if (c & 0x80) return special[c & 7u];
  return (static_cast<int>(c) - 64) * 0.5;
}

void run_bus(Reader& r) {
  const std::array<JointConfig, 3> joints{
      JointConfig{1, kAk80_9}, JointConfig{2, kAk60_6, 2.0f, -1}, JointConfig{3, kAk70_10}};
  MitBusConfig bcfg;
  bcfg.feedback_tolerance_cycles = r.u8() & 7u;
  MitBus<double, 8> b(std::span<const JointConfig>(joints), bcfg);
  SimulatedMotorConfig mcfg;
  mcfg.motor_id = static_cast<std::uint8_t>(1 + (r.u8() % 3));
  mcfg.ranges = joints[mcfg.motor_id - 1u].ranges;
  mcfg.reply_format = static_cast<ReplyFormat>(6 + r.u8() % 3);
  mcfg.lockstep = (r.u8() & 1u) != 0;
  SimulatedMotor m(mcfg);
  bus::BusOutbox out;
  can::Outbox<32> mout;
  std::uint32_t now_us = r.u32();
  for (int steps = 0; steps < 64 && r.n > 0; ++steps) {
    const auto op = static_cast<Op>(r.u8() % kOpCount);
    switch (op) {
      case kFrameToBus: b.on_frame(read_frame(r), now_us, out); break;
      case kFrameToMotor: (void)m.on_frame(read_frame(r), now_us, mout); break;
      case kRoute:
        for (std::size_t i = 0; i < mout.size(); ++i) b.on_frame(mout[i], now_us, out);
        mout.clear();
        for (std::size_t i = 0; i < out.size(); ++i) (void)m.on_frame(out[i], now_us, mout);
        out.clear();
        break;
      case kAdvance:
        now_us += r.u16();
        m.tick(now_us);
        b.poll(now_us, out);
        break;
      case kCycle: {
        b.begin_cycle(now_us, out);
        check(b.end_collection(now_us) <= b.size());
        JointVector q, dq;
        if (b.joint_state(q, dq)) {
          for (int i = 0; i < 3; ++i) {
            const double lim =
                static_cast<double>(joints[static_cast<std::size_t>(i)].ranges.p_max_rad) /
                static_cast<double>(joints[static_cast<std::size_t>(i)].gear_ratio);
            check(std::isfinite(q[i]) && std::isfinite(dq[i]) && std::fabs(q[i]) <= lim * 1.0001);
          }
        }
        JointVector tau;
        for (int i = 0; i < 3; ++i) tau[i] = torque_from_code(r.u8());
        const std::uint32_t mask = b.send_torques(tau, now_us, out);
        check((mask & ~0b111u) == 0);
        break;
      }
      case kStart: b.start(now_us, out); break;
      case kEnable: b.start_enabling(now_us, out); break;
      case kSafeStop: (void)b.safe_stop(now_us, out); break;
      case kDisable: b.disable(now_us, out); break;
      case kRelease: b.release(now_us, out); break;
      case kFeedback: {
        const float p = static_cast<float>(static_cast<std::int16_t>(r.u16())) * 0.001f;
        const float v = static_cast<float>(static_cast<std::int16_t>(r.u16())) * 0.01f;
        const float t = m.applied_torque_Nm(p, v);
        check(std::isfinite(t) && std::fabs(t) <= mcfg.ranges.t_max_Nm);
        m.send_feedback(p, v, mout);
        break;
      }
      case kBusEvent: b.on_bus_event(static_cast<can::BusEvent>(r.u8() % 11)); break;
      case kOpCount: break;
    }
    // Every step queues at most one frame per joint (or per motor): flushed before overflow.
    if (out.size() > bus::kOutboxCapacity - 4) out.clear();
    if (mout.size() > 28) mout.clear();
    check(out.dropped() == 0 && mout.dropped() == 0);
    const std::uint8_t silent = b.first_silent_node();
    check(silent == 0 || silent == 1 || silent == 2 || silent == 3);
    const bus::DriveFault f = b.drive_fault();
    check(f.protocol == bus::Protocol::kMit && f.what != nullptr);
    check(f.node <= 3);
    check(b.faulted() == (f.kind != bus::FaultKind::kNone));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reader r{data, size};
  const can::Frame f = read_frame(r);
  const std::uint8_t motor_id = r.u8();
  check_decoders(f, motor_id, kAk80_9);
  check_decoders(f, motor_id, kAk70_10);
  run_bus(r);
  return 0;
}
