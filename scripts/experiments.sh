#!/usr/bin/env bash
# Regenerates the paper's experiments shown in docs/measurements.md: runs
# `twintag experiment NAME --seeds K` for factory, trap, distance and
# multitag into OUT_DIR/NAME (datasets and runs included), then copies each
# results.md with its figures into docs/experiments/NAME/; then the same end
# to end (`--inputs pipeline`: each recording mapped and its tags surveyed
# first) into docs/experiments/NAME-end-to-end/. Run it after any change to
# the localizer, the map builder, the survey, the simulator or the experiments.
# Usage: scripts/experiments.sh [SEEDS=3] [OUT_DIR=out/experiments] [TWINTAG_BINARY]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
seeds="${1:-3}"
out="${2:-$root/out/experiments}"
twintag="${3:-$root/build/apps/twintag}"
mkdir -p "$out"
for inputs in truth pipeline; do
  for name in factory trap distance multitag; do
    run="$name"
    [ "$inputs" = truth ] || run="$name-end-to-end"
    status=0
    /usr/bin/time -f "$run: %e s, %M KB peak" "$twintag" experiment "$name" --seeds "$seeds" \
      --inputs "$inputs" --out "$out/$run" --overwrite --quiet || status=$?
    # Exit 1 = ran, but the paper's result did not hold: still publish it.
    [ "$status" -le 1 ] || exit "$status"
    docs="$root/docs/experiments/$run"
    rm -rf "$docs.tmp" && mkdir -p "$docs.tmp"
    cp "$out/$run/results.md" "$out/$run"/fig*.png "$out/$run"/fig*.svg "$docs.tmp/"
    rm -rf "$docs" && mv "$docs.tmp" "$docs"
  done
done
echo "figures and tables in $root/docs/experiments/"
