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
import math
import os
import sys

from state_deviation import deviations_by_state, read_tum


def group(row):
    if row['state'] not in ('tracking', 'doubtful'):
        return None
    return row['state'] + ('/degraded' if row['degraded'] == '1' else '')


def main():
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    for run in sys.argv[1:]:
        run = run.rstrip('/')
        dataset = run[:-len('-run')] if run.endswith('-run') else run
        try:
            groups = deviations_by_state(run, read_tum(os.path.join(dataset, 'groundtruth.tum')), group)
        except (OSError, KeyError, ValueError, IndexError) as e:
            print(f'{run}: {e}', file=sys.stderr)
            return 1
        parts = []
        for key in sorted(groups):
            e = [d for d, _ in groups[key]]
            rms = math.sqrt(sum(x * x for x in e) / len(e))
            parts.append(f'{key} {len(e)} scans, ATE {rms:.4f} m, max {max(e):.4f} m')
        print(f'{os.path.basename(run)}: ' + '; '.join(parts))
    return 0


if __name__ == '__main__':
    sys.exit(main())
