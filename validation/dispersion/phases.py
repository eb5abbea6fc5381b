#!/usr/bin/env python3
"""Classifies the points of the phase-diagram sweep (`vibrobed collect out/sweep-phase-diagram`)
into flat layer, f/2 surface waves and period doubling of the bed's flight, and prints the map
as a Markdown table (f down, Γ across).

- f/2 waves: the surface modulation exceeds the scene's onset threshold to the end of the run
  (summary `onset_cycle` not null; σ of the surface height over the columns > 2.5 d).
- Period doubling: the bed's mean height at phase k and one drive cycle later, k + N_p/2 of the
  2-cycle sampling period, differ: D = max_k |z(k) - z(k + N_p/2)| > D_MIN, with z(k) the
  count-weighted mean layer (cell centre, d above the plate) of fields.csv at phase k. A bed
  whose flight repeats every cycle has D near 0 (sampling noise), whatever its waves do, since
  the waves' f/2 alternation moves material sideways, not the mean height.
Usage: phases.py SWEEP_DIR"""
import csv
import sys
from collections import defaultdict
from pathlib import Path

D_MIN = 1.0  # d


def doubling(fields):
    """D (d) of a run's fields.csv, or None without disks."""
    weight, moment = defaultdict(float), defaultdict(float)
    with open(fields) as f:
        for row in csv.DictReader(f):
            n = float(row["count"])
            weight[int(row["phase"])] += n
            moment[int(row["phase"])] += n * (int(row["layer"]) + 0.5)
    phases = len(weight)
    if phases < 2 or phases % 2:
        return None
    z = [moment[k] / weight[k] if weight[k] else 0.0 for k in range(phases)]
    half = phases // 2
    return max(abs(z[k] - z[k + half]) for k in range(half))


def main(root):
    root = Path(root)
    cells = {}
    dirs = {row["point"]: row["dir"] for row in csv.DictReader(open(root / "points.csv"))}
    for row in csv.DictReader(open(root / "collected.csv")):
        f, gamma = float(row["drive.frequency_hz"]), float(row["drive.gamma"])
        if row["status"] != "completed":
            cells[(f, gamma)] = row["status"]
            continue
        d = doubling(root / dirs[row["point"]] / "fields.csv")
        waves = bool(row["onset_cycle"])
        kind = ("period doubling" + (" + waves" if waves else "")) if d is not None and d > D_MIN else (
            "f/2 waves" if waves else "flat")
        lam = f", λ {float(row['wavelength_d']):.0f} d" if waves and row["wavelength_d"] else ""
        cells[(f, gamma)] = f"{kind} (D {d:.2f}{lam})"
    fs = sorted({f for f, _ in cells})
    gammas = sorted({g for _, g in cells})
    print("| f (Hz) \\ Γ | " + " | ".join(f"{g:g}" for g in gammas) + " |")
    print("|---|" + "---|" * len(gammas))
    for f in fs:
        print(f"| {f:g} | " + " | ".join(cells.get((f, g), "–") for g in gammas) + " |")


if __name__ == "__main__":
    main(sys.argv[1])
