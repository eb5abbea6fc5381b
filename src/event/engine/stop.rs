//! Why a run ended, and the text summary.json gives for it.

use crate::event::collapse::Episode;
use crate::math::Real;

/// Why a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Stop {
    /// The run reached its end time.
    Completed,
    /// The scene's event budget was used up.
    EventBudget(u64),
    /// Many events passed with (almost) no simulated time: an inelastic collapse or a chatter
    /// that neither the TC model nor resting contact (stacks included) resolved.
    Stalled {
        /// Simulated time at which the stall was detected, in s.
        time: Real,
        /// Events handled in the stalled window.
        events: u64,
        /// Simulated time those events covered, in s.
        span: Real,
        /// The disk of the most recent event.
        disk: usize,
    },
    /// A collapse episode, with the scene's response set to stop.
    Collapse(Episode),
    /// A disk kept meeting a contact with zero normal speed at one instant while pushed into it.
    Pinned {
        /// The disk.
        disk: usize,
        /// When, in s.
        time: Real,
        /// Contacts in a row found not approaching.
        events: u32,
    },
    /// A disk entered a cell already holding as many disks as fit without overlap (a bug:
    /// it should never happen).
    Crowded {
        /// The disk.
        disk: usize,
        /// When, in s.
        time: Real,
    },
    /// A disk was found outside the container (a bug: it should never happen).
    Escaped {
        /// The disk.
        disk: usize,
        /// When, in s.
        time: Real,
    },
    /// Simulated time advanced far slower than the run's own pace for many events in a row: a
    /// crawl (see [`crate::event::pace`]) that neither the TC model nor resting contact
    /// resolved.
    Crawling {
        /// When, in s.
        time: Real,
        /// Events of the slow windows.
        events: u64,
        /// How many times slower than the run's pace the last window was.
        slowdown: Real,
        /// The disks that made most of the last window's events, with their share of them.
        disks: Vec<(usize, Real)>,
        /// Where the first of them is, in d from the bottom-left corner of the container at rest.
        x_d: Real,
        /// Its height, in d.
        z_d: Real,
    },
    /// SIGINT or SIGTERM: the run was checkpointed and can be resumed.
    Interrupted {
        /// When, in s.
        time: Real,
    },
}

/// What a stalled or crawling run's report suggests (README, "Inelastic collapse and the TC model").
const HERTZ_HINT: &str = " (a strongly dissipative layer runs with the contact time of its material: \
                          collapse.response = Hertz(young_pa, poisson))";

impl Stop {
    /// The `stopped` string of summary.json.
    pub fn describe(&self) -> String {
        match self {
            Stop::Completed => "completed".into(),
            Stop::EventBudget(n) => format!("event budget of {n} events used up"),
            Stop::Stalled { time, events, span, disk } => format!(
                "stalled at t = {time:.9} s: {events} events advanced simulated time by only {span:.3e} s \
                 (last event: disk {disk}); an inelastic collapse or a chatter that neither the TC model \
                 nor resting contact resolved{HERTZ_HINT}"
            ),
            Stop::Pinned { disk, time, events } => format!(
                "disk {disk} pinned at t = {time:.9} s: {events} predicted contacts in a row at one instant had \
                 zero normal speed while it is pushed into its partner (a disk pressed into a packing at one \
                 instant, against the bottom, a wall or resting disks: impulses cannot resolve it)"
            ),
            Stop::Collapse(e) => format!(
                "inelastic collapse at t = {:.9} s: disk {} made {} collisions in a row, each slower than \
                 the one two before, until double precision could no longer follow them (estimated \
                 accumulation at t = {:.9} s), at x = {:.3} d, z = {:.3} d",
                e.time_s, e.disks[0], e.collisions, e.accumulation_s, e.x_d, e.z_d
            ),
            Stop::Crowded { disk, time } => {
                format!("disk {disk} entered an overfull cell at t = {time:.9} s: disks overlap")
            }
            Stop::Escaped { disk, time } => format!("disk {disk} left the container at t = {time:.9} s"),
            Stop::Crawling { time, events, slowdown, disks, x_d, z_d } => {
                let named: Vec<String> =
                    disks.iter().map(|(i, share)| format!("{i} ({:.0} %)", 100.0 * share)).collect();
                format!(
                    "crawling at t = {time:.9} s: {events} events advanced simulated time {slowdown:.0} times slower \
                     than the run's own pace; most of them by disks {} near x = {x_d:.2} d, z = {z_d:.2} d: a \
                     chatter that neither the TC model nor resting contact resolved{HERTZ_HINT}",
                    named.join(", ")
                )
            }
            Stop::Interrupted { .. } => "interrupted".into(),
        }
    }
}
