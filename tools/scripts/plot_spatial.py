#!/usr/bin/python3
"""Turns the CSVs of `minorctl-sim --arm panda|iiwa14` into the spatial arms' figures.

  plot_spatial.py CSV_DIR OUT_DIR [--title TEXT]

Writes OUT_DIR/path3d.png (the proposed law's tool path in 3-D with a few arm poses),
minors.png (the kept minors of the proposed law over time, each divided by its start value),
torque_norm.png (|tau| of the four methods) and joint_torque.png (each joint's torque against its
limit, from CSV_DIR/limits.csv, which minorctl-sim writes from the model). A run with no or partial
data is named with why (tools/scripts/run_data.py) and the figures are drawn from what there is.
Exit status: 0 every run had its samples, 1 a run had no or partial data (each named on stderr),
2 bad usage.
Only python3-numpy and python3-matplotlib (Debian) are needed.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import run_data  # noqa: E402  (next to this script)

METHODS = ["proposed", "khatib", "hollerbach-suh", "rdc"]


def joints(r):
    return sorted(int(k[1:]) for k in r if k.startswith("q") and k[1:].isdigit())


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv_dir")
    ap.add_argument("out_dir")
    ap.add_argument("--title", default="")
    args = ap.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)
    runs, bad = run_data.load_runs(args.csv_dir, METHODS, "plot_spatial.py")
    suffix = (" (" + args.title + ")") if args.title else ""
    if "proposed" in runs:
        draw_proposed(runs, args.out_dir, suffix)
    else:
        for name in ("path3d.png", "minors.png"):
            run_data.not_drawn(args.out_dir, name, "the proposed run has no samples", "plot_spatial.py")
    if not runs:
        for name in ("torque_norm.png", "joint_torque.png"):
            run_data.not_drawn(args.out_dir, name, "no run has samples in " + args.csv_dir, "plot_spatial.py")
        return 1
    draw_torques(runs, args.out_dir, suffix)
    limits = run_data.load_run(os.path.join(args.csv_dir, "limits.csv"))
    if limits.problem or "tau_max" not in limits:
        run_data.not_drawn(args.out_dir, "joint_torque.png", "limits.csv: %s" % (limits.problem or "no column tau_max"),
                           "plot_spatial.py")
        return 1
    draw_joint_torques(runs, limits["tau_max"], args.out_dir, suffix)
    return 1 if bad else 0


def draw_proposed(runs, out_dir, suffix):
    r = runs["proposed"]
    t = r["t"]
    n = len(joints(r))

    # The tool path in 3-D with the arm at five instants.
    fig = plt.figure(figsize=(6, 5.5))
    ax = fig.add_subplot(projection="3d")
    for m, run in runs.items():
        ax.plot(run["tool_x"], run["tool_y"], run["tool_z"], lw=1.5 if m == "proposed" else 0.8, label=m)
    for k, i in enumerate(np.linspace(0, len(t) - 1, 5).astype(int)):
        pts = [[0.0, 0.0, 0.0]] + [[r["j%d_%s" % (j, a)][i] for a in "xyz"] for j in range(1, n + 1)]
        pts.append([r["tool_x"][i], r["tool_y"][i], r["tool_z"][i]])
        pts = np.array(pts)
        ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], "o-", color=plt.cm.viridis(k / 4.0), ms=2.5, lw=1,
                label="arm, t = %.2f s" % t[i] if k in (0, 4) else None)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title("Tool path" + suffix, fontsize=10)
    ax.legend(loc="upper left", fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "path3d.png"), dpi=110)
    plt.close(fig)

    # The kept minors of the proposed law (a masked minor is 0 throughout and left out here).
    fig, ax = plt.subplots(figsize=(6.5, 4))
    names = [k for k in r if k.startswith("minor_") and np.any(r[k] != 0)]
    for name in names:
        ax.plot(t, r[name] / r[name][0], lw=0.9, label=name[6:] if len(names) <= 8 else None)
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("minor / minor at t = 0")
    ax.set_title("Kept minors, proposed method (%d)%s" % (len(names), suffix), fontsize=10)
    if len(names) <= 8:
        ax.legend(fontsize=7, ncol=2)
    ax.grid(True, lw=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "minors.png"), dpi=110)
    plt.close(fig)


def draw_torques(runs, out_dir, suffix):
    # |tau| of the four methods.
    fig, ax = plt.subplots(figsize=(6.5, 4))
    for m, run in runs.items():
        ax.plot(run["t"], run["tau_norm"], lw=1, label=m)
    ax.set_yscale("log")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("|tau| [N m]")
    ax.set_title("Torque norm" + suffix, fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(True, lw=0.3, which="both")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "torque_norm.png"), dpi=110)
    plt.close(fig)


def draw_joint_torques(runs, limits, out_dir, suffix):
    # Each joint's torque against its limit.
    n = len(joints(next(iter(runs.values()))))
    fig, axes = plt.subplots(n, 1, figsize=(6.5, 1.3 * n + 0.6), sharex=True)
    for j in range(1, n + 1):
        ax = axes[j - 1]
        for m, run in runs.items():
            ax.plot(run["t"], run["tau%d" % j], lw=0.8, label=m if j == 1 else None)
        lim = limits[j - 1]
        ax.axhline(lim, color="r", lw=0.6, ls="--")
        ax.axhline(-lim, color="r", lw=0.6, ls="--")
        ax.set_ylim(-2.5 * lim, 2.5 * lim)
        ax.set_ylabel("tau%d" % j, fontsize=8)
        ax.tick_params(labelsize=7)
    axes[0].set_title("Joint torques against the limits (dashed)" + suffix, fontsize=10)
    axes[0].legend(fontsize=6, ncol=4, loc="upper right")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "joint_torque.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
