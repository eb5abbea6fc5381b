//! Resting contact and stacks: disks landing on the bottom or on resting disks, stacks sliding,
//! meeting each other, the walls and free disks, and disks leaving their supports.

use super::chains::SupportChains;
use super::disk::{BOTTOM, FREE, LID, on_x_grid};
use super::{Engine, Stop, round_off};
use crate::event::calendar::Calendar;
use crate::event::collapse::Impact;
use crate::math::{Real, Vec2};
use crate::observer::{CollisionEvent, CollisionKind, Observer};
use crate::physics::collide::Motion;
use crate::physics::restitution::RestitutionLaw;
use crate::physics::surfaces::SurfacePredictor;
use crate::physics::tangential::Tangential;

impl<R: RestitutionLaw, T: Tangential, D: SurfacePredictor, C: Calendar> Engine<R, T, D, C> {
    /// Whether disks `i` and `j` (separation `dr` from i to j, motions `a` and `b` now) make a
    /// resting contact: one rests, and the other lands on it from the side away from its
    /// stack's support with a normal speed below the resting speed (or touches it, pushed in),
    /// while the container presses the stack into that support (see `presses_into_support`).
    /// Returns (the landing disk, the resting one).
    pub(super) fn lands_on(&self, i: usize, j: usize, dr: Vec2, a: Motion, b: Motion) -> Option<(usize, usize)> {
        let (free, rider, towards) = match (self.disks[i].riding(), self.disks[j].riding()) {
            (false, true) => (i, j, dr),
            (true, false) => (j, i, -dr),
            _ => return None,
        };
        let slow = (a.velocity - b.velocity).dot(&dr).abs() < self.setup.resting_speed * dr.norm();
        (slow && self.presses_into_support(towards, rider)).then_some((free, rider))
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
    pub(super) fn collide_stacks(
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
            let disks: Vec<usize> = feet.into_iter().flat_map(|foot| self.chains().stack_of(foot)).collect();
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
                dissipated += 0.5 * self.setup.world.disk.mass * (before * before - vx * vx);
                self.slide(k, *vx);
            }
        }
        self.counters.disk_disk += 1;
        self.counters.halt += u64::from(slow);
        let event = CollisionEvent {
            time: self.now,
            kind: CollisionKind::Pair(pair.0, pair.1),
            normal_speed: approach,
            dissipated,
            work: 0.0,
        };
        self.energy_book.book(&event);
        observer.collision(&event);
        for (stack, _) in &groups {
            for &k in stack {
                self.predict(k);
            }
        }
    }

    /// Joins the groups of the stacks with feet `a` and `b` (see [`SlidingGroups`](super::groups::SlidingGroups)) and returns
    /// the feet of the joined group that still rest on the container.
    fn slide_together(&mut self, a: usize, b: usize) -> Vec<usize> {
        let feet = self.merged.join(self.now, a as u32, b as u32);
        feet.into_iter().map(|foot| foot as usize).filter(|&foot| self.disks[foot].is_foot()).collect()
    }

    /// Whether a free disk striking the resting disk `struck` along `towards` (from the free
    /// disk to the resting one) presses it into its support (the support's contact is closed
    /// and compressive): on a stack standing on the bottom it strikes from above while the
    /// container pushes up (acceleration above −g); on one pressed against the lid, from below
    /// while the container pulls down faster than gravity.
    pub(super) fn presses_into_support(&self, towards: Vec2, struck: usize) -> bool {
        let support = self.disks[self.chains().foot_of(struck)].support;
        let towards_support = if support == LID { towards.y > 0.0 } else { towards.y < 0.0 };
        towards_support && self.pressed_onto(support)
    }

    /// Whether the container presses a disk onto `support` (`BOTTOM` or `LID`) now: the bottom
    /// while its acceleration is above −g, the lid while it is below.
    pub(super) fn pressed_onto(&self, support: u32) -> bool {
        let excess = self.drive.acceleration(self.now) + self.setup.world.gravity;
        if support == LID { excess < 0.0 } else { excess > 0.0 }
    }

    /// Free disk `free` strikes a resting disk (the pair `pair`, with motions `motion` and
    /// `support`; `towards`: unit vector from the free disk to the resting one) and does not
    /// come to rest on it: slower than the resting speed, or from above pressing it into its
    /// support (`pressing`, counted as `pressed`). Contact dynamics (Moreau): Newton's rule at
    /// the struck contact (e of the law, 1 under TC), the support's contact stays closed, so
    /// the container takes the vertical part of the impulse and the stack, one body of mass M
    /// sliding along x, the horizontal part (effective mass 1/(1/m + n_x²/M)); no tangential
    /// impulse. Knocked off its support, the struck disk would fall back at once (~10⁹
    /// collisions per second in a pressed layer with `Constant(0.75)`); a stack of infinite
    /// horizontal mass drove a free disk wedged against a neighbour through it (2.9e-10 d at
    /// Γ = 1.2). An approach at the round-off of the velocities is a null contact.
    pub(super) fn strike_stack(
        &mut self,
        free: usize,
        pair: (usize, usize),
        [motion, support]: [Motion; 2],
        towards: Vec2,
        pressing: bool,
        observer: &mut dyn Observer,
    ) -> Result<(), Stop> {
        let (i, j) = pair;
        let struck = if free == i { j } else { i };
        let approach = (motion.velocity - support.velocity).dot(&towards);
        let tc = self.collapse.tc_applies(&[i, j], self.now);
        let e = if tc { 1.0 } else { self.law.coefficient(approach) };
        let stack = self.chains().stack_of(struck);
        let m = self.setup.world.disk.mass;
        let stack_mass = m * stack.len() as Real;
        let inverse_mass = 1.0 / m + towards.x * towards.x / stack_mass;
        let impulse = (1.0 + e) * approach / inverse_mass;
        let after = Motion { velocity: motion.velocity - (impulse / m) * towards, spin: motion.spin };
        if approach <= round_off(motion.velocity, support.velocity) || after == motion {
            return self.null_contact((i, j), free);
        }
        let slide = impulse * towards.x / stack_mass;
        let work = -impulse * towards.y * self.drive.velocity(self.now);
        let dissipated = 0.5 * (1.0 - e * e) * approach * approach / inverse_mass;
        for &k in &stack {
            self.bring_to_now(k);
            let vx = self.disks[k].velocity.x + slide;
            self.slide(k, vx);
        }
        self.set_motion(free, after);
        self.counters.disk_disk += 1;
        self.counters.pressed += u64::from(pressing);
        let event = CollisionEvent {
            time: self.now,
            kind: CollisionKind::Pair(i, j),
            normal_speed: approach,
            dissipated,
            work,
        };
        self.energy_book.book(&event);
        observer.collision(&event);
        self.predict(free);
        for &k in &stack {
            self.predict(k);
        }
        let velocities = [motion.velocity, support.velocity];
        self.watch_collapse(&[i, j], Impact { speed: approach, velocities, regularised: tc })
    }

    /// Disk `upper` comes to rest on the resting disk `lower`: it takes on `lower`'s velocity
    /// (a perfectly inelastic contact with a body carried by the bottom; its spin is kept) and
    /// from then on moves with the container, at its present height above the bottom. Returns the
    /// normal speed it met `lower` with.
    pub(super) fn come_to_rest_on(
        &mut self,
        upper: usize,
        lower: usize,
        motion: Motion,
        support: Motion,
        observer: &mut dyn Observer,
    ) -> Real {
        let m = self.setup.world.disk.mass;
        let change = support.velocity - motion.velocity;
        let dissipated = 0.5 * m * change.norm_squared();
        let work = m * change.dot(&support.velocity);
        self.set_motion(upper, Motion { velocity: support.velocity, spin: motion.spin });
        let disk = &mut self.disks[upper];
        disk.position.y -= self.drive.height(self.now);
        disk.support = lower as u32;
        self.booked[upper] = self.now;
        self.counters.disk_disk += 1;
        self.counters.stacking += 1;
        self.energy_book.dissipate(dissipated);
        self.energy_book.work(work);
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

    /// Disk `i` (brought to now, moving with the bottom) rests on the bottom from now on, its
    /// centre r above the stretch at `level` above the plate.
    pub(super) fn rest_on_bottom(&mut self, i: usize, level: Real) {
        self.rest_on_container(i, BOTTOM, self.setup.world.disk.radius + level);
        self.counters.landing += 1;
    }

    /// Disk `i` (brought to now, moving with the lid) rests against the lid from now on, its
    /// centre r below it.
    pub(super) fn rest_against_lid(&mut self, i: usize) {
        self.rest_on_container(i, LID, self.setup.world.height - self.setup.world.disk.radius);
        self.counters.lid_landing += 1;
    }

    /// Disk `i` rests on `support` (`BOTTOM` or `LID`), its centre `offset` above the bottom's
    /// mean level.
    fn rest_on_container(&mut self, i: usize, support: u32, offset: Real) {
        let disk = &mut self.disks[i];
        disk.position.y = offset;
        disk.support = support;
        self.booked[i] = self.now;
    }

    /// The support chains of the resting disks, as the records and the grid hold them now.
    #[inline]
    pub(super) fn chains(&self) -> SupportChains<'_> {
        SupportChains { disks: &self.disks, grid: &self.grid }
    }

    /// A stack of resting disks (all sliding with one horizontal velocity, a single resting
    /// disk being a stack of one) meets a side wall with normal speed `approach`: it bounces as
    /// one rigid body, v_x → −e(approach) v_x, and stays resting; `slow` (below the resting
    /// speed) stops it (e = 0: at rest in the container, so that disks can come to rest on it).
    /// The sliding energy lost is dissipated; the walls do no work horizontally.
    pub(super) fn bounce_stack(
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
            dissipated += 0.5 * self.setup.world.disk.mass * (before * before - after * after);
            self.slide(j, after);
        }
        self.counters.side_wall += 1;
        self.counters.halt += u64::from(slow);
        self.energy_book.dissipate(dissipated);
        observer.collision(&CollisionEvent { time: self.now, kind, normal_speed: approach, dissipated, work: 0.0 });
        for &j in stack {
            self.predict(j);
        }
    }

    /// Sets the horizontal velocity of resting disk `k` (brought to now). Its horizontal
    /// reference moves to now only if the velocity changes: re-rounding x at every event of a
    /// disk let disks resting on one another drift into each other by ulps.
    pub(super) fn slide(&mut self, k: usize, vx: Real) {
        if self.disks[k].velocity.x != vx {
            self.rebase(k);
            self.disks[k].velocity.x = vx;
        }
        let disk = &mut self.disks[k];
        disk.stamp = disk.stamp.wrapping_add(1);
    }

    /// Moves resting disk `k`'s horizontal reference to now, before its motion changes, on the
    /// grid of [`x_spacing`](super::disk::x_spacing): a stack moved by one displacement moves
    /// each of its disks by exactly that displacement.
    pub(super) fn rebase(&mut self, k: usize) {
        let (t, spacing) = (self.now, self.x_spacing);
        let disk = &mut self.disks[k];
        let displacement = on_x_grid(disk.velocity.x * (t - disk.time), spacing);
        disk.position.x = on_x_grid(disk.position.x + displacement, spacing);
        disk.time = t;
    }

    /// Gives disk `i` (brought to now) a new motion in free flight; a resting disk leaves its
    /// support, and the disks resting on it leave theirs.
    #[inline]
    pub(super) fn set_motion(&mut self, i: usize, motion: Motion) {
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
        for j in self.chains().dependents_of(i) {
            let motion = self.bring_to_now(j as usize);
            self.set_motion(j as usize, motion);
            self.counters.release += 1;
            self.predict(j as usize);
        }
    }
}
