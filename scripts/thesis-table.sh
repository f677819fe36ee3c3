#!/usr/bin/env bash
# Runs every view-improvement strategy on the thesis scenes and prints the README's table.
# Usage: scripts/thesis-table.sh [OUT_DIR]   (about a minute in release on 2 cores)
set -euo pipefail
out="${1:-runs/thesis-table}"
bin="${VANTAGE:-target/release/vantage}"
printf '| scene | strategy | moves | distance m | area %% | obstacles %% | collisions | ended | m to 90 / 95 / 99 %% area |\n|---|---|---|---|---|---|---|---|---|\n'
for scene in basic hidden-room complex; do
  for strategy in joint obstacle-view area-view similarity; do
    "$bin" explore --scene "$scene" --strategy "$strategy" --max-moves 400 --out "$out/$scene-$strategy" > /dev/null
    python3 - "$out/$scene-$strategy/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
d = s["distance_to_pct"]
f = lambda v: "–" if v is None else f"{v:.1f}"
print(f"| {s['scene']} | {s['strategy']} | {s['moves']} | {s['distance_m']:.1f} | {s['area_seen_pct']:.1f} | {s['obstacles_seen_pct']:.1f} | {s['collisions']} | {s['terminated']} | {f(d['90'])} / {f(d['95'])} / {f(d['99'])} |")
PY
  done
done
