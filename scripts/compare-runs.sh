#!/usr/bin/env bash
# Compares moves.csv, summary.json and replay.json of every run in two directories written by
# scripts/reference-runs.sh; exits non-zero and names each file that differs.
# Usage: scripts/compare-runs.sh DIR_A DIR_B
set -uo pipefail
a="${1:?usage: scripts/compare-runs.sh DIR_A DIR_B}"
b="${2:?usage: scripts/compare-runs.sh DIR_A DIR_B}"
rc=0
for run in "$a"/*/; do
  name=$(basename "$run")
  for f in moves.csv summary.json replay.json; do
    if ! cmp -s "$a/$name/$f" "$b/$name/$f"; then echo "differs: $name/$f"; rc=1; fi
  done
done
[ "$rc" = 0 ] && echo "all identical"
exit "$rc"
