//! What a finished run reports, whichever scheme ran it: one type, [`RunReport`], holding the
//! facts every run has (disks, times, the energy ledger, the deepest overlap, the final state)
//! and the scheme's own part (the event engine's counters and collapse log, the time-driven
//! scheme's steps and what it skipped). `output::summary` turns either into summary.json.

use crate::math::{Real, Vec2};
use crate::physics::energy::Ledger;

/// A finished run: what every scheme reports, and `scheme`, the part only its scheme has.
#[derive(Debug, Clone)]
pub struct RunReport<S> {
    /// Number of disks.
    pub disks: usize,
    /// Simulated time reached, in s.
    pub simulated_time: Real,
    /// Wall-clock time of the run (without set-up), in s.
    pub wall_time_s: f64,
    /// The closed energy ledger.
    pub ledger: Ledger,
    /// Deepest overlap seen, in diameters (disk–disk or disk–container).
    pub max_overlap_d: Real,
    /// Position, velocity and spin of every disk at the end.
    pub final_state: Vec<(Vec2, Vec2, Real)>,
    /// What only this scheme reports: its counts and why it stopped.
    pub scheme: S,
}

/// The scheme's own part of a report, as far as every summary needs it.
pub trait SchemePart {
    /// The scheme's name in summary.json (`event` or `step`).
    const NAME: &'static str;
    /// Collisions of every kind.
    fn collisions(&self) -> u64;
    /// "completed", or why the run ended early (summary.json's `stopped`).
    fn stopped(&self) -> String;
}
