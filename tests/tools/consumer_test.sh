#!/usr/bin/env bash
# minorctl::core is usable from another project with add_subdirectory and, after cmake --install,
# with find_package(minorctl). Builds and runs the consumer both ways.
set -eu
src=$1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
here=$(cd "$(dirname "$0")" && pwd)
# The README's "Using the core" code (its indented lines up to "Your own arm") is in main.cpp, line
# by line, so what the README shows is what this test builds.
awk '/^## Using the core/ {on = 1; next} /^Your own arm/ {on = 0} on && /^    [^ ]/ {sub(/^    /, ""); print}' \
  "$src/README.md" > "$tmp/readme-lines"
[ -s "$tmp/readme-lines" ] || { echo "FAIL: no code under README.md's 'Using the core'"; exit 1; }
while IFS= read -r want; do
  awk -v want="$want" '{ sub(/^ +/, ""); if ($0 == want) found = 1 } END { exit !found }' "$here/consumer/main.cpp" ||
    { echo "FAIL: README.md's line '$want' is not in tests/tools/consumer/main.cpp"; exit 1; }
done < "$tmp/readme-lines"
echo "ok: README's 'Using the core' lines in main.cpp"
cmake -S "$here/consumer" -B "$tmp/sub" -DMINORCTL_SOURCE_DIR="$src" > "$tmp/log" 2>&1 || { cat "$tmp/log"; exit 1; }
cmake --build "$tmp/sub" --target consumer > "$tmp/log" 2>&1 || { cat "$tmp/log"; exit 1; }
"$tmp/sub/consumer"
echo "ok: add_subdirectory"
cmake -S "$src" -B "$tmp/lib" -DMINORCTL_BUILD_TESTS=OFF -DMINORCTL_BUILD_TOOLS=OFF -DMINORCTL_BUILD_BENCH=OFF \
  -DCMAKE_INSTALL_PREFIX="$tmp/prefix" > "$tmp/log" 2>&1 || { cat "$tmp/log"; exit 1; }
cmake --install "$tmp/lib" > "$tmp/log" 2>&1 || { cat "$tmp/log"; exit 1; }
test -f "$tmp/prefix/include/minorctl/minorctl.hpp"
cmake -S "$here/consumer" -B "$tmp/pkg" -DCMAKE_PREFIX_PATH="$tmp/prefix" > "$tmp/log" 2>&1 || { cat "$tmp/log"; exit 1; }
cmake --build "$tmp/pkg" --target consumer > "$tmp/log" 2>&1 || { cat "$tmp/log"; exit 1; }
"$tmp/pkg/consumer"
echo "ok: find_package after install"
