//! How each drive predicts contacts with the container's horizontal surfaces: a guaranteed
//! root finder for a sinusoidal plate and lid, a closed-form quadratic for a fixed container.

use crate::math::{Real, Vec2};
use crate::physics::boundary::Surface;
use crate::physics::drive::{Drive, FixedDrive, SineDrive};
use crate::predict::disk_corner::{CornerPoint, time_to_corner};
use crate::predict::disk_face::{FaceSpan, time_over_stretch, time_to_face};
use crate::predict::disk_line::{time_to_fixed_floor, time_to_fixed_lid};
use crate::predict::disk_plate::{
    OscillatingSurface, VerticalMotion, time_to_surface_from_above, time_to_surface_from_below,
};
use crate::predict::profile::{Feature, Profile};

/// A drive that can predict a disk's next contact with the bottom and the lid.
pub trait SurfacePredictor: Drive {
    /// Time from `now` until a disk with vertical motion `disk` lands on the bottom, whose mean
    /// height is `level`, or None within `horizon`.
    fn time_to_bottom(&self, now: Real, disk: VerticalMotion, radius: Real, level: Real, horizon: Real)
    -> Option<Real>;
    /// Time from `now` until the disk touches the lid (mean height `level`), or None within `horizon`.
    fn time_to_lid(&self, now: Real, disk: VerticalMotion, radius: Real, level: Real, horizon: Real) -> Option<Real>;
    /// The container's surface whose mean height is `level`, as seen from `now`.
    fn surface(&self, now: Real, level: Real) -> OscillatingSurface;
    /// The first time at or after `now` when the container's acceleration falls below −g, so
    /// that a disk resting on the bottom leaves it; +∞ if never.
    fn takeoff_after(&self, now: Real, gravity: Real) -> Real;
    /// The end of the stretch around `now` in which the container's acceleration is below −g,
    /// when a disk pressed against the lid leaves it; `now` if the acceleration is not below −g.
    fn lid_release_after(&self, now: Real, gravity: Real) -> Real;
}

impl SineDrive {
    /// The phase arcsin(1/Γ) at which the container's acceleration a_p = −A ω² sin(ω t) falls
    /// below −g (it stays below until π minus that), and the phase ω t at `now` in [0, 2π);
    /// None if it never does (Γ ≤ 1).
    fn pull_phases(&self, now: Real, gravity: Real) -> Option<(Real, Real)> {
        let peak = self.max_acceleration();
        (peak > gravity).then(|| ((gravity / peak).asin(), (self.omega * now).rem_euclid(std::f64::consts::TAU)))
    }
}

impl SurfacePredictor for SineDrive {
    fn surface(&self, now: Real, level: Real) -> OscillatingSurface {
        OscillatingSurface {
            level,
            amplitude: self.amplitude,
            omega: self.omega,
            phase: (self.omega * now).rem_euclid(std::f64::consts::TAU),
        }
    }

    fn takeoff_after(&self, now: Real, gravity: Real) -> Real {
        use std::f64::consts::{PI, TAU};
        let Some((leave, phase)) = self.pull_phases(now, gravity) else {
            return Real::INFINITY;
        };
        let wait = if phase <= leave {
            leave - phase
        } else if phase >= PI - leave {
            TAU + leave - phase
        } else {
            0.0 // already past takeoff
        };
        now + wait / self.omega
    }

    fn lid_release_after(&self, now: Real, gravity: Real) -> Real {
        use std::f64::consts::PI;
        match self.pull_phases(now, gravity) {
            Some((leave, phase)) if phase > leave && phase < PI - leave => now + (PI - leave - phase) / self.omega,
            _ => now,
        }
    }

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
    fn surface(&self, _now: Real, level: Real) -> OscillatingSurface {
        OscillatingSurface { level, amplitude: 0.0, omega: 0.0, phase: 0.0 }
    }

    fn takeoff_after(&self, _now: Real, _gravity: Real) -> Real {
        Real::INFINITY
    }

    fn lid_release_after(&self, now: Real, _gravity: Real) -> Real {
        now
    }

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

/// A free disk of radius `r` at `p` with velocity `v` at time `now` (gravity `g`): the time
/// within `horizon` until it touches `feature` of the structured bottom `profile`, carried by
/// `drive`, and which surface that is. Each flat stretch is searched like the plate while the
/// centre is over it, each face while the centre is between its floor and top, each corner by
/// the guaranteed root finder. Both schemes predict the structure's contacts with it.
#[allow(clippy::too_many_arguments)]
pub fn time_to_feature<D: SurfacePredictor>(
    drive: &D,
    now: Real,
    profile: &Profile,
    feature: Feature,
    (p, v): (Vec2, Vec2),
    g: Real,
    r: Real,
    horizon: Real,
) -> (Option<Real>, Surface) {
    let height = profile.shape.height;
    match feature {
        Feature::Stretch { left, right, level } => {
            let surface = if level == 0.0 { Surface::Bottom } else { Surface::Top };
            let Some((start, end)) = time_over_stretch(p.x, v.x, left, right, horizon) else {
                return (None, surface);
            };
            let motion = VerticalMotion { z: p.y + (v.y - 0.5 * g * start) * start, vz: v.y - g * start, g };
            (drive.time_to_bottom(now + start, motion, r, level, end - start).map(|s| start + s), surface)
        }
        Feature::Face { index, x, bump_on_right } => {
            let face = FaceSpan { x, height, from_left: bump_on_right };
            let tau = time_to_face(p, v, g, face, &drive.surface(now, 0.0), r);
            (tau.filter(|&tau| tau <= horizon), Surface::Face(index))
        }
        Feature::Corner { index, x } => {
            let corner = CornerPoint { x, bump_on_right: profile.faces[index as usize].1 };
            (time_to_corner(p, v, g, corner, &drive.surface(now, height), r, horizon), Surface::Corner(index))
        }
    }
}
