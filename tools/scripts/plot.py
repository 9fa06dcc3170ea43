#!/usr/bin/python3
"""Turns the CSVs of minorctl-sim / minorctl-ctrl into the paper's figures.

  plot.py CSV_DIR OUT_DIR [--title TEXT]

Writes OUT_DIR/fig2_arm_motion.png (the proposed law's arm motion, Fig. 2),
fig3_minors.png (minor profiles of the proposed law, Fig. 3) and
fig4_torque_norm.png (torque-norm profiles of the four methods, Fig. 4).
A run whose CSV is missing, empty, header-only or truncated is named with why (its exit status and
last log line, where run-hil left CSV_DIR/<method>.status and .log); the figures are drawn from
what there is (a figure with no data at all is not written, and an old one is removed).
Exit status: 0 every run asked for had its samples, 1 a run had no or partial data or failed
(each named on stderr), 2 bad usage.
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
LINK_M = 1.0


def save(fig, out_dir, name):
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, name), dpi=110)
    plt.close(fig)


def arm_points(q):
    phi = np.cumsum(q)
    x = np.concatenate([[0.0], np.cumsum(LINK_M * np.cos(phi))])
    y = np.concatenate([[0.0], np.cumsum(LINK_M * np.sin(phi))])
    return x, y


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv_dir")
    ap.add_argument("out_dir")
    ap.add_argument("--title", default="")
    args = ap.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)
    runs, bad = run_data.load_runs(args.csv_dir, METHODS, "plot.py")
    suffix = (" (" + args.title + ")") if args.title else ""
    if "proposed" in runs:
        draw_proposed(runs["proposed"], args.out_dir, suffix)
    else:
        for name in ("fig2_arm_motion.png", "fig3_minors.png"):
            run_data.not_drawn(args.out_dir, name, "the proposed run has no samples", "plot.py")
    if runs:
        draw_torque_norms(runs, args.out_dir, suffix)
    else:
        run_data.not_drawn(args.out_dir, "fig4_torque_norm.png", "no run has samples in " + args.csv_dir, "plot.py")
    if runs:
        print("plots written to " + args.out_dir)
    return 1 if bad or not runs else 0


def draw_proposed(r, out_dir, suffix):
    # Fig. 2: arm motion of the proposed law, every 0.1 s.
    t = r["t"]
    fig, ax = plt.subplots(figsize=(6, 5))
    step = max(1, int(round(0.1 / (t[1] - t[0])))) if len(t) > 1 and t[1] > t[0] else 1
    for i in range(0, len(t), step):
        x, y = arm_points([r["q1"][i], r["q2"][i], r["q3"][i]])
        ax.plot(x, y, "-", color="0.6", lw=0.8)
    x, y = arm_points([r["q1"][0], r["q2"][0], r["q3"][0]])
    ax.plot(x, y, "o-", color="C0", lw=2, label="t = 0")
    x, y = arm_points([r["q1"][-1], r["q2"][-1], r["q3"][-1]])
    ax.plot(x, y, "o-", color="C3", lw=2, label="t = %.1f s" % t[-1])
    ee = np.array([arm_points([a, b, c]) for a, b, c in zip(r["q1"], r["q2"], r["q3"])])
    ax.plot(ee[:, 0, -1], ee[:, 1, -1], "k-", lw=1, label="end effector")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("Arm motion, proposed method" + suffix)
    ax.legend(loc="best", fontsize=8)
    ax.grid(True, lw=0.3)
    save(fig, out_dir, "fig2_arm_motion.png")

    # Fig. 3: minor profiles of the proposed law (paper's sign convention noted in the legend).
    fig, ax = plt.subplots(figsize=(6, 4))
    for name in [k for k in r if k.startswith("minor_")]:
        ax.plot(t, r[name], label="det[J%s J%s]" % (name[6], name[7]))
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("minor [m$^2$]")
    ax.set_title("Minor profiles, proposed method" + suffix)
    ax.legend(fontsize=8)
    ax.grid(True, lw=0.3)
    save(fig, out_dir, "fig3_minors.png")


def draw_torque_norms(runs, out_dir, suffix):
    # Fig. 4: torque norms of the four methods, log scale (they span four decades).
    fig, ax = plt.subplots(figsize=(6, 4))
    for m, d in runs.items():
        ax.semilogy(d["t"], np.maximum(d["tau_norm"], 1e-3), label=m if d["t"][-1] >= runs_end(runs) else
                    "%s (to t = %.2f s)" % (m, d["t"][-1]))
    ax.set_xlabel("t [s]")
    ax.set_ylabel("|tau| [N m]")
    ax.set_title("Torque norm" + suffix)
    ax.legend(fontsize=8)
    ax.grid(True, which="both", lw=0.3)
    save(fig, out_dir, "fig4_torque_norm.png")


def runs_end(runs):
    """The last time any run reached: a run that ends earlier is labelled with its end."""
    return max(d["t"][-1] for d in runs.values())


if __name__ == "__main__":
    sys.exit(main())
