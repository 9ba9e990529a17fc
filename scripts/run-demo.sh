#!/usr/bin/env bash
# The main job on the bundled example, the whole commissioning-to-runtime
# pipeline on the simulated factory: simulate a recording, build the map
# (2D graph SLAM), survey the tags into a tag database, then replay the
# recording through the localizer (dual-tag start-up, AMCL tracking) on that
# map and database, scoring it against the simulator's ground truth moved
# into the map's frame, and writes the run's HTML report and video. Prints
# where everything is and the key figures.
# Usage: scripts/run-demo.sh [TWINTAG_BINARY] [OUT_DIR]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
twintag="${1:-$root/build/apps/twintag}"
out="${2:-$root/out/factory}"
mkdir -p "$out"
"$twintag" simulate "$root/data/worlds/factory.yaml" --out "$out/dataset" --overwrite
"$twintag" map "$out/dataset" --out "$out/map" --overwrite --quiet
"$twintag" survey "$out/dataset" --map "$out/map" --out "$out/tagdb.yaml" --quiet
"$twintag" validate --map "$out/map/map.yaml" --tagdb "$out/tagdb.yaml" --dataset "$out/dataset" \
  --json "$out/validate.json" --quiet | tee "$out/validate.txt"
"$twintag" coverage --map "$out/map/map.yaml" --tagdb "$out/tagdb.yaml" --dataset "$out/dataset" \
  --out "$out/coverage" | tee "$out/coverage.txt"
"$twintag" localize "$out/dataset" --map "$out/map/map.yaml" --tagdb "$out/tagdb.yaml" --out "$out/run" \
  --overwrite --align-truth --snapshots every:4 --quiet | tee "$out/localize.txt"
"$twintag" report "$out/run" --out "$out/report.html" --video "$out/run.mp4"
"$twintag" eval ate "$out/dataset/groundtruth.tum" "$out/map/trajectory.tum" --align se2 \
  --json "$out/map_ate.json" > "$out/map_ate.txt"
"$twintag" eval map "$out/map" --dataset "$out/dataset" --json "$out/map_eval.json" \
  --draw "$out/map_errors.png" > "$out/map_eval.txt"
python3 "$root/bench/survey-accuracy" "$out/tagdb.yaml" "$out/dataset" "$out/run" > "$out/survey_accuracy.txt"
figure() { grep -o "\"$1\": [^,}]*" "$out/run/summary.json" | head -1 | sed 's/.*: //'; }
echo
echo "demo outputs in $out:"
echo "  dataset/      the simulated recording and its truth"
echo "  map/          map.yaml + map.pgm (nav2), map.bt (OctoMap), trajectory.tum, map.png, odometry.yaml"
echo "  map_errors.png the map against the true map (map_eval.txt: precision, recall, free cells where no robot can be)"
echo "  tagdb.yaml    the surveyed tag database"
echo "  validate.json the QA checks of map and tag database (validate.txt: the table)"
echo "  coverage/     coverage.png + coverage.json: where a dual-tag start-up is possible"
echo "  run/          the localization run: poses.tum, diagnostics.csv, tag_fixes.csv, summary.json, snapshots/"
echo "  report.html   the run's report (open it in a browser); run.mp4: the particle cloud over the map"
printf '\n%-36s %s\n' "figure" "value"
printf '%-36s %s\n' "map trajectory ATE vs truth (m)" "$(grep -o '"rmse_m": [^,}]*' "$out/map_ate.json" | sed 's/.*: //')"
printf '%-36s %s\n' "map walls precision / recall" "$(grep -o '"precision": [^,}]*' "$out/map_eval.json" | sed 's/.*: //') / $(grep -o '"recall": [^,}]*' "$out/map_eval.json" | sed 's/.*: //')"
printf '%-36s %s\n' "map free cells in obstacles / beyond" "$(grep -o '"free_inside_obstacles": [^,}]*' "$out/map_eval.json" | sed 's/.*: //') / $(grep -o '"free_beyond_walls": [^,}]*' "$out/map_eval.json" | sed 's/.*: //')"
printf '%-36s %s\n' "tag centres vs truth" "$(grep '^tags' "$out/survey_accuracy.txt" | sed 's/^tags [0-9]*: //')"
printf '%-36s %s\n' "validation" "$(grep -o '^[A-Z]*: [0-9]* of [0-9]* checks failed' "$out/validate.txt")"
printf '%-36s %s\n' "dual-tag start-up area (share)" "$(grep -o '"covered_share": [^,}]*' "$out/coverage/coverage.json" | sed 's/.*: //')"
printf '%-36s %s\n' "time to first fix (s)" "$(figure time_to_first_fix_s)"
printf '%-36s %s\n' "first-fix error vs truth (m)" "$(figure first_fix_error_m)"
printf '%-36s %s\n' "tracking ATE RMSE vs truth (m)" "$(figure ate_rmse_m)"
printf '%-36s %s\n' "confidently wrong (s)" "$(figure confidently_wrong_s)"
printf '%-36s %s\n' "tracking with error > 0.2 m (s)" "$(figure tracking_error_above_0_2m_s)"
printf '%-36s %s\n' "AMCL update, median (ms)" "$(grep -o '"median": [^,}]*' "$out/run/summary.json" | head -1 | sed 's/.*: //')"
