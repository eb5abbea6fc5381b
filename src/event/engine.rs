//! The event-driven main loop: lazy per-disk times, one calendar entry per disk, cell crossings
//! as events, validity stamps on disk–disk predictions, and exact-time frames.
//!
//! A disk's stored state (position, velocity, spin at its own time `time`) changes only when it
//! collides; between collisions its trajectory is the exact parabola of free flight, so cell
//! crossings and frames read it without disturbing it.

use super::calendar::Calendar;
use super::cells::{Grid, GridMembers};
use super::collapse::{CollapseLog, CollapseRules, Episode, Impact, ROUND_OFF_ULPS, Recorded, Side};
use super::counters::{Counters, Ledger};
use super::instant::InstantList;
use super::pace::Pace;
use super::settle::{Body, Link, Tolerance, grazing_depth, settle};
use super::surfaces::SurfacePredictor;
use crate::initial::InitialDisk;
use crate::math::{Real, Vec2};
use crate::observer::{CollisionEvent, CollisionKind, Frame, Observer};
use crate::physics::collide::{Motion, disk_disk, disk_surface};
use crate::physics::energy::DiskProperties;
use crate::physics::restitution::{ConstantLaw, RestitutionLaw};
use crate::physics::tangential::{Frictionless, Tangential};
use crate::predict::cell_crossing::{Face, time_to_exit};
use crate::predict::disk_corner::{CornerPoint, time_to_corner};
use crate::predict::disk_disk::time_to_contact;
use crate::predict::disk_face::{FaceSpan, time_over_stretch, time_to_face};
use crate::predict::disk_line::time_to_vertical_wall;
use crate::predict::disk_plate::{VerticalMotion, time_to_surface_from_above, time_to_surface_from_below};
use crate::predict::disk_rider::{Rider, contact_with_rider};
use crate::predict::profile::{Feature, Profile, SquareWave};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// A normal speed at the round-off of the two velocities it is the difference of (their
/// largest components bound their magnitudes to within √2, which is all a round-off needs).
#[inline]
fn round_off(a: Vec2, b: Vec2) -> Real {
    ROUND_OFF_ULPS * Real::EPSILON * (a.abs().max() + b.abs().max())
}

/// A distance at the round-off of the positions `points` (16 ulps of their largest component).
#[inline]
fn positions_round_off(points: impl IntoIterator<Item = Vec2>) -> Real {
    ROUND_OFF_ULPS * Real::EPSILON * points.into_iter().map(|p| p.abs().max()).fold(0.0, Real::max)
}

/// Disks in one cluster settled at once at most (the touching disks beyond are left to
/// collide pair by pair).
const MAX_CLUSTER: usize = 1024;
/// Non-approaching contacts of one disk in a row at one instant that count as pinned.
const PINNED_STREAK: u32 = 1000;

/// One disk as the engine stores it: its state at its own last update time (one cache line).
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[repr(C, align(64))]
struct Disk {
    position: Vec2,
    velocity: Vec2,
    spin: Real,
    /// When `position` and `velocity` were stored; of a resting disk, when its horizontal
    /// reference was set (kept while its horizontal velocity is, so that disks sliding together
    /// stay apart to the bit).
    time: Real,
    /// Of a resting disk: the time up to which the bottom's work on it is in the ledger.
    booked: Real,
    /// Bumped at every collision; predictions that named an older stamp are stale.
    stamp: u32,
    cell: u32,
    slot: u32,
    /// What the disk rests on: `FREE` (in flight), `BOTTOM`, or the index of a resting disk.
    /// A resting disk moves with the container vertically: its stored `position.y` is its
    /// centre's height above the bottom's surface, and its stored `velocity.y` is unused.
    support: u32,
}

/// `Disk::support` of a disk in free flight.
const FREE: u32 = u32::MAX;
/// `Disk::support` of a disk resting on the bottom.
const BOTTOM: u32 = u32::MAX - 1;

impl Disk {
    /// Whether the disk rests on the bottom or on a resting disk.
    #[inline]
    fn riding(&self) -> bool {
        self.support != FREE
    }

    /// Position at `t` in free flight.
    #[inline]
    fn position_at(&self, t: Real, g: Real) -> Vec2 {
        let dt = t - self.time;
        Vec2::new(self.position.x + self.velocity.x * dt, self.position.y + (self.velocity.y - 0.5 * g * dt) * dt)
    }

    /// Velocity at `t` in free flight.
    #[inline]
    fn velocity_at(&self, t: Real, g: Real) -> Vec2 {
        Vec2::new(self.velocity.x, self.velocity.y - g * (t - self.time))
    }
}

/// What a disk's earliest predicted contact is with.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
enum Contact {
    Nothing,
    Disk {
        partner: u32,
        stamp: u32,
    },
    /// A disk resting on the bottom leaves it (the bottom's acceleration falls below −g).
    Takeoff,
    LeftWall,
    RightWall,
    /// The plate: the flat bottom, or a gap floor of a structured bottom.
    Bottom,
    Lid,
    /// A bump's top (structured bottom).
    Top,
    /// A vertical face of the structured bottom (index in `Profile::faces`).
    Face(u32),
    /// The convex corner on top of a face (index in `Profile::faces`).
    Corner(u32),
    /// A disk resting on a bump's top reaches its end.
    Edge,
}

/// A disk's next contact and next cell crossing; the calendar holds the earlier of the two.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
struct Plan {
    contact_time: Real,
    contact: Contact,
    crossing_time: Real,
    face: Face,
}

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
    /// crawl (see [`super::pace`]) that neither the TC model nor resting contact resolved.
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

/// The container and run parameters the engine needs, all SI.
#[derive(Debug, Clone, Copy)]
pub struct Setup {
    /// Disk properties.
    pub disk: DiskProperties,
    /// Gravity g ≥ 0 (m/s²), pointing down.
    pub gravity: Real,
    /// Inner width of the container.
    pub width: Real,
    /// Inner height of the container (bottom to lid).
    pub height: Real,
    /// Largest excursion of the container from its mean position (the drive's amplitude).
    pub amplitude: Real,
    /// Simulated time at which the run ends.
    pub end_time: Real,
    /// Times of the frames: the first, the spacing and the count.
    pub frames: (Real, Real, u64),
    /// Longest time a plan may look ahead: a disk whose plan finds nothing sooner is re-planned
    /// then, so a search cut short by its horizon is always resumed (one drive cycle).
    pub replan_interval: Real,
    /// Stop after this many events.
    pub max_events: Option<u64>,
    /// Events in a stall-detection window.
    pub stall_window: u64,
    /// A window covering less simulated time than this counts as a stall, in s.
    pub stall_span: Real,
    /// Check all pairs for overlap after every event (slow; for debugging).
    pub full_checks: bool,
    /// Collapse detection and the TC rule.
    pub collapse: CollapseRules,
    /// A disk landing on the bottom slower than this (m/s, relative) rests on it; 0: never.
    pub resting_speed: Real,
    /// Whether x (no side walls) and z (no bottom, no lid, no gravity) are periodic.
    pub periodic: (bool, bool),
    /// The structured bottom, in m (None: a flat bottom).
    pub structure: Option<SquareWave>,
}

/// The structured bottom as the engine uses it: the profile, and for each grid column the
/// features a disk whose centre is in that column can touch.
struct Structure {
    profile: Profile,
    features: Vec<Feature>,
    /// `features[columns[c].0 as usize..columns[c].1 as usize]` for column c.
    columns: Vec<(u32, u32)>,
}

impl Structure {
    fn new(shape: SquareWave, grid: &Grid, width: Real, radius: Real) -> Structure {
        let profile = Profile::new(shape, width);
        let mut features = Vec::new();
        let mut columns = Vec::with_capacity(grid.columns);
        for column in 0..grid.columns {
            let (xs, _) = grid.bounds(grid.index(column, 0));
            let start = features.len() as u32;
            features.extend(profile.features_in(xs.0, xs.1, radius));
            columns.push((start, features.len() as u32));
        }
        Structure { profile, features, columns }
    }

    #[inline]
    fn near(&self, column: usize) -> &[Feature] {
        let (a, b) = self.columns[column];
        &self.features[a as usize..b as usize]
    }
}

/// A cluster of touching disks being gathered to be settled at once (see `settle_cluster`).
#[derive(Default)]
struct Cluster {
    /// Its disks, in the order they joined.
    members: Vec<usize>,
    /// Each member's body and its place in `members`.
    place: HashMap<usize, (usize, usize)>,
    /// Free disks, stacks of resting disks (sliders) and the surfaces touched.
    bodies: Vec<Body>,
    links: Vec<Link>,
    /// The two disks of each link between disks.
    pairs: Vec<(usize, usize)>,
    /// The free disks touching the bottom (or a bump's top).
    floored: Vec<usize>,
}

/// The spacing of the grid on which resting disks keep their horizontal references: the ulp
/// of twice the width, a power of two at least the ulp of any x in the container, so that
/// every multiple of it there is exact and so is every sum of two. A stack of resting disks
/// moves as one (one displacement for all); rounded in each disk's own binade of x, that
/// displacement moved disks at x either side of 2⁻⁵ m by different amounts, over and over
/// (the paper scene at Γ = 0.9: a stack's disks 5.8e-11 d into each other after 20 cycles).
fn x_spacing(width: Real) -> Real {
    let binade = Real::from_bits((2.0 * width).to_bits() & 0x7ff0_0000_0000_0000);
    binade * Real::EPSILON
}

/// `x` rounded to the nearest multiple of `spacing` (a power of two: exact but for the rounding).
#[inline]
fn on_x_grid(x: Real, spacing: Real) -> Real {
    (x / spacing).round() * spacing
}

/// The engine, specialised to a restitution law, a tangential model, a drive and a calendar.
pub struct Engine<R, T, D, C> {
    law: R,
    tangential: T,
    drive: D,
    setup: Setup,
    disks: Vec<Disk>,
    plans: Vec<Plan>,
    grid: Grid,
    calendar: C,
    /// The spacing of the grid on which resting disks' horizontal references are kept (see
    /// [`x_spacing`]).
    x_spacing: Real,
    /// Rows whose disks can reach the bottom, and the first row whose disks can reach the lid
    /// (none of either when z is periodic).
    bottom_rows: usize,
    lid_row: usize,
    /// Columns whose disks can reach the left and right walls (none when x is periodic).
    wall_columns: (usize, usize),
    /// The box's periods, and half of them (+∞ on an axis that is not periodic, which makes
    /// the nearest image a no-op there without a branch).
    period: Vec2,
    half_period: Vec2,
    now: Real,
    frames_taken: u64,
    /// The disk of the most recent disk event (named when a stall is reported).
    last_disk: usize,
    /// The latest run of non-approaching contacts: disk, time, count.
    receding_streak: (usize, Real, u32),
    /// Pairs (i, stamp of i, j, stamp of j; i < j) found touching now with an approach too
    /// slow for their impulse to change either stored motion (see `collide_pair`).
    null_pairs: InstantList<(u32, u32, u32, u32)>,
    /// Feet of the stacks that met slower than the resting speed now, each with its group
    /// (named after one of its feet): a group slides on as one (`collide_stacks`).
    merged: InstantList<(u32, u32)>,
    /// Counts by event kind.
    pub counters: Counters,
    /// The energy ledger (closed by `finish`).
    pub ledger: Ledger,
    /// Deepest overlap seen, in metres (0 if none).
    pub max_overlap: Real,
    /// Collapse episodes and TC collisions.
    pub collapse: CollapseLog,
    /// The structured bottom (None: flat).
    structure: Option<Structure>,
    /// Start of the current stall-detection window: events then, and the time.
    window_start: (u64, Real),
    /// Whether time advances at the run's own pace.
    pace: Pace,
}

/// Everything of an engine that changes as it runs, exactly: with the scene (which gives the
/// rest) it continues the run bit for bit (a checkpoint).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct EngineState {
    disks: Vec<Disk>,
    plans: Vec<Plan>,
    grid: GridMembers,
    /// The calendar's time of every key.
    calendar: Vec<Real>,
    now: Real,
    frames_taken: u64,
    last_disk: usize,
    receding_streak: (usize, Real, u32),
    null_pairs: InstantList<(u32, u32, u32, u32)>,
    merged: InstantList<(u32, u32)>,
    counters: Counters,
    ledger: Ledger,
    max_overlap: Real,
    collapse: CollapseLog,
    window_start: (u64, Real),
    pace: Pace,
}

impl EngineState {
    /// Simulated time of the state, in s.
    pub fn time(&self) -> Real {
        self.now
    }
}

impl<R, T, D, C> Engine<R, T, D, C>
where
    R: RestitutionLaw,
    T: Tangential,
    D: SurfacePredictor,
    C: Calendar,
{
    /// An engine at t = 0 with the given disks, every prediction made.
    pub fn new(law: R, tangential: T, drive: D, setup: Setup, initial: &[InitialDisk]) -> Self {
        let d = 2.0 * setup.disk.radius;
        let grid = Grid::new(setup.width, -setup.amplitude, setup.height + setup.amplitude, d, setup.periodic);
        // A structured bottom raises the band of rows that can reach the bottom by its height.
        let raised = setup.structure.map_or(0.0, |s| s.height);
        let reach_bottom = setup.amplitude + setup.disk.radius + raised;
        let mut bottom_rows = (((reach_bottom - grid.bottom) / grid.cell_height).floor() as usize + 1).min(grid.rows);
        let reach_lid = setup.height - setup.amplitude - setup.disk.radius;
        let mut lid_row = (((reach_lid - grid.bottom) / grid.cell_height).floor().max(0.0) as usize).min(grid.rows - 1);
        if setup.periodic.1 {
            (bottom_rows, lid_row) = (0, usize::MAX);
        }
        let wall_columns = if setup.periodic.0 { (usize::MAX, usize::MAX) } else { (0, grid.columns - 1) };
        let half = |periodic: bool, length: Real| if periodic { 0.5 * length } else { Real::INFINITY };
        let n = initial.len();
        let structure = setup.structure.map(|shape| Structure::new(shape, &grid, setup.width, setup.disk.radius));
        let mut engine = Engine {
            law,
            tangential,
            drive,
            setup,
            disks: Vec::with_capacity(n),
            plans: Vec::with_capacity(n),
            grid,
            calendar: C::with_keys(n + 2),
            x_spacing: x_spacing(setup.width),
            bottom_rows,
            lid_row,
            wall_columns,
            period: Vec2::new(setup.width, setup.height),
            half_period: Vec2::new(half(setup.periodic.0, setup.width), half(setup.periodic.1, setup.height)),
            now: 0.0,
            frames_taken: 0,
            last_disk: 0,
            receding_streak: (usize::MAX, Real::NAN, 0),
            null_pairs: InstantList::default(),
            merged: InstantList::default(),
            counters: Counters::default(),
            ledger: Ledger::default(),
            max_overlap: 0.0,
            collapse: CollapseLog::new(setup.collapse, n),
            structure,
            window_start: (0, 0.0),
            pace: Pace::new(n),
        };
        for (i, start) in initial.iter().enumerate() {
            let (column, row) = engine.grid.locate(start.position.x, start.position.y);
            let cell = engine.grid.index(column, row);
            let slot = engine.grid.insert(cell, i as u32).expect("validated initial disks do not overlap");
            engine.disks.push(Disk {
                position: start.position,
                velocity: start.velocity,
                spin: start.spin,
                time: 0.0,
                booked: 0.0,
                stamp: 0,
                cell: cell as u32,
                slot,
                support: FREE,
            });
            engine.plans.push(Plan {
                contact_time: Real::INFINITY,
                contact: Contact::Nothing,
                crossing_time: Real::INFINITY,
                face: Face::Top,
            });
        }
        for i in 0..n {
            engine.predict(i);
        }
        engine.ledger.initial_j = engine.energy_at(0.0);
        let (first_frame, _, count) = setup.frames;
        if count > 0 {
            engine.calendar.set(n, first_frame);
        }
        engine.calendar.set(n + 1, setup.end_time);
        engine
    }

    /// Number of disks.
    pub fn len(&self) -> usize {
        self.disks.len()
    }

    /// Whether there are no disks.
    pub fn is_empty(&self) -> bool {
        self.disks.is_empty()
    }

    /// The current simulated time.
    pub fn now(&self) -> Real {
        self.now
    }

    /// The engine's changing state, exactly (for a checkpoint).
    pub fn save(&self) -> EngineState {
        EngineState {
            disks: self.disks.clone(),
            plans: self.plans.clone(),
            grid: self.grid.save(),
            calendar: (0..self.disks.len() + 2).map(|key| self.calendar.time_of(key)).collect(),
            now: self.now,
            frames_taken: self.frames_taken,
            last_disk: self.last_disk,
            receding_streak: self.receding_streak,
            null_pairs: self.null_pairs.clone(),
            merged: self.merged.clone(),
            counters: self.counters,
            ledger: self.ledger,
            max_overlap: self.max_overlap,
            collapse: self.collapse.clone(),
            window_start: self.window_start,
            pace: self.pace.clone(),
        }
    }

    /// Puts back a state saved by [`Engine::save`] from an engine of the same scene.
    pub fn restore(&mut self, state: EngineState) -> Result<(), String> {
        let n = self.disks.len();
        if state.disks.len() != n || state.plans.len() != n || state.calendar.len() != n + 2 {
            return Err(format!("the scene has {n} disks, the checkpoint {}", state.disks.len()));
        }
        self.grid.restore(state.grid)?;
        for (key, &time) in state.calendar.iter().enumerate() {
            self.calendar.set(key, time);
        }
        self.disks = state.disks;
        self.plans = state.plans;
        self.now = state.now;
        self.frames_taken = state.frames_taken;
        self.last_disk = state.last_disk;
        self.receding_streak = state.receding_streak;
        self.null_pairs = state.null_pairs;
        self.merged = state.merged;
        self.counters = state.counters;
        self.ledger = state.ledger;
        self.max_overlap = state.max_overlap;
        self.collapse = state.collapse;
        self.window_start = state.window_start;
        self.pace = state.pace;
        Ok(())
    }

    /// Runs until the end time, the event budget or a stall; `tick` is called every 65 536
    /// events with the current time (for progress display).
    pub fn run(&mut self, observer: &mut dyn Observer, tick: &mut dyn FnMut(Real)) -> Stop {
        self.run_until(observer, tick, Real::INFINITY, &|| false).expect("a run without a pause ends")
    }

    /// Runs as [`Engine::run`] but pauses (returns None) before the first event at or after
    /// `pause_at` other than the end, or when `interrupted()` says so (asked every 4096
    /// events): a paused engine continues exactly where it stopped, saved or not.
    pub fn run_until(
        &mut self,
        observer: &mut dyn Observer,
        tick: &mut dyn FnMut(Real),
        pause_at: Real,
        interrupted: &dyn Fn() -> bool,
    ) -> Option<Stop> {
        let n = self.disks.len();
        loop {
            let (key, time) = self.calendar.first();
            debug_assert!(time >= self.now, "time went backwards: {time} < {}", self.now);
            if time >= pause_at && key != n + 1 {
                return None;
            }
            self.now = time;
            if key == n + 1 {
                return Some(Stop::Completed);
            }
            self.counters.total += 1;
            if key == n {
                self.take_frame(observer);
            } else {
                self.last_disk = key;
                self.pace.hit(key);
                let plan = self.plans[key];
                if plan.crossing_time < plan.contact_time {
                    if let Err(stop) = self.cross(key) {
                        return Some(stop);
                    }
                } else if let Err(stop) = self.contact(key, plan.contact, observer) {
                    return Some(stop);
                }
            }
            if self.setup.full_checks {
                self.check_all_pairs();
            }
            let total = self.counters.total;
            if Some(total) == self.setup.max_events {
                return Some(Stop::EventBudget(total));
            }
            if total - self.window_start.0 >= self.setup.stall_window {
                let span = self.now - self.window_start.1;
                if span < self.setup.stall_span {
                    return Some(Stop::Stalled {
                        time: self.now,
                        events: total - self.window_start.0,
                        span,
                        disk: self.last_disk,
                    });
                }
                if let Some(crawl) = self.pace.judge(total - self.window_start.0, span) {
                    let d = 2.0 * self.setup.disk.radius;
                    let first = crawl.disks.first().map_or(self.last_disk, |&(i, _)| i);
                    let at = self.position_of(&self.disks[first], self.now) / d;
                    return Some(Stop::Crawling {
                        time: self.now,
                        events: u64::from(super::pace::SLOW_WINDOWS) * (total - self.window_start.0),
                        slowdown: crawl.slowdown,
                        disks: crawl.disks,
                        x_d: at.x,
                        z_d: at.y,
                    });
                }
                self.window_start = (total, self.now);
            }
            if total & 0xFFF == 0 {
                if total & 0xFFFF == 0 {
                    tick(self.now);
                }
                if interrupted() {
                    return None;
                }
            }
        }
    }

    /// Position of `disk` at `t`: free flight, or resting (carried by the bottom).
    #[inline]
    fn position_of(&self, disk: &Disk, t: Real) -> Vec2 {
        if disk.riding() {
            Vec2::new(disk.position.x + disk.velocity.x * (t - disk.time), self.drive.height(t) + disk.position.y)
        } else {
            disk.position_at(t, self.setup.gravity)
        }
    }

    /// Velocity of `disk` at `t`: free flight, or resting (carried by the bottom).
    #[inline]
    fn velocity_of(&self, disk: &Disk, t: Real) -> Vec2 {
        if disk.riding() {
            Vec2::new(disk.velocity.x, self.drive.velocity(t))
        } else {
            disk.velocity_at(t, self.setup.gravity)
        }
    }

    /// The nearest periodic image of a separation shorter than one period (the separation
    /// itself on a walled axis).
    #[inline]
    fn nearest_image(&self, dr: Vec2) -> Vec2 {
        let fold = |x: Real, period: Real, half: Real| {
            x - period * Real::from(u8::from(x > half)) + period * Real::from(u8::from(x < -half))
        };
        Vec2::new(fold(dr.x, self.period.x, self.half_period.x), fold(dr.y, self.period.y, self.half_period.y))
    }

    /// Positions, velocities and spins of every disk at `t` (≥ every disk's own time).
    pub fn state_at(&self, t: Real) -> Vec<(Vec2, Vec2, Real)> {
        self.disks.iter().map(|disk| (self.position_of(disk, t), self.velocity_of(disk, t), disk.spin)).collect()
    }

    /// Total kinetic plus potential energy at `t`.
    pub fn energy_at(&self, t: Real) -> Real {
        let g = self.setup.gravity;
        self.disks
            .iter()
            .map(|disk| self.setup.disk.energy(self.position_of(disk, t).y, self.velocity_of(disk, t), disk.spin, g))
            .sum()
    }

    /// Closes the energy ledger at the current time.
    pub fn finish(&mut self) {
        let t = self.now;
        let riding_work: Real =
            self.disks.iter().filter(|disk| disk.riding()).map(|disk| self.riding_work(disk, t)).sum();
        self.ledger.wall_work_j += riding_work;
        for disk in self.disks.iter_mut().filter(|disk| disk.riding()) {
            disk.booked = t;
        }
        let final_energy = self.energy_at(t);
        self.ledger.close(final_energy);
    }

    /// Work done by the bottom (through its supports) on a resting disk from its booked time
    /// to `t`: the change of its vertical kinetic and potential energy (its horizontal
    /// motion is untouched).
    fn riding_work(&self, disk: &Disk, t: Real) -> Real {
        let (m, g, offset) = (self.setup.disk.mass, self.setup.gravity, disk.position.y);
        let vertical = |time: Real| {
            let speed = self.drive.velocity(time);
            0.5 * m * speed * speed + m * g * (self.drive.height(time) + offset)
        };
        vertical(t) - vertical(disk.booked)
    }

    /// Remakes disk `i`'s whole plan at the current time.
    fn predict(&mut self, i: usize) {
        let t = self.now;
        let disk = self.disks[i];
        let (position, velocity) = (self.position_of(&disk, t), self.velocity_of(&disk, t));
        let (crossing, face) = self.crossing(&disk, position, velocity);
        let mut plan =
            Plan { contact_time: Real::INFINITY, contact: Contact::Nothing, crossing_time: t + crossing, face };
        let (column, row) = self.grid.coordinates(disk.cell as usize);
        let (c, r) = (column as isize, row as isize);
        self.scan_partners(i, position, velocity, (c - 1, c + 1), (r - 1, r + 1), &mut plan);
        self.boundaries(i, position, velocity, &mut plan);
        self.schedule(i, plan);
    }

    /// Stores disk `i`'s plan and puts its earlier event in the calendar; a plan that sees
    /// nothing within the re-planning interval gets a re-planning event instead.
    #[inline]
    fn schedule(&mut self, i: usize, mut plan: Plan) {
        let replan = self.now + self.setup.replan_interval;
        if plan.contact_time.min(plan.crossing_time) > replan {
            plan.contact_time = replan;
            plan.contact = Contact::Nothing;
        }
        self.plans[i] = plan;
        self.calendar.set(i, plan.contact_time.min(plan.crossing_time));
    }

    /// Time until the disk's centre (now at `position`) leaves its cell, and through which face.
    #[inline]
    fn crossing(&self, disk: &Disk, position: Vec2, velocity: Vec2) -> (Real, Face) {
        let (xs, zs) = self.grid.bounds(disk.cell as usize);
        if !disk.riding() {
            return time_to_exit(position.x, position.y, velocity.x, velocity.y, self.setup.gravity, xs, zs);
        }
        // Riding: horizontally linear; vertically the bottom carries the centre through a face.
        let mut exit = time_to_exit(position.x, position.y, velocity.x, 0.0, 0.0, xs, zs);
        let carrier = self.drive.surface(self.now, disk.position.y);
        let horizon = exit.0.min(self.setup.replan_interval);
        let face_at = |z| VerticalMotion { z, vz: 0.0, g: 0.0 };
        if let Some(up) = time_to_surface_from_above(&carrier, &face_at(zs.1), 0.0, horizon)
            && up < exit.0
        {
            exit = (up, Face::Top);
        }
        if let Some(down) = time_to_surface_from_below(&carrier, &face_at(zs.0), 0.0, horizon)
            && down < exit.0
        {
            exit = (down, Face::Bottom);
        }
        exit
    }

    /// Lowers `plan`'s contact to the earliest disk–disk contact with disks in the block.
    #[inline]
    fn scan_partners(
        &self,
        i: usize,
        position: Vec2,
        velocity: Vec2,
        columns: (isize, isize),
        rows: (isize, isize),
        plan: &mut Plan,
    ) {
        let t = self.now;
        let g = self.setup.gravity;
        let sigma = 2.0 * self.setup.disk.radius;
        let riding = self.disks[i].riding();
        // Hoisted so that walled scenes skip the nearest image (a perfectly predicted branch).
        let periodic = self.setup.periodic.0 || self.setup.periodic.1;
        let (cells, count) = self.grid.block(columns, rows);
        for &cell in &cells[..count] {
            for &j in self.grid.members(cell) {
                let j = j as usize;
                if j == i {
                    continue;
                }
                let other = &self.disks[j];
                let contact = if riding || other.riding() {
                    self.contact_with_rider(i, position, velocity, other, plan)
                } else {
                    // Both free: relative motion is linear, even under gravity.
                    let (other_position, other_velocity) = (other.position_at(t, g), other.velocity_at(t, g));
                    let raw = other_position - position;
                    let dr = if periodic { self.nearest_image(raw) } else { raw };
                    let dv = other_velocity - velocity;
                    let contact = time_to_contact(dr, dv, sigma);
                    if contact.is_some()
                        && self.meets_as_null([position, other_position], [velocity, other_velocity], dr, dv)
                    {
                        continue;
                    }
                    contact
                };
                if let Some(tau) = contact {
                    let when = t + tau;
                    if when < plan.contact_time && !(when == t && self.is_null_pair(i, j)) {
                        plan.contact_time = when;
                        plan.contact = Contact::Disk { partner: j as u32, stamp: other.stamp };
                    }
                }
            }
        }
    }

    /// Whether two free disks (at `positions`, with `velocities` now), apart by `dr` and
    /// closing with relative velocity `dv`, would meet as a null contact whenever they
    /// came up (see `collide_pair`): closing at the round-off of their speeds, or so nearly
    /// tangentially that they would overlap by less than the round-off of their positions
    /// (σ sin² bounds the grazing depth, sin = the normal part of `dv` over |dv|). Such a pair
    /// is not searched until either changes: in a settled cluster moving as one it cost an
    /// event per pair and change, found receding.
    #[inline]
    fn meets_as_null(&self, positions: [Vec2; 2], velocities: [Vec2; 2], dr: Vec2, dv: Vec2) -> bool {
        let b2 = dr.dot(&dv).powi(2);
        let dr2 = dr.norm_squared();
        let round = round_off(velocities[0], velocities[1]);
        let depth = positions_round_off(positions);
        b2 <= round * round * dr2 || 2.0 * self.setup.disk.radius * b2 <= depth * dr2 * dv.norm_squared()
    }

    /// Time until disk `i` (at `position`, `velocity` now) touches `other` when one of them
    /// rides the bottom; kept out of line so that the common free–free scan stays tight.
    #[inline(never)]
    fn contact_with_rider(&self, i: usize, position: Vec2, velocity: Vec2, other: &Disk, plan: &Plan) -> Option<Real> {
        let t = self.now;
        let sigma = 2.0 * self.setup.disk.radius;
        let (other_position, other_velocity) = (self.position_of(other, t), self.velocity_of(other, t));
        let dr = self.nearest_image(other_position - position);
        let riding = self.disks[i].riding();
        if riding == other.riding() {
            // Both carried by the bottom: relative motion is horizontal and linear.
            return time_to_contact(dr, other_velocity - velocity, sigma);
        }
        // Not cut at the crossing: after a crossing only the new cells are scanned, so a contact
        // with a disk in a cell that stays adjacent must be found now.
        let horizon = plan.contact_time.min(t + self.setup.replan_interval) - t;
        let ((free_p, free_v), rider, offset) = if riding {
            ((position + dr, other_velocity), Rider { x: position.x, vx: velocity.x }, self.disks[i].position.y)
        } else {
            ((position, velocity), Rider { x: position.x + dr.x, vx: other_velocity.x }, other.position.y)
        };
        let carrier = self.drive.surface(t, offset);
        contact_with_rider(free_p, free_v, self.setup.gravity, rider, &carrier, sigma, horizon).time
    }

    /// Lowers `plan`'s contact to the earliest contact with the walls, bottom or lid that the
    /// disk's cell can reach before its next crossing (and within the re-planning interval).
    #[inline]
    fn boundaries(&self, i: usize, position: Vec2, velocity: Vec2, plan: &mut Plan) {
        let t = self.now;
        let r = self.setup.disk.radius;
        let (column, row) = self.grid.coordinates(self.disks[i].cell as usize);
        let consider = |tau: Option<Real>, contact: Contact, plan: &mut Plan| {
            if let Some(tau) = tau
                && t + tau < plan.contact_time
            {
                plan.contact_time = t + tau;
                plan.contact = contact;
            }
        };
        if column == self.wall_columns.0 {
            consider(time_to_vertical_wall(position.x, velocity.x, r, 0.0, true), Contact::LeftWall, plan);
        }
        if column == self.wall_columns.1 {
            consider(
                time_to_vertical_wall(position.x, velocity.x, r, self.setup.width, false),
                Contact::RightWall,
                plan,
            );
        }
        if self.disks[i].riding() {
            // A disk resting on another leaves when its support does.
            if self.disks[i].support == BOTTOM {
                consider(Some(self.takeoff_after(t) - t), Contact::Takeoff, plan);
            }
            if let Some(structure) = &self.structure
                && row < self.bottom_rows
            {
                self.rider_meets_structure(i, structure.near(column), &structure.profile, position, velocity, plan);
            }
            return;
        }
        let vertical = VerticalMotion { z: position.y, vz: velocity.y, g: self.setup.gravity };
        // Cut at the crossing: boundaries are searched again after every crossing.
        let horizon = plan.contact_time.min(plan.crossing_time).min(t + self.setup.replan_interval) - t;
        if row < self.bottom_rows {
            match &self.structure {
                None => consider(self.drive.time_to_bottom(t, vertical, r, 0.0, horizon), Contact::Bottom, plan),
                Some(structure) => self.meets_structure(structure.near(column), position, velocity, horizon, plan),
            }
        }
        if row >= self.lid_row {
            consider(self.drive.time_to_lid(t, vertical, r, self.setup.height, horizon), Contact::Lid, plan);
        }
    }

    /// Lowers `plan`'s contact to the earliest contact of a free disk (at `position`, `velocity`
    /// now) with the structured bottom's `features` within `horizon`: each flat stretch searched
    /// like the plate while the centre is over it, each face while the centre is between its
    /// floor and top, each corner by the guaranteed root finder.
    #[inline(never)]
    fn meets_structure(&self, features: &[Feature], position: Vec2, velocity: Vec2, horizon: Real, plan: &mut Plan) {
        let t = self.now;
        let (r, g) = (self.setup.disk.radius, self.setup.gravity);
        let height = self.structure.as_ref().map_or(0.0, |s| s.profile.shape.height);
        for &feature in features {
            let (tau, contact) = match feature {
                Feature::Stretch { left, right, level } => {
                    let Some((start, end)) = time_over_stretch(position.x, velocity.x, left, right, horizon) else {
                        continue;
                    };
                    let motion = VerticalMotion {
                        z: position.y + (velocity.y - 0.5 * g * start) * start,
                        vz: velocity.y - g * start,
                        g,
                    };
                    let tau = self.drive.time_to_bottom(t + start, motion, r, level, end - start).map(|s| start + s);
                    (tau, if level == 0.0 { Contact::Bottom } else { Contact::Top })
                }
                Feature::Face { index, x, bump_on_right } => {
                    let face = FaceSpan { x, height, from_left: bump_on_right };
                    let tau = time_to_face(position, velocity, g, face, &self.drive.surface(t, 0.0), r);
                    (tau.filter(|&tau| tau <= horizon), Contact::Face(index))
                }
                Feature::Corner { index, x } => {
                    let bump_on_right = self.structure.as_ref().is_some_and(|s| s.profile.faces[index as usize].1);
                    let corner = CornerPoint { x, bump_on_right };
                    let surface = self.drive.surface(t, height);
                    (time_to_corner(position, velocity, g, corner, &surface, r, horizon), Contact::Corner(index))
                }
            };
            if let Some(tau) = tau
                && t + tau < plan.contact_time
            {
                plan.contact_time = t + tau;
                plan.contact = contact;
            }
        }
    }

    /// Lowers `plan`'s contact to the earliest contact of resting disk `i` (carried by the
    /// bottom: relative to the profile it moves horizontally, in a straight line) with the
    /// structure: a face (its centre between floor and top), a corner (its centre above the
    /// tops), or, for a disk resting on a top, the top's end.
    #[inline(never)]
    fn rider_meets_structure(
        &self,
        i: usize,
        features: &[Feature],
        profile: &Profile,
        position: Vec2,
        velocity: Vec2,
        plan: &mut Plan,
    ) {
        let t = self.now;
        let r = self.setup.disk.radius;
        let (offset, height) = (self.disks[i].position.y, profile.shape.height);
        let mut consider = |tau: Option<Real>, contact: Contact| {
            if let Some(tau) = tau
                && t + tau < plan.contact_time
            {
                plan.contact_time = t + tau;
                plan.contact = contact;
            }
        };
        for &feature in features {
            match feature {
                Feature::Face { index, x, bump_on_right } if offset <= height => {
                    let on_side = if bump_on_right { position.x < x } else { position.x > x };
                    if on_side {
                        consider(
                            time_to_vertical_wall(position.x, velocity.x, r, x, !bump_on_right),
                            Contact::Face(index),
                        );
                    }
                }
                // Only a disk whose centre is less than r above the tops can meet a corner
                // (one resting on a top touches its corner only tangentially, at its end).
                Feature::Corner { index, x } if offset > height && offset < height + r * (1.0 - 1e-9) => {
                    let dr = Vec2::new(x - position.x, height - offset);
                    consider(time_to_contact(dr, Vec2::new(-velocity.x, 0.0), r), Contact::Corner(index));
                }
                _ => {}
            }
        }
        if self.disks[i].support == BOTTOM && offset > height {
            // Resting on a top: it reaches the top's end.
            let (left, right, _) = profile.stretch_at(position.x);
            let edge = if velocity.x > 0.0 && right < profile.width {
                Some((right - position.x).max(0.0) / velocity.x)
            } else if velocity.x < 0.0 && left > 0.0 {
                Some((left - position.x).min(0.0) / velocity.x)
            } else {
                None
            };
            consider(edge, Contact::Edge);
        }
    }

    /// The takeoff time after `t`, moved on by a few ulps if needed so that the bottom's
    /// acceleration is strictly below −g there: at the exact root the gap to a disk leaving
    /// it has a triple zero, which the root finder would report as a touch at once.
    fn takeoff_after(&self, t: Real) -> Real {
        let g = self.setup.gravity;
        let mut takeoff = self.drive.takeoff_after(t, g);
        for _ in 0..64 {
            if !takeoff.is_finite() || self.drive.acceleration(takeoff) < -g {
                break;
            }
            takeoff = takeoff.next_up();
        }
        takeoff
    }

    /// Moves disk `i` into the neighbouring cell its plan names and updates its plan: a still
    /// valid contact is kept, and only the newly adjacent cells and the boundaries are scanned.
    fn cross(&mut self, i: usize) -> Result<(), Stop> {
        self.counters.cell_crossing += 1;
        let disk = self.disks[i];
        let plan = self.plans[i];
        let (column, row) = self.grid.coordinates(disk.cell as usize);
        let (dc, dr) = match plan.face {
            Face::Left => (-1, 0),
            Face::Right => (1, 0),
            Face::Bottom => (0, -1),
            Face::Top => (0, 1),
        };
        let (nc, nr) = (column as isize + dc, row as isize + dr);
        let (Some(wrapped_column), Some(wrapped_row)) = (
            self.grid.wrap(nc, self.grid.columns, self.setup.periodic.0),
            self.grid.wrap(nr, self.grid.rows, self.setup.periodic.1),
        ) else {
            return Err(Stop::Escaped { disk: i, time: self.now });
        };
        // Through a periodic face: the stored state moves by one period (the motion is the same).
        let shift = Vec2::new(
            (wrapped_column as isize - nc) as Real / self.grid.columns as Real,
            (wrapped_row as isize - nr) as Real / self.grid.rows as Real,
        );
        self.disks[i].position += shift.component_mul(&self.period);
        let (nc, nr) = (wrapped_column as isize, wrapped_row as isize);
        if let Some(moved) = self.grid.remove(disk.cell as usize, disk.slot) {
            self.disks[moved as usize].slot = disk.slot;
        }
        let cell = self.grid.index(nc as usize, nr as usize);
        self.disks[i].slot = self.grid.insert(cell, i as u32).ok_or(Stop::Crowded { disk: i, time: self.now })?;
        self.disks[i].cell = cell as u32;
        if let Contact::Disk { partner, stamp } = plan.contact
            && self.disks[partner as usize].stamp != stamp
        {
            self.predict(i);
            return Ok(());
        }
        let t = self.now;
        let disk = self.disks[i];
        let (position, velocity) = (self.position_of(&disk, t), self.velocity_of(&disk, t));
        let (crossing, face) = self.crossing(&disk, position, velocity);
        let mut plan = Plan { crossing_time: t + crossing, face, ..plan };
        // The strip that became adjacent: one step further in the direction of the crossing.
        let strip = |k: isize, step: isize| if step == 0 { (k - 1, k + 1) } else { (k + step, k + step) };
        let (columns, rows) = (strip(nc, dc), strip(nr, dr));
        self.scan_partners(i, position, velocity, columns, rows, &mut plan);
        self.boundaries(i, position, velocity, &mut plan);
        self.schedule(i, plan);
        Ok(())
    }

    /// Handles disk `i`'s predicted contact, or remakes its plan if the prediction is stale.
    fn contact(&mut self, i: usize, contact: Contact, observer: &mut dyn Observer) -> Result<(), Stop> {
        match contact {
            Contact::Nothing => {
                self.counters.replan += 1;
                self.predict(i);
                Ok(())
            }
            Contact::Disk { partner, stamp } => {
                let j = partner as usize;
                if self.disks[j].stamp == stamp {
                    self.collide_pair(i, j, observer)
                } else {
                    self.counters.stale += 1;
                    self.predict(i);
                    Ok(())
                }
            }
            Contact::Takeoff => {
                self.take_off(i);
                observer.takeoff(i, self.now);
                Ok(())
            }
            Contact::Edge => {
                if self.reach_edge(i) {
                    observer.takeoff(i, self.now);
                }
                Ok(())
            }
            surface => self.collide_surface(i, surface, observer),
        }
    }

    /// Disk `i`, resting on a bump's top, reaches its end (the corner). Fast enough to leave the
    /// corner (|v_x|² > r (g + A ω²), so that it cannot touch it again before it collides:
    /// `disk_corner`), it flies off freely; slower, it would roll over the corner, which hard
    /// disks cannot do, and it stops there instead (with the disks resting on it), like a stack
    /// too slow at a wall: a regularisation, like static friction. Returns whether it left.
    fn reach_edge(&mut self, i: usize) -> bool {
        let motion = self.bring_to_now(i);
        self.rebase(i);
        let faces = &self.structure.as_ref().expect("edges belong to a structured bottom").profile.faces;
        let x = self.disks[i].position.x;
        let k = faces.partition_point(|f| f.0 < x);
        let edge = [k.saturating_sub(1), k.min(faces.len() - 1)]
            .into_iter()
            .map(|k| faces[k].0)
            .min_by(|a, b| (a - x).abs().total_cmp(&(b - x).abs()))
            .expect("a top with an end has a face");
        self.disks[i].position.x = edge;
        let vx = motion.velocity.x;
        let reach = self.setup.disk.radius * (self.setup.gravity + self.drive.max_acceleration());
        if vx * vx > reach * (1.0 + 1e-6) {
            self.set_motion(i, motion);
            self.counters.takeoff += 1;
            self.predict(i);
            return true;
        }
        let stack = self.stack_of(i);
        for &j in &stack {
            self.bring_to_now(j);
            let vx = self.disks[j].velocity.x;
            self.ledger.dissipated_j += 0.5 * self.setup.disk.mass * vx * vx;
            self.slide(j, 0.0);
        }
        self.counters.halt += 1;
        for &j in &stack {
            self.predict(j);
        }
        false
    }

    /// A disk resting on the bottom leaves it and flies freely from its riding state.
    fn take_off(&mut self, i: usize) {
        let motion = self.bring_to_now(i);
        self.set_motion(i, motion);
        self.counters.takeoff += 1;
        self.predict(i);
    }

    /// Counts a predicted contact of disk `i` found not approaching when it came up. Many in a
    /// row at one instant mean the disk is pinned: touching with zero normal speed while pushed
    /// in (a disk resting on another), which impulses cannot resolve; the run stops then.
    fn note_receding(&mut self, i: usize) -> Result<(), Stop> {
        self.counters.receding += 1;
        let (disk, time, count) = self.receding_streak;
        self.receding_streak = if disk == i && time == self.now { (i, time, count + 1) } else { (i, self.now, 1) };
        if self.receding_streak.2 >= PINNED_STREAK {
            return Err(Stop::Pinned { disk: i, time: self.now, events: PINNED_STREAK });
        }
        Ok(())
    }

    /// Books `impact`, a collision of the given disks (one: with the container), for collapse
    /// detection; an episode is filed, and stops the run if the scene says so.
    fn watch_collapse(&mut self, disks: &[usize], impact: Impact) -> Result<(), Stop> {
        let now = self.now;
        for (k, &i) in disks.iter().enumerate() {
            let partner = (disks.len() == 2).then(|| disks[1 - k]);
            let touching_previous = self
                .collapse
                .previous_partner(i)
                .is_some_and(|previous| Some(previous) != partner && self.touching(i, previous));
            let side = Side { disk: i, partner, touching_previous };
            if let Some(recorded) = self.collapse.record(side, now, impact) {
                let episode = self.episode(i, recorded, impact.regularised);
                self.collapse.file(episode.clone());
                if self.collapse.rules().stop {
                    return Err(Stop::Collapse(episode));
                }
            }
        }
        Ok(())
    }

    /// Whether free disks `i` and `j` (brought to now, touching along `n`) close so nearly
    /// tangentially that, left alone, they would overlap by less than `depth` (the round-off of
    /// their positions) before they separate: to working precision they do not approach (a
    /// null contact, exact while neither changes: their relative motion is straight).
    fn grazes(&self, i: usize, j: usize, n: Vec2, a: Vec2, b: Vec2, depth: Real) -> bool {
        let approach = (a - b).dot(&n);
        if self.disks[i].riding() || self.disks[j].riding() || approach <= 0.0 {
            return false;
        }
        grazing_depth(approach, b - a, 2.0 * self.setup.disk.radius) <= depth
    }

    /// Pair (i, j), touching at no approach to working precision, is not searched again at this
    /// instant unless one of them changes (see `null_pairs`); both are predicted again, and the
    /// non-event of disk `noted` counts as `receding`.
    fn null_contact(&mut self, (i, j): (usize, usize), noted: usize) -> Result<(), Stop> {
        self.note_null_pair(i, j);
        self.note_receding(noted)?;
        self.predict(i);
        self.predict(j);
        Ok(())
    }

    /// Whether disks `i` and `j` touch now to the round-off of their positions.
    #[inline(never)]
    fn touching(&self, i: usize, j: usize) -> bool {
        let (p, q) = (self.position_of(&self.disks[i], self.now), self.position_of(&self.disks[j], self.now));
        let gap = self.nearest_image(q - p).norm() - 2.0 * self.setup.disk.radius;
        gap <= positions_round_off([p, q])
    }

    /// The episode completed by disk `i` now: it and its neighbours in an accumulating run too.
    fn episode(&self, i: usize, recorded: Recorded, regularised: bool) -> Episode {
        let d = 2.0 * self.setup.disk.radius;
        let position = self.position_of(&self.disks[i], self.now);
        let (column, row) = self.grid.coordinates(self.disks[i].cell as usize);
        let (c, r) = (column as isize, row as isize);
        let mut disks = vec![i];
        let (cells, count) = self.grid.block((c - 1, c + 1), (r - 1, r + 1));
        for &cell in &cells[..count] {
            for &j in self.grid.members(cell) {
                if j as usize != i && self.collapse.run(j as usize) > 0 {
                    disks.push(j as usize);
                }
            }
        }
        Episode {
            time_s: self.now,
            disks,
            x_d: position.x / d,
            z_d: position.y / d,
            collisions: recorded.run,
            accumulation_s: recorded.accumulation,
            regularised,
        }
    }

    /// Brings disk `i` to the current time and returns its motion now: a free disk's stored
    /// state becomes its state now; a resting disk's riding work is booked to now, its height
    /// above the bottom and its horizontal reference kept (see [`Engine::slide`]).
    #[inline]
    fn bring_to_now(&mut self, i: usize) -> Motion {
        let t = self.now;
        let velocity = self.velocity_of(&self.disks[i], t);
        if self.disks[i].riding() {
            self.ledger.wall_work_j += self.riding_work(&self.disks[i], t);
            self.disks[i].booked = t;
        } else {
            let position = self.position_of(&self.disks[i], t);
            let disk = &mut self.disks[i];
            disk.position = position;
            disk.velocity = velocity;
            disk.time = t;
        }
        Motion { velocity, spin: self.disks[i].spin }
    }

    fn collide_pair(&mut self, i: usize, j: usize, observer: &mut dyn Observer) -> Result<(), Stop> {
        let (a, b) = (self.bring_to_now(i), self.bring_to_now(j));
        let t = self.now;
        let (p, q) = (self.position_of(&self.disks[i], t), self.position_of(&self.disks[j], t));
        let dr = self.nearest_image(q - p);
        let distance = dr.norm();
        self.record_overlap(2.0 * self.setup.disk.radius - distance);
        let n = dr / distance;
        let velocities = [a.velocity, b.velocity];
        if self.grazes(i, j, n, a.velocity, b.velocity, positions_round_off([p, q])) {
            return self.null_contact((i, j), i);
        }
        if let Some((upper, lower)) = self.lands_on(i, j, dr, a, b) {
            let (motion, support) = if upper == i { (a, b) } else { (b, a) };
            let speed = self.come_to_rest_on(upper, lower, motion, support, observer);
            self.predict(i);
            self.predict(j);
            return self.watch_collapse(&[i, j], Impact { speed, velocities, regularised: false });
        }
        if self.settles(&[i, j], (a.velocity - b.velocity).dot(&n), [a.velocity, b.velocity])
            && let Some(settled) = self.settle_cluster(&[i, j], CollisionKind::Pair(i, j), observer)
        {
            return settled;
        }
        if self.disks[i].riding() && self.disks[j].riding() {
            let approach = (a.velocity - b.velocity).dot(&n);
            let (first, second) = (self.stack_of(i), self.stack_of(j));
            let closing = approach > round_off(a.velocity, b.velocity);
            if closing && first[0] != second[0] && (first.len() > 1 || second.len() > 1) {
                self.collide_stacks(first, second, approach, (i, j), observer);
                return self.watch_collapse(&[i, j], Impact { speed: approach, velocities, regularised: false });
            }
        } else if self.disks[i].riding() || self.disks[j].riding() {
            let (free, motion, support, towards) = if self.disks[j].riding() { (i, a, b, n) } else { (j, b, a, -n) };
            let approach = (motion.velocity - support.velocity).dot(&towards);
            if approach > 0.0 && approach < self.setup.resting_speed {
                return self.bounce_off_resting(free, (i, j), motion, support.velocity, towards, observer);
            }
            if approach > 0.0 && self.presses_into_support(towards) {
                return self.strike_stack_from_above(free, (i, j), [motion, support], approach, towards, observer);
            }
        }
        let tc = self.collapse.tc_applies(&[i, j], self.now);
        let outcome = if tc {
            disk_disk(&ConstantLaw(1.0), &Frictionless, &self.setup.disk, n, a, b)
        } else {
            disk_disk(&self.law, &self.tangential, &self.setup.disk, n, a, b)
        };
        let (after_a, after_b) = outcome.apply(a, b);
        // Receding (round-off at grazing incidence), or approaching at the round-off of the
        // velocities (an impulse that rounds away, or one that only flips their last bits):
        // either way the pair would be found touching and approaching again at once, forever.
        // To working precision its normal speed is zero; it is not searched again at this
        // instant unless one of them changes.
        if outcome.normal_speed <= round_off(a.velocity, b.velocity) || (after_a, after_b) == (a, b) {
            self.note_null_pair(i, j);
            self.note_receding(i)?;
        } else {
            let (a, b) = (after_a, after_b);
            self.set_motion(i, a);
            self.set_motion(j, b);
            self.counters.disk_disk += 1;
            self.ledger.dissipated_j += outcome.dissipated;
            observer.collision(&CollisionEvent {
                time: self.now,
                kind: CollisionKind::Pair(i, j),
                normal_speed: outcome.normal_speed,
                dissipated: outcome.dissipated,
                work: 0.0,
            });
        }
        self.predict(i);
        self.predict(j);
        if outcome.normal_speed > 0.0 {
            self.watch_collapse(&[i, j], Impact { speed: outcome.normal_speed, velocities, regularised: tc })
        } else {
            Ok(())
        }
    }

    /// Whether disks `i` and `j` (separation `dr` from i to j, motions `a` and `b` now) make a
    /// resting contact: one rests, and the other lands on it from above with a normal speed
    /// below the resting speed (or touches it, pushed in), while the container pushes up
    /// (acceleration above −g). Returns (upper, lower).
    fn lands_on(&self, i: usize, j: usize, dr: Vec2, a: Motion, b: Motion) -> Option<(usize, usize)> {
        let (upper, lower) = match (self.disks[i].riding(), self.disks[j].riding()) {
            (false, true) if dr.y < 0.0 => (i, j),
            (true, false) if dr.y > 0.0 => (j, i),
            _ => return None,
        };
        let slow = (a.velocity - b.velocity).dot(&dr).abs() < self.setup.resting_speed * dr.norm();
        (slow && self.drive.acceleration(self.now) > -self.setup.gravity).then_some((upper, lower))
    }

    /// Two stacks of resting disks (`first` holding disk `pair.0`, `second` holding `pair.1`)
    /// meet with normal speed `approach` > 0. Each slides on the bottom as one rigid body of
    /// its disks' mass and the bottom carries both vertically, so they collide horizontally:
    /// momentum is conserved and the relative velocity along x becomes −e times itself, e of
    /// the law at `approach`; both stay resting and spins are kept. Below the resting speed
    /// e = 0 and they slide on together (counted as `halt`), with every stack that met them so
    /// at this instant: all take the group's mean velocity, so that a chain of stacks cannot
    /// trade the last bits of their velocities forever. The energy lost is dissipated; the
    /// bottom does no work horizontally. Freeing the two disks instead (a free collision) would
    /// let each fall back at once onto its support and take on its velocity again, so a disk
    /// resting on one stack and touching an approaching one would be hit again at the same
    /// instant, forever.
    fn collide_stacks(
        &mut self,
        first: Vec<usize>,
        second: Vec<usize>,
        approach: Real,
        pair: (usize, usize),
        observer: &mut dyn Observer,
    ) {
        let slow = approach < self.setup.resting_speed;
        let groups: Vec<(Vec<usize>, Real)> = if slow {
            let feet = self.slide_together(first[0], second[0]);
            let disks: Vec<usize> = feet.into_iter().flat_map(|foot| self.stack_of(foot)).collect();
            let mean = disks.iter().map(|&k| self.disks[k].velocity.x).sum::<Real>() / disks.len() as Real;
            // Sliding slower than the resting speed, the group stops, as a disk landing so does.
            let mean = if mean.abs() < self.setup.resting_speed { 0.0 } else { mean };
            vec![(disks, mean)]
        } else {
            let e = self.law.coefficient(approach);
            let (m1, m2) = (first.len() as Real, second.len() as Real);
            let (v1, v2) = (self.disks[pair.0].velocity.x, self.disks[pair.1].velocity.x);
            let common = (m1 * v1 + m2 * v2) / (m1 + m2);
            let relative = v1 - v2;
            let after = (common - e * m2 / (m1 + m2) * relative, common + e * m1 / (m1 + m2) * relative);
            vec![(first, after.0), (second, after.1)]
        };
        let mut dissipated = 0.0;
        for (stack, vx) in &groups {
            for &k in stack {
                self.bring_to_now(k);
                let before = self.disks[k].velocity.x;
                dissipated += 0.5 * self.setup.disk.mass * (before * before - vx * vx);
                self.slide(k, *vx);
            }
        }
        self.counters.disk_disk += 1;
        self.counters.halt += u64::from(slow);
        self.ledger.dissipated_j += dissipated;
        observer.collision(&CollisionEvent {
            time: self.now,
            kind: CollisionKind::Pair(pair.0, pair.1),
            normal_speed: approach,
            dissipated,
            work: 0.0,
        });
        for (stack, _) in &groups {
            for &k in stack {
                self.predict(k);
            }
        }
    }

    /// Joins the groups of the stacks with feet `a` and `b` (a stack not yet met at this
    /// instant is a group of its own) and returns the feet of the joined group that still
    /// rest on the bottom (see `merged`).
    fn slide_together(&mut self, a: usize, b: usize) -> Vec<usize> {
        let merged = self.merged.at(self.now);
        let mut group = |foot: usize| match merged.iter().find(|m| m.0 as usize == foot) {
            Some(m) => m.1,
            None => {
                // A group is named after one of its feet, so a new foot names no group yet.
                merged.push((foot as u32, foot as u32));
                foot as u32
            }
        };
        let (ga, gb) = (group(a), group(b));
        for m in merged.iter_mut() {
            if m.1 == gb {
                m.1 = ga;
            }
        }
        let feet = merged.iter().filter(|m| m.1 == ga).map(|m| m.0 as usize);
        feet.filter(|&foot| self.disks[foot].support == BOTTOM).collect()
    }

    /// Free disk `free` meets a resting disk (the pair `pair`) with normal speed `approach`
    /// below the resting speed and does not come to rest on it (it is not above it, or the
    /// bottom does not push up): it bounces
    /// off it as off the bottom, a body of infinite mass moving with the resting disk's velocity
    /// `support` (`towards`: unit vector from the free disk's centre to the resting one's);
    /// e_n of the law (1 under the TC rule) and no tangential impulse. The resting disk stays
    /// where it is: knocked off, it would fall back at once onto its support, take on its
    /// velocity again and meet the free disk again at the same instant, its approach only
    /// reduced, until the impulse rounds away. The bottom's work through the support is
    /// booked; an approach at the round-off of the velocities is a null contact (see `null_pairs`).
    fn bounce_off_resting(
        &mut self,
        free: usize,
        pair: (usize, usize),
        motion: Motion,
        support: Vec2,
        towards: Vec2,
        observer: &mut dyn Observer,
    ) -> Result<(), Stop> {
        let (i, j) = pair;
        let tc = self.collapse.tc_applies(&[i, j], self.now);
        let outcome = if tc {
            disk_surface(&ConstantLaw(1.0), &Frictionless, &self.setup.disk, towards, support, motion)
        } else {
            disk_surface(&self.law, &Frictionless, &self.setup.disk, towards, support, motion)
        };
        let after = outcome.apply(motion);
        if outcome.normal_speed <= round_off(motion.velocity, support) || after == motion {
            return self.null_contact((i, j), free);
        }
        self.set_motion(free, after);
        self.counters.disk_disk += 1;
        self.ledger.dissipated_j += outcome.dissipated;
        self.ledger.wall_work_j += outcome.work;
        observer.collision(&CollisionEvent {
            time: self.now,
            kind: CollisionKind::Pair(i, j),
            normal_speed: outcome.normal_speed,
            dissipated: outcome.dissipated,
            work: outcome.work,
        });
        self.predict(i);
        self.predict(j);
        let velocities = [motion.velocity, support];
        self.watch_collapse(&[i, j], Impact { speed: outcome.normal_speed, velocities, regularised: tc })
    }

    /// Whether a free disk striking a resting disk along `towards` (unit vector from the free
    /// disk to the resting one) presses it into its support: it strikes from above while the
    /// container pushes up (the support's contact is closed and compressive).
    fn presses_into_support(&self, towards: Vec2) -> bool {
        towards.y < 0.0 && self.drive.acceleration(self.now) > -self.setup.gravity
    }

    /// Free disk `free` strikes a resting disk (the pair `pair`) from above with normal speed
    /// `approach` (at least the resting speed; `towards`: unit vector from the free disk's
    /// centre to the resting one's), pressing it into its support. The impact law of contact
    /// dynamics (Moreau): Newton's rule at each contact on its own approach — e of the law (1
    /// under the TC rule) at the struck contact, 0 at the support's, which was closed — so the
    /// stack stays resting: the container takes the vertical part of the impulse and the stack,
    /// one rigid body of its disks' mass M sliding along x, the horizontal part; effective mass
    /// 1/(1/m + n_x²/M), no tangential impulse, as in the other contacts with a resting disk.
    /// Knocked off its support (a binary collision), the struck disk would fall back at once,
    /// its stack released: a layer pressed onto the plate by disks above made ~10⁹ collisions
    /// per simulated second with `Constant(0.75)`. The container's work (its vertical impulse
    /// times its velocity) and the dissipation are booked.
    fn strike_stack_from_above(
        &mut self,
        free: usize,
        pair: (usize, usize),
        [motion, support]: [Motion; 2],
        approach: Real,
        towards: Vec2,
        observer: &mut dyn Observer,
    ) -> Result<(), Stop> {
        let (i, j) = pair;
        let struck = if free == i { j } else { i };
        let tc = self.collapse.tc_applies(&[i, j], self.now);
        let e = if tc { 1.0 } else { self.law.coefficient(approach) };
        let stack = self.stack_of(struck);
        let m = self.setup.disk.mass;
        let stack_mass = m * stack.len() as Real;
        let inverse_mass = 1.0 / m + towards.x * towards.x / stack_mass;
        let impulse = (1.0 + e) * approach / inverse_mass;
        let slide = impulse * towards.x / stack_mass;
        let work = -impulse * towards.y * self.drive.velocity(self.now);
        let dissipated = 0.5 * (1.0 - e * e) * approach * approach / inverse_mass;
        for &k in &stack {
            self.bring_to_now(k);
            let vx = self.disks[k].velocity.x + slide;
            self.slide(k, vx);
        }
        let after = Motion { velocity: motion.velocity - (impulse / m) * towards, spin: motion.spin };
        self.set_motion(free, after);
        self.counters.disk_disk += 1;
        self.counters.pressed += 1;
        self.ledger.dissipated_j += dissipated;
        self.ledger.wall_work_j += work;
        observer.collision(&CollisionEvent {
            time: self.now,
            kind: CollisionKind::Pair(i, j),
            normal_speed: approach,
            dissipated,
            work,
        });
        self.predict(free);
        for &k in &stack {
            self.predict(k);
        }
        let velocities = [motion.velocity, support.velocity];
        self.watch_collapse(&[i, j], Impact { speed: approach, velocities, regularised: tc })
    }

    /// Files disks `i` and `j` as a null pair now (see `null_pairs`).
    fn note_null_pair(&mut self, i: usize, j: usize) {
        let (i, j) = (i.min(j), i.max(j));
        let entry = (i as u32, self.disks[i].stamp, j as u32, self.disks[j].stamp);
        self.null_pairs.at(self.now).push(entry);
    }

    /// Whether disks `i` and `j`, unchanged since, were filed as a null pair now.
    #[inline(never)]
    fn is_null_pair(&self, i: usize, j: usize) -> bool {
        let (i, j) = (i.min(j), i.max(j));
        self.null_pairs.get(self.now).iter().any(|&(a, sa, b, sb)| {
            (a as usize, b as usize) == (i, j) && sa == self.disks[i].stamp && sb == self.disks[j].stamp
        })
    }

    /// Disk `upper` comes to rest on the resting disk `lower`: it takes on `lower`'s velocity
    /// (a perfectly inelastic contact with a body carried by the bottom; its spin is kept) and
    /// from then on moves with the container, at its present height above the bottom. Returns the
    /// normal speed it met `lower` with.
    fn come_to_rest_on(
        &mut self,
        upper: usize,
        lower: usize,
        motion: Motion,
        support: Motion,
        observer: &mut dyn Observer,
    ) -> Real {
        let m = self.setup.disk.mass;
        let change = support.velocity - motion.velocity;
        let dissipated = 0.5 * m * change.norm_squared();
        let work = m * change.dot(&support.velocity);
        self.set_motion(upper, Motion { velocity: support.velocity, spin: motion.spin });
        let disk = &mut self.disks[upper];
        disk.position.y -= self.drive.height(self.now);
        disk.support = lower as u32;
        disk.booked = self.now;
        self.counters.disk_disk += 1;
        self.counters.stacking += 1;
        self.ledger.dissipated_j += dissipated;
        self.ledger.wall_work_j += work;
        let normal = self.position_of(&self.disks[lower], self.now) - self.position_of(&self.disks[upper], self.now);
        let normal_speed = -change.dot(&normal.normalize());
        observer.collision(&CollisionEvent {
            time: self.now,
            kind: CollisionKind::Pair(upper, lower),
            normal_speed,
            dissipated,
            work,
        });
        normal_speed
    }

    fn collide_surface(&mut self, i: usize, surface: Contact, observer: &mut dyn Observer) -> Result<(), Stop> {
        let a = self.bring_to_now(i);
        let t = self.now;
        let r = self.setup.disk.radius;
        let p = self.position_of(&self.disks[i], t);
        let plate = self.drive.height(t);
        let height = self.structure.as_ref().map_or(0.0, |s| s.profile.shape.height);
        let face = |k: u32| self.structure.as_ref().map_or((0.0, false), |s| s.profile.faces[k as usize]);
        let (n, gap, kind) = match surface {
            Contact::LeftWall => (Vec2::new(-1.0, 0.0), p.x - r, CollisionKind::LeftWall(i)),
            Contact::RightWall => (Vec2::new(1.0, 0.0), self.setup.width - p.x - r, CollisionKind::RightWall(i)),
            Contact::Bottom => (Vec2::new(0.0, -1.0), p.y - r - plate, CollisionKind::Bottom(i)),
            Contact::Lid => (Vec2::new(0.0, 1.0), plate + self.setup.height - p.y - r, CollisionKind::Lid(i)),
            // The structured bottom reports as the bottom; its counters tell the pieces apart.
            Contact::Top => (Vec2::new(0.0, -1.0), p.y - r - plate - height, CollisionKind::Bottom(i)),
            Contact::Face(k) => match face(k) {
                (x, true) => (Vec2::new(1.0, 0.0), x - p.x - r, CollisionKind::Bottom(i)),
                (x, false) => (Vec2::new(-1.0, 0.0), p.x - x - r, CollisionKind::Bottom(i)),
            },
            Contact::Corner(k) => {
                let dr = Vec2::new(face(k).0, plate + height) - p;
                let distance = dr.norm();
                (dr / distance, distance - r, CollisionKind::Bottom(i))
            }
            Contact::Nothing | Contact::Disk { .. } | Contact::Takeoff | Contact::Edge => {
                unreachable!("not a surface contact")
            }
        };
        self.record_overlap(-gap);
        let wall_velocity = Vec2::new(0.0, self.drive.velocity(t));
        let approach = (a.velocity - wall_velocity).dot(&n);
        // Landing slowly (or touching with no normal speed, pushed by the bottom's acceleration).
        let lands = matches!(surface, Contact::Bottom | Contact::Top)
            && approach.abs() < self.setup.resting_speed
            && self.drive.acceleration(t) > -self.setup.gravity;
        if !lands
            && self.settles(&[i], approach, [a.velocity, wall_velocity])
            && let Some(settled) = self.settle_cluster(&[i], kind, observer)
        {
            return settled;
        }
        if self.disks[i].riding()
            && matches!(surface, Contact::LeftWall | Contact::RightWall | Contact::Face(_) | Contact::Corner(_))
        {
            let stack = self.stack_of(i);
            let slow = approach.abs() < self.setup.resting_speed;
            if slow || (stack.len() > 1 && approach > 0.0) {
                self.bounce_stack(&stack, approach, slow, kind, observer);
                return Ok(());
            }
        }
        let tc = !lands && self.collapse.tc_applies(&[i], t);
        let outcome = if lands {
            // Resting contact: the normal motion relative to the bottom is stopped (e_n = 0).
            let mut outcome = disk_surface(&ConstantLaw(0.0), &self.tangential, &self.setup.disk, n, wall_velocity, a);
            let sliding = a.velocity.x + outcome.dv.x;
            if sliding.abs() < self.setup.resting_speed {
                // Slower than the resting speed along the bottom too: it stops sliding.
                outcome.dv.x -= sliding;
                outcome.dissipated += 0.5 * self.setup.disk.mass * sliding * sliding;
                self.counters.halt += 1;
            }
            outcome
        } else if tc {
            disk_surface(&ConstantLaw(1.0), &Frictionless, &self.setup.disk, n, wall_velocity, a)
        } else if self.tangential.wall_restitution().is_some() && self.surfaces_touched(i).len() > 1 {
            // In a corner (touching another surface too) the tangential reversal of one surface
            // sends the disk back into the other at once: a lossless trap, so no tangential
            // impulse there.
            self.counters.corner += 1;
            disk_surface(&self.law, &Frictionless, &self.setup.disk, n, wall_velocity, a)
        } else {
            disk_surface(&self.law, &self.tangential, &self.setup.disk, n, wall_velocity, a)
        };
        let applied = lands || outcome.normal_speed > 0.0;
        if !applied {
            self.note_receding(i)?;
        } else {
            self.set_motion(i, outcome.apply(a));
            if lands {
                self.rest_on_bottom(i, if surface == Contact::Top { height } else { 0.0 });
            }
            match surface {
                Contact::Bottom => self.counters.plate += 1,
                Contact::Lid => self.counters.lid += 1,
                Contact::Top => self.counters.structure_top += 1,
                Contact::Face(_) => self.counters.structure_face += 1,
                Contact::Corner(_) => self.counters.structure_corner += 1,
                _ => self.counters.side_wall += 1,
            }
            self.ledger.dissipated_j += outcome.dissipated;
            self.ledger.wall_work_j += outcome.work;
            observer.collision(&CollisionEvent {
                time: t,
                kind,
                normal_speed: outcome.normal_speed,
                dissipated: outcome.dissipated,
                work: outcome.work,
            });
        }
        self.predict(i);
        if applied {
            let velocities = [a.velocity, wall_velocity];
            self.watch_collapse(&[i], Impact { speed: outcome.normal_speed, velocities, regularised: tc })
        } else {
            Ok(())
        }
    }

    /// Whether a contact of `disks` approaching at `approach` (computed from `velocities`)
    /// has its cluster settled at once: their collapse has reached one instant (see
    /// `CollapseLog::persists`) and the approach is above the round-off of the velocities
    /// (below it, an ordinary collision, whose impulse rounds away or parts them, ends it).
    #[inline]
    fn settles(&self, disks: &[usize], approach: Real, velocities: [Vec2; 2]) -> bool {
        approach > 0.0 && self.collapse.persists(disks, self.now) && approach > round_off(velocities[0], velocities[1])
    }

    /// Settles the cluster of disks touching `seeds` (and each other) at once, with the
    /// container's surfaces they touch, by the plastic simultaneous impact (`settle`): the
    /// collapse of `seeds` has reached one instant, and from now on no contact of the cluster
    /// approaches; resting stacks slide on as one, free disks stay free. Booked as one
    /// collision of kind `kind`, with the energy dissipated and the work of the container; its
    /// normal speed is the largest impulse over the disk mass.
    /// None when no velocity changes (the approach is at round-off): the contact is then
    /// handled as any other.
    fn settle_cluster(
        &mut self,
        seeds: &[usize],
        kind: CollisionKind,
        observer: &mut dyn Observer,
    ) -> Option<Result<(), Stop>> {
        let t = self.now;
        let m = self.setup.disk.mass;
        let mut cluster = Cluster::default();
        for &k in seeds {
            self.join_cluster(k, &mut cluster);
        }
        let mut next = 0;
        while next < cluster.members.len() {
            let k = cluster.members[next];
            next += 1;
            let (column, row) = self.grid.coordinates(self.disks[k].cell as usize);
            let (c, r) = (column as isize, row as isize);
            let (cells, count) = self.grid.block((c - 1, c + 1), (r - 1, r + 1));
            let touching: Vec<usize> = cells[..count]
                .iter()
                .flat_map(|&cell| self.grid.members(cell).iter().map(|&j| j as usize))
                .filter(|&j| j != k && self.touching(k, j))
                .collect();
            for j in touching {
                if !cluster.place.contains_key(&j) {
                    if cluster.members.len() >= MAX_CLUSTER {
                        continue;
                    }
                    self.join_cluster(j, &mut cluster);
                }
                // Each link once: from the member taken first.
                let ((bk, _), (bj, order)) = (cluster.place[&k], cluster.place[&j]);
                if bk != bj && order >= next {
                    let dr =
                        self.nearest_image(self.position_of(&self.disks[j], t) - self.position_of(&self.disks[k], t));
                    cluster.links.push(Link { a: bk, b: bj, normal: dr.normalize() });
                    cluster.pairs.push((k, j));
                }
            }
            let pushing_up = self.drive.acceleration(t) + self.setup.gravity;
            for (normal, velocity) in self.surfaces_touched(k) {
                let floor = normal == Vec2::new(0.0, 1.0);
                // A surface that accelerates into the disk would find it touching at exactly its
                // normal velocity, not approaching, at once, for ever: only the bottom, on
                // which the disk then rests (`rest_settled`), takes part so.
                if pushing_up * normal.y > 0.0 && !floor {
                    continue;
                }
                if floor {
                    cluster.floored.push(k);
                }
                cluster.links.push(Link { a: cluster.bodies.len(), b: cluster.place[&k].0, normal });
                cluster.bodies.push(Body::Fixed { velocity });
            }
        }
        let Cluster { members, place, mut bodies, links, pairs, floored } = cluster;
        let kinetic = |bodies: &[Body]| -> Real { bodies.iter().map(Body::kinetic_energy).sum() };
        let before = kinetic(&bodies);
        let scale = bodies.iter().map(|b| b.velocity().abs().max()).fold(0.0, Real::max);
        // Relative to the cluster's speeds, but not below the smallest normal double: speeds
        // in the subnormal range (a line of disks settled at rest) carry no precision to settle.
        let speed = (ROUND_OFF_ULPS * Real::EPSILON * scale).max(Real::MIN_POSITIVE);
        let depth = positions_round_off(members.iter().map(|&k| self.position_of(&self.disks[k], t)));
        let tolerance = Tolerance { speed, depth, sigma: 2.0 * self.setup.disk.radius };
        let settled = settle(&mut bodies, &links, tolerance);
        if members.iter().all(|&k| bodies[place[&k].0].velocity() == self.velocity_of(&self.disks[k], t)) {
            return None;
        }
        // The work of the container: through the surfaces, and through the bottom carrying the
        // sliders vertically (it takes up every vertical impulse on them).
        let mut work = 0.0;
        for (link, &impulse) in links.iter().zip(&settled.impulses) {
            let p = link.normal * impulse;
            if let Body::Fixed { velocity } = bodies[link.a] {
                work += p.dot(&velocity);
            }
            for (side, sign) in [(link.a, -1.0), (link.b, 1.0)] {
                if let Body::Slider { velocity, .. } = bodies[side] {
                    work -= sign * p.y * velocity.y;
                }
            }
        }
        let dissipated = work - (kinetic(&bodies) - before);
        for &k in &members {
            let velocity = bodies[place[&k].0].velocity();
            if self.disks[k].riding() {
                self.slide(k, velocity.x);
            } else {
                let spin = self.disks[k].spin;
                self.set_motion(k, Motion { velocity, spin });
            }
        }
        self.collapse.settled(members.len(), settled.impulses.iter().filter(|&&p| p > 0.0).count(), settled.converged);
        self.counters.disk_disk += 1;
        self.ledger.dissipated_j += dissipated;
        self.ledger.wall_work_j += work;
        let approach = settled.impulses.iter().cloned().fold(0.0, Real::max) / m;
        observer.collision(&CollisionEvent { time: t, kind, normal_speed: approach, dissipated, work });
        self.rest_settled(&floored, &pairs, observer);
        for &k in &members {
            self.predict(k);
        }
        let velocities = [Vec2::zeros(), Vec2::zeros()];
        Some(self.watch_collapse(seeds, Impact { speed: approach, velocities, regularised: true }))
    }

    /// After a cluster was settled, while the bottom pushes up (acceleration above −g), its
    /// free disks on the bottom (`floored`) rest on it, and then its free disks above a
    /// resting disk they touch (`pairs`) rest on that disk, as slow landings do: their normal
    /// speeds are at round-off now, and resting they move with what carries them instead of
    /// being pushed into it at once.
    fn rest_settled(&mut self, floored: &[usize], pairs: &[(usize, usize)], observer: &mut dyn Observer) {
        let t = self.now;
        if self.drive.acceleration(t) <= -self.setup.gravity {
            return;
        }
        let m = self.setup.disk.mass;
        let support = self.drive.velocity(t);
        for &k in floored {
            let level = self.structure.as_ref().map_or(0.0, |s| s.profile.stretch_at(self.disks[k].position.x).2);
            let disk = &mut self.disks[k];
            let change = support - disk.velocity.y;
            self.ledger.dissipated_j += 0.5 * m * change * change;
            self.ledger.wall_work_j += m * change * support;
            disk.velocity.y = support;
            disk.stamp = disk.stamp.wrapping_add(1);
            self.rest_on_bottom(k, level);
        }
        // Until none is left: a disk can rest on one that came to rest in this pass.
        let mut resting_more = true;
        while resting_more {
            resting_more = false;
            for &(i, j) in pairs {
                for (upper, lower) in [(i, j), (j, i)] {
                    let (above, below) = (&self.disks[upper], &self.disks[lower]);
                    if !above.riding() && below.riding() && self.position_of(above, t).y > self.position_of(below, t).y
                    {
                        let (motion, support) = (self.bring_to_now(upper), self.bring_to_now(lower));
                        self.come_to_rest_on(upper, lower, motion, support, observer);
                        resting_more = true;
                    }
                }
            }
        }
    }

    /// Disk `i` (brought to now, moving with the bottom) rests on the bottom from now on, its
    /// centre r above the stretch at `level` above the plate.
    fn rest_on_bottom(&mut self, i: usize, level: Real) {
        let disk = &mut self.disks[i];
        disk.position.y = self.setup.disk.radius + level;
        disk.support = BOTTOM;
        disk.booked = self.now;
        self.counters.landing += 1;
    }

    /// Adds disk `k` (brought to now) to `cluster`, a resting disk with its whole stack as one
    /// slider.
    fn join_cluster(&mut self, k: usize, cluster: &mut Cluster) {
        if cluster.place.contains_key(&k) {
            return;
        }
        let body = cluster.bodies.len();
        if self.disks[k].riding() {
            let stack = self.stack_of(k);
            for &j in &stack {
                self.bring_to_now(j);
                cluster.place.insert(j, (body, cluster.members.len()));
                cluster.members.push(j);
            }
            let velocity = Vec2::new(self.disks[stack[0]].velocity.x, self.drive.velocity(self.now));
            cluster.bodies.push(Body::Slider { mass: self.setup.disk.mass * stack.len() as Real, velocity });
        } else {
            let velocity = self.bring_to_now(k).velocity;
            cluster.place.insert(k, (body, cluster.members.len()));
            cluster.members.push(k);
            cluster.bodies.push(Body::Free { mass: self.setup.disk.mass, velocity });
        }
    }

    /// The container's surfaces disk `i` (brought to now) touches to the round-off of its
    /// position: for each, the normal into the disk and the surface's velocity (the bottom's
    /// and a bump's top have the normal (0, 1) exactly). A resting disk
    /// is carried by the bottom and meets only what bounds it sideways.
    fn surfaces_touched(&self, i: usize) -> Vec<(Vec2, Vec2)> {
        let t = self.now;
        let r = self.setup.disk.radius;
        let p = self.position_of(&self.disks[i], t);
        let plate = self.drive.height(t);
        let moving = Vec2::new(0.0, self.drive.velocity(t));
        let tolerance = ROUND_OFF_ULPS * Real::EPSILON * (p.abs().max() + self.setup.width + plate.abs());
        let mut touched = Vec::new();
        if !self.setup.periodic.0 {
            if p.x - r <= tolerance {
                touched.push((Vec2::new(1.0, 0.0), Vec2::zeros()));
            }
            if self.setup.width - p.x - r <= tolerance {
                touched.push((Vec2::new(-1.0, 0.0), Vec2::zeros()));
            }
        }
        let riding = self.disks[i].riding();
        if !riding && plate + self.setup.height - p.y - r <= tolerance {
            touched.push((Vec2::new(0.0, -1.0), moving));
        }
        let Some(structure) = &self.structure else {
            if !riding && p.y - r - plate <= tolerance {
                touched.push((Vec2::new(0.0, 1.0), moving));
            }
            return touched;
        };
        let profile = &structure.profile;
        let height = profile.shape.height;
        let (_, _, level) = profile.stretch_at(p.x);
        if !riding && p.y - r - plate - level <= tolerance {
            touched.push((Vec2::new(0.0, 1.0), moving));
        }
        let (column, _) = self.grid.coordinates(self.disks[i].cell as usize);
        for &feature in structure.near(column) {
            match feature {
                Feature::Face { x, bump_on_right, .. } if p.y - plate < height => {
                    let (normal, gap) = if bump_on_right {
                        (Vec2::new(-1.0, 0.0), x - p.x - r)
                    } else {
                        (Vec2::new(1.0, 0.0), p.x - x - r)
                    };
                    if gap.abs() <= tolerance {
                        touched.push((normal, moving));
                    }
                }
                Feature::Corner { x, .. } if p.y - plate >= height => {
                    let dr = p - Vec2::new(x, plate + height);
                    if (dr.norm() - r).abs() <= tolerance {
                        touched.push((dr.normalize(), moving));
                    }
                }
                _ => {}
            }
        }
        touched
    }

    /// The resting disks that slide as one body with the resting disk `i`: the disk at the foot
    /// of its support chain (resting on the bottom) and every disk resting on it, transitively.
    fn stack_of(&self, i: usize) -> Vec<usize> {
        let mut foot = i;
        while self.disks[foot].support != BOTTOM {
            foot = self.disks[foot].support as usize;
        }
        let mut stack = vec![foot];
        let mut k = 0;
        while k < stack.len() {
            let dependents = self.dependents_of(stack[k]);
            stack.extend(dependents.iter().map(|&j| j as usize));
            k += 1;
        }
        stack
    }

    /// The disks resting directly on disk `i` (all within its cell block: they touch it).
    fn dependents_of(&self, i: usize) -> Vec<u32> {
        let (column, row) = self.grid.coordinates(self.disks[i].cell as usize);
        let (c, r) = (column as isize, row as isize);
        let (cells, count) = self.grid.block((c - 1, c + 1), (r - 1, r + 1));
        let mut dependents = Vec::new();
        for &cell in &cells[..count] {
            dependents.extend(self.grid.members(cell).iter().filter(|&&j| self.disks[j as usize].support == i as u32));
        }
        dependents
    }

    /// A stack of resting disks (all sliding with one horizontal velocity, a single resting
    /// disk being a stack of one) meets a side wall with normal speed `approach`: it bounces as
    /// one rigid body, v_x → −e(approach) v_x, and stays resting; `slow` (below the resting
    /// speed) stops it (e = 0: at rest in the container, so that disks can come to rest on it).
    /// The sliding energy lost is dissipated; the walls do no work horizontally.
    fn bounce_stack(
        &mut self,
        stack: &[usize],
        approach: Real,
        slow: bool,
        kind: CollisionKind,
        observer: &mut dyn Observer,
    ) {
        let e = if slow { 0.0 } else { self.law.coefficient(approach.abs()) };
        let mut dissipated = 0.0;
        for &j in stack {
            self.bring_to_now(j);
            let (before, after) = (self.disks[j].velocity.x, -e * self.disks[j].velocity.x);
            dissipated += 0.5 * self.setup.disk.mass * (before * before - after * after);
            self.slide(j, after);
        }
        self.counters.side_wall += 1;
        self.counters.halt += u64::from(slow);
        self.ledger.dissipated_j += dissipated;
        observer.collision(&CollisionEvent { time: self.now, kind, normal_speed: approach, dissipated, work: 0.0 });
        for &j in stack {
            self.predict(j);
        }
    }

    /// Sets the horizontal velocity of resting disk `k` (brought to now). Its horizontal
    /// reference moves to now only if the velocity changes: re-rounding x at every event of a
    /// disk let disks resting on one another drift into each other by ulps.
    fn slide(&mut self, k: usize, vx: Real) {
        if self.disks[k].velocity.x != vx {
            self.rebase(k);
            self.disks[k].velocity.x = vx;
        }
        let disk = &mut self.disks[k];
        disk.stamp = disk.stamp.wrapping_add(1);
    }

    /// Moves resting disk `k`'s horizontal reference to now, before its motion changes, on the
    /// grid of [`x_spacing`]: a stack moved by one displacement moves each of its disks by
    /// exactly that displacement.
    fn rebase(&mut self, k: usize) {
        let (t, spacing) = (self.now, self.x_spacing);
        let disk = &mut self.disks[k];
        let displacement = on_x_grid(disk.velocity.x * (t - disk.time), spacing);
        disk.position.x = on_x_grid(disk.position.x + displacement, spacing);
        disk.time = t;
    }

    /// Gives disk `i` (brought to now) a new motion in free flight; a resting disk leaves its
    /// support, and the disks resting on it leave theirs.
    #[inline]
    fn set_motion(&mut self, i: usize, motion: Motion) {
        let was_riding = self.disks[i].riding();
        let height = if was_riding { self.drive.height(self.now) } else { 0.0 };
        if was_riding {
            self.rebase(i);
        }
        let disk = &mut self.disks[i];
        debug_assert!(disk.time == self.now, "set_motion on a disk not brought to now");
        disk.position.y += height;
        disk.velocity = motion.velocity;
        disk.spin = motion.spin;
        disk.stamp = disk.stamp.wrapping_add(1);
        disk.support = FREE;
        if was_riding {
            self.release_dependents(i);
        }
    }

    /// Disks resting on disk `i`, which has just left its support, fly freely from their
    /// resting motion (and so, in turn, do the disks resting on them).
    #[inline(never)]
    fn release_dependents(&mut self, i: usize) {
        for j in self.dependents_of(i) {
            let motion = self.bring_to_now(j as usize);
            self.set_motion(j as usize, motion);
            self.counters.release += 1;
            self.predict(j as usize);
        }
    }

    #[inline]
    fn record_overlap(&mut self, depth: Real) {
        if depth > self.max_overlap {
            self.max_overlap = depth;
        }
    }

    /// Hands the observer a frame at the current time and checks it for overlaps (cheap: the
    /// cell list gives each disk's neighbours).
    fn take_frame(&mut self, observer: &mut dyn Observer) {
        let t = self.now;
        let state = self.state_at(t);
        let positions: Vec<Vec2> = state.iter().map(|s| s.0).collect();
        let velocities: Vec<Vec2> = state.iter().map(|s| s.1).collect();
        let spins: Vec<Real> = state.iter().map(|s| s.2).collect();
        self.record_overlap(self.deepest_overlap_in_cells(&positions));
        observer.frame(&Frame {
            time: t,
            plate_height: self.drive.height(t),
            plate_velocity: self.drive.velocity(t),
            positions: &positions,
            velocities: &velocities,
            spins: &spins,
        });
        self.counters.sample += 1;
        self.frames_taken += 1;
        let (first, spacing, count) = self.setup.frames;
        let next = if self.frames_taken < count { first + spacing * self.frames_taken as Real } else { Real::INFINITY };
        self.calendar.set(self.disks.len(), next);
    }

    /// Deepest disk–disk or disk–container overlap among `positions`, using the cell list.
    fn deepest_overlap_in_cells(&self, positions: &[Vec2]) -> Real {
        let sigma = 2.0 * self.setup.disk.radius;
        let mut deepest: Real = 0.0;
        for (i, disk) in self.disks.iter().enumerate() {
            let (column, row) = self.grid.coordinates(disk.cell as usize);
            let (c, r) = (column as isize, row as isize);
            let (cells, count) = self.grid.block((c - 1, c + 1), (r - 1, r + 1));
            for &cell in &cells[..count] {
                for &j in self.grid.members(cell) {
                    if (j as usize) > i {
                        deepest = deepest.max(sigma - self.nearest_image(positions[j as usize] - positions[i]).norm());
                    }
                }
            }
            deepest = deepest.max(self.container_overlap(positions[i]));
        }
        deepest
    }

    /// How deep a disk at `p` reaches into a wall, the bottom or the lid now (≤ 0 if not).
    fn container_overlap(&self, p: Vec2) -> Real {
        let r = self.setup.disk.radius;
        let plate = self.drive.height(self.now);
        let sides = if self.setup.periodic.0 { Real::NEG_INFINITY } else { (r - p.x).max(p.x + r - self.setup.width) };
        let bottom = match &self.structure {
            None => plate + r - p.y,
            Some(structure) => structure.profile.overlap(p.x, p.y - plate, r),
        };
        let ends =
            if self.setup.periodic.1 { Real::NEG_INFINITY } else { bottom.max(p.y + r - plate - self.setup.height) };
        sides.max(ends)
    }

    /// The debugging check: every pair and every disk against the container, now.
    fn check_all_pairs(&mut self) {
        let positions: Vec<Vec2> = self.state_at(self.now).iter().map(|s| s.0).collect();
        let sigma = 2.0 * self.setup.disk.radius;
        let mut deepest: Real = 0.0;
        for i in 0..positions.len() {
            deepest = deepest.max(self.container_overlap(positions[i]));
            for j in i + 1..positions.len() {
                deepest = deepest.max(sigma - self.nearest_image(positions[j] - positions[i]).norm());
            }
        }
        self.record_overlap(deepest);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn displacements_on_the_x_grid_keep_a_stack_rigid_across_a_binade() {
        // Two disks of a stack one diameter apart either side of x = 2⁻⁵ m, in a 0.06 m box,
        // moved 100 000 times by the same small displacements.
        let spacing = x_spacing(0.06);
        assert_eq!(spacing, 2f64.powi(-4 - 52));
        let (x, d) = (0.0312, 3e-4);
        let (mut a, mut b) = (on_x_grid(x, spacing), on_x_grid(x + d, spacing));
        let (mut plain_a, mut plain_b) = (x, x + d);
        let (gap, plain_gap) = (b - a, plain_b - plain_a);
        for k in 0..100_000 {
            let step = 1e-10 * (0.618 * Real::from(k)).sin().abs();
            let snapped = on_x_grid(step, spacing);
            (a, b) = (on_x_grid(a + snapped, spacing), on_x_grid(b + snapped, spacing));
            (plain_a, plain_b) = (plain_a + step, plain_b + step);
        }
        assert!(a > 2f64.powi(-5) - d && a < 2f64.powi(-5) && b > 2f64.powi(-5), "{a} {b}");
        assert_eq!(b - a, gap, "on the grid the stack stays rigid");
        // Rounded in each disk's own binade, the same displacements move them apart: the drift
        // the grid removes.
        assert!(((plain_b - plain_a) - plain_gap).abs() > 1e-17, "{}", (plain_b - plain_a) - plain_gap);
    }
}
