#!/usr/bin/env bash
# run-image.sh <qemu-system-arm> <machine> <image.elf> <expected-exit> [<regex>...]
# Runs a firmware image under QEMU (semihosting output arrives on stderr), keeps the output in
# <image>.<machine>.out, and checks the exit status and that each regex matches a line, in order.
set -uo pipefail
qemu=$1 machine=$2 image=$3 expected=$4
shift 4
out="${image%.elf}.$machine.out"
timeout 30 "$qemu" -M "$machine" -nographic -semihosting -kernel "$image" >"$out" 2>&1 </dev/null
status=$?
cat "$out"
if [ "$status" -ne "$expected" ]; then
  echo "CHECK FAILED: $image on $machine exited $status, expected $expected (124 = timeout)"
  exit 1
fi
line=0
for regex in "$@"; do
  found=$(tail -n +"$((line + 1))" "$out" | grep -n -E -m1 -- "$regex" | cut -d: -f1)
  if [ -z "$found" ]; then
    echo "CHECK FAILED: no line matching '$regex' after line $line of the output"
    exit 1
  fi
  line=$((line + found))
done
echo "checked: $image on $machine exited $status and printed, in order: $*"
