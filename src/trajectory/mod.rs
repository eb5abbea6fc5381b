//! Trajectories: the statistics frames a scene's `output` section selects, streamed to
//! `trajectory.xyz` (extended XYZ) and optionally `trajectory.lammpstrj` (LAMMPS dump) by a
//! writer thread, resumable byte for byte; and a streaming reader of our extended XYZ.

pub mod format;
pub mod read;
pub mod recorder;
pub mod select;

pub use recorder::{Recorder, SavedTrajectory, TrajectorySummary};
pub use select::Selection;
