//! Clusters of touching disks whose collapse has reached one instant, settled at once by the
//! plastic simultaneous impact of [`crate::event::settle`].

use super::{Engine, Stop, positions_round_off, round_off};
use crate::event::calendar::Calendar;
use crate::event::collapse::{Impact, ROUND_OFF_ULPS};
use crate::event::settle::{Body, Link, Tolerance, settle};
use crate::math::{Real, Vec2};
use crate::observer::{CollisionEvent, CollisionKind, Observer};
use crate::physics::collide::Motion;
use crate::physics::restitution::RestitutionLaw;
use crate::physics::surfaces::SurfacePredictor;
use crate::physics::tangential::Tangential;
use crate::predict::profile::Feature;
use std::collections::HashMap;

/// Disks in one cluster settled at once at most (the touching disks beyond are left to
/// collide pair by pair).
const MAX_CLUSTER: usize = 1024;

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

impl<R: RestitutionLaw, T: Tangential, D: SurfacePredictor, C: Calendar> Engine<R, T, D, C> {
    /// Whether a contact of `disks` approaching at `approach` (computed from `velocities`)
    /// has its cluster settled at once: their collapse has reached one instant (see
    /// `CollapseLog::persists`) or a disk is wedged between two contacts the positions cannot
    /// tell apart (`CollapseLog::wedged`), and the approach is above the round-off of the velocities
    /// (below it, an ordinary collision, whose impulse rounds away or parts them, ends it).
    #[inline]
    pub(super) fn settles(&self, disks: &[usize], approach: Real, velocities: [Vec2; 2]) -> bool {
        approach > 0.0
            && (self.collapse.persists(disks, self.now) || self.collapse.wedged(disks, self.now, approach))
            && approach > round_off(velocities[0], velocities[1])
    }

    /// Settles the cluster of disks touching `seeds` (and each other) at once, with the
    /// container's surfaces they touch, by the plastic simultaneous impact (`settle`): the
    /// collapse of `seeds` has reached one instant, and from now on no contact of the cluster
    /// approaches; resting stacks slide on as one, free disks stay free. Booked as one
    /// collision of kind `kind`, with the energy dissipated and the work of the container; its
    /// normal speed is the largest impulse over the disk mass.
    /// None when no velocity changes by more than the round-off of the cluster's speeds (the
    /// approach is at that round-off): the contact is then handled as any other.
    pub(super) fn settle_cluster(
        &mut self,
        seeds: &[usize],
        kind: CollisionKind,
        observer: &mut dyn Observer,
    ) -> Option<Result<(), Stop>> {
        let t = self.now;
        let m = self.setup.world.disk.mass;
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
            let pushing_up = self.drive.acceleration(t) + self.setup.world.gravity;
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
        let tolerance = Tolerance { speed, depth, sigma: 2.0 * self.setup.world.disk.radius };
        let settled = settle(&mut bodies, &links, tolerance);
        // Changes within the solve's tolerance are round-off, not a settling: applied, they would
        // make every member's contacts new at this instant, over and over.
        let changed =
            |k: &usize| (bodies[place[k].0].velocity() - self.velocity_of(&self.disks[*k], t)).abs().max() > speed;
        if !members.iter().any(changed) {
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
        let approach = settled.impulses.iter().cloned().fold(0.0, Real::max) / m;
        let event = CollisionEvent { time: t, kind, normal_speed: approach, dissipated, work };
        self.energy_book.book(&event);
        observer.collision(&event);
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
        if self.drive.acceleration(t) <= -self.setup.world.gravity {
            return;
        }
        let m = self.setup.world.disk.mass;
        let support = self.drive.velocity(t);
        for &k in floored {
            let level = self.structure.as_ref().map_or(0.0, |s| s.profile.stretch_at(self.disks[k].position.x).2);
            let disk = &mut self.disks[k];
            let change = support - disk.velocity.y;
            self.energy_book.dissipate(0.5 * m * change * change);
            self.energy_book.work(m * change * support);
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

    /// Adds disk `k` (brought to now) to `cluster`, a resting disk with its whole stack as one
    /// slider.
    fn join_cluster(&mut self, k: usize, cluster: &mut Cluster) {
        if cluster.place.contains_key(&k) {
            return;
        }
        let body = cluster.bodies.len();
        if self.disks[k].riding() {
            let stack = self.chains().stack_of(k);
            for &j in &stack {
                self.bring_to_now(j);
                cluster.place.insert(j, (body, cluster.members.len()));
                cluster.members.push(j);
            }
            let velocity = Vec2::new(self.disks[stack[0]].velocity.x, self.drive.velocity(self.now));
            cluster.bodies.push(Body::Slider { mass: self.setup.world.disk.mass * stack.len() as Real, velocity });
        } else {
            let velocity = self.bring_to_now(k).velocity;
            cluster.place.insert(k, (body, cluster.members.len()));
            cluster.members.push(k);
            cluster.bodies.push(Body::Free { mass: self.setup.world.disk.mass, velocity });
        }
    }

    /// The container's surfaces disk `i` (brought to now) touches to the round-off of its
    /// position: for each, the normal into the disk and the surface's velocity (the bottom's
    /// and a bump's top have the normal (0, 1) exactly). A resting disk
    /// is carried by the bottom and meets only what bounds it sideways.
    pub(super) fn surfaces_touched(&self, i: usize) -> Vec<(Vec2, Vec2)> {
        let t = self.now;
        let r = self.setup.world.disk.radius;
        let p = self.position_of(&self.disks[i], t);
        let plate = self.drive.height(t);
        let moving = Vec2::new(0.0, self.drive.velocity(t));
        let tolerance = ROUND_OFF_ULPS * Real::EPSILON * (p.abs().max() + self.setup.world.width + plate.abs());
        let mut touched = Vec::new();
        if !self.setup.world.periodic.x {
            if p.x - r <= tolerance {
                touched.push((Vec2::new(1.0, 0.0), Vec2::zeros()));
            }
            if self.setup.world.width - p.x - r <= tolerance {
                touched.push((Vec2::new(-1.0, 0.0), Vec2::zeros()));
            }
        }
        let riding = self.disks[i].riding();
        if !riding && plate + self.setup.world.height - p.y - r <= tolerance {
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
}
