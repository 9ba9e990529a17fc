#!/usr/bin/env python3
"""A simulated run's position error against its truth, by the state each scan claimed.

Usage: ate_by_state.py RUN_DIR [RUN_DIR ...]

RUN_DIR is a `twintag localize` run folder (poses.tum, diagnostics.csv) whose
dataset is RUN_DIR without its `-run` suffix (bench/worlds' layout), holding
groundtruth.tum. Prints, per run, one group per state (tracking, doubtful;
`/degraded` when the scan was flagged degraded): scans, the RMS and the
largest position error, in the map frame (no alignment: the localizer's
frame is the map's). Issue 17's "ATE while tracking" is the `tracking` group;
`tracking/degraded` is the stretch the odometry carries a direction.
"""
import bisect
import csv
import math
import os
import sys


def read_tum(path):
    times, xy = [], []
    with open(path) as f:
        for line in f:
            if line.startswith('#') or not line.strip():
                continue
            v = line.split()
            times.append(float(v[0]))
            xy.append((float(v[1]), float(v[2])))
    return times, xy


def errors_by_state(run):
    dataset = run[:-len('-run')] if run.endswith('-run') else run
    truth_t, truth_xy = read_tum(os.path.join(dataset, 'groundtruth.tum'))
    pose_t, pose_xy = read_tum(os.path.join(run, 'poses.tum'))
    poses = {round(t, 4): p for t, p in zip(pose_t, pose_xy)}
    groups = {}
    with open(os.path.join(run, 'diagnostics.csv')) as f:
        for row in csv.DictReader(f):
            if row['state'] not in ('tracking', 'doubtful'):
                continue
            t = float(row['t'])
            pose = poses.get(round(t, 4))
            i = bisect.bisect_left(truth_t, t - 1e-6)
            if pose is None or i >= len(truth_t) or abs(truth_t[i] - t) > 1e-3:
                continue
            error = math.hypot(pose[0] - truth_xy[i][0], pose[1] - truth_xy[i][1])
            key = row['state'] + ('/degraded' if row['degraded'] == '1' else '')
            groups.setdefault(key, []).append(error)
    return groups


def main():
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    for run in sys.argv[1:]:
        try:
            groups = errors_by_state(run.rstrip('/'))
        except (OSError, KeyError, ValueError, IndexError) as e:
            print(f'{run}: {e}', file=sys.stderr)
            return 1
        parts = []
        for key in sorted(groups):
            e = groups[key]
            rms = math.sqrt(sum(x * x for x in e) / len(e))
            parts.append(f'{key} {len(e)} scans, ATE {rms:.4f} m, max {max(e):.4f} m')
        print(f'{os.path.basename(run.rstrip("/"))}: ' + '; '.join(parts))
    return 0


if __name__ == '__main__':
    sys.exit(main())
