#!/usr/bin/env bash
# minorctl-sim's command-line contract: exit 2 and one line on stderr for bad flags, CSV columns,
# and a diverging run that stops, says so, exits 1 and still writes what it has.
set -u
sim=$1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }

for bad in "--method foo" "--q0 1,2" "--accel 1" "--dt -1" "--bogus" "--gravity nan" "--kappa x"; do
  $sim $bad > "$tmp/out" 2> "$tmp/err"; rc=$?
  check "'$bad' exits 2" "[ $rc -eq 2 ]"
  check "'$bad' prints one error line" "[ \$(wc -l < $tmp/err) -eq 1 ] && grep -q error $tmp/err"
done

$sim --help > "$tmp/help"; check "--help exits 0" "[ $? -eq 0 ]"
for f in --method --gravity --kappa --kp --kv --dt --duration --q0 --accel --csv --summary; do
  check "--help lists $f" "grep -q -- '$f' $tmp/help"
done

$sim --method proposed --csv "$tmp/csv" > /dev/null; check "proposed run exits 0" "[ $? -eq 0 ]"
check "CSV header" "[ \"\$(head -1 $tmp/csv/proposed.csv | cut -d, -f1-17)\" = 't,q1,q2,q3,dq1,dq2,dq3,tau1,tau2,tau3,tau_norm,minor_12,minor_13,minor_23,H,task_err,status' ]"
check "CSV has 1501 samples (0..3 s at 2 ms)" "[ \$(( \$(wc -l < $tmp/csv/proposed.csv) - 1 )) -eq 1501 ]"
check "CSV last time is 3 s" "[ \"\$(tail -1 $tmp/csv/proposed.csv | cut -d, -f1)\" = 3 ]"

# A gain far beyond the sampling rate's stability limit makes the torque diverge.
$sim --method khatib --kp 1e6 --kv 1e4 --dt 0.05 --duration 20 --csv "$tmp/div" > "$tmp/out" 2> "$tmp/err"; rc=$?
check "diverging run exits 1" "[ $rc -eq 1 ]"
check "diverging run says it stopped" "grep -q 'stopped at t' $tmp/err"
check "diverging run still wrote its samples" "[ \$(wc -l < $tmp/div/khatib.csv) -gt 2 ]"
check "diverging run stopped before the end" "[ \$(wc -l < $tmp/div/khatib.csv) -lt 401 ]"
exit $fail
