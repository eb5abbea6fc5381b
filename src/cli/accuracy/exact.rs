//! Closed forms for one disk on a sinusoidal plate, and the deviation of a run's disk from them.
//!
//! A scene has one when it holds a single disk (`placement: List` of one) without horizontal
//! velocity or spin (so no wall and no tangential impulse ever acts), a `Sine` drive
//! z_p = A sin ωt (A = Γ g / ω²), a flat bottom, gravity and a constant restitution e < 1:
//!
//! - **resting** (Γ < 1): once it has landed (during the transient), the disk rides the plate:
//!   its centre is at z_p(t) + r exactly at every frame;
//! - **period-1 orbit** (Γ₁ < Γ < Γ₂): the disk hits the plate at the same phase φ every cycle
//!   and flies one period T = 1/f between impacts. Flight time T at equal plate heights needs the
//!   take-off speed u = gT/2 (arriving at −u); Newton's rule u − v_p = e (u + v_p) gives the
//!   plate's speed at impact v_p = u (1 − e)/(1 + e), so cos φ = π (1 − e) / ((1 + e) Γ), and
//!   Γ₁ = π (1 − e)/(1 + e). Of the two roots the one with the plate decelerating (sin φ > 0) is
//!   the stable one; linearising the map (impact time, take-off speed) about it gives a Jacobian
//!   of determinant e² and trace 1 + e² − (1 + e)² Γ sin φ, stable while
//!   Γ sin φ < 2 (1 + e²)/(1 + e)², i.e. Γ < Γ₂ = sqrt(Γ₁² + (2 (1 + e²)/(1 + e)²)²) (beyond it
//!   the orbit doubles its period). Between impacts z(t) = A sin φ + r + u τ − g τ²/2, τ the
//!   time since the last impact. The disk must also clear the plate during the flight and stay
//!   below the lid (checked; otherwise the scene has no closed form here).
//!
//! The error of a run is the largest |z − z_exact| over its frames (after the transient), in d.
//! A scene starts on the orbit only if its initial state is the orbit's at t = 0
//! ([`ClosedForm::start`]; `scenarios/exact-period1.ron` is); elsewhere the disk converges to
//! the stable orbit by a factor of about e per cycle, which the transient must allow for.

use crate::math::Real;
use crate::observer::{Frame, Observer};
use crate::physics::drive::{Drive as _, SineDrive};
use crate::scene::model::{Bottom, Drive, Placement, Restitution, Scene};
use std::f64::consts::{PI, TAU};

/// The motion the disk of a one-disk scene must follow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ClosedForm {
    /// At rest on the plate: z = z_p(t) + r.
    Resting {
        /// The plate's motion.
        drive: SineDrive,
        /// The disk's radius in m.
        radius: Real,
    },
    /// The stable period-1 orbit.
    Period1 {
        /// The plate's motion.
        drive: SineDrive,
        /// The disk's radius in m.
        radius: Real,
        /// Gravity in m/s².
        gravity: Real,
        /// Impact phase φ in rad, 0 < φ < π/2.
        phase: Real,
        /// Take-off speed u = g T / 2 in m/s.
        takeoff_speed: Real,
    },
}

impl ClosedForm {
    /// The closed form of `scene`, if it has one (see the module doc).
    pub fn of(scene: &Scene) -> Option<ClosedForm> {
        let Placement::List(disks) = &scene.disks.placement else { return None };
        let [disk] = disks.as_slice() else { return None };
        let (Drive::Sine { frequency_hz, gamma }, Bottom::Flat, Restitution::Constant(e)) =
            (scene.drive, &scene.bottom, scene.restitution)
        else {
            return None;
        };
        let g = scene.gravity_m_s2;
        if disk.vx_m_s != 0.0 || disk.spin_rad_s != 0.0 || g <= 0.0 || !(0.0..1.0).contains(&e) {
            return None;
        }
        let drive = SineDrive::from_gamma(frequency_hz, gamma, g);
        let radius = 0.5 * scene.disks.diameter_m;
        if gamma < 1.0 {
            return Some(ClosedForm::Resting { drive, radius });
        }
        let (low, high) = period1_range(e);
        if !(gamma > low && gamma < high) {
            return None;
        }
        let phase = (low / gamma).acos();
        let period = 1.0 / frequency_hz;
        let takeoff_speed = 0.5 * g * period;
        let form = ClosedForm::Period1 { drive, radius, gravity: g, phase, takeoff_speed };
        // Clear of the plate during the flight, below the lid at its lowest at the apex.
        let clear = (1..1000).all(|k| {
            let tau = period * f64::from(k) / 1000.0;
            let t = phase / drive.omega + tau;
            form.height(t) - radius > drive.height(t)
        });
        let apex = drive.amplitude * phase.sin() + radius + takeoff_speed * takeoff_speed / (2.0 * g);
        let lid = scene.container.height_d * scene.disks.diameter_m - drive.amplitude;
        (clear && apex + radius < lid).then_some(form)
    }

    /// What it is, for the table.
    pub fn name(&self) -> &'static str {
        match self {
            ClosedForm::Resting { .. } => "resting on the plate",
            ClosedForm::Period1 { .. } => "period-1 orbit",
        }
    }

    /// Height of the disk's centre at time `t`, in m (lab frame, 0 at the plate's mean position).
    pub fn height(&self, t: Real) -> Real {
        match *self {
            ClosedForm::Resting { drive, radius } => drive.height(t) + radius,
            ClosedForm::Period1 { drive, radius, gravity, phase, takeoff_speed } => {
                let cycles = ((drive.omega * t - phase) / TAU).floor();
                let tau = t - (phase + TAU * cycles) / drive.omega;
                drive.amplitude * phase.sin() + radius + takeoff_speed * tau - 0.5 * gravity * tau * tau
            }
        }
    }

    /// Height (m) and vertical velocity (m/s) of the disk's centre at t = 0 on this motion.
    pub fn start(&self) -> (Real, Real) {
        match *self {
            ClosedForm::Resting { drive, radius } => (drive.height(0.0) + radius, drive.velocity(0.0)),
            ClosedForm::Period1 { drive, gravity, phase, takeoff_speed, .. } => {
                let since = (TAU - phase) / drive.omega;
                (self.height(0.0), takeoff_speed - gravity * since)
            }
        }
    }
}

/// The Γ range (Γ₁, Γ₂) of the stable period-1 orbit for restitution `e`.
pub fn period1_range(e: f64) -> (f64, f64) {
    let low = PI * (1.0 - e) / (1.0 + e);
    let flip = 2.0 * (1.0 + e * e) / ((1.0 + e) * (1.0 + e));
    (low, low.hypot(flip))
}

/// An observer of a run that keeps the largest deviation of disk 0's height from a closed form
/// over the frames.
#[derive(Debug, Clone)]
pub struct Deviation {
    form: ClosedForm,
    /// Largest |z − z_exact| in m so far.
    pub max_m: Real,
    /// Frames seen.
    pub frames: u64,
}

impl Deviation {
    /// Nothing seen yet.
    pub fn new(form: ClosedForm) -> Deviation {
        Deviation { form, max_m: 0.0, frames: 0 }
    }
}

impl Observer for Deviation {
    fn frame(&mut self, frame: &Frame<'_>) {
        if let Some(p) = frame.positions.first() {
            self.max_m = self.max_m.max((p.y - self.form.height(frame.time)).abs());
            self.frames += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_orbit_returns_to_the_plate_after_one_period_at_the_impact_phase() {
        let drive = SineDrive::from_gamma(20.0, 1.2, 9.81);
        let (low, high) = period1_range(0.5);
        assert!((low - PI / 3.0).abs() < 1e-15 && high > 1.5 && high < 1.55);
        let phase = (low / 1.2).acos();
        let form =
            ClosedForm::Period1 { drive, radius: 1.5e-4, gravity: 9.81, phase, takeoff_speed: 0.5 * 9.81 * 0.05 };
        let impact = phase / drive.omega + 0.05;
        // Just before the impact the disk touches the plate; its speed there is −u, and Newton's
        // rule with e = 0.5 turns it into u.
        let before = impact - 1e-12;
        assert!((form.height(before) - 1.5e-4 - drive.height(before)).abs() < 1e-12);
        let (u, vp) = (0.5 * 9.81 * 0.05, drive.velocity(impact));
        assert!(((u - vp) - 0.5 * (u + vp)).abs() < 1e-15);
    }
}
