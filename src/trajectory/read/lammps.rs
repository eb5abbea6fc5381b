//! A streaming reader of LAMMPS `dump custom` text: ours (`trajectory.lammpstrj`) and real
//! LAMMPS dumps of a 2D run (y up) or of a 3D one whose disks move in x–z (z up). One snapshot
//! in memory at a time, its buffers reused; numbers as in the file, the caller converts units.

use super::header::number;
use super::lines::Lines;
use super::{TrajectoryError, TrajectoryFrame};
use crate::math::Vec2;
use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::Path;

/// Which LAMMPS axis is vertical: `y` (a 2D run, `dimension 2`) or `z` (a 3D run whose disks move in x–z).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum VerticalAxis {
    /// y is up: the disks move in x–y.
    Y,
    /// z is up: the disks move in x–z.
    Z,
}

/// How atom lines become disks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LammpsOptions {
    /// The vertical axis.
    pub vertical: VerticalAxis,
    /// q in I = q m r², to turn an `angmom` column into a spin (needs `mass` and `radius` columns).
    pub inertia_factor: f64,
}

/// What a snapshot says besides its atoms.
#[derive(Debug, Clone, PartialEq)]
pub struct LammpsStamp {
    /// `ITEM: TIMESTEP`.
    pub timestep: u64,
    /// `ITEM: TIME`, if the snapshot has one (in the dump's time unit).
    pub time: Option<f64>,
    /// `ITEM: UNITS`, if the snapshot has one.
    pub units: Option<String>,
    /// Whether the atoms had a spin column (omega or angmom); spins are 0 otherwise.
    pub spins: bool,
    /// Whether the atoms had a radius (or diameter) column; `frame.radii` is empty otherwise.
    pub radii: bool,
    /// Line number (from 1) of the snapshot's first line, for the caller's own error messages.
    pub line: u64,
}

/// Most atoms the count of a snapshot reserves room for (a hostile file may claim 10^18).
const MAX_RESERVE: u64 = 1 << 16;

/// Reads snapshots one after another from a LAMMPS `dump custom` stream.
pub struct LammpsReader<R> {
    lines: Lines<R>,
    options: LammpsOptions,
    /// Scratch for sorting a snapshot's atoms: (id, place in the file).
    order: Vec<(u64, usize)>,
}

impl LammpsReader<BufReader<File>> {
    /// Opens `path` for reading.
    pub fn open(path: &Path, options: LammpsOptions) -> Result<Self, TrajectoryError> {
        let file = path.display().to_string();
        match File::open(path) {
            Ok(f) => Ok(LammpsReader::new(BufReader::with_capacity(1 << 16, f), &file, options)),
            Err(e) => Err(TrajectoryError::Io { file, message: e.to_string() }),
        }
    }
}

impl<R: BufRead> LammpsReader<R> {
    /// Reads from `input`, naming it `file` in errors.
    pub fn new(input: R, file: &str, options: LammpsOptions) -> Self {
        LammpsReader { lines: Lines::new(input, file), options, order: Vec::new() }
    }

    /// Reads the next snapshot into `frame` (buffers reused): Some(stamp), or None at the end of
    /// the file (which must fall between snapshots).
    pub fn next_frame(&mut self, frame: &mut TrajectoryFrame) -> Result<Option<LammpsStamp>, TrajectoryError> {
        if !self.lines.read()? {
            return Ok(None);
        }
        let line = self.lines.number();
        let mut units = None;
        if item_words(&self.lines.text, "UNITS").is_some() {
            units = Some(self.value("UNITS", one_word)?);
            self.advance("`ITEM: TIMESTEP`")?;
        }
        let mut time = None;
        if item_words(&self.lines.text, "TIME").is_some() {
            time = Some(self.value("TIME", number)?);
            self.advance("`ITEM: TIMESTEP`")?;
        }
        self.item("TIMESTEP", |_| Ok(()))?;
        let timestep = self.value("TIMESTEP", whole)?;
        self.next_item("NUMBER OF ATOMS", |_| Ok(()))?;
        let count = self.value("NUMBER OF ATOMS", whole)?;
        // The vertical axis: 1 (y) or 2 (z).
        let up = match self.options.vertical {
            VerticalAxis::Y => 1,
            VerticalAxis::Z => 2,
        };
        let periodic = self.next_item("BOX BOUNDS", |flags| boundaries(flags, up))?;
        let mut bounds = [(0.0, 0.0); 3];
        for b in &mut bounds {
            *b = self.value("BOX BOUNDS", bounds_line)?;
        }
        let vertical = self.options.vertical;
        let columns = self.next_item("ATOMS", |names| Columns::find(names, vertical))?;

        let ((xlo, xhi), (ylo, yhi)) = (bounds[0], bounds[up]);
        frame.frame = timestep;
        frame.time = time.unwrap_or(0.0);
        (frame.phase, frame.phase_pi, frame.plate_height, frame.plate_velocity) = (0, 0.0, 0.0, 0.0);
        (frame.width, frame.height, frame.origin_y) = (xhi - xlo, yhi - ylo, ylo);
        frame.periodic = periodic;
        frame.clear_disks();
        let reserve = count.min(MAX_RESERVE) as usize;
        frame.positions.reserve(reserve);
        frame.velocities.reserve(reserve);
        frame.spins.reserve(reserve);
        frame.ids.reserve(reserve);
        if columns.radius.is_some() {
            frame.radii.reserve(reserve);
        }
        let boxes = [bounds[0], bounds[up]];
        for k in 0..count {
            if !self.lines.read()? {
                return Err(self.lines.error(format!("the file ends after {k} of the snapshot's {count} atoms")));
            }
            let atom = columns.atom(&self.lines.text, k + 1, boxes, self.options.inertia_factor, frame);
            atom.map_err(|e| self.lines.error(e))?;
        }
        self.sort_by_id(frame).map_err(|e| self.lines.error(e))?;
        let (spins, radii) = (columns.spin != Spin::Zero, columns.radius.is_some());
        Ok(Some(LammpsStamp { timestep, time, units, spins, radii, line }))
    }

    /// Reads the next line of the snapshot, which must exist (`what` is what the file ends before).
    fn advance(&mut self, what: &str) -> Result<(), TrajectoryError> {
        if self.lines.read()? { Ok(()) } else { Err(self.lines.error(format!("the file ends before {what}"))) }
    }

    /// Checks that the current line is `ITEM: {name}` and gives the words after the name to `parse`.
    fn item<T>(&self, name: &str, parse: impl FnOnce(&str) -> Result<T, String>) -> Result<T, TrajectoryError> {
        let text = &self.lines.text;
        let words = item_words(text, name)
            .ok_or_else(|| self.lines.error(format!("expected `ITEM: {name}`, found `{text}`")))?;
        parse(words).map_err(|e| self.lines.error(e))
    }

    /// [`Self::item`] on the next line.
    fn next_item<T>(
        &mut self,
        name: &str,
        parse: impl FnOnce(&str) -> Result<T, String>,
    ) -> Result<T, TrajectoryError> {
        self.advance(&format!("`ITEM: {name}`"))?;
        self.item(name, parse)
    }

    /// Reads the next line, a value of `ITEM: {name}`, with `parse` (given it trimmed).
    fn value<T>(&mut self, name: &str, parse: impl FnOnce(&str) -> Result<T, String>) -> Result<T, TrajectoryError> {
        if !self.lines.read()? {
            return Err(self.lines.error(format!("the file ends inside `ITEM: {name}`")));
        }
        parse(self.lines.text.trim()).map_err(|e| self.lines.error(format!("ITEM: {name}: {e}")))
    }

    /// Puts the atoms of `frame` in ascending id order (nothing to do if they already are).
    fn sort_by_id(&mut self, frame: &mut TrajectoryFrame) -> Result<(), String> {
        if frame.ids.is_sorted_by(|a, b| a < b) {
            return Ok(());
        }
        let order = &mut self.order;
        order.clear();
        order.extend(frame.ids.iter().copied().zip(0..));
        order.sort_unstable();
        if let Some(w) = order.windows(2).find(|w| w[0].0 == w[1].0) {
            return Err(format!("atom lines {} and {} have the same id {}", w[0].1 + 1, w[1].1 + 1, w[0].0));
        }
        // Place j takes the atom at order[j].1: follow each cycle of the permutation by swaps,
        // marking the places done with usize::MAX.
        for start in 0..order.len() {
            let mut j = start;
            loop {
                let k = std::mem::replace(&mut order[j].1, usize::MAX);
                if k == usize::MAX || k == start {
                    break;
                }
                frame.positions.swap(j, k);
                frame.velocities.swap(j, k);
                frame.spins.swap(j, k);
                frame.ids.swap(j, k);
                if !frame.radii.is_empty() {
                    frame.radii.swap(j, k);
                }
                j = k;
            }
        }
        Ok(())
    }
}

/// The words after `ITEM: {name}` if `text` is that item.
fn item_words<'a>(text: &'a str, name: &str) -> Option<&'a str> {
    let rest = text.trim().strip_prefix("ITEM:")?.trim_start().strip_prefix(name)?;
    (rest.is_empty() || rest.starts_with(|c: char| c.is_ascii_whitespace())).then_some(rest.trim_start())
}

/// A value that is one word.
fn one_word(text: &str) -> Result<String, String> {
    match text.split_ascii_whitespace().count() {
        1 => Ok(text.to_string()),
        _ => Err(format!("expected one word, found `{text}`")),
    }
}

/// A whole number.
fn whole(text: &str) -> Result<u64, String> {
    text.parse().map_err(|_| format!("expected a whole number, found `{text}`"))
}

/// The periodic sides [x, vertical] from the flags of `ITEM: BOX BOUNDS` (none: not periodic).
fn boundaries(flags: &str, up: usize) -> Result<[bool; 2], String> {
    let words: Vec<&str> = flags.split_ascii_whitespace().collect();
    if words.iter().any(|w| matches!(*w, "xy" | "xz" | "yz" | "abc" | "origin")) {
        return Err(format!("a triclinic box (`{flags}`) is not supported: only orthogonal ones"));
    }
    let flag = |w: &&str| w.len() == 2 && w.bytes().all(|b| b"pfsm".contains(&b));
    match words[..] {
        [] => Ok([false; 2]),
        [_, _, _] if words.iter().all(flag) => Ok([words[0] == "pp", words[up] == "pp"]),
        _ => Err(format!("expected three boundary flags like `pp ff pp`, or none, found `{flags}`")),
    }
}

/// A line `lo hi` of the box.
fn bounds_line(text: &str) -> Result<(f64, f64), String> {
    let mut words = text.split_ascii_whitespace();
    let (Some(lo), Some(hi), None) = (words.next(), words.next(), words.next()) else {
        return Err(format!("expected `lo hi`, found `{text}`"));
    };
    let (lo_value, hi_value) = (number(lo)?, number(hi)?);
    if lo_value >= hi_value {
        return Err(format!("lo {lo} is not below hi {hi}"));
    }
    if !(hi_value - lo_value).is_finite() {
        return Err(format!("the box from {lo} to {hi} is too large"));
    }
    Ok((lo_value, hi_value))
}

/// What a spin is made of.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Spin {
    /// No spin column: 0.
    Zero,
    /// An angular velocity.
    Omega,
    /// An angular momentum, divided by q m r².
    Angmom,
}

// Places of an atom line's numbers in `fields` (`UNUSED`: a column not read).
const ID: u8 = 0;
const X: u8 = 1;
const VERTICAL: u8 = 2;
const VX: u8 = 3;
const V_VERTICAL: u8 = 4;
const SPIN: u8 = 5;
const MASS: u8 = 6;
const RADIUS: u8 = 7;
const UNUSED: u8 = u8::MAX;

/// Where an atom line's numbers are, from the names of `ITEM: ATOMS`.
struct Columns {
    /// For each column, its place in the fields read (`UNUSED` if none).
    places: Vec<u8>,
    /// Whether x and the vertical coordinate are scaled (`xs`, `xsu`): lo + s (hi − lo).
    scaled: [bool; 2],
    /// The spin column's kind.
    spin: Spin,
    /// The spin column's sign (−1 for a y component when z is up).
    sign: f64,
    /// The factor from the radius column to the radius: 1 (`radius`) or ½ (`diameter`).
    radius: Option<f64>,
}

impl Columns {
    /// The columns of `names`, the words of `ITEM: ATOMS`.
    fn find(names: &str, vertical: VerticalAxis) -> Result<Columns, String> {
        let names: Vec<&str> = names.split_ascii_whitespace().collect();
        let (axis, coordinate, velocity, omega, angmom, sign) = match vertical {
            VerticalAxis::Y => ("y", ["y", "yu", "ys", "ysu"], "vy", "omegaz", "angmomz", 1.0),
            // With z up, vibrobed's spin is about x̂ × ẑ = −ŷ: it is −ω_y (and −L_y / I).
            VerticalAxis::Z => ("z", ["z", "zu", "zs", "zsu"], "vz", "omegay", "angmomy", -1.0),
        };
        let at = |name: &str| names.iter().position(|&n| n == name);
        // The column of the first of `candidates` in the line, and which candidate it is.
        let first = |candidates: &[&str]| candidates.iter().enumerate().find_map(|(c, &n)| Some((at(n)?, c)));
        let missing = |name: &str, why: &str| format!("ITEM: ATOMS has no `{name}` column{why}");
        let id = at("id").ok_or_else(|| missing("id", ""))?;
        let (x, x_kind) = first(&["x", "xu", "xs", "xsu"]).ok_or_else(|| missing("x", " (nor `xu`, `xs`, `xsu`)"))?;
        let (v, v_kind) = first(&coordinate).ok_or_else(|| {
            missing(axis, &format!(" (nor `{axis}u`, `{axis}s`, `{axis}su`; needed with --vertical {axis})"))
        })?;
        let vx = at("vx").ok_or_else(|| missing("vx", ""))?;
        let vv = at(velocity).ok_or_else(|| missing(velocity, &format!(" (needed with --vertical {axis})")))?;
        let radius = first(&["radius", "diameter"]);
        let mut places = vec![UNUSED; names.len()];
        for (place, column) in [(ID, id), (X, x), (VERTICAL, v), (VX, vx), (V_VERTICAL, vv)] {
            places[column] = place;
        }
        if let Some((column, _)) = radius {
            places[column] = RADIUS;
        }
        let spin = if let Some(column) = at(omega) {
            places[column] = SPIN;
            Spin::Omega
        } else if let Some(column) = at(angmom) {
            let why = "(needed to turn it into a spin)";
            let mass = at("mass").ok_or_else(|| format!("ITEM: ATOMS has `{angmom}` but no `mass` column {why}"))?;
            if radius.is_none() {
                return Err(format!("ITEM: ATOMS has `{angmom}` but no `radius` or `diameter` column {why}"));
            }
            places[column] = SPIN;
            places[mass] = MASS;
            Spin::Angmom
        } else {
            Spin::Zero
        };
        let radius = radius.map(|(_, kind)| if kind == 0 { 1.0 } else { 0.5 });
        Ok(Columns { places, scaled: [x_kind >= 2, v_kind >= 2], spin, sign, radius })
    }

    /// Appends atom `k` (from 1), the line `text`, to `frame`; `boxes` are (lo, hi) of x and the
    /// vertical axis, `q` the inertia factor.
    fn atom(
        &self,
        text: &str,
        k: u64,
        boxes: [(f64, f64); 2],
        q: f64,
        frame: &mut TrajectoryFrame,
    ) -> Result<(), String> {
        let mut fields = [""; RADIUS as usize + 1];
        let mut found = 0;
        for (c, token) in text.split_ascii_whitespace().enumerate() {
            found = c + 1;
            if let Some(&place) = self.places.get(c)
                && place != UNUSED
            {
                fields[usize::from(place)] = token;
            }
        }
        if found != self.places.len() {
            return Err(format!("expected {} columns, found {found}", self.places.len()));
        }
        let value = |place: u8| number(fields[usize::from(place)]).map_err(|e| format!("atom line {k}: {e}"));
        let coordinate = |place: u8, axis: usize| {
            let s = value(place)?;
            let (lo, hi) = boxes[axis];
            let x = if self.scaled[axis] { lo + s * (hi - lo) } else { s };
            if x.is_finite() {
                Ok(x)
            } else {
                Err(format!(
                    "atom line {k}: the scaled coordinate {} is far outside the box",
                    fields[usize::from(place)]
                ))
            }
        };
        let id = fields[usize::from(ID)];
        let id = id.parse().map_err(|_| format!("atom line {k}: bad id `{id}`"))?;
        let position = Vec2::new(coordinate(X, 0)?, coordinate(VERTICAL, 1)?);
        let velocity = Vec2::new(value(VX)?, value(V_VERTICAL)?);
        let radius = self.radius.map(|factor| value(RADIUS).map(|r| factor * r)).transpose()?;
        let spin = match self.spin {
            Spin::Zero => 0.0,
            Spin::Omega => self.sign * value(SPIN)?,
            Spin::Angmom => {
                // `find` requires a radius column with angmom (NaN would be refused below).
                let (l, m, r) = (value(SPIN)?, value(MASS)?, radius.unwrap_or(f64::NAN));
                let inertia = q * m * r * r;
                let spin = self.sign * l / inertia;
                if !(inertia > 0.0 && spin.is_finite()) {
                    let [l, m, r] = [SPIN, MASS, RADIUS].map(|place| fields[usize::from(place)]);
                    return Err(format!(
                        "atom line {k}: angmom {l}, mass {m} and radius column {r} give no spin with I = {q} m r²"
                    ));
                }
                spin
            }
        };
        frame.positions.push(position);
        frame.velocities.push(velocity);
        frame.spins.push(spin);
        frame.ids.push(id);
        if let Some(r) = radius {
            frame.radii.push(r);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::format::{FrameCopy, Layout, lammps};

    const Y: LammpsOptions = LammpsOptions { vertical: VerticalAxis::Y, inertia_factor: 0.5 };
    const Z: LammpsOptions = LammpsOptions { vertical: VerticalAxis::Z, inertia_factor: 0.5 };

    fn read_all(text: &str, options: LammpsOptions) -> Result<Vec<(LammpsStamp, TrajectoryFrame)>, TrajectoryError> {
        let mut reader = LammpsReader::new(text.as_bytes(), "dump.lammpstrj", options);
        let mut frame = TrajectoryFrame::default();
        let mut out = Vec::new();
        while let Some(stamp) = reader.next_frame(&mut frame)? {
            out.push((stamp, frame.clone()));
        }
        Ok(out)
    }

    fn one(text: &str, options: LammpsOptions) -> (LammpsStamp, TrajectoryFrame) {
        let mut all = read_all(text, options).unwrap();
        assert_eq!(all.len(), 1);
        all.remove(0)
    }

    fn ours(index: u64) -> (Layout, FrameCopy) {
        let layout = Layout { width: 0.06, height: 0.03, diameter: 3e-4, periodic: [true, false] };
        let frame = FrameCopy {
            index,
            time: 1.034,
            phase: (17, 1.36),
            plate: (1.23e-4, -0.0456),
            positions: vec![Vec2::new(0.1 + 0.2, 1.5e-5), Vec2::new(0.0123456789, 0.029), Vec2::new(1e-7, 2.0 / 3.0)],
            velocities: vec![Vec2::new(-0.25, 0.0), Vec2::new(1.0 / 3.0, -7.5e-3), Vec2::new(0.0, 1e-300)],
            spins: vec![12.5, -(2.0f64.sqrt()), 0.0],
        };
        (layout, frame)
    }

    #[test]
    fn our_own_snapshot_reads_back_bit_for_bit() {
        let (layout, copy) = ours(17);
        let mut out = Vec::new();
        lammps(&mut out, &layout, &copy);
        let (stamp, f) = one(&String::from_utf8(out).unwrap(), Y);
        let expected = LammpsStamp { timestep: 17, time: None, units: None, spins: true, radii: true, line: 1 };
        assert_eq!(stamp, expected);
        assert_eq!(
            (f.frame, f.time, f.phase, f.phase_pi, f.plate_height, f.plate_velocity),
            (17, 0.0, 0, 0.0, 0.0, 0.0)
        );
        let bottom = copy.plate.0;
        assert_eq!(
            (f.width, f.height, f.origin_y, f.periodic),
            (0.06, (bottom + 0.03) - bottom, bottom, [true, false])
        );
        let bits = |v: &[Vec2]| v.iter().map(|p| (p.x.to_bits(), p.y.to_bits())).collect::<Vec<_>>();
        assert_eq!(bits(&f.positions), bits(&copy.positions));
        assert_eq!(bits(&f.velocities), bits(&copy.velocities));
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&f.spins), bits(&copy.spins));
        assert_eq!(bits(&f.radii), bits(&[layout.diameter / 2.0; 3]));
        assert_eq!(f.ids, [1, 2, 3]);
    }

    #[test]
    fn two_snapshots_in_a_row() {
        let mut out = Vec::new();
        let (layout, first) = ours(17);
        lammps(&mut out, &layout, &first);
        let (_, mut second) = ours(18);
        second.positions.truncate(1);
        lammps(&mut out, &layout, &second);
        let all = read_all(&String::from_utf8(out).unwrap(), Y).unwrap();
        assert_eq!(all.len(), 2);
        assert_eq!((all[0].0.timestep, all[0].0.line, all[0].1.positions.len()), (17, 1, 3));
        assert_eq!((all[1].0.timestep, all[1].0.line, all[1].1.positions.len()), (18, 13, 1));
        assert_eq!(
            (all[1].1.frame, all[1].1.ids.as_slice(), all[1].1.spins.as_slice()),
            (18, [1].as_slice(), [12.5].as_slice())
        );
    }

    /// A LAMMPS dump of a 2D run: units and time first, an old flag-less box, columns in
    /// another order with extras, atoms unsorted.
    const LAMMPS_2D: &str = "ITEM: UNITS\nlj\nITEM: TIME\n0.25\nITEM: TIMESTEP\n1000\nITEM: NUMBER OF ATOMS\n4\n\
                             ITEM: BOX BOUNDS\n-1 9\n0 20\n-0.5 0.5\n\
                             ITEM: ATOMS type fx omegaz vy radius x id vx y\n\
                             1 0.5 2.5 -1 0.5 3 3 0.1 4\n1 0 -1.5 0.25 0.5 1 1 0.2 2\n\
                             2 0 0 0 0.75 7 4 0.3 8\n2 0 1e-3 0 0.625 5 2 0 6\n\
                             ITEM: TIME\n0.5\nITEM: TIMESTEP\n2000\nITEM: NUMBER OF ATOMS\n0\n\
                             ITEM: BOX BOUNDS ff pp pp\n-1 9\n-2 20\n-0.5 0.5\nITEM: ATOMS id x y vx vy\n";

    #[test]
    fn a_lammps_dump_with_its_own_order_is_sorted_by_id() {
        let all = read_all(LAMMPS_2D, Y).unwrap();
        let (stamp, f) = &all[0];
        let expected = LammpsStamp {
            timestep: 1000,
            time: Some(0.25),
            units: Some("lj".into()),
            spins: true,
            radii: true,
            line: 1,
        };
        assert_eq!(*stamp, expected);
        assert_eq!(
            (f.frame, f.time, f.width, f.height, f.origin_y, f.periodic),
            (1000, 0.25, 10.0, 20.0, 0.0, [false; 2])
        );
        assert_eq!(f.ids, [1, 2, 3, 4]);
        assert_eq!(f.positions, [Vec2::new(1.0, 2.0), Vec2::new(5.0, 6.0), Vec2::new(3.0, 4.0), Vec2::new(7.0, 8.0)]);
        assert_eq!(
            f.velocities,
            [Vec2::new(0.2, 0.25), Vec2::new(0.0, 0.0), Vec2::new(0.1, -1.0), Vec2::new(0.3, 0.0)]
        );
        assert_eq!(
            (f.spins.as_slice(), f.radii.as_slice()),
            ([-1.5, 1e-3, 2.5, 0.0].as_slice(), [0.5, 0.625, 0.5, 0.75].as_slice())
        );
        // The second snapshot: time but no units, no atoms, no spins or radii, periodic vertically.
        let (stamp, f) = &all[1];
        let expected =
            LammpsStamp { timestep: 2000, time: Some(0.5), units: None, spins: false, radii: false, line: 18 };
        assert_eq!(*stamp, expected);
        assert_eq!(
            (f.height, f.origin_y, f.periodic, f.positions.len(), f.radii.len()),
            (22.0, -2.0, [false, true], 0, 0)
        );
    }

    #[test]
    fn with_z_up_the_disks_move_in_x_z_and_spin_by_minus_omega_y() {
        let text = "ITEM: TIMESTEP\n3\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp ff fs\n0 4\n-0.5 0.5\n1 3\n\
                    ITEM: ATOMS id x y z vx vy vz omegax omegay omegaz diameter\n1 0.5 0.1 1.5 0.2 0.3 0.4 5 6 7 0.25\n";
        let (stamp, f) = one(text, Z);
        assert_eq!((stamp.spins, stamp.radii), (true, true));
        assert_eq!((f.width, f.height, f.origin_y, f.periodic), (4.0, 2.0, 1.0, [true, false]));
        assert_eq!((f.positions[0], f.velocities[0]), (Vec2::new(0.5, 1.5), Vec2::new(0.2, 0.4)));
        assert_eq!((f.spins[0], f.radii[0]), (-6.0, 0.125));
        // The same file with y up.
        let (_, f) = one(text, Y);
        assert_eq!((f.height, f.origin_y, f.periodic), (1.0, -0.5, [true, false]));
        assert_eq!((f.positions[0], f.velocities[0], f.spins[0]), (Vec2::new(0.5, 0.1), Vec2::new(0.2, 0.3), 7.0));
    }

    #[test]
    fn angular_momentum_becomes_a_spin() {
        // I = q m r² = 0.5 · 2 · 0.5² = 0.25.
        let head = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n";
        let (stamp, f) = one(&format!("{head}ITEM: ATOMS id mass x y vx vy angmomz radius\n1 2 0 0 0 0 1 0.5\n"), Y);
        assert_eq!((stamp.spins, f.spins[0], f.radii[0]), (true, 4.0, 0.5));
        let text =
            format!("{head}ITEM: ATOMS id mass x z vx vz angmomx angmomy angmomz diameter\n1 2 0 0 0 0 9 1 9 1\n");
        assert_eq!(one(&text, Z).1.spins[0], -4.0);
        // An omega column wins over angmom.
        let text = format!("{head}ITEM: ATOMS id x y vx vy angmomz omegaz\n1 0 0 0 0 1 3\n");
        assert_eq!(one(&text, Y).1.spins[0], 3.0);
    }

    #[test]
    fn scaled_coordinates_span_the_box() {
        let text = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp ff pp\n2 6\n-1 1\n0 1\n\
                    ITEM: ATOMS id xs ysu vx vy\n1 0.25 0.75 1 2\n2 0 1.5 0 0\n";
        let (stamp, f) = one(text, Y);
        assert_eq!(
            (stamp.spins, stamp.radii, f.spins.as_slice(), f.radii.len()),
            (false, false, [0.0, 0.0].as_slice(), 0)
        );
        assert_eq!(f.positions, [Vec2::new(3.0, 0.5), Vec2::new(2.0, 2.0)]);
        // Unscaled x wins over xs.
        let text = text.replace("id xs", "id x xs").replace("1 0.25", "1 9 0.25").replace("2 0 1.5", "2 8 0 1.5");
        assert_eq!(one(&text, Y).1.positions[0], Vec2::new(9.0, 0.5));
    }

    #[test]
    fn malformed_input_names_the_line() {
        let good = "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp ff pp\n0 1\n0 2\n-0.5 0.5\n\
                    ITEM: ATOMS id x y vx vy\n2 0.5 0.5 0 0\n1 0.25 0.5 0 0\n";
        assert_eq!(read_all(good, Y).unwrap()[0].1.ids, [1, 2]);
        let lines: Vec<&str> = good.lines().collect();
        // `good` with line `n` (from 1) replaced.
        let with = |n: usize, line: &str| {
            let mut l = lines.clone();
            l[n - 1] = line;
            l.join("\n") + "\n"
        };
        let first = |n: usize| lines[..n].join("\n") + "\n";
        let angmom = |names: &str| with(9, &format!("ITEM: ATOMS id x y vx vy {names}"));
        let inertia = with(9, "ITEM: ATOMS id x y vx vy angmomz mass radius")
            .replace("2 0.5 0.5 0 0\n", "2 0.5 0.5 0 0 1 0 0.5\n")
            .replace("1 0.25 0.5 0 0\n", "1 0.25 0.5 0 0 1 1 0.5\n");
        let cases: &[(String, LammpsOptions, &str)] = &[
            (with(9, "ITEM: ATOMS id x y vx"), Y, "9: ITEM: ATOMS has no `vy` column (needed with --vertical y)"),
            (good.into(), Z, "9: ITEM: ATOMS has no `z` column (nor `zu`, `zs`, `zsu`; needed with --vertical z)"),
            (with(9, "ITEM: ATOMS x y vx vy"), Y, "9: ITEM: ATOMS has no `id` column"),
            (with(9, "ITEM: ATOMS id y vx vy"), Y, "9: ITEM: ATOMS has no `x` column (nor `xu`, `xs`, `xsu`)"),
            (angmom("angmomz"), Y, "9: ITEM: ATOMS has `angmomz` but no `mass` column (needed to turn it into a spin)"),
            (
                angmom("angmomz mass"),
                Y,
                "9: ITEM: ATOMS has `angmomz` but no `radius` or `diameter` column (needed to turn it into a spin)",
            ),
            (inertia, Y, "10: atom line 1: angmom 1, mass 0 and radius column 0.5 give no spin with I = 0.5 m r²"),
            (with(10, "2 0.5 zz 0 0"), Y, "10: atom line 1: bad number `zz`"),
            (with(11, "1 nan 0.5 0 0"), Y, "11: atom line 2: bad number `nan`"),
            (with(11, "1 0.25 -inf 0 0"), Y, "11: atom line 2: bad number `-inf`"),
            (with(10, "x 0.5 0.5 0 0"), Y, "10: atom line 1: bad id `x`"),
            (with(10, "-2 0.5 0.5 0 0"), Y, "10: atom line 1: bad id `-2`"),
            (with(10, "2 0.5 0.5 0"), Y, "10: expected 5 columns, found 4"),
            (with(10, "2 0.5 0.5 0 0 0"), Y, "10: expected 5 columns, found 6"),
            (with(11, "2 0.25 0.5 0 0"), Y, "11: atom lines 1 and 2 have the same id 2"),
            (first(10), Y, "10: the file ends after 1 of the snapshot's 2 atoms"),
            (
                with(4, "1000000000000000000"),
                Y,
                "11: the file ends after 2 of the snapshot's 1000000000000000000 atoms",
            ),
            (first(9), Y, "9: the file ends after 0 of the snapshot's 2 atoms"),
            (first(6), Y, "6: the file ends inside `ITEM: BOX BOUNDS`"),
            (first(4), Y, "4: the file ends before `ITEM: BOX BOUNDS`"),
            (first(1), Y, "1: the file ends inside `ITEM: TIMESTEP`"),
            (
                with(5, "ITEM: BOX BOUNDS xy xz yz pp pp pp"),
                Y,
                "5: a triclinic box (`xy xz yz pp pp pp`) is not supported: only orthogonal ones",
            ),
            (
                with(5, "ITEM: BOX BOUNDS pp ff"),
                Y,
                "5: expected three boundary flags like `pp ff pp`, or none, found `pp ff`",
            ),
            (
                with(5, "ITEM: BOX BOUNDS pp ff xx"),
                Y,
                "5: expected three boundary flags like `pp ff pp`, or none, found `pp ff xx`",
            ),
            (with(7, "2 2"), Y, "7: ITEM: BOX BOUNDS: lo 2 is not below hi 2"),
            (with(7, "3 2"), Y, "7: ITEM: BOX BOUNDS: lo 3 is not below hi 2"),
            (with(7, "0 2 0.5"), Y, "7: ITEM: BOX BOUNDS: expected `lo hi`, found `0 2 0.5`"),
            (with(6, "0 NaN"), Y, "6: ITEM: BOX BOUNDS: bad number `NaN`"),
            (with(6, "-1e308 1e308"), Y, "6: ITEM: BOX BOUNDS: the box from -1e308 to 1e308 is too large"),
            (with(4, "two"), Y, "4: ITEM: NUMBER OF ATOMS: expected a whole number, found `two`"),
            (with(2, "5.5"), Y, "2: ITEM: TIMESTEP: expected a whole number, found `5.5`"),
            (with(1, "ITEM: TIMESTEPS"), Y, "1: expected `ITEM: TIMESTEP`, found `ITEM: TIMESTEPS`"),
            (with(3, "ITEM: NUMBER OF BONDS"), Y, "3: expected `ITEM: NUMBER OF ATOMS`, found `ITEM: NUMBER OF BONDS`"),
            (with(9, "ITEM: BONDS id x y vx vy"), Y, "9: expected `ITEM: ATOMS`, found `ITEM: BONDS id x y vx vy`"),
            (good.to_string() + "\n", Y, "12: expected `ITEM: TIMESTEP`, found ``"),
            (good.to_string() + "ITEM: TIME\n", Y, "12: the file ends inside `ITEM: TIME`"),
            (good.to_string() + "ITEM: TIME\nsoon\n", Y, "13: ITEM: TIME: bad number `soon`"),
            (good.to_string() + "ITEM: TIME\n1\n", Y, "13: the file ends before `ITEM: TIMESTEP`"),
            (format!("ITEM: UNITS\nlj si\n{good}"), Y, "2: ITEM: UNITS: expected one word, found `lj si`"),
            (
                with(9, "ITEM: ATOMS id xs y vx vy").replace("\n0 1\n", "\n0 4\n").replace("2 0.5 0.5", "2 1e308 0.5"),
                Y,
                "10: atom line 1: the scaled coordinate 1e308 is far outside the box",
            ),
        ];
        for (text, options, message) in cases {
            let error = read_all(text, *options).unwrap_err().to_string();
            assert_eq!(error, format!("dump.lammpstrj:{message}"), "{text}");
        }
        assert!(read_all("", Y).unwrap().is_empty());
    }
}
