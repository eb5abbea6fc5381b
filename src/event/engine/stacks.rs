//! Resting contact and stacks: disks landing on the bottom or on resting disks, stacks sliding,
//! meeting each other, the walls and free disks, and disks leaving their supports.

use super::disk::{BOTTOM, FREE, on_x_grid};
use super::{Engine, Stop, round_off};
use crate::event::calendar::Calendar;
use crate::event::collapse::Impact;
use crate::math::{Real, Vec2};
use crate::observer::{CollisionEvent, CollisionKind, Observer};
use crate::physics::collide::{Motion, disk_surface};
use crate::physics::restitution::{ConstantLaw, RestitutionLaw};
use crate::physics::surfaces::SurfacePredictor;
use crate::physics::tangential::{Frictionless, Tangential};

impl<R: RestitutionLaw, T: Tangential, D: SurfacePredictor, C: Calendar> Engine<R, T, D, C> {
    /// Whether disks `i` and `j` (separation `dr` from i to j, motions `a` and `b` now) make a
    /// resting contact: one rests, and the other lands on it from above with a normal speed
    /// below the resting speed (or touches it, pushed in), while the container pushes up
    /// (acceleration above −g). Returns (upper, lower).
    pub(super) fn lands_on(&self, i: usize, j: usize, dr: Vec2, a: Motion, b: Motion) -> Option<(usize, usize)> {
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
    pub(super) fn bounce_off_resting(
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
    pub(super) fn presses_into_support(&self, towards: Vec2) -> bool {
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
    pub(super) fn strike_stack_from_above(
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

    /// Disk `i` (brought to now, moving with the bottom) rests on the bottom from now on, its
    /// centre r above the stretch at `level` above the plate.
    pub(super) fn rest_on_bottom(&mut self, i: usize, level: Real) {
        let disk = &mut self.disks[i];
        disk.position.y = self.setup.disk.radius + level;
        disk.support = BOTTOM;
        disk.booked = self.now;
        self.counters.landing += 1;
    }

    /// The resting disks that slide as one body with the resting disk `i`: the disk at the foot
    /// of its support chain (resting on the bottom) and every disk resting on it, transitively.
    pub(super) fn stack_of(&self, i: usize) -> Vec<usize> {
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
        for j in self.dependents_of(i) {
            let motion = self.bring_to_now(j as usize);
            self.set_motion(j as usize, motion);
            self.counters.release += 1;
            self.predict(j as usize);
        }
    }
}
