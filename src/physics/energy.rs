//! Disk properties and energies: mass, radius, moment of inertia from δ, kinetic energy.

use crate::math::{Real, Vec2};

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
