#!/usr/bin/python3
"""Regenerates the section "A plant that is not the controller" of docs/results.md: the four laws
against a plant whose model is wrong on purpose (minorctl-sim's model-error flags, docs/engines.md),
with the project's own engine and with MuJoCo, on the paper's planar arm and the Panda.

  make-robustness.py --sim build/tools/sim/minorctl-sim [--check] [--jobs N]
  tools/scripts/with-vcan -- make-robustness.py --sim ... --hil build [--check]

Each condition is one `minorctl-sim --method all --summary --bounds` run with the controller's model
left nominal; a table cell is the task error (final / largest, mm), the peak |tau| (N m) and what
the supervision bounds of minorctl-ctrl would have done (--bounds: `held`, or the first bound crossed
with its joint and time). Then the remedies: which gains or options bring the proposed law back when
the model is off. With --check it only compares the blocks with what the program prints now and
exits 1 on a difference (a CTest runs this). With --hil BUILD it also (or, with --hil-only, only)
runs the proposed law over CAN: BUILD's minorctl-ctrl against minorctl-plant --engine mujoco with the
same model errors (CiA 402, the Panda's seven drives on one vcan, lockstep at 500 Hz), and rewrites
that block; it needs a vcan interface (vcan3 where tools/scripts/hil-tests made it, else
MINORCTL_TEST_IFACE or vcan0: run it inside with-vcan); without one it exits 77 (skipped). A run that fails is named with its exit status and the
last line of its stderr, and the script exits 1, never with a traceback.
"""
import argparse
import concurrent.futures
import os
import re
import subprocess
import sys
import tempfile
import time

import doc_blocks  # next to this script

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DOC = os.path.join(ROOT, "docs", "results.md")
METHODS = ("proposed", "khatib", "hollerbach-suh", "rdc")
ENGINES = ("own", "mujoco")

# (label, flags): the kinds of model error, two or three levels each, per arm. The Panda's friction
# is a share of each joint's torque limit (87 N m for joints 1-4, 12 N m for 5-7).
PANDA_LIMITS_NM = (87, 87, 87, 87, 12, 12, 12)


def share_of_limits(fraction):
    return ",".join("%g" % (fraction * t) for t in PANDA_LIMITS_NM)


CONDITIONS = {
    "planar3": (
        ("nominal", []),
        ("payload 1 kg", ["--payload", "1"]),
        ("payload 3 kg", ["--payload", "3"]),
        ("masses +10 %", ["--mass-scale", "1.1"]),
        ("Coulomb 5 N m", ["--coulomb", "5"]),
        ("Coulomb 20 N m", ["--coulomb", "20"]),
        ("viscous 5 N m s/rad", ["--viscous", "5"]),
        ("armature 0.5 kg m²", ["--armature", "0.5"]),
        ("encoder 2^12", ["--encoder-counts", "4096"]),
        ("encoder 2^16", ["--encoder-counts", "65536"]),
        ("encoder 2^20", ["--encoder-counts", "1048576"]),
        ("ripple 5 %", ["--torque-ripple", "0.05"]),
        ("noise 2 N m", ["--torque-noise", "2"]),
        ("delay 1 cycle", ["--extra-delay", "1"]),
    ),
    "panda": (
        ("nominal", []),
        ("payload 1 kg", ["--payload", "1"]),
        ("payload 3 kg", ["--payload", "3"]),
        ("masses +10 %", ["--mass-scale", "1.1"]),
        ("Coulomb 2 % of limit", ["--coulomb", share_of_limits(0.02)]),
        ("Coulomb 5 % of limit", ["--coulomb", share_of_limits(0.05)]),
        ("viscous 1 N m s/rad", ["--viscous", "1"]),
        ("armature 0.1 kg m²", ["--armature", "0.1"]),
        ("encoder 2^12", ["--encoder-counts", "4096"]),
        ("encoder 2^16", ["--encoder-counts", "65536"]),
        ("encoder 2^20", ["--encoder-counts", "1048576"]),
        ("ripple 5 %", ["--torque-ripple", "0.05"]),
        ("noise 0.5 N m", ["--torque-noise", "0.5"]),
        ("delay 1 cycle", ["--extra-delay", "1"]),
    ),
}
ARM_FLAGS = {"planar3": [], "panda": ["--arm", "panda", "--task", "position"]}

# The remedies, on the proposed law with MuJoCo as the plant: (condition, [(option label, flags)]).
REMEDY_OPTIONS = (("as the paper (no correction)", []),
                  ("--clik 10", ["--clik", "10"]),
                  ("--clik 50", ["--clik", "50"]),
                  ("--kp 1600 --kv 80", ["--kp", "1600", "--kv", "80"]),
                  ("--clik 50 --kp 1600 --kv 80", ["--clik", "50", "--kp", "1600", "--kv", "80"]))
REMEDY_CONDITIONS = {"planar3": (("payload 3 kg", ["--payload", "3"]), ("Coulomb 20 N m", ["--coulomb", "20"])),
                     "panda": (("payload 3 kg", ["--payload", "3"]),
                               ("Coulomb 5 % of limit", ["--coulomb", share_of_limits(0.05)]))}

# Over CAN, the proposed law on the Panda against MuJoCo: the conditions of this subset.
HIL_CONDITIONS = ("nominal", "payload 3 kg", "Coulomb 5 % of limit")  # 1 kg: HilSpatial_..._MujocoPlant...
HIL_FLAGS = ["--lockstep", "--arm", "panda", "--task", "position", "--rate", "500"]
HIL_PLANT = ["--lockstep", "--arm", "panda", "--task", "position", "--period", "0.002",
             "--rated-torque", ",".join("%g" % t for t in PANDA_LIMITS_NM), "--engine", "mujoco"]

SHORT = (("task error", "task"), ("orientation error", "orientation"), ("joint position outside", "range"),
         ("joint velocity", "speed"), ("joint torque", "torque"), ("changed faster", "jump"),
         ("near-singular", "singular"), ("torque saturated", "saturated"), ("torque range clamped", "clamped"),
         ("reported a fault", "fault"), ("non-finite", "non-finite"))


class RunFailed(Exception):
    pass


def run_sim(binary, args):
    """minorctl-sim's stdout; exit 0 (every bound held) and 4 (a bound crossed) are results."""
    try:
        r = subprocess.run([binary, *args], capture_output=True, text=True)
    except OSError as e:
        raise RunFailed("cannot run %s: %s" % (binary, e.strerror))
    if r.returncode not in (0, 1, 4):
        last = [l for l in r.stderr.splitlines() if l.strip()]
        raise RunFailed("minorctl-sim %s: exit %d; last line of stderr: %s"
                        % (" ".join(args), r.returncode, last[-1] if last else "(none)"))
    return r.stdout


def parse(out, args, methods=METHODS):
    """{method: [final m, max m, peak N m, status, outcome]} from a --summary --bounds run."""
    rows = {}
    for line in out.splitlines():
        words = line.split()
        # "proposed 19.4 16.2 8.418e-08 345 yes 0.0014 m 0.0015 m ok" (the position task's columns)
        if len(words) > 6 and words[0] in methods and words[-2] == "m" and words[-4] == "m":
            rows[words[0]] = [float(words[-5]), float(words[-3]), float(words[1]), words[-1]]
        m = re.match(r"bounds: (\S+): (.*)$", line)
        if m and m.group(1) in rows:
            rows[m.group(1)].append(outcome(m.group(2)))
    missing = [k for k in methods if k not in rows or len(rows[k]) != 5]
    if missing:
        raise RunFailed("minorctl-sim %s printed no summary or bounds line for %s" % (" ".join(args), ", ".join(missing)))
    return rows


def outcome(text):
    """`held`, or the first bound crossed: kind, joint and time."""
    if text == "every bound held":
        return "held"
    first = text.split("; ")[0]
    kind = next((short for long, short in SHORT if long in first), first)
    joint = re.search(r"joint (\d)", first)
    t = re.search(r"at t = ([\d.]+) s", first)
    return "%s%s at %s s" % (kind, " j" + joint.group(1) if joint else "", t.group(1) if t else "?")


def cell(r):
    final, largest, peak, status, what = r
    stop = "" if status == "ok" else " (%s)" % status
    return "%.1f / %.1f mm, %s N m, %s%s" % (1e3 * final, 1e3 * largest, "%.3g" % peak, what, stop)


def table(binary, arm, engine, pool):
    runs = [(label, ARM_FLAGS[arm] + ["--engine", engine] + flags + ["--method", "all", "--summary", "--bounds"])
            for label, flags in CONDITIONS[arm]]
    results = list(pool.map(lambda r: parse(run_sim(binary, r[1]), r[1]), runs))
    lines = ["| model error | " + " | ".join(METHODS) + " |", "|---" * (len(METHODS) + 1) + "|"]
    for (label, _), rows in zip(runs, results):
        lines.append("| %s | %s |" % (label, " | ".join(cell(rows[m]) for m in METHODS)))
    return "\n".join(lines) + "\n"


def remedies(binary, arm, pool):
    jobs = []
    for cond, cflags in REMEDY_CONDITIONS[arm]:
        for opt, oflags in REMEDY_OPTIONS:
            jobs.append((cond, opt, ARM_FLAGS[arm] + ["--engine", "mujoco"] + cflags + oflags
                         + ["--method", "proposed", "--summary", "--bounds"]))
    results = list(pool.map(lambda j: parse(run_sim(binary, j[2]), j[2], ("proposed",))["proposed"], jobs))
    lines = ["| model error | proposed law with | final / largest task error, peak \\|tau\\|, bounds |", "|---|---|---|"]
    for (cond, opt, _), r in zip(jobs, results):
        shown = "`%s`" % opt if opt.startswith("-") else opt
        lines.append("| %s | %s | %s |" % (cond, shown, cell(r)))
    return "\n".join(lines) + "\n"


def hil_run(build, iface, label, flags, work):
    """The proposed law over CAN against MuJoCo with the model error `flags`: (final m, max m, peak N m,
    status, outcome) from minorctl-ctrl's summary and supervision lines."""
    plant = os.path.join(build, "tools", "plant", "minorctl-plant")
    ctrl = os.path.join(build, "tools", "ctrl", "minorctl-ctrl")
    ready = os.path.join(work, "plant.ready")
    err_path = os.path.join(work, "plant.stderr")
    cmd = [plant, "--iface", iface, *HIL_PLANT, *flags, "--ready-file", ready]
    try:
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=open(err_path, "w"))
    except OSError as e:
        raise RunFailed("cannot run %s: %s" % (plant, e.strerror))
    try:
        deadline = time.monotonic() + 20
        while not os.path.exists(ready):
            if proc.poll() is not None or time.monotonic() > deadline:
                raise RunFailed("minorctl-plant %s did not come up: %s" % (label, open(err_path).read().strip()[-300:]))
            time.sleep(0.02)
        args = ["--iface", iface, *HIL_FLAGS, "--method", "proposed"]
        r = subprocess.run([ctrl, *args], capture_output=True, text=True, timeout=600)
    finally:
        proc.terminate()
        proc.wait(timeout=20)
        if os.path.exists(ready):
            os.remove(ready)
    if r.returncode not in (0, 3):
        last = [l for l in r.stderr.splitlines() if l.strip()]
        raise RunFailed("minorctl-ctrl (%s): exit %d; last line of stderr: %s" % (label, r.returncode, last[-1] if last else "(none)"))
    # "proposed ... 0.0014 m 0.0015 m ok" and "supervision: every bound held; ..." or
    # "supervision: BOUND CROSSED; <counts>; <the first bound crossed>"
    words = next((l.split() for l in r.stdout.splitlines() if l.startswith("proposed ")), None)
    sup = re.search(r"^supervision: (.*)$", r.stdout, re.M)
    if not words or len(words) < 7 or words[-2] != "m" or not sup:
        raise RunFailed("minorctl-ctrl (%s) printed no summary row or supervision line" % label)
    held = sup.group(1).startswith("every bound held")
    what = "held" if held else outcome(sup.group(1).split("; ", 2)[-1])
    return [float(words[-5]), float(words[-3]), float(words[1]), words[-1], what]


def hil_table(build, iface):
    flags = dict(CONDITIONS["panda"])
    lines = ["| model error (MuJoCo's arm, over CAN) | proposed law: final / largest task error, peak \\|tau\\|, supervision |",
             "|---|---|"]
    with tempfile.TemporaryDirectory() as work:
        for label in HIL_CONDITIONS:
            lines.append("| %s | %s |" % (label, cell(hil_run(build, iface, label, flags[label], work))))
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sim", required=True)
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--jobs", type=int, default=max(1, os.cpu_count() or 1))
    ap.add_argument("--hil", metavar="BUILD", help="also the runs over CAN, with BUILD's minorctl-plant and minorctl-ctrl")
    ap.add_argument("--hil-only", action="store_true", help="with --hil: only the runs over CAN")
    args = ap.parse_args()
    # The closed-loop bus of tests/hil when tools/scripts/hil-tests made it, else with-vcan's first.
    iface = "vcan3" if os.path.exists("/sys/class/net/vcan3") else os.environ.get("MINORCTL_TEST_IFACE", "vcan0")
    if args.hil and os.environ.get("MINORCTL_VCAN_UNAVAILABLE"):
        print("make-robustness: no vcan for --hil: %s" % os.environ["MINORCTL_VCAN_UNAVAILABLE"], file=sys.stderr)
        return 77
    text = open(DOC).read()
    new = text
    try:
        if args.hil:
            new = doc_blocks.replace_block(new, "robustness-panda-hil", hil_table(args.hil, iface))
        with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
            for arm in (() if args.hil_only else CONDITIONS):
                for engine in ENGINES:
                    new = doc_blocks.replace_block(new, "robustness-%s-%s" % (arm, engine), table(args.sim, arm, engine, pool))
                new = doc_blocks.replace_block(new, "robustness-%s-remedies" % arm, remedies(args.sim, arm, pool))
    except RunFailed as e:
        print("make-robustness: %s" % e, file=sys.stderr)
        return 1
    except doc_blocks.MissingBlock as e:
        print("make-robustness: docs/results.md has no block %s" % e, file=sys.stderr)
        return 1
    return doc_blocks.check_or_write(DOC, text, new, args.check, "make-robustness.py",
                                     "minorctl-sim and minorctl-ctrl (robustness)")


if __name__ == "__main__":
    sys.exit(main())
