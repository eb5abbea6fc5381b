//! Disk properties and energies (mass, radius, moment of inertia from δ, kinetic energy), and
//! the energy ledger both schemes keep.

use crate::math::{Real, Vec2};
use crate::observer::CollisionEvent;

/// What every (identical) disk has: radius, mass and moment of inertia.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiskProperties {
    /// Radius r in metres.
    pub radius: Real,
    /// Mass m in kg.
    pub mass: Real,
    /// Moment of inertia I = q m r² with q = δ/(1−δ) (MODEL.md); 0 for disks that never spin.
    pub inertia: Real,
}

impl DiskProperties {
    /// Properties for diameter `d`, mass `m` and δ (`None`: no rotation).
    pub fn new(diameter: Real, mass: Real, delta: Option<Real>) -> Self {
        let radius = 0.5 * diameter;
        let inertia = delta.map_or(0.0, |delta| delta / (1.0 - delta) * mass * radius * radius);
        DiskProperties { radius, mass, inertia }
    }

    /// Translational plus rotational kinetic energy of one disk.
    #[inline]
    pub fn kinetic_energy(&self, velocity: Vec2, spin: Real) -> Real {
        0.5 * self.mass * velocity.norm_squared() + 0.5 * self.inertia * spin * spin
    }

    /// Kinetic plus gravitational energy (zero at height 0) of one disk.
    #[inline]
    pub fn energy(&self, height: Real, velocity: Vec2, spin: Real, gravity: Real) -> Real {
        self.kinetic_energy(velocity, spin) + self.mass * gravity * height
    }
}

/// The energy ledger: initial + work by the walls − dissipated should equal final.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Ledger {
    /// Kinetic (translational + rotational) plus potential energy at the start, in J.
    pub initial_j: f64,
    /// The same at the end, in J.
    pub final_j: f64,
    /// Energy dissipated by collisions, in J.
    pub dissipated_j: f64,
    /// Work done on the disks by the moving container, in J.
    pub wall_work_j: f64,
    /// |final − (initial + work − dissipated)| divided by the largest of |initial|, |final|,
    /// |work| and dissipated: the ledger's closing error relative to the energies in play.
    pub ledger_error_rel: f64,
}

impl Ledger {
    /// Books a collision's dissipation and the work the container did in it.
    #[inline]
    pub fn book(&mut self, collision: &CollisionEvent) {
        self.dissipated_j += collision.dissipated;
        self.wall_work_j += collision.work;
    }

    /// Closes the ledger with the final energy.
    pub fn close(&mut self, final_j: f64) {
        self.final_j = final_j;
        let expected = self.initial_j + self.wall_work_j - self.dissipated_j;
        let scale = self.initial_j.abs().max(final_j.abs()).max(self.wall_work_j.abs()).max(self.dissipated_j);
        self.ledger_error_rel = if scale > 0.0 { (final_j - expected).abs() / scale } else { 0.0 };
    }
}
