"""Reads a run's trajectory back with ASE, OVITO and (for the LAMMPS dump) OVITO and MDAnalysis,
and checks it against the run's own files: every frame's time on the sampling grid, the frame
at snapshot.csv's time against snapshot.csv (positions to 1e-12 d, velocities and spins to
1e-12 relative), ids, radii, the periodic flags against scene.ron, and the dump against the XYZ.

Usage: python check_trajectory.py RUN_DIR   (exit 1 on any mismatch)
"""

import csv
import json
import re
import sys
import warnings
from pathlib import Path

import numpy as np

FAILURES = []


def check(ok, what):
    print(("ok    " if ok else "FAIL  ") + what)
    if not ok:
        FAILURES.append(what)


def scene_facts(run):
    """Diameter, periodic flags, transient and frame spacing from scene.ron and summary.json."""
    text = (run / "scene.ron").read_text()
    number = lambda key: float(re.search(key + r":\s*([-0-9.eE+]+)", text).group(1))
    d = number("diameter_m")
    periodic_x = "sides: Periodic" in text
    periodic_y = "bottom: Periodic" in text
    if "Sine(" in text:
        period = 1.0 / number("frequency_hz")
    else:
        period = number("period_s")
    transient = number("transient_cycles") * period
    spacing = period * number("period_cycles") / number("frames_per_period")
    return d, (periodic_x, periodic_y), transient, spacing


def snapshot(run):
    with open(run / "snapshot.csv") as f:
        rows = list(csv.DictReader(f))
    return rows


def main(run):
    run = Path(run)
    d, pbc, transient, spacing = scene_facts(run)
    summary = json.loads((run / "summary.json").read_text())
    frames_expected = summary["trajectory"]["frames"]
    snap = snapshot(run)
    n = len(snap)
    t_snap = float(snap[0]["time_s"])

    import ase.io

    atoms_list = ase.io.read(run / "trajectory.xyz", index=":")
    check(len(atoms_list) == frames_expected, f"ase: {len(atoms_list)} frames, summary.json says {frames_expected}")
    times = np.array([a.info["Time"] for a in atoms_list])
    k = np.array([a.info["frame"] for a in atoms_list])
    check(np.all(np.abs(times - (transient + k * spacing)) <= 1e-12 * np.maximum(1.0, times)),
          "ase: every Time is the end of the transient + frame · spacing")
    check(all(len(a) == n for a in atoms_list), f"ase: {n} disks in every frame")
    check(all(list(a.pbc) == [pbc[0], pbc[1], False] for a in atoms_list), f"ase: pbc = {pbc} + (False,)")
    check(all(np.array_equal(a.arrays["id"], np.arange(1, n + 1)) for a in atoms_list), "ase: ids 1..N in order")
    check(all(np.all(a.arrays["radius"] == d / 2) for a in atoms_list), "ase: every radius is d/2")
    check(all(np.all(a.positions[:, 2] == 0) for a in atoms_list), "ase: z = 0")
    at = [i for i, t in enumerate(times) if abs(t - t_snap) <= 1e-12 * t_snap]
    check(len(at) == 1, f"ase: one frame at snapshot.csv's time {t_snap}")
    if at:
        a = atoms_list[at[0]]
        plate = a.info["plate_height"]
        x = np.array([float(r["x_d"]) for r in snap]) * d
        z = (np.array([float(r["z_d"]) for r in snap]) + float(snap[0]["plate_z_d"])) * d
        v = np.array([[float(r["v_x_m_s"]), float(r["v_z_m_s"])] for r in snap])
        w = np.array([float(r["spin_rad_s"]) for r in snap])
        err = max(np.max(np.abs(a.positions[:, 0] - x)), np.max(np.abs(a.positions[:, 1] - z))) / d
        check(err <= 1e-12, f"ase: positions against snapshot.csv within {err:.2e} d (≤ 1e-12 d)")
        rel = lambda got, want: np.max(np.abs(got - want) / np.maximum(np.abs(want), 1e-300))
        check(np.array_equal(a.arrays["velo"][:, :2], v) or rel(a.arrays["velo"][:, :2], v) <= 1e-12,
              "ase: velocities equal snapshot.csv's")
        check(np.array_equal(a.arrays["omega"][:, 2], w) and np.all(a.arrays["omega"][:, :2] == 0),
              "ase: spins (omega z) equal snapshot.csv's, omega x = y = 0")
        check(abs(plate / d - float(snap[0]["plate_z_d"])) <= 1e-12, "ase: plate_height equals snapshot.csv's plate_z_d · d")
        check(np.allclose(a.info["Origin"], [0.0, 0.0 if pbc[1] else plate, 0.0], rtol=0, atol=0),
              "ase: Origin is the container's bottom-left corner at the plate's height")

    from ovito.io import import_file

    def close(got, want, scale):
        """Equal to 1e-12 of `scale` (OVITO's number parser may differ from Python's in the last bit)."""
        got = np.asarray(got, dtype=float)
        return got.shape == want.shape and np.max(np.abs(got - want), initial=0.0) <= 1e-12 * scale

    vscale = max(np.max(np.abs(a.arrays["velo"])) for a in atoms_list) or 1.0
    wscale = max(np.max(np.abs(a.arrays["omega"])) for a in atoms_list) or 1.0

    pipeline = import_file(str(run / "trajectory.xyz"))
    check(pipeline.source.num_frames == frames_expected, f"ovito xyz: {pipeline.source.num_frames} frames")
    for i in sorted({0, frames_expected - 1} | set(at)):
        data = pipeline.compute(i)
        a = atoms_list[i]
        p = data.particles
        check(close(p.positions, a.positions, d), f"ovito xyz frame {i}: positions equal ase's to 1e-12 d")
        check(close(p["Velocity"], a.arrays["velo"], vscale), f"ovito xyz frame {i}: velocities to 1e-12")
        check(close(p["Angular Velocity"], a.arrays["omega"], wscale), f"ovito xyz frame {i}: spins to 1e-12")
        check(np.array_equal(np.asarray(p["Particle Identifier"]), a.arrays["id"]), f"ovito xyz frame {i}: ids equal")
        # OVITO keeps radii in float32.
        check(np.allclose(np.asarray(p["Radius"]), d / 2, rtol=1e-7, atol=0), f"ovito xyz frame {i}: radii d/2 (float32)")
        check(data.attributes["Time"] == a.info["Time"], f"ovito xyz frame {i}: Time equal")
        check(tuple(data.cell.pbc) == (pbc[0], pbc[1], False), f"ovito xyz frame {i}: pbc {tuple(data.cell.pbc)}")
        check(np.array_equal(np.asarray(data.cell)[:, 3], a.info["Origin"]), f"ovito xyz frame {i}: cell origin")

    dump = run / "trajectory.lammpstrj"
    if dump.exists():
        pipeline = import_file(str(dump))
        check(pipeline.source.num_frames == frames_expected, f"ovito dump: {pipeline.source.num_frames} frames")
        for i in sorted({0, frames_expected - 1} | set(at)):
            data = pipeline.compute(i)
            a = atoms_list[i]
            p = data.particles
            order = np.argsort(np.asarray(p["Particle Identifier"]))
            check(close(np.asarray(p.positions)[order], a.positions, d), f"ovito dump frame {i}: positions equal the xyz's")
            check(close(np.asarray(p["Velocity"])[order], a.arrays["velo"], vscale), f"ovito dump frame {i}: velocities")
            check(close(np.asarray(p["Angular Velocity"])[order], a.arrays["omega"], wscale), f"ovito dump frame {i}: spins")
            check(data.attributes["Timestep"] == a.info["frame"], f"ovito dump frame {i}: TIMESTEP is the frame index")
            check(tuple(data.cell.pbc)[:2] == pbc, f"ovito dump frame {i}: periodic flags")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            import MDAnalysis as mda

            u = mda.Universe(str(dump), format="LAMMPSDUMP")
        check(len(u.trajectory) == frames_expected, f"mdanalysis: {len(u.trajectory)} frames")
        check(np.array_equal(u.atoms.ids, np.arange(1, n + 1)), "mdanalysis: ids 1..N")
        for i, ts in enumerate(u.trajectory):
            if i not in at:
                continue
            a = atoms_list[i]
            # MDAnalysis shifts coordinates to the box's lower corner and keeps float32.
            lo = np.array([0.0, 0.0 if pbc[1] else a.info["plate_height"], -d / 2])
            err = np.max(np.abs(ts.positions - (a.positions - lo))) / d
            check(err <= 1e-3, f"mdanalysis frame {i}: positions (float32, box-relative) within {err:.1e} d")
            check(ts.data["step"] == a.info["frame"], f"mdanalysis frame {i}: step is the frame index")

    print(f"trajectory: {'OK' if not FAILURES else 'FAILED'} ({frames_expected} frames, {n} disks, {len(FAILURES)} failures)")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
