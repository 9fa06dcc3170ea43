#!/usr/bin/python3
"""Hardware-in-the-loop cases: minorctl-ctrl against minorctl-plant over a vcan interface.

  hil_test.py --plant P --ctrl C --sim S --bound B --work DIR <case> [args]

Cases (docs/hil.md explains each and what it checks):
  lockstep METHOD    lockstep closed loop against minorctl-sim and the quantisation bound
  realtime RATE      real-time closed loop at RATE Hz completes; timing printed
  plant-killed       SIGKILL of the plant mid-run: the controller safe-stops, exit 3
  ctrl-killed        SIGKILL of the controller mid-run: every drive faults (EMCY 0x8250), torque 0
  malformed          malformed and unknown frames injected with cansend: counted, both keep running
  error-frame KIND   an error frame (passive|bus-off) injected: the controller safe-stops, exit 3
  bad-iface          a wrong interface name: both programs exit 1 naming it
  never-boots        --nodes 1,2,9 against drives 1,2,3: "node 9 never booted", exit 1
  tshark             a candump -l recording decodes in tshark's CANopen dissector, nothing malformed
  impaired SPEC      the controller on vcan4, minorctl-impair between it and the plant on vcan3:
                     SPEC is KIND=RATE[,tolerance=K][,rt=HZ][,seed=S] (KIND: drop, duplicate,
                     reorder, corrupt, delay; or silence=ID: every frame of ID lost, e.g. 0x182,
                     node 2's feedback); the run either tracks (path error against
                     minorctl-sim within the bound) or safe-stops, every drive ends stopped, a
                     missing feedback is acted on within 3 cycles of its tolerance; prints a ROW
  soak MODE=MINUTES  a long run, not in the test suite (tools/scripts/soak): MODE lockstep (MINUTES
                     of simulated time) or rt (MINUTES of wall clock, only on a kernel with vcan);
                     the line forth and back, resident memory sampled, no fault, counters consistent
  late-first-reply P[:S[:H]]
                     the plant's first replies held 30 ms (P = cia402, odrive, mit): the lockstep run
                     passes every check of the lockstep case; held S seconds, past the protocol's
                     answer timeout: the controller stops at bring-up naming the node, exit 1;
                     ODrive with heartbeats every H seconds (one comes before the hold): the
                     silence after it stops the run naming the node, exit 3
  stall              SIGSTOP of the real-time controller for 50 ms: the drives' RPDO timeout fires,
                     no torque computed before the stall goes out after it, both report it, exit 3
  protocol P:WHAT    the same for ODrive (P = odrive) and MIT-mode (P = mit) drives: WHAT is
                     lockstep (against minorctl-sim within that protocol's quantisation bound),
                     plant-killed (safe stop naming the joint), ctrl-killed (the drives' own
                     watchdog: ODrive IDLE with WATCHDOG_TIMER_EXPIRED, MIT limp), never-answers
                     (a clear error, exit 1), malformed (counted and ignored, the run completes)
                     or clamped (MIT only: motors whose t_max is below the law's torque; the
                     supervisor stops the run after the saturation bound, naming the joint)
  twobus P:WHAT      two buses (the bus and SECOND_IFACE, vcan5), joints 1-2 on the first and 3 on
                     the second, P = cia402, odrive or mit (MIT reuses motor id 1 on the second bus):
                     WHAT is lockstep (every column of the run equals the one-bus run, bit for
                     bit; each bus carries only its own joints' frames; the summary has a line per
                     bus) or plant-killed (the safe stop names the bus and reaches both buses)
  spatial A:P:B:R    the 7-joint arm A (panda, iiwa14, or arm7: tests/urdf/arm7.urdf through --urdf in
                     every program), tool-point task, over protocol P on B buses
                     (the bus, vcan5, vcan6, vcan7; the joints split in order) at R Hz in lockstep:
                     every sample within the quantisation bound of minorctl-sim, equal to the
                     bus-rounding model, every supervision bound held (the model's joint limits
                     among them), each bus carrying only its own joints' frames
  spatial-mujoco A:P:B:R  the same with the plant's arm in MuJoCo (--engine mujoco), then with a
                     1 kg payload the controller does not know: the default bounds hold (exit 0,
                     every bound held) and a task-error bound of half the offline error is crossed
                     (exit 3, the stop and the summary name it)
  spatial-mujoco-nominal A:P:B:R  the spatial case with the plant's arm in MuJoCo (for arm7: MuJoCo
                     loading the user's URDF)

  firmware WHAT      the Cortex-R5F CAN master (--firmware IMAGE, run by --zynqmp-run under QEMU's ZCU102
                     with CAN0 bridged to the bus) against minorctl-plant --lockstep: WHAT is
                     lockstep (the run matches minorctl-ctrl's lockstep run within the quantisation
                     bound: every plant step, peak |tau|, the path error; its candump decodes cleanly
                     in tshark), plant-killed (the firmware safe-stops, exit 6, naming a node) or
                     no-drives (no plant: exit 5 naming a node that never came up)

Exit status: 0 passed, 1 failed, 77 skipped (no vcan, no AF_CAN, a missing tool; the reason is
printed). The bus is vcan3 when it exists (tools/scripts/hil-tests makes it), else
$MINORCTL_TEST_IFACE (default vcan0).
"""
import argparse
import glob
import math
import os
import re
import shutil
import signal
import socket
import struct
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "scripts"))
import run_data  # noqa: E402  (tools/scripts: the CSV reading every script shares)

SKIP = 77
# MIT ranges for the paper's arm: the AK presets' +-18..25 N m cannot hold 10 kg rods of 1 m, so
# the tests use motors of the same encoding with a wider torque range (docs/hil.md).
MIT_RANGES = "12.5,50,600"
PROTOCOL_FLAGS = {"cia402": [], "odrive": ["--protocol", "odrive"], "mit": ["--protocol", "mit", "--mit-ranges", MIT_RANGES]}
METHODS = ["proposed", "khatib", "hollerbach-suh", "rdc"]
JOINT_COLS = ["q1", "q2", "q3", "dq1", "dq2", "dq3", "tau1", "tau2", "tau3"]
failures = []


def check(ok, what):
    print(("ok: " if ok else "FAIL: ") + what, flush=True)
    if not ok:
        failures.append(what)
    return ok


def skip(reason):
    print("SKIPPED: " + reason, flush=True)
    sys.exit(SKIP)


def need_vcan():
    reason = os.environ.get("MINORCTL_VCAN_UNAVAILABLE")
    if reason:
        skip("no vcan interface: " + reason)
    try:
        s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
        s.close()
    except OSError as e:
        skip("socket(AF_CAN) failed (%s): this kernel has no SocketCAN; run through tools/scripts/hil-tests" % e.strerror)
    for name in ["vcan3", os.environ.get("MINORCTL_TEST_IFACE", "vcan0")]:
        if os.path.exists("/sys/class/net/" + name):
            return name
    print("FAIL: AF_CAN works but there is neither vcan3 nor $MINORCTL_TEST_IFACE; run through tools/scripts/hil-tests")
    sys.exit(1)


def need_tool(name, package):
    if shutil.which(name) is None:
        skip("no %s (Debian package %s)" % (name, package))


def load_csv(path):
    """The complete rows of a CSV as dicts; a missing, empty or truncated file is named (the checks
    on the rows then fail with their own message, not a traceback)."""
    rows = run_data.read_rows(path)
    if rows.problem and rows.problem != "no samples (the header only)":
        print("info: %s: %s" % (path, rows.problem), flush=True)
    return rows.dicts()


# ---------------------------------------------------------------------------------------------
class Bus:
    """A raw CAN socket that records every frame (and error frames) with a monotonic timestamp."""

    CAN_ERR_FLAG = 0x20000000
    FMT = "=IB3x8s"

    def __init__(self, iface, on_frame=None):
        """on_frame(can_id, raw): called for every received frame, on the receive thread."""
        self.on_frame = on_frame
        self.sock = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
        self.sock.setsockopt(socket.SOL_CAN_RAW, getattr(socket, "CAN_RAW_ERR_FILTER", 2), 0x1FFFFFFF)
        self.sock.bind((iface,))
        self.sock.settimeout(0.05)
        self.frames = []  # (t_monotonic, can_id, data)
        self.lock = threading.Lock()
        self.running = True
        self.thread = threading.Thread(target=self._rx, daemon=True)
        self.thread.start()

    def _rx(self):
        while self.running:
            try:
                raw = self.sock.recv(16)
            except socket.timeout:
                continue
            except OSError:
                return
            can_id, dlc, data = struct.unpack(self.FMT, raw)
            with self.lock:
                self.frames.append((time.monotonic(), can_id, data[:dlc]))
            if self.on_frame is not None:
                self.on_frame(can_id, raw)

    def send(self, can_id, data):
        self.sock.send(struct.pack(self.FMT, can_id, len(data), bytes(data).ljust(8, b"\0")))

    def snapshot(self):
        with self.lock:
            return list(self.frames)

    def wait_for(self, pred, timeout_s):
        """Waits until a recorded frame satisfies pred(can_id, data); returns its time or None."""
        deadline = time.monotonic() + timeout_s
        seen = 0
        while time.monotonic() < deadline:
            frames = self.snapshot()
            for t, i, d in frames[seen:]:
                if pred(i, d):
                    return t
            seen = len(frames)
            time.sleep(0.01)
        return None

    def close(self):
        self.running = False
        self.thread.join()
        self.sock.close()


def is_running_rpdo(can_id, data):
    """An RPDO1 of node 1 with controlword enable operation: the controller runs its law."""
    return can_id == 0x201 and len(data) == 4 and struct.unpack("<Hh", data)[0] == 0x000F


# ---------------------------------------------------------------------------------------------
class Hil:
    def __init__(self, args, iface):
        self.a = args
        self.iface = iface
        self.work = os.path.join(args.work, args.case + ("-" + args.arg if args.arg else ""))
        shutil.rmtree(self.work, ignore_errors=True)
        os.makedirs(self.work)
        self.plant_proc = None

    def path(self, name):
        return os.path.join(self.work, name)

    def start_plant(self, *flags, log=None):
        cmd = [self.a.plant] + self.iface_flags(flags) + list(flags)
        if log:
            cmd += ["--log", self.path(log)]
        # Each plant its own files (the duplicate-node case runs two at once).
        self.plants = getattr(self, "plants", 0) + 1
        suffix = "" if self.plants == 1 else ".%d" % self.plants
        self.plant_err = self.path("plant%s.stderr" % suffix)
        ready = self.path("plant%s.ready" % suffix)
        cmd += ["--ready-file", ready]
        print("$ " + " ".join(cmd), flush=True)
        self.plant_proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=open(self.plant_err, "w"))
        # Up once its --ready-file exists (written after its boot-up frames).
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline and self.plant_proc.poll() is None:
            if os.path.exists(ready):
                return
            time.sleep(0.02)
        check(False, "minorctl-plant came up (its --ready-file; stderr: %s)" % open(self.plant_err).read().strip())

    def stop_plant(self):
        """SIGTERM; returns (exit status, stderr text, per-node report {node: (state, torque)})."""
        p = self.plant_proc
        if p.poll() is None:
            p.send_signal(signal.SIGTERM)
        try:
            rc = p.wait(timeout=20)
        except subprocess.TimeoutExpired:
            p.kill()
            rc = p.wait()
        err = open(self.plant_err).read()
        nodes = {int(n): (int(s), int(t)) for n, s, t in
                 re.findall(r"node (\d+): state (\d+), torque (-?\d+) permille", err)}
        print("plant stderr:\n" + err.rstrip(), flush=True)
        return rc, err, nodes

    def iface_flags(self, flags):
        """--iface the bus, unless the flags name their own interfaces (repeated --iface options add buses)."""
        return [] if "--iface" in flags else ["--iface", self.iface]

    def ctrl_cmd(self, *flags):
        return [self.a.ctrl] + self.iface_flags(flags) + list(flags)

    def run_ctrl(self, *flags, timeout_s=240):
        cmd = self.ctrl_cmd(*flags)
        print("$ " + " ".join(cmd), flush=True)
        t0 = time.monotonic()
        try:
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s)
        except subprocess.TimeoutExpired as e:
            check(False, "minorctl-ctrl finished within %d s" % timeout_s)
            return 124, e.stdout or "", e.stderr or "", time.monotonic() - t0
        dt = time.monotonic() - t0
        self.last_ctrl_out = r.stdout
        print("ctrl exit %d after %.2f s\nctrl stdout:\n%s\nctrl stderr:\n%s" % (r.returncode, dt, r.stdout.rstrip(),
                                                                                r.stderr.rstrip()), flush=True)
        return r.returncode, r.stdout, r.stderr, dt


def ctrl_output(ctrl, timeout_s):
    """The controller's stdout and stderr once it exits; killed past timeout_s."""
    try:
        return ctrl.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        ctrl.kill()
        return ctrl.communicate()


def plant_counter(err, name):
    m = re.search(name + r" (\d+)", err)
    return int(m.group(1)) if m else -1


def ctrl_counter(out, name):
    m = re.search(r"bus: .*" + name + r" (\d+)", out)
    return int(m.group(1)) if m else -1


# ---------------------------------------------------------------------------------------------
def compare_with_bound(sim, ctrl, bound, model, n, cols, method, dt, same_plant=True):
    """Sample by sample: |ctrl - sim| <= B_i = 2 * (running max of the ensemble envelope), and the
    run equals the bus-rounding model. For the baselines only over the prefix where that bound is
    below 2 % of the running peak |tau| (beyond it they are chaotic: the ensemble itself spreads as
    wide as the signal)."""
    taus = [k for k in cols if k.startswith("tau")]
    run_env = {k: 0.0 for k in cols}
    peak_tau = 0.0
    max_d = {k: 0.0 for k in cols}
    max_b = {k: 0.0 for k in cols}
    worst = {k: (0.0, 0) for k in cols}
    max_model = 0.0
    prefix = n
    for i in range(n):
        for k in cols:
            run_env[k] = max(run_env[k], float(bound[i]["e_" + k]))
        peak_tau = max(peak_tau, float(sim[i]["tau_norm"]))
        if method != "proposed" and max(run_env[k] for k in taus) * 2 > 0.02 * peak_tau:
            prefix = i
            break
        for k in cols:
            d = abs(float(ctrl[i][k]) - float(sim[i][k]))
            b = 2 * run_env[k]
            max_d[k] = max(max_d[k], d)
            max_b[k] = max(max_b[k], b)
            if b > 0 and d / b > worst[k][0]:
                worst[k] = (d / b, i)
            m = float(model[i][k])
            max_model = max(max_model, abs(float(ctrl[i][k]) - m) / (1e-9 + abs(m)))
    print("compared %d of %d samples (t <= %.3f s)" % (prefix, n, (prefix - 1) * dt))
    print("%-5s %12s %12s %10s" % ("", "max|hil-sim|", "max bound", "worst d/B"))
    for k in cols:
        print("%-5s %12.3g %12.3g %10.3f (t=%.3f s)" % (k, max_d[k], max_b[k], worst[k][0], worst[k][1] * dt))
    if method == "proposed":
        check(prefix == n, "proposed: the whole trajectory is compared")
    else:
        check(prefix >= 5, "%s: at least 5 samples before the loop turns chaotic (got %d)" % (method, prefix))
    check(all(worst[k][0] <= 1.0 for k in cols), "%s: |hil - sim| <= bound at every compared sample" % method)
    if not same_plant:
        # Another engine (MuJoCo) agrees with the model's to ~1e-12, not to the bit: a rounding to the
        # bus's increments can go the other way, so only the bound above applies.
        print("info: %s: against the bus-rounding model (the own engine) max rel diff %.2g" % (method, max_model))
        return
    check(max_model <= 1e-6, "%s: the run equals the bus-rounding model over the compared samples (max rel diff %.2g)"
          % (method, max_model))


def case_lockstep(h, method, proto="cia402", plant_extra=()):
    """Lockstep over vcan against minorctl-sim, within the bound measured by hil-quantisation-bound."""
    a = h.a
    flags = PROTOCOL_FLAGS[proto]
    sim_dir = h.path("sim")
    subprocess.run([a.sim, "--method", method, "--csv", sim_dir], check=True, stdout=subprocess.DEVNULL)
    # The model run holds the arm for as many periods as the plant integrates while the drives
    # enable: CiA 402 two (its enabling sequence), ODrive and MIT one (closed loop / motor mode is
    # entered before the first cycle).
    bound_flags = ["--protocol", proto, "--model-hold", "2" if proto == "cia402" else "1"]
    if proto == "mit":
        bound_flags += ["--mit-ranges", MIT_RANGES]
    subprocess.run([a.bound, "--method", method, "--out", h.path("bound.csv"), "--model", h.path("model.csv")] + bound_flags,
                   check=True)
    h.start_plant("--lockstep", *flags, *plant_extra, log="plant.csv")
    # The baselines leave any sane bound on this line (peak |dq_j| 21-147 rad/s, |tau_j| 5-204 kN m;
    # the case "supervision" shows the stop): compared with the simulator unsupervised.
    supervision = [] if method == "proposed" else ["--no-supervision"]
    rc, out, err, wall = h.run_ctrl("--lockstep", "--method", method, "--csv", h.path("ctrl.csv"), *supervision, *flags)
    prc, perr, nodes = h.stop_plant()
    row = next((l.split() for l in out.splitlines() if l.startswith(method + " ")), [])
    if method == "proposed":
        check(rc == 0, "minorctl-ctrl --lockstep --method %s %s exits 0 (got %d)" % (method, " ".join(flags), rc))
        check("supervision: every bound held" in out, "the proposed run stays within the default supervision bounds")
        check(row[-1:] == ["ok"], "the summary's row reads 'ok' (%s)" % " ".join(row))
    else:
        # Unsupervised, they cross bounds: exit 4, never `ok`, and the summary names the bounds.
        check(rc == 4, "minorctl-ctrl --lockstep --method %s --no-supervision %s completes off its bounds: exit 4 (got %d)"
              % (method, " ".join(flags), rc))
        check(row[-1:] == ["unsupervised"], "the summary's row reads 'unsupervised', not ok (%s)" % " ".join(row))
        sup = next((l for l in out.splitlines() if l.startswith("supervision:")), "")
        check("BOUNDS CROSSED" in sup and re.search(r"crossed, each at its first time: .*against the bound", sup) is not None,
              "the supervision line names the bounds it crossed (%s)" % sup)
    check("SAFE STOP" not in err, "no safe stop")
    check(prc == 0, "minorctl-plant exits 0 on SIGTERM")
    if proto == "cia402":
        check(plant_counter(perr, "drive faults") == 0, "no drive fault")
    check(plant_counter(perr, "malformed frames") == 0 and ctrl_counter(out, "malformed frames") == 0,
          "no malformed frame on either side")
    if rc not in (0, 4):
        return
    sim = load_csv(os.path.join(sim_dir, method + ".csv"))
    ctrl = load_csv(h.path("ctrl.csv"))
    plant = load_csv(h.path("plant.csv"))
    bound = load_csv(h.path("bound.csv"))
    model = load_csv(h.path("model.csv"))
    n = len(sim)
    hold = int(round(0.2 / 0.002))
    check(len(ctrl) == n + hold, "ctrl CSV has the trajectory's %d samples plus %d of hold (got %d)"
          % (n, hold, len(ctrl)))
    check(all(abs(float(ctrl[i]["t"]) - float(sim[i]["t"])) < 1e-9 for i in range(min(n, len(ctrl)))),
          "ctrl and sim sample at the same times")
    n = min(n, len(ctrl))

    # t = 0: the plant starts at q0 (its first row is a braked step), the sim's first row is q0.
    q0 = [float(sim[0]["q%d" % j]) for j in (1, 2, 3)]
    if proto == "cia402":
        check(all(abs(float(plant[0]["q%d" % j]) - q0[j - 1]) < 1e-8 for j in (1, 2, 3)) and plant[0]["braked_mask"] == "7",
              "the plant starts braked at q0 = sim's first row %s" % q0)
    else:  # the drives are in torque control at the plant's first step (the first command's)
        check(all(abs(float(plant[0]["q%d" % j]) - q0[j - 1]) < 1e-4 for j in (1, 2, 3)) and plant[0]["braked_mask"] == "0",
              "the plant's first step starts at q0 = sim's first row %s, in torque control" % q0)
    b0 = {k: 2 * float(bound[0]["e_" + k]) for k in JOINT_COLS}
    d0 = {k: abs(float(ctrl[0][k]) - float(sim[0][k])) for k in JOINT_COLS}
    check(all(d0[k] <= b0[k] for k in JOINT_COLS),
          "ctrl t=0 row equals the sim's first row within the bound at t=0 (measurement rounding + hold): " +
          ", ".join("%s %.2g<=%.2g" % (k, d0[k], b0[k]) for k in JOINT_COLS))

    compare_with_bound(sim, ctrl, bound, model, n, JOINT_COLS, method, 0.002)
    print("info: protocol %s" % proto)
    # Information: the full run against the model (bit-identical on x86-64 even where chaotic).
    full = max(abs(float(ctrl[i][k]) - float(model[i][k])) / (1e-9 + abs(float(model[i][k])))
               for i in range(min(n, len(model))) for k in JOINT_COLS)
    print("info: whole run vs the bus-rounding model: max relative difference %.3g" % full)
    peak_c = max(float(r["tau_norm"]) for r in ctrl[:n])
    peak_s = max(float(r["tau_norm"]) for r in sim)
    print("info: peak |tau| hil %.1f, sim %.1f; lockstep wall time %.1f s" % (peak_c, peak_s, wall))


def case_realtime(h, rate):
    period = 1.0 / float(rate)
    uml = os.environ.get("MINORCTL_VCAN_RUNNER") == "uml"
    plant_flags, ctrl_flags = [], []
    if uml:
        # One emulated CPU for plant and controller: a SCHED_FIFO controller would starve the
        # plant, and the emulator stalls for tens of ms under load, so the timeouts are widened.
        plant_flags = ["--rpdo-timeout", str(int(round(0.5 / period)))]
        ctrl_flags = ["--rt-priority", "0", "--tpdo-timeout", "1"]
    h.start_plant("--period", "%.6f" % period, *plant_flags)
    rc, out, err, wall = h.run_ctrl("--rate", rate, "--method", "proposed", "--csv", h.path("ctrl.csv"), *ctrl_flags)
    prc, perr, nodes = h.stop_plant()
    timing = [l for l in out.splitlines() if l.startswith("cycle timing")]
    print("TIMING %s Hz: %s" % (rate, timing[0] if timing else "(no cycle timing line)"))
    m = re.search(r"(\d+) cycles, .*deadline misses (\d+)", timing[0] if timing else "")
    if uml and rc == 3 and "SAFE STOP: overrun:" in err:
        skip("user-mode Linux stalled the controller for several periods in a row (the overrun stop, see "
             "its message above): a real-time run means nothing here; run it on a kernel with vcan")
    if uml and rc == 3 and m and int(m.group(2)) > 0.1 * int(m.group(1)):
        skip("user-mode Linux could not hold %s Hz on this machine (%s of %s deadlines missed, see the timing "
             "above): a real-time run means nothing here; run it on a kernel with vcan" % (rate, m.group(2), m.group(1)))
    stale = re.search(r"stale cycles (\d+)", timing[0] if timing else "")
    if uml and rc == 3 and m and stale and int(stale.group(1)) > 0.1 * int(m.group(1)):
        stop = next((l for l in err.splitlines() if "SAFE STOP" in l), "")
        skip("user-mode Linux starved the plant: %s of %s cycles without its feedback (the timing above); the "
             "controller stopped (%s): a real-time run means nothing here; run it on a kernel with vcan"
             % (stale.group(1), m.group(1), stop.strip()))
    check(rc == 0, "real time at %s Hz completes the trajectory: exit 0 (got %d)" % (rate, rc))
    check("SAFE STOP" not in err, "no safe stop")
    check(plant_counter(perr, "drive faults") == 0, "no drive fault")
    if rc != 0:
        return
    rows = load_csv(h.path("ctrl.csv"))
    expected = int(round(3.0 / period)) + 1 + int(round(0.2 / period))
    check(len(rows) == expected, "ctrl CSV has %d samples (got %d)" % (expected, len(rows)))
    per = [float(r["period_us"]) for r in rows[1:]]
    comp = [float(r["compute_us"]) for r in rows]
    per.sort()
    comp.sort()
    print("TIMING %s Hz from the CSV: period mean %.1f us, p50 %.1f, p99 %.1f, max %.1f; compute p50 %.1f us, "
          "p99 %.1f, max %.1f; runner %s" % (rate, sum(per) / len(per), per[len(per) // 2], per[int(len(per) * 0.99)],
                                             per[-1], comp[len(comp) // 2], comp[int(len(comp) * 0.99)], comp[-1],
                                             os.environ.get("MINORCTL_VCAN_RUNNER", "?")))
    check(bool(timing), "the controller prints its cycle timing")


def case_supervision(h):
    """Hollerbach-Suh's law leaves the line (peak |tau_j| 204 kN m): with the default bounds the
    controller stops before that torque goes out, names the bound and the joint, and exits 3."""
    h.start_plant("--lockstep")
    rc, out, err, wall = h.run_ctrl("--lockstep", "--method", "hollerbach-suh", "--csv", h.path("ctrl.csv"))
    # The safe stop's last frames may still wait in the plant's socket when the controller exits (a
    # loaded machine): give the plant time to act on them before it is stopped.
    time.sleep(0.5)
    prc, perr, nodes = h.stop_plant()
    check(rc == 3, "minorctl-ctrl exits 3 when a bound is crossed (got %d)" % rc)
    m = re.search(r"SAFE STOP: supervision: (.*?): joint (\d), (\S+) against the bound (\S+), at t = (\S+) s", err)
    check(m is not None, "the safe stop names the bound, the joint and the values")
    check("supervision: BOUND CROSSED" in out, "the summary says a bound was crossed")
    row = [l for l in out.splitlines() if l.startswith("hollerbach-suh")]
    check(bool(row) and row[0].split()[-1] == "stopped", "the summary's row reads 'stopped', not ok (%s)" % row)
    if m:
        value, bound = abs(float(m.group(3))), float(m.group(4))
        check(value > bound, "the reported value (%g) is beyond the bound (%g)" % (value, bound))
        rows = load_csv(h.path("ctrl.csv"))
        t_stop = float(m.group(5))
        check(rows and float(rows[-1]["t"]) < t_stop + 1e-9, "no row logged after the stop (last %s, stop %.3f)"
              % (rows[-1]["t"] if rows else "-", t_stop))
        peak = max(abs(float(r["tau%d" % j])) for r in rows for j in (1, 2, 3))
        check(peak <= 1000.0, "no commanded |tau_j| above the default 1000 N m went out (peak logged %.1f)" % peak)
    for node in (1, 2, 3):
        check(nodes.get(node, (None, None))[1] == 0, "plant: node %d ends with zero torque (got %s)" % (node, nodes.get(node)))


class SecondDrive:
    """A second drive answering to `node`'s id in cyclic operation: every SYNC gets a TPDO1 from it
    too, a copy of the last one the real drive sent (so its values alone look plausible)."""

    def __init__(self, iface, node):
        self.tpdo1 = 0x180 + node
        self.last = None
        self.sent = 0
        self.bus = Bus(iface, on_frame=self._on_frame)

    def _on_frame(self, can_id, raw):
        if can_id == self.tpdo1:
            self.last = raw
        elif can_id == 0x080 and self.last is not None:
            self.bus.sock.send(self.last)
            self.sent += 1

    def close(self):
        self.bus.close()


def case_duplicate_node(h):
    """Two drives answer to one node id (a wiring or configuration mistake). The controller must not
    finish the run with status ok. A second set of drives at start-up garbles the SDO configuration
    (exit 1, naming a node); a second drive that answers only in cyclic operation sends a second
    TPDO1 per SYNC, which the controller takes as a duplicate node id within 3 cycles (exit 3)."""
    # 1. A second drive answering SYNCs for node 2 once the run is on.
    h.start_plant("--lockstep")
    second = SecondDrive(h.iface, 2)
    rc, out, err, wall = h.run_ctrl("--lockstep", "--method", "proposed", timeout_s=120)
    second.close()
    h.stop_plant()
    check(rc == 3, "with a second TPDO1 per SYNC from node 2 the controller safe-stops, exit 3 (got %d)" % rc)
    check("SAFE STOP: node 2: more TPDO1s than SYNCs from one node" in err,
          "the message names node 2 and the duplicate feedback")
    print("info: the second drive sent %d TPDO1s before the stop" % second.sent)
    # The master stops at the third surplus frame it receives (canopen_cia402_bus_test checks that exactly); here
    # the responder is a Python thread beside a loaded emulated kernel, whose frames can queue up
    # behind the SYNCs, so only "early in the run" is checked: within 50 of the run's 1601 cycles
    # (measured: 3 idle, 6 beside a build, 11 once in the whole HIL tier's run).
    check(0 < second.sent <= 50, "the stop came early: the second drive had sent %d TPDO1s (at most 50)" % second.sent)

    # 2. Two whole sets of drives with ids 1-3.
    h.start_plant("--lockstep")
    first = h.plant_proc
    first_err = h.plant_err
    h.start_plant("--lockstep")  # the second set of drives, same ids
    second = h.plant_proc
    rc, out, err, wall = h.run_ctrl("--lockstep", "--method", "proposed", "--boot-timeout", "5", timeout_s=120)
    for p in (first, second):
        if p.poll() is None:
            p.send_signal(signal.SIGTERM)
        try:
            p.wait(timeout=20)
        except subprocess.TimeoutExpired:
            p.kill()
    print("first plant stderr:\n" + open(first_err).read().rstrip())
    check(rc != 0, "minorctl-ctrl does not exit 0 with two drives per node id (got %d)" % rc)
    check(re.search(r"node \d", err) is not None, "its message names a node")
    check("supervision: every bound held" not in out, "it does not report a supervised success")


def kill_plant_mid_run(h, cmd, bus, started, who, wait_s=60, exit_wait_s=30):
    """Runs cmd against the plant; SIGKILLs the plant 0.5 s after started(can_id, data) shows on the
    bus; returns (exit status, stdout, stderr, seconds from the kill to the exit)."""
    print("$ " + " ".join(cmd), flush=True)
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    check(bus.wait_for(started, wait_s) is not None, "the %s reached cyclic operation" % who)
    time.sleep(0.5)
    t_kill = time.monotonic()
    h.plant_proc.kill()
    h.plant_proc.wait()
    out, err = ctrl_output(proc, exit_wait_s)
    t_exit = time.monotonic()
    time.sleep(0.1)
    bus.close()
    print("%s exit %d, %.3f s after the kill\nstdout:\n%s\nstderr:\n%s" % (who, proc.returncode, t_exit - t_kill,
                                                                        out.rstrip(), err.rstrip()), flush=True)
    return proc.returncode, out, err, t_exit - t_kill


def check_cia402_stop_after_feedback(frames, who):
    """After the last TPDO1, quick stop / disable voltage RPDO1s with zero torque; returns the delay
    from the last TPDO1 to the first of them (None if there is none)."""
    last_tpdo = max((t for t, i, d in frames if 0x181 <= i <= 0x183), default=None)
    stops = [(t, i, d) for t, i, d in frames if 0x201 <= i <= 0x203 and len(d) == 4 and t > (last_tpdo or 0)
             and struct.unpack("<Hh", d)[0] in (0x0002, 0x0000)]
    check(bool(stops), "after the last TPDO1 the %s sent quick stop / disable voltage RPDO1s" % who)
    check(all(struct.unpack("<Hh", d)[1] == 0 for _, _, d in stops), "with zero torque")
    return stops[0][0] - last_tpdo if stops and last_tpdo is not None else None


def case_plant_killed(h):
    bus = Bus(h.iface)
    h.start_plant("--lockstep")
    rc, out, err, _ = kill_plant_mid_run(h, h.ctrl_cmd("--lockstep", "--method", "proposed"), bus, is_running_rpdo,
                                         "controller")
    check(rc == 3, "the controller exits 3 (got %d)" % rc)
    m = re.search(r"SAFE STOP: node (\d+): (TPDO1 timeout|heartbeat lost)", err)
    check(m is not None, "the message names a node and 'TPDO1 timeout' or 'heartbeat lost'")
    dt = check_cia402_stop_after_feedback(bus.snapshot(), "controller")
    if dt is not None:
        # In lockstep the TPDO1 timeout is 0.5 s from the SYNC; the slack is for the emulated kernel.
        print("info: safe stop %.1f ms after the last TPDO1 (lockstep TPDO1 timeout 500 ms)" % (dt * 1e3))
        # The times are when this script's thread read the frames, which can lag the bus by a
        # scheduling delay: the lower limit only shows that the stop came from the timeout.
        check(0.5 - 0.25 <= dt <= 0.5 + 0.5, "safe stop after the TPDO1 timeout (0.5 s; -0.25/+0.5 s scheduling slack)")


def case_ctrl_killed(h):
    need_tool("candump", "can-utils")
    h.start_plant("--lockstep")
    dump = subprocess.Popen(["candump", "-L", h.iface], stdout=open(h.path("candump.log"), "w"),
                            stderr=subprocess.DEVNULL)
    bus = Bus(h.iface)
    cmd = h.ctrl_cmd("--lockstep", "--method", "proposed")
    print("$ " + " ".join(cmd), flush=True)
    ctrl = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    check(bus.wait_for(is_running_rpdo, 60) is not None, "the controller reached cyclic operation")
    time.sleep(0.5)
    ctrl.kill()
    ctrl.wait()
    time.sleep(2.0)
    bus.close()
    prc, perr, nodes = h.stop_plant()
    dump.send_signal(signal.SIGINT)
    dump.wait(timeout=10)
    log = [l.split() for l in open(h.path("candump.log")) if l.strip()]
    frames = []
    for ts, _, fr in log:
        cid, data = fr.split("#")
        frames.append((float(ts.strip("()")), int(cid, 16), bytes.fromhex(data)))
    last_rpdo = max(t for t, i, d in frames if 0x201 <= i <= 0x203)
    for node in (1, 2, 3):
        emcy = [t for t, i, d in frames if i == 0x80 + node and d[:2] == b"\x50\x82"]
        check(bool(emcy), "node %d sent EMCY 0x8250 (RPDO timeout) on the bus (candump)" % node)
        if emcy:
            dt = emcy[0] - last_rpdo
            # In lockstep the RPDO timeout is --lockstep-timeout (0.5 s) from the SYNC or the last RPDO1.
            print("info: node %d EMCY 0x8250 %.1f ms after the last RPDO1 (lockstep RPDO timeout 500 ms)" % (node, dt * 1e3))
            check(0.5 - 0.02 <= dt <= 0.5 + 0.5, "node %d faulted after its RPDO timeout (0.5 s, +0.5 s slack)" % node)
        check(nodes.get(node) == (7, 0), "plant reports node %d in fault (state 7) with torque 0 (got %s)"
              % (node, nodes.get(node)))
    check(prc == 0, "the plant keeps running and exits 0 on SIGTERM")


def read_candump(path):
    """candump -L lines as (kernel time s, id, data)."""
    frames = []
    for line in open(path):
        parts = line.split()
        if len(parts) != 3 or "#" not in parts[2]:
            continue
        cid, data = parts[2].split("#")
        if data.startswith("R"):
            continue
        frames.append((float(parts[0].strip("()")), int(cid, 16), bytes.fromhex(data)))
    return frames


IMPAIRED_IFACE = "vcan4"
PATH_ERROR_BOUND_M = 0.05  # minorctl-ctrl's default --max-task-error


def fk3(q1, q2, q3):
    """End point of the paper's arm (three 1 m rods) in m."""
    a, b, c = q1, q1 + q2, q1 + q2 + q3
    return (math.cos(a) + math.cos(b) + math.cos(c), math.sin(a) + math.sin(b) + math.sin(c))


def distance_to_polyline(p, pts):
    best = float("inf")
    for (ax, ay), (bx, by) in zip(pts, pts[1:]):
        dx, dy = bx - ax, by - ay
        ll = dx * dx + dy * dy
        u = 0.0 if ll == 0 else max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / ll))
        best = min(best, math.hypot(p[0] - ax - u * dx, p[1] - ay - u * dy))
    return best


def true_path_error(plant_rows, sim_rows):
    """Largest distance of the arm's true end point (the plant's state, not the controller's
    feedback) from the path minorctl-sim's run traces, over the steps with every drive in
    operation enabled. Time-free, so a plant that missed SYNCs is not penalised for lagging."""
    pts = [fk3(float(r["q1"]), float(r["q2"]), float(r["q3"])) for r in sim_rows[::5]] + \
          [fk3(float(sim_rows[-1]["q1"]), float(sim_rows[-1]["q2"]), float(sim_rows[-1]["q3"]))]
    worst = 0.0
    enabled = [r for r in plant_rows if r["state1"] == r["state2"] == r["state3"] == "4"]
    for r in enabled[::2]:
        worst = max(worst, distance_to_polyline(fk3(float(r["q1"]), float(r["q2"]), float(r["q3"])), pts))
    return worst, len(enabled)


def parse_spec(spec):
    out = {"tolerance": "2", "seed": "1", "rt": ""}
    for part in spec.split(","):
        k, _, v = part.partition("=")
        out[k] = v
    kinds = [k for k in ("drop", "duplicate", "reorder", "corrupt", "delay", "silence") if k in out]
    if len(kinds) != 1:
        print("impaired: SPEC needs exactly one of drop, duplicate, reorder, corrupt, delay (got %r)" % spec)
        sys.exit(2)
    if kinds[0] == "silence":  # silence=ID: every frame of that identifier lost, as from a broken node
        return kinds[0], int(out["silence"], 0), int(out["tolerance"]), out["rt"], out["seed"]
    return kinds[0], float(out[kinds[0]]), int(out["tolerance"]), out["rt"], out["seed"]


def case_impaired(h, spec):
    """The closed loop through a lossy, late bus (see the module's docstring)."""
    need_tool("candump", "can-utils")
    if not h.a.impair:
        check(False, "hil_test.py was given --impair (the minorctl-impair binary)")
        return
    if not os.path.exists("/sys/class/net/" + IMPAIRED_IFACE):
        skip("no %s: run through tools/scripts/hil-tests, which makes it" % IMPAIRED_IFACE)
    kind, rate, tolerance, rt, seed = parse_spec(spec)
    uml = os.environ.get("MINORCTL_VCAN_RUNNER") == "uml"
    subprocess.run([h.a.sim, "--method", "proposed", "--csv", h.path("sim")], check=True, stdout=subprocess.DEVNULL)
    sim = load_csv(os.path.join(h.path("sim"), "proposed.csv"))
    if rt:
        period = 1.0 / float(rt)
        plant_flags = ["--period", "%.6f" % period]
        ctrl_flags = ["--rate", rt]
        if uml:
            plant_flags += ["--rpdo-timeout", str(int(round(0.5 / period)))]
            ctrl_flags += ["--rt-priority", "0", "--tpdo-timeout", "1"]
    else:
        period = 0.002
        plant_flags = ["--lockstep"]
        # A missing frame costs the lockstep controller this wait before its last values stand in.
        ctrl_flags = ["--lockstep", "--tpdo-timeout", "0.05"]
    h.start_plant(*plant_flags, log="plant.csv")
    impair_err = h.path("impair.stderr")
    start_after = 100  # start-up and enabling stay clean: what is measured is the cyclic loop
    how = ["--silence", "0x%X" % rate] if kind == "silence" else ["--" + kind, str(rate)]
    bridge_cmd = [h.a.impair, "--ctrl-iface", IMPAIRED_IFACE, "--plant-iface", h.iface] + how + \
                 ["--seed", seed, "--start-after-cycles", str(start_after)]
    print("$ " + " ".join(bridge_cmd), flush=True)
    bridge = subprocess.Popen(bridge_cmd, stdout=subprocess.DEVNULL, stderr=open(impair_err, "w"))
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline and bridge.poll() is None and "<->" not in open(impair_err).read():
        time.sleep(0.02)
    dump = subprocess.Popen(["candump", "-L", IMPAIRED_IFACE], stdout=open(h.path("candump.log"), "w"),
                            stderr=subprocess.DEVNULL)
    time.sleep(0.1)
    cmd = [h.a.ctrl, "--iface", IMPAIRED_IFACE, "--method", "proposed", "--feedback-tolerance", str(tolerance),
           "--csv", h.path("ctrl.csv")] + ctrl_flags
    print("$ " + " ".join(cmd), flush=True)
    t0 = time.monotonic()
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=240)
    wall = time.monotonic() - t0
    rc, out, err = r.returncode, r.stdout, r.stderr
    print("ctrl exit %d after %.1f s\nctrl stdout:\n%s\nctrl stderr:\n%s" % (rc, wall, out.rstrip(), err.rstrip()), flush=True)
    time.sleep(1.2)  # past the drives' own RPDO timeout (0.5 s in lockstep), so their watchdog has acted
    bridge.send_signal(signal.SIGTERM)
    bridge.wait(timeout=20)
    print("impair stderr:\n" + open(impair_err).read().rstrip(), flush=True)
    prc, perr, nodes = h.stop_plant()
    dump.send_signal(signal.SIGINT)
    dump.wait(timeout=10)

    m = re.search(r"SAFE STOP: (.*?);", err)
    reason = m.group(1) if m else ""
    mode_name = "real time %s Hz" % rt if rt else "lockstep"
    rate_name = "id 0x%X" % rate if kind == "silence" else "%g %%" % (rate * 100)
    if rt and uml and rc != 0:
        # Under user-mode Linux a real-time loop misses most deadlines (docs/hil.md), so a stop
        # there says nothing about the impairment.
        why = "user-mode Linux could not hold %s Hz through the run (%s)" % (rt, reason or "exit %d" % rc)
        print("ROW | %s | %s | %s | %s | not measured here: %s | | | | | skipped |" % (mode_name, kind, rate_name, tolerance, why))
        skip(why)
    check(rc in (0, 3), "the controller ends with success (0) or a safe stop (3), nothing else (got %d)" % rc)
    rows = load_csv(h.path("ctrl.csv")) if os.path.exists(h.path("ctrl.csv")) else []
    plant_rows = load_csv(h.path("plant.csv"))
    err_m, enabled_steps = true_path_error(plant_rows, sim)
    print("info: largest distance of the true end point from the simulated path %.4f m over %d steps" % (err_m, enabled_steps))
    if rc == 0:
        check("supervision: every bound held" in out, "a successful run held every supervision bound")
        check(err_m <= PATH_ERROR_BOUND_M, "a successful run stayed within %.2f m of the simulated path (%.4f m)"
              % (PATH_ERROR_BOUND_M, err_m))
    else:
        check(bool(reason), "the safe stop says why")
    for node in (1, 2, 3):
        st, tq = nodes.get(node, (-1, -1))
        check(st != 4 and tq == 0, "node %d ends stopped (state %d, not operation enabled; torque %d)" % (node, st, tq))
    ended = {n: ("watchdog" if nodes.get(n, (0, 0))[0] == 7 else "controller") for n in (1, 2, 3)}
    frames = read_candump(h.path("candump.log"))
    acted = ""
    mt = re.search(r"node (\d+): TPDO1 timeout \(detail 0x([0-9A-F]+)\)", reason)
    if mt and not rt:
        node = int(mt.group(1))
        # The safe stop begins with quick stop 0x0002; the SYNCs it sends after it are answered too.
        stop = [t for t, i, d in frames if 0x201 <= i <= 0x203 and len(d) == 4 and struct.unpack("<Hh", d)[0] == 0x0002]
        t_stop = stop[0] if stop else float("inf")
        tpdo = [t for t, i, d in frames if i == 0x180 + node and t < t_stop]
        last = tpdo[-1] if tpdo else 0.0
        syncs = [t for t, i, d in frames if i == 0x080 and last < t < t_stop]
        late = len(syncs) - (tolerance + 1)
        acted = "%d" % late
        print("info: node %d: %d SYNCs between its last TPDO1 on the controller's bus and the safe stop; tolerance %d"
              % (node, len(syncs), tolerance))
        check(bool(stop), "the safe stop went out after node %d's last feedback" % node)
        check(late <= 3, "the missing feedback was acted on within 3 cycles of the tolerance running out (%d)" % late)
    hit = {"drop": "dropped", "duplicate": "duplicated", "reorder": "reordered", "corrupt": "corrupted",
           "delay": "delayed", "silence": "silenced"}[kind]
    impaired = sum(int(x) for x in re.findall(hit + r" (\d+)", open(impair_err).read()))
    check(rate == 0 or impaired > 0 or rc == 3 and len(rows) < 5, "the bridge impaired frames (%d %s)" % (impaired, hit))
    if kind == "silence":
        node = rate - 0x180 if 0x181 <= rate <= 0x1FF else None
        check(rc == 3, "a silenced feedback is a safe stop")
        if node is not None and not rt:
            check(mt is not None and int(mt.group(1)) == node, "the stop names node %d's TPDO1 timeout" % node)
    cycles = len(rows)
    print("ROW | %s | %s | %s | %s | %s | %d | %.4f | %s | %s |" % (
        mode_name, kind, rate_name, tolerance,
        "completed" if rc == 0 else "safe stop: " + reason, cycles, err_m,
        ", ".join("%d %s" % (n, ended[n]) for n in (1, 2, 3)), acted or "-"), flush=True)


def rss_kib(pid):
    try:
        for line in open("/proc/%d/status" % pid):
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    except OSError:
        pass
    return None


def case_soak(h, spec):
    """The proposed law's lockstep (or real-time) loop for a long time: the line forth and back."""
    mode, _, minutes = spec.partition("=")
    minutes = float(minutes or "30")
    if mode not in ("lockstep", "rt"):
        print("soak: MODE is lockstep or rt (got %r)" % mode)
        sys.exit(2)
    runner = os.environ.get("MINORCTL_VCAN_RUNNER")
    if mode == "rt" and runner != "native":
        skip("a real-time soak needs a kernel with vcan (runner here: %s; user-mode Linux shares one emulated "
             "CPU between plant and controller and misses most deadlines, docs/hil.md)" % runner)
    line_s = 3.0
    passes = max(1, int(round(minutes * 60 / line_s)))
    lock = ["--lockstep"] if mode == "lockstep" else []
    h.start_plant(*lock)
    # The paper's law integrates the task velocity open loop (Eq. 6), so its task error adds up over
    # passes (0.011 m per line); a soak runs it with the closed-loop task correction.
    cmd = h.ctrl_cmd(*lock, "--method", "proposed", "--passes", str(passes), "--clik", "10")
    print("$ " + " ".join(cmd), flush=True)
    t0 = time.monotonic()
    ctrl = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    samples = []  # (wall s, ctrl RSS KiB, plant RSS KiB)
    out_chunks = []
    reader = threading.Thread(target=lambda: out_chunks.append(ctrl.communicate()), daemon=True)
    reader.start()
    while reader.is_alive():
        c, p = rss_kib(ctrl.pid), rss_kib(h.plant_proc.pid)
        if c is not None and p is not None:
            samples.append((time.monotonic() - t0, c, p))
        reader.join(timeout=10)
    wall = time.monotonic() - t0
    out, err = out_chunks[0]
    rc = ctrl.returncode
    prc, perr, nodes = h.stop_plant()
    print("ctrl exit %d after %.0f s\nctrl stdout:\n%s\nctrl stderr:\n%s" % (rc, wall, out.rstrip(), err.rstrip()), flush=True)
    print("resident memory (KiB), every 10 s:")
    for t, c, p in samples:
        print("  %7.0f s  ctrl %7d  plant %7d" % (t, c, p))
    check(rc == 0, "the %s soak of %g min completes, exit 0 (got %d)" % (mode, minutes, rc))
    check("SAFE STOP" not in err, "no safe stop")
    check("supervision: every bound held" in out, "every supervision bound held")
    check(plant_counter(perr, "drive faults") == 0, "no drive fault")
    check(plant_counter(perr, "malformed frames") == 0 and ctrl_counter(out, "malformed frames") == 0, "no malformed frame")
    check(ctrl_counter(out, "send failures") == 0 and plant_counter(perr, "send failures") == 0, "no send failure")
    m = re.search(r"\((?:lockstep|real time), [0-9.]+ Hz\): (\d+) cycles", out)
    ms = re.search(r"simulated, (\d+) SYNC", perr)
    cycles = int(m.group(1)) if m else -1
    plant_syncs = int(ms.group(1)) if ms else -1
    # The timing statistics count the periods between cycle starts, one fewer than the SYNCs sent.
    check(cycles >= 0 and plant_syncs == cycles + 1, "the plant saw every SYNC the controller sent (%d cycles, %d SYNCs)"
          % (cycles, plant_syncs))
    if len(samples) >= 3:
        steady = samples[len(samples) // 10:] if len(samples) >= 10 else samples[1:]
        growth_c = max(c for _, c, _ in steady) - min(c for _, c, _ in steady)
        growth_p = max(p for _, _, p in steady) - min(p for _, _, p in steady)
        print("SOAK %s %g min: wall %.0f s, %d cycles, resident memory ctrl %d-%d KiB, plant %d-%d KiB (after the first "
              "tenth: spread %d and %d KiB)" % (mode, minutes, wall, cycles, min(c for _, c, _ in samples),
                                                max(c for _, c, _ in samples), min(p for _, _, p in samples),
                                                max(p for _, _, p in samples), growth_c, growth_p), flush=True)
        check(growth_c <= 512 and growth_p <= 512, "resident memory flat after the first tenth (spread <= 512 KiB)")


def case_stall(h):
    """The controller stopped (SIGSTOP) for 50 ms in real time at 100 Hz, then continued: the drives'
    RPDO timeout (3 periods, 30 ms) fires during the stall; the controller never sends a torque
    computed for a state older than a period, counts the overrun, safe-stops and exits 3; the plant
    reports every drive in fault with EMCY 0x8250."""
    need_tool("candump", "can-utils")
    uml = os.environ.get("MINORCTL_VCAN_RUNNER") == "uml"
    rate, period, stall_s = 100, 0.01, 0.05
    h.start_plant("--period", "%.6f" % period, "--rpdo-timeout", "3")
    dump = subprocess.Popen(["candump", "-L", h.iface], stdout=open(h.path("candump.log"), "w"),
                            stderr=subprocess.DEVNULL)
    bus = Bus(h.iface)
    flags = ["--rate", str(rate), "--method", "proposed", "--max-overruns", "3"]
    if uml:
        flags += ["--rt-priority", "0"]  # one emulated CPU: a SCHED_FIFO controller would starve the plant
    cmd = h.ctrl_cmd(*flags)
    print("$ " + " ".join(cmd), flush=True)
    ctrl = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    running = bus.wait_for(is_running_rpdo, 60) is not None
    time.sleep(0.5)
    stalled = running and ctrl.poll() is None
    if stalled:
        ctrl.send_signal(signal.SIGSTOP)
        time.sleep(stall_s)
        ctrl.send_signal(signal.SIGCONT)
    out, err = ctrl_output(ctrl, 60)
    time.sleep(0.2)
    bus.close()
    prc, perr, nodes = h.stop_plant()
    dump.send_signal(signal.SIGINT)
    dump.wait(timeout=10)
    print("ctrl exit %d\nctrl stdout:\n%s\nctrl stderr:\n%s" % (ctrl.returncode, out.rstrip(), err.rstrip()), flush=True)
    if not stalled:
        if uml and "SAFE STOP" in err:
            skip("user-mode Linux could not hold %d Hz for half a second before the stall (the safe stop above)" % rate)
        check(False, "the controller was running when the stall began")
        return
    check(ctrl.returncode == 3, "the controller exits 3 after the stall (got %d)" % ctrl.returncode)
    check("SAFE STOP" in err, "it reports a safe stop")
    m = re.search(r"overruns (\d+) \(late starts (\d+), stale feedback (\d+)", out)
    check(m is not None and int(m.group(1)) >= 1, "its summary counts the overrun (%s)" % (m.group(0) if m else "no line"))
    frames = read_candump(h.path("candump.log"))
    syncs = [t for t, i, d in frames if i == 0x080]
    gaps = [(b - a, b) for a, b in zip(syncs, syncs[1:])]
    gap, t_resume = max(gaps) if gaps else (0, 0)
    print("info: longest gap between SYNCs %.1f ms (stall %.0f ms, period %.0f ms)" % (gap * 1e3, stall_s * 1e3, period * 1e3))
    check(gap >= stall_s * 0.8, "candump shows the stall as a gap of SYNCs of at least 40 ms")
    # A torque computed for a stale state is one sent more than a period after the SYNC whose
    # feedback it used. The controller checks exactly that before it sends; the kernel's time
    # stamps can lag its check by a scheduling delay, so the test allows one more period, far
    # below the 40-50 ms by which a torque computed before the stall would be late.
    stale = []
    last_sync = None
    for t, i, d in frames:
        if i == 0x080:
            last_sync = t
        elif 0x201 <= i <= 0x203 and len(d) == 4 and struct.unpack("<Hh", d)[1] != 0 and last_sync is not None:
            if t - last_sync > 2 * period:
                stale.append((round(t - last_sync, 4), i, d.hex()))
    check(not stale, "no RPDO1 with a torque went out more than two periods after its cycle's SYNC (got %s)" % stale[:3])
    after = [(t, i, d) for t, i, d in frames if 0x201 <= i <= 0x203 and len(d) == 4 and t >= t_resume]
    moving = [d for _, _, d in after if struct.unpack("<Hh", d)[1] != 0]
    print("info: %d RPDO1s with a torque after the stall, each computed from that cycle's feedback (the drives, "
          "faulted by then, ignore them)" % len(moving))
    check(any(struct.unpack("<Hh", d)[0] in (0x0002, 0x0000) for _, _, d in after),
          "after the stall the controller sent quick stop / disable voltage")
    for node in (1, 2, 3):
        emcy = [t for t, i, d in frames if i == 0x80 + node and d[:2] == b"\x50\x82"]
        check(bool(emcy), "node %d sent EMCY 0x8250 (RPDO timeout) during the stall" % node)
        check(nodes.get(node, (0, 0))[0] == 7, "the plant reports node %d in fault (got %s)" % (node, nodes.get(node)))
    check(prc == 0, "the plant keeps running and exits 0 on SIGTERM")


def case_malformed(h, proto="cia402"):
    need_tool("cansend", "can-utils")
    flags = PROTOCOL_FLAGS[proto]
    bus = Bus(h.iface)
    h.start_plant("--lockstep", *flags)
    cmd = h.ctrl_cmd("--lockstep", "--method", "proposed", "--duration", "2", *flags)
    print("$ " + " ".join(cmd), flush=True)
    ctrl = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    running = is_running_rpdo if proto == "cia402" else protocol_run_started(proto)
    check(bus.wait_for(running, 60) is not None, "the controller reached cyclic operation")
    if proto == "cia402":
        bad = [
            "181#01",            # TPDO1 of node 1 with DLC 1 (8 expected): the controller's malformed
            "201#0F00",          # RPDO1 of node 1 with DLC 2 (4 expected): the drive's malformed
            "182#0102030405",    # TPDO1 of node 2, DLC 5
            "000#7701",          # NMT with the reserved command 0x77
            "000#01",            # NMT with DLC 1
            "601#E000600000000000",  # SDO with command specifier 7 (none such)
            "080#0102",          # SYNC with DLC 2 (0 or 1 allowed)
            "123#DEADBEEF", "7E5#0400000000000000", "3A2#00", "7FF#", "105#1122334455667788",  # unknown IDs
        ]
        # A few random frames on IDs no node uses (TPDO3/4, RPDO2..4 of absent nodes, LSS...).
        import random
        rnd = random.Random(4)
        for _ in range(6):
            cid = rnd.choice([0x38A, 0x48B, 0x30C, 0x50D, 0x7E4, 0x6FF, 0x1FF])
            bad.append("%03X#%s" % (cid, bytes(rnd.randrange(256) for _ in range(rnd.randrange(9))).hex().upper()))
    elif proto == "odrive":
        bad = ["%03X#0102" % odrive_id(2, 0x09),       # estimates of node 2 with dlc 2 (8)
               "%03X#01" % odrive_id(3, 0x01),         # heartbeat of node 3 with dlc 1
               "%03X#00" % odrive_id(1, 0x0E),         # Set_Input_Torque with dlc 1: the axis's malformed
               "%03X#0000803F00000000" % odrive_id(9, 0x09),  # an axis not in the run: foreign
               "7E5#0400000000000000", "3A2#00"]
    else:
        bad = ["000#0102",                             # a reply with dlc 2
               "000#09FFFF7FF7FF",                     # a reply of motor 9 (not in the run): foreign
               "002#0102",                             # a command to motor 2 with dlc 2: the motor's malformed
               "7E5#0400000000000000", "3A2#00"]
    for f in bad:
        subprocess.run(["cansend", h.iface, f], check=False)
    check(ctrl.poll() is None, "the controller was still running when the last frame was injected")
    out, err = ctrl_output(ctrl, 240)
    bus.close()
    prc, perr, nodes = h.stop_plant()
    print("injected: " + " ".join(bad))
    print("ctrl exit %d\nctrl stdout:\n%s\nctrl stderr:\n%s" % (ctrl.returncode, out.rstrip(), err.rstrip()))
    check(ctrl.returncode == 0, "the controller completes the run (exit 0, got %d)" % ctrl.returncode)
    check(ctrl_counter(out, "malformed frames") > 0, "the controller counted malformed frames (%d)"
          % ctrl_counter(out, "malformed frames"))
    check(plant_counter(perr, "malformed frames") > 0, "the plant counted malformed frames (%d)"
          % plant_counter(perr, "malformed frames"))
    if proto != "cia402":
        check(ctrl_counter(out, "foreign frames") > 0, "the controller counted foreign frames (%d)"
              % ctrl_counter(out, "foreign frames"))
        return
    frames = bus.snapshot()
    t_end = max((t for t, i, d in frames if 0x201 <= i <= 0x203 and struct.unpack("<Hh", d[:4].ljust(4, b"\0"))[0] == 0x0006),
                default=None)
    check(plant_counter(perr, "drive faults") == 0, "no drive faulted")
    check(t_end is not None, "the run ended with the controller's shutdown (controlword 0x0006)")


def case_error_frame(h, kind):
    # CAN_ERR_FLAG | CAN_ERR_CRTL with data[1] = CAN_ERR_CRTL_RX_PASSIVE, or CAN_ERR_FLAG | CAN_ERR_BUSOFF.
    can_id, data, text = {"passive": (0x20000004, bytes([0, 0x10, 0, 0, 0, 0, 0, 0]), "CAN error passive"),
                          "bus-off": (0x20000040, bytes(8), "CAN bus-off")}[kind]
    bus = Bus(h.iface)
    h.start_plant("--lockstep")
    cmd = h.ctrl_cmd("--lockstep", "--method", "proposed")
    print("$ " + " ".join(cmd), flush=True)
    ctrl = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    check(bus.wait_for(is_running_rpdo, 60) is not None, "the controller reached cyclic operation")
    time.sleep(0.2)
    bus.send(can_id, data)
    t_sent = time.monotonic()
    out, err = ctrl_output(ctrl, 120)
    t_exit = time.monotonic()
    time.sleep(0.3)
    bus.close()
    prc, perr, nodes = h.stop_plant()
    print("ctrl exit %d, %.3f s after the error frame\nctrl stdout:\n%s\nctrl stderr:\n%s"
          % (ctrl.returncode, t_exit - t_sent, out.rstrip(), err.rstrip()))
    check(ctrl.returncode == 3, "the controller exits 3 (got %d)" % ctrl.returncode)
    check(("SAFE STOP: bus: " + text) in err, "the message says 'bus: %s'" % text)
    check(ctrl_counter(out, "bus events") >= 1, "the controller counted the bus event")
    check(t_exit - t_sent < 5, "it stopped in the cycle that received it (%.2f s, lockstep)" % (t_exit - t_sent))
    check(all(s != 4 and t == 0 for s, t in nodes.values()) and len(nodes) == 3,
          "every drive left operation enabled with zero torque (%s)" % nodes)
    check(plant_counter(perr, "drive faults") == 0, "the drives were stopped, not faulted by a timeout")


def case_bad_iface(h):
    name = "nosuchcan7"
    for prog, cmd in (("minorctl-ctrl", [h.a.ctrl, "--iface", name]), ("minorctl-plant", [h.a.plant, "--iface", name])):
        print("$ " + " ".join(cmd), flush=True)
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=30)
        print("exit %d, stderr: %s" % (r.returncode, r.stderr.strip()))
        check(r.returncode == 1, "%s exits 1 (got %d)" % (prog, r.returncode))
        check(name in r.stderr, "%s names the interface '%s'" % (prog, name))


def case_never_boots(h):
    h.start_plant("--nodes", "1,2,3")
    rc, out, err, wall = h.run_ctrl("--nodes", "1,2,9", "--boot-timeout", "1.5", timeout_s=60)
    h.stop_plant()
    check(rc == 1, "the controller exits 1 (got %d)" % rc)
    check("node 9 never booted" in err, "the message says 'node 9 never booted'")
    check(wall < 1.5 + 3.0, "within the boot timeout 1.5 s (+3 s to start the process): %.2f s" % wall)


def check_tshark_canopen(log):
    """A candump -l recording decodes in tshark's CANopen dissector: every frame, nothing malformed."""
    nframes = sum(1 for l in open(log) if l.strip())
    r = subprocess.run(["tshark", "-r", log, "-d", "can.subdissector,canopen", "-T", "fields", "-E", "separator=|",
                        "-e", "frame.number", "-e", "can.id", "-e", "_ws.col.Info", "-e", "_ws.malformed",
                        "-e", "_ws.expert.severity"], capture_output=True, text=True, timeout=120)
    check(r.returncode == 0, "tshark reads the recording (exit %d; %s)" % (r.returncode, r.stderr.strip()[-300:]))
    rows = [l.split("|") for l in r.stdout.splitlines() if l]
    check(len(rows) == nframes and nframes > 100, "tshark decodes all %d frames (got %d rows)" % (nframes, len(rows)))
    bad = [row for row in rows if (len(row) > 3 and row[3]) or (len(row) > 4 and row[4] and row[4] not in ("",))]
    for row in bad[:10]:
        print("  malformed or expert item: " + "|".join(row))
    check(not bad, "no malformed frame and no expert item")
    infos = [row[2] for row in rows if len(row) > 2]
    for kind in ["SYNC", "PDO1 (tx)", "PDO1 (rx)", "PDO2 (tx)", "NMT: Start remote node", "NMT Error Control: Boot-up",
                 "NMT Error Control: Operational", "Default-SDO (rx): Initiate download request",
                 "Default-SDO (tx): Initiate upload response"]:
        n = sum(1 for i in infos if i.startswith(kind))
        check(n > 0, "tshark names %d frame(s) '%s'" % (n, kind))


def case_tshark(h):
    need_tool("candump", "can-utils")
    need_tool("tshark", "tshark")
    dump = subprocess.Popen(["candump", "-l", h.iface], cwd=h.work, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(0.3)
    h.start_plant("--lockstep")
    rc, out, err, wall = h.run_ctrl("--lockstep", "--method", "proposed", "--duration", "0.2")
    h.stop_plant()
    time.sleep(0.2)
    dump.send_signal(signal.SIGINT)
    dump.wait(timeout=10)
    check(rc == 0, "the recorded run exits 0")
    logs = glob.glob(os.path.join(h.work, "candump-*.log"))
    if not check(len(logs) == 1, "candump -l wrote one log file"):
        return
    check_tshark_canopen(logs[0])


# ---------------------------------------------------------------------------------------------
# ODrive and MIT mode: the same program pair with --protocol (docs/protocol.md, "Beside CiA 402").
def odrive_id(node, cmd):
    return node << 5 | cmd


def protocol_run_started(proto):
    """A torque command of joint 1 after enabling: the controller runs its cycles."""
    if proto == "odrive":
        return lambda i, d: i == odrive_id(1, 0x0E)
    return lambda i, d: i == 0x001 and len(d) == 8 and d[:7] != b"\xff" * 7


def case_protocol_plant_killed(h, proto):
    flags = PROTOCOL_FLAGS[proto]
    bus = Bus(h.iface)
    h.start_plant("--lockstep", *flags)
    cmd = h.ctrl_cmd("--lockstep", "--method", "proposed", *flags)
    print("$ " + " ".join(cmd), flush=True)
    ctrl = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    check(bus.wait_for(protocol_run_started(proto), 60) is not None, "the controller reached cyclic operation")
    time.sleep(0.5)
    h.plant_proc.kill()
    h.plant_proc.wait()
    out, err = ctrl_output(ctrl, 30)
    time.sleep(0.1)
    bus.close()
    print("ctrl exit %d\nctrl stdout:\n%s\nctrl stderr:\n%s" % (ctrl.returncode, out.rstrip(), err.rstrip()))
    check(ctrl.returncode == 3, "the controller exits 3 (got %d)" % ctrl.returncode)
    m = re.search(r"SAFE STOP: node (\d+): ([^;(]*)", err)
    check(m is not None and 1 <= int(m.group(1)) <= 3, "the message names the joint's node and why (%s)" % (m.group(0) if m else err))
    frames = bus.snapshot()
    if proto == "odrive":
        last_fb = max((t for t, i, d in frames if i in [odrive_id(n, 0x09) for n in (1, 2, 3)]), default=0)
        for n in (1, 2, 3):
            estop = [t for t, i, d in frames if i == odrive_id(n, 0x02) and t > last_fb]
            idle = [t for t, i, d in frames if i == odrive_id(n, 0x07) and t > last_fb and d[:4] == b"\x01\0\0\0"]
            check(bool(estop) and bool(idle), "after the last estimate, node %d got Estop and Set_Axis_State(IDLE)" % n)
    else:
        last_fb = max((t for t, i, d in frames if i == 0x000), default=0)
        for n in (1, 2, 3):
            exits = [t for t, i, d in frames if i == n and d == b"\xff" * 7 + b"\xfd" and t > last_fb]
            check(bool(exits), "after the last reply, motor %d got exit motor mode" % n)


def case_protocol_ctrl_killed(h, proto):
    flags = PROTOCOL_FLAGS[proto]
    h.start_plant("--lockstep", *flags)
    bus = Bus(h.iface)
    cmd = h.ctrl_cmd("--lockstep", "--method", "proposed", *flags)
    print("$ " + " ".join(cmd), flush=True)
    ctrl = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    check(bus.wait_for(protocol_run_started(proto), 60) is not None, "the controller reached cyclic operation")
    time.sleep(0.5)
    ctrl.kill()
    ctrl.wait()
    t_kill = time.monotonic()
    time.sleep(2.0)  # the drives' watchdog is --lockstep-timeout, 0.5 s
    bus.close()
    prc, perr, _ = h.stop_plant()
    joints = {int(j): (int(st), float(t)) for j, st, t in re.findall(r"joint (\d+): state (\d+), torque (-?[\d.]+) N m", perr)}
    frames = bus.snapshot()
    if proto == "odrive":
        for n in (1, 2, 3):
            hb = [d for t, i, d in frames if i == odrive_id(n, 0x01) and t > t_kill and len(d) == 8]
            wd = [d for d in hb if struct.unpack("<I", d[:4])[0] & 0x01000000 and d[4] == 1]
            check(bool(wd), "axis %d reports IDLE with WATCHDOG_TIMER_EXPIRED (0x01000000) in its heartbeat" % n)
        check(all(joints.get(j) == (1, 0.0) for j in (1, 2, 3)), "the plant reports every axis IDLE (1) with zero torque: %s" % joints)
    else:
        check(all(joints.get(j, (0, 1.0))[0] == 1 and joints[j][1] == 0.0 for j in (1, 2, 3)),
              "the plant reports every motor still in motor mode (1) and limp, zero torque: %s" % joints)
    check(prc == 0, "the plant keeps running and exits 0 on SIGTERM")


def case_protocol_never_answers(h, proto):
    flags = PROTOCOL_FLAGS[proto]
    h.start_plant(*flags, "--nodes", "1,2,3")
    rc, out, err, wall = h.run_ctrl(*flags, "--nodes", "1,2,9", "--boot-timeout", "1.5", timeout_s=60)
    h.stop_plant()
    check(rc == 1, "the controller exits 1 (got %d)" % rc)
    check("node 9 never answered" in err, "the message says 'node 9 never answered'")
    check(wall < 1.5 + 3.0, "within the boot timeout 1.5 s (+3 s to start the process): %.2f s" % wall)


def case_protocol_clamped(h, proto):
    """Motors whose torque range is below what the law asks (MIT t_max 25 N m against the planar
    arm's 400 N m): the bus clamps every command, and after the saturation bound (0.1 s) the
    supervisor stops the run, naming the joint; no success is reported."""
    flags = ["--protocol", "mit", "--mit-ranges", "12.5,50,25"]
    h.start_plant("--lockstep", *flags)
    # The arm sags under the clamped torque and the law asks for more: with the default 1000 N m
    # bound the torque bound is crossed first (t = 0.096 s), so it is raised out of the way here.
    rc, out, err, wall = h.run_ctrl("--lockstep", *flags, "--max-joint-torque", "100000", timeout_s=120)
    h.stop_plant()
    check(rc == 3, "the controller exits 3 (got %d)" % rc)
    m = re.search(r"SAFE STOP: supervision: the drive's torque range clamped the command for too long: joint (\d), "
                  r"(\S+) against the bound (\S+), at t = (\S+) s", err)
    check(m is not None, "the safe stop names the clamp, the joint and the cycles")
    if m:
        check(float(m.group(2)) == float(m.group(3)) + 1, "it stops at the first cycle beyond the bound (%s of %s)" % (m.group(2), m.group(3)))
        check(float(m.group(4)) <= 0.2, "within the bound's 0.1 s of the first clamp (t = %s s)" % m.group(4))
    check("supervision: BOUND CROSSED" in out and "drive-clamped" in out, "the summary says so and counts the clamped cycles")
    check("every bound held" not in out, "no success reported")


def case_late_first_reply(h, spec):
    """PROTO: the drives' first replies held 30 ms, past the controller's first retry (MIT: 20 ms):
    the lockstep run is the one without the delay (every check of the lockstep case, the
    bus-rounding model to 1e-6 among them), and the stale replies are counted, not used.
    PROTO:SECONDS: held longer than the protocol's answer timeout: the controller stops naming the
    node, exit 1, and says how long it waited; it never runs. ODrive axes send heartbeats unasked,
    so one sent just before the plant heard the controller can end the bring-up; the hold then
    stops the heartbeats for longer than their timeout, and the run stops, exit 3, naming the node
    whose heartbeats stopped, before any cycle of the law."""
    proto, _, delay = spec.partition(":")
    delay, _, heartbeat = delay.partition(":")
    if delay:
        case_late_first_reply_stops(h, proto, delay, heartbeat)
        return
    if proto not in PROTOCOL_FLAGS:
        check(False, "late-first-reply: unknown protocol '%s' (%s)" % (proto, ", ".join(PROTOCOL_FLAGS)))
        return
    case_lockstep(h, "proposed", proto, plant_extra=("--first-reply-delay", "0.03"))
    out = getattr(h, "last_ctrl_out", "")
    if proto == "mit":
        m = re.search(r"stale replies (\d+)", out)
        check(m is not None and int(m.group(1)) > 0,
              "the replies to the retried zero commands are counted as stale (%s)" % (m.group(0) if m else "no count"))


def case_late_first_reply_stops(h, proto, delay, heartbeat=""):
    """HEARTBEAT (ODrive, s): the axes' heartbeat period; the hold begins at the controller's first
    frame after its start burst (Clear_Errors and Set_Controller_Mode to each of the 3 axes: 6
    frames), which it sends only once every axis's heartbeat came, so a heartbeat before the hold
    is certain (with the hold from the first frame it was a race: the controller's socket opens
    just before it sends); the run must then stop on the silence after it (exit 3), never run on."""
    flags = PROTOCOL_FLAGS[proto]
    hold = ("--heartbeat", heartbeat, "--hold-from-frame", "7") if heartbeat else ()
    h.start_plant("--lockstep", *flags, "--first-reply-delay", delay, *hold)
    rc, out, err, wall = h.run_ctrl("--lockstep", "--method", "proposed", *flags)
    prc, perr, nodes = h.stop_plant()
    lost = re.search(r"SAFE STOP: node (\d+): heartbeat lost \(detail 0x([0-9A-F]+)\)", err)
    if heartbeat:
        check(rc == 3, "a heartbeat before the hold ends the bring-up; the silence after it stops the run: exit 3 "
              "(got %d)" % rc)
    if proto == "odrive" and rc == 3:
        print("a heartbeat came before the hold: the bring-up ended on it (%s)" % (lost.group(0) if lost else "?"))
        check(lost is not None, "the stop names the node whose heartbeats stopped (%s)" % err.strip())
        if lost:
            silent_s = int(lost.group(2), 16) * 1e-6
            check(0.25 < silent_s <= float(delay) + 0.1, "the silence it names, %.3f s, is past the heartbeat timeout "
                  "(0.25 s) and no longer than the hold (%s s)" % (silent_s, delay))
        check(not re.search(r"^proposed .* ok$", out, re.M), "no run reported ok")
        ran = re.search(r"(\d+) cycles checked", out)
        check(ran is None or int(ran.group(1)) == 0, "no cycle of the law ran (%s)" % (ran.group(0) if ran else ""))
        return
    check(rc == 1, "minorctl-ctrl exits 1 at bring-up (got %d)" % rc)
    m = re.search(r"node (\d+) never (booted|answered) \(no .* within ([0-9.]+) s\)|node (\d+): SDO timeout", err)
    check(m is not None, "the error names the node that did not answer in time (%s)" % err.strip())
    if m and m.group(3):
        check(float(m.group(3)) < float(delay), "the time it says it waited, %s s, is the timeout that fired, under the "
              "delay of %s s" % (m.group(3), delay))
    check("proposed " not in out, "no run, no summary row")


def case_protocol(h, spec):
    proto, _, what = spec.partition(":")
    if proto not in ("odrive", "mit"):
        check(False, "protocol case: unknown protocol '%s' (odrive, mit)" % proto)
        return
    cases = {"lockstep": lambda: case_lockstep(h, "proposed", proto), "plant-killed": lambda: case_protocol_plant_killed(h, proto),
             "ctrl-killed": lambda: case_protocol_ctrl_killed(h, proto),
             "never-answers": lambda: case_protocol_never_answers(h, proto),
             "malformed": lambda: case_malformed(h, proto),
             "clamped": lambda: case_protocol_clamped(h, proto)}
    if what not in cases:
        check(False, "protocol case: unknown '%s' (%s)" % (what, ", ".join(cases)))
        return
    cases[what]()


# ---------------------------------------------------------------------------------------------
SECOND_IFACE = "vcan5"
# Joints 1 and 2 on the first bus, joint 3 on the second; the node ids each bus knows.
TWO_BUS = {"cia402": ["--buses", "0,0,1"], "odrive": ["--buses", "0,0,1"], "mit": ["--buses", "0,0,1", "--nodes", "1,2,1"]}
TWO_BUS_NODES = {"cia402": ((1, 2), (3,)), "odrive": ((1, 2), (3,)), "mit": ((1, 2), (1,))}


def node_of_frame(proto, can_id, data):
    """The node a frame of the cyclic traffic belongs to; None for a frame of the whole bus (SYNC, NMT)."""
    if proto == "cia402":
        return can_id & 0x7F if can_id & 0x7F and can_id not in (0x080,) else None
    if proto == "odrive":
        return can_id >> 5
    return data[0] if can_id == 0x000 and data else can_id  # MIT: replies carry the id in byte 0


def need_second_bus():
    if not os.path.exists("/sys/class/net/" + SECOND_IFACE):
        print("FAIL: no %s for the second bus; run through tools/scripts/hil-tests" % SECOND_IFACE)
        sys.exit(1)


def case_twobus_lockstep(h, proto):
    need_second_bus()
    flags = PROTOCOL_FLAGS[proto]
    h.start_plant("--lockstep", *flags)
    rc1, out1, _, wall1 = h.run_ctrl("--lockstep", "--csv", h.path("one.csv"), *flags)
    h.stop_plant()
    two = ["--iface", h.iface + "," + SECOND_IFACE] + TWO_BUS[proto]
    buses = [Bus(h.iface), Bus(SECOND_IFACE)]
    h.start_plant("--lockstep", *flags, *two)
    rc2, out2, err2, wall2 = h.run_ctrl("--lockstep", "--csv", h.path("two.csv"), *flags, *two)
    prc, perr, _ = h.stop_plant()
    for b in buses:
        b.close()
    check(rc1 == 0 and rc2 == 0, "one-bus and two-bus runs exit 0 (got %d, %d)" % (rc1, rc2))
    check(prc == 0, "the two-bus plant exits 0 on SIGTERM")
    if rc1 != 0 or rc2 != 0:
        return
    one = load_csv(h.path("one.csv"))
    two_rows = load_csv(h.path("two.csv"))
    cols = [c for c in one[0].keys() if c not in ("period_us", "compute_us")]
    same = len(one) == len(two_rows) and all(r[c] == q[c] for r, q in zip(one, two_rows) for c in cols)
    check(same, "%s: the two-bus run equals the one-bus run in every column but the timing (%d rows)" % (proto, len(two_rows)))
    for b, (name, nodes) in enumerate(zip((h.iface, SECOND_IFACE), TWO_BUS_NODES[proto])):
        line = re.search(r"bus %d \(%s\): frames out (\d+), in (\d+) \(([\d.]+) per cycle\), load .* ([\d.]+) %% nominal" % (b, name), out2)
        check(line is not None, "the summary has a line for bus %d (%s)" % (b, name))
        seen = {node_of_frame(proto, i, d) for _, i, d in buses[b].snapshot()} - {None}
        check(seen <= set(nodes) and seen, "bus %d (%s) carried frames of its own nodes %s only (saw %s)" % (b, name, nodes, sorted(seen)))
    print("info: %s lockstep wall time one bus %.1f s, two buses %.1f s" % (proto, wall1, wall2))


def case_twobus_plant_killed(h, proto):
    need_second_bus()
    flags = PROTOCOL_FLAGS[proto] + ["--iface", h.iface + "," + SECOND_IFACE] + TWO_BUS[proto]
    buses = [Bus(h.iface), Bus(SECOND_IFACE)]
    h.start_plant("--lockstep", *flags)
    cmd = h.ctrl_cmd("--lockstep", "--method", "proposed", *flags)
    print("$ " + " ".join(cmd), flush=True)
    ctrl = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    started = (lambda i, d: is_running_rpdo(i, d)) if proto == "cia402" else protocol_run_started(proto)
    check(buses[0].wait_for(started, 60) is not None, "the controller reached cyclic operation")
    time.sleep(0.5)
    t_kill = time.monotonic()
    h.plant_proc.kill()
    h.plant_proc.wait()
    out, err = ctrl_output(ctrl, 30)
    time.sleep(0.1)
    for b in buses:
        b.close()
    print("ctrl exit %d\nctrl stdout:\n%s\nctrl stderr:\n%s" % (ctrl.returncode, out.rstrip(), err.rstrip()))
    check(ctrl.returncode == 3, "the controller exits 3 (got %d)" % ctrl.returncode)
    m = re.search(r"SAFE STOP: node (\d+) on bus (\d) \((vcan\d+)\): ", err)
    check(m is not None, "the message names the node, its bus and the interface (%s)" % err.strip().splitlines()[-1:])
    # The stop reached both buses: each bus saw its protocol's stop after the kill.
    for b, name in enumerate((h.iface, SECOND_IFACE)):
        after = [(i, d) for t, i, d in buses[b].snapshot() if t > t_kill]
        if proto == "cia402":
            stop = [1 for i, d in after if 0x201 <= i <= 0x27F and len(d) == 4 and struct.unpack("<Hh", d) in ((0x0002, 0), (0x0000, 0))]
        elif proto == "odrive":
            stop = [1 for i, d in after if i & 0x1F == 0x02]  # Estop
        else:
            stop = [1 for i, d in after if d == b"\xff" * 7 + b"\xfd"]  # exit motor mode
        check(bool(stop), "bus %d (%s) got the safe stop after the kill" % (b, name))


def case_twobus(h, spec):
    proto, _, what = spec.partition(":")
    cases = {"lockstep": case_twobus_lockstep, "plant-killed": case_twobus_plant_killed}
    if proto not in PROTOCOL_FLAGS or what not in cases:
        check(False, "twobus case: unknown '%s' (cia402|odrive|mit : lockstep|plant-killed)" % spec)
        return
    cases[what](h, proto)


# ---------------------------------------------------------------------------------------------
# A spatial arm over CAN: the 7-joint arm's default scenario (models/scenarios.hpp) in lockstep
# over several buses, against minorctl-sim within the quantisation bound of that protocol.
MORE_IFACES = ["vcan5", "vcan6", "vcan7"]  # buses 1..3 (bus 0 is the closed-loop bus)
# The torque quantum of CiA 402 is a per-mille of the rated torque (0x6076): the drives of the
# Panda's joints are rated at their joints' limits (87 N m j1-j4, 12 N m j5-j7).
SPATIAL_RATED_TORQUE = {"panda": "87,87,87,87,12,12,12", "iiwa14": "320,320,176,176,110,40,40",
                        "arm7": "39,39,39,39,9,9,9"}
# The spatial cases' arm7: tests/urdf/arm7.urdf, a 7-joint arm this project does not ship, run with
# --urdf by every program, no code written; its start and line from tools/scripts/choose-start.py
# --urdf (seed 1), as the shipped arms' default scenarios were chosen.
URDF_ARM7 = ["--urdf", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "urdf", "arm7.urdf"),
             "--base", "world", "--tip", "tool_frame", "--q0", "-82.403,9.431,51.165,37.231,-31.576,-10.921,2.126"]
URDF_ARM7_LINE = ["--accel", "0.03162,-0.17503,-0.13322"]


def spatial_arm_flags(arm):
    """(the simulator's and controller's flags for the arm's position task, the plant's)."""
    if arm == "arm7":
        return URDF_ARM7 + URDF_ARM7_LINE + ["--task", "position"], URDF_ARM7
    return ["--arm", arm, "--task", "position"], ["--arm", arm]
# The planar cases' flags, but the MIT motors with the AK80-9's own ranges (the Panda needs 14 N m).
SPATIAL_PROTOCOL = {**PROTOCOL_FLAGS, "mit": ["--protocol", "mit", "--mit-preset", "ak80-9"]}
AK80_9_RANGES = "12.5,50,18"


def spatial_setup(h, spec, case):
    """spec arm:protocol:buses:rate: (arm, proto, buses, rate, ifaces, flags, rated), or None after a
    failed check."""
    try:
        arm, proto, buses, rate = spec.split(":")
        buses, rate = int(buses), float(rate)
    except ValueError:
        check(False, "%s case: 'arm:protocol:buses:rate' expected, got '%s'" % (case, spec))
        return None
    if proto not in SPATIAL_PROTOCOL or not 1 <= buses <= 1 + len(MORE_IFACES):
        check(False, "%s case: unknown protocol or too many buses in '%s'" % (case, spec))
        return None
    ifaces = [h.iface] + MORE_IFACES[:buses - 1]
    for i in ifaces[1:]:
        if not os.path.exists("/sys/class/net/" + i):
            check(False, "no %s for bus %d; run through tools/scripts/hil-tests" % (i, ifaces.index(i)))
            return None
    flags = SPATIAL_PROTOCOL[proto] + ["--iface", ",".join(ifaces)]
    rated = ["--rated-torque", SPATIAL_RATED_TORQUE[arm]] if proto == "cia402" else []
    return arm, proto, buses, rate, ifaces, flags, rated


def case_spatial(h, spec, plant_extra=()):
    """spec arm:protocol:buses:rate, e.g. panda:cia402:2:500 or panda:mit:4:1000. plant_extra: more
    minorctl-plant flags (--engine mujoco: MuJoCo's arm must match the simulator's as the own one does)."""
    setup = spatial_setup(h, spec, "spatial")
    if setup is None:
        return
    arm, proto, buses, rate, ifaces, flags, rated = setup
    a = h.a
    dt = 1.0 / rate
    arm_flags, plant_arm = spatial_arm_flags(arm)
    sim_dir = h.path("sim")
    subprocess.run([a.sim] + arm_flags + ["--method", "proposed", "--dt", repr(dt), "--csv", sim_dir], check=True,
                   stdout=subprocess.DEVNULL)
    bound_flags = ["--protocol", proto, "--model-hold", "2" if proto == "cia402" else "1", "--dt", repr(dt)] + rated
    if proto == "mit":
        bound_flags += ["--mit-ranges", AK80_9_RANGES]
    subprocess.run([a.bound] + arm_flags + ["--method", "proposed", "--out", h.path("bound.csv"), "--model", h.path("model.csv")]
                   + bound_flags, check=True)
    taps = [Bus(i) for i in ifaces]
    h.start_plant("--lockstep", *plant_arm, "--period", repr(dt), *rated, *flags, *plant_extra, log="plant.csv")
    rc, out, err, wall = h.run_ctrl("--lockstep", *arm_flags, "--method", "proposed", "--rate", repr(rate), "--csv", h.path("ctrl.csv"),
                                    *flags, timeout_s=600)
    prc, perr, _ = h.stop_plant()
    for t in taps:
        t.close()
    if plant_extra:
        check("%s engine" % plant_extra[-1] in perr, "the plant says which engine it runs (%s)" % perr.strip().splitlines()[:1])
    check(rc == 0, "minorctl-ctrl --lockstep --arm %s over %s on %d buses at %g Hz exits 0 (got %d)" % (arm, proto, buses, rate, rc))
    check("SAFE STOP" not in err, "no safe stop")
    check("supervision: every bound held" in out, "the run stays within the supervision bounds (with the model's joint limits)")
    check(prc == 0, "minorctl-plant exits 0 on SIGTERM")
    check(plant_counter(perr, "malformed frames") == 0 and ctrl_counter(out, "malformed frames") == 0,
          "no malformed frame on either side")
    if proto == "cia402":
        check(plant_counter(perr, "drive faults") == 0, "no drive fault")
    # Every bus: its line in the summary, and on the wire only the frames of its own joints' nodes.
    for b, name in enumerate(ifaces):
        line = re.search(r"bus %d \(%s\): frames out (\d+), in (\d+) \(([\d.]+) per cycle\), load .* ([\d.]+) %% nominal" % (b, name), out)
        check(line is not None, "the summary has a line for bus %d (%s)" % (b, name))
        if line:
            print("info: bus %d (%s): load %s %% nominal" % (b, name, line.group(4)))
        joints = [j for j in range(7) if j * buses // 7 == b]  # the default split of --buses
        seen = {node_of_frame(proto, i, d) for _, i, d in taps[b].snapshot()} - {None}
        nodes = {j + 1 for j in joints}
        check(seen and seen <= nodes, "bus %d (%s) carried frames of its nodes %s only (saw %s)" % (b, name, sorted(nodes), sorted(seen)))
    if rc != 0:
        return
    sim = load_csv(os.path.join(sim_dir, "proposed.csv"))
    ctrl = load_csv(h.path("ctrl.csv"))
    bound = load_csv(h.path("bound.csv"))
    model = load_csv(h.path("model.csv"))
    n = len(sim)
    hold = int(round(0.2 / dt))
    check(len(ctrl) == n + hold, "ctrl CSV has the trajectory's %d samples plus %d of hold (got %d)" % (n, hold, len(ctrl)))
    n = min(n, len(ctrl))
    cols = ["%s%d" % (c, j) for c in ("q", "dq", "tau") for j in range(1, 8)]
    compare_with_bound(sim, ctrl, bound, model, n, cols, "proposed", dt, same_plant=not plant_extra)
    err_c = max(float(r["task_err"]) for r in ctrl[:n])
    err_s = max(float(r["task_err"]) for r in sim)
    print("info: %s over %s, %d buses, %g Hz: largest task error hil %.6f m, sim %.6f m; lockstep wall time %.1f s"
          % (arm, proto, buses, rate, err_c, err_s, wall))


def case_spatial_mujoco(h, spec):
    """spec arm:protocol:buses:rate. The arm in MuJoCo behind minorctl-plant (--engine mujoco): with
    the nominal model the run matches minorctl-sim's within the quantisation bound (case_spatial);
    with a payload of 1 kg the controller does not know, the run either tracks within the
    supervisor's bounds or stops on the one it crossed, and its summary says which: both outcomes
    are made to happen (the default bounds, then a task-error bound below what the payload costs)."""
    case_spatial(h, spec, plant_extra=("--engine", "mujoco"))
    setup = spatial_setup(h, spec, "spatial-mujoco")
    if setup is None:
        return
    arm, proto, buses, rate, ifaces, flags, rated = setup
    dt = 1.0 / rate
    arm_flags = ["--arm", arm, "--task", "position"]
    payload = ["--engine", "mujoco", "--payload", "1"]
    # Offline, the same run (minorctl-sim with the same plant flags): the task error the payload costs.
    sim_dir = h.path("sim-payload")
    subprocess.run([h.a.sim] + arm_flags + payload + ["--method", "proposed", "--dt", repr(dt), "--csv", sim_dir],
                   check=True, stdout=subprocess.DEVNULL)
    offline = max(float(r["task_err"]) for r in load_csv(os.path.join(sim_dir, "proposed.csv")))
    nominal = max(float(r["task_err"]) for r in load_csv(h.path("ctrl.csv"))) if os.path.exists(h.path("ctrl.csv")) else 0
    print("info: payload 1 kg: largest task error offline %.6f m (nominal model over CAN %.6f m)" % (offline, nominal))
    check(offline > 2 * nominal, "the payload is a model error that shows: %.6f m against %.6f m" % (offline, nominal))
    runs = {}
    for name, bound in (("default", []), ("tight", ["--max-task-error", repr(offline / 2)])):
        h.start_plant("--lockstep", "--arm", arm, "--period", repr(dt), *rated, *flags, *payload,
                      log="plant-payload-%s.csv" % name)
        runs[name] = h.run_ctrl("--lockstep", *arm_flags, "--method", "proposed", "--rate", repr(rate), *bound,
                                "--csv", h.path("ctrl-payload-%s.csv" % name), *flags, timeout_s=600)
        time.sleep(0.5)  # the safe stop's last frames reach the plant
        prc, perr, _ = h.stop_plant()
        check(prc == 0, "minorctl-plant exits 0 on SIGTERM (%s)" % name)
        check("mujoco engine, model error" in perr, "the plant says it runs MuJoCo with a model error")
    for name, (rc, out, err, _) in runs.items():
        row = [l for l in out.splitlines() if l.startswith("proposed")]
        status = row[0].split()[-1] if row else "-"
        if rc == 0:
            check("supervision: every bound held" in out and status == "ok",
                  "%s: exit 0 only with every bound held and the row ok (%s)" % (name, status))
            worst = max(float(r["task_err"]) for r in load_csv(h.path("ctrl-payload-%s.csv" % name)))
            check(worst <= 0.05, "%s: the logged task error %.6f m is within the default bound" % (name, worst))
            print("info: payload 1 kg, %s bounds: tracked, every bound held, largest task error %.6f m" % (name, worst))
        else:
            m = re.search(r"SAFE STOP: supervision: (.*?): joint (\d), (\S+) against the bound (\S+), at t = (\S+) s", err) or \
                re.search(r"SAFE STOP: supervision: (task error.*?)$", err, re.M)
            check(rc == 3 and m is not None, "%s: a stop is exit 3 naming the bound (got %d: %s)" % (name, rc, err.strip()[-300:]))
            check("supervision: BOUND CROSSED" in out and status == "stopped",
                  "%s: the summary says a bound was crossed and the row reads 'stopped' (%s)" % (name, status))
            print("info: payload 1 kg, %s bounds: stopped: %s" % (name, m.group(0) if m else "?"))
    # The default bounds hold (the payload costs a fraction of the 5 cm bound offline) and the tight
    # one is crossed: the two outcomes, each reported as what it is.
    check(offline < 0.05 and runs["default"][0] == 0, "with the default bounds the run tracks (offline %.6f m)" % offline)
    check(runs["tight"][0] == 3 and "task error" in runs["tight"][2],
          "with --max-task-error %.6f the stop names the task error" % (offline / 2))


# The Panda's position task 16 of minorctl-sim's study (seed 1): without the limit stage the proposed
# law drives joint 6 out of its range from t = 1.2 s (by up to 0.36 rad offline); with it the run
# keeps every joint inside and tracks the line to 2 mm (docs/results.md, "Limits inside the law").
LIMITS_TASK = ["--q0", "95.857587,0.886330,88.957917,-156.768887,26.561380,52.925707,126.324038",
               "--accel", "-0.068321,0.076294,0.249563"]


def case_spatial_limits(h, spec):
    """spec arm:protocol:buses:rate. The same task over CAN with --limits model (the default): exit 0,
    every bound held; and with --limits off: the supervisor stops on a joint position, exit 3."""
    setup = spatial_setup(h, spec, "spatial-limits")
    if setup is None:
        return
    arm, proto, buses, rate, ifaces, flags, rated = setup
    dt = 1.0 / rate
    arm_flags = ["--arm", arm, "--task", "position"] + LIMITS_TASK
    runs = {}
    for limits in ("model", "off"):
        h.start_plant("--lockstep", "--arm", arm, "--period", repr(dt), "--q0", LIMITS_TASK[1], *rated, *flags,
                      log="plant-%s.csv" % limits)
        runs[limits] = h.run_ctrl("--lockstep", *arm_flags, "--method", "proposed", "--rate", repr(rate), "--limits", limits,
                                  "--csv", h.path("ctrl-%s.csv" % limits), *flags, timeout_s=600)
        prc, _, _ = h.stop_plant()
        check(prc == 0, "minorctl-plant exits 0 on SIGTERM (--limits %s)" % limits)
    rc, out, err, _ = runs["model"]
    check(rc == 0, "with --limits model the run exits 0 (got %d; %s)" % (rc, err.strip().splitlines()[-1:] or ""))
    check("SAFE STOP" not in err, "with --limits model: no safe stop")
    check("supervision: every bound held" in out, "with --limits model every bound held")
    rows = load_csv(h.path("ctrl-model.csv"))
    lo = [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973]
    hi = [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973]
    inside = rows and all(lo[j] <= float(r["q%d" % (j + 1)]) <= hi[j] for r in rows for j in range(7))
    check(inside, "with --limits model every logged joint position is inside the Panda's range")
    if rows:
        print("info: --limits model: largest task error %.6f m over %d rows"
              % (max(float(r["task_err"]) for r in rows), len(rows)))
    rc, out, err, _ = runs["off"]
    check(rc == 3, "with --limits off the supervisor stops the run, exit 3 (got %d)" % rc)
    m = re.search(r"SAFE STOP: supervision: (.*?): joint (\d), (\S+) against the bound (\S+), at t = (\S+) s", err)
    check(m is not None and "position" in m.group(1),
          "with --limits off the safe stop names a joint position outside its limits (%s)" % (m.group(0) if m else err.strip()[-200:]))
    if m:
        print("info: --limits off: %s: joint %s, %s against %s at t = %s s" % m.groups())


# ---------------------------------------------------------------------------------------------
# The firmware as the CAN master: the Cortex-R5F image under QEMU, CAN0 bridged to the bus.
def firmware_cmd(h):
    if not h.a.firmware or not os.path.exists(h.a.firmware):
        skip("no firmware image (--firmware; tools/scripts/firmware-hil builds it)")
    need_tool("qemu-system-aarch64", "qemu-system-arm")
    return [h.a.zynqmp_run, "--timeout", "600", "--can-bridge", h.iface, h.a.firmware]


def firmware_values(out):
    """The exact values the image prints: name -> float (from the IEEE bits where given)."""
    values = {}
    for name, dec, bits in re.findall(r"^(\S+) = (\S+)(?: (0x[0-9a-f]+))?$", out, re.M):
        values[name] = struct.unpack("<d", int(bits, 16).to_bytes(8, "little"))[0] if bits and len(bits) == 18 else float(dec)
    return values


def ctrl_summary_row(out):
    """minorctl-ctrl's summary table row of the proposed law: peak, rms, three minors, flip, final, max."""
    m = re.search(r"^proposed +(\S+) +(\S+) +(\S+) +(\S+) +(\S+) +(yes|no) +(\S+) m +(\S+) m +(\S+)$", out, re.M)
    return m


def case_firmware_lockstep(h):
    cmd = firmware_cmd(h)
    a = h.a
    # The reference: minorctl-ctrl's lockstep run, and the quantisation bound of the loop.
    subprocess.run([a.bound, "--method", "proposed", "--out", h.path("bound.csv"), "--model", h.path("model.csv"),
                    "--protocol", "cia402", "--model-hold", "2"], check=True)
    h.start_plant("--lockstep", log="ctrl-plant.csv")
    rc, out, err, wall_ctrl = h.run_ctrl("--lockstep", "--method", "proposed")
    # The controller exits right after its last SYNC; a plant stopped at once may not have read
    # it yet, and then logs one braked step fewer than under the firmware, whose exit (QEMU's)
    # takes longer. So the plant gets time to read what is on the bus.
    time.sleep(0.5)
    h.stop_plant()
    check(rc == 0, "the reference minorctl-ctrl --lockstep run exits 0 (got %d)" % rc)
    row = ctrl_summary_row(out)
    check(row is not None, "minorctl-ctrl printed its summary row")
    # The firmware's run, recorded.
    need_tool("candump", "can-utils")
    dump = subprocess.Popen(["candump", "-l", h.iface], cwd=h.work, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(0.3)
    h.start_plant("--lockstep", log="fw-plant.csv")
    print("$ " + " ".join(cmd), flush=True)
    t0 = time.monotonic()
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    wall_fw = time.monotonic() - t0
    with open(h.path("firmware.out"), "w") as f:  # tools/scripts/firmware-hil prints its summary
        f.write(r.stdout)
    prc, perr, nodes = h.stop_plant()
    time.sleep(0.2)
    dump.send_signal(signal.SIGINT)
    dump.wait(timeout=10)
    print("firmware exit %d after %.1f s\nfirmware output:\n%s\nqemu stderr:\n%s" % (r.returncode, wall_fw, r.stdout.rstrip(),
                                                                                     r.stderr.rstrip()), flush=True)
    check(r.returncode == 0, "the firmware exits 0 (got %d)" % r.returncode)
    check("SAFE STOP" not in r.stdout, "no safe stop")
    check("supervision: every bound held" in r.stdout, "the firmware's supervisor: every bound held")
    check(plant_counter(perr, "drive faults") == 0 and plant_counter(perr, "malformed frames") == 0,
          "the plant saw no drive fault and no malformed frame")
    check(re.search(r"^bus: malformed frames 0, foreign frames 0, bus events 0,", r.stdout, re.M) is not None,
          "the firmware saw no malformed or foreign frame and no bus event")
    v = firmware_values(r.stdout)
    if r.returncode != 0 or row is None:
        return
    # Step by step: the plant's two logs (the same arm, driven by the two controllers).
    bound = load_csv(h.path("bound.csv"))
    ref = load_csv(h.path("ctrl-plant.csv"))
    fw = load_csv(h.path("fw-plant.csv"))
    check(len(fw) == len(ref), "the plant stepped as often under the firmware as under minorctl-ctrl (%d, %d)"
          % (len(fw), len(ref)))
    # Each run is within B_i = 2 x (running envelope) of the model, as the lockstep case checks for
    # minorctl-ctrl, so the two are within 2 B_i of each other. The plant's rows start with the
    # enabling's steps, the bound's at t = 0: row i is taken against the envelope up to bound row i,
    # which (running maximum) is at least the envelope up to its own sample.
    env = {k: 0.0 for k in JOINT_COLS}
    worst, identical, compared = 0.0, 0, 0
    for i in range(min(len(fw), len(ref))):
        bi = min(i, len(bound) - 1)
        for k in JOINT_COLS:
            env[k] = max(env[k], float(bound[bi]["e_" + k]))
        same = True
        for k in JOINT_COLS:
            d = abs(float(fw[i][k]) - float(ref[i][k]))
            same = same and d == 0
            if env[k] > 0:
                worst = max(worst, d / (4 * env[k]))
            elif d > 0:
                worst = max(worst, float("inf"))
        identical += same
        compared += 1
    print("info: %d of %d plant steps identical under the firmware and minorctl-ctrl; worst |fw-ctrl| / 2B = %.3g"
          % (identical, compared, worst))
    check(worst <= 1.0, "every plant step under the firmware is within 2 B of minorctl-ctrl's")
    # The summary: peak |tau| and the path error, within what the bound allows them to move.
    e_tau = max(math.sqrt(sum(float(b["e_tau%d" % j]) ** 2 for j in (1, 2, 3))) for b in bound)
    e_x = max(3 * float(b["e_q1"]) + 2 * float(b["e_q2"]) + float(b["e_q3"]) for b in bound)  # |dx| <= sum r_j |dq_j|
    peak_c, max_c, final_c = float(row.group(1)), float(row.group(8)), float(row.group(7))
    peak_f = v.get("summary.peak_tau_norm_Nm", float("nan"))
    max_f = v.get("summary.max_task_err_m", float("nan"))
    final_f = v.get("summary.final_task_err_m", float("nan"))
    print("info: peak |tau| firmware %.6f, ctrl %.1f (bound 4 x %.3g); max path error firmware %.6f m, ctrl %.4f m "
          "(bound 4 x %.3g m)" % (peak_f, peak_c, e_tau, max_f, max_c, e_x))
    # ctrl's table rounds to 0.1 N m and 0.1 mm: that rounding is allowed on top.
    check(abs(peak_f - peak_c) <= 4 * e_tau + 0.05, "peak |tau| matches minorctl-ctrl's within the bound")
    check(abs(max_f - max_c) <= 4 * e_x + 5e-5 and abs(final_f - final_c) <= 4 * e_x + 5e-5,
          "the path error (largest and final) matches minorctl-ctrl's within the bound")
    check(int(v.get("summary.samples", -1)) == 1501, "the firmware ran all 1501 samples")
    fw_row = re.search(r"^proposed .*$", r.stdout, re.M)
    if check(fw_row is not None and len(fw_row.group(0).split()) == len(row.group(0).split()),
             "the firmware prints minorctl-ctrl's summary table row, the same columns"):
        same = fw_row.group(0) == row.group(0)
        print("info: the firmware's table row %s minorctl-ctrl's:\n  fw:   %s\n  ctrl: %s"
              % ("equals" if same else "differs from", fw_row.group(0), row.group(0)))
    print("info: wall time minorctl-ctrl %.1f s, firmware under QEMU %.1f s" % (wall_ctrl, wall_fw))
    logs = glob.glob(os.path.join(h.work, "candump-*.log"))
    if check(len(logs) == 1, "candump -l wrote one log file of the firmware's run"):
        need_tool("tshark", "tshark")
        check_tshark_canopen(logs[0])


def case_firmware_plant_killed(h):
    cmd = firmware_cmd(h)
    bus = Bus(h.iface)
    h.start_plant("--lockstep")
    rc, out, err, _ = kill_plant_mid_run(h, cmd, bus, is_running_rpdo, "firmware", wait_s=300, exit_wait_s=120)
    check(rc == 6, "the firmware exits 6, safe stop (got %d)" % rc)
    check(re.search(r"SAFE STOP: node (\d+): (TPDO1 timeout|heartbeat lost)", out) is not None,
          "the message names a node and 'TPDO1 timeout' or 'heartbeat lost'")
    check_cia402_stop_after_feedback(bus.snapshot(), "firmware")
    check("supervision: every bound held" not in out, "no success reported")


def case_firmware_no_drives(h):
    """No plant on the bus: the firmware says which node never came up and exits 5, within its boot
    timeout (3 s of R5 time), with no success reported and nothing enabled."""
    cmd = firmware_cmd(h)
    bus = Bus(h.iface)
    print("$ " + " ".join(cmd), flush=True)
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    time.sleep(0.1)
    bus.close()
    print("firmware exit %d\nfirmware output:\n%s" % (r.returncode, r.stdout.rstrip()), flush=True)
    check(r.returncode == 5, "the firmware exits 5, not started (got %d)" % r.returncode)
    check(re.search(r"error: node [123]: .*no boot-up, or its configuration failed, within 3000 ms", r.stdout) is not None,
          "the message names a node that never came up")
    check("every bound held" not in r.stdout and "SAFE STOP" not in r.stdout, "no success and no run reported")
    frames = bus.snapshot()
    check(not any(0x201 <= i <= 0x203 for _, i, _ in frames), "no RPDO1 went out: nothing was enabled")


def case_firmware(h, what):
    cases = {"lockstep": lambda: case_firmware_lockstep(h), "plant-killed": lambda: case_firmware_plant_killed(h),
             "no-drives": lambda: case_firmware_no_drives(h)}
    if what not in cases:
        print("unknown firmware case " + what)
        sys.exit(2)
    cases[what]()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    for f in ("--plant", "--ctrl", "--sim", "--bound", "--work"):
        ap.add_argument(f, required=True)
    ap.add_argument("--impair", default="", help="the minorctl-impair binary (case impaired)")
    ap.add_argument("--firmware", default="", help="the Cortex-R5F CAN master image (case firmware)")
    ap.add_argument("--zynqmp-run", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools",
                                                         "scripts", "zynqmp-run"), help="tools/scripts/zynqmp-run")
    ap.add_argument("case")
    ap.add_argument("arg", nargs="?", default="")
    a = ap.parse_args()
    iface = need_vcan()
    h = Hil(a, iface)
    print("bus: %s (runner %s)" % (iface, os.environ.get("MINORCTL_VCAN_RUNNER", "?")), flush=True)
    cases = {"lockstep": lambda: case_lockstep(h, a.arg), "realtime": lambda: case_realtime(h, a.arg),
             "late-first-reply": lambda: case_late_first_reply(h, a.arg),
             "plant-killed": lambda: case_plant_killed(h), "ctrl-killed": lambda: case_ctrl_killed(h),
             "malformed": lambda: case_malformed(h), "error-frame": lambda: case_error_frame(h, a.arg),
             "bad-iface": lambda: case_bad_iface(h), "never-boots": lambda: case_never_boots(h),
             "tshark": lambda: case_tshark(h), "supervision": lambda: case_supervision(h),
             "duplicate-node": lambda: case_duplicate_node(h), "stall": lambda: case_stall(h),
             "impaired": lambda: case_impaired(h, a.arg), "soak": lambda: case_soak(h, a.arg),
             "protocol": lambda: case_protocol(h, a.arg), "twobus": lambda: case_twobus(h, a.arg),
             "spatial": lambda: case_spatial(h, a.arg),
             "spatial-limits": lambda: case_spatial_limits(h, a.arg),
             "spatial-mujoco": lambda: case_spatial_mujoco(h, a.arg),
             "spatial-mujoco-nominal": lambda: case_spatial(h, a.arg, plant_extra=("--engine", "mujoco")),
             "firmware": lambda: case_firmware(h, a.arg)}
    if a.case not in cases:
        print("unknown case " + a.case)
        return 2
    try:
        cases[a.case]()
    finally:
        if h.plant_proc is not None and h.plant_proc.poll() is None:
            h.plant_proc.kill()
    if failures:
        print("FAILED: %d check(s): %s" % (len(failures), "; ".join(failures)))
        return 1
    print("PASSED")
    return 0


if __name__ == "__main__":
    sys.exit(main())
