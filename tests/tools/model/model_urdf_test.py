#!/usr/bin/env python3
"""minorctl-model reads what a real URDF holds beyond the shipped two: fixed joints before, between
and after the revolute joints, a fixed link with mass, an inertial with an rpy, a continuous
joint, axes other than z. Chain A has all of that; chain B is the same arm written by hand with
the fixed joints composed into the next origin or the tool, the welded link's inertia added to its
link and the inertial turned into the link axes. --eval must give the same numbers for both; the
header of A (N = 5: the position task only) must compile and hold the continuous joint as
unlimited.

usage: model_urdf_test.py MINORCTL_MODEL CXX INCLUDE_DIR...
"""
import json
import math
import os
import random
import subprocess
import sys
import tempfile

tool, cxx, includes = sys.argv[1], sys.argv[2], sys.argv[3:]
failures = 0


def check(what, ok):
    global failures
    print(("ok: " if ok else "FAIL: ") + what)
    if not ok:
        failures += 1


def rz(a):
    c, s = math.cos(a), math.sin(a)
    return [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]


def mul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def apply(R, v):
    return [sum(R[i][k] * v[k] for k in range(3)) for i in range(3)]


def tr(A):
    return [[A[j][i] for j in range(3)] for i in range(3)]


def add(a, b):
    return [x + y for x, y in zip(a, b)]


def diag(a, b, c):
    return [[a, 0.0, 0.0], [0.0, b, 0.0], [0.0, 0.0, c]]


def combine(m1, c1, I1, m2, c2, I2):
    """Two bodies (inertia about their coms, same axes) as one, about the common com."""
    m = m1 + m2
    c = [(m1 * a + m2 * b) / m for a, b in zip(c1, c2)]

    def shifted(mi, ci, Ii):
        d = [a - b for a, b in zip(ci, c)]
        dd = sum(x * x for x in d)
        return [[Ii[i][j] + mi * ((dd if i == j else 0.0) - d[i] * d[j]) for j in range(3)] for i in range(3)]

    S1, S2 = shifted(m1, c1, I1), shifted(m2, c2, I2)
    return m, c, [[S1[i][j] + S2[i][j] for j in range(3)] for i in range(3)]


def f(v):
    return repr(float(v))


def vec(v):
    return " ".join(f(x) for x in v)


def inertial(m, com, I, rpy="0 0 0"):
    return ('<inertial><origin xyz="%s" rpy="%s"/><mass value="%s"/>'
            '<inertia ixx="%s" ixy="%s" ixz="%s" iyy="%s" iyz="%s" izz="%s"/></inertial>'
            % (vec(com), rpy, f(m), f(I[0][0]), f(I[0][1]), f(I[0][2]), f(I[1][1]), f(I[1][2]), f(I[2][2])))


def joint(name, kind, parent, child, xyz, rpy, axis="0 0 1"):
    # A continuous joint has no position limits; URDF still gives its effort and velocity.
    lim = {"revolute": '<limit lower="-2.5" upper="2.5" effort="50" velocity="2"/>',
           "continuous": '<limit effort="50" velocity="2"/>'}.get(kind, "")
    ax = '<axis xyz="%s"/>' % axis if kind != "fixed" else ""
    return ('<joint name="%s" type="%s"><parent link="%s"/><child link="%s"/><origin xyz="%s" rpy="%s"/>%s%s</joint>'
            % (name, kind, parent, child, vec(xyz), rpy, ax, lim))


def link(name, body=""):
    return '<link name="%s">%s</link>' % (name, body)


hp = "1.5707963267948966"
I1, I2, I2a, I3, I4, I5, It = (diag(0.01, 0.02, 0.03), diag(0.02, 0.03, 0.01), diag(0.001, 0.002, 0.003),
                                diag(0.004, 0.005, 0.006), diag(0.003, 0.003, 0.002), diag(0.001, 0.002, 0.002),
                                diag(0.0004, 0.0005, 0.0006))
# A: as a robot description would have it.
A = "\n".join([
    '<?xml version="1.0"?>', '<robot name="a">',
    link("b0"),
    joint("mount", "fixed", "b0", "plate", [0.1, 0, 0.05], "0 0 0.3"),
    link("plate", inertial(2.0, [0, 0, 0.01], diag(0.01, 0.01, 0.01))),  # welded to the base
    joint("j1", "revolute", "plate", "l1", [0, 0, 0.2], "0 0 0"),
    link("l1", inertial(3.0, [0.01, 0, 0.1], I1, "0 0 0.4")),
    joint("j2", "revolute", "l1", "l2", [0, 0, 0.1], hp + " 0 0"),
    link("l2", inertial(2.0, [0.2, 0, 0], I2)),
    joint("bracket", "fixed", "l2", "l2a", [0.3, 0, 0], "0 0 0.5"),
    link("l2a", inertial(1.0, [0.05, 0, 0], I2a)),
    joint("j3", "continuous", "l2a", "l3", [0.1, 0, 0], "0 0 0.2"),
    link("l3", inertial(1.5, [0.1, 0.02, 0], I3)),
    joint("j4", "revolute", "l3", "l4", [0.25, 0, 0], "-" + hp + " 0 0", axis="1 0 0"),
    link("l4", inertial(1.2, [0, 0.01, 0.1], I4)),
    joint("j5", "revolute", "l4", "l5", [0, 0, 0.2], "0 0 0", axis="0 0.6 0.8"),
    link("l5", inertial(0.8, [0, 0, 0.05], I5)),
    joint("flange", "fixed", "l5", "tool", [0, 0, 0.1], "0 0 0.7"),
    link("tool", inertial(0.5, [0, 0, 0.02], It)),
    joint("tcp", "fixed", "tool", "tip", [0.01, 0, 0.03], "0 0 0"),
    link("tip"), "</robot>", ""])

# B: the same arm with the fixed joints composed by hand.
R1 = rz(0.4)
m2, c2, J2 = combine(2.0, [0.2, 0, 0], I2, 1.0, add([0.3, 0, 0], apply(rz(0.5), [0.05, 0, 0])),
                     mul(mul(rz(0.5), I2a), tr(rz(0.5))))
m5, c5, J5 = combine(0.8, [0, 0, 0.05], I5, 0.5, add([0, 0, 0.1], apply(rz(0.7), [0, 0, 0.02])),
                     mul(mul(rz(0.7), It), tr(rz(0.7))))
B = "\n".join([
    '<?xml version="1.0"?>', '<robot name="b">',
    link("b0"),
    joint("j1", "revolute", "b0", "l1", add([0.1, 0, 0.05], apply(rz(0.3), [0, 0, 0.2])), "0 0 0.3"),
    link("l1", inertial(3.0, [0.01, 0, 0.1], mul(mul(R1, I1), tr(R1)))),
    joint("j2", "revolute", "l1", "l2", [0, 0, 0.1], hp + " 0 0"),
    link("l2", inertial(m2, c2, J2)),
    joint("j3", "continuous", "l2", "l3", add([0.3, 0, 0], apply(rz(0.5), [0.1, 0, 0])), "0 0 0.7"),
    link("l3", inertial(1.5, [0.1, 0.02, 0], I3)),
    joint("j4", "revolute", "l3", "l4", [0.25, 0, 0], "-" + hp + " 0 0", axis="1 0 0"),
    link("l4", inertial(1.2, [0, 0.01, 0.1], I4)),
    joint("j5", "revolute", "l4", "l5", [0, 0, 0.2], "0 0 0", axis="0 0.6 0.8"),
    link("l5", inertial(m5, c5, J5)),
    joint("tcp", "fixed", "l5", "tip", add([0, 0, 0.1], apply(rz(0.7), [0.01, 0, 0.03])), "0 0 0.7"),
    link("tip"), "</robot>", ""])

tmp = tempfile.TemporaryDirectory()
paths = {}
for name, text in (("a", A), ("b", B)):
    paths[name] = os.path.join(tmp.name, name + ".urdf")
    with open(paths[name], "w") as out:
        out.write(text)


def run(args):
    p = subprocess.run([tool] + args, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit("FAIL: minorctl-model %s exited %d: %s" % (" ".join(args), p.returncode, p.stderr.strip()))
    return p.stdout


def max_abs_diff(a, b):
    if isinstance(a, list):
        return max(max_abs_diff(x, y) for x, y in zip(a, b))
    return abs(a - b)


rng = random.Random(5)
for trial in range(5):
    q = ",".join(repr(rng.uniform(-2, 2)) for _ in range(5))
    dq = ",".join(repr(rng.uniform(-1, 1)) for _ in range(5))
    a, b = ([json.loads(run(["--urdf", paths[k], "--base", "b0", "--tip", "tip", "--eval", "--q=" + q, "--dq=" + dq]))
             for k in ("a", "b")])
    for key in ("fk", "jacobian", "mass_matrix", "bias_torque", "gravity_torque", "minors"):
        check("pose %d: %s of A = %s of B" % (trial, key, key), max_abs_diff(a[key], b[key]) < 1e-12)
    check("pose %d: same masked minors" % trial, a["masked"] == b["masked"])

# The header of A: N = 5, position task only, j3 unlimited; it must compile and be constexpr.
hpp = os.path.join(tmp.name, "minorctl", "models", "five.hpp")
os.makedirs(os.path.dirname(hpp))
summary = run(["--urdf", paths["a"], "--base", "b0", "--tip", "tip", "--name", "five", "--header", hpp])
check("--header prints what it wrote: " + summary.strip(), "5 joints" in summary and "M = 6" not in summary)
text = open(hpp).read()
flat = " ".join(w for w in text.split() if w != "//")  # the comments unwrapped
check("header names the source file without its directories", "from a.urdf," in text and tmp.name not in text)
check("header says which fixed joints were folded where",
      "origin: mount, bracket; into the tool frame: flange, tcp." in flat)
check("header says which links were merged and dropped",
      "hang on: l2a, tool." in flat and "base (no part in the dynamics): plate." in flat)
check("header: only the position task for 5 joints", "static_assert(M == 3," in text and "M == 6" not in text)
check("header: the continuous joint has infinite position limits",
      "c.joints[2].limits = {-inf, inf, s(2), s(50)};" in text)
check("header: lines within 100 columns", max(len(l) for l in text.splitlines() if not l.startswith("//")) <= 100)
main = os.path.join(tmp.name, "main.cpp")
with open(main, "w") as out:
    out.write("""#include <limits>
#include "minorctl/models/five.hpp"
using namespace minorctl;
constexpr auto kArm = models::five<3>();
static_assert(kArm.chain.joints[2].limits.q_max_rad == std::numeric_limits<double>::infinity());
static_assert(kArm.chain.joints[1].limits.q_max_rad == 2.5);
static_assert(models::five_chain<float>().joints[4].link.mass_kg > 0.0f);
int main() { return kArm.mask.kept_count() > 0 ? 0 : 1; }
""")
p = subprocess.run([cxx, "-std=c++20", "-fsyntax-only", "-Wall", "-Wextra", "-Werror", "-I", tmp.name]
                   + ["-I" + d for d in includes] + [main], capture_output=True, text=True)
check("the generated header compiles and is constexpr" + ("" if p.returncode == 0 else ": " + p.stderr[:2000]),
      p.returncode == 0)

print("%d failure(s)" % failures)
sys.exit(1 if failures else 0)
