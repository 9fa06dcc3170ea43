#!/usr/bin/env bash
# minorctl::core is usable from another project with add_subdirectory and, after cmake --install,
# with find_package(minorctl). Builds and runs the consumer both ways.
set -eu
src=$1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
here=$(cd "$(dirname "$0")" && pwd)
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
