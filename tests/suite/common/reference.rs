//! An all-pairs reference scheduler for the event-driven engine, deliberately simple.
//!
//! All disks are kept at one common time: at every event every disk is advanced to the event
//! time. There are no cells, no lazy per-disk times, no calendar and no validity stamps: at each
//! step every pair and every disk–container contact is predicted from scratch and the global
//! earliest one is executed. It is O(N²) per event.
//!
//! What it shares with the engine is the physics, not the scheduling: the pure predictors
//! (`time_to_contact`, `time_to_vertical_wall`, the drive's plate/lid root finder, here always
//! asked with a full horizon of one drive cycle) and the collision operators of
//! `physics::collide`, with the restitution law, tangential model, drive and disk properties
//! built from the scene exactly as `vibrobed::event::simulate` builds them.
//!
//! Like the engine, it applies no impulse to a contact found receding at its time. Unlike the
//! engine it checks that a predicted surface contact is one: if the disk is more than 1e-9 d
//! away (the root finder's conservative answer when it hits its iteration cap), it only
//! predicts again from there, so such an answer executed as a collision by the engine would
//! show up as a difference. Runs that stop advancing time (the corner collapse described in
//! `tests/suite/oracle.rs`) are stopped and flagged instead of looping for ever.

use vibrobed::math::{Real, Vec2};
use vibrobed::observer::CollisionKind;
use vibrobed::physics::collide::{Motion, disk_disk, disk_surface};
use vibrobed::physics::drive::{FixedDrive, SineDrive};
use vibrobed::physics::energy::DiskProperties;
use vibrobed::physics::restitution::{ConstantLaw, PaperLaw, RestitutionLaw};
use vibrobed::physics::surfaces::SurfacePredictor;
use vibrobed::physics::tangential::{Frictionless, RoughReverseWalls, RoughSmoothWalls, Tangential};
use vibrobed::predict::disk_disk::time_to_contact;
use vibrobed::predict::disk_line::time_to_vertical_wall;
use vibrobed::predict::disk_plate::VerticalMotion;
use vibrobed::scene::initial::initial_disks;
use vibrobed::scene::model::{self, Scene, WallTangential};

/// One collision as the reference executed it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Recorded {
    /// Simulated time in s.
    pub time: Real,
    /// Who collided (the reference names pairs as (lower index, higher index)).
    pub kind: CollisionKind,
    /// Normal approach speed before the collision, m/s.
    pub normal_speed: Real,
}

/// What the reference did besides collisions.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ReferenceStats {
    /// Events executed (collisions, receding contacts, re-checks).
    pub steps: u64,
    /// Predicted contacts found receding at their time (round-off): no impulse, as in the engine.
    pub receding: u64,
    /// Surface "contacts" at which the disk was clearly not touching (a conservative answer of
    /// the root finder, or the end of the horizon): nothing is applied, everything is predicted
    /// again from there.
    pub rechecks: u64,
    /// Energy dissipated by collisions, J.
    pub dissipated_j: Real,
    /// Work done by the container, J.
    pub wall_work_j: Real,
    /// Set when [`STALL_EVENTS`] events in a row advanced time by less than [`STALL_SPAN`]
    /// (relative to the drive period): the time of the first of them. The run then stops.
    pub stalled_at: Option<Real>,
}

/// Events in a row that must advance the time for a run to count as moving.
pub const STALL_EVENTS: u64 = 10_000;
/// Least advance of those events, in drive periods (the engine's criterion, over fewer events).
pub const STALL_SPAN: Real = 1e-9;

/// A running reference simulation (object-safe, so the scene's effects can be dispatched once).
pub trait ReferenceSim {
    /// Runs until `end_time` (every disk is then advanced to it) or until `max_collisions`
    /// more collisions were recorded into `out` (the state is then at the last collision),
    /// whichever comes first, or until it stalls (see [`ReferenceStats::stalled_at`]).
    /// Energies at the times of `samples` (those at or after now; a run continuing another
    /// should not repeat its last sample) are pushed to `energies` as (time, energy),
    /// extrapolated from free flight without changing the state.
    fn run(
        &mut self,
        end_time: Real,
        max_collisions: usize,
        samples: &[Real],
        out: &mut Vec<Recorded>,
        energies: &mut Vec<(Real, Real)>,
    );
    /// The common current time.
    fn now(&self) -> Real;
    /// Position, velocity and spin of every disk now.
    fn state(&self) -> Vec<(Vec2, Vec2, Real)>;
    /// Kinetic plus potential energy now (the engine's definition).
    fn energy(&self) -> Real;
    /// Counts and energy ledger.
    fn stats(&self) -> ReferenceStats;
}

/// Position, velocity and spin of one disk.
pub type DiskState = (Vec2, Vec2, Real);

/// The reference for `scene`, starting from `initial_disks(scene)` at t = 0.
pub fn reference_for(scene: &Scene) -> Box<dyn ReferenceSim> {
    let initial: Vec<DiskState> = initial_disks(scene).iter().map(|k| (k.position, k.velocity, k.spin)).collect();
    reference_at(scene, 0.0, &initial)
}

/// The reference for `scene` starting at time `time` (the drive's phase is ω·time) from `state`.
pub fn reference_at(scene: &Scene, time: Real, state: &[DiskState]) -> Box<dyn ReferenceSim> {
    let start = Start { time, state };
    match scene.restitution {
        model::Restitution::Paper { b, alpha, e, v0_m_s } => {
            let law = PaperLaw::new(b, alpha, e, v0_m_s, scene.gravity_m_s2, scene.disks.diameter_m);
            with_law(scene, start, law)
        }
        model::Restitution::Constant(e) => with_law(scene, start, ConstantLaw(e)),
    }
}

/// Where a reference run starts.
#[derive(Clone, Copy)]
struct Start<'a> {
    time: Real,
    state: &'a [DiskState],
}

// The effect dispatch of `vibrobed::event::simulate_with`, case by case.
fn with_law<R: RestitutionLaw>(scene: &Scene, start: Start<'_>, law: R) -> Box<dyn ReferenceSim> {
    match scene.rotation {
        model::Rotation::Off => with_tangential(scene, start, law, Frictionless),
        model::Rotation::Rough { delta, walls: WallTangential::Reverse } => {
            with_tangential(scene, start, law, RoughReverseWalls { delta })
        }
        model::Rotation::Rough { delta, walls: WallTangential::Smooth } => {
            with_tangential(scene, start, law, RoughSmoothWalls { delta })
        }
    }
}

fn with_tangential<R: RestitutionLaw, T: Tangential>(
    scene: &Scene,
    start: Start<'_>,
    law: R,
    tangential: T,
) -> Box<dyn ReferenceSim> {
    match scene.drive {
        model::Drive::Sine { frequency_hz, gamma } => {
            let drive = SineDrive::from_gamma(frequency_hz, gamma, scene.gravity_m_s2);
            Box::new(Reference::new(scene, start, law, tangential, drive))
        }
        model::Drive::Fixed { .. } => Box::new(Reference::new(scene, start, law, tangential, FixedDrive)),
    }
}

/// What the earliest event is.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Next {
    Pair(usize, usize),
    Left(usize),
    Right(usize),
    Bottom(usize),
    Lid(usize),
    /// Nothing within the horizon: advance and predict again.
    Horizon,
}

struct Reference<R, T, D> {
    law: R,
    tangential: T,
    drive: D,
    disk: DiskProperties,
    gravity: Real,
    width: Real,
    height: Real,
    /// Horizon of the plate/lid predictions: one drive cycle.
    horizon: Real,
    /// A surface contact with a gap above this is not a contact (1e-9 d: far above round-off).
    touching: Real,
    now: Real,
    position: Vec<Vec2>,
    velocity: Vec<Vec2>,
    spin: Vec<Real>,
    stats: ReferenceStats,
}

impl<R: RestitutionLaw, T: Tangential, D: SurfacePredictor> Reference<R, T, D> {
    fn new(scene: &Scene, start: Start<'_>, law: R, tangential: T, drive: D) -> Self {
        let d = scene.disks.diameter_m;
        let delta = match scene.rotation {
            model::Rotation::Off => None,
            model::Rotation::Rough { delta, .. } => Some(delta),
        };
        Reference {
            law,
            tangential,
            drive,
            disk: DiskProperties::new(d, scene.disks.mass_kg, delta),
            gravity: scene.gravity_m_s2,
            width: scene.container.width_d * d,
            height: scene.container.height_d * d,
            horizon: scene.drive.period_s(),
            touching: 1e-9 * d,
            now: start.time,
            position: start.state.iter().map(|k| k.0).collect(),
            velocity: start.state.iter().map(|k| k.1).collect(),
            spin: start.state.iter().map(|k| k.2).collect(),
            stats: ReferenceStats::default(),
        }
    }

    /// The globally earliest event, predicted from scratch.
    fn earliest(&self) -> (Real, Next) {
        let t = self.now;
        let r = self.disk.radius;
        let sigma = 2.0 * r;
        let g = self.gravity;
        let mut best = (t + self.horizon, Next::Horizon);
        let n = self.position.len();
        for i in 0..n {
            let (pi, vi) = (self.position[i], self.velocity[i]);
            for j in i + 1..n {
                if let Some(tau) = time_to_contact(self.position[j] - pi, self.velocity[j] - vi, sigma)
                    && t + tau < best.0
                {
                    best = (t + tau, Next::Pair(i, j));
                }
            }
            let mut consider = |tau: Option<Real>, next: Next| {
                if let Some(tau) = tau
                    && t + tau < best.0
                {
                    best = (t + tau, next);
                }
            };
            consider(time_to_vertical_wall(pi.x, vi.x, r, 0.0, true), Next::Left(i));
            consider(time_to_vertical_wall(pi.x, vi.x, r, self.width, false), Next::Right(i));
            let vertical = VerticalMotion { z: pi.y, vz: vi.y, g };
            consider(self.drive.time_to_bottom(t, vertical, r, 0.0, self.horizon), Next::Bottom(i));
            consider(self.drive.time_to_lid(t, vertical, r, self.height, self.horizon), Next::Lid(i));
        }
        best
    }

    /// Free flight of every disk to `time`.
    fn advance(&mut self, time: Real) {
        let dt = time - self.now;
        let g = self.gravity;
        for (p, v) in self.position.iter_mut().zip(self.velocity.iter_mut()) {
            p.x += v.x * dt;
            p.y += (v.y - 0.5 * g * dt) * dt;
            v.y -= g * dt;
        }
        self.now = time;
    }

    fn energy_at(&self, time: Real) -> Real {
        let dt = time - self.now;
        let g = self.gravity;
        (0..self.position.len())
            .map(|i| {
                let (p, v) = (self.position[i], self.velocity[i]);
                let y = p.y + (v.y - 0.5 * g * dt) * dt;
                self.disk.energy(y, Vec2::new(v.x, v.y - g * dt), self.spin[i], g)
            })
            .sum()
    }

    /// Executes the event (the state is at its time); returns the collision, with its normal
    /// speed, if one happened.
    fn execute(&mut self, next: Next) -> Option<(CollisionKind, Real)> {
        let t = self.now;
        let r = self.disk.radius;
        match next {
            Next::Horizon => None,
            Next::Pair(i, j) => {
                let n = (self.position[j] - self.position[i]).normalize();
                let a = Motion { velocity: self.velocity[i], spin: self.spin[i] };
                let b = Motion { velocity: self.velocity[j], spin: self.spin[j] };
                let outcome = disk_disk(&self.law, &self.tangential, &self.disk, n, a, b);
                if outcome.normal_speed <= 0.0 {
                    self.stats.receding += 1;
                    return None;
                }
                let (a, b) = outcome.apply(a, b);
                (self.velocity[i], self.spin[i]) = (a.velocity, a.spin);
                (self.velocity[j], self.spin[j]) = (b.velocity, b.spin);
                self.stats.dissipated_j += outcome.dissipated;
                Some((CollisionKind::Pair(i, j), outcome.normal_speed))
            }
            Next::Left(i) | Next::Right(i) | Next::Bottom(i) | Next::Lid(i) => {
                let p = self.position[i];
                let plate = self.drive.height(t);
                let (normal, gap, kind) = match next {
                    Next::Left(_) => (Vec2::new(-1.0, 0.0), p.x - r, CollisionKind::LeftWall(i)),
                    Next::Right(_) => (Vec2::new(1.0, 0.0), self.width - p.x - r, CollisionKind::RightWall(i)),
                    Next::Bottom(_) => (Vec2::new(0.0, -1.0), p.y - r - plate, CollisionKind::Bottom(i)),
                    _ => (Vec2::new(0.0, 1.0), plate + self.height - p.y - r, CollisionKind::Lid(i)),
                };
                if gap > self.touching {
                    self.stats.rechecks += 1;
                    return None;
                }
                let wall_velocity = Vec2::new(0.0, self.drive.velocity(t));
                let a = Motion { velocity: self.velocity[i], spin: self.spin[i] };
                let outcome = disk_surface(&self.law, &self.tangential, &self.disk, normal, wall_velocity, a);
                if outcome.normal_speed <= 0.0 {
                    self.stats.receding += 1;
                    return None;
                }
                let a = outcome.apply(a);
                (self.velocity[i], self.spin[i]) = (a.velocity, a.spin);
                self.stats.dissipated_j += outcome.dissipated;
                self.stats.wall_work_j += outcome.work;
                Some((kind, outcome.normal_speed))
            }
        }
    }
}

impl<R: RestitutionLaw, T: Tangential, D: SurfacePredictor> ReferenceSim for Reference<R, T, D> {
    fn run(
        &mut self,
        end_time: Real,
        max_collisions: usize,
        samples: &[Real],
        out: &mut Vec<Recorded>,
        energies: &mut Vec<(Real, Real)>,
    ) {
        let now = self.now;
        let mut samples = samples.iter().copied().filter(|&s| s >= now).peekable();
        let mut recorded = 0;
        let mut window = (self.stats.steps, self.now);
        while recorded < max_collisions {
            if self.stats.steps - window.0 >= STALL_EVENTS {
                if self.now - window.1 < STALL_SPAN * self.horizon {
                    self.stats.stalled_at = Some(window.1);
                    return;
                }
                window = (self.stats.steps, self.now);
            }
            let (time, next) = self.earliest();
            let time = time.min(end_time);
            while let Some(s) = samples.next_if(|&s| s <= time) {
                energies.push((s, self.energy_at(s)));
            }
            self.advance(time);
            if time == end_time {
                return;
            }
            self.stats.steps += 1;
            if let Some((kind, normal_speed)) = self.execute(next) {
                out.push(Recorded { time, kind, normal_speed });
                recorded += 1;
            }
        }
    }

    fn now(&self) -> Real {
        self.now
    }

    fn state(&self) -> Vec<(Vec2, Vec2, Real)> {
        (0..self.position.len()).map(|i| (self.position[i], self.velocity[i], self.spin[i])).collect()
    }

    fn energy(&self) -> Real {
        self.energy_at(self.now)
    }

    fn stats(&self) -> ReferenceStats {
        self.stats
    }
}
