//! summary.json: what a run did, in a form other tools rely on (README lists the keys).

use crate::event::Report;
use crate::event::collapse::{CollapseLog, Episode};
use crate::event::counters::{Counters, Ledger};
use serde::Serialize;
use sha2::{Digest, Sha256};

/// The `collapse` object of summary.json.
#[derive(Debug, Serialize)]
pub struct CollapseSummary {
    /// Whether any episode was detected.
    pub detected: bool,
    /// Episodes detected.
    pub episodes: u64,
    /// The first episode (time, disks, where, collisions), if any.
    pub first: Option<Episode>,
    /// The latest episode, if any.
    pub latest: Option<Episode>,
    /// The response in force: "stop" or "tc".
    pub response: &'static str,
    /// TC contact duration t_c in s (0 when the response is "stop").
    pub tc_contact_s: f64,
    /// Collisions made elastic and smooth by the TC rule.
    pub tc_collisions: u64,
}

impl From<&CollapseLog> for CollapseSummary {
    fn from(log: &CollapseLog) -> Self {
        CollapseSummary {
            detected: log.episodes > 0,
            episodes: log.episodes,
            first: log.first.clone(),
            latest: log.latest.clone(),
            response: if log.rules().stop { "stop" } else { "tc" },
            tc_contact_s: log.rules().contact_time,
            tc_collisions: log.tc_collisions,
        }
    }
}

/// The whole summary.json.
#[derive(Debug, Serialize)]
pub struct Summary {
    /// "event" or "step".
    pub scheme: &'static str,
    /// The scene's name.
    pub scene: String,
    /// Number of disks.
    pub disks: usize,
    /// Simulated time reached, in s.
    pub simulated_time_s: f64,
    /// Wall-clock time of the simulation loop, in s.
    pub wall_time_s: f64,
    /// Events by kind.
    pub events: Counters,
    /// Collisions of every kind.
    pub collisions: u64,
    /// Events handled per wall-clock second.
    pub events_per_second: f64,
    /// Collisions per wall-clock second.
    pub collisions_per_second: f64,
    /// Deepest overlap seen, in diameters (0 if none).
    pub max_overlap_d: f64,
    /// The energy ledger.
    pub energy: Ledger,
    /// Collapse episodes and what was done about them.
    pub collapse: CollapseSummary,
    /// "completed", or why the run ended early.
    pub stopped: String,
    /// SHA-256 of the exact bits of the final positions, velocities and spins.
    pub state_sha256: String,
}

impl Summary {
    /// The summary of an event-driven run of scene `name`.
    pub fn of_event_run(name: &str, report: &Report) -> Self {
        let per_second = |count: u64| if report.wall_time_s > 0.0 { count as f64 / report.wall_time_s } else { 0.0 };
        Summary {
            scheme: "event",
            scene: name.to_string(),
            disks: report.disks,
            simulated_time_s: report.simulated_time,
            wall_time_s: report.wall_time_s,
            events: report.counters,
            collisions: report.counters.collisions(),
            events_per_second: per_second(report.counters.total),
            collisions_per_second: per_second(report.counters.collisions()),
            max_overlap_d: report.max_overlap_d,
            energy: report.ledger,
            collapse: CollapseSummary::from(&report.collapse),
            stopped: report.stop.describe(),
            state_sha256: state_hash(report),
        }
    }
}

/// SHA-256 over the little-endian bits of x, z, v_x, v_z and spin of every disk, in order.
pub fn state_hash(report: &Report) -> String {
    let mut hasher = Sha256::new();
    for (position, velocity, spin) in &report.final_state {
        for value in [position.x, position.y, velocity.x, velocity.y, *spin] {
            hasher.update(value.to_le_bytes());
        }
    }
    hasher.finalize().iter().map(|byte| format!("{byte:02x}")).collect()
}
