#!/usr/bin/env python3
"""The first frame of a vibrobed trajectory.xyz as a LAMMPS data file (atom_style sphere) for
`read_data FILE add append` into in.fig1's box: the disks in vibrobed's order (LAMMPS's atom
ids are vibrobed's disk numbers), at rest. Usage: initial.py TRAJECTORY.xyz OUT.data"""
import sys

src, dst = sys.argv[1], sys.argv[2]
with open(src) as f:
    count = int(f.readline())
    comment = f.readline()
    if "Time=0 " not in comment:
        sys.exit(f"{src}: the first frame is not at t = 0: {comment[:200]}")
    rows = [f.readline().split() for _ in range(count)]
width = float(comment.split('Lattice="')[1].split()[0])
with open(dst, "w") as out:
    out.write(f"{count} disks at t = 0 from {src}\n\n{count} atoms\n1 atom types\n\n")
    # The box lines are required; `add append` keeps in.fig1's box.
    out.write(f"0 {width} xlo xhi\n-1 1 ylo yhi\n-1.5e-4 1.5e-4 zlo zhi\n\nAtoms # sphere\n\n")
    for k, row in enumerate(rows, start=1):
        # species x y z radius vx vy vz ...: every disk of the scene starts at rest.
        if any(float(v) != 0.0 for v in row[5:8]):
            sys.exit(f"{src}: disk {k} does not start at rest")
        # id type diameter density x y z (in.fig1 sets the mass afterwards)
        out.write(f"{k} 1 {2 * float(row[4])!r} 1 {row[1]} {row[2]} 0\n")
