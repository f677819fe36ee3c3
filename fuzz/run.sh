#!/usr/bin/env bash
# Runs one fuzz target for SECONDS (default 540), niced, one worker, carrying on past crashes
# (each is saved under artifacts/TARGET/). New inputs go to corpus-work/TARGET; the kept corpus
# corpus/TARGET is read as seeds. Build directory: $FUZZ_TARGET_DIR, default fuzz/target.
# Usage: fuzz/run.sh TARGET [SECONDS]
set -euo pipefail
cd "$(dirname "$0")"
t="$1"; secs="${2:-540}"
mkdir -p "corpus-work/$t" "artifacts/$t"
dict=()
[ -f "dict/$t.dict" ] && dict=("-dict=dict/$t.dict")
case "$t" in
  ros_map|raw_image) max_len=8192 ;;
  *) max_len=2048 ;;
esac
exec nice -n 10 cargo +nightly fuzz run -O --target-dir "${FUZZ_TARGET_DIR:-target}" "$t" \
  "corpus-work/$t" "corpus/$t" -- \
  -max_total_time="$secs" -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 \
  -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 \
  -artifact_prefix="artifacts/$t/" "${dict[@]}"
