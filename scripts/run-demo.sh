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
# The closing table: every figure in one style (its unit, 1-3 decimals).
/usr/bin/env python3 - "$out" <<'PY'
import json, re, sys
out = sys.argv[1]
load = lambda name: json.load(open(f"{out}/{name}"))
run, ate, ev, cov = load("run/summary.json"), load("map_ate.json"), load("map_eval.json"), load("coverage/coverage.json")
def find(j, key):  # The first value under `key`, however deep.
    if isinstance(j, dict):
        if key in j: return j[key]
        for v in j.values():
            r = find(v, key)
            if r is not None: return r
    return None
m = lambda v: "-" if v is None else f"{1e3 * v:.1f} mm"
s = lambda v: "-" if v is None else f"{v:.2f} s"
tags = next((l.split(":", 1)[1].strip() for l in open(f"{out}/survey_accuracy.txt") if l.startswith("tags")), "-")
validation = re.search(r"[A-Z]+: \d+ of \d+ checks failed", open(f"{out}/validate.txt").read())
rows = [
    ("map trajectory ATE vs truth", m(find(ate, "rmse_m"))),
    ("map walls precision / recall", f"{find(ev, 'precision'):.3f} / {find(ev, 'recall'):.3f}"),
    ("map free cells in obstacles / beyond", f"{find(ev, 'free_inside_obstacles')} / {find(ev, 'free_beyond_walls')}"),
    ("tag centres vs truth", tags),
    ("validation", validation.group(0) if validation else "-"),
    ("dual-tag start-up area", f"{100 * find(cov, 'covered_share'):.1f}% of the free space"),
    ("time to first fix", s(find(run, "time_to_first_fix_s"))),
    ("first-fix error vs truth", m(find(run, "first_fix_error_m"))),
    ("tracking ATE RMSE vs truth", m(find(run, "ate_rmse_m"))),
    ("confidently wrong", s(find(run, "confidently_wrong_s"))),
    ("tracking with error > 0.2 m", s(find(run, "tracking_error_above_0_2m_s"))),
    ("AMCL update, median", f"{find(run['update_ms'], 'median'):.2f} ms" if 'update_ms' in run else "-"),
]
print(f"\n{'figure':<38} value")
for name, value in rows:
    print(f"{name:<38} {value}")
PY
