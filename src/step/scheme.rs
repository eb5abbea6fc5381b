//! The time-driven stepper: state of every disk at one common time, advanced one fixed step at
//! a time by detect → sort → collide (each disk at most once) → drift. The rules are in the
//! module doc of [`crate::step`].

use super::neighbours::NeighbourList;
use super::{ROUND_OFF_MARGIN, StepCollisions, StepStop};
use crate::math::{Real, Vec2};
use crate::observer::{Frame, Observer};
use crate::physics::boundary::{Container, Periodic, Periods, Surface};
use crate::physics::collide::{Motion, disk_disk};
use crate::physics::energy::{EnergyBook, Ledger};
use crate::physics::restitution::RestitutionLaw;
use crate::physics::surfaces::{SurfacePredictor, time_to_feature};
use crate::physics::tangential::Tangential;
use crate::plan::World;
use crate::predict::disk_disk::time_to_contact;
use crate::predict::disk_line::time_to_vertical_wall;
use crate::predict::disk_plate::VerticalMotion;
use crate::predict::profile::Profile;
use crate::scene::initial::InitialDisk;

/// Overlaps shallower than this fraction of a diameter are round-off, not counted as
/// overlapping (they still enter the deepest overlap).
pub const OVERLAP_TOLERANCE_D: Real = 1e-10;

/// The neighbour list's skin, in d (chosen by measurement: see `validation/accuracy/lammps/`).
const SKIN_D: Real = 0.5;

/// The container and run parameters the stepper needs, all SI.
#[derive(Debug, Clone, Copy)]
pub(crate) struct StepSetup {
    /// The container, the disks' properties, gravity and the schedule.
    pub world: World,
    pub dt: Real,
    pub max_steps: Option<u64>,
}

/// What a contact found in a step is with (its derived order breaks ties between contacts
/// at one time). Disks are numbered in `u32`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum With {
    Disk(u32),
    Surface(Surface),
}

/// A contact predicted within the current step: disk `first` meets `with` at `tau` after the
/// step's start (`first` < the partner for pairs); `depth` is how far they overlap at the
/// step's start (≤ 0 if they do not).
#[derive(Debug, Clone, Copy)]
struct StepContact {
    tau: Real,
    depth: Real,
    first: u32,
    with: With,
}

/// Everything of a stepper that changes as it runs, between two steps, exactly: with the scene
/// it continues the run bit for bit (a checkpoint). The contacts are found anew each step, the
/// neighbour list after a restore.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct StepperState {
    position: Vec<Vec2>,
    velocity: Vec<Vec2>,
    spin: Vec<Real>,
    frames_taken: u64,
    steps: u64,
    now: Real,
    collisions: StepCollisions,
    energy_book: EnergyBook,
    max_overlap: Real,
    overlapping_pairs: u64,
    container_overlaps: u64,
    unprocessed_contacts: u64,
    receding_contacts: u64,
}

impl StepperState {
    /// Simulated time of the state, in s.
    pub fn time(&self) -> Real {
        self.now
    }
}

/// The time-driven scheme, specialised to a restitution law, a tangential rule and a drive.
pub(crate) struct Stepper<R, T, D> {
    law: R,
    tangential: T,
    drive: D,
    setup: StepSetup,
    /// Each disk's state at `clock[i]` after the current step's start.
    position: Vec<Vec2>,
    velocity: Vec<Vec2>,
    spin: Vec<Real>,
    clock: Vec<Real>,
    /// Whether the disk has collided in the current step.
    used: Vec<bool>,
    neighbours: NeighbourList,
    /// Scratch: the listed pairs close enough to be asked in the current step.
    close: Vec<u32>,
    periods: Periods,
    contacts: Vec<StepContact>,
    /// The structured bottom (None: flat).
    profile: Option<Profile>,
    /// Bound on the plate's speed, A ω.
    plate_speed: Real,
    /// Frame buffers, reused.
    frame_positions: Vec<Vec2>,
    frame_velocities: Vec<Vec2>,
    frames_taken: u64,
    pub steps: u64,
    pub now: Real,
    pub collisions: StepCollisions,
    /// The energy book (closed into a ledger by `finish`).
    pub energy_book: EnergyBook,
    /// Deepest overlap at a step end, in m.
    pub max_overlap: Real,
    pub overlapping_pairs: u64,
    pub container_overlaps: u64,
    pub unprocessed_contacts: u64,
    pub receding_contacts: u64,
}

impl<R: RestitutionLaw, T: Tangential, D: SurfacePredictor> Stepper<R, T, D> {
    pub fn new(law: R, tangential: T, drive: D, setup: StepSetup, initial: &[InitialDisk]) -> Self {
        let n = initial.len();
        let mut stepper = Stepper {
            law,
            tangential,
            drive,
            setup,
            position: initial.iter().map(|k| k.position).collect(),
            velocity: initial.iter().map(|k| k.velocity).collect(),
            spin: initial.iter().map(|k| k.spin).collect(),
            clock: vec![0.0; n],
            used: vec![false; n],
            neighbours: NeighbourList::new(
                setup.world.width,
                setup.world.height,
                setup.world.periodic,
                SKIN_D * 2.0 * setup.world.disk.radius,
            ),
            close: Vec::new(),
            periods: Periods::new(setup.world.width, setup.world.height, setup.world.periodic),
            contacts: Vec::new(),
            profile: setup.world.structure.map(|shape| Profile::new(shape, setup.world.width)),
            plate_speed: (setup.world.amplitude * drive.max_acceleration()).sqrt(),
            frame_positions: vec![Vec2::zeros(); n],
            frame_velocities: vec![Vec2::zeros(); n],
            frames_taken: 0,
            steps: 0,
            now: 0.0,
            collisions: StepCollisions::default(),
            energy_book: EnergyBook::default(),
            max_overlap: 0.0,
            overlapping_pairs: 0,
            container_overlaps: 0,
            unprocessed_contacts: 0,
            receding_contacts: 0,
        };
        stepper.energy_book = EnergyBook::open(stepper.energy());
        stepper
    }

    /// The state between steps, exactly (for a checkpoint).
    pub fn save(&self) -> StepperState {
        StepperState {
            position: self.position.clone(),
            velocity: self.velocity.clone(),
            spin: self.spin.clone(),
            frames_taken: self.frames_taken,
            steps: self.steps,
            now: self.now,
            collisions: self.collisions,
            energy_book: self.energy_book,
            max_overlap: self.max_overlap,
            overlapping_pairs: self.overlapping_pairs,
            container_overlaps: self.container_overlaps,
            unprocessed_contacts: self.unprocessed_contacts,
            receding_contacts: self.receding_contacts,
        }
    }

    /// Puts back a state saved by [`Stepper::save`] from a stepper of the same scene and dt.
    pub fn restore(&mut self, state: StepperState) -> Result<(), String> {
        let n = self.position.len();
        if state.position.len() != n || state.velocity.len() != n || state.spin.len() != n {
            return Err(format!("the scene has {n} disks, the checkpoint {}", state.position.len()));
        }
        self.clock.iter_mut().for_each(|c| *c = 0.0);
        (self.position, self.velocity, self.spin) = (state.position, state.velocity, state.spin);
        self.neighbours.invalidate();
        self.frames_taken = state.frames_taken;
        self.steps = state.steps;
        self.now = state.now;
        self.collisions = state.collisions;
        self.energy_book = state.energy_book;
        self.max_overlap = state.max_overlap;
        self.overlapping_pairs = state.overlapping_pairs;
        self.container_overlaps = state.container_overlaps;
        self.unprocessed_contacts = state.unprocessed_contacts;
        self.receding_contacts = state.receding_contacts;
        Ok(())
    }

    /// Runs to the schedule's end time or the step budget; `tick` gets the time every 1024
    /// steps. Pauses (None) between steps once `pause_at` is reached or when `interrupted()`
    /// says so (asked every 16 steps); a paused stepper continues exactly, saved or not.
    pub fn run_until(
        &mut self,
        observer: &mut dyn Observer,
        tick: &mut dyn FnMut(Real),
        pause_at: Real,
        interrupted: &dyn Fn() -> bool,
    ) -> Option<StepStop> {
        let end = self.setup.world.schedule.end_time;
        let dt = self.setup.dt;
        let stop = loop {
            if self.now >= end {
                break StepStop::Completed;
            }
            if Some(self.steps) == self.setup.max_steps {
                break StepStop::StepBudget(self.steps);
            }
            if self.now >= pause_at || (self.steps & 0xF == 0 && interrupted()) {
                return None;
            }
            // Steps start at k·dt (no accumulated round-off); the last one ends at the end time.
            let mut next = (self.steps + 1) as Real * dt;
            if next > end || end - next <= 1e-9 * dt {
                next = end;
            }
            self.step(next - self.now, observer);
            self.now = next;
            self.steps += 1;
            if self.steps & 0x3FF == 0 {
                tick(self.now);
            }
        };
        // The state at the end: its overlaps, and a frame due exactly now.
        self.survey(0.0);
        while self.setup.world.schedule.frame_time(self.frames_taken) <= self.now {
            self.emit_frame(0.0, observer);
        }
        Some(stop)
    }

    /// Kinetic plus potential energy of the stored states (all at one time between steps).
    pub fn energy(&self) -> Real {
        let g = self.setup.world.gravity;
        (0..self.position.len())
            .map(|i| self.setup.world.disk.energy(self.position[i].y, self.velocity[i], self.spin[i], g))
            .sum()
    }

    /// Closes the energy ledger at the current time (between steps).
    pub fn finish(&mut self) -> Ledger {
        self.energy_book.close(self.energy())
    }

    /// Positions, velocities and spins now (between steps).
    pub fn state(&self) -> Vec<(Vec2, Vec2, Real)> {
        (0..self.position.len()).map(|i| (self.position[i], self.velocity[i], self.spin[i])).collect()
    }

    /// Number of disks.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// One step of length `h` from `self.now`: detect, sort, collide, drift (frames in between).
    fn step(&mut self, h: Real, observer: &mut dyn Observer) {
        self.survey(h);
        let mut contacts = std::mem::take(&mut self.contacts);
        order(&mut contacts);
        for contact in &contacts {
            while self.setup.world.schedule.frame_time(self.frames_taken) - self.now <= contact.tau {
                self.emit_frame(self.setup.world.schedule.frame_time(self.frames_taken) - self.now, observer);
            }
            self.process(contact, observer);
        }
        contacts.clear();
        self.contacts = contacts;
        while self.setup.world.schedule.frame_time(self.frames_taken) - self.now < h {
            self.emit_frame(self.setup.world.schedule.frame_time(self.frames_taken) - self.now, observer);
        }
        self.drift_all(h);
    }

    /// Collides `contact` unless one of its disks has already collided in this step.
    fn process(&mut self, contact: &StepContact, observer: &mut dyn Observer) {
        let first = contact.first as usize;
        let partner = match contact.with {
            With::Disk(j) => Some(j as usize),
            _ => None,
        };
        if self.used[first] || partner.is_some_and(|j| self.used[j]) {
            self.unprocessed_contacts += 1;
            return;
        }
        match contact.with {
            With::Disk(j) => self.collide_pair(first, j as usize, contact.tau, observer),
            With::Surface(surface) => self.collide_surface(first, surface, contact.tau, observer),
        }
    }

    /// Moves every disk in free flight from its stored state to the step's end, `h` after its
    /// start, folded back into the box on periodic axes.
    fn drift_all(&mut self, h: Real) {
        let (width, height, periodic) = (self.setup.world.width, self.setup.world.height, self.setup.world.periodic);
        for i in 0..self.position.len() {
            let (p, v) = self.drift(i, h);
            self.position[i] = wrap(p, width, height, periodic);
            self.neighbours.record_fold(i, p - self.position[i]);
            self.velocity[i] = v;
            self.clock[i] = 0.0;
            self.used[i] = false;
        }
    }

    /// Books the overlaps of the state at the step's start and collects the contacts predicted
    /// within `h` (none for h = 0).
    fn survey(&mut self, h: Real) {
        let sigma = 2.0 * self.setup.world.disk.radius;
        self.neighbours.update(&self.position, &self.velocity, sigma, h);
        let mut contacts = std::mem::take(&mut self.contacts);
        let deepest = self.pair_contacts(h, &mut contacts).max(self.container_contacts(h, &mut contacts));
        self.max_overlap = self.max_overlap.max(deepest);
        self.contacts = contacts;
    }

    /// Pushes the contacts of the listed pairs within `h` and books the overlapping pairs;
    /// returns the deepest pair overlap (0 if none).
    fn pair_contacts(&mut self, h: Real, contacts: &mut Vec<StepContact>) -> Real {
        let sigma = 2.0 * self.setup.world.disk.radius;
        let tolerance = OVERLAP_TOLERANCE_D * sigma;
        let close = self.close_pairs(h);
        let (mut deepest, mut overlapping): (Real, u64) = (0.0, 0);
        for &k in &close {
            let [i, j] = self.neighbours.pairs()[k as usize];
            let (dr, dv) = self.separation(i as usize, j as usize);
            let depth = sigma - dr.norm();
            if depth > 0.0 {
                deepest = deepest.max(depth);
                overlapping += u64::from(depth > tolerance);
            }
            if let Some(tau) = time_to_contact(dr, dv, sigma)
                && tau < h
            {
                contacts.push(StepContact { tau, depth, first: i, with: With::Disk(j) });
            }
        }
        self.close = close;
        self.overlapping_pairs += overlapping;
        deepest
    }

    /// The listed pairs (indexes into the list) that may overlap now or touch within `h`: with
    /// b = dr·dv and c = |dr|² − σ², a pair overlaps only if c < 0, and touches at τ < h only
    /// if b < 0 and c = −2bτ − |dv|²τ² < −2bh (the bound of `time_to_contact_within`, with
    /// margins that round-off cannot cross). Without branches, so that the few close pairs
    /// cost no mispredictions.
    fn close_pairs(&mut self, h: Real) -> Vec<u32> {
        let sigma = 2.0 * self.setup.world.disk.radius;
        let (overlap_bound, touch_bound) = (sigma * sigma * ROUND_OFF_MARGIN, -2.0 * h * (1.0 + ROUND_OFF_MARGIN));
        let mut close = std::mem::take(&mut self.close);
        close.resize(self.neighbours.pairs().len(), 0);
        let mut count = 0;
        for (k, &[i, j]) in self.neighbours.pairs().iter().enumerate() {
            let (dr, dv) = self.separation(i as usize, j as usize);
            let (b, c) = (dr.dot(&dv), dr.norm_squared() - sigma * sigma);
            close[count] = k as u32;
            count += usize::from((c < overlap_bound) | ((b < 0.0) & (c <= touch_bound * b)));
        }
        close.truncate(count);
        close
    }

    /// The separation xⱼ − xᵢ (nearest image) and relative velocity vⱼ − vᵢ of disks i and j.
    #[inline(always)]
    fn separation(&self, i: usize, j: usize) -> (Vec2, Vec2) {
        (self.periods.nearest_image(self.position[j] - self.position[i]), self.velocity[j] - self.velocity[i])
    }

    /// Pushes the disks' contacts with the container within `h` and books the disks reaching
    /// into it; returns the deepest of those overlaps (0 if none).
    fn container_contacts(&mut self, h: Real, contacts: &mut Vec<StepContact>) -> Real {
        let tolerance = OVERLAP_TOLERANCE_D * 2.0 * self.setup.world.disk.radius;
        let plate = self.drive.height(self.now);
        let (mut deepest, mut overlapping): (Real, u64) = (0.0, 0);
        for i in 0..self.position.len() {
            let depth = self.boundaries(i, h, plate, contacts);
            if depth > 0.0 {
                deepest = deepest.max(depth);
                overlapping += u64::from(depth > tolerance);
            }
        }
        self.container_overlaps += overlapping;
        deepest
    }

    /// Pushes disk `i`'s contacts with the container within `h`, the plate's mean level being
    /// at `plate` now; returns how deep it reaches into the container now (≤ 0 if not).
    #[inline]
    fn boundaries(&self, i: usize, h: Real, plate: Real, contacts: &mut Vec<StepContact>) -> Real {
        let r = self.setup.world.disk.radius;
        let (p, v) = (self.position[i], self.velocity[i]);
        let mut push = |tau: Option<Real>, depth: Real, with: With| {
            if let Some(tau) = tau
                && tau < h
            {
                contacts.push(StepContact { tau, depth, first: i as u32, with });
            }
        };
        let mut depth = Real::NEG_INFINITY;
        if !self.setup.world.periodic.x {
            let (left, right) = (r - p.x, p.x + r - self.setup.world.width);
            depth = depth.max(left).max(right);
            // A wall is asked only by a disk that can reach it within the step.
            let sweep = v.x.abs() * h * (1.0 + ROUND_OFF_MARGIN);
            if -left <= sweep {
                push(time_to_vertical_wall(p.x, v.x, r, 0.0, true), left, With::Surface(Surface::LeftWall));
            }
            if -right <= sweep {
                let width = self.setup.world.width;
                push(time_to_vertical_wall(p.x, v.x, r, width, false), right, With::Surface(Surface::RightWall));
            }
        }
        if !self.setup.world.periodic.z {
            let t = self.now;
            let g = self.setup.world.gravity;
            let (floor_gap, lid_gap) = (p.y - r - plate, plate + self.setup.world.height - p.y - r);
            depth = depth.max(-lid_gap);
            // How far the gap to a surface can close within the step: only then is it searched.
            let reach = (v.y.abs() + self.plate_speed) * h + 0.5 * (g + self.drive.max_acceleration()) * h * h;
            let motion = VerticalMotion { z: p.y, vz: v.y, g };
            match &self.profile {
                None => {
                    depth = depth.max(-floor_gap);
                    if floor_gap <= reach {
                        push(
                            self.drive.time_to_bottom(t, motion, r, 0.0, h),
                            -floor_gap,
                            With::Surface(Surface::Bottom),
                        );
                    }
                }
                // Farther above the bumps than `reach`, the disk neither touches the structure
                // within the step nor reaches into it now (its gap to every piece is positive).
                Some(profile) if floor_gap - profile.shape.height <= reach => {
                    let into = profile.overlap(p.x, p.y - plate, r);
                    depth = depth.max(into);
                    let sweep = v.x.abs() * h;
                    for feature in profile.features_in(p.x - sweep, p.x + sweep, r) {
                        let (tau, surface) = time_to_feature(&self.drive, t, profile, feature, (p, v), g, r, h);
                        push(tau, into, With::Surface(surface));
                    }
                }
                Some(_) => {}
            }
            if lid_gap <= reach {
                push(
                    self.drive.time_to_lid(t, motion, r, self.setup.world.height, h),
                    -lid_gap,
                    With::Surface(Surface::Lid),
                );
            }
        }
        depth
    }

    /// Position and velocity of disk `i` at `offset` after the step's start, in free flight
    /// from its stored state.
    #[inline]
    fn drift(&self, i: usize, offset: Real) -> (Vec2, Vec2) {
        let g = self.setup.world.gravity;
        let s = offset - self.clock[i];
        let (p, v) = (self.position[i], self.velocity[i]);
        (Vec2::new(p.x + v.x * s, p.y + (v.y - 0.5 * g * s) * s), Vec2::new(v.x, v.y - g * s))
    }

    /// Moves disk `i`'s stored state to `offset` and returns its motion there.
    #[inline]
    fn bring_to(&mut self, i: usize, offset: Real) -> Motion {
        let (p, v) = self.drift(i, offset);
        self.position[i] = p;
        self.velocity[i] = v;
        self.clock[i] = offset;
        Motion { velocity: v, spin: self.spin[i] }
    }

    /// The container's walls, for the boundary layer's contact geometry.
    #[inline]
    fn container(&self) -> Container<'_> {
        Container { width: self.setup.world.width, height: self.setup.world.height, profile: self.profile.as_ref() }
    }

    fn collide_pair(&mut self, i: usize, j: usize, tau: Real, observer: &mut dyn Observer) {
        let (a, b) = (self.bring_to(i, tau), self.bring_to(j, tau));
        let dr = self.periods.nearest_image(self.position[j] - self.position[i]);
        let n = dr / dr.norm();
        let outcome = disk_disk(&self.law, &self.tangential, &self.setup.world.disk, n, a, b);
        if outcome.normal_speed <= 0.0 {
            self.receding_contacts += 1;
            return;
        }
        let (a, b) = outcome.apply(a, b);
        self.set_motion(i, a);
        self.set_motion(j, b);
        self.collisions.disk_disk += 1;
        let event = outcome.event(self.now + tau, i, j);
        self.energy_book.book(&event);
        observer.collision(&event);
    }

    fn collide_surface(&mut self, i: usize, surface: Surface, tau: Real, observer: &mut dyn Observer) {
        let a = self.bring_to(i, tau);
        let t = self.now + tau;
        let contact = self.container().contact(surface, self.position[i], self.setup.world.disk.radius, &self.drive, t);
        let outcome = contact.collide(&self.law, &self.tangential, &self.setup.world.disk, a);
        if outcome.normal_speed <= 0.0 {
            self.receding_contacts += 1;
            return;
        }
        self.set_motion(i, outcome.apply(a));
        match surface {
            Surface::Bottom => self.collisions.plate += 1,
            Surface::Lid => self.collisions.lid += 1,
            Surface::Top | Surface::Face(_) | Surface::Corner(_) => self.collisions.structure += 1,
            Surface::LeftWall | Surface::RightWall => self.collisions.side_wall += 1,
        }
        let event = contact.event(&outcome, t, i);
        self.energy_book.book(&event);
        observer.collision(&event);
    }

    #[inline]
    fn set_motion(&mut self, i: usize, motion: Motion) {
        self.velocity[i] = motion.velocity;
        self.spin[i] = motion.spin;
        self.used[i] = true;
    }

    /// Hands the observer the next frame, at `offset` after the step's start: every disk
    /// drifted there from its stored state (the state itself is not changed).
    fn emit_frame(&mut self, offset: Real, observer: &mut dyn Observer) {
        let (width, height, periodic) = (self.setup.world.width, self.setup.world.height, self.setup.world.periodic);
        for i in 0..self.position.len() {
            let (p, v) = self.drift(i, offset);
            self.frame_positions[i] = wrap(p, width, height, periodic);
            self.frame_velocities[i] = v;
        }
        let time = self.setup.world.schedule.frame_time(self.frames_taken);
        observer.frame(&Frame {
            time,
            plate_height: self.drive.height(time),
            plate_velocity: self.drive.velocity(time),
            positions: &self.frame_positions,
            velocities: &self.frame_velocities,
            spins: &self.spin,
        });
        self.frames_taken += 1;
    }

    /// Frames handed to the observer.
    pub fn frames_taken(&self) -> u64 {
        self.frames_taken
    }
}

/// Sorts contacts by time; ties (contacts overlapping at the step's start all have τ = 0)
/// deepest first, then by disk numbers: deterministic, and no contact is starved for ever.
fn order(contacts: &mut [StepContact]) {
    contacts.sort_unstable_by(|a, b| {
        a.tau.total_cmp(&b.tau).then(b.depth.total_cmp(&a.depth)).then(a.first.cmp(&b.first)).then(a.with.cmp(&b.with))
    });
}

/// `p` brought back into the box on periodic axes (a disk moves less than a period per step).
#[inline]
fn wrap(mut p: Vec2, width: Real, height: Real, periodic: Periodic) -> Vec2 {
    let fold = |x: Real, length: Real| {
        if x < 0.0 {
            let y = x + length;
            if y >= length { 0.0 } else { y }
        } else if x >= length {
            x - length
        } else {
            x
        }
    };
    if periodic.x {
        p.x = fold(p.x, width);
    }
    if periodic.z {
        p.y = fold(p.y, height);
    }
    p
}
