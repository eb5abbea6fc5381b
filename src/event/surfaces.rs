//! How each drive predicts contacts with the container's horizontal surfaces: a guaranteed
//! root finder for a sinusoidal plate and lid, a closed-form quadratic for a fixed container.

use crate::math::Real;
use crate::physics::drive::{Drive, FixedDrive, SineDrive};
use crate::predict::disk_line::{time_to_fixed_floor, time_to_fixed_lid};
use crate::predict::disk_plate::{
    OscillatingSurface, VerticalMotion, time_to_surface_from_above, time_to_surface_from_below,
};

/// A drive that can predict a disk's next contact with the bottom and the lid.
pub trait SurfacePredictor: Drive {
    /// Time from `now` until a disk with vertical motion `disk` lands on the bottom, whose mean
    /// height is `level`, or None within `horizon`.
    fn time_to_bottom(&self, now: Real, disk: VerticalMotion, radius: Real, level: Real, horizon: Real)
    -> Option<Real>;
    /// Time from `now` until the disk touches the lid (mean height `level`), or None within `horizon`.
    fn time_to_lid(&self, now: Real, disk: VerticalMotion, radius: Real, level: Real, horizon: Real) -> Option<Real>;
}

impl SineDrive {
    fn surface(&self, now: Real, level: Real) -> OscillatingSurface {
        OscillatingSurface {
            level,
            amplitude: self.amplitude,
            omega: self.omega,
            phase: (self.omega * now).rem_euclid(std::f64::consts::TAU),
        }
    }
}

impl SurfacePredictor for SineDrive {
    #[inline]
    fn time_to_bottom(
        &self,
        now: Real,
        disk: VerticalMotion,
        radius: Real,
        level: Real,
        horizon: Real,
    ) -> Option<Real> {
        time_to_surface_from_above(&self.surface(now, level), &disk, radius, horizon)
    }
    #[inline]
    fn time_to_lid(&self, now: Real, disk: VerticalMotion, radius: Real, level: Real, horizon: Real) -> Option<Real> {
        time_to_surface_from_below(&self.surface(now, level), &disk, radius, horizon)
    }
}

impl SurfacePredictor for FixedDrive {
    #[inline]
    fn time_to_bottom(
        &self,
        _now: Real,
        disk: VerticalMotion,
        radius: Real,
        level: Real,
        horizon: Real,
    ) -> Option<Real> {
        let tau = time_to_fixed_floor(disk.z - radius - level, disk.vz, disk.g);
        (tau <= horizon).then_some(tau)
    }
    #[inline]
    fn time_to_lid(&self, _now: Real, disk: VerticalMotion, radius: Real, level: Real, horizon: Real) -> Option<Real> {
        time_to_fixed_lid(level - radius - disk.z, disk.vz, disk.g).filter(|&tau| tau <= horizon)
    }
}
