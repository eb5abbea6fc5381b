//! summary.json: what a run did, in a form other tools rely on (README lists the keys).

use crate::event::Report;
use crate::event::collapse::{CollapseLog, ContactDuration, Episode, HertzTime};
use crate::event::counters::Counters;
use crate::math::{Real, Vec2};
use crate::physics::energy::Ledger;
use crate::report::{RunReport, SchemePart};
use crate::stats::Statistics;
use crate::step::{OVERLAP_WARNING_D, StepCollisions, StepReport};
use serde::Serialize;
use sha2::{Digest, Sha256};

/// The `collapse` object of summary.json.
#[derive(Debug, Serialize)]
pub struct CollapseSummary {
    /// Whether any episode was detected.
    pub detected: bool,
    /// Episodes detected.
    pub episodes: u64,
    /// The first episode (time, disks, where, collisions, accumulation time), if any.
    pub first: Option<Episode>,
    /// The latest episode, if any.
    pub latest: Option<Episode>,
    /// The response in force: "stop", "tc" or "hertz".
    pub response: &'static str,
    /// TC contact duration as a fraction of a disk's free time (0 unless the response is "tc").
    pub tc_contact_fraction: f64,
    /// The Hertz contact time's prefactors (t_c = prefactor · u^(-1/5), in s (m/s)^(1/5),
    /// between disks and with a surface) when the response is "hertz".
    pub tc_hertz_prefactor: Option<HertzTime>,
    /// Collisions made elastic and smooth by the TC rule.
    pub tc_collisions: u64,
    /// Clusters of touching disks settled at once by the plastic simultaneous impact, once a
    /// collapse reached one instant.
    pub clusters: u64,
    /// Disks in those clusters, summed.
    pub cluster_disks: u64,
    /// Contacts given an impulse in those clusters, summed.
    pub cluster_impulses: u64,
    /// Clusters whose settling reached its sweep limit (left to collide pair by pair).
    pub unsettled_clusters: u64,
}

impl From<&CollapseLog> for CollapseSummary {
    fn from(log: &CollapseLog) -> Self {
        CollapseSummary {
            detected: log.episodes > 0,
            episodes: log.episodes,
            first: log.first.clone(),
            latest: log.latest.clone(),
            response: match log.rules().contact {
                _ if log.rules().stop => "stop",
                ContactDuration::Hertz(_) => "hertz",
                ContactDuration::FreeTime(_) | ContactDuration::Off => "tc",
            },
            tc_contact_fraction: match log.rules().contact {
                ContactDuration::FreeTime(fraction) => fraction,
                _ => 0.0,
            },
            tc_hertz_prefactor: match log.rules().contact {
                ContactDuration::Hertz(hertz) => Some(hertz),
                _ => None,
            },
            tc_collisions: log.tc_collisions,
            clusters: log.clusters,
            cluster_disks: log.cluster_disks,
            cluster_impulses: log.cluster_impulses,
            unsettled_clusters: log.unsettled_clusters,
        }
    }
}

/// The time-driven scheme's own counts in summary.json (`step`).
#[derive(Debug, Serialize)]
pub struct StepSummary {
    /// The time step, in s.
    pub dt_s: f64,
    /// Steps taken.
    pub steps: u64,
    /// Steps per wall-clock second.
    pub steps_per_second: f64,
    /// Collisions processed, by kind.
    pub collisions: StepCollisions,
    /// Disk pairs found overlapping at a step boundary (once per pair and step).
    pub overlapping_pairs: u64,
    /// Disks found reaching into the container at a step boundary (once per disk and step).
    pub container_overlaps: u64,
    /// Contacts found in a step but not processed (one of the disks had collided in it).
    pub unprocessed_contacts: u64,
    /// Contacts found not approaching when processed.
    pub receding_contacts: u64,
}

/// The statistics' keys of summary.json, the same for a run and for an analysed trajectory.
#[derive(Debug, Serialize)]
pub struct StatisticsSummary {
    /// Frames fed to the statistics.
    pub frames: u64,
    /// λ in d from the first peak of C_xx (null without a peak).
    pub wavelength_d: Option<f64>,
    /// λ in d from the spectrum of the surface height (null without a clear peak).
    pub wavelength_fft_d: Option<f64>,
    /// λ in d from the C_xx of the disks above a structured bottom's bumps (absent on other
    /// bottoms, null without a peak).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wavelength_above_d: Option<Option<f64>>,
    /// Drive cycle (from t = 0) at the start of the sampling period from which on the surface
    /// modulation exceeds `onset_threshold_d` to the end of the run (null if the last period does
    /// not; see `stats::onset`).
    pub onset_cycle: Option<f64>,
    /// The onset threshold, in d (σ of the surface height over the columns).
    pub onset_threshold_d: f64,
}

impl StatisticsSummary {
    /// What `stats` found.
    pub fn of(stats: &Statistics) -> Self {
        StatisticsSummary {
            frames: stats.frames(),
            wavelength_d: stats.wavelength_d(),
            wavelength_fft_d: stats.wavelength_fft_d(),
            wavelength_above_d: stats.correlation_above().map(|c| c.wavelength_d()),
            onset_cycle: stats.onset().onset_cycle(),
            onset_threshold_d: stats.onset().threshold_d(),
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
    /// Events by kind (event scheme only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub events: Option<Counters>,
    /// Steps and what the scheme got wrong (step scheme only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub step: Option<StepSummary>,
    /// Collisions of every kind.
    pub collisions: u64,
    /// Events handled per wall-clock second (event scheme only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub events_per_second: Option<f64>,
    /// Collisions per wall-clock second.
    pub collisions_per_second: f64,
    /// Deepest overlap seen, in diameters (0 if none).
    pub max_overlap_d: f64,
    /// The energy ledger.
    pub energy: Ledger,
    /// Collapse episodes and what was done about them (event scheme only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub collapse: Option<CollapseSummary>,
    /// What the statistics found.
    #[serde(flatten)]
    pub statistics: StatisticsSummary,
    /// "completed", or why the run ended early.
    pub stopped: String,
    /// Changes of the scene made at resumes (absent when it ran as started): scene.ron is the
    /// scene of the last stretch.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub scene_changes: Vec<crate::checkpoint::SceneChange>,
    /// SHA-256 of the exact bits of the final positions, velocities and spins.
    pub state_sha256: String,
    /// What a user should know about the results' quality (absent when nothing).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
    /// The trajectory files written (absent when the scene asks for none).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trajectory: Option<crate::trajectory::TrajectorySummary>,
}

/// Count per wall-clock second (0 for an instant run).
fn per_second(count: u64, wall_time_s: f64) -> f64 {
    if wall_time_s > 0.0 { count as f64 / wall_time_s } else { 0.0 }
}

impl Summary {
    /// The scheme-independent part of a summary; the scheme's own keys are left empty.
    fn of_run<S: SchemePart>(name: &str, report: &RunReport<S>, stats: &Statistics) -> Self {
        let collisions = report.scheme.collisions();
        Summary {
            scheme: S::NAME,
            scene: name.to_string(),
            disks: report.disks,
            simulated_time_s: report.simulated_time,
            wall_time_s: report.wall_time_s,
            events: None,
            step: None,
            collisions,
            events_per_second: None,
            collisions_per_second: per_second(collisions, report.wall_time_s),
            max_overlap_d: report.max_overlap_d,
            energy: report.ledger,
            collapse: None,
            statistics: StatisticsSummary::of(stats),
            stopped: report.scheme.stopped(),
            state_sha256: state_hash(&report.final_state),
            scene_changes: Vec::new(),
            warnings: Vec::new(),
            trajectory: None,
        }
    }

    /// The summary of an event-driven run of scene `name`, with its statistics.
    pub fn of_event_run(name: &str, report: &Report, stats: &Statistics) -> Self {
        let part = &report.scheme;
        Summary {
            events: Some(part.counters),
            events_per_second: Some(per_second(part.counters.total, report.wall_time_s)),
            collapse: Some(CollapseSummary::from(&part.collapse)),
            ..Summary::of_run(name, report, stats)
        }
    }

    /// The summary of a time-driven run of scene `name`, with its statistics.
    pub fn of_step_run(name: &str, report: &StepReport, stats: &Statistics) -> Self {
        let part = &report.scheme;
        let mut warnings = Vec::new();
        if report.max_overlap_d > OVERLAP_WARNING_D {
            warnings.push(format!(
                "the deepest overlap, {:.3e} d, exceeds {OVERLAP_WARNING_D} d: dt = {:e} s is too long for \
                 these collisions (try a shorter one)",
                report.max_overlap_d, part.dt_s
            ));
        }
        Summary {
            warnings,
            step: Some(StepSummary {
                dt_s: part.dt_s,
                steps: part.steps,
                steps_per_second: per_second(part.steps, report.wall_time_s),
                collisions: part.collisions,
                overlapping_pairs: part.overlapping_pairs,
                container_overlaps: part.container_overlaps,
                unprocessed_contacts: part.unprocessed_contacts,
                receding_contacts: part.receding_contacts,
            }),
            ..Summary::of_run(name, report, stats)
        }
    }
}

/// SHA-256 over the little-endian bits of x, z, v_x, v_z and spin of every disk, in order.
pub fn state_hash(state: &[(Vec2, Vec2, Real)]) -> String {
    let mut hasher = Sha256::new();
    for (position, velocity, spin) in state {
        for value in [position.x, position.y, velocity.x, velocity.y, *spin] {
            hasher.update(value.to_le_bytes());
        }
    }
    hasher.finalize().iter().map(|byte| format!("{byte:02x}")).collect()
}
