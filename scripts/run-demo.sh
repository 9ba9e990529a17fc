#!/usr/bin/env bash
# The main job on the bundled example: simulate the factory world, then start
# the localizer from the tags and track the whole recording, printing where
# everything is and the key figures. Until the tag survey lands (issue 4) the
# localizer uses the simulator's truth map and truth tag database.
# Usage: scripts/run-demo.sh [TWINTAG_BINARY] [OUT_DIR]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
twintag="${1:-$root/build/apps/twintag}"
out="${2:-$root/out/factory}"
mkdir -p "$out"
"$twintag" simulate "$root/data/worlds/factory.yaml" --out "$out/dataset" --overwrite
"$twintag" localize "$out/dataset" --map "$out/dataset/truth/map.yaml" --tagdb "$out/dataset/truth/tags.yaml" \
  --out "$out/run" --overwrite
echo "demo outputs: dataset $out/dataset, localization run $out/run (summary.json, poses.tum, diagnostics.csv)"
