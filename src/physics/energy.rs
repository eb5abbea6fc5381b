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

/// A sum of many terms with Neumaier's compensation: the ledger's sums run over 10⁷–10⁸
/// collisions, whose plain sum lost up to 3e-11 of the energy in play (a cooling gas).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CompensatedSum {
    sum: f64,
    carry: f64,
}

impl CompensatedSum {
    /// Adds `x`, keeping the rounding error of the sum in the carry.
    #[inline]
    pub fn add(&mut self, x: f64) {
        let total = self.sum + x;
        self.carry += if self.sum.abs() >= x.abs() { (self.sum - total) + x } else { (x - total) + self.sum };
        self.sum = total;
    }

    /// The sum, its carry folded in.
    pub fn value(&self) -> f64 {
        self.sum + self.carry
    }
}

/// A run's energy book while it runs: the initial energy and the compensated sums of the
/// energy dissipated and of the container's work; closed into a [`Ledger`].
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EnergyBook {
    /// Kinetic plus potential energy at the start, in J.
    pub initial_j: f64,
    dissipated: CompensatedSum,
    wall_work: CompensatedSum,
}

impl EnergyBook {
    /// A book opened with the energy `initial_j` in J.
    pub fn open(initial_j: f64) -> Self {
        EnergyBook { initial_j, ..EnergyBook::default() }
    }

    /// Books a collision's dissipation and the work the container did in it.
    #[inline]
    pub fn book(&mut self, collision: &CollisionEvent) {
        self.dissipate(collision.dissipated);
        self.work(collision.work);
    }

    /// Books `joules` dissipated.
    #[inline]
    pub fn dissipate(&mut self, joules: f64) {
        self.dissipated.add(joules);
    }

    /// Books `joules` of work the container did on the disks.
    #[inline]
    pub fn work(&mut self, joules: f64) {
        self.wall_work.add(joules);
    }

    /// The ledger closed with the final energy `final_j`.
    pub fn close(&self, final_j: f64) -> Ledger {
        let (dissipated_j, wall_work_j) = (self.dissipated.value(), self.wall_work.value());
        let expected = self.initial_j + wall_work_j - dissipated_j;
        let scale = self.initial_j.abs().max(final_j.abs()).max(wall_work_j.abs()).max(dissipated_j);
        let ledger_error_rel = if scale > 0.0 { (final_j - expected).abs() / scale } else { 0.0 };
        Ledger { initial_j: self.initial_j, final_j, dissipated_j, wall_work_j, ledger_error_rel }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Terms below half an ulp of the sum vanish from a plain sum; the carry keeps them.
    #[test]
    fn the_compensated_sum_keeps_terms_below_the_round_off_of_the_sum() {
        let (mut compensated, mut plain) = (CompensatedSum::default(), 1.0);
        compensated.add(1.0);
        for _ in 0..10_000 {
            compensated.add(1e-16);
            plain += 1e-16;
        }
        assert_eq!(plain, 1.0);
        // Within an ulp of 1 + 1e-12; the plain sum is 1e-12 off.
        assert!((compensated.value() - 1.0 - 1e-12).abs() <= Real::EPSILON, "{}", compensated.value() - 1.0);
    }

    /// The ledger closes exactly when the book holds what happened, and reports the mismatch
    /// relative to the largest energy in play otherwise.
    #[test]
    fn a_closed_book_reports_the_mismatch_relative_to_the_energies_in_play() {
        let mut book = EnergyBook::open(2.0);
        book.dissipate(1.5);
        book.work(0.5);
        assert_eq!(book.close(1.0).ledger_error_rel, 0.0);
        let ledger = book.close(1.2);
        assert_eq!((ledger.dissipated_j, ledger.wall_work_j), (1.5, 0.5));
        assert!((ledger.ledger_error_rel - 0.1).abs() < 1e-15);
    }
}
