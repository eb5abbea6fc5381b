"""Collects the runs of sensitivity.sh into Markdown tables (stdout), one per scene.

For each variant (directories <variant>-seed-<s>): λ from C_xx (on the structured bottom also
from the C_xx of the disks above the bumps) and from the surface spectrum,
the shock height (Ma crosses 1, column-mean profile) and the highest column-mean Ma at the
paper's phases, the surface modulation σ, and the run's soundness (deepest overlap, ledger
error, collapse episodes), as mean (range) over the seeds.
"""
import csv
import json
import statistics
import sys
from collections import defaultdict
from pathlib import Path

from table import layer_extent

PHASES = [1.36, 1.84, 2.00, 2.40]
SCENES = [("g4", "flat bottom, Γ = 4 (huang-fig1)", "46"), ("g3", "flat bottom, Γ = 3 (huang-fig2-flat)", "46"),
          ("s3", "structured bottom, Γ = 3 (huang-fig2-structured)", "42")]


def shock_row(run, phase_pi):
    rows = list(csv.DictReader(open(run / "shocks.csv")))
    row = min(rows, key=lambda r: abs(float(r["phase_pi"]) - phase_pi))
    number = lambda key: float(row[key]) if row[key] else None
    return number("shock_layer_d"), number("max_mach")


def modulation(run):
    values = [float(r["modulation_d"]) for r in csv.DictReader(open(run / "onset.csv"))]
    return statistics.mean(values) if values else None


def spread(values, digits=1):
    present = [v for v in values if v is not None]
    if not present:
        return "none"
    text = f"{statistics.mean(present):.{digits}f}"
    if len(present) > 1:
        text += f" ({min(present):.{digits}f}–{max(present):.{digits}f})"
    if len(present) < len(values):
        text += f" [{len(values) - len(present)} none]"
    return text


def variant_runs(root):
    """(variant, run directory) of every run: a sweep directory's points (points.csv, the
    `variant` column), or the older layout of directories <variant>-seed-<s>."""
    points = Path(root) / "points.csv"
    if points.exists():
        with open(points, newline="") as f:
            return [(row["variant"], Path(root) / row["dir"]) for row in csv.DictReader(f)]
    return [(run.name.rsplit("-seed-", 1)[0], run) for run in sorted(Path(root).glob("*-seed-*"))]


def main(root):
    groups = defaultdict(list)
    for variant, run in variant_runs(root):
        if all((run / name).exists() for name in ("summary.json", "shocks.csv", "onset.csv")):
            groups[variant].append(run)
    for prefix, title, paper_lambda in SCENES:
        names = [n for n in groups if n.startswith(prefix + "-")]
        if not names:
            continue
        names.sort(key=lambda n: (not n.endswith("-default"), n))
        print(f"### {title}\n")
        above = prefix == "s3"
        print("| variant | seeds | λ C_xx (d) | " + ("λ C_xx above the bumps (d) | " if above else "")
              + "λ spectrum (d) | " + " | ".join(f"shock {p:.2f}π (d)" for p in PHASES)
              + " | max Ma 1.36π | max Ma 2.00π | layer 1.36π (d) | σ surface (d) | overlap (d) | ledger | episodes | completed |")
        print("| --- " * (12 + above + len(PHASES)) + "|")
        print(f"| paper | – | {paper_lambda} | " + (f"{paper_lambda} | " if above else "") + f"{paper_lambda} | "
              + (" | ".join(["10 → 17", "1–3", "6", "–"]) if prefix == "g4" else " | ".join("–" * 4))
              + (" | 3 | > 1 | top ≈ 17? |" if prefix == "g4" else " | – | – | – |") + " – | – | – | – | – |")
        for name in names:
            runs = groups[name]
            summaries = [json.load(open(r / "summary.json")) for r in runs]
            shocks = {p: [shock_row(r, p) for r in runs] for p in PHASES}
            cells = [spread([s.get("wavelength_d") for s in summaries])]
            if above:
                cells.append(spread([s.get("wavelength_above_d") for s in summaries]))
            cells.append(spread([s.get("wavelength_fft_d") for s in summaries]))
            cells += [spread([h for h, _ in shocks[p]]) for p in PHASES]
            cells += [spread([m for _, m in shocks[1.36]], 2), spread([m for _, m in shocks[2.00]], 2)]
            extents = [layer_extent(r, 1.36) for r in runs]
            low, high = (statistics.mean(e[k] for e in extents) for k in (0, 1))
            cells.append(f"{low:.1f}–{high:.1f}")
            cells.append(spread([modulation(r) for r in runs], 2))
            cells.append(f"{max(s['max_overlap_d'] for s in summaries):.1e}")
            cells.append(f"{max(s['energy']['ledger_error_rel'] for s in summaries):.0e}")
            cells.append(str(sum(s["collapse"]["episodes"] for s in summaries)))
            done = sum(s["stopped"] == "completed" for s in summaries)
            stopped = sorted({s["stopped"].split(":")[0] for s in summaries if s["stopped"] != "completed"})
            cells.append(f"{done}" + (f" ({', '.join(stopped)})" if stopped else ""))
            print(f"| {name[len(prefix) + 1:]} | {len(runs)} | " + " | ".join(cells) + " |")
        print()


if __name__ == "__main__":
    main(sys.argv[1])
