#!/usr/bin/env bash
# The main job on the bundled example: simulate the factory world and print
# what was written. Usage: scripts/run-demo.sh [TWINTAG_BINARY] [OUT_DIR]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
twintag="${1:-$root/build/apps/twintag}"
out="${2:-$root/out/factory}"
"$twintag" simulate "$root/data/worlds/factory.yaml" --out "$out" --overwrite
