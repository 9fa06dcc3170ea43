#!/usr/bin/python3
"""The scripts that plot and tabulate runs, fed runs without samples and truncated CSVs.

  partial_runs_test.py ROOT

Each script (plot.py, plot_spatial.py, hil-table.py (run-hil's table), make-results.py,
make-study.py, hil_test.py's CSV reading) must name the run that has no or partial data and why,
draw what it can, exit 1 for the failed run and never end in a Python traceback. Synthetic CSVs
with the programs' columns, so no build is needed. Exit status 0 passed, 1 failed.
"""
import importlib.util
import math
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..")
SCRIPTS = os.path.join(ROOT, "tools", "scripts")
sys.path.insert(0, SCRIPTS)
import run_data  # noqa: E402

failures = []


def check(ok, what):
    print(("ok: " if ok else "FAIL: ") + what, flush=True)
    if not ok:
        failures.append(what)


def run(*cmd):
    r = subprocess.run([sys.executable, *cmd], capture_output=True, text=True)
    return r.returncode, r.stdout, r.stderr


def no_traceback(name, err):
    check("Traceback" not in err, "%s: no traceback (stderr: %s)" % (name, err.strip()[-300:]))


def write(path, text):
    with open(path, "w") as f:
        f.write(text)


# minorctl-sim's columns (tools/run_log.hpp) for the planar arm and a 7-joint spatial arm.
def planar_csv(samples=60):
    head = ["t"] + ["%s%d" % (c, j) for c in ("q", "dq", "tau") for j in (1, 2, 3)] + \
           ["tau_norm", "minor_12", "minor_13", "minor_23", "H", "task_err", "status"]
    rows = []
    for i in range(samples):
        t = 0.002 * i
        q = [2.4 + 0.1 * t, -0.9 + 0.2 * t, -0.2 - 0.1 * t]
        vals = [t] + q + [0.1, 0.2, -0.1] + [100 + i, 50, 10] + [120 + i, 0.5, 0.4, 0.3, 0.2, 1e-4]
        rows.append(",".join("%.9g" % v for v in vals) + ",ok")
    return ",".join(head) + "\n" + "\n".join(rows) + "\n"


def spatial_csv(samples=40):
    n = 7
    head = ["t"] + ["%s%d" % (c, j) for c in ("q", "dq", "tau") for j in range(1, n + 1)] + ["tau_norm"] + \
           ["minor_%d" % k for k in range(1, 8)] + ["H", "task_err", "tool_x", "tool_y", "tool_z"] + \
           ["j%d_%s" % (j, a) for j in range(1, n + 1) for a in "xyz"] + ["status"]
    rows = []
    for i in range(samples):
        t = 0.002 * i
        vals = [t] + [0.1 * j + t for j in range(n)] + [0.1] * n + [5.0 + j for j in range(n)] + [20 + i] + \
               [0.5 + 0.01 * k for k in range(7)] + [0.3, 1e-4, 0.5, 0.1 * t, 0.4] + \
               [0.1 * j + (0.01 * a) for j in range(n) for a in range(3)]
        rows.append(",".join("%.9g" % v for v in vals) + ",ok")
    return ",".join(head) + "\n" + "\n".join(rows) + "\n"


def truncated(text, keep_rows):
    """The CSV cut in the middle of the row after keep_rows complete ones (a killed writer)."""
    lines = text.split("\n")
    return "\n".join(lines[:1 + keep_rows]) + "\n" + lines[1 + keep_rows][: len(lines[1 + keep_rows]) // 2]


def test_run_data(tmp):
    full = planar_csv()
    cases = {"missing": None, "empty": "", "header": full.split("\n")[0] + "\n", "cut": truncated(full, 7),
             "middle": "\n".join(full.split("\n")[:5] + ["1,2,3"] + full.split("\n")[5:]), "whole": full}
    for name, text in cases.items():
        if text is not None:
            write(os.path.join(tmp, name + ".csv"), text)
    rows = {k: run_data.read_rows(os.path.join(tmp, k + ".csv")) for k in cases}
    check(rows["missing"].problem.startswith("no CSV") and not rows["missing"].rows, "a missing CSV is named, no rows")
    check(rows["empty"].problem.startswith("empty CSV"), "an empty CSV: %s" % rows["empty"].problem)
    check(rows["header"].problem.startswith("no samples") and rows["header"].header[0] == "t", "a header-only CSV: no samples")
    check(rows["cut"].problem.startswith("truncated") and len(rows["cut"].rows) == 7,
          "a truncated CSV keeps its 7 complete rows (%s)" % rows["cut"].problem)
    check(rows["middle"].problem.startswith("malformed at line 6") and len(rows["middle"].rows) == 4,
          "a short line in the middle ends the complete rows there (%s)" % rows["middle"].problem)
    check(rows["whole"].problem is None and len(rows["whole"].rows) == 60, "a whole CSV has no problem and 60 rows")
    r = run_data.load_run(os.path.join(tmp, "cut.csv"))
    check(len(r) == 7 and math.isclose(r["t"][-1], 0.012) and r["status"][-1] == "ok", "load_run: numeric and text columns")


def hil_dir(tmp, name):
    """A results directory as run-hil leaves it: proposed whole (exit 0), khatib unsupervised (exit
    4), hollerbach-suh safe-stopped before its first sample (exit 3, header only), rdc truncated
    (exit 3; killed while writing)."""
    d = os.path.join(tmp, name)
    os.makedirs(d)
    full = planar_csv()
    head = ("method           peak|tau|   rms|tau|  min|d12|  min|d13|  min|d23|   flip   final_err     max_err status\n")
    timing = "cycle timing (real time, 500 Hz): 60 cycles, mean period 2000.0 us, jitter p50 1.0 us, p99 2.0 us, max 3.0 us, deadline misses 0\n"
    runs = {"proposed": ("0", full, "ok", "supervision: every bound held; 60 cycles checked\n"),
            "khatib": ("4", full, "unsupervised", "supervision: off (bounds not enforced), BOUNDS CROSSED; 60 cycles checked; "
                       "crossed, each at its first time: joint torque above its limit: joint 1, 2000 against the bound 1000, at t = 0.100 s\n"),
            "hollerbach-suh": ("3", full.split("\n")[0] + "\n", "stopped", ""),
            "rdc": ("3", truncated(full, 9), "stopped", "")}
    for m, (status, csv_text, word, sup) in runs.items():
        write(os.path.join(d, m + ".csv"), csv_text)
        write(os.path.join(d, m + ".status"), status + "\n")
        write(os.path.join(d, m + ".summary"), head + "%-15s 100.0 50.0 0.1 0.1 0.1 no 0.0 m 0.0 m %s\n" % (m, word) + timing + sup)
        write(os.path.join(d, m + ".log"), "minorctl-plant: 3 cia402 drives on vcan0\nminorctl-ctrl: SAFE STOP: overrun: 3 cycles "
              "in a row late (%s); zero torque\nminorctl-plant: node 3: state 2\n" % m if status == "3" else "minorctl-plant: x\n")
    return d


def test_plot(tmp):
    d = hil_dir(tmp, "plot")
    # An old figure in the output directory must not pass for this run's.
    write(os.path.join(d, "fig2_arm_motion.png"), "old")
    rc, out, err = run(os.path.join(SCRIPTS, "plot.py"), d, d)
    no_traceback("plot.py", err)
    check(rc == 1, "plot.py exits 1 when a run failed (got %d)" % rc)
    check("hollerbach-suh: no samples" in err and "exit 3" in err and "overrun: 3 cycles in a row late (hollerbach-suh)" in err,
          "plot.py names the run without samples, its exit status and the controller's last log line")
    check("rdc: truncated" in err, "plot.py names the truncated run")
    check("khatib" not in err and "proposed" not in err, "plot.py does not call the whole runs failed (exit 0 and 4)")
    check(all(os.path.getsize(os.path.join(d, f)) > 1000 for f in ("fig2_arm_motion.png", "fig3_minors.png", "fig4_torque_norm.png")),
          "plot.py draws every figure from what there is")
    write(os.path.join(d, "proposed.csv"), "")
    rc, out, err = run(os.path.join(SCRIPTS, "plot.py"), d, d)
    no_traceback("plot.py, empty proposed.csv", err)
    check(rc == 1 and "proposed: empty CSV" in err and "fig2_arm_motion.png not drawn" in err,
          "plot.py with an empty proposed.csv: says so, fig2 not drawn")
    check(not os.path.exists(os.path.join(d, "fig2_arm_motion.png")), "the old fig2 is removed")
    check(os.path.exists(os.path.join(d, "fig4_torque_norm.png")), "fig4 is drawn from the other runs")
    full = hil_dir(tmp, "plot-whole")
    for m in ("hollerbach-suh", "rdc"):
        write(os.path.join(full, m + ".csv"), planar_csv())
        write(os.path.join(full, m + ".status"), "0\n")
    rc, out, err = run(os.path.join(SCRIPTS, "plot.py"), full, full)
    check(rc == 0 and not err.strip(), "plot.py exits 0, silent, when every run is whole (rc %d, %s)" % (rc, err.strip()))


def test_plot_spatial(tmp):
    d = os.path.join(tmp, "spatial")
    os.makedirs(d)
    full = spatial_csv()
    write(os.path.join(d, "proposed.csv"), full)
    write(os.path.join(d, "khatib.csv"), truncated(full, 5))
    write(os.path.join(d, "rdc.csv"), "")
    write(os.path.join(d, "limits.csv"), "joint,q_min,q_max,dq_max,tau_max\n" +
          "".join("%d,-2,2,2,%d\n" % (j, 80 - j) for j in range(1, 8)))
    rc, out, err = run(os.path.join(SCRIPTS, "plot_spatial.py"), d, d)
    no_traceback("plot_spatial.py", err)
    check(rc == 1 and "khatib: truncated" in err and "rdc: empty CSV" in err, "plot_spatial.py names both runs (rc %d)" % rc)
    check(all(os.path.exists(os.path.join(d, f)) for f in ("path3d.png", "minors.png", "torque_norm.png", "joint_torque.png")),
          "plot_spatial.py draws every figure from what there is")
    write(os.path.join(d, "proposed.csv"), full.split("\n")[0] + "\n")
    write(os.path.join(d, "limits.csv"), "")
    rc, out, err = run(os.path.join(SCRIPTS, "plot_spatial.py"), d, d)
    no_traceback("plot_spatial.py, no proposed samples, empty limits.csv", err)
    check(rc == 1 and "proposed: no samples" in err and "joint_torque.png not drawn: limits.csv" in err,
          "plot_spatial.py without proposed samples and limits: says so")


def test_hil_table(tmp):
    d = hil_dir(tmp, "table")
    os.remove(os.path.join(d, "rdc.summary"))  # rdc never got to its summary
    rc, out, err = run(os.path.join(SCRIPTS, "hil-table.py"), d)
    no_traceback("hil-table.py", err)
    check(rc == 1, "hil-table.py (run-hil's table) exits 1 when a run failed (got %d)" % rc)
    check("hollerbach-suh: failed: exit 3; last log line: minorctl-ctrl: SAFE STOP: overrun" in out and
          "CSV: no samples" in out, "a line names the failed run, its exit status, the controller's last log line, its CSV")
    check("rdc: failed: exit 3" in out and "CSV: truncated" in out and "rdc             did not run to its summary" in out,
          "the run without a summary is named, and its truncated CSV")
    check("khatib: supervision: off (bounds not enforced), BOUNDS CROSSED" in out and "khatib: failed" not in out,
          "the unsupervised run (exit 4) is completed, and its crossed bounds are listed")
    check(open(os.path.join(d, "summary.txt")).read() == out, "summary.txt holds what was printed")


def fake_sim(tmp, body):
    path = os.path.join(tmp, "fake-sim")
    write(path, "#!/bin/sh\n" + body + "\n")
    os.chmod(path, 0o755)
    return path


def test_make_scripts(tmp):
    # A simulator that stops before its summary row (exit 1, a line on stderr).
    sim = fake_sim(tmp, 'echo "minorctl-sim: stopped at t = 0.1 s" >&2; exit 1')
    rc, out, err = run(os.path.join(SCRIPTS, "make-results.py"), "--sim", sim, "--check")
    no_traceback("make-results.py", err)
    check(rc == 1 and "printed no summary row" in err and "exit 1" in err and "stopped at t = 0.1 s" in err,
          "make-results.py names the run without a summary row, its exit status and last line (rc %d)" % rc)
    sim = fake_sim(tmp, 'echo "minorctl-sim: error: cannot write" >&2; exit 2')
    rc, out, err = run(os.path.join(SCRIPTS, "make-study.py"), "--sim", sim, "--arm", "panda", "--check")
    no_traceback("make-study.py", err)
    check(rc == 1 and "exit 2" in err and "cannot write" in err, "make-study.py names the failed study (rc %d)" % rc)
    # Its figures from a truncated study CSV: named, not drawn.
    spec = importlib.util.spec_from_file_location("make_study", os.path.join(SCRIPTS, "make-study.py"))
    make_study = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(make_study)
    study = os.path.join(tmp, "study.csv")
    write(study, "task,variant,peak_tau,max_err,smallest_minor,which\n0,kappa=0,1,0.1,0.2,12\n1,kappa=0,2,0.")
    saved = sys.stderr
    sys.stderr = open(os.path.join(tmp, "study.err"), "w")
    try:
        drawn = make_study.plots(sim, "panda", "pose", [], "test", "best: kappa=0.1\n", study)
    finally:
        sys.stderr.close()
        sys.stderr = saved
    err = open(os.path.join(tmp, "study.err")).read()
    check(drawn is False and "test: truncated" in err, "make-study.py's figures: a truncated study CSV is named (%s)" % err.strip())


def test_hil_helpers(tmp):
    spec = importlib.util.spec_from_file_location("hil_test", os.path.join(ROOT, "tests", "hil", "hil_test.py"))
    hil = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(hil)
    path = os.path.join(tmp, "ctrl.csv")
    write(path, truncated(planar_csv(), 11))
    rows = hil.load_csv(path)
    check(len(rows) == 11 and all(r["status"] == "ok" for r in rows), "hil_test.py's load_csv keeps the 11 complete rows")
    write(path, "")
    check(hil.load_csv(path) == [], "hil_test.py's load_csv of an empty CSV: no rows")


def main():
    tmp = tempfile.mkdtemp(prefix="partial-runs-")
    try:
        for test in (test_run_data, test_plot, test_plot_spatial, test_hil_table, test_make_scripts, test_hil_helpers):
            print("--- " + test.__name__, flush=True)
            try:
                test(tmp)
            except Exception as e:  # a test's own crash is a failure with its reason, like any other
                check(False, "%s raised %s: %s" % (test.__name__, type(e).__name__, e))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("%d failed" % len(failures) if failures else "all passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
