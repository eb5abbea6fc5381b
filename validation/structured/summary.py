#!/usr/bin/env python3
"""The table of validation/structured/README.md from the structured-bottom sweep
(`vibrobed sweep scenarios/sweeps/structured-bottom.ron`): per variant, over its seeds that completed, the mean
(range) of λ from C_xx, from the surface spectrum and from the C_xx of the disks above the
bumps, λ in bottom periods, and the surface amplitude: σ of the surface height over the columns
(onset.csv `modulation_d`), averaged over the sampling periods of the second half of the run.
Usage: summary.py SWEEP_DIR"""
import csv
import json
import statistics
import sys
from collections import defaultdict
from pathlib import Path

# The mean (range) [n none] format of the sensitivity tables.
sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "paper"))
from sensitivity import spread  # noqa: E402

PERIOD = {"p10": 10, "p20": 20, "p30": 30, "p40": 40}


def variants(root):
    """Per variant (in the sweep's order), its completed runs' λ C_xx, λ spectrum, λ above the
    bumps and σ surface (lists over seeds); and the lines saying which points were left out."""
    root = Path(root)
    runs, left_out = defaultdict(list), []
    for row in csv.DictReader(open(root / "points.csv")):
        run = root / row["dir"]
        if not (run / "summary.json").exists():
            left_out.append(f"{row['variant']} seed {row['seed']}: not run")
            continue
        stopped = json.load(open(run / "summary.json"))["stopped"]
        if stopped == "completed":
            runs[row["variant"]].append(run)
        else:
            left_out.append(f"{row['variant']} seed {row['seed']}: {stopped}")
    measured = {}
    for variant, dirs in runs.items():
        summaries = [json.load(open(d / "summary.json")) for d in dirs]
        sigma = []
        for d in dirs:
            rows = list(csv.DictReader(open(d / "onset.csv")))
            late = rows[len(rows) // 2:]
            sigma.append(statistics.mean(float(r["modulation_d"]) for r in late) if late else None)
        height, period = variant.split("-")
        measured[variant] = {
            "height_d": float(height[1:]),
            "period_d": PERIOD.get(period),
            "lambda_cxx": [s["wavelength_d"] for s in summaries],
            "lambda_fft": [s["wavelength_fft_d"] for s in summaries],
            "lambda_above": [s.get("wavelength_above_d") for s in summaries],
            "sigma": sigma,
        }
    return measured, left_out


def main(root):
    measured, left_out = variants(root)
    print("| variant | Δh (d) | period (d) | seeds | λ C_xx (d) | λ spectrum (d) | λ above the bumps (d) "
          "| λ above / period | σ surface (d) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for variant, m in measured.items():
        p, above = m["period_d"], m["lambda_above"]
        ratio = [a / p if a is not None and p else None for a in above]
        print(f"| {variant} | {m['height_d']:g} | {p or '–'} | {len(m['sigma'])} "
              f"| {spread(m['lambda_cxx'])} | {spread(m['lambda_fft'])} "
              f"| {spread(above) if p else '–'} | {spread(ratio, 2) if p else '–'} | {spread(m['sigma'], 2)} |")
    for line in left_out:
        print(f"\nLeft out: {line}")


if __name__ == "__main__":
    main(sys.argv[1])
