#!/usr/bin/env bash
# tools/scripts/check-instantiations can fail: on the compiled arm units' objects alone it passes;
# with a second object that also defines the Panda pose task's proposed step (a stand-in compiled here in
# a second, as a test that forgot minorctl/arms/compiled_arms.hpp would) it fails and names both;
# on objects with no 7-joint step at all it fails too.
#   check_instantiations_test.sh <source dir> <C++ compiler> <minorctl::arms objects, ;-separated>
set -euo pipefail
src=$1 cxx=$2
IFS=';' read -r -a arms_objects <<<"$3"  # CMake's $<TARGET_OBJECTS> list
check=$src/tools/scripts/check-instantiations
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$check" "${arms_objects[@]}" >"$work/once.txt" || fail "the arms objects alone: $(cat "$work/once.txt")"
grep -q "each compiled in one object file" "$work/once.txt" || fail "no summary line: $(cat "$work/once.txt")"

cat >"$work/second.cpp" <<'CPP'
namespace minorctl {
template <int N, int M, typename S> class SerialArm {};
template <class Arm> struct ProposedStep { int step(int x); };
template <class Arm> int ProposedStep<Arm>::step(int x) { return x + 1; }
template struct ProposedStep<SerialArm<7, 6, double>>;
}  // namespace minorctl
CPP
"$cxx" -c "$work/second.cpp" -o "$work/second.o"
rc=0
"$check" "${arms_objects[@]}" "$work/second.o" >"$work/twice.txt" 2>&1 || rc=$?
[ $rc -eq 1 ] || fail "a second definition: exit $rc, expected 1: $(cat "$work/twice.txt")"
grep -q "ProposedStep<minorctl::SerialArm<7, 6, double> >::step is compiled in 2 object files" "$work/twice.txt" ||
  fail "the message does not name the step: $(cat "$work/twice.txt")"
grep -q "second.o" "$work/twice.txt" || fail "the message does not name the second object"
# Objects without any 7-joint step (the stand-in's source without its instantiation): nothing
# checked is not a pass.
sed '/^template struct/d' "$work/second.cpp" >"$work/none.cpp"
"$cxx" -c "$work/none.cpp" -o "$work/none.o"
rc=0
"$check" "$work/none.o" >"$work/none.txt" 2>&1 || rc=$?
[ $rc -eq 1 ] || fail "no step at all: exit $rc, expected 1: $(cat "$work/none.txt")"
grep -q "no 7-joint law step" "$work/none.txt" || fail "no step at all: $(cat "$work/none.txt")"
echo "check-instantiations passes on one definition and fails on two, and on none"
