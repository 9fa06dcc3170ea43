#!/usr/bin/python3
"""Regenerates the section "Beyond the paper's line" of docs/results.md from `minorctl-sim --study`.

  make-study.py --sim build/tools/sim/minorctl-sim [--arm planar3|panda|iiwa14] [--csv-dir DIR] [--check]

For each arm (default: all three) runs the default study (and, on the planar arm, the same with
a wider guard, --minor-epsilon 0.01), writes DIR/<key>.csv (one row per task and variant;
DIR defaults to build/study, the files are a few MB and not kept in git), rewrites the block
<!-- BEGIN study-<key> --> of docs/results.md with what the program prints, and draws
docs/figures/study/<key>-cdf.png (kappa = 0 against the study's best variant) and, for each task
where that variant helps most, <key>-task<k>.png (the paper's Figs. 2-4 for both: the arm's
motion (planar) or joint angles, the kept minors, the torque norm). With --check it only
compares the block with what the program prints now and exits 1 on a difference (a CTest runs this).
A study or task CSV with no or partial data is named with why (tools/scripts/run_data.py), its
figure is left out, and the script exits 1 at the end, never with a traceback.
Only python3-numpy and python3-matplotlib (Debian) are needed.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

import doc_blocks  # next to this script
import run_data

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DOC = os.path.join(ROOT, "docs", "results.md")
FIG_DIR = os.path.join(ROOT, "docs", "figures", "study")

# The studies of the section: (arm, task, extra flags, block key).
# The spatial arms' studies without limits in the law (as the paper), then with the model's
# limits (--limits model, their default; tables only, no figures).
ARMS = (("planar3", "position", [], "planar3-position"),
        ("planar3", "position", ["--minor-epsilon", "0.01"], "planar3-position-eps0.01"),
        ("panda", "pose", ["--limits", "off"], "panda-pose"),
        ("panda", "pose", ["--limits", "model"], "panda-pose-limits"),
        ("iiwa14", "position", ["--limits", "off"], "iiwa14-position"),
        ("iiwa14", "position", ["--limits", "model"], "iiwa14-position-limits"))
NO_FIGURES = {"panda-pose-limits", "iiwa14-position-limits"}


def run(binary, *args):
    try:
        r = subprocess.run([binary, *args], capture_output=True, text=True)
    except OSError as e:
        raise SystemExit("make-study: cannot run %s: %s" % (binary, e.strerror))
    if r.returncode != 0:
        last = [l for l in r.stderr.splitlines() if l.strip()]
        raise SystemExit("make-study: %s %s failed: exit %d; last line of stderr: %s"
                         % (binary, " ".join(args), r.returncode, last[-1] if last else "(none)"))
    return r.stdout


def study(binary, arm, task, extra, csv_dir=None):
    args = ["--study", "--arm", arm, "--task", task, *extra]
    if csv_dir:
        args += ["--csv", csv_dir]
    return run(binary, *args)


def replace_block(text, name, body):
    try:
        return doc_blocks.replace_block(text, name, body)
    except doc_blocks.MissingBlock:
        raise SystemExit("make-study: docs/results.md has no block " + name)


def variant_flags(name):
    """minorctl-sim flags of a study variant: kappa=K, log:kappa=K, speed:kappa=K."""
    forms = {"log": "log-measure", "speed": "speed-scaled"}
    if ":" in name:
        return ["--method", "proposed", "--null-space", forms[name.split(":")[0]], "--kappa", name.split("=")[1]]
    return ["--method", "proposed", "--kappa", name.split("=")[1]]


def plots(binary, arm, task, extra, key, out, csv_path):
    """Draws the study's figures; False when a CSV had no or partial data or the plotting packages
    are missing (named on stderr)."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import numpy as np
    except ImportError as e:
        print("make-study: %s: figures not drawn: %s (apt-get install python3-matplotlib python3-numpy)"
              % (key, e), file=sys.stderr)
        return False

    best = re.search(r"^best: (\S+)", out, re.M)
    if not best or best.group(1) == "none":
        return True
    best = best.group(1)
    study_rows = run_data.read_rows(csv_path)
    if study_rows.problem:
        print("make-study: %s: %s; its figures are not drawn" % (key, study_rows.problem), file=sys.stderr)
        return False
    rows = study_rows.dicts()
    complete = True
    os.makedirs(FIG_DIR, exist_ok=True)
    cols = (("peak_tau", "peak |tau| [N m]", True), ("max_err", "largest task error [m]", True),
            ("smallest_minor", "smallest kept |minor| reached", True))
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
    for ax, (col, label, logx) in zip(axes, cols):
        for name, style in (("kappa=0", "-"), (best, "--")):
            v = np.sort([float(r[col]) for r in rows if r["variant"] == name])
            v = np.maximum(v, 1e-12) if logx else v
            ax.step(v, np.arange(1, len(v) + 1) / len(v), style, where="post", label=name)
        if logx:
            ax.set_xscale("log")
        ax.set_xlabel(label)
        ax.set_ylabel("fraction of tasks")
        ax.grid(True, which="both", lw=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("%s, %s task: kappa = 0 against %s over the study's tasks" % (arm, task, best))
    fig.tight_layout()
    fig.savefig(os.path.join(FIG_DIR, key + "-cdf.png"), dpi=100)
    plt.close(fig)

    for m in re.finditer(r"^helped: task (\d+) --q0 (\S+) --accel (\S+)", out, re.M):
        k, q0, accel = m.groups()
        runs = {}
        for name in ("kappa=0", best):
            with tempfile.TemporaryDirectory() as tmp:
                run(binary, "--arm", arm, "--task", task, *extra, "--q0", q0, "--accel", accel, "--csv", tmp,
                    *variant_flags(name))
                r = run_data.load_run(os.path.join(tmp, "proposed.csv"), "%s task %s, %s" % (key, k, name))
                if r.problem:
                    print("make-study: %s" % run_data.describe(r), file=sys.stderr)
                    complete = False
                if len(r) > 1:
                    runs[name] = r
        if len(runs) < 2:
            print("make-study: %s-task%s.png not drawn: a variant has fewer than 2 samples" % (key, k), file=sys.stderr)
            complete = False
            continue
        fig, axes = plt.subplots(1, 3, figsize=(13, 4))
        for (name, r), color in zip(runs.items(), ("C3", "C0")):
            t = r["t"]
            ax = axes[0]
            if arm == "planar3":  # Fig. 2: the arm every 0.25 s
                phi = np.cumsum(np.stack([r["q1"], r["q2"], r["q3"]]), axis=0)
                x = np.vstack([np.zeros_like(t), np.cumsum(np.cos(phi), axis=0)])
                y = np.vstack([np.zeros_like(t), np.cumsum(np.sin(phi), axis=0)])
                for i in range(0, len(t), max(1, int(round(0.25 / (t[1] - t[0]))))):
                    ax.plot(x[:, i], y[:, i], "-", color=color, lw=0.7, alpha=0.6)
                ax.plot(x[-1], y[-1], "k-", lw=1)
                ax.set_aspect("equal")
                ax.set_xlabel("x [m]")
                ax.set_ylabel("y [m]")
                ax.set_title("arm every 0.25 s (Fig. 2)")
            else:  # the joint angles
                for j in range(1, 8):
                    ax.plot(t, r["q%d" % j], "-", color=color, lw=0.8)
                ax.set_xlabel("t [s]")
                ax.set_ylabel("joint angles [rad]")
                ax.set_title("joint angles")
            minors = [c for c in r if c.startswith("minor_") and np.any(r[c] != 0)]
            for c in minors:  # Fig. 3: each kept minor divided by its start value
                axes[1].plot(t, r[c] / r[c][0], "-", color=color, lw=0.8)
            axes[2].semilogy(t, np.maximum(r["tau_norm"], 1e-3), "-", color=color, lw=1, label=name)  # Fig. 4
        axes[1].axhline(0.0, color="k", lw=0.5)
        axes[1].set_xlabel("t [s]")
        axes[1].set_ylabel("minor / its start value")
        axes[1].set_title("kept minors (Fig. 3); red kappa = 0, blue " + best)
        axes[2].set_xlabel("t [s]")
        axes[2].set_ylabel("|tau| [N m]")
        axes[2].set_title("torque norm (Fig. 4)")
        axes[2].legend(fontsize=8)
        for ax in axes:
            ax.grid(True, lw=0.3)
        fig.suptitle("%s, %s task %s: %s --q0 %s --accel %s" % (arm, task, k, " ".join(extra), q0, accel), fontsize=9)
        fig.tight_layout()
        fig.savefig(os.path.join(FIG_DIR, "%s-task%s.png" % (key, k)), dpi=100)
        plt.close(fig)
    return complete


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sim", required=True)
    ap.add_argument("--arm", choices=sorted({a for a, _, _, _ in ARMS}))
    ap.add_argument("--csv-dir", default=os.path.join(ROOT, "build", "study"))
    ap.add_argument("--check", action="store_true")
    args = ap.parse_args()
    text = open(DOC).read()
    new = text
    drawn = True
    for arm, task, extra, key in ARMS:
        if args.arm and arm != args.arm:
            continue
        if args.check:
            out = study(args.sim, arm, task, extra)
        else:
            os.makedirs(args.csv_dir, exist_ok=True)
            with tempfile.TemporaryDirectory() as tmp:
                out = study(args.sim, arm, task, extra, tmp)
                csv_path = os.path.join(args.csv_dir, key + ".csv")
                shutil.move(os.path.join(tmp, "study.csv"), csv_path)
            if key not in NO_FIGURES:
                drawn &= plots(args.sim, arm, task, extra, key, out, csv_path)
        new = replace_block(new, "study-" + key, "```\n" + out + "```\n")
    if doc_blocks.check_or_write(DOC, text, new, args.check, "make-study.py", "minorctl-sim --study"):
        return 1
    return 0 if args.check or drawn else 1


if __name__ == "__main__":
    sys.exit(main())
