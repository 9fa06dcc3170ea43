#!/usr/bin/env bash
# minorctl-sim's command-line contract: exit 2 and one line on stderr for bad flags, CSV columns,
# and a diverging run that stops, says so, exits 1 and still writes what it has.
set -u
sim=$1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }

for bad in "--method foo" "--q0 1,2" "--accel 1" "--dt -1" "--bogus" "--gravity nan" "--kappa x" \
           "--arm ur5" "--task twist" "--task pose" "--null-space grad" "--study --task pose" "--study --tasks -1" \
           "--study --jobs 0" "--study --arm ur5" "--arm panda --q0 1,2,3" "--arm iiwa14 --accel 1,2"; do
  $sim $bad > "$tmp/out" 2> "$tmp/err"; rc=$?
  check "'$bad' exits 2" "[ $rc -eq 2 ]"
  check "'$bad' prints one error line" "[ \$(wc -l < $tmp/err) -eq 1 ] && grep -q error $tmp/err"
done

$sim --help > "$tmp/help"; check "--help exits 0" "[ $? -eq 0 ]"
for f in --method --arm --task --gravity --kappa --kp --kv --dt --duration --q0 --accel --csv --summary \
         --null-space --study --tasks --seed --jobs --kappas --log-kappas --speed-kappas; do
  check "--help lists $f" "grep -q -- '$f' $tmp/help"
done

$sim --method proposed --csv "$tmp/csv" > /dev/null; check "proposed run exits 0" "[ $? -eq 0 ]"
check "CSV header" "[ \"\$(head -1 $tmp/csv/proposed.csv | cut -d, -f1-17)\" = 't,q1,q2,q3,dq1,dq2,dq3,tau1,tau2,tau3,tau_norm,minor_12,minor_13,minor_23,H,task_err,status' ]"
check "CSV has 1501 samples (0..3 s at 2 ms)" "[ \$(( \$(wc -l < $tmp/csv/proposed.csv) - 1 )) -eq 1501 ]"
check "CSV last time is 3 s" "[ \"\$(tail -1 $tmp/csv/proposed.csv | cut -d, -f1)\" = 3 ]"

# The spatial arms: 7 joints, one column per minor (7 for the pose task, 35 for the position task,
# the masked ones 0), the tool and joint positions, the limits beside the runs.
$sim --arm panda --task pose --method proposed --csv "$tmp/panda" --summary > "$tmp/panda.out"; rc=$?
check "panda pose run exits 0" "[ $rc -eq 0 ]"
check "panda CSV header" "head -1 $tmp/panda/proposed.csv | grep -q '^t,q1,q2,q3,q4,q5,q6,q7,dq1,.*,tau7,tau_norm,minor_123456,minor_123457,minor_123467,minor_123567,minor_124567,minor_134567,minor_234567,H,task_err,orient_err,tool_x,tool_y,tool_z,j1_x,'"
check "panda limits.csv from the model" "grep -q '^2,-1.7628,1.7628,2.175,87$' $tmp/panda/limits.csv"
check "panda summary has the limit table" "grep -q 'peak|tau_j|/limit' $tmp/panda.out"
$sim --arm iiwa14 --task position --method proposed --csv "$tmp/iiwa" --summary > "$tmp/iiwa.out"; rc=$?
check "iiwa14 position run exits 0" "[ $rc -eq 0 ]"
check "iiwa14 summary names the 17 left-out minors" "grep -q '17 of 35 minors left out (zero by structure): 123 127' $tmp/iiwa.out"
check "iiwa14 CSV has 35 minor columns" "[ \$(head -1 $tmp/iiwa/proposed.csv | tr , '\\n' | grep -c '^minor_') -eq 35 ]"
check "iiwa14 masked minor 123 is 0" "[ \"\$(awk -F, 'NR==1{for(i=1;i<=NF;i++) if(\$i==\"minor_123\") c=i} NR==2{print \$c}' $tmp/iiwa/proposed.csv)\" = 0 ]"

# A gain far beyond the sampling rate's stability limit makes the torque diverge.
$sim --method khatib --kp 1e6 --kv 1e4 --dt 0.05 --duration 20 --csv "$tmp/div" > "$tmp/out" 2> "$tmp/err"; rc=$?
check "diverging run exits 1" "[ $rc -eq 1 ]"
check "diverging run says it stopped" "grep -q 'stopped at t' $tmp/err"
check "diverging run still wrote its samples" "[ \$(wc -l < $tmp/div/khatib.csv) -gt 2 ]"
check "diverging run stopped before the end" "[ \$(wc -l < $tmp/div/khatib.csv) -lt 401 ]"
# The study: the same tasks and results whatever the number of threads, other tasks for another
# seed, every line within the arm's lengths (0.5 to 4 m planar, 0.2 to 0.8 m spatial) and start
# poses within the joint ranges less their 10 % margins (panda: joint 4 in [-3.0718, -0.0698], less 0.3002 at each end).
$sim --study --tasks 6 --jobs 1 --csv "$tmp/s1" > "$tmp/s1.out"; rc=$?
check "study exits 0" "[ $rc -eq 0 ]"
$sim --study --tasks 6 --jobs 3 --csv "$tmp/s3" > "$tmp/s3.out"
check "study CSV does not depend on --jobs" "cmp -s $tmp/s1/study.csv $tmp/s3/study.csv"
check "study tables do not depend on --jobs" "cmp -s $tmp/s1.out $tmp/s3.out"
check "study CSV: 6 tasks x 14 variants" "[ \$(( \$(wc -l < $tmp/s1/study.csv) - 1 )) -eq 84 ]"
check "study table: one line per variant" "[ \$(awk '/^variant /{f=1; next} /^peak.tau. by/{f=0} f' $tmp/s1.out | wc -l) -eq 14 ]"
$sim --study --tasks 6 --seed 2 --csv "$tmp/s2" > /dev/null
check "another seed draws other tasks" "! cmp -s $tmp/s1/study.csv $tmp/s2/study.csv"
check "planar lines within 0.5..4 m" "awk -F, 'NR>1 && (\$8 < 0.5 || \$8 > 4) {bad=1} END {exit bad}' $tmp/s1/study.csv"
$sim --study --arm panda --task pose --tasks 2 --kappas 0 --log-kappas 1 --speed-kappas 0.5 --csv "$tmp/sp" > /dev/null; rc=$?
check "panda study exits 0" "[ $rc -eq 0 ]"
check "panda study: 2 tasks x 6 variants" "[ \$(( \$(wc -l < $tmp/sp/study.csv) - 1 )) -eq 12 ]"
check "panda lines within 0.2..0.8 m" "awk -F, 'NR>1 && (\$13 < 0.2 || \$13 > 0.8) {bad=1} END {exit bad}' $tmp/sp/study.csv"
check "panda start poses within the joint ranges' margins" "awk -F, 'NR>1 && (\$6 < -2.7716 || \$6 > -0.3700) {bad=1} END {exit bad}' $tmp/sp/study.csv"
# The limit stage (issue 25): the Panda's position task 16 of the study (also the HIL case's) leaves
# joint 6's range with --limits off and keeps every joint inside it with --limits model (the default).
lim_task="--arm panda --task position --method proposed --q0 95.857587,0.886330,88.957917,-156.768887,26.561380,52.925707,126.324038 --accel -0.068321,0.076294,0.249563"
$sim $lim_task --limits off --csv "$tmp/loff" > /dev/null
$sim $lim_task --csv "$tmp/lon" > /dev/null
outside() {
  awk -F, 'NR == FNR { if (FNR > 1) { lo[$1] = $2; hi[$1] = $3 }; next }
           FNR == 1 { for (i = 1; i <= NF; i++) if ($i ~ /^q[1-7]$/) col[substr($i, 2)] = i; next }
           { for (j in col) if ($col[j] + 0 < lo[j] + 0 || $col[j] + 0 > hi[j] + 0) bad = 1 }
           END { exit !bad }' "$1/limits.csv" "$1/proposed.csv"
}
check "--limits off: the task leaves a joint range" "outside $tmp/loff"
check "--limits model: every joint stays inside its range" "! outside $tmp/lon"
exit $fail
