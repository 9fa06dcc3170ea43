#!/usr/bin/python3
"""Faster-than-real-time figure of minorctl-sim: simulated seconds per wall second, per law.

    python3 bench/sim_speed.py <path/to/minorctl-sim> [runs]

Times `minorctl-sim --method <law>` (the paper's 3 s experiment, 1501 samples, no output) and a
2-sample run (`--duration 0.002`) as the start-up baseline, `runs` times each (default 15), and
prints a Markdown table of 3 s / (median full - median baseline) wall time.
"""
import statistics
import subprocess
import sys
import time

LAWS = ["proposed", "khatib", "hollerbach-suh", "rdc"]


def wall(cmd, runs):
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        subprocess.run(cmd, check=False, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main():
    sim = sys.argv[1]
    runs = int(sys.argv[2]) if len(sys.argv) > 2 else 15
    print("| law | 3 s experiment, wall (start-up removed) | start-up | simulated s per wall s |")
    print("|---|---|---|---|")
    for law in LAWS:
        base = wall([sim, "--method", law, "--duration", "0.002"], runs)
        full = wall([sim, "--method", law], runs)
        run = max(full - base, 1e-9)
        print(f"| {law} | {run * 1e3:.2f} ms | {base * 1e3:.2f} ms | {3.0 / run:,.0f} |")
    print()
    print(f"Medians of {runs} runs each of `minorctl-sim --method <law>` (double, N = 3, with its per-sample "
          "minors and summary) minus a 2-sample run.")


if __name__ == "__main__":
    main()
