#!/usr/bin/env python3
"""Fits the paper's dispersion relation λ = sqrt(H) (λ0 + g_eff / f²) to a collected sweep
(`vibrobed collect out/sweep-dispersion-flat`): per depth and jointly, by least squares in
λ/sqrt(H) against 1/f², over the points whose surface waves set in (summary `onset_cycle`
not null). H in layers (disks / 200, the container's width in d), λ in d, f in Hz.
Usage: fit.py COLLECTED.csv"""
import csv
import math
import sys


def fit(points):
    """a, b and the rms residual of y = a + b x over (x, y) points."""
    n = len(points)
    sx = sum(x for x, _ in points)
    sy = sum(y for _, y in points)
    sxx = sum(x * x for x, _ in points)
    sxy = sum(x * y for x, y in points)
    b = (n * sxy - sx * sy) / (n * sxx - sx * sx)
    a = (sy - b * sx) / n
    return a, b, math.sqrt(sum((y - a - b * x) ** 2 for x, y in points) / n)


def main(path):
    by_depth = {}
    for row in csv.DictReader(open(path)):
        if row["status"] != "completed" or not row["onset_cycle"] or not row["wavelength_d"]:
            continue
        depth = int(row["disks.count"]) / 200
        f, lam = float(row["drive.frequency_hz"]), float(row["wavelength_d"])
        by_depth.setdefault(depth, []).append((f, lam))
    print("| fit | points | λ0 (d^½) | g_eff (d^½ Hz²) | rms of λ (d) | λ at the points: measured / fitted (d) |")
    print("|---|---|---|---|---|---|")
    every = [(h, f, lam) for h, pts in sorted(by_depth.items()) for f, lam in pts]
    fits = [(f"H = {h:g} layers", [(h, f, lam) for f, lam in pts]) for h, pts in sorted(by_depth.items())]
    for name, pts in fits + [("both depths, sqrt(H) scaling", every)]:
        a, b, _ = fit([(1 / f**2, lam / math.sqrt(h)) for h, f, lam in pts])
        fitted = [math.sqrt(h) * (a + b / f**2) for h, f, _ in pts]
        rms = math.sqrt(sum((lam - g) ** 2 for (_, _, lam), g in zip(pts, fitted)) / len(pts))
        pairs = ", ".join(f"{f:g} Hz, H {h:g}: {lam:.1f} / {g:.1f}" for (h, f, lam), g in zip(pts, fitted))
        print(f"| {name} | {len(pts)} | {a:.2f} | {b:.0f} | {rms:.2f} | {pairs} |")


if __name__ == "__main__":
    main(sys.argv[1])
