#!/usr/bin/python3
"""run-hil's table: minorctl-ctrl's summary row of each method, its exit status and cycle timing.

  hil-table.py OUT_DIR

Reads what run-hil left in OUT_DIR for each method (<method>.summary: minorctl-ctrl's stdout,
<method>.status: its exit status, <method>.log: both programs' stderr, <method>.csv) and prints
the table, each bus's line of the proposed run, the supervision line of each unsupervised run (the
bounds it crossed), then one line per failed run: its exit status, the last line of its log and
what its CSV holds (tools/scripts/run_data.py). Writes the same to OUT_DIR/summary.txt.
Exit status: 0 every run completed (minorctl-ctrl exit 0, or 4: completed unsupervised with a
bound crossed), 1 a run failed or did not run, 2 bad usage.
"""
import argparse
import os
import re
import sys

import run_data  # next to this script

METHODS = ["proposed", "khatib", "hollerbach-suh", "rdc"]
COMPLETED = ("0", "4")  # minorctl-ctrl's exit statuses of a run that ran to its end


def read(path):
    try:
        with open(path, errors="replace") as f:
            return f.read()
    except OSError:
        return ""


def timing(summary):
    """mean period, jitter p99 and max, deadline misses of the cycle timing line, or '-'."""
    line = next((l for l in summary.splitlines() if l.startswith("cycle timing")), "")
    def field(pattern):
        m = re.search(pattern, line)
        return m.group(1) if m else "-"
    return (field(r"mean period ([0-9.]+) us"), field(r"p99 ([0-9.]+) us"), field(r"max ([0-9.]+) us"),
            field(r"deadline misses ([0-9]+)"))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out_dir")
    args = ap.parse_args()
    out = args.out_dir
    table, notes, failures = [], [], []
    header = None
    for m in METHODS:
        summary = read(os.path.join(out, m + ".summary"))
        status = read(os.path.join(out, m + ".status")).strip()
        lines = summary.splitlines()
        if status not in COMPLETED:
            run = run_data.load_run(os.path.join(out, m + ".csv"), m)
            data = run.problem or "%d samples, to t = %.3f s" % (len(run), run["t"][-1])
            failures.append("%s: failed: %s; CSV: %s" % (m, run_data.outcome(out, m) or "no exit status recorded", data))
        if len(lines) < 2 or not lines[0].startswith("method"):
            table.append("%-15s did not run to its summary (see %s)" % (m, os.path.join(out, m + ".log")))
            continue
        if header is None:
            header = "%s  %s" % (lines[0], "exit  period[us] jit-p99[us] jit-max[us] misses")
            table.insert(0, header)
        per, p99, jmax, misses = timing(summary)
        table.append("%s  %4s %11s %11s %11s %6s" % (lines[1], status or "?", per, p99, jmax, misses))
        if lines[1].split()[-1] == "unsupervised":
            sup = next((l for l in lines if l.startswith("supervision:")), "supervision: (no line)")
            notes.append("%s: %s" % (m, sup))
    proposed = read(os.path.join(out, "proposed.summary"))
    buses = ["proposed: " + l for l in proposed.splitlines() if re.match(r"bus [0-9]", l)]
    text = "\n".join(table + buses + notes + failures) + "\n"
    with open(os.path.join(out, "summary.txt"), "w") as f:
        f.write(text)
    sys.stdout.write(text)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
