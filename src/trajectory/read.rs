//! A streaming reader of the extended XYZ that runs write (`trajectory.xyz`): one frame in
//! memory at a time, its buffers reused; columns found from `Properties`, comment keys in any
//! order. Malformed input is an error naming the file and line, never a panic.

mod header;
pub mod lammps;
pub mod lines;

use crate::math::Vec2;
use header::{Columns, number};
use lines::Lines;
use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::Path;

/// A trajectory that cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum TrajectoryError {
    /// The file cannot be opened or read.
    #[error("{file}: {message}")]
    Io {
        /// The file.
        file: String,
        /// What failed.
        message: String,
    },
    /// The text is not a frame of ours.
    #[error("{file}:{line}: {message}")]
    Format {
        /// The file.
        file: String,
        /// Line number, from 1.
        line: u64,
        /// What is wrong.
        message: String,
    },
}

/// One frame, in SI units, lab frame (x horizontal, y up).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TrajectoryFrame {
    /// Simulated time in s.
    pub time: f64,
    /// Frame index from the end of the transient.
    pub frame: u64,
    /// Phase bin within the sampling period.
    pub phase: usize,
    /// Phase in units of π.
    pub phase_pi: f64,
    /// Plate height above its mean position, in m.
    pub plate_height: f64,
    /// Plate velocity in m/s.
    pub plate_velocity: f64,
    /// Container width in m.
    pub width: f64,
    /// Container height, bottom to lid, in m.
    pub height: f64,
    /// y of the container's bottom in the lab frame (`Origin`), in m.
    pub origin_y: f64,
    /// Periodic sides, periodic (bottomless) box.
    pub periodic: [bool; 2],
    /// Disk centres in m.
    pub positions: Vec<Vec2>,
    /// Disk radii in m.
    pub radii: Vec<f64>,
    /// Disk velocities in m/s.
    pub velocities: Vec<Vec2>,
    /// Disk spins about z in rad/s.
    pub spins: Vec<f64>,
    /// Disk ids (index + 1; the line's place in the frame if the file has no `id`).
    pub ids: Vec<u64>,
}

impl TrajectoryFrame {
    /// Empties the disk lists, keeping their allocations.
    pub fn clear_disks(&mut self) {
        self.positions.clear();
        self.radii.clear();
        self.velocities.clear();
        self.spins.clear();
        self.ids.clear();
    }
}

/// Reads frames one after another from an extended XYZ stream.
pub struct XyzReader<R> {
    lines: Lines<R>,
}

impl XyzReader<BufReader<File>> {
    /// Opens `path` for reading.
    pub fn open(path: &Path) -> Result<Self, TrajectoryError> {
        let file = path.display().to_string();
        match File::open(path) {
            Ok(f) => Ok(XyzReader::new(BufReader::with_capacity(1 << 16, f), &file)),
            Err(e) => Err(TrajectoryError::Io { file, message: e.to_string() }),
        }
    }
}

impl<R: BufRead> XyzReader<R> {
    /// Reads from `input`, naming it `file` in errors.
    pub fn new(input: R, file: &str) -> Self {
        XyzReader { lines: Lines::new(input, file) }
    }

    /// Number of the last line read, from 1 (0 before the first): the next frame starts below it.
    pub fn line(&self) -> u64 {
        self.lines.number()
    }

    /// Reads the next frame into `frame` (its buffers reused): true, or false at the end of the
    /// file (which must fall between frames).
    pub fn next_frame(&mut self, frame: &mut TrajectoryFrame) -> Result<bool, TrajectoryError> {
        Ok(self.next_frame_where(frame, &mut |_| true)?.is_some())
    }

    /// Reads the next frame's header into `frame`, and its disks only if `keep(frame)` (they are
    /// skipped unread otherwise, and `frame`'s disk lists left empty): Some(kept), or None at the
    /// end of the file. Skipping is what makes a late window of a long trajectory cheap.
    pub fn next_frame_where(
        &mut self,
        frame: &mut TrajectoryFrame,
        keep: &mut dyn FnMut(&TrajectoryFrame) -> bool,
    ) -> Result<Option<bool>, TrajectoryError> {
        if !self.lines.read()? {
            return Ok(None);
        }
        let count = self.lines.text.trim();
        let count: usize =
            count.parse().map_err(|_| self.lines.error(format!("expected the number of disks, found `{count}`")))?;
        if !self.lines.read()? {
            return Err(self.lines.error("the file ends before the comment line"));
        }
        let header = header::parse(&self.lines.text).map_err(|e| self.lines.error(e))?;
        frame.time = header.time;
        frame.frame = header.frame;
        frame.phase = header.phase;
        frame.phase_pi = header.phase_pi;
        (frame.plate_height, frame.plate_velocity) = header.plate;
        (frame.width, frame.height) = header.size;
        frame.origin_y = header.origin_y;
        frame.periodic = header.periodic;
        frame.clear_disks();
        let kept = keep(frame);
        for k in 0..count {
            let more = if kept { self.lines.read()? } else { self.lines.skip()? };
            if !more {
                return Err(self.lines.error(format!("the file ends after {k} of the frame's {count} disks")));
            }
            if kept {
                self.disk(&header.columns, k, frame).map_err(|e| self.lines.error(e))?;
            }
        }
        Ok(Some(kept))
    }

    /// Reads the atom line of disk `k` (the current line) into `frame`.
    fn disk(&self, columns: &Columns, k: usize, frame: &mut TrajectoryFrame) -> Result<(), String> {
        let mut fields = [""; 7];
        let mut found = 0;
        let mut tokens = self.lines.text.split_ascii_whitespace();
        let wanted = [columns.pos, columns.pos + 1, columns.radius, columns.velo, columns.velo + 1, columns.omega];
        let id = columns.id.unwrap_or(usize::MAX);
        for (c, token) in tokens.by_ref().take(columns.count).enumerate() {
            found += 1;
            if let Some(w) = wanted.iter().position(|&w| w == c) {
                fields[w] = token;
            } else if c == id {
                fields[6] = token;
            }
        }
        found += tokens.count();
        if found != columns.count {
            return Err(format!("expected {} columns, found {found}", columns.count));
        }
        let value = |w: usize| number(fields[w]).map_err(|e| format!("disk {}: {e}", k + 1));
        frame.positions.push(Vec2::new(value(0)?, value(1)?));
        frame.radii.push(value(2)?);
        frame.velocities.push(Vec2::new(value(3)?, value(4)?));
        frame.spins.push(value(5)?);
        let id = match columns.id {
            None => k as u64 + 1,
            Some(_) => fields[6].parse().map_err(|_| format!("disk {}: bad id `{}`", k + 1, fields[6]))?,
        };
        frame.ids.push(id);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PROPS: &str = "Properties=species:S:1:pos:R:3:radius:R:1:velo:R:3:omega:R:3:id:I:1";

    fn sample() -> String {
        let comment = |t: &str, k: u32, h: &str| {
            format!(
                "Lattice=\"0.06 0 0 0 0.03 0 0 0 0.0003\" Origin=\"0 {h} 0\" {PROPS} Time={t} pbc=\"T F F\" \
                 frame={k} phase={k} phase_pi=1.36 plate_height={h} plate_velocity=-0.0456 units=\"SI: m s m/s rad/s\""
            )
        };
        format!(
            "2\n{}\nX 0.0015 0.00042 0 0.00015 0.12 -0.3 0 0 0 12.5 1\nX 0.003 1.5e-5 0 0.00015 0 0 0 0 0 -2 2\n\
             2\n{}\nX 0.0016 0.0004 0 0.00015 0.1 -0.25 0 0 0 12 1\nX 0.0031 2e-5 0 0.00015 0 0 0 0 0 -1 2\n",
            comment("1.0125", 17, "0.000123"),
            comment("1.035", 18, "-1e-4")
        )
    }

    fn read_all(text: &str) -> Result<Vec<TrajectoryFrame>, TrajectoryError> {
        let mut reader = XyzReader::new(text.as_bytes(), "trajectory.xyz");
        let mut frames = Vec::new();
        let mut frame = TrajectoryFrame::default();
        while reader.next_frame(&mut frame)? {
            frames.push(frame.clone());
        }
        Ok(frames)
    }

    fn error_of(text: &str) -> String {
        read_all(text).unwrap_err().to_string()
    }

    #[test]
    fn a_skipped_frame_is_not_parsed_and_the_lines_still_count() {
        // The first frame's disk lines are not numbers: skipping them must not read them.
        let text = sample().replacen("X 0.0015 0.00042", "X junk junk", 1) + "2\n";
        let mut reader = XyzReader::new(text.as_bytes(), "trajectory.xyz");
        let mut frame = TrajectoryFrame::default();
        assert_eq!(reader.next_frame_where(&mut frame, &mut |f| f.frame == 18).unwrap(), Some(false));
        assert!(frame.positions.is_empty() && frame.frame == 17);
        assert_eq!(reader.next_frame_where(&mut frame, &mut |f| f.frame == 18).unwrap(), Some(true));
        assert_eq!(frame.positions[0], Vec2::new(0.0016, 0.0004));
        let error = reader.next_frame_where(&mut frame, &mut |_| false).unwrap_err().to_string();
        assert!(error.contains("trajectory.xyz:9:"), "{error}");
    }

    #[test]
    fn two_frames_are_read() {
        let frames = read_all(&sample()).unwrap();
        assert_eq!(frames.len(), 2);
        let f = &frames[0];
        assert_eq!((f.time, f.frame, f.phase, f.phase_pi), (1.0125, 17, 17, 1.36));
        assert_eq!((f.plate_height, f.plate_velocity, f.origin_y), (0.000123, -0.0456, 0.000123));
        assert_eq!((f.width, f.height, f.periodic), (0.06, 0.03, [true, false]));
        assert_eq!(f.positions, [Vec2::new(0.0015, 0.00042), Vec2::new(0.003, 1.5e-5)]);
        assert_eq!(f.radii, [0.00015, 0.00015]);
        assert_eq!(f.velocities[0], Vec2::new(0.12, -0.3));
        assert_eq!((f.spins.as_slice(), f.ids.as_slice()), ([12.5, -2.0].as_slice(), [1, 2].as_slice()));
        assert_eq!((frames[1].time, frames[1].origin_y, frames[1].spins[1]), (1.035, -1e-4, -1.0));
    }

    #[test]
    fn keys_and_columns_in_another_order() {
        let text = "1\nplate_velocity=0 phase_pi=0.5 Properties=id:I:1:omega:R:1:velo:R:2:radius:R:1:pos:R:2 \
                    extra=\"a b\" phase=3 frame=9 Time=2 plate_height=0 Lattice=\"1 0 0 0 2 0 0 0 1\"\n\
                    7 -3.5 0.5 0.25 0.1 0.2 0.3\n";
        let frames = read_all(text).unwrap();
        let f = &frames[0];
        assert_eq!((f.time, f.frame, f.phase, f.origin_y, f.periodic), (2.0, 9, 3, 0.0, [false, false]));
        assert_eq!((f.ids[0], f.spins[0], f.radii[0]), (7, -3.5, 0.1));
        assert_eq!((f.velocities[0], f.positions[0]), (Vec2::new(0.5, 0.25), Vec2::new(0.2, 0.3)));
    }

    #[test]
    fn malformed_input_names_the_line() {
        let good = sample();
        let lines: Vec<&str> = good.lines().collect();
        let with = |k: usize, line: &str| {
            let mut l = lines.clone();
            l[k] = line;
            l.join("\n") + "\n"
        };
        assert_eq!(error_of(&with(4, "two")), "trajectory.xyz:5: expected the number of disks, found `two`");
        assert_eq!(error_of(&with(6, "X 1 2 0 3 0 0 0 0 0 1")), "trajectory.xyz:7: expected 12 columns, found 11");
        assert_eq!(error_of(&with(3, "X 1 2 0 3 0 0 0 0 0 1 2 3")), "trajectory.xyz:4: expected 12 columns, found 13");
        assert_eq!(error_of(&with(2, "X 1 zz 0 3 0 0 0 0 0 1 1")), "trajectory.xyz:3: disk 1: bad number `zz`");
        assert_eq!(error_of(&with(3, "X 1 2 0 NaN 0 0 0 0 0 1 2")), "trajectory.xyz:4: disk 2: bad number `NaN`");
        assert_eq!(error_of(&with(2, "X 1 2 0 3 0 0 0 0 0 1 x")), "trajectory.xyz:3: disk 1: bad id `x`");
        let short: String = lines[..7].join("\n");
        assert_eq!(error_of(&short), "trajectory.xyz:7: the file ends after 1 of the frame's 2 disks");
        assert!(error_of(&with(1, &lines[1].replace("Time=1.0125 ", ""))).starts_with("trajectory.xyz:2: the comment"));
        assert!(error_of(&with(5, &lines[5].replace("Time=1.035", "Time=soon"))).starts_with("trajectory.xyz:6: Time"));
        assert_eq!(error_of("3\n"), "trajectory.xyz:1: the file ends before the comment line");
        assert!(error_of("1\nLattice=\"1 2\n").starts_with("trajectory.xyz:2: key `Lattice`"));
        let bytes = [b"1\n".as_slice(), &[0xff, 0xfe, b'\n']].concat();
        let mut reader = XyzReader::new(bytes.as_slice(), "t");
        assert_eq!(reader.next_frame(&mut TrajectoryFrame::default()).unwrap_err().to_string(), "t:2: not UTF-8 text");
    }

    #[test]
    fn an_empty_file_has_no_frames() {
        assert!(read_all("").unwrap().is_empty());
    }
}
