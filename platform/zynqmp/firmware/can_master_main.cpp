// minorctl-can-master: the firmware as a CAN master on the ZynqMP's Cortex-R5F. The paper's
// experiment with the proposed law over CiA 402 drives on CAN0 at 1 Mbit/s, in lockstep (each cycle
// waits for its drives' feedback), as `minorctl-ctrl --lockstep` runs it: against
// `minorctl-plant --lockstep` on the vcan that QEMU bridges CAN0 to (tools/scripts/firmware-hil).
// Prints the run's summary (the statistics minorctl-ctrl's table shows, each value also as its IEEE
// bits for the checks) and exits 0 when every sample ran and every bound held, 5 when a node never
// booted or its configuration failed, 6 after a safe stop.
#include <cstdint>

#include "can_master.hpp"
#include "minorctl/board/board.hpp"
#include "minorctl/zynqmp/can_controller.hpp"
#include "minorctl/zynqmp/cycle_clock.hpp"
#include "minorctl/zynqmp/mmio.hpp"

#ifndef MINORCTL_ZYNQMP_CAN_QEMU_LAYOUT
#define MINORCTL_ZYNQMP_CAN_QEMU_LAYOUT 1
#endif

namespace {

using namespace minorctl;
using board::print;
using board::print_line;

// CAN_REF_CLK of the ZCU102 reference design (IOPLL / 15); QEMU's model ignores the bit timing.
// A board with another clock sets it here: init() refuses a clock that gives no exact 1 Mbit/s.
constexpr std::uint32_t kCanRefClock_hz = 100'000'000;
// QEMU 7.2's model does not lay out the ID and data words as UG1085 does (can_registers.hpp); an
// image for the silicon is built with MINORCTL_ZYNQMP_CAN_QEMU_LAYOUT=0.
constexpr zynqmp::WordLayout kLayout = MINORCTL_ZYNQMP_CAN_QEMU_LAYOUT
                                           ? zynqmp::WordLayout::kQemu72Model
                                           : zynqmp::WordLayout::kUg1085;

void print_text_line(const board::TextBuffer<200>& line) {
  print(line.c_str());
  print("\n");
}

const char* outcome_name(firmware::CanMasterOutcome o) {
  switch (o) {
    case firmware::CanMasterOutcome::kDone: return "done";
    case firmware::CanMasterOutcome::kNotStarted: return "not started";
    case firmware::CanMasterOutcome::kSafeStopped: return "safe stop";
  }
  return "unknown";
}

// The values of minorctl-ctrl's summary table, exactly ("summary.<name> = <decimal> <bits>").
void print_summary(const RunSummary<3, 2>& s) {
  print_line("summary.samples", static_cast<std::int64_t>(s.samples));
  print_line("summary.peak_tau_norm_Nm", s.peak_tau_norm_Nm);
  print_line("summary.rms_tau_norm_Nm", s.rms_tau_norm_Nm());
  print_line("summary.min_abs_d12", s.smallest_abs_minor[0]);
  print_line("summary.min_abs_d13", s.smallest_abs_minor[1]);
  print_line("summary.min_abs_d23", s.smallest_abs_minor[2]);
  print_line("summary.minor_sign_changed", static_cast<std::int64_t>(s.minor_sign_changed));
  print_line("summary.final_task_err_m", s.final_task_err_m);
  print_line("summary.max_task_err_m", s.max_task_err_m);
  print_line("summary.worst_status", static_cast<std::int64_t>(s.worst_status));
  print_line("summary.stopped", static_cast<std::int64_t>(s.stopped));
}

// What CAN0 saw: the driver's counters and error counters, and what the master met on the way.
template <typename Can>
void print_can(Can& can0, const firmware::CanMasterResult& r) {
  board::TextBuffer<200> line;
  const zynqmp::ErrorCounters ec = can0.error_counters();
  line.put("can0: frames out ")
      .put_uint(can0.counters().frames_sent)
      .put(", in ")
      .put_uint(can0.counters().frames_received)
      .put(", TX FIFO full waits ")
      .put_uint(can0.counters().tx_full_waits)
      .put(", RX overflows ")
      .put_uint(can0.counters().rx_overflows)
      .put(", TEC ")
      .put_uint(ec.tec)
      .put(", REC ")
      .put_uint(ec.rec);
  if (r.bus_events > 0) line.put(", first bus event: ").put(can::to_string(r.first_bus_event));
  if (r.stale_frames + r.stale_events > 0) {
    line.put(", discarded before the run: ")
        .put_uint(r.stale_frames)
        .put(" frames, ")
        .put_uint(r.stale_events)
        .put(" events");
  }
  if (r.io_error != can::IoStatus::kOk)
    line.put(", receive failed: ").put(can::to_string(r.io_error));
  print_text_line(line);
}

// minorctl-ctrl's summary table (tools/run_log.hpp, summary_table<3, 2>), the same columns and
// formats, from TextBuffer instead of printf (which the heap guard keeps out of the image).
void print_table(const char* method, const RunSummary<3, 2>& s) {
  board::TextBuffer<200> line;
  line.put_padded("method", 15)
      .put(' ')
      .put_padded("peak|tau|", -10)
      .put(' ')
      .put_padded("rms|tau|", -10);
  for (const char* name : {"min|d12|", "min|d13|", "min|d23|"}) line.put(' ').put_padded(name, -9);
  line.put(' ')
      .put_padded("flip", -6)
      .put(' ')
      .put_padded("final_err", -11)
      .put(' ')
      .put_padded("max_err", -11)
      .put(" status");
  print_text_line(line);
  line.clear();
  line.put_padded(method, 15).put(' ');
  if (s.peak_tau_norm_Nm < 1e6) {
    line.put_fixed(s.peak_tau_norm_Nm, 1, 10).put(' ').put_fixed(s.rms_tau_norm_Nm(), 1, 10);
  } else {  // a diverging run: printf's %10.2e there, six digits here
    line.put_real(s.peak_tau_norm_Nm, 6).put(' ').put_real(s.rms_tau_norm_Nm(), 6);
  }
  for (int c = 0; c < 3; ++c) line.put(' ').put_fixed(s.smallest_abs_minor[c], 4, 9);
  line.put(' ')
      .put_padded(s.minor_sign_changed ? "yes" : "no", -6)
      .put(' ')
      .put_fixed(s.final_task_err_m, 4, 9)
      .put(" m ")
      .put_fixed(s.max_task_err_m, 4, 9)
      .put(" m ")
      .put(s.stopped ? "stopped" : to_string(s.worst_status));
  print_text_line(line);
}

}  // namespace

int main() {
  const PlanarScenario<double, 3> sc = paper_scenario<double>();
  firmware::CanMasterConfig cfg;

  zynqmp::CycleClock clock;
  zynqmp::Mmio can0_registers{zynqmp::kCan0Base};
  zynqmp::CanController<zynqmp::Mmio, zynqmp::CycleClock> can0(can0_registers, clock);
  zynqmp::CanConfig can_cfg;
  can_cfg.ref_clock_hz = kCanRefClock_hz;
  can_cfg.bitrate_bps = 1'000'000;
  can_cfg.layout = kLayout;
  board::TextBuffer<200> line;
  line.put("minorctl-can-master: Cortex-R5F, CAN0 at 1 Mbit/s (")
      .put(kLayout == zynqmp::WordLayout::kQemu72Model ? "QEMU 7.2 model's word layout"
                                                       : "UG1085 word layout")
      .put("), method ")
      .put(to_string(cfg.method))
      .put(", CiA 402 nodes 1-3, lockstep");
  print_text_line(line);
  const zynqmp::CanStatus init = can0.init(can_cfg);
  if (init != zynqmp::CanStatus::kOk) {
    line.clear();
    line.put("minorctl-can-master: error: CAN0 did not start: ").put(zynqmp::to_string(init));
    print_text_line(line);
    board::exit(board::ExitCode::kNotStarted);
  }

  firmware::CanMaster<decltype(can0), zynqmp::CycleClock> master(can0, clock, sc, cfg);
  const firmware::CanMasterResult r = master.run();

  if (r.outcome == firmware::CanMasterOutcome::kNotStarted) {
    line.clear();
    line.put("minorctl-can-master: error: node ")
        .put_uint(r.fault.node)
        .put(": ")
        .put(r.fault.what)
        .put(" (no boot-up, or its configuration failed, within ")
        .put_uint(cfg.boot_timeout_us / 1000u)
        .put(" ms)");
    print_text_line(line);
    print_can(can0, r);
    board::exit(board::ExitCode::kNotStarted);
  }
  if (r.outcome == firmware::CanMasterOutcome::kSafeStopped) {
    line.clear();
    line.put("minorctl-can-master: SAFE STOP: ");
    if (r.stop_verdict == bus::CycleVerdict::kLawFault) {
      line.put("law: ").put(to_string(cfg.method)).put(" returned ").put(to_string(r.law_status));
    } else if (r.stop_verdict == bus::CycleVerdict::kBoundCrossed) {
      line.put("supervision: ").put(to_string(master.cycle_torque().supervisor().breach().what));
    } else if (r.fault.node != 0) {
      line.put("node ")
          .put_uint(r.fault.node)
          .put(": ")
          .put(r.fault.what)
          .put(" (detail ")
          .put_hex(r.fault.detail)
          .put(")");
    } else {
      line.put("bus: ").put(r.fault.what);
    }
    line.put("; zero torque, quick stop and disable voltage sent");
    print_text_line(line);
  }

  print_table(to_string(cfg.method), r.summary);
  print_summary(r.summary);
  print_line("run.outcome", static_cast<std::int64_t>(r.outcome));
  print_line("run.enable_cycles", static_cast<std::int64_t>(r.enable_cycles));
  print_line("run.cycles", static_cast<std::int64_t>(r.cycles));
  print_line("run.ms", static_cast<std::int64_t>(r.run_us / 1000u));
  // The deepest stack since reset (painted by the start-up code), for docs/embedded.md.
  print_line("run.stack_peak_bytes", static_cast<std::int64_t>(board::stack_peak_bytes()));
  // minorctl-ctrl's "bus:" line.
  line.clear();
  line.put("bus: malformed frames ")
      .put_uint(r.malformed_frames)
      .put(", foreign frames ")
      .put_uint(r.foreign_frames)
      .put(", bus events ")
      .put_uint(r.bus_events)
      .put(", torque saturations (joint mask) ")
      .put_hex(r.torque_saturation_mask, 1)
      .put(", send failures ")
      .put_uint(r.send_failures)
      .put(", missed feedback ")
      .put_uint(r.missed_feedback_cycles)
      .put(", protocol cia402");
  print_text_line(line);
  print_can(can0, r);
  const Supervisor<double, 3>& sup = master.cycle_torque().supervisor();
  line.clear();
  line.put("supervision: ")
      .put(sup.breached()      ? "BOUND CROSSED"
           : r.summary.stopped ? "no bound crossed before the safe stop (see its cause)"
                               : "every bound held")
      .put("; ")
      .put_uint(static_cast<std::uint64_t>(sup.cycles()))
      .put(" cycles checked, near-singular ")
      .put_uint(static_cast<std::uint64_t>(sup.near_singular_cycles()))
      .put(", torque-saturated ")
      .put_uint(static_cast<std::uint64_t>(sup.saturated_cycles()));
  print_text_line(line);
  line.clear();
  line.put("minorctl-can-master: ").put(outcome_name(r.outcome));
  print_text_line(line);
  board::exit(r.outcome == firmware::CanMasterOutcome::kDone ? board::ExitCode::kSuccess
                                                             : board::ExitCode::kSafeStop);
}
