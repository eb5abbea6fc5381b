//! The event-driven main loop: lazy per-disk times, one calendar entry per disk, cell crossings
//! as events, validity stamps on disk–disk predictions, and exact-time frames.
//!
//! A disk's stored state (position, velocity, spin at its own time `time`) changes only when it
//! collides; between collisions its trajectory is the exact parabola of free flight, so cell
//! crossings and frames read it without disturbing it.
//!
//! The engine is split by job: this file holds its state, construction and checkpoint, the
//! main loop and the kinematics every room reads; `disk` the disk record and free flight,
//! `predict` the plans, `collide` the events, `stacks` resting contact and stacks, `cluster`
//! clusters settled at once, `watch` the receding, pinned, collapse and null-pair watch,
//! `diagnostics` frames and overlap checks, and `stop` why a run ends.

mod chains;
mod cluster;
mod collide;
mod diagnostics;
mod disk;
mod groups;
mod predict;
mod stacks;
mod stop;
mod watch;

pub use stop::Stop;

use super::calendar::Calendar;
use super::cells::{Grid, GridMembers};
use super::collapse::{CollapseLog, CollapseRules, ROUND_OFF_ULPS};
use super::counters::Counters;
use super::instant::InstantList;
use super::pace::Progress;
use crate::math::{Real, Vec2, prefetch};
use crate::memory::{huge_vec, huge_vec_with_capacity};
use crate::observer::Observer;
use crate::physics::boundary::{Container, Periods};
use crate::physics::collide::Motion;
use crate::physics::energy::{EnergyBook, Ledger};
use crate::physics::restitution::RestitutionLaw;
use crate::physics::surfaces::SurfacePredictor;
use crate::physics::tangential::Tangential;
use crate::plan::World;
use crate::predict::cell_crossing::Face;
use crate::scene::initial::InitialDisk;
use diagnostics::OverlapCheck;
use disk::{Disk, FREE, x_spacing};
use groups::SlidingGroups;
use predict::{Contact, Plan, Structure};
use serde::{Deserialize, Serialize};
use watch::{NullPair, Streak};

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

/// The container and run parameters the engine needs, all SI.
#[derive(Debug, Clone, Copy)]
pub struct EngineSetup {
    /// The container, the disks' properties, gravity and the schedule.
    pub world: World,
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
    /// Whether collisions can lose energy (false for elastic smooth disks without resting
    /// contact): a lossless scene cannot collapse, so its collisions are not watched for it.
    pub dissipative: bool,
}

/// The engine, specialised to a restitution law, a tangential model, a drive and a calendar.
pub struct Engine<R, T, D, C> {
    law: R,
    tangential: T,
    drive: D,
    setup: EngineSetup,
    disks: Vec<Disk>,
    /// Of each resting disk: the time up to which the bottom's work on it is in the ledger.
    /// Empty in a lossless scene, where no disk ever comes to rest (no resting speed, no
    /// collapse to settle).
    booked: Vec<Real>,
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
    /// The box's periods (the nearest image is a no-op on an axis that is not periodic).
    periods: Periods,
    now: Real,
    frames_taken: u64,
    /// The disk of the most recent disk event (named when a stall is reported).
    last_disk: usize,
    /// The latest run of non-approaching contacts.
    receding_streak: Streak,
    /// Pairs found touching now with an approach too slow for their impulse to change either
    /// stored motion (see `collide_pair`).
    null_pairs: InstantList<NullPair>,
    /// Feet of the stacks that met slower than the resting speed now, each with its group
    /// (named after one of its feet): a group slides on as one (`collide_stacks`).
    merged: SlidingGroups,
    /// Counts by event kind.
    pub counters: Counters,
    /// The energy book (closed into a ledger by `finish`).
    pub energy_book: EnergyBook,
    /// The overlap check: the deepest overlap seen, at collisions and in frames.
    overlaps: OverlapCheck,
    /// Collapse episodes and TC collisions.
    pub collapse: CollapseLog,
    /// The structured bottom (None: flat).
    structure: Option<Structure>,
    /// Whether the run still makes progress: the stall window and the pace watch.
    progress: Progress,
    /// Whether the disk records outgrow a core's cache (over [`FAR_MEMORY_DISKS`]), so that
    /// prefetching the cells of both partners of a collision pays for itself.
    far_memory: bool,
}

/// Disks from which the records (64 B each) outgrow 1 MiB, this machine's L2 cache per core:
/// below it the cells' prefetch costs more than it saves (4.8 % of the paper scene's time).
const FAR_MEMORY_DISKS: usize = 1 << 14;

/// Everything of an engine that changes as it runs, exactly: with the scene (which gives the
/// rest) it continues the run bit for bit (a checkpoint).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct EngineState {
    disks: Vec<Disk>,
    booked: Vec<Real>,
    plans: Vec<Plan>,
    grid: GridMembers,
    /// The calendar's time of every key.
    calendar: Vec<Real>,
    now: Real,
    frames_taken: u64,
    last_disk: usize,
    receding_streak: Streak,
    null_pairs: InstantList<NullPair>,
    merged: SlidingGroups,
    counters: Counters,
    energy_book: EnergyBook,
    max_overlap: Real,
    collapse: CollapseLog,
    progress: Progress,
}

impl EngineState {
    /// Simulated time of the state, in s.
    pub fn time(&self) -> Real {
        self.now
    }

    /// Events so far, by kind.
    pub fn counters(&self) -> Counters {
        self.counters
    }
}

impl<R: RestitutionLaw, T: Tangential, D: SurfacePredictor, C: Calendar> Engine<R, T, D, C> {
    /// An engine at t = 0 with the given disks, every prediction made.
    pub fn new(law: R, tangential: T, drive: D, setup: EngineSetup, initial: &[InitialDisk]) -> Self {
        let d = 2.0 * setup.world.disk.radius;
        let grid = Grid::new(
            setup.world.width,
            -setup.world.amplitude,
            setup.world.height + setup.world.amplitude,
            d,
            setup.world.periodic,
        );
        // A structured bottom raises the band of rows that can reach the bottom by its height.
        let raised = setup.world.structure.map_or(0.0, |s| s.height);
        let reach_bottom = setup.world.amplitude + setup.world.disk.radius + raised;
        let mut bottom_rows = (((reach_bottom - grid.bottom) / grid.cell_height).floor() as usize + 1).min(grid.rows);
        let reach_lid = setup.world.height - setup.world.amplitude - setup.world.disk.radius;
        let mut lid_row = (((reach_lid - grid.bottom) / grid.cell_height).floor().max(0.0) as usize).min(grid.rows - 1);
        if setup.world.periodic.z {
            (bottom_rows, lid_row) = (0, usize::MAX);
        }
        let wall_columns = if setup.world.periodic.x { (usize::MAX, usize::MAX) } else { (0, grid.columns - 1) };
        let n = initial.len();
        // The container's farthest point: its positions are resolved to the round-off there.
        let container_corner = Vec2::new(setup.world.width, setup.world.height + setup.world.amplitude);
        let structure =
            setup.world.structure.map(|shape| Structure::new(shape, &grid, setup.world.width, setup.world.disk.radius));
        let mut engine = Engine {
            law,
            tangential,
            drive,
            setup,
            disks: huge_vec_with_capacity(n),
            booked: huge_vec(if setup.dissipative { n } else { 0 }, 0.0),
            plans: huge_vec_with_capacity(n),
            grid,
            calendar: C::with_keys(n + 2),
            x_spacing: x_spacing(setup.world.width),
            bottom_rows,
            lid_row,
            wall_columns,
            periods: Periods::new(setup.world.width, setup.world.height, setup.world.periodic),
            now: 0.0,
            frames_taken: 0,
            last_disk: 0,
            receding_streak: Streak { disk: usize::MAX, time: Real::NAN, count: 0 },
            null_pairs: InstantList::default(),
            merged: SlidingGroups::default(),
            counters: Counters::default(),
            energy_book: EnergyBook::default(),
            overlaps: OverlapCheck::new(&setup.world, structure.as_ref().map(|s: &Structure| s.profile.clone())),
            collapse: CollapseLog::new(
                setup.collapse,
                if setup.dissipative { n } else { 0 },
                positions_round_off([container_corner]),
            ),
            structure,
            progress: Progress::new(n),
            far_memory: n > FAR_MEMORY_DISKS,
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
        engine.energy_book = EnergyBook::open(engine.energy_at(0.0));
        engine.calendar.set(n, setup.world.schedule.frame_time(0));
        engine.calendar.set(n + 1, setup.world.schedule.end_time);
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
            booked: self.booked.clone(),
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
            energy_book: self.energy_book,
            max_overlap: self.overlaps.deepest,
            collapse: self.collapse.clone(),
            progress: self.progress.clone(),
        }
    }

    /// Puts back a state saved by [`Engine::save`] from an engine of the same scene.
    pub fn restore(&mut self, state: EngineState) -> Result<(), String> {
        let n = self.disks.len();
        if state.disks.len() != n
            || state.booked.len() != self.booked.len()
            || state.plans.len() != n
            || state.calendar.len() != n + 2
        {
            return Err(format!("the scene has {n} disks, the checkpoint {}", state.disks.len()));
        }
        self.grid.restore(state.grid)?;
        for (key, &time) in state.calendar.iter().enumerate() {
            self.calendar.set(key, time);
        }
        // Copied into the tables in place: they stay on the pages they were given.
        self.disks.copy_from_slice(&state.disks);
        self.booked.copy_from_slice(&state.booked);
        self.plans.copy_from_slice(&state.plans);
        self.now = state.now;
        self.frames_taken = state.frames_taken;
        self.last_disk = state.last_disk;
        self.receding_streak = state.receding_streak;
        self.null_pairs = state.null_pairs;
        self.merged = state.merged;
        self.counters = state.counters;
        self.energy_book = state.energy_book;
        self.overlaps.deepest = state.max_overlap;
        // The rules are the scene's: `vibrobed resume --set collapse.response=…` changes them.
        self.collapse = state.collapse.with_rules(*self.collapse.rules());
        self.progress = state.progress;
        Ok(())
    }

    /// Runs until the end time, the event budget or a stop (Some), or pauses (None) before the
    /// first event at or after `pause_at` other than the end, or when `interrupted()` says so
    /// (asked every 4096 events): a paused engine continues exactly where it stopped, saved or
    /// not. `tick` gets the current time every 65 536 events (for progress display).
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
            if key < n {
                // What the event reads first, loading together rather than one after another.
                prefetch(&self.disks[key]);
                prefetch(&self.plans[key]);
                self.progress.prefetch(key);
            }
            if key == n {
                self.take_frame(observer);
            } else {
                self.last_disk = key;
                self.progress.hit(key);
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
            if let Some(verdict) = self.progress.judge(total, self.now, self.setup.stall_window, self.setup.stall_span)
            {
                return Some(self.no_progress(verdict));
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

    /// The container's walls, for the boundary layer's contact geometry.
    #[inline]
    fn container(&self) -> Container<'_> {
        Container {
            width: self.setup.world.width,
            height: self.setup.world.height,
            profile: self.structure.as_ref().map(|s| &s.profile),
        }
    }

    /// Position of `disk` at `t`: free flight, or resting (carried by the bottom).
    #[inline]
    fn position_of(&self, disk: &Disk, t: Real) -> Vec2 {
        if disk.riding() {
            Vec2::new(disk.position.x + disk.velocity.x * (t - disk.time), self.drive.height(t) + disk.position.y)
        } else {
            disk.position_at(t, self.setup.world.gravity)
        }
    }

    /// Velocity of `disk` at `t`: free flight, or resting (carried by the bottom).
    #[inline]
    fn velocity_of(&self, disk: &Disk, t: Real) -> Vec2 {
        if disk.riding() {
            Vec2::new(disk.velocity.x, self.drive.velocity(t))
        } else {
            disk.velocity_at(t, self.setup.world.gravity)
        }
    }

    /// Deepest overlap seen so far, in m (0 if none): at collisions and in frames.
    pub fn max_overlap(&self) -> Real {
        self.overlaps.deepest
    }

    /// The nearest periodic image of a separation shorter than one period (the separation
    /// itself on a walled axis).
    #[inline]
    fn nearest_image(&self, dr: Vec2) -> Vec2 {
        self.periods.nearest_image(dr)
    }

    /// Positions, velocities and spins of every disk at `t` (≥ every disk's own time).
    pub fn state_at(&self, t: Real) -> Vec<(Vec2, Vec2, Real)> {
        self.disks.iter().map(|disk| (self.position_of(disk, t), self.velocity_of(disk, t), disk.spin)).collect()
    }

    /// Total kinetic plus potential energy at `t`.
    pub fn energy_at(&self, t: Real) -> Real {
        let g = self.setup.world.gravity;
        self.disks
            .iter()
            .map(|disk| {
                self.setup.world.disk.energy(self.position_of(disk, t).y, self.velocity_of(disk, t), disk.spin, g)
            })
            .sum()
    }

    /// Closes the energy ledger at the current time.
    pub fn finish(&mut self) -> Ledger {
        let t = self.now;
        let riding: Vec<usize> = (0..self.disks.len()).filter(|&i| self.disks[i].riding()).collect();
        let riding_work: Real = riding.iter().map(|&i| self.riding_work(i, t)).sum();
        self.energy_book.work(riding_work);
        for i in riding {
            self.booked[i] = t;
        }
        let final_energy = self.energy_at(t);
        self.energy_book.close(final_energy)
    }

    /// Work done by the bottom (through its supports) on a resting disk from its booked time
    /// to `t`: the change of its vertical kinetic and potential energy (its horizontal
    /// motion is untouched).
    fn riding_work(&self, i: usize, t: Real) -> Real {
        let (m, g, offset) = (self.setup.world.disk.mass, self.setup.world.gravity, self.disks[i].position.y);
        let vertical = |time: Real| {
            let speed = self.drive.velocity(time);
            0.5 * m * speed * speed + m * g * (self.drive.height(time) + offset)
        };
        vertical(t) - vertical(self.booked[i])
    }

    /// Brings disk `i` to the current time and returns its motion now: a free disk's stored
    /// state becomes its state now; a resting disk's riding work is booked to now, its height
    /// above the bottom and its horizontal reference kept (see [`Engine::slide`]).
    #[inline]
    fn bring_to_now(&mut self, i: usize) -> Motion {
        let t = self.now;
        let velocity = self.velocity_of(&self.disks[i], t);
        if self.disks[i].riding() {
            self.energy_book.work(self.riding_work(i, t));
            self.booked[i] = t;
        } else {
            let position = self.position_of(&self.disks[i], t);
            let disk = &mut self.disks[i];
            disk.position = position;
            disk.velocity = velocity;
            disk.time = t;
        }
        Motion { velocity, spin: self.disks[i].spin }
    }
}
