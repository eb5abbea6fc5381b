//! Plans: each disk's next contact (with disks, walls, bottom, lid and the structured bottom)
//! and next cell crossing, and the calendar entry they make.

use super::disk::{BOTTOM, Disk, LID};
use super::{Engine, positions_round_off, round_off};
use crate::event::calendar::Calendar;
use crate::event::cells::{GATHERED, Grid};
use crate::math::{Real, Vec2, prefetch};
use crate::physics::boundary::Surface;
use crate::physics::restitution::RestitutionLaw;
use crate::physics::surfaces::{SurfacePredictor, time_to_feature};
use crate::physics::tangential::Tangential;
use crate::predict::cell_crossing::{Face, time_to_exit};
use crate::predict::disk_disk::{time_to_contact, time_to_contact_within};
use crate::predict::disk_line::time_to_vertical_wall;
use crate::predict::disk_plate::{VerticalMotion, time_to_surface_from_above, time_to_surface_from_below};
use crate::predict::disk_rider::{Rider, contact_with_rider};
use crate::predict::profile::{Feature, Profile, SquareWave};
use serde::{Deserialize, Serialize};

/// What a disk's earliest predicted contact is with.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(super) enum Contact {
    Nothing,
    Disk {
        partner: u32,
        stamp: u32,
    },
    /// A disk resting on the bottom leaves it (the bottom's acceleration falls below −g), or one
    /// resting against the lid leaves that (the acceleration rises above −g).
    Takeoff,
    /// A wall, the plate, the lid or a piece of the structured bottom.
    Surface(Surface),
    /// A disk resting on a bump's top reaches its end.
    Edge,
}

/// A disk's next contact and next cell crossing; the calendar holds the earlier of the two.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
pub(super) struct Plan {
    pub(super) contact_time: Real,
    pub(super) contact: Contact,
    pub(super) crossing_time: Real,
    pub(super) face: Face,
}

/// The structured bottom as the engine uses it: the profile, and for each grid column the
/// features a disk whose centre is in that column can touch.
pub(super) struct Structure {
    pub(super) profile: Profile,
    features: Vec<Feature>,
    /// `features[columns[c].0 as usize..columns[c].1 as usize]` for column c.
    columns: Vec<(u32, u32)>,
}

impl Structure {
    pub(super) fn new(shape: SquareWave, grid: &Grid, width: Real, radius: Real) -> Structure {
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
    pub(super) fn near(&self, column: usize) -> &[Feature] {
        let (a, b) = self.columns[column];
        &self.features[a as usize..b as usize]
    }
}

impl<R: RestitutionLaw, T: Tangential, D: SurfacePredictor, C: Calendar> Engine<R, T, D, C> {
    /// Remakes disk `i`'s whole plan at the current time.
    pub(super) fn predict(&mut self, i: usize) {
        // What `schedule` writes at the end, loading while the scan runs.
        prefetch(&self.plans[i]);
        self.calendar.prefetch(i);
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

    /// Starts loading what predicting disk `i` reads first: the cells around it, its plan and
    /// its calendar entry (a hint: the events of two partners then wait for memory once, not
    /// once per disk).
    #[inline]
    pub(super) fn prefetch_neighbourhood(&self, i: usize) {
        let (column, row) = self.grid.coordinates(self.disks[i].cell as usize);
        let (c, r) = (column as isize, row as isize);
        let (cells, count) = self.grid.block((c - 1, c + 1), (r - 1, r + 1));
        self.grid.prefetch(&cells[..count]);
        prefetch(&self.plans[i]);
        self.calendar.prefetch(i);
    }

    /// Stores disk `i`'s plan and puts its earlier event in the calendar; a plan that sees
    /// nothing within the re-planning interval gets a re-planning event instead.
    #[inline]
    pub(super) fn schedule(&mut self, i: usize, mut plan: Plan) {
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
    pub(super) fn crossing(&self, disk: &Disk, position: Vec2, velocity: Vec2) -> (Real, Face) {
        let (xs, zs) = self.grid.bounds(disk.cell as usize);
        if !disk.riding() {
            return time_to_exit(position.x, position.y, velocity.x, velocity.y, self.setup.world.gravity, xs, zs);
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
    pub(super) fn scan_partners(
        &self,
        i: usize,
        position: Vec2,
        velocity: Vec2,
        columns: (isize, isize),
        rows: (isize, isize),
        plan: &mut Plan,
    ) {
        let (cells, count) = self.grid.block(columns, rows);
        let mut gathered = [0; GATHERED];
        let gathered_count = self.grid.gather(&cells[..count], &mut gathered);
        let candidates = &gathered[..gathered_count];
        // Ask for every candidate's record before reading any: their cache misses then overlap
        // (the records are in index order, the candidates scattered through them).
        for &j in candidates {
            prefetch(&self.disks[j as usize]);
        }
        // Walled scenes, and periodic ones away from the wrap, skip the nearest image.
        let periodic =
            (self.setup.world.periodic.x || self.setup.world.periodic.z) && !self.grid.unfolded(columns, rows);
        #[cfg(debug_assertions)]
        let before = *plan;
        if self.disks[i].riding() || !self.earliest_unchecked(i, position, velocity, candidates, periodic, plan) {
            self.earliest_checked(i, position, velocity, candidates, periodic, plan);
        }
        // The tests' oracle: the fast scan finds what the plain one does, to the bit.
        #[cfg(debug_assertions)]
        {
            let mut checked = before;
            self.earliest_checked(i, position, velocity, candidates, periodic, &mut checked);
            assert_eq!((checked.contact_time.to_bits(), checked.contact), (plan.contact_time.to_bits(), plan.contact));
        }
    }

    /// The scan of a free disk `i` without the null checks, which only the winner gets: lowers
    /// `plan` and returns true if the earliest contact passes them (nearly always), returns false
    /// with `plan` untouched otherwise. Free partners are taken without a branch on the
    /// outcome (approaching or not, earlier or not: coin flips a predictor cannot learn). The
    /// winner is the one [`Self::earliest_checked`] finds: it is the first of the earliest, a
    /// contact a null winner hid from the scan of a free partner (by lowering the horizon) is
    /// later than it, and a rider's contact is only searched behind a real winner.
    #[inline(always)]
    fn earliest_unchecked(
        &self,
        i: usize,
        position: Vec2,
        velocity: Vec2,
        candidates: &[u32],
        periodic: bool,
        plan: &mut Plan,
    ) -> bool {
        let t = self.now;
        let sigma = 2.0 * self.setup.world.disk.radius;
        let (mut earliest, mut winner) = (plan.contact_time, u32::MAX);
        for &j in candidates {
            let other = &self.disks[j as usize];
            if other.riding() {
                // The contact with a rider is found by a root search whose last bits depend on
                // its horizon: the winner that set it must be a real one.
                if winner != u32::MAX && self.null_winner(i, winner as usize, earliest, position, velocity, periodic) {
                    return false;
                }
                if let Some(tau) = self.contact_with_rider(i, position, velocity, other, earliest)
                    && t + tau < earliest
                {
                    (earliest, winner) = (t + tau, j);
                }
                continue;
            }
            // Both free: relative motion is linear, even under gravity. The root is that of
            // `time_to_contact` (τ = 0 when overlapping, NaN without a real root), taken only
            // when approaching.
            let (_, dr, dv) = self.free_partner(other, position, velocity, periodic);
            let b = dr.dot(&dv);
            let c = dr.norm_squared() - sigma * sigma;
            let root = c / ((b * b - dv.norm_squared() * c).sqrt() - b);
            let when = t + if c <= 0.0 { 0.0 } else { root };
            let take = (b < 0.0) & (when < earliest) & (j as usize != i);
            earliest = if take { when } else { earliest };
            winner = if take { j } else { winner };
        }
        if winner == u32::MAX {
            return true;
        }
        if self.null_winner(i, winner as usize, earliest, position, velocity, periodic) {
            return false;
        }
        plan.contact_time = earliest;
        plan.contact = Contact::Disk { partner: winner, stamp: self.disks[winner as usize].stamp };
        true
    }

    /// Whether the contact of free disk `i` (at `position`, `velocity` now) with disk `j` at
    /// `when` is one [`Self::earliest_checked`] skips as null.
    fn null_winner(&self, i: usize, j: usize, when: Real, position: Vec2, velocity: Vec2, periodic: bool) -> bool {
        let t = self.now;
        if when == t && self.is_null_pair(i, j) {
            return true;
        }
        let other = &self.disks[j];
        if other.riding() {
            return false;
        }
        let ((other_position, other_velocity), dr, dv) = self.free_partner(other, position, velocity, periodic);
        self.meets_as_null([position, other_position], [velocity, other_velocity], dr, dv)
    }

    /// A free disk `other` now: its position and velocity, and its separation `dr` and relative
    /// velocity `dv` from a disk at `position` with `velocity` (`dr` the nearest image if `periodic`).
    #[inline(always)]
    fn free_partner(&self, other: &Disk, position: Vec2, velocity: Vec2, periodic: bool) -> ((Vec2, Vec2), Vec2, Vec2) {
        let (t, g) = (self.now, self.setup.world.gravity);
        let (other_position, other_velocity) = (other.position_at(t, g), other.velocity_at(t, g));
        let raw = other_position - position;
        let dr = if periodic { self.nearest_image(raw) } else { raw };
        ((other_position, other_velocity), dr, other_velocity - velocity)
    }

    /// Lowers `plan`'s contact to the earliest contact with `candidates`, skipping every
    /// contact that would be null (see [`Self::meets_as_null`] and `is_null_pair`).
    fn earliest_checked(
        &self,
        i: usize,
        position: Vec2,
        velocity: Vec2,
        candidates: &[u32],
        periodic: bool,
        plan: &mut Plan,
    ) {
        let t = self.now;
        let sigma = 2.0 * self.setup.world.disk.radius;
        let riding = self.disks[i].riding();
        for &j in candidates {
            let j = j as usize;
            if j == i {
                continue;
            }
            let other = &self.disks[j];
            let contact = if riding || other.riding() {
                self.contact_with_rider(i, position, velocity, other, plan.contact_time)
            } else {
                let ((other_position, other_velocity), dr, dv) = self.free_partner(other, position, velocity, periodic);
                let contact = time_to_contact_within(dr, dv, sigma, plan.contact_time - t);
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
        b2 <= round * round * dr2 || 2.0 * self.setup.world.disk.radius * b2 <= depth * dr2 * dv.norm_squared()
    }

    /// Time until disk `i` (at `position`, `velocity` now) touches `other` when one of them
    /// rides the bottom; kept out of line so that the common free–free scan stays tight.
    /// Contacts later than `earliest` (the scan's best so far) need not be found.
    #[inline(never)]
    fn contact_with_rider(
        &self,
        i: usize,
        position: Vec2,
        velocity: Vec2,
        other: &Disk,
        earliest: Real,
    ) -> Option<Real> {
        let t = self.now;
        let sigma = 2.0 * self.setup.world.disk.radius;
        let (other_position, other_velocity) = (self.position_of(other, t), self.velocity_of(other, t));
        let dr = self.nearest_image(other_position - position);
        let riding = self.disks[i].riding();
        if riding == other.riding() {
            // Both carried by the bottom: relative motion is horizontal and linear.
            return time_to_contact(dr, other_velocity - velocity, sigma);
        }
        // Not cut at the crossing: after a crossing only the new cells are scanned, so a contact
        // with a disk in a cell that stays adjacent must be found now.
        let horizon = earliest.min(t + self.setup.replan_interval) - t;
        let ((free_p, free_v), rider, offset) = if riding {
            ((position + dr, other_velocity), Rider { x: position.x, vx: velocity.x }, self.disks[i].position.y)
        } else {
            ((position, velocity), Rider { x: position.x + dr.x, vx: other_velocity.x }, other.position.y)
        };
        let carrier = self.drive.surface(t, offset);
        contact_with_rider(free_p, free_v, self.setup.world.gravity, rider, &carrier, sigma, horizon).time
    }

    /// Lowers `plan`'s contact to the earliest contact with the walls, bottom or lid that the
    /// disk's cell can reach before its next crossing (and within the re-planning interval).
    #[inline]
    pub(super) fn boundaries(&self, i: usize, position: Vec2, velocity: Vec2, plan: &mut Plan) {
        let t = self.now;
        let r = self.setup.world.disk.radius;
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
            consider(
                time_to_vertical_wall(position.x, velocity.x, r, 0.0, true),
                Contact::Surface(Surface::LeftWall),
                plan,
            );
        }
        if column == self.wall_columns.1 {
            consider(
                time_to_vertical_wall(position.x, velocity.x, r, self.setup.world.width, false),
                Contact::Surface(Surface::RightWall),
                plan,
            );
        }
        if self.disks[i].riding() {
            // A disk resting on another leaves when its support does.
            match self.disks[i].support {
                BOTTOM => consider(Some(self.takeoff_after(t) - t), Contact::Takeoff, plan),
                LID => consider(Some(self.lid_release_after(t) - t), Contact::Takeoff, plan),
                _ => {}
            }
            if let Some(structure) = &self.structure
                && row < self.bottom_rows
            {
                self.rider_meets_structure(i, structure.near(column), &structure.profile, position, velocity, plan);
            }
            return;
        }
        let vertical = VerticalMotion { z: position.y, vz: velocity.y, g: self.setup.world.gravity };
        // Cut at the crossing: boundaries are searched again after every crossing.
        let horizon = plan.contact_time.min(plan.crossing_time).min(t + self.setup.replan_interval) - t;
        if row < self.bottom_rows {
            match &self.structure {
                None => consider(
                    self.drive.time_to_bottom(t, vertical, r, 0.0, horizon),
                    Contact::Surface(Surface::Bottom),
                    plan,
                ),
                Some(structure) => self.meets_structure(structure.near(column), position, velocity, horizon, plan),
            }
        }
        if row >= self.lid_row {
            let quiet = self.lid_quiet_time(position, velocity);
            if quiet <= horizon {
                let g = vertical.g;
                let then = VerticalMotion {
                    z: position.y + (velocity.y - 0.5 * g * quiet) * quiet,
                    vz: velocity.y - g * quiet,
                    g,
                };
                consider(
                    self.drive
                        .time_to_lid(t + quiet, then, r, self.setup.world.height, horizon - quiet)
                        .map(|s| quiet + s),
                    Contact::Surface(Surface::Lid),
                    plan,
                );
            }
        }
    }

    /// Of a free disk touching the lid at rest relative to it (to the round-off of positions
    /// and velocities: just released from it, or stopped by it) while the container's
    /// acceleration is above −g, the time until the acceleration next falls below −g; 0
    /// otherwise. Until then the disk's height relative to the container has a negative second
    /// derivative, so it cannot meet the lid again; from a gap at round-off the root finder
    /// would find it touching again at once, forever.
    fn lid_quiet_time(&self, position: Vec2, velocity: Vec2) -> Real {
        let t = self.now;
        let lid = Vec2::new(position.x, self.drive.height(t) + self.setup.world.height - self.setup.world.disk.radius);
        let lid_velocity = Vec2::new(velocity.x, self.drive.velocity(t));
        let touching = (lid.y - position.y).abs() <= positions_round_off([position, lid])
            && (lid_velocity.y - velocity.y).abs() <= round_off(velocity, lid_velocity);
        if touching && self.drive.acceleration(t) > -self.setup.world.gravity {
            self.drive.takeoff_after(t, self.setup.world.gravity) - t
        } else {
            0.0
        }
    }

    /// Lowers `plan`'s contact to the earliest contact of a free disk (at `position`, `velocity`
    /// now) with the structured bottom's `features` within `horizon` (see [`time_to_feature`]).
    #[inline(never)]
    fn meets_structure(&self, features: &[Feature], position: Vec2, velocity: Vec2, horizon: Real, plan: &mut Plan) {
        let (t, r, g) = (self.now, self.setup.world.disk.radius, self.setup.world.gravity);
        let Some(structure) = &self.structure else { return };
        for &feature in features {
            let (tau, surface) =
                time_to_feature(&self.drive, t, &structure.profile, feature, (position, velocity), g, r, horizon);
            if let Some(tau) = tau
                && t + tau < plan.contact_time
            {
                plan.contact_time = t + tau;
                plan.contact = Contact::Surface(surface);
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
        let r = self.setup.world.disk.radius;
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
                            Contact::Surface(Surface::Face(index)),
                        );
                    }
                }
                // Only a disk whose centre is less than r above the tops can meet a corner
                // (one resting on a top touches its corner only tangentially, at its end).
                Feature::Corner { index, x } if offset > height && offset < height + r * (1.0 - 1e-9) => {
                    let dr = Vec2::new(x - position.x, height - offset);
                    consider(
                        time_to_contact(dr, Vec2::new(-velocity.x, 0.0), r),
                        Contact::Surface(Surface::Corner(index)),
                    );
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
        let g = self.setup.world.gravity;
        self.nudged(self.drive.takeoff_after(t, g), |a| a < -g)
    }

    /// When a disk resting against the lid leaves it, moved on as [`Self::takeoff_after`] so
    /// that the acceleration is strictly above −g there.
    fn lid_release_after(&self, t: Real) -> Real {
        let g = self.setup.world.gravity;
        self.nudged(self.drive.lid_release_after(t, g), |a| a > -g)
    }

    /// `time` moved on by up to 64 ulps until the container's acceleration there `leaves`.
    fn nudged(&self, mut time: Real, leaves: impl Fn(Real) -> bool) -> Real {
        for _ in 0..64 {
            if !time.is_finite() || leaves(self.drive.acceleration(time)) {
                break;
            }
            time = time.next_up();
        }
        time
    }
}
