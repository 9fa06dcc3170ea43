#!/usr/bin/python3
"""Regenerates the figures and tables of docs/results.md from minorctl-sim.

  make-results.py --sim build/tools/sim/minorctl-sim [--check]

Writes docs/figures/g9.81/*.png and docs/figures/g0/*.png and rewrites the blocks between
<!-- BEGIN name --> and <!-- END name --> in docs/results.md. With --check it only compares the
tables with what the simulator prints now and exits 1 on a difference (a CTest runs this).
A run that prints no summary row, or whose CSV has no or partial data, is named with why (its exit
status and last line of stderr; tools/scripts/run_data.py) and the script exits 1, never with a
traceback.
"""
import argparse
import os
import subprocess
import sys
import tempfile

import doc_blocks  # next to this script

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DOC = os.path.join(ROOT, "docs", "results.md")


def last_line(text):
    lines = [l for l in text.splitlines() if l.strip()]
    return lines[-1] if lines else "(none)"


def sim(binary, *args):
    # A run that stops on a fault exits 1 and still prints its summary: that is a result, not an error.
    try:
        r = subprocess.run([binary, *args], capture_output=True, text=True)
    except OSError as e:
        raise SystemExit("make-results: cannot run %s: %s" % (binary, e.strerror))
    if r.returncode not in (0, 1):
        raise SystemExit("make-results: %s %s failed: exit %d; last line of stderr: %s"
                         % (binary, " ".join(args), r.returncode, last_line(r.stderr)))
    sim.last = r
    return r.stdout


def row(out, first, args):
    """The summary line of OUT starting with FIRST (a method, or "method " for the header), split."""
    line = next((l for l in out.splitlines() if l.startswith(first)), None)
    if line is None:
        r = sim.last
        raise SystemExit("make-results: minorctl-sim %s printed no summary row '%s' (exit %d; last line of stderr: %s)"
                         % (" ".join(args), first.strip(), r.returncode, last_line(r.stderr)))
    return line.split()


def sim_row(binary, method, *args):
    return row(sim(binary, "--method", method, "--summary", *args), method + " ", ("--method", method, "--summary") + args)


def blocks(binary):
    out = {}
    for g, name in (("9.81", "summary-g9.81"), ("0", "summary-g0")):
        out[name] = "```\n" + sim(binary, "--method", "all", "--summary", "--gravity", g) + "```\n"
    rows = ["| gravity [m/s^2] | kappa | peak \\|tau\\| [N m] | rms \\|tau\\| [N m] | min \\|d12\\| | min \\|d13\\| | min \\|d23\\| | sign change | final error [m] |",
            "|---|---|---|---|---|---|---|---|---|"]
    for g in ("9.81", "0"):
        for k in ("0", "0.001", "0.01", "0.1"):
            line = sim_row(binary, "proposed", "--gravity", g, "--kappa", k)
            # proposed peak rms d12 d13 d23 flip final m max m status
            rows.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (g, k, line[1], line[2], line[3], line[4], line[5], line[6], line[7]))
    out["kappa-ablation"] = "\n".join(rows) + "\n"
    line = sim_row(binary, "proposed", "--clik", "10")
    paper = sim_row(binary, "proposed")
    out["clik"] = ("| CLIK gain [1/s] | peak \\|tau\\| [N m] | final error [m] | max error [m] |\n|---|---|---|---|\n"
                   "| 0 (paper) | %s | %s | %s |\n" % tuple(paper[i] for i in (1, 7, 9))
                   + "| 10 | %s | %s | %s |\n" % (line[1], line[7], line[9]))
    for arm, task in SPATIAL:
        key = "%s-%s" % (arm, task)
        # The paper's task as the paper has it (no limits in the law), then with the model's limits.
        out["summary-" + key] = "```\n" + sim(binary, "--arm", arm, "--task", task, "--method", "all", "--summary",
                                              "--limits", "off") + "```\n"
        out["summary-" + key + "-limits"] = "```\n" + sim(binary, "--arm", arm, "--task", task, "--method", "all",
                                                         "--summary", "--limits", "model") + "```\n"
        rows = ["| kappa | peak \\|tau\\| [N m] | smallest kept minor | which | sign change | final error [m] | max error [m] |",
                "|---|---|---|---|---|---|---|"]
        for k in ("0", "0.001", "0.01", "0.1", "1"):
            run_args = ("--arm", arm, "--task", task, "--method", "proposed", "--summary", "--kappa", k,
                        "--limits", "off")
            printed = sim(binary, *run_args)
            head = row(printed, "method ", run_args)
            line = row(printed, "proposed ", run_args)
            # spatial, > 7 kept minors: proposed peak rms min|kept| minor flip final m max m ...
            # spatial, <= 7 kept minors: proposed peak rms d... flip final m max m ...
            flip = line.index("yes") if "yes" in line[3:] else line.index("no")
            if flip == 5:
                smallest, which = line[3], line[4]
            else:
                vals = [float(v) for v in line[3:flip]]
                smallest, which = "%.3g" % min(vals), head[3 + vals.index(min(vals))][5:-1]  # min|d123456| -> 123456
            rows.append("| %s | %s | %s | %s | %s | %s | %s |" % (k, line[1], smallest, which, line[flip], line[flip + 1],
                                                                 line[flip + 3]))
        out["kappa-" + key] = "\n".join(rows) + "\n"
    return out


# The spatial arms of docs/results.md: (arm, task).
SPATIAL = (("panda", "pose"), ("iiwa14", "position"))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sim", required=True)
    ap.add_argument("--check", action="store_true")
    args = ap.parse_args()
    text = open(DOC).read()
    new = text
    for name, body in blocks(args.sim).items():
        try:
            new = doc_blocks.replace_block(new, name, body)
        except doc_blocks.MissingBlock:
            print("make-results: docs/results.md has no block " + name, file=sys.stderr)
            return 1
    status = doc_blocks.check_or_write(DOC, text, new, args.check, "make-results.py", "minorctl-sim")
    if args.check:
        return status
    # The plotting scripts name a run with no or partial data themselves (and draw the rest).
    plotted = True
    for g, d in (("9.81", "g9.81"), ("0", "g0")):
        with tempfile.TemporaryDirectory() as tmp:
            sim(args.sim, "--method", "all", "--gravity", g, "--csv", tmp)
            plotted &= subprocess.run([sys.executable, os.path.join(ROOT, "tools", "scripts", "plot.py"), tmp,
                                       os.path.join(ROOT, "docs", "figures", d), "--title", "gravity %s m/s^2" % g]).returncode == 0
    for arm, task in SPATIAL:
        with tempfile.TemporaryDirectory() as tmp:
            sim(args.sim, "--arm", arm, "--task", task, "--method", "all", "--csv", tmp, "--limits", "off")
            plotted &= subprocess.run([sys.executable, os.path.join(ROOT, "tools", "scripts", "plot_spatial.py"), tmp,
                                       os.path.join(ROOT, "docs", "figures", "%s-%s" % (arm, task)),
                                       "--title", "%s, %s" % (arm, task)]).returncode == 0
    if not plotted:
        print("make-results: a figure lacks a run's data (named above); docs/results.md's tables are written", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
