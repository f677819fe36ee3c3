#!/usr/bin/env bash
# Noise sweep of issue #8: corner-sensor noise × odometry noise, joint strategy, a few seeds;
# prints the Markdown table of docs/reliability.md (coverage, collisions, features, pose error).
# Usage: scripts/noise-sweep.sh [OUT_DIR]   env: SCENES="basic hidden-room" SEEDS="1 2 3" JOBS=2
#        PATH_RULE=certified|certified-or-seen (default: the explorer's own choice, which is
#        `certified` whenever it is told of noise — every cell but the noise-free one)
#        EXTRA_ARGS="..." (more `vantage explore` options for every run, e.g. --clearance-sigmas 3)
#
# Corner noise levels pair a range σ with a small bearing σ (about 0.17° per cm, so a corner at
# 3 m moves as much sideways as along the ray): 0 | 1 cm, 0.2° | 3 cm, 0.5° | 5 cm, 0.8°.
# Odometry noise: σ of a drive as a fraction of its length, and the same number in radians per
# radian turned: 0 | 1 % | 2 % | 5 %. The explorer is told its odometry model (see
# crates/explorer/src/exploration/pose_correction.rs).
set -euo pipefail
out="${1:-runs/noise-sweep}"
bin="${VANTAGE:-target/release/vantage}"
scenes="${SCENES:-basic hidden-room}"
seeds="${SEEDS:-1 2 3}"
jobs="${JOBS:-2}"
rule="${PATH_RULE:-}"
corner_levels="0,0 0.2,0.01 0.5,0.03 0.8,0.05"
odometry_levels="0,0 0.01,0.01 0.02,0.02 0.05,0.05"
mkdir -p "$out"
for scene in $scenes; do for c in $corner_levels; do for o in $odometry_levels; do for s in $seeds; do
  echo "$scene $c $o $s"
done; done; done; done | RULE="$rule" EXTRA="${EXTRA_ARGS:-}" xargs -P "$jobs" -L 1 sh -c '
  dir="$0/$2-c$3-o$4-s$5"
  [ -f "$dir/summary.json" ] || "$1" explore --scene "$2" --corner-noise "$3" --odometry-noise "$4" \
    --seed "$5" --max-moves 400 ${RULE:+--path-rule "$RULE"} $EXTRA --no-replay --out "$dir" > /dev/null' "$out" "$bin"
python3 - "$out" "$scenes" "$corner_levels" "$odometry_levels" "$seeds" <<'PY'
import json, sys, statistics
out, scenes, cl, ol, seeds = sys.argv[1], sys.argv[2].split(), sys.argv[3].split(), sys.argv[4].split(), sys.argv[5].split()
print("| scene | corner σ (range, bearing) | odometry σ | area % (min–max) | collisions | features (median) | final pose error m (max) |")
print("|---|---|---|---|---|---|---|")
for scene in scenes:
    for c in cl:
        for o in ol:
            runs = [json.load(open(f"{out}/{scene}-c{c}-o{o}-s{s}/summary.json")) for s in seeds]
            b, r = (float(v) for v in c.split(","))
            area = [x["area_seen_pct"] for x in runs]
            print(f"| {scene} | {r*100:.0f} cm, {b:.1f}° | {float(o.split(',')[0])*100:.0f} % "
                  f"| {statistics.mean(area):.1f} ({min(area):.1f}–{max(area):.1f}) "
                  f"| {sum(x['collisions'] for x in runs)} "
                  f"| {statistics.median(x['features'] for x in runs):.0f} "
                  f"| {max(x['final_pose_error_m'] for x in runs):.2f} |")
PY
