//! Where an analysed trajectory's frames come from: vibrobed's extended XYZ or a LAMMPS `dump
//! custom`, named by `--format` or told apart by the file's first line.

use crate::trajectory::read::lammps::{LammpsOptions, LammpsReader};
use crate::trajectory::read::lines::Lines;
use crate::trajectory::read::{TrajectoryError, TrajectoryFrame, XyzReader};
use std::fs::File;
use std::io::BufReader;
use std::path::Path;

/// A trajectory's file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Extended XYZ as vibrobed writes it (`trajectory.xyz`).
    Xyz,
    /// LAMMPS `dump custom` text (vibrobed's `trajectory.lammpstrj` or LAMMPS's own).
    Lammps,
}

impl Format {
    /// The name summary.json gives it.
    pub fn name(self) -> &'static str {
        match self {
            Format::Xyz => "xyz",
            Format::Lammps => "lammps",
        }
    }

    /// The format of the file at `path` from its first line: `ITEM:` starts a LAMMPS dump, a
    /// count an extended XYZ frame.
    pub fn detect(path: &Path) -> Result<Format, TrajectoryError> {
        let file = path.display().to_string();
        let input = File::open(path).map_err(|e| TrajectoryError::Io { file: file.clone(), message: e.to_string() })?;
        let mut lines = Lines::new(BufReader::new(input), &file);
        if !lines.read()? {
            return Err(lines.error("the file is empty"));
        }
        let first = lines.text.trim();
        if first.starts_with("ITEM:") {
            Ok(Format::Lammps)
        } else if first.parse::<u64>().is_ok() {
            Ok(Format::Xyz)
        } else {
            Err(lines.error("neither an extended XYZ frame (a count) nor a LAMMPS dump (`ITEM:`): give --format"))
        }
    }
}

/// How a frame's time is given in its file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FileTime {
    /// A time, in the file's unit (XYZ `Time`, LAMMPS `ITEM: TIME`).
    Time(f64),
    /// Only a LAMMPS `TIMESTEP`.
    Step(u64),
}

/// What a frame's file says besides its disks.
#[derive(Debug, Clone, PartialEq)]
pub struct Stamp {
    /// Line of the frame's first line, from 1.
    pub line: u64,
    /// Its time as the file gives it.
    pub time: FileTime,
    /// Its LAMMPS `TIMESTEP` (None for XYZ).
    pub step: Option<u64>,
    /// Whether the disks came with spins.
    pub spins: bool,
    /// Whether the disks came with radii.
    pub radii: bool,
    /// The plate height the file states (XYZ), in the file's unit of length.
    pub plate_height: Option<f64>,
}

/// An open trajectory of either format.
pub struct Reader {
    file: String,
    inner: Inner,
}

enum Inner {
    Xyz(XyzReader<BufReader<File>>),
    Lammps(LammpsReader<BufReader<File>>),
}

impl Reader {
    /// Opens `path` as `format`.
    pub fn open(path: &Path, format: Format, lammps: LammpsOptions) -> Result<Reader, TrajectoryError> {
        let inner = match format {
            Format::Xyz => Inner::Xyz(XyzReader::open(path)?),
            Format::Lammps => Inner::Lammps(LammpsReader::open(path, lammps)?),
        };
        Ok(Reader { file: path.display().to_string(), inner })
    }

    /// A format error at `line` of the file.
    pub fn error_at(&self, line: u64, message: String) -> TrajectoryError {
        TrajectoryError::Format { file: self.file.clone(), line, message }
    }

    /// Reads the next frame into `frame`: its stamp, or None at the end of the file.
    pub fn next(&mut self, frame: &mut TrajectoryFrame) -> Result<Option<Stamp>, TrajectoryError> {
        match &mut self.inner {
            Inner::Xyz(reader) => {
                let line = reader.line() + 1;
                Ok(reader.next_frame(frame)?.then_some(Stamp {
                    line,
                    time: FileTime::Time(frame.time),
                    step: None,
                    spins: true,
                    radii: true,
                    plate_height: Some(frame.plate_height),
                }))
            }
            Inner::Lammps(reader) => Ok(reader.next_frame(frame)?.map(|stamp| Stamp {
                line: stamp.line,
                time: stamp.time.map_or(FileTime::Step(stamp.timestep), FileTime::Time),
                step: Some(stamp.timestep),
                spins: stamp.spins,
                radii: stamp.radii,
                plate_height: None,
            })),
        }
    }
}
