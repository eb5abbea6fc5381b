"""Checks a run's VTK fields (fields.pvd, fields/phase_NN.vti or .vtr) against its fields.csv,
read back by ParaView.

Usage: pvbatch tests/readers/check_fields.py RUN_DIR

Opens RUN_DIR/fields.pvd with paraview.simple.OpenDataFile and checks: the timesteps are the
phase_pi of fields.csv; per phase, the data set's dimensions (cells + 1 points per axis) and
geometry (ImageData with the cell size, or RectilinearGrid with the exact cell edges where the
last column or kept layer is narrower, from scene.ron); its FieldData (phase, phase_pi, the plate
height and velocity of the scene's drive); and every cell array against fields.csv (empty fields
are NaN, values to 1e-12 relative, jammed 0/1, velocity_rel_plate = velocity − (0, v_p, 0) with
the v_p of the FieldData). Prints one line per check and `fields: OK (N phases, M cells)`; exits
1 on any mismatch, 2 on bad usage or unreadable files. Plain Python 3 with the modules ParaView
ships (numpy comes with python3-paraview).
"""

import csv
import math
import os
import re
import sys

import numpy
from paraview import servermanager
from paraview.simple import OpenDataFile
from paraview.vtk.util.numpy_support import vtk_to_numpy

CSV_HEADER = "phase,phase_pi,column,layer,count,nu,v_x_m_s,v_z_m_s,T_m2_s2,c_m_s,Ma,jammed,T_x_m2_s2,T_z_m2_s2"
RELATIVE = 1e-12
SHOWN = 5


def fail(message):
    print(f"check_fields: {message}", file=sys.stderr)
    sys.exit(2)


class Checks:
    """Collects the outcome of each named check over all phases, in the order first seen."""

    def __init__(self):
        self.order = []
        self.failures = {}
        self.notes = {}

    def check(self, name, ok, detail=""):
        if name not in self.failures:
            self.order.append(name)
            self.failures[name] = []
        if not ok:
            self.failures[name].append(detail)

    def note(self, name, text):
        self.notes[name] = text

    def report(self):
        bad = 0
        for name in self.order:
            failures = self.failures[name]
            note = self.notes.get(name, "")
            if failures:
                bad += 1
                shown = "; ".join(failures[:SHOWN]) + ("; ..." if len(failures) > SHOWN else "")
                print(f"{name}: MISMATCH ({len(failures)}) {shown}")
            else:
                print(f"{name}: ok{' (' + note + ')' if note else ''}")
        return bad == 0


def number(text, where):
    """A csv value: NaN for an empty field; a written nan or inf is a mismatch of its own."""
    if text == "":
        return math.nan
    value = float(text)
    if not math.isfinite(value):
        fail(f"{where}: {text!r} is not finite")
    return value


def read_csv(path):
    """The rows of fields.csv as (phase, column, layer) -> values, and the phase_pi per phase."""
    with open(path, newline="") as f:
        lines = csv.reader(f)
        header = ",".join(next(lines))
        if header != CSV_HEADER:
            fail(f"{path}: header {header!r}")
        rows = []
        for n, row in enumerate(lines, start=2):
            if len(row) != 14:
                fail(f"{path}:{n}: {len(row)} fields")
            where = f"{path}:{n}"
            rows.append((int(row[0]), int(row[2]), int(row[3])) + tuple(number(x, where) for x in row[4:]) + (row[1],))
    phases = 1 + max(r[0] for r in rows)
    columns = 1 + max(r[1] for r in rows)
    layers = 1 + max(r[2] for r in rows)
    if len(rows) != phases * columns * layers:
        fail(f"{path}: {len(rows)} rows for {phases} × {columns} × {layers} cells")
    # Per phase, arrays in VTK order (x fastest: column + columns · layer).
    table = numpy.full((phases, 10, columns * layers), math.nan)
    phase_pi = [None] * phases
    for phase, column, layer, *values, pi in rows:
        table[phase, :, column + columns * layer] = values
        phase_pi[phase] = float(pi)
    return table, phase_pi, columns, layers


def scene_number(text, pattern, what):
    match = re.search(pattern, text, re.S)
    if not match:
        fail(f"scene.ron: no {what}")
    return float(match.group(1))


NUM = r"([-+0-9.eE]+)"


def read_scene(path):
    """What the check needs from scene.ron: the box, the cells, the disk diameter, the drive."""
    with open(path) as f:
        text = f.read()
    scene = {
        "width_d": scene_number(text, r"container:\s*(?:Container)?\(\s*width_d:\s*" + NUM, "container width"),
        "height_d": scene_number(text, r"container:\s*(?:Container)?\(\s*width_d:\s*[^,]+,\s*height_d:\s*" + NUM,
                                 "container height"),
        "cell_w": scene_number(text, r"cell_width_d:\s*" + NUM, "cell_width_d"),
        "cell_h": scene_number(text, r"cell_height_d:\s*" + NUM, "cell_height_d"),
        "d": scene_number(text, r"diameter_m:\s*" + NUM, "diameter_m"),
        "g": scene_number(text, r"gravity_m_s2:\s*" + NUM, "gravity_m_s2"),
    }
    sine = re.search(r"drive:\s*Sine\(\s*frequency_hz:\s*" + NUM + r",\s*gamma:\s*" + NUM, text, re.S)
    scene["drive"] = (float(sine.group(1)), float(sine.group(2))) if sine else None
    return scene


def edges(n, size, span):
    """Cell edges as the grid has them: i · size, the last cell min(span − (n − 1) size, size)."""
    last = min(span - size * (n - 1), size)
    return [i * size for i in range(n)] + [(n - 1) * size + last], last == size


def same(a, b):
    """Where a and b differ beyond RELATIVE, or in being NaN."""
    a, b = numpy.asarray(a, dtype=float), numpy.asarray(b, dtype=float)
    nan = numpy.isnan(a) != numpy.isnan(b)
    known = ~(numpy.isnan(a) | numpy.isnan(b))
    far = numpy.zeros_like(nan)
    scale = numpy.maximum(numpy.abs(a[known]), numpy.abs(b[known]))
    far[known] = numpy.abs(a[known] - b[known]) > RELATIVE * scale
    return numpy.nonzero(nan | far)[0]


def equal(a, b):
    """a and b have the same length and agree to RELATIVE (NaN where the other is NaN)."""
    return len(a) == len(b) and len(same(a, b)) == 0


def main():
    if len(sys.argv) != 2:
        fail("usage: pvbatch check_fields.py RUN_DIR")
    run = sys.argv[1]
    table, csv_pi, columns, layers = read_csv(os.path.join(run, "fields.csv"))
    scene = read_scene(os.path.join(run, "scene.ron"))
    phases, cells = len(csv_pi), columns * layers
    checks = Checks()

    reader = OpenDataFile(os.path.join(run, "fields.pvd"))
    if reader is None:
        fail(f"ParaView cannot open {run}/fields.pvd")
    times = list(reader.TimestepValues)
    checks.check("timesteps = phase_pi of fields.csv", times == csv_pi, f"{times[:4]}… vs {csv_pi[:4]}…")
    checks.note("timesteps = phase_pi of fields.csv", f"{len(times)} timesteps")

    x_edges, full_x = edges(columns, scene["cell_w"], scene["width_d"])
    z_edges, full_z = edges(layers, scene["cell_h"], scene["height_d"])
    uniform = full_x and full_z
    kind = "vtkImageData" if uniform else "vtkRectilinearGrid"
    checks.note("geometry", f"{kind}, x edges 0…{x_edges[-1]} d, z edges 0…{z_edges[-1]} d")
    checks.note("dimensions", f"{columns + 1} × {layers + 1} × 1 points for {columns} × {layers} cells")
    if scene["drive"]:
        f, gamma = scene["drive"]
        omega = 2 * math.pi * f
        amplitude, peak = gamma * scene["g"] / omega ** 2, gamma * scene["g"] / omega
    else:
        amplitude, peak = 0.0, 0.0
    checks.note("plate", "Sine drive" if scene["drive"] else "Fixed drive")

    for phase, t in enumerate(times[:phases]):
        at = f"phase {phase}"
        reader.UpdatePipeline(t)
        # Fetch(reader) gathers through vtkAppendRectilinearGrid, which in ParaView 5.11 garbles
        # the coordinates and cell arrays of any RectilinearGrid (VTK's own files too); the
        # output of process 0 is all of it in pvbatch's serial run.
        data = servermanager.Fetch(reader, 0)
        checks.check("geometry", data.GetClassName() == kind, f"{at}: {data.GetClassName()}, expected {kind}")
        dims = tuple(data.GetDimensions())
        checks.check("dimensions", dims == (columns + 1, layers + 1, 1), f"{at}: {dims}")
        checks.check("cells", data.GetNumberOfCells() == cells, f"{at}: {data.GetNumberOfCells()} cells")
        if data.GetClassName() == "vtkImageData":
            spacing, origin = tuple(data.GetSpacing()), tuple(data.GetOrigin())
            checks.check("geometry", spacing == (scene["cell_w"], scene["cell_h"], 1.0), f"{at}: spacing {spacing}")
            checks.check("geometry", origin == (0.0, 0.0, 0.0), f"{at}: origin {origin}")
        elif data.GetClassName() == "vtkRectilinearGrid":
            x = vtk_to_numpy(data.GetXCoordinates())
            z = vtk_to_numpy(data.GetYCoordinates())
            y = vtk_to_numpy(data.GetZCoordinates())
            checks.check("geometry", equal(x, x_edges), f"{at}: x {x}")
            checks.check("geometry", equal(z, z_edges), f"{at}: z {z}")
            checks.check("geometry", list(y) == [0.0], f"{at}: y {y}")

        field = data.GetFieldData()
        value = lambda name: field.GetArray(name).GetValue(0) if field.GetArray(name) else math.nan
        checks.check("field data phase, phase_pi", value("phase") == phase and value("phase_pi") == t,
                     f"{at}: phase {value('phase')}, phase_pi {value('phase_pi')} at timestep {t}")
        plate_v, plate_z = value("plate_v_m_s"), value("plate_z_d")
        expected_v = peak * math.cos(math.pi * t)
        expected_z = amplitude * math.sin(math.pi * t) / scene["d"]
        # A phase that no frame reached (a run stopped early: no velocity anywhere) has v_p = 0.
        unsampled = plate_v == 0.0 and numpy.all(numpy.isnan(table[phase][2]))
        checks.check("plate", abs(plate_v - expected_v) <= 1e-9 * max(peak, 1e-300) or plate_v == expected_v
                     or unsampled, f"{at}: plate_v_m_s {plate_v}, the drive's {expected_v}")
        checks.check("plate", abs(plate_z - expected_z) <= 1e-9 * max(amplitude / scene["d"], 1e-300)
                     or plate_z == expected_z, f"{at}: plate_z_d {plate_z}, the drive's {expected_z}")

        cell_data = data.GetCellData()

        def array(name, components):
            a = cell_data.GetArray(name)
            if a is None:
                checks.check(f"array {name}", False, f"{at}: missing")
                return None
            values = vtk_to_numpy(a)
            shape = (cells, components) if components > 1 else (cells,)
            checks.check(f"array {name}", values.shape == shape, f"{at}: shape {values.shape}, expected {shape}")
            return values if values.shape == shape else None

        expected = table[phase]
        for name, row in [("count", 0), ("nu", 1), ("T_m2_s2", 4), ("c_m_s", 5), ("Ma", 6), ("T_x_m2_s2", 8),
                          ("T_z_m2_s2", 9)]:
            values = array(name, 1)
            if values is not None:
                wrong = same(values, expected[row])
                checks.check(f"array {name}", len(wrong) == 0,
                             f"{at}: {len(wrong)} cells differ, first {wrong[:1]}: {values[wrong[:1]]} vs {expected[row][wrong[:1]]}")
        jammed = array("jammed", 1)
        if jammed is not None:
            checks.check("array jammed", jammed.dtype == numpy.uint8, f"{at}: type {jammed.dtype}")
            checks.check("array jammed", len(same(jammed, expected[7])) == 0 and set(numpy.unique(jammed)) <= {0, 1},
                         f"{at}: differs from fields.csv")
        velocity = array("velocity_m_s", 3)
        relative = array("velocity_rel_plate_m_s", 3)
        if velocity is not None:
            for axis, row in [(0, 2), (1, 3)]:
                wrong = same(velocity[:, axis], expected[row])
                checks.check("array velocity_m_s", len(wrong) == 0, f"{at}: component {axis}, {len(wrong)} cells differ")
            checks.check("array velocity_m_s", not numpy.any(velocity[:, 2]), f"{at}: third component not 0")
        if velocity is not None and relative is not None:
            name = "array velocity_rel_plate_m_s"
            checks.check(name, len(same(relative[:, 0], velocity[:, 0])) == 0, f"{at}: x differs from velocity_m_s")
            checks.check(name, not numpy.any(relative[:, 2]), f"{at}: third component not 0")
            nan = numpy.isnan(velocity[:, 1])
            checks.check(name, numpy.array_equal(nan, numpy.isnan(relative[:, 1])), f"{at}: NaN z elsewhere")
            shift = velocity[~nan, 1] - relative[~nan, 1]
            scale = RELATIVE * numpy.maximum(numpy.abs(velocity[~nan, 1]), abs(plate_v)) + 1e-300
            off = numpy.nonzero(numpy.abs(shift - plate_v) > scale)[0]
            checks.check(name, len(off) == 0, f"{at}: v_z − rel_z = {shift[off[:1]]} ≠ plate_v_m_s {plate_v} in {len(off)} cells")
            checks.note(name, "x = velocity x, z = velocity z − plate_v_m_s in every cell")

    checks.check("phases", len(times) == phases, f"{len(times)} data sets, {phases} phases in fields.csv")
    if not checks.report():
        print("fields: MISMATCH")
        sys.exit(1)
    print(f"fields: OK ({phases} phases, {cells} cells)")


if __name__ == "__main__":
    main()
