#!/usr/bin/env python3
"""minorctl-model's command-line contract: bad flags, values and input files exit 2 with one line
on stderr that says what is wrong; --help lists every flag; --minors prints a row per minor, and
the tables pasted in docs/models.md are what the tool prints.

usage: model_cli_test.py MINORCTL_MODEL URDF_DIR MODELS_DOC
"""
import os
import subprocess
import sys
import tempfile

tool, urdf_dir, models_doc = sys.argv[1], sys.argv[2], sys.argv[3]
panda = os.path.join(urdf_dir, "panda.urdf")
failures = 0


def check(what, ok):
    global failures
    print(("ok: " if ok else "FAIL: ") + what)
    if not ok:
        failures += 1


def run(args):
    return subprocess.run([tool] + args, capture_output=True, text=True)


tmp = tempfile.TemporaryDirectory()
prismatic = os.path.join(tmp.name, "prismatic.urdf")
with open(prismatic, "w") as f:
    f.write("""<?xml version="1.0"?>
<robot name="slider">
  <link name="base"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="l1"/>
  <joint name="rail" type="prismatic"><parent link="l1"/><child link="l2"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/></joint>
  <link name="l2"/>
</robot>
""")
garbage = os.path.join(tmp.name, "garbage.urdf")
with open(garbage, "w") as f:
    f.write("<robot name='x'><link name='a'/><joint name='j' type='revolute'>\n")

# The Panda with one bad mass: urdfdom rejects an unparsable one without naming the link, and a
# negative one parses; either way the message names the link.
with open(panda) as f:
    panda_text = f.read()
bad_mass = {}
for case, value in (("nan", "nan"), ("negative", "-1")):
    bad_mass[case] = os.path.join(tmp.name, case + "_mass.urdf")
    with open(bad_mass[case], "w") as f:
        f.write(panda_text.replace('<mass value="4.970684"/>', '<mass value="%s"/>' % value))

q7 = "--q=0.1,0.2,0.3,-1.0,0.5,1.0,0.2"
panda_chain = ["--urdf", panda, "--base", "panda_link0", "--tip", "panda_link8"]
out_hpp = os.path.join(tmp.name, "out.hpp")
# (case, flags, a word the message must contain)
bad = [
    ("unknown flag", ["--bogus"], "bogus"),
    ("no mode", ["--arm", "panda"], "--eval"),
    ("two modes", ["--arm", "panda", "--eval", q7, "--minors"], "--eval"),
    ("no model", ["--eval", q7], "--arm"),
    ("--arm and --urdf", ["--arm", "panda"] + panda_chain + ["--eval", q7], "--arm"),
    ("unknown arm", ["--arm", "ur5", "--eval", "--q=0,0,0,0,0,0"], "ur5"),
    ("unknown task", ["--arm", "panda", "--task", "sideways", "--minors"], "sideways"),
    ("planar3 pose task", ["--arm", "planar3", "--task", "pose", "--eval", "--q=0,0,0"], "planar3"),
    ("--eval without --q", ["--arm", "panda", "--eval"], "--q"),
    ("too few q", ["--arm", "panda", "--eval", "--q=0.1,0.2,0.3"], "7 joints"),
    ("too many q", ["--arm", "planar3", "--eval", "--q=0,0,0,0"], "3 joints"),
    ("q not a number", ["--arm", "panda", "--eval", "--q=0.1,0.2,x,0,0,0,0"], "'x'"),
    ("q empty item", ["--arm", "panda", "--eval", "--q=0.1,,0.3,0,0,0,0"], "--q"),
    ("q not finite", ["--arm", "panda", "--eval", "--q=0.1,nan,0.3,0,0,0,0"], "nan"),
    ("dq count", ["--arm", "panda", "--eval", q7, "--dq=1,2"], "--dq"),
    ("--q without --eval", ["--arm", "panda", "--minors", q7], "--q"),
    ("--header with --arm", ["--arm", "panda", "--header", out_hpp], "--urdf"),
    ("missing URDF", ["--urdf", os.path.join(tmp.name, "nope.urdf"), "--base", "a", "--tip", "b", "--eval", q7],
     "nope.urdf"),
    ("missing URDF, header", ["--urdf", os.path.join(tmp.name, "nope.urdf"), "--base", "a", "--tip", "b",
                              "--name", "x", "--header", out_hpp], "no such file"),
    ("not a URDF", ["--urdf", garbage, "--base", "a", "--tip", "b", "--minors"], "not a valid URDF"),
    ("--urdf without --tip", ["--urdf", panda, "--base", "panda_link0", "--minors"], "--tip"),
    ("unknown base link", ["--urdf", panda, "--base", "panda_link9", "--tip", "panda_link8", "--minors"],
     "panda_link9"),
    ("unknown tip link", ["--urdf", panda, "--base", "panda_link0", "--tip", "hand", "--minors"], "hand"),
    ("tip above base", ["--urdf", panda, "--base", "panda_link5", "--tip", "panda_link2", "--minors"], "not below"),
    ("tip is base", ["--urdf", panda, "--base", "panda_link5", "--tip", "panda_link5", "--minors"], "no joints"),
    ("3 revolute joints", ["--urdf", panda, "--base", "panda_link0", "--tip", "panda_link3", "--minors"],
     "3 revolute joints"),
    ("pose task on 5 joints", ["--urdf", panda, "--base", "panda_link0", "--tip", "panda_link5", "--task", "pose",
                               "--eval", "--q=0,0,0,0,0"], "more than 6"),
    ("mass not a number", ["--urdf", bad_mass["nan"], "--base", "panda_link0", "--tip", "panda_link8", "--minors"],
     "link panda_link1: mass 'nan' is not a number"),
    ("negative mass", ["--urdf", bad_mass["negative"], "--base", "panda_link0", "--tip", "panda_link8", "--minors"],
     "link panda_link1: mass -1.000000 kg is not a finite value of at least 0"),
    ("prismatic joint", ["--urdf", prismatic, "--base", "base", "--tip", "l2", "--minors"], "prismatic"),
    ("--header without --name", panda_chain + ["--header", out_hpp], "--name"),
    ("--name not an identifier", panda_chain + ["--name", "9lives", "--header", out_hpp], "identifier"),
    ("unwritable header", panda_chain + ["--name", "p", "--header", os.path.join(tmp.name, "no", "dir", "p.hpp")],
     "cannot write"),
]
for case, flags, word in bad:
    p = run(flags)
    lines = p.stderr.splitlines()
    check("%s: exit 2 (got %d)" % (case, p.returncode), p.returncode == 2)
    check("%s: one line on stderr, naming %r: %s" % (case, word, p.stderr.strip()),
          len(lines) == 1 and "error" in lines[0] and word in lines[0])
    check("%s: nothing on stdout" % case, p.stdout == "")
check("no header written on errors", not os.path.exists(out_hpp))

p = run(["--help"])
check("--help exits 0", p.returncode == 0)
for flag in ["--urdf", "--base", "--tip", "--name", "--header", "--arm", "--task", "--eval", "--q", "--dq", "--minors",
             "planar3", "panda", "iiwa14", "position", "pose"]:
    check("--help mentions " + flag, flag in p.stdout)

# --minors: a header, then one row per minor with kept / left out and the largest ratio.
for arm, task, rows, left_out in [("panda", "position", 35, 16), ("iiwa14", "pose", 7, 1),
                                  ("planar3", "position", 3, 0)]:
    p = run(["--arm", arm, "--task", task, "--minors"])
    table = [l for l in p.stdout.splitlines() if l.startswith("{")]
    check("--arm %s --task %s --minors exits 0" % (arm, task), p.returncode == 0)
    check("... %d rows" % rows, len(table) == rows)
    check("... %d left out" % left_out, sum(" left out " in l for l in table) == left_out)
    check("... mask agrees with the sampling everywhere", "but" not in p.stdout)


def minor_rows(text):
    """(subset, mask, ratio) of each table row."""
    rows = []
    for line in text.splitlines():
        if line.startswith("{"):
            subset, rest = line.split("}", 1)
            words = rest.split()
            rows.append((subset + "}", " ".join(words[:-1]), float(words[-1])))
    return rows


# The same chain from its URDF, mask found at run time: the same rows; the kept minors' ratios
# agree, the left-out ones are rounding noise of either model.
urdf_rows = minor_rows(run(panda_chain + ["--minors"]).stdout)
shipped_rows = minor_rows(run(["--arm", "panda", "--minors"]).stdout)
check("--urdf ... --minors: the subsets and masks of --arm panda",
      [r[:2] for r in urdf_rows] == [r[:2] for r in shipped_rows] and len(urdf_rows) == 35)
check("--urdf ... --minors: the kept minors' ratios of --arm panda",
      all(abs(a[2] - b[2]) <= 1e-2 * b[2] for a, b in zip(urdf_rows, shipped_rows) if a[1] == "kept"))

# docs/models.md: each "$ minorctl-model ..." in it, run again, prints the same table (the
# left-out minors' ratios are rounding noise and may differ in their digits between machines).
doc_blocks, current = [], None
for line in open(models_doc).read().splitlines():
    if line.startswith("$ minorctl-model "):
        current = (line[len("$ minorctl-model "):].split(), [])
        doc_blocks.append(current)
    elif current is not None:
        if line.startswith("```"):
            current = None
        else:
            current[1].append(line)
check("docs/models.md has the --minors tables of the shipped arms", len(doc_blocks) >= 4)
for args, lines in doc_blocks:
    now = run(args).stdout
    doc_text = "\n".join(lines)
    same_head = [l for l in now.splitlines() if not l.startswith("{")] == [
        l for l in lines if l and not l.startswith("{")]
    a, b = minor_rows(now), minor_rows(doc_text)
    check("docs/models.md: minorctl-model %s is up to date" % " ".join(args),
          same_head and [r[:2] for r in a] == [r[:2] for r in b] and len(a) > 0
          and all(abs(x[2] - y[2]) <= 1e-2 * y[2] for x, y in zip(a, b) if x[1] == "kept"))

print("%d failure(s)" % failures)
sys.exit(1 if failures else 0)
