#!/usr/bin/python3
"""Searches a start pose and line direction for a 7-joint arm's default scenario on which the
proposed law stays inside every limit of the model, so that minorctl-ctrl's supervisor (which
watches the model's joint limits) lets the run through.

  choose-start.py --sim build/tools/sim/minorctl-sim --arm panda --task position [--tries 300] [--seed 1]
                  [--max-torque 14.4]
  choose-start.py --sim ... --urdf arm.urdf --base LINK --tip LINK [--task position|pose]   (your arm)

Each candidate: q0 uniform inside each joint's range less 15 % of it at both ends (a continuous
joint, which has no range: in [-pi, pi]), a line
direction uniform on the sphere, the scenario's 0.5 m in 3 s (|a| = 4 L / T^2). It is kept when
the proposed law, at 500 Hz and at 1 kHz, keeps every joint 0.1 rad inside its range, below 70 %
of its speed limit and 50 % of its torque limit (and below --max-torque N m, for drives whose
range is smaller: 14.4 N m is 80 % of an AK80-9's 18 N m, docs/protocol.md), tracks within 2 mm and reports no near-singular
or saturated sample. Prints the first candidate that passes, with the margins it had, and exits 0;
exits 1 if none of --tries did. The search is seeded: the same flags give the same answer.
"""
import argparse
import csv
import math
import os
import random
import subprocess
import sys
import tempfile


def run(sim, arm_flags, q0_deg, accel, dt, out):
    r = subprocess.run([sim] + arm_flags + ["--method", "proposed", "--dt", repr(dt),
                        "--q0", ",".join("%.6f" % v for v in q0_deg), "--accel", ",".join("%.9f" % a for a in accel),
                        "--csv", out], capture_output=True, text=True)
    if r.returncode != 0:
        return None
    rows = list(csv.DictReader(open(os.path.join(out, "proposed.csv"))))
    lim = list(csv.DictReader(open(os.path.join(out, "limits.csv"))))
    return rows, lim


def margins(rows, lim):
    """Smallest position margin [rad], largest speed and torque as a fraction of the limit, largest
    |tau_j| [N m], largest error."""
    pos, spd, trq, peak = math.inf, 0.0, 0.0, 0.0
    for j, l in enumerate(lim, start=1):
        qs = [float(r["q%d" % j]) for r in rows]
        pos = min(pos, min(qs) - float(l["q_min"]), float(l["q_max"]) - max(qs))
        spd = max(spd, max(abs(float(r["dq%d" % j])) for r in rows) / float(l["dq_max"]))
        tau = max(abs(float(r["tau%d" % j])) for r in rows)
        trq = max(trq, tau / float(l["tau_max"]))
        peak = max(peak, tau)
    err = max(float(r["task_err"]) for r in rows)
    return pos, spd, trq, peak, err


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sim", required=True)
    ap.add_argument("--arm", default="panda")
    ap.add_argument("--task", default="position")
    ap.add_argument("--urdf", help="a 7-joint arm from this URDF instead of --arm (with --base, --tip)")
    ap.add_argument("--base")
    ap.add_argument("--tip")
    ap.add_argument("--tries", type=int, default=300)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--max-torque", type=float, default=math.inf, help="N m, every joint")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    arm_flags = (["--urdf", a.urdf, "--base", a.base or "", "--tip", a.tip or ""] if a.urdf else ["--arm", a.arm]) \
        + ["--task", a.task]
    length_m, duration_s = 0.5, 3.0
    amag = 4 * length_m / duration_s ** 2
    with tempfile.TemporaryDirectory() as tmp:
        # The limits, from a run of the default scenario.
        first = run(a.sim, arm_flags, [0] * 7, [0, 0, 0], 0.002, tmp)
        if first is None:
            print("minorctl-sim does not run %s" % " ".join(arm_flags))
            return 2
        lim = list(csv.DictReader(open(os.path.join(tmp, "limits.csv"))))
        del first
        for k in range(a.tries):
            q0 = []
            for l in lim:
                lo, hi = float(l["q_min"]), float(l["q_max"])
                if math.isinf(hi - lo):
                    lo, hi = -math.pi, math.pi
                w = 0.15 * (hi - lo)
                q0.append(math.degrees(rng.uniform(lo + w, hi - w)))
            d = [rng.gauss(0, 1) for _ in range(3)]
            n = math.sqrt(sum(x * x for x in d))
            accel = [amag * x / n for x in d]
            ok = True
            report = []
            for dt in (0.002, 0.001):
                r = run(a.sim, arm_flags, q0, accel, dt, tmp)
                if r is None:
                    ok = False
                    break
                rows, _ = r
                statuses = {row["status"] for row in rows} if "status" in rows[0] else {"ok"}
                pos, spd, trq, peak, err = margins(rows, lim)
                report.append((dt, pos, spd, trq, peak, err))
                if pos < 0.1 or spd > 0.7 or trq > 0.5 or peak > a.max_torque or err > 0.002 or statuses - {"ok"}:
                    ok = False
                    break
            if ok:
                print("try %d: q0 [rad] %s" % (k, ", ".join("%.4f" % math.radians(v) for v in q0)))
                print("direction %s" % ", ".join("%.4f" % (x / amag) for x in accel))
                for dt, pos, spd, trq, peak, err in report:
                    print("dt %.3f s: position margin %.3f rad, peak speed %.0f %%, peak torque %.0f %% of the limits "
                          "(%.1f N m), max error %.4f m" % (dt, pos, 100 * spd, 100 * trq, peak, err))
                return 0
    print("no start found in %d tries" % a.tries)
    return 1


if __name__ == "__main__":
    sys.exit(main())
