// minorctl-ctrl: the controller of an arm (--arm planar3|panda|iiwa14, --task position|pose: the
// scenario of tools/arm_choice.hpp), over CiA 402, ODrive CAN Simple or MIT-mode drives
// (--protocol; or --urdf FILE --base LINK --tip LINK, a 7-joint arm read at start, given --q0 and
// --accel), on one CAN bus or several (--iface vcan0,vcan1 --buses 0,0,1: one cycle serves
// every bus). bus::ControllerSequence runs it: bring-up (CiA 402: boot-up, SDO configuration, NMT
// start), enabling while the controller holds the arm, then the chosen law at the control rate
// (feedback in, law, torques out), hold, a ramp of the torque to zero, disable. Any fault gives
// the protocol's safe stop (zero torque, then quick stop and disable voltage / Estop and IDLE /
// exit motor mode) and a non-zero exit status naming the node and the cause. A supervisor (on by
// default, --no-supervision) watches the task error (and a pose task's orientation error), the
// joints' position, speed, commanded torque (within a spatial model's own limits too) and
// position steps, and how long the law stays near-singular or saturated; crossing a bound is a
// safe stop too, naming what and which joint. In real time a cycle that starts late or whose
// feedback is stale when its torque is due is an overrun (counted; a stale cycle's torque is not
// sent), and --max-overruns in a row stop the run the same way. With --no-supervision the bounds
// are measured, not enforced: the summary's status is `unsupervised` (never `ok`) and its
// supervision line names each bound crossed. The exit statuses are the --help footer's (main()).
// The run itself is run.hpp, one translation unit per arm type.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "minorctl/tools/command_line.hpp"
#include "minorctl/urdf/read_arm.hpp"
#include "run.hpp"

int main(int argc, char** argv) {
  using namespace minorctl;
  ctrl::CtrlOptions o;
  std::string method_name = "proposed";
  CLI::App app{
      "minorctl-ctrl: the controller, over CiA 402 (CST), ODrive CAN Simple or MIT-mode drives on "
      "SocketCAN",
      "minorctl-ctrl"};
  o.drives.add_to(app);
  app.add_option("--bitrate", o.bitrate,
                 "the buses' bit rate in bit/s, for the load in the summary (the interface's own "
                 "is set with ip link)")
      ->capture_default_str()
      ->check(CLI::Range(1e4, 1e7));
  app.add_option("--motor-torque-limit", o.motor_torque_limit_Nm,
                 "odrive: Set_Input_Torque is clamped to +-this, motor side, N m")
      ->capture_default_str()
      ->check(CLI::Range(1e-6, 1e9));
  app.add_option("--arm", o.arm.arm,
                 "planar3 (the paper's 3R) | panda | iiwa14 (the plant's --arm must match)")
      ->capture_default_str();
  app.add_option("--task", o.arm.task,
                 "position (tool point) | pose (position and orientation; spatial arms)")
      ->capture_default_str();
  app.add_option(
      "--urdf", o.arm.urdf,
      "a 7-joint arm from this URDF instead of --arm (with --base, --tip, --q0, --accel; "
      "the plant's must match)");
  app.add_option("--base", o.arm.base, "with --urdf: the chain's base link");
  app.add_option("--tip", o.arm.tip, "with --urdf: the chain's tip link, its frame the tool");
  app.add_option("--method", method_name, "proposed|khatib|hollerbach-suh|rdc")
      ->capture_default_str();
  app.add_option("--rate", o.rate_hz, "control rate in Hz")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 20000.0));
  app.add_flag("--lockstep", o.lockstep,
               "no wall clock: each cycle waits for the drives' feedback");
  o.scenario.add_to(app, false);
  o.supervision.add_to(app);
  app.add_option("--passes", o.passes, "traverse the line this many times, forth and back (soaks)")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000000));
  app.add_option("--csv", o.csv_path,
                 "write the run (minorctl-sim's columns plus cycle timing) to FILE "
                 "(kept in memory until the end; without it the run keeps no per-cycle log)");
  app.add_option("--boot-timeout", o.boot_timeout_s,
                 "wait this long for every node's boot-up or heartbeat, s")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 600.0));
  app.add_option("--tpdo-timeout", o.tpdo_timeout_s,
                 "feedback timeout in s: CiA 402 TPDO1, ODrive estimate age; the wait per cycle in "
                 "lockstep (0: 10 periods, 0.5 s in lockstep)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 60.0));
  app.add_option("--feedback-tolerance", o.feedback_tolerance_cycles,
                 "cycles in a row a joint's feedback may be missing (its last values stand in) "
                 "before the safe stop "
                 "(default 0; CiA 402 in real time: only --tpdo-timeout)")
      ->check(CLI::Range(0, 1000000));
  app.add_option("--hold", o.hold_s, "hold time after the trajectory, s")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 60.0));
  app.add_option("--ramp", o.ramp_s, "torque ramp to zero after the hold, s")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 60.0));
  app.add_option("--rt-priority", o.rt_priority, "SCHED_FIFO priority to request (0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0, 99));
  app.add_option(
         "--max-overruns", o.max_overruns,
         "real time: safe stop after this many overrun cycles in a row (a start later than "
         "--overrun-tolerance, or feedback older than a period when the torque is due; 0: never)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  app.add_option("--overrun-tolerance", o.overrun_tolerance_periods,
                 "real time: a cycle starting later than this many periods after its schedule is "
                 "an overrun")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1000.0));
  app.add_flag("!--no-summary", o.summary, "do not print the summary");
  app.footer(
      "Exit status: 0 done with every bound held (also with --no-supervision), 1 could not start "
      "(an interface, a node that never boots or answers, the configuration), 2 bad flags, 3 safe "
      "stop during the run, 4 done with --no-supervision and a bound crossed (the summary's status "
      "reads `unsupervised`, never `ok`).");
  if (const auto status = tools::parse_command_line(app, argc, argv, "minorctl-ctrl"))
    return *status;
  if (!parse_method(method_name, o.method)) {
    std::fprintf(stderr,
                 "minorctl-ctrl: error: --method: unknown method '%s' "
                 "(proposed|khatib|hollerbach-suh|rdc)\n",
                 method_name.c_str());
    return 2;
  }
  o.arm.arm_given = app.count("--arm") > 0;
  std::string error;
  if (!o.arm.build(error) || !tools::read_urdf_arm(o.arm, error)) {
    std::fprintf(stderr, "minorctl-ctrl: error: %s\n", error.c_str());
    return 2;
  }
  switch (o.arm.kind) {
    case tools::ArmKind::kPlanar3: return ctrl::run_planar3(o);
#if MINORCTL_CTRL_SPATIAL
    case tools::ArmKind::kSerial7Position: return ctrl::run_serial7<3>(o);
    case tools::ArmKind::kSerial7Pose: return ctrl::run_serial7<6>(o);
#else
    case tools::ArmKind::kSerial7Position:
    case tools::ArmKind::kSerial7Pose:
      std::fprintf(stderr,
                   "minorctl-ctrl: error: %s: built without the spatial arms "
                   "(MINORCTL_CTRL_SPATIAL=OFF)\n",
                   o.arm.name().c_str());
      return 2;
#endif
  }
  return 2;
}
