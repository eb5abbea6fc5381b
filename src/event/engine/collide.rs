//! The events: a cell crossing, and the dispatch of a predicted contact to the collision of a
//! pair, with a surface, a takeoff or a top's end.

use super::disk::{BOTTOM, LID};
use super::predict::{Contact, Plan};
use super::{Engine, Stop, positions_round_off, round_off};
use crate::event::calendar::Calendar;
use crate::event::collapse::Impact;
use crate::math::{Real, Vec2};
use crate::observer::{CollisionKind, Observer};
use crate::physics::boundary::Surface;
use crate::physics::collide::disk_disk;
use crate::physics::restitution::{ConstantLaw, RestitutionLaw};
use crate::physics::surfaces::SurfacePredictor;
use crate::physics::tangential::{Frictionless, Tangential};
use crate::predict::cell_crossing::Face;

impl<R: RestitutionLaw, T: Tangential, D: SurfacePredictor, C: Calendar> Engine<R, T, D, C> {
    /// Moves disk `i` into the neighbouring cell its plan names and updates its plan: a still
    /// valid contact is kept, and only the newly adjacent cells and the boundaries are scanned.
    pub(super) fn cross(&mut self, i: usize) -> Result<(), Stop> {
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
            self.grid.wrap(nc, self.grid.columns, self.setup.world.periodic.x),
            self.grid.wrap(nr, self.grid.rows, self.setup.world.periodic.z),
        ) else {
            return Err(Stop::Escaped { disk: i, time: self.now });
        };
        // Through a periodic face: the stored state moves by one period (the motion is the same).
        let shift = Vec2::new(
            (wrapped_column as isize - nc) as Real / self.grid.columns as Real,
            (wrapped_row as isize - nr) as Real / self.grid.rows as Real,
        );
        self.disks[i].position += shift.component_mul(&self.periods.period);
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
    pub(super) fn contact(&mut self, i: usize, contact: Contact, observer: &mut dyn Observer) -> Result<(), Stop> {
        match contact {
            Contact::Nothing => {
                self.counters.replan += 1;
                self.predict(i);
                Ok(())
            }
            Contact::Disk { partner, stamp } => {
                let j = partner as usize;
                if self.far_memory {
                    self.prefetch_neighbourhood(i);
                }
                if self.disks[j].stamp == stamp {
                    if self.far_memory {
                        self.prefetch_neighbourhood(j);
                    }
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
            Contact::Surface(surface) => self.collide_surface(i, surface, observer),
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
        let vx = motion.velocity.x;
        let reach = self.setup.world.disk.radius * (self.setup.world.gravity + self.drive.max_acceleration());
        if vx * vx > reach * (1.0 + 1e-6) {
            self.set_motion(i, motion);
            // After set_motion (which puts a riding disk's x on the resting disks' grid, a few ulps
            // back over the top maybe: from there the free disk would meet the top again at once,
            // land and reach the end again, for ever). A free disk needs no grid.
            self.disks[i].position.x = edge;
            self.counters.takeoff += 1;
            self.predict(i);
            return true;
        }
        self.disks[i].position.x = edge;
        let stack = self.chains().stack_of(i);
        for &j in &stack {
            self.bring_to_now(j);
            let vx = self.disks[j].velocity.x;
            self.energy_book.dissipate(0.5 * self.setup.world.disk.mass * vx * vx);
            self.slide(j, 0.0);
        }
        self.counters.halt += 1;
        for &j in &stack {
            self.predict(j);
        }
        false
    }

    /// A disk resting on the bottom (or against the lid) leaves it and flies freely from its
    /// riding state.
    fn take_off(&mut self, i: usize) {
        let motion = self.bring_to_now(i);
        self.set_motion(i, motion);
        self.counters.takeoff += 1;
        self.predict(i);
    }

    fn collide_pair(&mut self, i: usize, j: usize, observer: &mut dyn Observer) -> Result<(), Stop> {
        let (a, b) = (self.bring_to_now(i), self.bring_to_now(j));
        let t = self.now;
        let (p, q) = (self.position_of(&self.disks[i], t), self.position_of(&self.disks[j], t));
        let dr = self.nearest_image(q - p);
        let distance = dr.norm();
        self.overlaps.record(2.0 * self.setup.world.disk.radius - distance);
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
            let (first, second) = (self.chains().stack_of(i), self.chains().stack_of(j));
            let closing = approach > round_off(a.velocity, b.velocity);
            if closing && first[0] != second[0] && (first.len() > 1 || second.len() > 1) {
                self.collide_stacks(first, second, approach, (i, j), observer);
                return self.watch_collapse(&[i, j], Impact { speed: approach, velocities, regularised: false });
            }
        } else if self.disks[i].riding() || self.disks[j].riding() {
            let (free, struck, motion, support, towards) =
                if self.disks[j].riding() { (i, j, a, b, n) } else { (j, i, b, a, -n) };
            let approach = (motion.velocity - support.velocity).dot(&towards);
            let slow = approach < self.setup.resting_speed;
            if approach > 0.0 && (slow || self.presses_into_support(towards, struck)) {
                return self.strike_stack(free, (i, j), [motion, support], towards, !slow, observer);
            }
        }
        let tc = self.collapse.tc_applies(&[i, j], self.now);
        let outcome = if tc {
            disk_disk(&ConstantLaw(1.0), &Frictionless, &self.setup.world.disk, n, a, b)
        } else {
            disk_disk(&self.law, &self.tangential, &self.setup.world.disk, n, a, b)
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
            let event = outcome.event(self.now, i, j);
            self.energy_book.book(&event);
            observer.collision(&event);
        }
        self.predict(i);
        self.predict(j);
        if outcome.normal_speed > 0.0 {
            self.watch_collapse(&[i, j], Impact { speed: outcome.normal_speed, velocities, regularised: tc })
        } else {
            Ok(())
        }
    }

    fn collide_surface(&mut self, i: usize, surface: Surface, observer: &mut dyn Observer) -> Result<(), Stop> {
        let a = self.bring_to_now(i);
        let t = self.now;
        let p = self.position_of(&self.disks[i], t);
        let height = self.structure.as_ref().map_or(0.0, |s| s.profile.shape.height);
        let contact = self.container().contact(surface, p, self.setup.world.disk.radius, &self.drive, t);
        let kind = surface.collision_kind(i);
        self.overlaps.record(-contact.touch.gap);
        let wall_velocity = contact.wall_velocity;
        let approach = contact.approach(a.velocity);
        // Landing slowly (or touching with no normal speed, pushed by the bottom's acceleration),
        // on the bottom while it pushes up, against the lid while it pulls down faster than g.
        let lands = approach.abs() < self.setup.resting_speed
            && match surface {
                Surface::Bottom | Surface::Top => self.pressed_onto(BOTTOM),
                Surface::Lid => self.pressed_onto(LID),
                _ => false,
            };
        if !lands
            && self.settles(&[i], approach, [a.velocity, wall_velocity])
            && let Some(settled) = self.settle_cluster(&[i], kind, observer)
        {
            return settled;
        }
        if self.disks[i].riding() && surface.is_sideways() {
            let stack = self.chains().stack_of(i);
            let slow = approach.abs() < self.setup.resting_speed;
            if slow || (stack.len() > 1 && approach > 0.0) {
                self.bounce_stack(&stack, approach, slow, kind, observer);
                return Ok(());
            }
        }
        let tc = !lands && self.collapse.tc_applies(&[i], t);
        let outcome = if lands {
            // Resting contact: the normal motion relative to the surface is stopped (e_n = 0).
            let mut outcome = contact.collide(&ConstantLaw(0.0), &self.tangential, &self.setup.world.disk, a);
            let sliding = a.velocity.x + outcome.dv.x;
            if sliding.abs() < self.setup.resting_speed {
                // Slower than the resting speed along the bottom too: it stops sliding.
                outcome.dv.x -= sliding;
                outcome.dissipated += 0.5 * self.setup.world.disk.mass * sliding * sliding;
                self.counters.halt += 1;
            }
            outcome
        } else if tc {
            contact.collide(&ConstantLaw(1.0), &Frictionless, &self.setup.world.disk, a)
        } else if self.tangential.wall_restitution().is_some() && self.surfaces_touched(i).len() > 1 {
            // In a corner (touching another surface too) the tangential reversal of one surface
            // sends the disk back into the other at once: a lossless trap, so no tangential
            // impulse there.
            self.counters.corner += 1;
            contact.collide(&self.law, &Frictionless, &self.setup.world.disk, a)
        } else {
            contact.collide(&self.law, &self.tangential, &self.setup.world.disk, a)
        };
        let applied = lands || outcome.normal_speed > 0.0;
        if !applied {
            self.note_receding(i)?;
        } else {
            self.set_motion(i, outcome.apply(a));
            if lands && surface == Surface::Lid {
                self.rest_against_lid(i);
            } else if lands {
                self.rest_on_bottom(i, if surface == Surface::Top { height } else { 0.0 });
            }
            match surface {
                Surface::Bottom => self.counters.plate += 1,
                Surface::Lid => self.counters.lid += 1,
                Surface::Top => self.counters.structure_top += 1,
                Surface::Face(_) => self.counters.structure_face += 1,
                Surface::Corner(_) => self.counters.structure_corner += 1,
                Surface::LeftWall | Surface::RightWall => self.counters.side_wall += 1,
            }
            let event = contact.event(&outcome, t, i);
            self.energy_book.book(&event);
            observer.collision(&event);
        }
        self.predict(i);
        if applied {
            let velocities = [a.velocity, wall_velocity];
            self.watch_collapse(&[i], Impact { speed: outcome.normal_speed, velocities, regularised: tc })
        } else {
            Ok(())
        }
    }
}
