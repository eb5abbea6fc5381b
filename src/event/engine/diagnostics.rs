//! Frames handed to the observer, and the overlap checks made on them and, for debugging,
//! after every event.

use super::Engine;
use crate::event::calendar::Calendar;
use crate::math::{Real, Vec2};
use crate::observer::{Frame, Observer};
use crate::physics::restitution::RestitutionLaw;
use crate::physics::surfaces::SurfacePredictor;
use crate::physics::tangential::Tangential;

impl<R: RestitutionLaw, T: Tangential, D: SurfacePredictor, C: Calendar> Engine<R, T, D, C> {
    #[inline]
    pub(super) fn record_overlap(&mut self, depth: Real) {
        if depth > self.max_overlap {
            self.max_overlap = depth;
        }
    }

    /// Hands the observer a frame at the current time and checks it for overlaps (cheap: the
    /// cell list gives each disk's neighbours).
    pub(super) fn take_frame(&mut self, observer: &mut dyn Observer) {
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
        self.calendar.set(self.disks.len(), self.setup.world.schedule.frame_time(self.frames_taken));
    }

    /// Deepest disk–disk or disk–container overlap among `positions`, using the cell list.
    fn deepest_overlap_in_cells(&self, positions: &[Vec2]) -> Real {
        let sigma = 2.0 * self.setup.world.disk.radius;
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
        let r = self.setup.world.disk.radius;
        let plate = self.drive.height(self.now);
        let sides = if self.setup.world.periodic.x {
            Real::NEG_INFINITY
        } else {
            (r - p.x).max(p.x + r - self.setup.world.width)
        };
        let bottom = match &self.structure {
            None => plate + r - p.y,
            Some(structure) => structure.profile.overlap(p.x, p.y - plate, r),
        };
        let ends = if self.setup.world.periodic.z {
            Real::NEG_INFINITY
        } else {
            bottom.max(p.y + r - plate - self.setup.world.height)
        };
        sides.max(ends)
    }

    /// The debugging check: every pair and every disk against the container, now.
    pub(super) fn check_all_pairs(&mut self) {
        let positions: Vec<Vec2> = self.state_at(self.now).iter().map(|s| s.0).collect();
        let sigma = 2.0 * self.setup.world.disk.radius;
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
