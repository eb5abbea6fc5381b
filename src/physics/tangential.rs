//! The rotation effect: whether collisions act on the tangential surface velocity, and how.
//!
//! A scene picks one implementation; the engines are generic over it, so a scene without
//! rotation runs no tangential code at all.

use super::restitution::RestitutionLaw;
use crate::math::Real;

/// Tangential part of the collision operator (MODEL.md, eqs. 3–6).
pub trait Tangential: Copy + Send + Sync + std::fmt::Debug + 'static {
    /// δ: the fraction of a surface-velocity change that goes into translation.
    fn delta(&self) -> Real;
    /// e_s for a disk–disk contact with tangential surface speed `slip`, or None when
    /// collisions leave tangential motion alone.
    fn pair_restitution<R: RestitutionLaw>(&self, law: &R, slip: Real) -> Option<Real>;
    /// e_w for a disk–surface contact, or None when surfaces are smooth.
    fn wall_restitution(&self) -> Option<Real>;
}

/// Smooth disks that never spin (`rotation: Off`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Frictionless;

impl Tangential for Frictionless {
    #[inline]
    fn delta(&self) -> Real {
        1.0
    }
    #[inline]
    fn pair_restitution<R: RestitutionLaw>(&self, _law: &R, _slip: Real) -> Option<Real> {
        None
    }
    #[inline]
    fn wall_restitution(&self) -> Option<Real> {
        None
    }
}

/// Rough disks (e_s = e(|g_t|) between disks); at the container's surfaces the surface velocity
/// reverses (e_w = 1, `REVERSE_AT_WALLS`) or the tangential motion is left alone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rough<const REVERSE_AT_WALLS: bool> {
    /// δ of eqs. 5–6.
    pub delta: Real,
}

/// Rough disks against surfaces that reverse the surface velocity (the paper, read literally).
pub type RoughReverseWalls = Rough<true>;

/// Rough disks against smooth surfaces.
pub type RoughSmoothWalls = Rough<false>;

impl<const REVERSE_AT_WALLS: bool> Tangential for Rough<REVERSE_AT_WALLS> {
    #[inline]
    fn delta(&self) -> Real {
        self.delta
    }
    #[inline]
    fn pair_restitution<R: RestitutionLaw>(&self, law: &R, slip: Real) -> Option<Real> {
        Some(law.coefficient(slip))
    }
    #[inline]
    fn wall_restitution(&self) -> Option<Real> {
        REVERSE_AT_WALLS.then_some(1.0)
    }
}
