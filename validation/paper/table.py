"""Collects the paper-reproduction runs of regenerate.sh into a Markdown table (stdout).

Reads, for each scene and seed, summary.json (λ from C_xx and from the surface spectrum; on
the structured bottom also from the C_xx of the disks above the bumps),
the onset runs' summary.json (onset cycle, sampled from rest), shocks.csv (shock height and Mach numbers per phase), mach_profile.csv (disks
per layer: where the layer is) and onset.csv (the surface
modulation per sampling period, whose mean over the sampled periods gives the amplitude).
"""
import csv
import json
import statistics
import sys
from pathlib import Path

SCENES = [("huang-fig1", "flat, Γ = 4"), ("huang-fig2-flat", "flat, Γ = 3"), ("huang-fig2-structured", "structured, Γ = 3")]
PHASES = [1.36, 1.84, 2.00, 2.40]


def runs(root, scene):
    return sorted(p for p in Path(root).glob(f"{scene}-seed-*") if p.is_dir())


def shocks_at(run, phase_pi):
    rows = list(csv.DictReader(open(run / "shocks.csv")))
    row = min(rows, key=lambda r: abs(float(r["phase_pi"]) - phase_pi))
    height = float(row["shock_layer_d"]) if row["shock_layer_d"] else None
    return height, float(row["max_mach"]) if row["max_mach"] else None


def layer_extent(run, phase_pi):
    """Heights (d) below which 5 % and 95 % of the disks lie at the phase nearest `phase_pi`."""
    rows = list(csv.DictReader(open(run / "mach_profile.csv")))
    nearest = min({float(r["phase_pi"]) for r in rows}, key=lambda p: abs(p - phase_pi))
    layers = [(float(r["z_d"]), float(r["count"])) for r in rows if float(r["phase_pi"]) == nearest]
    total = sum(c for _, c in layers)
    def quantile(q):
        running = 0.0
        for z, c in layers:
            running += c
            if running >= q * total:
                return z
        return layers[-1][0]
    return quantile(0.05), quantile(0.95)


def onset_cycle(run, threshold):
    """stats::onset's rule on onset.csv for another threshold: the first period (not period 0)
    from which on every period's modulation exceeds `threshold`; None if the last does not."""
    rows = [(float(r["cycle"]), float(r["modulation_d"])) for r in csv.DictReader(open(run / "onset.csv"))]
    onset = None
    for k, (cycle, modulation) in enumerate(rows):
        if modulation <= threshold:
            onset = None
        elif onset is None and k > 0:
            onset = cycle
    return onset


def plateau(run, periods=5):
    """Mean modulation of the last `periods` sampling periods."""
    rows = [float(r["modulation_d"]) for r in csv.DictReader(open(run / "onset.csv"))]
    return statistics.mean(rows[-periods:])


def amplitude(run):
    rows = list(csv.DictReader(open(run / "onset.csv")))
    return statistics.mean(float(r["modulation_d"]) for r in rows)


def spread(values, digits=1):
    values = [v for v in values if v is not None]
    if not values:
        return "none"
    low, high, mean = min(values), max(values), statistics.mean(values)
    return f"{mean:.{digits}f} ({low:.{digits}f}–{high:.{digits}f})"


def main(root):
    print("| quantity | scene | paper | vibrobed: mean (range over seeds) | seeds |")
    print("| --- | --- | --- | --- | --- |")
    amplitudes = {}
    for scene, label in SCENES:
        found = runs(root, scene)
        if not found:
            continue
        summaries = [json.load(open(r / "summary.json")) for r in found]
        paper_lambda = "42 d" if "structured" in scene else "46 d"
        n = len(found)
        print(f"| λ from C_xx (d) | {label} | {paper_lambda} | {spread([s['wavelength_d'] for s in summaries])} | {n} |")
        print(f"| λ from the surface spectrum (d) | {label} | {paper_lambda} | {spread([s['wavelength_fft_d'] for s in summaries])} | {n} |")
        if "structured" in scene:
            above = [s.get("wavelength_above_d") for s in summaries]
            print(f"| λ from C_xx of the disks above the bumps (d) | {label} | {paper_lambda} | {spread(above)} | {n} |")
        onset_runs = sorted(Path(root).glob(f"{scene}-onset-seed-*/summary.json"))
        onsets = [json.load(open(p)) for p in onset_runs]
        if onsets:
            threshold = onsets[0]["onset_threshold_d"]
            print(f"| onset cycle (σ of surface height stays > {threshold} d; run from rest, no transient) | {label} | "
                  f"≈ 20 | {spread([o['onset_cycle'] for o in onsets], 0)} | {len(onsets)} |")
            onset_dirs = [p.parent for p in onset_runs]
            for other in (2.0, 3.0, 3.5):
                print(f"| onset cycle, threshold {other} d instead | {label} | ≈ 20 | "
                      f"{spread([onset_cycle(r, other) for r in onset_dirs], 0)} | {len(onsets)} |")
            for fraction in (0.5, 0.9):
                cycles = [onset_cycle(r, fraction * plateau(r)) for r in onset_dirs]
                print(f"| onset cycle, σ stays > {fraction:.0%} of its plateau (last 10 cycles) | {label} | ≈ 20 | "
                      f"{spread(cycles, 0)} | {len(onsets)} |")
        amplitudes[scene] = [amplitude(r) for r in found]
        print(f"| surface modulation σ (d) | {label} | – | {spread(amplitudes[scene], 2)} | {n} |")
        for phase in PHASES:
            heights, machs = zip(*(shocks_at(r, phase) for r in found))
            print(f"| shock height at {phase:.2f}π (d) | {label} | {paper_shock(scene, phase)} | {spread(heights)} | {n} |")
            print(f"| max Ma at {phase:.2f}π | {label} | {paper_mach(scene, phase)} | {spread(machs, 2)} | {n} |")
            low, high = zip(*(layer_extent(r, phase) for r in found))
            print(f"| layer at {phase:.2f}π: 5 % / 95 % of the disks below (d) | {label} | – | "
                  f"{spread(low)} / {spread(high)} | {n} |")
    flat, structured = amplitudes.get("huang-fig2-flat"), amplitudes.get("huang-fig2-structured")
    if flat and structured:
        ratio = statistics.mean(structured) / statistics.mean(flat)
        print(f"| amplitude ratio structured / flat (Γ = 3) | – | < 1 (\"smaller amplitude\") | {ratio:.2f} | {len(flat)} + {len(structured)} |")


def paper_shock(scene, phase):
    if scene != "huang-fig1":
        return "–"
    return {1.36: "Ma 0 → 3 from z = 10 to 17", 1.84: "Ma > 1 for 1 ≤ z ≤ 3", 2.00: "reached z = 6, stops", 2.40: "–"}[phase]


def paper_mach(scene, phase):
    if scene != "huang-fig1":
        return "–"
    return {1.36: "3", 1.84: "> 1", 2.00: "> 1", 2.40: "–"}[phase]


if __name__ == "__main__":
    main(sys.argv[1])
