#!/usr/bin/env bash
# Twelve short runs that touch every strategy, the noisy robot, the vision sensor and the
# floor boundary; with scripts/compare-runs.sh they show that a refactor left every output
# byte for byte the same.
# Usage: scripts/reference-runs.sh VANTAGE_BINARY OUT_DIR   (about half a minute on 2 cores)
# The Explore-Bench run needs ../shared/data; it is skipped, with a message, when that is absent.
set -euo pipefail
v="${1:?usage: scripts/reference-runs.sh VANTAGE_BINARY OUT_DIR}"
o="${2:?usage: scripts/reference-runs.sh VANTAGE_BINARY OUT_DIR}"
mkdir -p "$o"
room=../shared/data/maps/explore_bench/room.yaml
run() { local name=$1; shift; "$v" explore "$@" --out "$o/$name" > /dev/null; }
run basic-joint --scene basic &
run hidden-frontier --scene hidden-room --strategy frontier &
wait
run complex-joint --scene complex --max-moves 150 &
run basic-rw --scene basic --strategy random-walk --max-moves 80 --seed 3 &
wait
run basic-noisy --scene basic --odometry-noise 0.02,0.017 --corner-noise 0.5,0.03 --max-moves 80 &
run basic-vision --scene basic --sensor vision --max-moves 40 &
wait
if [ -f "$room" ]; then
  run room-joint --scene "$room" --max-moves 120 &
else
  echo "skipped room-joint: $room is absent" >&2
fi
run gen3-nf --scene generated:3 --strategy nearest-frontier --max-moves 120 &
wait
run maze-corners --scene maze --strategy corners --r 2 --max-moves 30 &
run hidden-area --scene hidden-room --strategy area-view --max-moves 100 &
wait
run basic-whole-floor --scene basic --strategy whole-map --sensor corners+floor --max-moves 60 &
run gen3-whole --scene generated:3 --strategy whole-map --max-moves 60 &
wait
