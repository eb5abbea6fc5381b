//! The text of one trajectory frame: extended XYZ (OVITO, ASE) and LAMMPS `dump custom`
//! (OVITO, MDAnalysis). SI units; x horizontal, y vertical (gravity along −y), z = 0; every
//! number in the shortest text that reads back to the same f64 (ryu), so files are exact.

use crate::math::{Real, Vec2};
use crate::scene::model::{Bottom, Scene, Sides};
use std::io::Write;

/// What every frame of a run shares: the container, the disks' radius and the periodic sides.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// Inner width in m.
    pub width: Real,
    /// Height from the bottom to the lid in m.
    pub height: Real,
    /// Disk diameter in m (also the depth of the cell).
    pub diameter: Real,
    /// Periodic in x (sides) and in y (a bottomless box).
    pub periodic: [bool; 2],
}

impl Layout {
    /// The layout of `scene`.
    pub fn of(scene: &Scene) -> Layout {
        let d = scene.disks.diameter_m;
        Layout {
            width: scene.container.width_d * d,
            height: scene.container.height_d * d,
            diameter: d,
            periodic: [scene.container.sides == Sides::Periodic, scene.bottom == Bottom::Periodic],
        }
    }
}

/// One frame as copied out of the simulation.
#[derive(Debug, Clone, Default)]
pub struct FrameCopy {
    /// Frame index k from the end of the transient.
    pub index: u64,
    /// Simulated time in s.
    pub time: Real,
    /// Phase index within the sampling period and the phase in units of π.
    pub phase: (usize, f64),
    /// Plate height above its mean position (m) and its velocity (m/s).
    pub plate: (Real, Real),
    /// Disk centres, lab frame, in m.
    pub positions: Vec<Vec2>,
    /// Disk velocities in m/s.
    pub velocities: Vec<Vec2>,
    /// Disk spins in rad/s.
    pub spins: Vec<Real>,
}

/// The extended XYZ columns, in the order of every atom line.
pub const XYZ_PROPERTIES: &str = "species:S:1:pos:R:3:radius:R:1:velo:R:3:omega:R:3:id:I:1";

/// The LAMMPS dump's atom columns.
pub const LAMMPS_COLUMNS: &str = "id type x y z vx vy vz omegax omegay omegaz radius";

/// Appends numbers in their shortest exact text.
struct Numbers(ryu::Buffer);

impl Numbers {
    fn put(&mut self, out: &mut Vec<u8>, x: Real) {
        // Whole numbers (0 above all) without ".0": `0`, `2500`.
        if x == x.trunc() && x.abs() < 1e15 {
            let _ = write!(out, "{}", x as i64);
        } else {
            out.extend_from_slice(self.0.format(x).as_bytes());
        }
    }

    /// Appends `values` separated by single spaces.
    fn row(&mut self, out: &mut Vec<u8>, values: &[Real]) {
        for (k, &x) in values.iter().enumerate() {
            if k > 0 {
                out.push(b' ');
            }
            self.put(out, x);
        }
    }
}

fn flag(periodic: bool) -> char {
    if periodic { 'T' } else { 'F' }
}

/// Appends `frame` as one extended XYZ frame: the count, the comment line (Lattice = the
/// container, Origin = its bottom-left corner at the plate's height, pbc, Time, the frame,
/// phase and plate) and one line per disk.
pub fn xyz(out: &mut Vec<u8>, layout: &Layout, frame: &FrameCopy) {
    let mut n = Numbers(ryu::Buffer::new());
    let (plate_height, plate_velocity) = frame.plate;
    let origin_y = if layout.periodic[1] { 0.0 } else { plate_height };
    let _ = write!(out, "{}\nLattice=\"", frame.positions.len());
    n.row(out, &[layout.width, 0.0, 0.0, 0.0, layout.height, 0.0, 0.0, 0.0, layout.diameter]);
    out.extend_from_slice(b"\" Origin=\"0 ");
    n.put(out, origin_y);
    let _ = write!(out, " 0\" Properties={XYZ_PROPERTIES} Time=");
    n.put(out, frame.time);
    let [px, py] = layout.periodic;
    let _ = write!(out, " pbc=\"{} {} F\" frame={} phase={} phase_pi=", flag(px), flag(py), frame.index, frame.phase.0);
    n.put(out, frame.phase.1);
    out.extend_from_slice(b" plate_height=");
    n.put(out, plate_height);
    out.extend_from_slice(b" plate_velocity=");
    n.put(out, plate_velocity);
    out.extend_from_slice(b" units=\"SI: m s m/s rad/s\"\n");
    let radius = layout.diameter / 2.0;
    for (i, ((p, v), &w)) in frame.positions.iter().zip(&frame.velocities).zip(&frame.spins).enumerate() {
        out.extend_from_slice(b"X ");
        n.row(out, &[p.x, p.y, 0.0, radius, v.x, v.y, 0.0, 0.0, 0.0, w]);
        let _ = writeln!(out, " {}", i + 1);
    }
}

/// Appends `frame` as one LAMMPS `dump custom` snapshot: TIMESTEP is the frame index k (time
/// = end of the transient + k Δt; MDAnalysis reads no `ITEM: TIME` before it), the box is the
/// container at the plate's height, z spans one diameter.
pub fn lammps(out: &mut Vec<u8>, layout: &Layout, frame: &FrameCopy) {
    let mut n = Numbers(ryu::Buffer::new());
    let [px, py] = layout.periodic;
    let bounds = |periodic: bool| if periodic { "pp" } else { "ff" };
    let bottom = if py { 0.0 } else { frame.plate.0 };
    let _ = write!(
        out,
        "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS {} {} pp\n0 ",
        frame.index,
        frame.positions.len(),
        bounds(px),
        bounds(py)
    );
    n.put(out, layout.width);
    out.push(b'\n');
    n.row(out, &[bottom, bottom + layout.height]);
    let radius = layout.diameter / 2.0;
    out.push(b'\n');
    n.row(out, &[-radius, radius]);
    let _ = writeln!(out, "\nITEM: ATOMS {LAMMPS_COLUMNS}");
    for (i, ((p, v), &w)) in frame.positions.iter().zip(&frame.velocities).zip(&frame.spins).enumerate() {
        let _ = write!(out, "{} 1 ", i + 1);
        n.row(out, &[p.x, p.y, 0.0, v.x, v.y, 0.0, 0.0, 0.0, w, radius]);
        out.push(b'\n');
    }
}

/// An upper bound of the bytes of one frame of `n` disks in each format (xyz, lammps): every
/// number at most 24 characters.
pub fn frame_bytes_bound(n: f64) -> (f64, f64) {
    (400.0 + n * (2.0 + 6.0 * 25.0 + 10.0 + 12.0), 300.0 + n * (12.0 + 6.0 * 25.0 + 10.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame() -> (Layout, FrameCopy) {
        let layout = Layout { width: 0.06, height: 0.03, diameter: 3e-4, periodic: [true, false] };
        let frame = FrameCopy {
            index: 17,
            time: 1.034,
            phase: (17, 1.36),
            plate: (1.23e-4, -0.0456),
            positions: vec![Vec2::new(0.1 + 0.2, 1.5e-5)],
            velocities: vec![Vec2::new(-0.25, 0.0)],
            spins: vec![12.5],
        };
        (layout, frame)
    }

    #[test]
    fn xyz_frame_is_exact_and_complete() {
        let (layout, frame) = frame();
        let mut out = Vec::new();
        xyz(&mut out, &layout, &frame);
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "1");
        assert!(lines[1].starts_with("Lattice=\"0.06 0 0 0 0.03 0 0 0 0.0003\" Origin=\"0 0.000123 0\" Properties="));
        assert!(lines[1].contains(" Time=1.034 pbc=\"T F F\" frame=17 phase=17 phase_pi=1.36 plate_height=0.000123"));
        let columns: Vec<&str> = lines[2].split(' ').collect();
        assert_eq!(columns.len(), 12);
        // 0.1 + 0.2 is not 0.3: the text must carry every bit.
        assert_eq!(columns[1].parse::<f64>().unwrap(), 0.1 + 0.2);
        assert_eq!(&columns[2..], ["0.000015", "0", "0.00015", "-0.25", "0", "0", "0", "0", "12.5", "1"]);
        assert!(text.len() as f64 <= frame_bytes_bound(1.0).0);
    }

    #[test]
    fn lammps_snapshot_has_the_box_at_the_plate() {
        let (layout, frame) = frame();
        let mut out = Vec::new();
        lammps(&mut out, &layout, &frame);
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines[..6],
            ["ITEM: TIMESTEP", "17", "ITEM: NUMBER OF ATOMS", "1", "ITEM: BOX BOUNDS pp ff pp", "0 0.06"]
        );
        assert_eq!(lines[6], format!("0.000123 {}", ryu::Buffer::new().format(1.23e-4 + 0.03)));
        assert_eq!(lines[7], "-0.00015 0.00015");
        assert_eq!(lines[8], format!("ITEM: ATOMS {LAMMPS_COLUMNS}"));
        assert_eq!(lines[9].split(' ').count(), 12);
        assert!(text.len() as f64 <= frame_bytes_bound(1.0).1);
    }
}
