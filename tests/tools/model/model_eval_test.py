#!/usr/bin/env python3
"""minorctl-model --eval: the JSON holds together.

Shapes; the masks of the shipped arms (shared/ARMS.md); M symmetric and positive definite;
the masked minors 0 and the kept ones det of the Jacobian's columns; H the geometric mean of the
kept |minors|; Cauchy-Binet where nothing is masked; N = C dq + G (quadratic in dq, G at dq = 0);
the planar 3R against its closed form; the same chain read from its URDF (mask found at run
time) equal to the shipped model.

usage: model_eval_test.py MINORCTL_MODEL URDF_DIR
"""
import itertools
import json
import math
import random
import subprocess
import sys

tool, urdf_dir = sys.argv[1], sys.argv[2]
failures = 0


def check(what, ok):
    global failures
    print(("ok: " if ok else "FAIL: ") + what)
    if not ok:
        failures += 1


def run_eval(source, task, q, dq=None):
    args = [tool] + source + ["--task", task, "--eval", "--q=" + ",".join(repr(v) for v in q)]
    if dq is not None:
        args.append("--dq=" + ",".join(repr(v) for v in dq))
    p = subprocess.run(args, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit("FAIL: %s exited %d: %s" % (" ".join(args), p.returncode, p.stderr.strip()))
    return json.loads(p.stdout)


def det(a):
    """Determinant by Gaussian elimination with partial pivoting."""
    a = [row[:] for row in a]
    n, d = len(a), 1.0
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(a[r][c]))
        if a[p][c] == 0.0:
            return 0.0
        if p != c:
            a[c], a[p] = a[p], a[c]
            d = -d
        d *= a[c][c]
        for r in range(c + 1, n):
            f = a[r][c] / a[c][c]
            for k in range(c, n):
                a[r][k] -= f * a[c][k]
    return d


def is_positive_definite(m):
    """Cholesky succeeds."""
    n = len(m)
    L = [[0.0] * n for _ in range(n)]
    for i in range(n):
        for j in range(i + 1):
            s = m[i][j] - sum(L[i][k] * L[j][k] for k in range(j))
            if i == j:
                if s <= 0.0:
                    return False
                L[i][i] = math.sqrt(s)
            else:
                L[i][j] = s / L[j][j]
    return True


def max_abs_diff(a, b):
    if isinstance(a, list):
        return max(max_abs_diff(x, y) for x, y in zip(a, b)) if a else 0.0
    return abs(a - b)


def one_based_subsets(n, m):
    return [list(s) for s in itertools.combinations(range(1, n + 1), m)]


def subsets_with(n, m, joint):
    return [s for s in one_based_subsets(n, m) if joint in s]


# The left-out minors of the shipped arms (shared/ARMS.md, lib/include/minorctl/models/*.hpp).
expected_masked = {
    ("planar3", "position"): [],
    ("panda", "pose"): [],
    ("panda", "position"): sorted([[1, 2, 3]] + subsets_with(7, 3, 7)),
    ("iiwa14", "pose"): [[1, 2, 3, 5, 6, 7]],
    ("iiwa14", "position"): sorted([[1, 2, 3], [3, 4, 5]] + subsets_with(7, 3, 7)),
}
joints = {"planar3": 3, "panda": 7, "iiwa14": 7}

rng = random.Random(9)
for (arm, task), masked in expected_masked.items():
    n, m = joints[arm], (2 if arm == "planar3" else (3 if task == "position" else 6))
    tag = "%s %s" % (arm, task)
    for trial in range(3):
        q = [rng.uniform(-2.0, 2.0) for _ in range(n)]
        dq = [rng.uniform(-1.0, 1.0) for _ in range(n)]
        out = run_eval(["--arm", arm], task, q, dq)
        still = run_eval(["--arm", arm], task, q)
        fast = run_eval(["--arm", arm], task, q, [2 * v for v in dq])
        if trial == 0:
            check(tag + ": fk has 12 numbers", len(out["fk"]) == 12)
            check(tag + ": jacobian is %d x %d" % (m, n),
                  len(out["jacobian"]) == m and all(len(r) == n for r in out["jacobian"]))
            check(tag + ": mass_matrix is %d x %d" % (n, n),
                  len(out["mass_matrix"]) == n and all(len(r) == n for r in out["mass_matrix"]))
            check(tag + ": bias_torque and gravity_torque have %d entries" % n,
                  len(out["bias_torque"]) == n and len(out["gravity_torque"]) == n)
            check(tag + ": C(%d, %d) minors" % (n, m), len(out["minors"]) == math.comb(n, m))
            check(tag + ": subsets lexicographic, 1-based", out["subsets"] == one_based_subsets(n, m))
            check(tag + ": masked %s" % (masked if len(masked) < 3 else "(%d subsets)" % len(masked)),
                  sorted(out["masked"]) == masked)
            check(tag + ": measure is a number", isinstance(out["measure"], float))
        J, M = out["jacobian"], out["mass_matrix"]
        scale = max(abs(v) for row in M for v in row)
        check(tag + ": M symmetric", max(abs(M[i][j] - M[j][i]) for i in range(n) for j in range(n)) <= 1e-12 * scale)
        check(tag + ": M positive definite", is_positive_definite(M))
        # Rotation part of fk orthonormal with det 1.
        R = [out["fk"][3 + 3 * r:6 + 3 * r] for r in range(3)]
        RRt = [[sum(R[i][k] * R[j][k] for k in range(3)) for j in range(3)] for i in range(3)]
        check(tag + ": fk rotation orthonormal",
              max_abs_diff(RRt, [[1.0 if i == j else 0.0 for j in range(3)] for i in range(3)]) < 1e-12
              and abs(det(R) - 1.0) < 1e-12)
        # Minors: masked ones 0, the rest det of J's columns.
        kept, wrong = [], []
        for s, d in zip(out["subsets"], out["minors"]):
            if s in out["masked"]:
                if d != 0.0:
                    wrong.append(s)
                continue
            ref = det([[J[r][j - 1] for j in s] for r in range(m)])
            if abs(d - ref) > 1e-12 * max(1.0, abs(ref)):
                wrong.append(s)
            kept.append(d)
        check(tag + ": masked minors 0, kept ones det of their columns", not wrong)
        geo = math.exp(sum(math.log(abs(d)) for d in kept) / len(kept))
        check(tag + ": measure = geometric mean of |kept minors| (%.6g)" % out["measure"],
              abs(out["measure"] - geo) <= 1e-9 * geo)
        if not masked:
            JJt = [[sum(J[i][k] * J[j][k] for k in range(n)) for j in range(m)] for i in range(m)]
            cb = sum(d * d for d in out["minors"])
            check(tag + ": Cauchy-Binet, sum of squared minors = det(J J^T)",
                  abs(cb - det(JJt)) <= 1e-9 * abs(det(JJt)))
        # N = C(q, dq) dq + G(q): G at dq = 0, the rest quadratic in dq.
        G, N1, N2 = out["gravity_torque"], out["bias_torque"], fast["bias_torque"]
        tscale = max(1.0, max(abs(v) for v in G + N1 + N2))
        check(tag + ": bias_torque at dq = 0 is gravity_torque",
              max_abs_diff(still["bias_torque"], G) <= 1e-12 * tscale)
        check(tag + ": bias_torque - G is quadratic in dq",
              max(abs((b - g) - 4 * (a - g)) for a, b, g in zip(N1, N2, G)) <= 1e-10 * tscale)

# The planar 3R (1 m links) against its closed form.
for _ in range(5):
    q = [rng.uniform(-3.0, 3.0) for _ in range(3)]
    out = run_eval(["--arm", "planar3"], "position", q)
    phi = [q[0], q[0] + q[1], q[0] + q[1] + q[2]]
    x = sum(math.cos(p) for p in phi)
    y = sum(math.sin(p) for p in phi)
    c, s = math.cos(phi[2]), math.sin(phi[2])
    fk = [x, y, 0.0, c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0]
    J = [[-sum(math.sin(p) for p in phi[k:]) for k in range(3)], [sum(math.cos(p) for p in phi[k:]) for k in range(3)]]
    check("planar3 fk = closed form at q = %s" % [round(v, 3) for v in q], max_abs_diff(out["fk"], fk) < 1e-12)
    check("planar3 jacobian = closed form", max_abs_diff(out["jacobian"], J) < 1e-12)
    # The paper's minors (Eq. 11, l = 1): d12 = S2 + S23, d13 = S23 + S3, d23 = S3.
    s2, s3, s23 = math.sin(q[1]), math.sin(q[2]), math.sin(q[1] + q[2])
    check("planar3 minors = d12, d13, d23 of Eq. (11)", max_abs_diff(out["minors"], [s2 + s23, s23 + s3, s3]) < 1e-12)

# The URDF route at run time gives the shipped models, masks included.
chains = {"panda": ["panda.urdf", "panda_link0", "panda_link8"],
          "iiwa14": ["iiwa14.urdf", "iiwa_link_0", "iiwa_link_ee"]}
for arm, (f, base, tip) in chains.items():
    for task in ("position", "pose"):
        q = [rng.uniform(-2.0, 2.0) for _ in range(7)]
        dq = [rng.uniform(-1.0, 1.0) for _ in range(7)]
        shipped = run_eval(["--arm", arm], task, q, dq)
        urdf = run_eval(["--urdf", urdf_dir + "/" + f, "--base", base, "--tip", tip], task, q, dq)
        check("%s %s from the URDF: same masked minors" % (arm, task), urdf["masked"] == shipped["masked"])
        for key in ("fk", "jacobian", "mass_matrix", "minors"):
            check("%s %s from the URDF: same %s" % (arm, task, key), max_abs_diff(urdf[key], shipped[key]) < 1e-12)
        for key in ("bias_torque", "gravity_torque"):
            check("%s %s from the URDF: same %s" % (arm, task, key),
                  max_abs_diff(urdf[key], shipped[key]) < 1e-12 * max(1.0, max(abs(v) for v in shipped[key])))
        check("%s %s from the URDF: same measure" % (arm, task),
              abs(urdf["measure"] - shipped["measure"]) <= 1e-12 * max(1e-300, shipped["measure"]))

print("%d failure(s)" % failures)
sys.exit(1 if failures else 0)
