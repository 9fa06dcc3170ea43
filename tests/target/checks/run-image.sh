#!/usr/bin/env bash
# run-image.sh <runner> <machine> <image.elf> <expected-exit> [<regex>...]
# Runs a firmware image under QEMU, keeps the output in <image>.<machine>.out, and checks the exit
# status and that each regex matches a line, in order. By machine:
#   mps2-*       runner = qemu-system-arm; the output is semihosting's, which arrives on stderr
#   xlnx-zcu102  runner = tools/scripts/zynqmp-run (the Cortex-R5F); the output is the UART0
#                console, zynqmp-run's stdout; QEMU's own stderr goes to <image>.<machine>.err
set -uo pipefail
qemu=$1 machine=$2 image=$3 expected=$4
shift 4
out="${image%.elf}.$machine.out"
case $machine in
  xlnx-zcu102)
    "$qemu" --timeout 30 "$image" >"$out" 2>"${out%.out}.err" </dev/null
    status=$?
    cat "${out%.out}.err" "$out" ;;
  *)
    timeout 30 "$qemu" -M "$machine" -nographic -semihosting -kernel "$image" >"$out" 2>&1 </dev/null
    status=$?
    cat "$out" ;;
esac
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
