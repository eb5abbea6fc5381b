//! Collision operators of MODEL.md in vector form: disk–disk and disk–moving surface.
//!
//! Both return an outcome record (velocity and spin changes, contact speeds, energy dissipated,
//! work done by a moving surface); callers apply it and feed statistics from it.

use super::energy::DiskProperties;
use super::restitution::RestitutionLaw;
use super::tangential::Tangential;
use crate::math::{Real, Vec2, perp};
use crate::observer::{CollisionEvent, CollisionKind};

/// Velocity and spin of one disk just before (or after) a contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    /// Velocity in m/s.
    pub velocity: Vec2,
    /// Angular velocity in rad/s, counter-clockwise.
    pub spin: Real,
}

/// What a disk–disk collision did. Disk 2 receives `−dv1` and the same `dspin`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairOutcome {
    /// Velocity change of disk 1.
    pub dv1: Vec2,
    /// Spin change of each disk (equal for both: MODEL.md).
    pub dspin: Real,
    /// Normal approach speed g_n before the collision (> 0 when approaching).
    pub normal_speed: Real,
    /// Tangential surface slip g_t before the collision.
    pub slip: Real,
    /// Kinetic energy turned into heat, in J.
    pub dissipated: Real,
}

/// What a disk–surface collision did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceOutcome {
    /// Velocity change of the disk.
    pub dv: Vec2,
    /// Spin change of the disk.
    pub dspin: Real,
    /// Normal approach speed g_n relative to the surface (> 0 when approaching).
    pub normal_speed: Real,
    /// Tangential slip g_t relative to the surface.
    pub slip: Real,
    /// Kinetic energy turned into heat, in J.
    pub dissipated: Real,
    /// Work done on the disk by the moving surface, J · u_w, in J.
    pub work: Real,
}

impl PairOutcome {
    /// Motions of both disks after the collision.
    pub fn apply(&self, a: Motion, b: Motion) -> (Motion, Motion) {
        (
            Motion { velocity: a.velocity + self.dv1, spin: a.spin + self.dspin },
            Motion { velocity: b.velocity - self.dv1, spin: b.spin + self.dspin },
        )
    }

    /// The collision of disks `i` and `j` at `time`, as observers and the ledger see it.
    pub fn event(&self, time: Real, i: usize, j: usize) -> CollisionEvent {
        let (normal_speed, dissipated) = (self.normal_speed, self.dissipated);
        CollisionEvent { time, kind: CollisionKind::Pair(i, j), normal_speed, dissipated, work: 0.0 }
    }
}

impl SurfaceOutcome {
    /// Motion of the disk after the collision.
    pub fn apply(&self, a: Motion) -> Motion {
        Motion { velocity: a.velocity + self.dv, spin: a.spin + self.dspin }
    }

    /// The collision at `time`, reported as `kind`, as observers and the ledger see it.
    pub fn event(&self, time: Real, kind: CollisionKind) -> CollisionEvent {
        let (normal_speed, dissipated, work) = (self.normal_speed, self.dissipated, self.work);
        CollisionEvent { time, kind, normal_speed, dissipated, work }
    }
}

/// Binary collision of equal disks 1 and 2 with unit normal `n` pointing from 1 to 2.
///
/// g_n = (v1 − v2)·n, g_t = (v1 − v2)·t + r(ω1 + ω2); after it g_n' = −e_n g_n, g_t' = −e_s g_t.
#[inline]
pub fn disk_disk<R: RestitutionLaw, T: Tangential>(
    law: &R,
    tangential: &T,
    disk: &DiskProperties,
    n: Vec2,
    a: Motion,
    b: Motion,
) -> PairOutcome {
    let t = perp(n);
    let dv = a.velocity - b.velocity;
    let normal_speed = dv.dot(&n);
    let e_n = law.coefficient(normal_speed.abs());
    let mut dv1 = -(0.5 * (1.0 + e_n) * normal_speed) * n;
    let mut dissipated = 0.25 * disk.mass * (1.0 - e_n * e_n) * normal_speed * normal_speed;
    let slip = dv.dot(&t) + disk.radius * (a.spin + b.spin);
    let mut dspin = 0.0;
    if let Some(e_s) = tangential.pair_restitution(law, slip.abs()) {
        let delta = tangential.delta();
        let kick = 0.5 * (1.0 + e_s) * slip;
        dv1 -= (delta * kick) * t;
        dspin = -(1.0 - delta) * kick / disk.radius;
        dissipated += 0.25 * disk.mass * delta * (1.0 - e_s * e_s) * slip * slip;
    }
    PairOutcome { dv1, dspin, normal_speed, slip, dissipated }
}

/// Collision of a disk with a surface of infinite mass moving with velocity `surface_velocity`;
/// `n` is the unit vector from the disk's centre to the contact point.
#[inline]
pub fn disk_surface<R: RestitutionLaw, T: Tangential>(
    law: &R,
    tangential: &T,
    disk: &DiskProperties,
    n: Vec2,
    surface_velocity: Vec2,
    a: Motion,
) -> SurfaceOutcome {
    let t = perp(n);
    let relative = a.velocity - surface_velocity;
    let normal_speed = relative.dot(&n);
    let e_n = law.coefficient(normal_speed.abs());
    let mut dv = -((1.0 + e_n) * normal_speed) * n;
    let mut dissipated = 0.5 * disk.mass * (1.0 - e_n * e_n) * normal_speed * normal_speed;
    let slip = relative.dot(&t) + disk.radius * a.spin;
    let mut dspin = 0.0;
    if let Some(e_w) = tangential.wall_restitution() {
        let delta = tangential.delta();
        let kick = (1.0 + e_w) * slip;
        dv -= (delta * kick) * t;
        dspin = -(1.0 - delta) * kick / disk.radius;
        dissipated += 0.5 * disk.mass * delta * (1.0 - e_w * e_w) * slip * slip;
    }
    let work = disk.mass * dv.dot(&surface_velocity);
    SurfaceOutcome { dv, dspin, normal_speed, slip, dissipated, work }
}
