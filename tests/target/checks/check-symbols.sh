#!/usr/bin/env bash
# check-symbols.sh <nm> <what> <extended-regex> <image.elf>...
# Fails if any symbol (defined or referenced) of the images matches the regex.
set -uo pipefail
nm=$1 what=$2 regex=$3
shift 3
status=0
for image in "$@"; do
  if [ ! -f "$image" ]; then echo "CHECK FAILED: $image does not exist"; status=1; continue; fi
  hits=$("$nm" "$image" | awk '{print $NF}' | grep -E -- "$regex" | sort -u)
  if [ -n "$hits" ]; then
    echo "CHECK FAILED: $image contains $what:"
    echo "$hits" | sed 's/^/  /'
    status=1
  else
    echo "checked: no $what in $image"
  fi
done
exit $status
