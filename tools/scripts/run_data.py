"""Reading the runs that the scripts plot and tabulate, whole or not.

A run can leave no CSV (it never started), an empty one, a header without samples (it stopped
before its first sample) or a truncated one (killed while writing: the last line has no newline,
or a line is short). Every script that reads run CSVs (plot.py, plot_spatial.py, make-results.py,
make-study.py, run-hil through plot.py, tests/hil/hil_test.py) reads them here, so each such run
gives one line saying which run has no (or partial) data and why, never a traceback.

  read_rows(path)         -> Rows: header, the complete rows (lists of str), problem or None
  load_run(path, name)    -> Run: Rows plus numeric columns as numpy arrays (run.col("t"))
  outcome(dir, name)      -> "exit 3; last log line: ..." from DIR/NAME.status and DIR/NAME.log
                             (run-hil writes them; the controller's last line), or "" when none
  load_runs(dir, names, script) -> the runs with samples, and whether one asked for had a problem
                             (each such run named on stderr)

Only the standard library here; numpy is imported by load_run alone.
"""
import os

# Columns that hold words, not numbers: the law's status per sample; the study's variant and minor.
TEXT_COLUMNS = {"status", "variant", "method", "which"}


class Rows:
    def __init__(self, path, header, rows, problem):
        self.path = path
        self.header = header      # [] when the file is missing or empty
        self.rows = rows          # complete rows only, each a list of str
        self.problem = problem    # None when the file is whole and has samples

    def dicts(self):
        return [dict(zip(self.header, r)) for r in self.rows]


def _numeric(text):
    try:
        float(text)
        return True
    except ValueError:
        return False


def read_rows(path):
    """The complete rows of a CSV with a header line; the problem says what is missing."""
    if not os.path.exists(path):
        return Rows(path, [], [], "no CSV (%s does not exist)" % os.path.basename(path))
    try:
        with open(path, newline="") as f:
            text = f.read()
    except (OSError, UnicodeDecodeError) as e:
        return Rows(path, [], [], "unreadable CSV (%s)" % e)
    if not text.strip():
        return Rows(path, [], [], "empty CSV (no header, no samples)")
    lines = text.split("\n")
    cut = not text.endswith("\n")  # every writer ends a row with a newline: a last line without one was cut off
    if cut:
        lines = lines[:-1]
    elif lines[-1] == "":
        lines = lines[:-1]
    if not lines:
        return Rows(path, [], [], "truncated CSV (its header line is incomplete)")
    header = lines[0].split(",")
    numeric = [h not in TEXT_COLUMNS for h in header]
    rows = []
    bad_line = None
    for k, line in enumerate(lines[1:], start=2):
        fields = line.split(",")
        if len(fields) != len(header) or not all(_numeric(v) for v, n in zip(fields, numeric) if n):
            bad_line = k
            break
        rows.append(fields)
    if bad_line is not None:
        problem = "malformed at line %d (%d complete samples before it)" % (bad_line, len(rows))
    elif cut:
        problem = "truncated (its last line is incomplete; %d complete samples)" % len(rows)
    elif not rows:
        problem = "no samples (the header only)"
    else:
        problem = None
    return Rows(path, header, rows, problem)


class Run(Rows):
    def __init__(self, name, rows):
        super().__init__(rows.path, rows.header, rows.rows, rows.problem)
        self.name = name
        import numpy as np
        self._cols = {}
        for i, h in enumerate(self.header):
            if h in TEXT_COLUMNS:
                self._cols[h] = [r[i] for r in self.rows]
            else:
                self._cols[h] = np.array([float(r[i]) for r in self.rows], dtype=float)

    def __len__(self):
        return len(self.rows)

    def __iter__(self):
        return iter(self._cols)

    def __contains__(self, column):
        return column in self._cols

    def __getitem__(self, column):
        return self._cols[column]

    def columns(self):
        return list(self._cols)


def load_run(path, name=None):
    return Run(name or os.path.splitext(os.path.basename(path))[0], read_rows(path))


def outcome(directory, name):
    """What run-hil recorded of a run: its exit status and the last line of its log."""
    parts = []
    status = os.path.join(directory, name + ".status")
    if os.path.exists(status):
        code = open(status).read().strip()
        parts.append("exit " + (code or "?"))
    log = os.path.join(directory, name + ".log")
    if os.path.exists(log):
        # run-hil's log holds both programs' stderr, the plant's stop report last: the controller's
        # last line is the one that says why.
        lines = [l.strip() for l in open(log, errors="replace") if l.strip()]
        ctrl = [l for l in lines if l.startswith("minorctl-ctrl:")]
        last = (ctrl or lines or ["(the log is empty)"])[-1]
        parts.append("last log line: " + last)
    return "; ".join(parts)


def failed(directory, name):
    """True when run-hil recorded a non-zero exit status for the run (0 and 4 are completed runs)."""
    status = os.path.join(directory, name + ".status")
    return os.path.exists(status) and open(status).read().strip() not in ("0", "4")


def describe(run, directory=None):
    """One line for a run with a problem or a failure: '<name>: <problem>; exit 3; last log line: ...'."""
    why = outcome(directory, run.name) if directory else ""
    what = run.problem or ("%d samples" % len(run))
    return "%s: %s%s" % (run.name, what, "; " + why if why else "")


def load_runs(csv_dir, names, script):
    """The runs of CSV_DIR with samples ({name: Run}), and whether one asked for had none, partial
    data or failed (each named on stderr). A run was asked for when its CSV or run-hil's
    <name>.status is there."""
    import sys
    runs, bad = {}, False
    for m in names:
        path = os.path.join(csv_dir, m + ".csv")
        if not os.path.exists(path) and not os.path.exists(os.path.join(csv_dir, m + ".status")):
            continue
        run = load_run(path, m)
        if run.problem or failed(csv_dir, m):
            bad = True
            print("%s: %s" % (script, describe(run, csv_dir)), file=sys.stderr)
        if len(run) > 0:
            runs[m] = run
    return runs, bad


def not_drawn(out_dir, name, why, script):
    """A figure without data: say so, and remove an old one so that it does not pass for this run's."""
    import sys
    print("%s: %s not drawn: %s" % (script, name, why), file=sys.stderr)
    old = os.path.join(out_dir, name)
    if os.path.exists(old):
        os.remove(old)
