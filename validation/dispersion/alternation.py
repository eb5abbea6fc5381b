#!/usr/bin/env python3
"""Follows the period doubling of the bed's flight period by period, from a run's trajectory.xyz
written at chosen phases one drive cycle apart (`--set 'output.trajectory_phases=[0, 17, 25, 42]'`
in the paper's 2-cycle sampling of N_p = 50: 0π/2π and 1.36π/3.36π). For each pair of phase
indices (k, k + N_p/2) and each sampling period m, D_m = h_m(k + N_p/2) - h_m(k), with h the
disks' mean height above the plate: a bed that repeats every cycle has D_m near 0, a doubled
flight keeps the sign of D_m while it keeps its phase and changes it when the bed swaps its high
and low cycle. phases.py's D is |mean of D_m| at its largest over k, so flips average it away.
Prints, per pair, the mean D_m and mean |D_m| over the run and per block of BLOCK periods, and
the periods where D_m changes sign.
Usage: alternation.py TRAJECTORY.XYZ [BLOCK]"""
import re
import sys
from collections import defaultdict

D = 3.0e-4  # the paper's disk diameter, m


def frames(path):
    """(phase index, mean height of the disks above the plate in d) per frame."""
    with open(path) as f:
        while head := f.readline():
            n = int(head)
            comment = f.readline()
            phase = int(re.search(r"\bphase=(\d+)", comment).group(1))
            plate = float(re.search(r"\bplate_height=([-+0-9.eE]+)", comment).group(1))
            total = sum(float(f.readline().split()[2]) for _ in range(n))
            yield phase, (total / n - plate) / D


def main(path, block):
    heights = defaultdict(list)
    for phase, height in frames(path):
        heights[phase].append(height)
    phases = sorted(heights)
    half = len(phases) // 2
    for a, b in zip(phases[:half], phases[half:]):
        diff = [hb - ha for ha, hb in zip(heights[a], heights[b])]
        flips = [m for m in range(1, len(diff)) if (diff[m] > 0) != (diff[m - 1] > 0)]
        shown = flips if len(flips) <= 30 else f"{len(flips)} periods"
        print(f"phases {a} and {b}: mean height {sum(heights[a]) / len(diff):.2f} / "
              f"{sum(heights[b]) / len(diff):.2f} d; D_m over {len(diff)} periods: mean "
              f"{sum(diff) / len(diff):+.2f} d, mean |D_m| {sum(map(abs, diff)) / len(diff):.2f} d; "
              f"sign changes at {shown}")
        for start in range(0, len(diff), block):
            part = diff[start:start + block]
            print(f"  periods {start:3d}-{start + len(part) - 1:3d}: mean {sum(part) / len(part):+.2f}, "
                  f"min {min(part):+.2f}, max {max(part):+.2f}")


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 10)
