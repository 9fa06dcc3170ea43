#!/usr/bin/env bash
# --urdf FILE --base LINK --tip LINK in minorctl-sim, minorctl-plant and minorctl-ctrl: the test arm
# (arm7.urdf) runs in minorctl-sim on both engines with no code written, and each bad input is exit
# 2 with one error line naming the joint or link, in every program given. A variant of arm7.urdf
# made with sed is each bad input.
#   urdf_cli_test.sh arm7.urdf minorctl-sim [minorctl-plant minorctl-ctrl]
set -u
urdf=$1; shift
sim=$1
programs=("$@")
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }
chain=(--base world --tip tool_frame)
# The start and line of tests/hil's HilUrdfArm case (tools/scripts/choose-start.py --urdf, seed 1).
q0=-82.403,9.431,51.165,37.231,-31.576,-10.921,2.126
accel=0.03162,-0.17503,-0.13322
# What each program needs past the arm to reach its checks of the arm (none opens a socket first).
extra() {
  case $(basename "$1") in
    minorctl-plant) echo "--q0 $q0 --iface vcan-none" ;;
    minorctl-ctrl) echo "--q0 $q0 --accel $accel --iface vcan-none" ;;
    *) echo "--q0 $q0 --accel $accel" ;;
  esac
}

# expect_error NAME PATTERN FILE [flags...]: exit 2, one line on stderr, which matches PATTERN.
expect_error() {
  local name=$1 pattern=$2 file=$3; shift 3
  for p in "${programs[@]}"; do
    local prog; prog=$(basename "$p")
    # shellcheck disable=SC2046
    "$p" --urdf "$file" "$@" $(extra "$p") > "$tmp/out" 2> "$tmp/err"; local rc=$?
    check "$prog: $name: exit 2 (got $rc)" "[ $rc -eq 2 ]"
    check "$prog: $name: one error line naming it ($(head -c 200 "$tmp/err"))" \
      "[ \$(wc -l < $tmp/err) -eq 1 ] && grep -q 'error: ' $tmp/err && grep -qE -- '$pattern' $tmp/err"
  done
}
variant() { sed "$2" "$urdf" > "$tmp/$1.urdf"; echo "$tmp/$1.urdf"; }

# Not a chain of 7 moving joints from base to tip.
expect_error "6 moving joints" "world -> tool_frame has 6 moving joints \(joint_1, .*joint_6\), not 7" \
  "$(variant six 's/name="joint_7" type="continuous"/name="joint_7" type="fixed"/')" "${chain[@]}"
expect_error "8 moving joints" "has 8 moving joints .*tool_frame_joint" \
  "$(variant eight 's/name="tool_frame_joint" type="fixed"/name="tool_frame_joint" type="continuous"/')" "${chain[@]}"
expect_error "a prismatic joint" "joint joint_4 is prismatic" \
  "$(variant prismatic 's/name="joint_4" type="revolute"/name="joint_4" type="prismatic"/')" "${chain[@]}"
expect_error "a chain of 4 moving joints" "world -> forearm_link has 4 moving joints" "$urdf" --base world --tip forearm_link
expect_error "tip above base" "--tip world is not below --base tool_frame" "$urdf" --base tool_frame --tip world
# A missing link, a missing file.
expect_error "a missing tip link" "--tip flange: no such link" "$urdf" --base world --tip flange
expect_error "a missing base link" "--base base: no such link" "$urdf" --base base --tip tool_frame
expect_error "a missing file" "--urdf $tmp/none.urdf: no such file" "$tmp/none.urdf" "${chain[@]}"
# Masses and inertias: NaN, negative, not positive semi-definite; on a moving link and on a link
# welded to one by a fixed joint.
expect_error "a NaN mass" "link shoulder_link: mass .nan. is not a number" \
  "$(variant nan 's/<mass value="1.3773"\/>/<mass value="nan"\/>/')" "${chain[@]}"
expect_error "a NaN inertia" "link forearm_link: inertia iyy .NaN. is not a number" \
  "$(variant nan-inertia 's/iyy="0.000631"/iyy="NaN"/')" "${chain[@]}"
expect_error "a negative mass" "link forearm_link: mass -0.930200 kg" \
  "$(variant negative 's/<mass value="0.9302"\/>/<mass value="-0.9302"\/>/')" "${chain[@]}"
expect_error "a negative mass on a fixed joint" "link elbow_adapter: mass -0.250000 kg" \
  "$(variant negative-fixed 's/<mass value="0.25"\/>/<mass value="-0.25"\/>/')" "${chain[@]}"
expect_error "an inertia that is not positive semi-definite" \
  "link half_arm_1_link: the inertia is not positive semi-definite \(principal moments -0.011" \
  "$(variant indefinite 's/ixx="0.011088"/ixx="-0.011088"/')" "${chain[@]}"
expect_error "an indefinite inertia on a fixed joint (off-diagonal)" \
  "link end_effector_link: the inertia is not positive semi-definite" \
  "$(variant indefinite-fixed 's/ixx="0.0004" ixy="0"/ixx="0.0004" ixy="0.001"/')" "${chain[@]}"
expect_error "a lower limit above the upper" "joint joint_6: lower limit 2.23" \
  "$(variant limits 's/lower="-2.23" upper="2.23"/lower="2.23" upper="-2.23"/')" "${chain[@]}"
# The flags.
expect_error "--urdf without --tip" "--urdf needs --tip LINK" "$urdf" --base world
expect_error "--arm and --urdf" "--arm and --urdf: choose one arm" "$urdf" "${chain[@]}" --arm panda

# No default start or line: the flags that are missing, named.
"$sim" --urdf "$urdf" "${chain[@]}" > "$tmp/out" 2> "$tmp/err"; rc=$?
check "sim without --q0 and --accel: exit 2 naming both" "[ $rc -eq 2 ] && grep -q 'give --q0 and --accel' $tmp/err"
"$sim" --urdf "$urdf" "${chain[@]}" --q0 "$q0" > "$tmp/out" 2> "$tmp/err"; rc=$?
check "sim without --accel: exit 2 naming it" "[ $rc -eq 2 ] && grep -q 'give --accel$' $tmp/err"
"$sim" --urdf "$urdf" "${chain[@]}" --accel "$accel" > "$tmp/out" 2> "$tmp/err"; rc=$?
check "sim without --q0: exit 2 naming it" "[ $rc -eq 2 ] && grep -q 'give --q0$' $tmp/err"
"$sim" --urdf "$urdf" "${chain[@]}" --study > "$tmp/out" 2> "$tmp/err"; rc=$?
check "sim --study --urdf: exit 2" "[ $rc -eq 2 ] && grep -q 'not with --urdf' $tmp/err"
for p in "${programs[@]:1}"; do
  prog=$(basename "$p")
  case $prog in
    minorctl-plant) missing="give --q0"; args=(--iface vcan-none) ;;
    *) missing="give --q0 and --accel"; args=(--iface vcan-none) ;;
  esac
  "$p" --urdf "$urdf" "${chain[@]}" "${args[@]}" > "$tmp/out" 2> "$tmp/err"; rc=$?
  check "$prog without the start: exit 2 naming the flags ($(head -c 200 "$tmp/err"))" "[ $rc -eq 2 ] && grep -q -- '$missing' $tmp/err"
done

# An inertia that is positive definite but no rigid body's (A + B < C): the own engine runs it,
# MuJoCo refuses it, in one line naming the link.
triangle=$(variant triangle 's/ixx="0.011088" ixy="0.000005" ixz="0" iyy="0.001072" iyz="-0.000691" izz="0.011255"/ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.01"/')
"$sim" --urdf "$triangle" "${chain[@]}" --q0 "$q0" --accel "$accel" --method proposed --duration 0.2 > "$tmp/out" 2> "$tmp/err"; rc=$?
check "A + B < C: the own engine runs it (exit $rc)" "[ $rc -eq 0 ]"
for p in "${programs[@]:0:2}"; do
  # shellcheck disable=SC2046
  "$p" --urdf "$triangle" "${chain[@]}" --engine mujoco $(extra "$p") > "$tmp/out" 2> "$tmp/err"; rc=$?
  if grep -q 'has no MuJoCo' "$tmp/err"; then continue; fi
  check "$(basename "$p"): A + B < C in MuJoCo: exit 2, one line naming the link ($(head -c 300 "$tmp/err"))" \
    "[ $rc -eq 2 ] && [ \$(wc -l < $tmp/err) -eq 1 ] && grep -q 'A + B >= C.*half_arm_1_link' $tmp/err"
done

# What passes: zero principal moments (a thin rod about its axis), a massless link with an inertia
# (ignored), the test arm itself, on both engines.
rod=$(variant rod 's/ixx="0.008147" ixy="-0.000001" ixz="0" iyy="0.000631" iyz="-0.0005" izz="0.008316"/ixx="0.008" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.008"/')
massless=$(variant massless 's/<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"\/>/<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"\/>/')
for f in "$rod" "$massless"; do
  "$sim" --urdf "$f" "${chain[@]}" --q0 "$q0" --accel "$accel" --method proposed --duration 0.2 > "$tmp/out" 2> "$tmp/err"; rc=$?
  check "$(basename "$f"): runs (exit $rc: $(head -c 200 "$tmp/err"))" "[ $rc -eq 0 ]"
done
"$sim" --urdf "$urdf" "${chain[@]}" --q0 "$q0" --accel "$accel" --summary --csv "$tmp/own" > "$tmp/own.out" 2> "$tmp/err"; rc=$?
check "the test arm: every law runs, exit 0 ($(head -c 200 "$tmp/err"))" "[ $rc -eq 0 ]"
check "the test arm: the summary names the 15 minors zero by structure (joint 7's axis holds the tool point)" \
  "grep -q 'arm7.urdf: 15 of 35 minors left out (zero by structure): 127 137' $tmp/own.out"
check "the test arm: the proposed law tracks within 2 mm, status ok" \
  "awk '\$1==\"proposed\" {e=\$(NF-2); exit !(e+0 < 0.002 && \$NF==\"ok\")}' $tmp/own.out"
check "the test arm: limits.csv from the URDF (joint 1 continuous, joint 2 +-2.41 rad, 39 N m)" \
  "grep -q '^1,-inf,inf,1.39,39$' $tmp/own/limits.csv && grep -q '^2,-2.41,2.41,1.39,39$' $tmp/own/limits.csv"
"$sim" --urdf "$urdf" "${chain[@]}" --q0 "$q0" --accel "$accel" --method proposed --engine mujoco --csv "$tmp/mj" > "$tmp/mj.out" 2> "$tmp/err"; rc=$?
if grep -q 'has no MuJoCo' "$tmp/err"; then
  echo "skip: this build has no MuJoCo ($(head -c 200 "$tmp/err"))"
else
  check "the test arm in MuJoCo: exit 0 ($(head -c 200 "$tmp/err"))" "[ $rc -eq 0 ]"
  # MuJoCo loads the same URDF: the nominal runs of the two engines agree (RK4 on both, the same
  # model), to far below the law's tracking error.
  check "the test arm in MuJoCo follows the own engine's run to 1e-6 rad" \
    "paste -d, $tmp/own/proposed.csv $tmp/mj/proposed.csv | awk -F, -v n=\$(head -1 $tmp/own/proposed.csv | tr , '\\n' | wc -l) 'NR>1 {for (j=2;j<=8;j++) {d=\$j-\$(j+n); if (d<0) d=-d; if (d>m+0) m=d}} END {printf \"info: largest |q_own - q_mujoco| %.3g rad (the CSVs keep 9 digits)\\n\", m+0; exit !(m+0 < 1e-6)}'"
fi
exit $fail
