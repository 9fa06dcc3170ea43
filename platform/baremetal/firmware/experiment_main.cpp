// Experiment image: the paper's experiment (Sec. 4, gravity 9.81 m/s^2) in closed loop on the target,
// through CiA 402 frames on the loopback bus (closed_loop.hpp), for each law: prints per law its peak
// and summed |tau|, the smallest |minor| of each minor, the final and largest task error, the digest
// of the torque trajectory, the frames exchanged and the deepest stack of one control step; exits 0
// when the proposed law ran every sample without a fault (1 otherwise). The host reference build of
// this file (tests/target/checks) prints the same lines; the target checks compare them.
// MINORCTL_EXPERIMENT_LAWS (a bit per Method, default all four) selects the laws at build time.
#include <cstdint>

#include "closed_loop.hpp"
#include "minorctl/board/board.hpp"

#ifndef MINORCTL_EXPERIMENT_LAWS
#define MINORCTL_EXPERIMENT_LAWS 0xF
#endif

namespace {

using namespace minorctl;
using minorctl::board::print_line;
using minorctl::firmware::Scalar;

// "<law>.<name>": every line of a law carries its name, so the checks can tell the laws apart.
class Named {
 public:
  explicit Named(Method m) : law_(to_string(m)) {}
  const char* operator()(const char* name) {
    text_.clear();
    text_.put(law_).put('.').put(name);
    return text_.c_str();
  }

 private:
  const char* law_;
  board::TextBuffer<64> text_;
};

void print_result(const firmware::ExperimentResult& r) {
  Named n(r.method);
  print_line(n("completed"), static_cast<std::int64_t>(r.completed));
  print_line(n("worst_status"), static_cast<std::int64_t>(r.worst_status));
  print_line(n("bus_fault"), static_cast<std::int64_t>(r.bus_fault.fault));
  print_line(n("enable_cycles"), static_cast<std::int64_t>(r.enable_cycles));
  const auto& s = r.summary;
  print_line(n("samples"), static_cast<std::int64_t>(s.samples));
  print_line(n("peak_tau_norm_Nm"), s.peak_tau_norm_Nm);
  print_line(n("sum_tau_norm_Nm"), s.sum_tau_norm_Nm);
  print_line(n("min_abs_d12"), s.smallest_abs_minor[0]);
  print_line(n("min_abs_d13"), s.smallest_abs_minor[1]);
  print_line(n("min_abs_d23"), s.smallest_abs_minor[2]);
  print_line(n("minor_sign_changed"), static_cast<std::int64_t>(s.minor_sign_changed));
  print_line(n("final_task_err_m"), s.final_task_err_m);
  print_line(n("max_task_err_m"), s.max_task_err_m);
  board::print_hex(n("torque_digest_fnv1a"), r.torque_digest);
  print_line(n("can_frames"), static_cast<std::int64_t>(r.frames));
  print_line(n("can_frames_sync"), static_cast<std::int64_t>(r.sync_frames));
  print_line(n("can_frames_tpdo1"), static_cast<std::int64_t>(r.tpdo1_frames));
  print_line(n("can_frames_tpdo2"), static_cast<std::int64_t>(r.tpdo2_frames));
  print_line(n("can_frames_rpdo1"), static_cast<std::int64_t>(r.rpdo1_frames));
  print_line(n("can_frames_sdo"), static_cast<std::int64_t>(r.sdo_frames));
  print_line(n("can_frames_heartbeat"), static_cast<std::int64_t>(r.heartbeat_frames));
  print_line(n("can_frames_nmt"), static_cast<std::int64_t>(r.nmt_frames));
  print_line(n("can_frames_emcy"), static_cast<std::int64_t>(r.emcy_frames));
  print_line(n("torque_saturations"), static_cast<std::int64_t>(r.torque_saturations));
  print_line(n("rx_overruns"), static_cast<std::int64_t>(r.rx_overruns));
  print_line(n("step_stack_peak_bytes"), static_cast<std::int64_t>(r.step_stack_peak_bytes));
}

}  // namespace

int main() {
  print_line("scalar_bytes", static_cast<std::int64_t>(sizeof(Scalar)));
  const PlanarScenario<Scalar, firmware::kJoints> sc = paper_scenario<Scalar>(Scalar(9.81));
  print_line("samples_per_law", static_cast<std::int64_t>(sc.sample_count()));
  bool ok = true;
  for (Method m : kAllMethods) {
    if (((MINORCTL_EXPERIMENT_LAWS >> static_cast<unsigned>(m)) & 1u) == 0) continue;
    firmware::ClosedLoop loop(sc, m);
    const firmware::ExperimentResult r = loop.run(/*measure_stack=*/true);
    print_result(r);
    if (m == Method::kProposed) ok = ok && r.completed && r.rx_overruns == 0;
  }
  print_line("stack_peak_bytes", static_cast<std::int64_t>(board::stack_peak_bytes()));
  board::print(ok ? "EXPERIMENT PASSED\n" : "EXPERIMENT FAILED\n");
  if (!ok) board::exit(board::ExitCode::kCheckFailed);
  return 0;
}
