#!/usr/bin/env python3
"""A localizer run's poses against a reference trajectory, by the state it claimed.

Usage: state_deviation.py RUN_DIR REFERENCE_TUM

RUN_DIR is a `twintag localize` run folder (poses.tum, diagnostics.csv); the
reference is another trajectory of the same scans (on the real logs: the map
builder's own, itself a few centimetres off, so a reference, not the truth).
Prints one line per state: scans, the share of the run, the distance from the
reference (mean, median, 95th percentile, share above 0.2 m) and the mean
position sigma the localizer gave.
"""
import bisect
import csv
import math
import os
import sys

MATCH_S = 1e-3  # A reference pose this near a scan's stamp is that scan's.


def read_tum(path):
    poses = {}
    with open(path) as f:
        for line in f:
            if line.startswith('#') or not line.strip():
                continue
            v = line.split()
            poses[round(float(v[0]), 4)] = (float(v[1]), float(v[2]))
    return poses


def deviations_by_state(run, reference, group):
    """{group(row): [(distance from the reference, diagnostics row)]} over the
    run's poses that have a reference pose; a row group() names None is left out."""
    poses = read_tum(os.path.join(run, 'poses.tum'))
    with open(os.path.join(run, 'diagnostics.csv')) as f:
        rows = {round(float(r['t']), 4): r for r in csv.DictReader(f)}
    times = sorted(reference)
    groups = {}
    for t, (x, y) in poses.items():
        i = bisect.bisect_left(times, t - MATCH_S)
        if t not in rows or i >= len(times) or abs(times[i] - t) > MATCH_S:
            continue
        name = group(rows[t])
        if name is None:
            continue
        rx, ry = reference[times[i]]
        groups.setdefault(name, []).append((math.hypot(x - rx, y - ry), rows[t]))
    return groups


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    by_state = deviations_by_state(sys.argv[1], read_tum(sys.argv[2]), lambda row: row['state'])
    total = sum(len(v) for v in by_state.values())
    for name in sorted(by_state):
        rows = by_state[name]
        d = sorted(e for e, _ in rows)
        print('%-9s %6d scans (%5.1f%%)  from the reference: mean %.3f, median %.3f, p95 %.3f m, above 0.2 m '
              '%4.1f%%; sigma mean %.3f m' % (
                  name, len(d), 100.0 * len(d) / total, sum(d) / len(d), d[len(d) // 2], d[int(0.95 * len(d))],
                  100.0 * sum(1 for e in d if e > 0.2) / len(d),
                  sum(float(r['sigma_major']) for _, r in rows) / len(rows)))


if __name__ == '__main__':
    main()
