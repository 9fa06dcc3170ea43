#!/usr/bin/env bash
# expect-link-failure.sh <cmake> <build-dir> <target> <extended-regex>
# The heap guard's proof: building <target> must fail, and the linker must say why (regex).
set -uo pipefail
cmake=$1 dir=$2 target=$3 regex=$4
log=$(mktemp)
trap 'rm -f "$log"' EXIT
# A link interrupted earlier (a killed build) can leave a partial <target>-<core>.elf that make takes
# as up to date, and the check would then report it as linked: remove any before building.
find "$dir" -name "$target-*.elf" -delete 2>/dev/null
"$cmake" --build "$dir" --target "$target" >"$log" 2>&1
status=$?
grep -E -- "$regex|error" "$log" | sed 's/^/  /' | head -n 20
if [ "$status" -eq 0 ]; then
  echo "CHECK FAILED: $target linked, but it allocates: the heap guard let it through"
  exit 1
fi
if ! grep -q -E -- "$regex" "$log"; then
  echo "CHECK FAILED: $target failed to build, but not with the heap guard's message ('$regex'):"
  tail -n 30 "$log"
  exit 1
fi
echo "checked: $target does not link ($regex)"
