#!/usr/bin/env bash
# Browser test of report.html: builds a real run, opens its report in headless Chromium at
# #move=N, and checks the page's readouts (move number, area seen) against moves.csv and that
# no JavaScript error was caught. Also saves a screenshot (report.png) in the run directory.
#
# Usage: scripts/browser-test.sh [VANTAGE_BINARY]   (default: cargo's release build)
set -euo pipefail
cd "$(dirname "$0")/.."
TARGET="${CARGO_TARGET_DIR:-target}"
BIN="${1:-$TARGET/release/vantage}"
MOVE="${BROWSER_TEST_MOVE:-20}"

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

if [ ! -x "$BIN" ]; then
  echo "== building $BIN (set CARGO_TARGET_DIR to reuse a build)"
  cargo build --release --bin vantage
fi

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
run="$work/run"
"$BIN" explore --max-moves 20 --out "$run" >/dev/null
test -s "$run/report.html" || { echo "error: no report.html written" >&2; exit 1; }

chrome() {
  timeout 90 "$browser" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --disable-dev-shm-usage --hide-scrollbars --user-data-dir="$work/profile" "$@" 2>>"$work/chrome.log"
}

url="file://$run/report.html#move=$MOVE"
chrome --dump-dom "$url" >"$work/dom.html" || { cat "$work/chrome.log" >&2; echo "error: chromium failed" >&2; exit 1; }
chrome --window-size=1400,850 --screenshot="$run/report.png" "$url" >/dev/null || true
mkdir -p "$TARGET/browser-test"
cp "$run/report.png" "$TARGET/browser-test/report.png" 2>/dev/null || true

# Expected values from moves.csv (column 'move' and 'area_seen_pct').
column() { awk -F, -v m="$MOVE" -v name="$1" 'NR==1{for(i=1;i<=NF;i++) if($i==name) c=i; next} $1==m{print $c}' "$run/moves.csv"; }
expected_area="$(column area_seen_pct)"
expected_obstacles="$(column obstacles_seen_pct)"
text() { sed -n "s/.*id=\"$1\"[^>]*>\([^<]*\)<.*/\1/p" "$work/dom.html" | head -n1; }
got_move="$(text move)"
got_area="$(text area)"
got_obstacles="$(text obstacles)"
got_errors="$(text errors)"
fail=0
check() { if [ "$2" = "$3" ]; then echo "ok   $1 = $2"; else echo "FAIL $1: got '$2', expected '$3'"; fail=1; fi; }
check "#move" "$got_move" "$MOVE"
check "#area" "$got_area" "$expected_area"
check "#obstacles" "$got_obstacles" "$expected_obstacles"
check "#errors" "$got_errors" "errors: 0"
grep -q 'data-ready="1"' "$work/dom.html" && echo "ok   page ready" || { echo "FAIL page did not finish its first frame"; fail=1; }
if [ "$fail" -ne 0 ]; then
  echo "--- dumped DOM (readouts)"; grep -o 'id="[a-z]*"[^>]*>[^<]*<' "$work/dom.html" | head -40
  echo "browser-test: 0 passed, 1 failed"
  exit 1
fi
echo "browser-test: 1 passed, 0 failed"
