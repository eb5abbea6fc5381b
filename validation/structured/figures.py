#!/usr/bin/env python3
"""The figures of validation/structured/README.md from the structured-bottom sweep, with the
numbers of summary.py: figures/wavelength.png (λ from the surface spectrum and from the C_xx of
the disks above the bumps, against Δh at period 20 d and against the period at Δh = 8 d, with the
multiples of the period a Bragg locking would pick) and figures/amplitude.png (σ of the surface
height, the same axes). Each seed a small marker, the mean a large one.
Needs matplotlib (`pip install matplotlib`). Usage: figures.py SWEEP_DIR"""
import statistics
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from summary import variants  # noqa: E402

HERE = Path(__file__).resolve().parent


def series(measured, key, pick, x_of):
    """(x, values) per variant that `pick` accepts, values over seeds (None dropped)."""
    return sorted((x_of(m), [v for v in m[key] if v is not None]) for m in measured.values() if pick(m))


def draw(ax, points, label, marker, color):
    for x, values in points:
        ax.plot([x] * len(values), values, marker, color=color, alpha=0.45, markersize=5)
    means = [(x, statistics.mean(v)) for x, v in points if v]
    ax.plot(*zip(*means), marker + "-", color=color, markersize=9, label=label)


def main(root):
    measured, _ = variants(root)
    by_height = lambda m: m["period_d"] in (None, 20)  # noqa: E731
    by_period = lambda m: m["height_d"] == 8  # noqa: E731
    (HERE / "figures").mkdir(exist_ok=True)

    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.5))
    draw(left, series(measured, "lambda_fft", by_height, lambda m: m["height_d"]), "λ, surface spectrum", "o", "C0")
    draw(left, series(measured, "lambda_above", lambda m: by_height(m) and m["period_d"], lambda m: m["height_d"]),
         "λ, C_xx above the bumps", "s", "C1")
    left.axhline(42, color="grey", ls=":", label="paper, Δh = 8 d: 42 d")
    left.axhline(46, color="grey", ls="--", label="paper, flat: 46 d")
    left.set(xlabel="bump height Δh (d), period 20 d", ylabel="λ (d)", title="λ against the height")
    left.legend(fontsize=8)
    draw(right, series(measured, "lambda_fft", by_period, lambda m: m["period_d"]), "λ, surface spectrum", "o", "C0")
    draw(right, series(measured, "lambda_above", by_period, lambda m: m["period_d"]), "λ, C_xx above the bumps",
         "s", "C1")
    periods = [5, 45]
    for n in range(1, 10):
        right.plot(periods, [n * p for p in periods], color="grey", lw=0.6, ls="--")
    right.set(xlim=(5, 45), ylim=(30, 95), xlabel="bottom period (d), Δh = 8 d", ylabel="λ (d)",
              title="λ against the period (dashed: λ = n × period)")
    right.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(HERE / "figures" / "wavelength.png", dpi=110)

    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.0), sharey=True)
    draw(left, series(measured, "sigma", by_height, lambda m: m["height_d"]), "σ of the surface height", "o", "C2")
    left.set(xlabel="bump height Δh (d), period 20 d", ylabel="σ (d)", title="amplitude against the height")
    draw(right, series(measured, "sigma", by_period, lambda m: m["period_d"]), "σ of the surface height", "o", "C2")
    right.set(xlabel="bottom period (d), Δh = 8 d", title="amplitude against the period")
    fig.tight_layout()
    fig.savefig(HERE / "figures" / "amplitude.png", dpi=110)
    print(f"wrote {HERE / 'figures'}/wavelength.png and amplitude.png")


if __name__ == "__main__":
    main(sys.argv[1])
