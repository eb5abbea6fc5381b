//! The one place where a scene's effects (restitution law × tangential rule × drive) become
//! concrete types: both schemes hand a visitor to [`dispatch`] and are monomorphised once per
//! combination, so their hot loops carry no `if effect_enabled` tests and no copy of this match.
//!
//! Also here: what a run of either scheme must honour to be comparable with the other, the
//! disk properties and the schedule (end time and exact frame times).
//!
//! The drive bound is [`SurfacePredictor`] (implemented for both drives): the event engine
//! predicts plate and lid contacts with it, the time-driven scheme finds them within a step.

use super::drive::{FixedDrive, SineDrive};
use super::energy::DiskProperties;
use super::restitution::{ConstantLaw, PaperLaw, RestitutionLaw};
use super::surfaces::SurfacePredictor;
use super::tangential::{Frictionless, RoughReverseWalls, RoughSmoothWalls, Tangential};
use crate::math::Real;
use crate::scene::Derived;
use crate::scene::model::{self, Scene, WallTangential};

/// A scene's effects as concrete values.
#[derive(Debug, Clone, Copy)]
pub struct Effects<R, T, D> {
    /// The restitution law e(v).
    pub law: R,
    /// The tangential rule (rotation).
    pub tangential: T,
    /// The container's motion.
    pub drive: D,
}

/// Something run once with a scene's concrete effects (a scheme's set-up and main loop).
pub trait EffectVisitor {
    /// What the run returns.
    type Output;
    /// Runs with the effects, monomorphised for their types.
    fn visit<R: RestitutionLaw, T: Tangential, D: SurfacePredictor>(self, effects: Effects<R, T, D>) -> Self::Output;
}

/// Builds the scene's effects and hands them to `visitor`.
pub fn dispatch<V: EffectVisitor>(scene: &Scene, visitor: V) -> V::Output {
    match scene.restitution {
        model::Restitution::Paper { b, alpha, e, v0_m_s } => {
            let law = PaperLaw::new(b, alpha, e, v0_m_s, scene.gravity_m_s2, scene.disks.diameter_m);
            with_law(scene, visitor, law)
        }
        model::Restitution::Constant(e) => with_law(scene, visitor, ConstantLaw(e)),
    }
}

fn with_law<V: EffectVisitor, R: RestitutionLaw>(scene: &Scene, visitor: V, law: R) -> V::Output {
    match scene.rotation {
        model::Rotation::Off => with_tangential(scene, visitor, law, Frictionless),
        model::Rotation::Rough { delta, walls: WallTangential::Reverse } => {
            with_tangential(scene, visitor, law, RoughReverseWalls { delta })
        }
        model::Rotation::Rough { delta, walls: WallTangential::Smooth } => {
            with_tangential(scene, visitor, law, RoughSmoothWalls { delta })
        }
    }
}

fn with_tangential<V: EffectVisitor, R: RestitutionLaw, T: Tangential>(
    scene: &Scene,
    visitor: V,
    law: R,
    tangential: T,
) -> V::Output {
    match scene.drive {
        model::Drive::Sine { frequency_hz, gamma } => {
            let drive = SineDrive::from_gamma(frequency_hz, gamma, scene.gravity_m_s2);
            visitor.visit(Effects { law, tangential, drive })
        }
        model::Drive::Fixed { .. } => visitor.visit(Effects { law, tangential, drive: FixedDrive }),
    }
}

/// The plate's height above its mean position (m) and its velocity (m/s) at time `t` (s), from
/// the scene's drive: the values both schemes give their frames.
pub fn plate_at(scene: &Scene, t: Real) -> (Real, Real) {
    use super::drive::Drive;
    match scene.drive {
        model::Drive::Sine { frequency_hz, gamma } => {
            let drive = SineDrive::from_gamma(frequency_hz, gamma, scene.gravity_m_s2);
            (drive.height(t), drive.velocity(t))
        }
        model::Drive::Fixed { .. } => (FixedDrive.height(t), FixedDrive.velocity(t)),
    }
}

/// Radius, mass and moment of inertia of the scene's disks (no inertia without rotation).
pub fn disk_properties(scene: &Scene) -> DiskProperties {
    let delta = match scene.rotation {
        model::Rotation::Off => None,
        model::Rotation::Rough { delta, .. } => Some(delta),
    };
    DiskProperties::new(scene.disks.diameter_m, scene.disks.mass_kg, delta)
}

/// When a run ends and when it takes frames: the same for both schemes, so that their
/// statistics compare phase by phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Schedule {
    /// Simulated time at which the run ends, (transient + cycles) periods, in s.
    pub end_time: Real,
    /// Time of the first frame, at the end of the transient, in s.
    pub first_frame: Real,
    /// Time between frames, one sampling period over its frame count, in s.
    pub frame_spacing: Real,
    /// Number of frames ([`Derived::frames`]).
    pub frames: u64,
}

impl Schedule {
    /// The schedule of `scene`.
    pub fn of(scene: &Scene) -> Schedule {
        let derived = Derived::of(scene);
        Schedule {
            end_time: derived.total_time_s,
            first_frame: derived.transient_s,
            frame_spacing: derived.frame_spacing_s,
            frames: derived.frames,
        }
    }

    /// Time of frame `k` (counted from 0): [`Schedule::grid_time`], or +∞ past the last.
    #[inline]
    pub fn frame_time(&self, k: u64) -> Real {
        if k < self.frames { self.grid_time(k) } else { Real::INFINITY }
    }

    /// Time of the `k`-th point of the frame grid, `first_frame + frame_spacing · k`, also past
    /// the run's end (a trajectory may go on longer).
    #[inline]
    pub fn grid_time(&self, k: u64) -> Real {
        self.first_frame + self.frame_spacing * k as Real
    }
}
