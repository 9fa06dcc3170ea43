#!/usr/bin/env bash
# compare-results.sh <reference.out> <target.out> [<rule>...]
# Compares the "name = value" lines of two runs of the experiment image (or its host build). Every
# name of the reference must be in the target. Each name takes the first rule whose regex matches:
#   exact:REGEX        the value text is identical (integers, hex digests, IEEE bits of reals)
#   rel:REGEX:TOL      |t - r| <= TOL * |r|   (reals, compared on their decimal value)
#   abs:REGEX:TOL      |t - r| <= TOL
#   skip:REGEX         not compared (printed as skipped)
# A name no rule matches is compared exactly. Prints one line per value and a summary.
set -uo pipefail
ref=$1 tgt=$2
shift 2
rules=$(printf '%s\n' "$@")
awk -v rules="$rules" '
  function value(  v) { v = $3; if ($4 ~ /^0x/) v = v " " $4; return v }
  function absf(x) { return x < 0 ? -x : x }
  BEGIN { n_rules = split(rules, rule, "\n") }
  FNR == NR { if ($2 == "=") { ref[$1] = value(); order[++n] = $1 } next }
  $2 == "=" { tgt[$1] = value() }
  END {
    bad = 0; compared = 0; exact = 0
    for (k = 1; k <= n; k++) {
      name = order[k]
      kind = "exact"; tol = 0
      for (i = 1; i <= n_rules; i++) {
        if (rule[i] == "") continue
        m = split(rule[i], part, ":")
        if (name ~ part[2]) { kind = part[1]; tol = (m >= 3 ? part[3] + 0 : 0); break }
      }
      if (!(name in tgt)) { printf "MISSING  %-38s in the target output\n", name; bad = 1; continue }
      r = ref[name]; t = tgt[name]
      if (kind == "skip") { printf "skipped  %-38s ref %s  target %s\n", name, r, t; continue }
      compared++
      if (kind == "exact" || r == t) {
        if (r == t) { exact++; printf "same     %-38s %s\n", name, r }
        else { printf "DIFFERS  %-38s ref %s  target %s (must be identical)\n", name, r, t; bad = 1 }
        continue
      }
      split(r, rv, " "); split(t, tv, " ")
      d = absf(tv[1] - rv[1]); rel = (rv[1] != 0 ? d / absf(rv[1]) : d)
      limit = (kind == "rel" ? tol * absf(rv[1]) : tol)
      ok = d <= limit
      printf "%s %-38s ref %.10g target %.10g  |diff| %.3g (rel %.3g)  %s bound %.3g\n", (ok ? "within  " : "OUTSIDE "),
        name, rv[1], tv[1], d, rel, kind, tol
      if (!ok) bad = 1
    }
    if (n == 0) { print "no values in the reference output"; bad = 1 }
    if (bad) printf "CHECK FAILED: see the lines marked DIFFERS, OUTSIDE or MISSING (%d values compared)\n", compared
    else printf "checked: %d values compared, %d identical, the rest within their bounds\n", compared, exact
    exit bad
  }' "$ref" "$tgt"
