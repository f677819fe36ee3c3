#!/usr/bin/env bash
# Browser test of report.html: builds a real run, opens its report in headless Chromium at
# #move=N, and checks the page's readouts (move number, area seen) against moves.csv and that
# no JavaScript error was caught. Also saves a screenshot (report.png) in the run directory.
#
# The page is driven through the DevTools protocol by scripts/browser-test.mjs (Node, no
# packages): it moves the slider, toggles every layer, reads the readouts and the candidate
# list, and collects console errors.
#
# Usage: scripts/browser-test.sh [VANTAGE_BINARY]   (default: cargo's release build)
# Environment: BROWSER_TEST_MOVE (default 20), BROWSER_TEST_SCENE (default basic),
#   BROWSER_TEST_MAX_MOVES (default 20), BROWSER_TEST_STRATEGY (default joint; with
#   whole-map the page must also draw the planned path and tour, at the last move with a plan
#   unless BROWSER_TEST_MOVE is given), BROWSER_TEST_SCREENSHOT (also save the screenshot
#   there, e.g. docs/figures/replay.png), BROWSER_TEST_WINDOW (default 1400x850),
#   BROWSER_TEST_REPORT (test this report.html instead of
#   a fresh run; checks only what needs no moves.csv), BROWSER_TEST_BENCH=1 (time seeking).
set -euo pipefail
cd "$(dirname "$0")/.."
TARGET="${CARGO_TARGET_DIR:-target}"
BIN="${1:-$TARGET/release/vantage}"
MOVE="${BROWSER_TEST_MOVE:-20}"
SCENE="${BROWSER_TEST_SCENE:-basic}"
MAX_MOVES="${BROWSER_TEST_MAX_MOVES:-20}"
STRATEGY="${BROWSER_TEST_STRATEGY:-joint}"

browser=""
for b in chromium chromium-browser google-chrome; do
  if command -v "$b" >/dev/null 2>&1; then browser="$b"; break; fi
done
if [ -z "$browser" ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "SKIP browser test: chromium is not installed and we are not root to install it" >&2
    exit 0
  fi
  echo "== installing chromium (apt-get)"
  if ! { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; }; then
    echo "error: cannot install chromium with apt-get (needed for the browser test)" >&2
    exit 1
  fi
  browser=chromium
fi

if ! command -v node >/dev/null 2>&1; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "SKIP browser test: node is not installed and we are not root to install it" >&2
    exit 0
  fi
  echo "== installing nodejs (apt-get)"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq nodejs >/dev/null \
    || { echo "error: cannot install nodejs with apt-get (needed for the browser test)" >&2; exit 1; }
fi

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$TARGET/browser-test"
shot="$TARGET/browser-test/report.png"
bench=false
window="${BROWSER_TEST_WINDOW:-1400x850}"
size="\"width\": ${window%x*}, \"height\": ${window#*x}"
if [ -n "${BROWSER_TEST_BENCH:-}" ]; then bench=true; fi

if [ -n "${BROWSER_TEST_REPORT:-}" ]; then
  report="$(cd "$(dirname "$BROWSER_TEST_REPORT")" && pwd)/$(basename "$BROWSER_TEST_REPORT")"
  opts="{\"move\": $MOVE, \"profile\": \"$work/profile\", \"screenshot\": \"$shot\", \"bench\": $bench, $size}"
else
  if [ ! -x "$BIN" ]; then
    echo "== building $BIN (set CARGO_TARGET_DIR to reuse a build)"
    cargo build --release --bin vantage
  fi
  run="$work/run"
  "$BIN" explore --scene "$SCENE" --strategy "$STRATEGY" --max-moves "$MAX_MOVES" --out "$run" >/dev/null
  report="$run/report.html"
  test -s "$report" || { echo "error: no report.html written" >&2; exit 1; }
  if [ "$STRATEGY" = whole-map ] && [ -z "${BROWSER_TEST_MOVE:-}" ]; then
    # The last move with a planned path (a turn on the spot has none).
    MOVE="$(node -e 'const m = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8")).moves;
      let k = -1; m.forEach((b, i) => { if (b.pl && b.pl.length) k = i; }); process.stdout.write(String(k))' "$run/replay.json")"
    [ "$MOVE" -ge 0 ] || { echo "error: no move of the whole-map run has a plan in replay.json" >&2; exit 1; }
  fi
  # Expected values from moves.csv.
  column() { awk -F, -v m="$MOVE" -v name="$1" 'NR==1{for(i=1;i<=NF;i++) if($i==name) c=i; next} $1==m{print $c}' "$run/moves.csv"; }
  area="$(column area_seen_pct)"; obstacles="$(column obstacles_seen_pct)"; score="$(column score)"
  [ -n "$area" ] || { echo "error: move $MOVE is not in moves.csv" >&2; exit 1; }
  # The plan layer of a planning strategy: the move's legs and tour as replay.json has them.
  plan=""
  if [ "$STRATEGY" = whole-map ]; then
    plan="$(node -e 'const r = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8")).moves[+process.argv[2]];
      process.stdout.write(JSON.stringify({legs: (r.pl || []).length, tour: (r.tr || []).length}))' "$run/replay.json" "$MOVE")"
    plan=", \"plan\": $plan"
  fi
  opts="{\"move\": $MOVE, \"expect\": {\"area\": \"$area\", \"obstacles\": \"$obstacles\", \"score\": $score$plan}, \"profile\": \"$work/profile\", \"screenshot\": \"$shot\", \"bench\": $bench, $size}"
fi

if node scripts/browser-test.mjs "$browser" "$report" "$opts"; then
  if [ -n "${BROWSER_TEST_SCREENSHOT:-}" ]; then
    mkdir -p "$(dirname "$BROWSER_TEST_SCREENSHOT")"
    cp "$shot" "$BROWSER_TEST_SCREENSHOT"
    echo "screenshot copied to $BROWSER_TEST_SCREENSHOT"
  fi
  echo "browser-test: 1 passed, 0 failed"
else
  echo "browser-test: 0 passed, 1 failed"
  exit 1
fi
