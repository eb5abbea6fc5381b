//! Frames handed to the observer, and the overlap check: an observer of those frames
//! ([`OverlapCheck`]) that knows only the container, fed too with the depths the engine meets
//! at its collisions and, for debugging, with every pair after every event.

use super::Engine;
use crate::event::calendar::Calendar;
use crate::math::{Real, Vec2};
use crate::observer::{Frame, Observer};
use crate::physics::boundary::{Periodic, Periods, cell_block};
use crate::physics::restitution::RestitutionLaw;
use crate::physics::surfaces::SurfacePredictor;
use crate::physics::tangential::Tangential;
use crate::plan::World;
use crate::predict::profile::Profile;

/// No disk in a cell of the frame's binning.
const NONE: u32 = u32::MAX;

/// The deepest disk–disk or disk–container overlap seen: an observer of frames (each checked
/// in O(N) with a binning of its own, cells at least a diameter wide), also told the depths the
/// engine meets at collisions.
pub(super) struct OverlapCheck {
    /// Deepest overlap seen, in m (0 if none).
    pub(super) deepest: Real,
    radius: Real,
    width: Real,
    height: Real,
    periodic: Periodic,
    periods: Periods,
    /// The structured bottom, in m (None: flat).
    profile: Option<Profile>,
    /// The binning of the latest frame: the first disk of each cell, the next of each disk and
    /// each disk's (column, row).
    head: Vec<u32>,
    next: Vec<u32>,
    cells: Vec<(usize, usize)>,
}

impl OverlapCheck {
    /// A check of the container of `world`, its structured bottom being `profile`.
    pub(super) fn new(world: &World, profile: Option<Profile>) -> OverlapCheck {
        OverlapCheck {
            deepest: 0.0,
            radius: world.disk.radius,
            width: world.width,
            height: world.height,
            periodic: world.periodic,
            periods: Periods::new(world.width, world.height, world.periodic),
            profile,
            head: Vec::new(),
            next: Vec::new(),
            cells: Vec::new(),
        }
    }

    /// Takes in an overlap of `depth` m (≤ 0: none).
    #[inline]
    pub(super) fn record(&mut self, depth: Real) {
        if depth > self.deepest {
            self.deepest = depth;
        }
    }

    /// Depth of the overlap of disks at `a` and `b` (≤ 0 if apart), through the nearest image.
    #[inline]
    fn pair_depth(&self, a: Vec2, b: Vec2) -> Real {
        2.0 * self.radius - self.periods.nearest_image(b - a).norm()
    }

    /// How deep a disk at `p` reaches into a wall, the bottom or the lid with the plate's mean
    /// level at `plate` (≤ 0 if not).
    fn container_depth(&self, p: Vec2, plate: Real) -> Real {
        let r = self.radius;
        let sides = if self.periodic.x { Real::NEG_INFINITY } else { (r - p.x).max(p.x + r - self.width) };
        let bottom = match &self.profile {
            None => plate + r - p.y,
            Some(profile) => profile.overlap(p.x, p.y - plate, r),
        };
        let ends = if self.periodic.z { Real::NEG_INFINITY } else { bottom.max(p.y + r - plate - self.height) };
        sides.max(ends)
    }

    /// The debugging check: every pair and every disk against the container (O(N²)).
    pub(super) fn all_pairs(&mut self, positions: &[Vec2], plate: Real) {
        let mut deepest: Real = 0.0;
        for i in 0..positions.len() {
            deepest = deepest.max(self.container_depth(positions[i], plate));
            for j in i + 1..positions.len() {
                deepest = deepest.max(self.pair_depth(positions[i], positions[j]));
            }
        }
        self.record(deepest);
    }

    /// The cell (column, row) of a disk at `p` in a binning of `shape` cells of `size` from
    /// height `low`, clamped to the binning.
    #[inline]
    fn cell(p: Vec2, low: Real, size: Vec2, shape: (usize, usize)) -> (usize, usize) {
        let index = |x: Real, size: Real, n: usize| if size > 0.0 { ((x / size) as usize).min(n - 1) } else { 0 };
        (index(p.x, size.x, shape.0), index(p.y - low, size.y, shape.1))
    }
}

impl Observer for OverlapCheck {
    /// Checks every pair of neighbours (cells at least a diameter wide, wrapped on periodic
    /// axes) and every disk against the container.
    fn frame(&mut self, frame: &Frame<'_>) {
        let positions = frame.positions;
        let sigma = 2.0 * self.radius;
        let (low, high) = if self.periodic.z {
            (0.0, self.height)
        } else {
            positions.iter().fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), p| (lo.min(p.y), hi.max(p.y)))
        };
        let count = |length: Real| ((length / sigma).floor() as usize).max(1);
        let shape = (count(self.width), count(high - low));
        let size = Vec2::new(self.width / shape.0 as Real, (high - low) / shape.1 as Real);
        self.head.clear();
        self.head.resize(shape.0 * shape.1, NONE);
        self.next.clear();
        self.next.resize(positions.len(), NONE);
        self.cells.clear();
        for (i, &p) in positions.iter().enumerate() {
            let (column, row) = Self::cell(p, low, size, shape);
            let cell = row * shape.0 + column;
            self.next[i] = self.head[cell];
            self.head[cell] = i as u32;
            self.cells.push((column, row));
        }
        let mut deepest: Real = 0.0;
        for (i, &p) in positions.iter().enumerate() {
            let (column, row) = self.cells[i];
            let (c, r) = (column as isize, row as isize);
            let (cells, cell_count) = cell_block((c - 1, c + 1), (r - 1, r + 1), shape, self.periodic);
            for &cell in &cells[..cell_count] {
                let mut j = self.head[cell];
                while j != NONE {
                    if j as usize > i {
                        deepest = deepest.max(self.pair_depth(p, positions[j as usize]));
                    }
                    j = self.next[j as usize];
                }
            }
            deepest = deepest.max(self.container_depth(p, frame.plate_height));
        }
        self.record(deepest);
    }
}

impl<R: RestitutionLaw, T: Tangential, D: SurfacePredictor, C: Calendar> Engine<R, T, D, C> {
    /// Hands the observer a frame at the current time, and the overlap check before it.
    pub(super) fn take_frame(&mut self, observer: &mut dyn Observer) {
        let t = self.now;
        let state = self.state_at(t);
        let positions: Vec<Vec2> = state.iter().map(|s| s.0).collect();
        let velocities: Vec<Vec2> = state.iter().map(|s| s.1).collect();
        let spins: Vec<Real> = state.iter().map(|s| s.2).collect();
        let frame = Frame {
            time: t,
            plate_height: self.drive.height(t),
            plate_velocity: self.drive.velocity(t),
            positions: &positions,
            velocities: &velocities,
            spins: &spins,
        };
        self.overlaps.frame(&frame);
        observer.frame(&frame);
        self.counters.sample += 1;
        self.frames_taken += 1;
        self.calendar.set(self.disks.len(), self.setup.world.schedule.frame_time(self.frames_taken));
    }

    /// The debugging check of every pair, now.
    pub(super) fn check_all_pairs(&mut self) {
        let positions: Vec<Vec2> = self.state_at(self.now).iter().map(|s| s.0).collect();
        self.overlaps.all_pairs(&positions, self.drive.height(self.now));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::effects::{Schedule, disk_properties};
    use crate::scene::load::PAPER_SCENE;
    use crate::scene::load::load_scene_str;

    /// The paper scene's world (walled box 200 d × 100 d, flat bottom), in m, and d.
    fn paper_check(periodic: Periodic) -> (OverlapCheck, Real) {
        let scene = load_scene_str("paper", PAPER_SCENE, &[]).unwrap();
        let d = scene.disks.diameter_m;
        let world = World {
            disk: disk_properties(&scene),
            gravity: 9.81,
            width: 200.0 * d,
            height: 100.0 * d,
            amplitude: 0.0,
            periodic,
            structure: None,
            schedule: Schedule::of(&scene),
        };
        (OverlapCheck::new(&world, None), d)
    }

    fn frame_of<'a>(positions: &'a [Vec2], plate: Real) -> Frame<'a> {
        Frame { time: 0.0, plate_height: plate, plate_velocity: 0.0, positions, velocities: &[], spins: &[] }
    }

    /// A frame's deepest overlap is the all-pairs one: two disks 0.3 d into each other among
    /// disks apart, a disk 0.1 d into the plate, and across the periodic seam.
    #[test]
    fn a_frame_check_finds_the_deepest_overlap_as_all_pairs_does() {
        let (mut check, d) = paper_check(Periodic::default());
        let mut positions: Vec<Vec2> = (0..50).map(|k| Vec2::new((2.0 + 3.0 * k as Real) * d, 20.0 * d)).collect();
        positions.push(Vec2::new(100.0 * d, 50.0 * d));
        positions.push(Vec2::new(100.7 * d, 50.0 * d));
        check.frame(&frame_of(&positions, 0.0));
        assert!((check.deepest / d - 0.3).abs() < 1e-12, "{}", check.deepest / d);
        positions.push(Vec2::new(10.0 * d, 0.1 * d));
        check.frame(&frame_of(&positions, 0.0));
        assert!((check.deepest / d - 0.4).abs() < 1e-12, "{}", check.deepest / d);
        let mut all = paper_check(Periodic::default()).0;
        all.all_pairs(&positions, 0.0);
        assert_eq!(all.deepest, check.deepest);

        let (mut seam, d) = paper_check(Periodic { x: true, z: false });
        let across = [Vec2::new(0.3 * d, 5.0 * d), Vec2::new(199.5 * d, 5.0 * d)];
        seam.frame(&frame_of(&across, 0.0));
        assert!((seam.deepest / d - 0.2).abs() < 1e-9, "{}", seam.deepest / d);
    }
}
