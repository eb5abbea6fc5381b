//! Checkpoints: the exact state of a run in progress, enough to continue it bit for bit.
//!
//! A checkpoint holds the scene that runs (as the RON text of scene.ron), the scheme, the
//! scheme's exact state (the disks' bits, the event calendar's times, the cell lists, the
//! counters, the ledger, the collapse log), the statistics' accumulators, the trajectory files'
//! lengths and the wall time spent so far. The initial state's random generator is not needed: the generator is used only
//! to place the disks at t = 0. The file is `MAGIC`, the format version (u32, little-endian),
//! the SHA-256 of the payload and the payload in postcard; it is written to a temporary file,
//! synced and renamed into place, so a checkpoint on disk is always whole.

use crate::event::engine::EngineState;
use crate::stats::SavedStatistics;
use crate::step::StepperState;
use crate::trajectory::SavedTrajectory;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::fs;
use std::io::Write;
use std::path::Path;

/// The name of a run's checkpoint file (in its staging directory, or in its output directory
/// when it was interrupted).
pub const FILE_NAME: &str = "checkpoint.bin";

/// The first bytes of a checkpoint file.
const MAGIC: &[u8; 8] = b"vibrobed";
/// The format version this program writes and reads; any change of a saved type bumps it.
pub const VERSION: u32 = 16;

/// Which scheme runs, with its parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum SavedScheme {
    /// The event-driven engine (`--full-checks` or not).
    Event {
        /// Check every pair after every event.
        full_checks: bool,
    },
    /// The time-driven scheme with this step, in s.
    Step {
        /// The step in s.
        dt: f64,
    },
}

/// The scheme's exact state.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub enum SchemeState {
    /// The event-driven engine.
    Event(Box<EngineState>),
    /// The time-driven scheme.
    Step(Box<StepperState>),
}

/// When the next checkpoints are due.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Cadence {
    /// Every this many drive cycles of simulated time (None: by wall time only).
    pub every_cycles: Option<u32>,
    /// Index of the next checkpoint by simulated time (at `next · every_cycles` cycles).
    pub next: u64,
    /// At most this many seconds of wall time between checkpoints.
    pub wall_interval_s: f64,
}

/// A change of the scene made when a run was resumed (`vibrobed resume DIR --set PATH=VALUE`):
/// from `time_s` on the run is of the scene with these overrides.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneChange {
    /// Simulated time of the checkpoint it was resumed from, in s.
    pub time_s: f64,
    /// The overrides, as given.
    pub sets: Vec<String>,
}

/// Everything `vibrobed resume` needs.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Checkpoint {
    /// The program that wrote it (name and version).
    pub program: String,
    /// The scene that runs, as scene.ron.
    pub scene_ron: String,
    /// The scheme.
    pub scheme: SavedScheme,
    /// Whether the run may replace an existing output directory that vibrobed wrote (`--force`).
    pub force: bool,
    /// When checkpoints are due.
    pub cadence: Cadence,
    /// Wall-clock seconds of simulation spent so far.
    pub wall_time_s: f64,
    /// The scheme's state.
    pub state: SchemeState,
    /// The statistics' accumulators.
    pub statistics: SavedStatistics,
    /// How far the trajectory files reach (None: the scene writes none).
    pub trajectory: Option<SavedTrajectory>,
    /// The changes of the scene made at resumes so far, in order (empty: it runs as started).
    pub scene_changes: Vec<SceneChange>,
}

/// This program's name and version, as checkpoints record it.
pub fn program() -> String {
    format!("vibrobed {}", env!("CARGO_PKG_VERSION"))
}

impl Checkpoint {
    /// Simulated time of the saved state, in s.
    pub fn time(&self) -> f64 {
        match &self.state {
            SchemeState::Event(state) => state.time(),
            SchemeState::Step(state) => state.time(),
        }
    }

    /// Writes the checkpoint to `path` atomically: a temporary file beside it, synced, renamed
    /// over the old one, and the directory synced.
    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        let payload = postcard::to_allocvec(self).map_err(std::io::Error::other)?;
        let temporary = path.with_extension("tmp");
        let written = (|| {
            let mut file = fs::File::create(&temporary)?;
            file.write_all(MAGIC)?;
            file.write_all(&VERSION.to_le_bytes())?;
            file.write_all(&Sha256::digest(&payload))?;
            file.write_all(&payload)?;
            file.sync_all()?;
            fs::rename(&temporary, path)?;
            if let Some(dir) = path.parent() {
                fs::File::open(dir)?.sync_all()?;
            }
            Ok(())
        })();
        if written.is_err() {
            let _ = fs::remove_file(&temporary);
        }
        written
    }

    /// Reads a checkpoint of at most `max_bytes`; a larger file, a file of another format
    /// version, a damaged or foreign file is refused with the reason.
    pub fn read(path: &Path, max_bytes: u64) -> Result<Checkpoint, String> {
        let shown = path.display();
        let size = fs::metadata(path).map_err(|e| format!("{shown}: {e}"))?.len();
        if size > max_bytes {
            return Err(format!("{shown}: {size} bytes, more than the memory limit of {max_bytes} bytes"));
        }
        let bytes = fs::read(path).map_err(|e| format!("{shown}: {e}"))?;
        let header = MAGIC.len() + 4 + 32;
        if bytes.len() < header || &bytes[..MAGIC.len()] != MAGIC {
            return Err(format!("{shown}: not a vibrobed checkpoint"));
        }
        let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
        if version != VERSION {
            return Err(format!(
                "{shown}: a checkpoint of format version {version}; this {} reads version {VERSION} only (resume it \
                 with the vibrobed that wrote it)",
                program()
            ));
        }
        let payload = &bytes[header..];
        if Sha256::digest(payload).as_slice() != &bytes[12..header] {
            return Err(format!("{shown}: damaged (its checksum does not match)"));
        }
        postcard::from_bytes(payload).map_err(|e| format!("{shown}: cannot be decoded: {e}"))
    }
}
