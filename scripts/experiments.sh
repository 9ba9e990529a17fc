#!/usr/bin/env bash
# Regenerates the paper's experiments shown in docs/measurements.md: runs
# `twintag experiment NAME --seeds K` for factory, trap, distance and
# multitag into OUT_DIR/NAME (datasets and runs included), then copies each
# results.md with its figures into docs/experiments/NAME/. Run it after any
# change to the localizer, the simulator or the experiments.
# Usage: scripts/experiments.sh [SEEDS=3] [OUT_DIR=out/experiments] [TWINTAG_BINARY]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
seeds="${1:-3}"
out="${2:-$root/out/experiments}"
twintag="${3:-$root/build/apps/twintag}"
mkdir -p "$out"
for name in factory trap distance multitag; do
  status=0
  /usr/bin/time -f "$name: %e s, %M KB peak" "$twintag" experiment "$name" --seeds "$seeds" --out "$out/$name" \
    --overwrite --quiet || status=$?
  # Exit 1 = ran, but the paper's result did not hold: still publish it.
  [ "$status" -le 1 ] || exit "$status"
  docs="$root/docs/experiments/$name"
  rm -rf "$docs.tmp" && mkdir -p "$docs.tmp"
  cp "$out/$name/results.md" "$out/$name"/fig*.png "$out/$name"/fig*.svg "$docs.tmp/"
  rm -rf "$docs" && mv "$docs.tmp" "$docs"
done
echo "figures and tables in $root/docs/experiments/"
