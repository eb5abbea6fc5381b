#!/usr/bin/env python3
"""T_x and T_z through the sampling period from the fields.csv of one or more runs (seeds):
per phase, the count-weighted T_x and T_z of the bed and T_x / T_z of the bottom, middle and
top third of the disks (a layer goes to the third holding the middle of its count, from the
plate up: the rule of `vibrobed plot`'s Fig. 4, computed here independently from the CSV).
Prints a Markdown table, mean (min–max) over the runs, of every phase (or of `--phases`).
Usage: temperatures.py [--phases K,K,..] RUN_DIR..."""
import csv
import sys
from collections import defaultdict
from pathlib import Path

BANDS = 3


def read(run):
    """(phase_pi per phase, per phase {layer: [Σcount, Σcount·T_x, Σcount·T_z]})."""
    sums = defaultdict(lambda: defaultdict(lambda: [0.0, 0.0, 0.0]))
    phase_pi = {}
    with open(Path(run) / "fields.csv") as f:
        for row in csv.DictReader(f):
            if row["T_x_m2_s2"] == "":
                continue
            k, n = int(row["phase"]), float(row["count"])
            phase_pi[k] = float(row["phase_pi"])
            cell = sums[k][int(row["layer"])]
            cell[0] += n
            cell[1] += n * float(row["T_x_m2_s2"])
            cell[2] += n * float(row["T_z_m2_s2"])
    return phase_pi, sums


def measures(layers):
    """Bed T_x, T_z and the three thirds' T_x / T_z of one phase's layers."""
    total = sum(c[0] for c in layers.values())
    bed_x = sum(c[1] for c in layers.values()) / total
    bed_z = sum(c[2] for c in layers.values()) / total
    bands = [[0.0, 0.0] for _ in range(BANDS)]
    below = 0.0
    for layer in sorted(layers):
        n, sx, sz = layers[layer]
        if n <= 0:
            continue
        band = min(int(BANDS * (below + 0.5 * n) / total), BANDS - 1)
        bands[band][0] += sx
        bands[band][1] += sz
        below += n
    ratios = [x / z if z > 0 else float("nan") for x, z in bands]
    return [bed_x, bed_z, bed_x / bed_z] + ratios


def spread(values, digits):
    mean = sum(values) / len(values)
    if len(values) == 1:
        return f"{mean:.{digits}f}"
    return f"{mean:.{digits}f} ({min(values):.{digits}f}–{max(values):.{digits}f})"


def main(args):
    phases = None
    if args and args[0] == "--phases":
        phases = [int(k) for k in args[1].split(",")]
        args = args[2:]
    if not args:
        sys.exit(__doc__)
    runs = [read(run) for run in args]
    phase_pi = runs[0][0]
    print("| phase | T_x (mm²/s²) | T_z (mm²/s²) | T_x / T_z, bed | bottom third | middle third | top third |")
    print("|---|---|---|---|---|---|---|")
    for k in phases if phases is not None else sorted(phase_pi):
        rows = [measures(sums[k]) for _, sums in runs]
        cells = [spread([r[0] * 1e6 for r in rows], 0), spread([r[1] * 1e6 for r in rows], 0)]
        cells += [spread([r[j] for r in rows], 2) for j in range(2, 3 + BANDS)]
        print(f"| {phase_pi[k]:.2f}π | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
