#!/usr/bin/env bash
# compare-outputs.sh <reference.out> <target.out>
# Compares the "name = <decimal> <0xIEEE bits>" lines of two runs: every value named in the reference
# must be in the target's output with the same bit pattern. Prints each difference.
# The bits are compared as strings (`$4 ""`): Debian's awk (mawk) reads "0x..." fields as numbers, and
# as doubles two 64-bit patterns that differ in their last ~11 bits compare equal.
set -uo pipefail
ref=$1 tgt=$2
awk '
  FNR == NR { if ($2 == "=" && $4 ~ /^0x/) ref[$1] = $4 ""; next }
  $2 == "=" && $4 ~ /^0x/ { tgt[$1] = $4 "" }
  END {
    bad = 0; n = 0
    for (name in ref) {
      n++
      if (!(name in tgt)) { printf "missing in target: %s\n", name; bad = 1 }
      else if (tgt[name] != ref[name]) { printf "differs: %s reference %s target %s\n", name, ref[name], tgt[name]; bad = 1 }
    }
    if (n == 0) { print "no values in the reference output"; bad = 1 }
    if (!bad) printf "checked: %d values bit-identical\n", n
    exit bad
  }' "$ref" "$tgt"
