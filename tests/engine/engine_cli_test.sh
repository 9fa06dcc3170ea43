#!/usr/bin/env bash
# The engine and model-error flags of minorctl-sim and minorctl-plant (docs/engines.md): bad values
# exit 2 with one line naming the flag, before the plant opens a socket; --bounds exits 4 when a run
# crossed a bound and names it; a model error changes the run and MuJoCo's nominal run is the own
# engine's to the printed digits.
set -u
sim=$1
plant=$2
have_mujoco=$3  # ON/1 when the build has MuJoCo
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }

for bad in "--engine bullet" "--mass-scale 1,2" "--mass-scale 0" "--payload nan" "--payload -1" \
           "--viscous -1" "--coulomb inf" "--armature 1,2,3,4" "--torque-ripple 2" "--torque-noise -0.1" \
           "--extra-delay -1" "--payload-offset 1,2"; do
  for prog in sim plant; do
    if [ $prog = sim ]; then cmd="$sim --arm panda $bad"; else cmd="$plant --arm panda --iface nosuchcan7 $bad"; fi
    $cmd > "$tmp/out" 2> "$tmp/err"; rc=$?
    check "$prog '$bad' exits 2" "[ $rc -eq 2 ]"
    check "$prog '$bad' prints one error line" "[ \$(wc -l < $tmp/err) -eq 1 ] && grep -q error $tmp/err"
    check "$prog '$bad' does not reach the socket" "! grep -q nosuchcan7 $tmp/err"
  done
done
$sim --arm panda --mass-scale 1,2 2> "$tmp/err" > /dev/null
check "the message names the flag and the count" "grep -q -- '--mass-scale: one value or 7' $tmp/err"
$sim --arm panda --study --payload 1 2> "$tmp/err" > /dev/null; rc=$?
check "--study with a model error exits 2" "[ $rc -eq 2 ] && grep -q 'do not apply' $tmp/err"

# --bounds: the planar baselines cross the default torque bound (Sec. 4's torques): exit 4, named.
$sim --bounds --summary > "$tmp/b.out" 2>&1; rc=$?
check "--bounds on the paper's run exits 4" "[ $rc -eq 4 ]"
check "--bounds: the proposed law held every bound" "grep -q '^bounds: proposed: every bound held$' $tmp/b.out"
check "--bounds: Khatib's run names the torque bound" "grep -q '^bounds: khatib: joint torque above its limit: joint 1' $tmp/b.out"
$sim --method proposed --bounds > /dev/null; rc=$?
check "--bounds with every bound held exits 0" "[ $rc -eq 0 ]"

# A payload the controller does not know moves the run off its nominal result.
$sim --arm panda --method proposed --summary > "$tmp/nominal" 2>&1
$sim --arm panda --method proposed --summary --payload 3 > "$tmp/payload" 2>&1
check "a 3 kg payload changes the proposed law's run" "! cmp -s $tmp/nominal $tmp/payload"

if [ "$have_mujoco" = ON ] || [ "$have_mujoco" = 1 ] || [ "$have_mujoco" = TRUE ]; then
  for arm in planar3 panda iiwa14; do
    $sim --arm $arm --summary > "$tmp/own.$arm" 2>&1
    $sim --arm $arm --summary --engine mujoco > "$tmp/mj.$arm" 2>&1; rc=$?
    check "$arm: --engine mujoco exits as the own engine's run" "[ $rc -eq 0 ]"
    check "$arm: --engine mujoco prints the own engine's summary" "cmp -s $tmp/own.$arm $tmp/mj.$arm"
  done
  ls MUJOCO_LOG.TXT > /dev/null 2>&1
  check "MuJoCo wrote no log file into the working directory" "[ $? -ne 0 ]"
else
  $sim --engine mujoco 2> "$tmp/err" > /dev/null; rc=$?
  check "without MuJoCo, --engine mujoco exits 2 saying why" "[ $rc -eq 2 ] && grep -q libmujoco-dev $tmp/err"
fi
exit $fail
