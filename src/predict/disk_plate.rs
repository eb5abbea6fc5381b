//! Time until a disk touches a horizontal surface oscillating sinusoidally (the plate from
//! above, the lid from below), by a root finder that cannot skip the earliest root.
//!
//! The gap h(τ) between the disk's rim and the surface has bounded curvature and jerk
//! (gravity plus the surface's sinusoidal acceleration), which is what
//! [`roots::earliest_approach_root`] needs.

use super::roots::{self, DerivativeBounds, Jet, RootSearch};
use crate::math::Real;

/// A horizontal surface at height `level + amplitude · sin(omega · τ + phase)`, τ from now.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OscillatingSurface {
    /// Mean height in metres.
    pub level: Real,
    /// Amplitude A in metres (≥ 0).
    pub amplitude: Real,
    /// Angular frequency ω in rad/s.
    pub omega: Real,
    /// Phase ω t_now (reduced modulo 2π by the caller), in rad.
    pub phase: Real,
}

/// A disk's vertical motion from now: centre height z(τ) = z + vz τ − ½ g τ².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerticalMotion {
    /// Height of the centre in metres.
    pub z: Real,
    /// Vertical velocity in m/s.
    pub vz: Real,
    /// Gravity g ≥ 0 in m/s².
    pub g: Real,
}

/// Earliest τ in [0, horizon] at which the disk (radius `radius`, above the surface) touches
/// it while approaching, or None; guarantees and stable-detection rules as in
/// [`roots::earliest_approach_root`] for the gap h = z(τ) − r − s(τ).
#[inline]
pub fn time_to_surface_from_above(
    surface: &OscillatingSurface,
    disk: &VerticalMotion,
    radius: Real,
    horizon: Real,
) -> Option<Real> {
    search_from_above(surface, disk, radius, horizon).time
}

/// Earliest τ in [0, horizon] at which the disk (below the surface, e.g. under the lid)
/// touches it while approaching, or None; as [`time_to_surface_from_above`] for the gap
/// h = s(τ) − z(τ) − r.
#[inline]
pub fn time_to_surface_from_below(
    surface: &OscillatingSurface,
    disk: &VerticalMotion,
    radius: Real,
    horizon: Real,
) -> Option<Real> {
    search_from_below(surface, disk, radius, horizon).time
}

/// [`time_to_surface_from_above`] with the search's iteration count (for tests and benches).
#[inline]
pub fn search_from_above(
    surface: &OscillatingSurface,
    disk: &VerticalMotion,
    radius: Real,
    horizon: Real,
) -> RootSearch {
    search_gap(surface, disk, radius, horizon, 1.0)
}

/// [`time_to_surface_from_below`] with the search's iteration count (for tests and benches).
#[inline]
pub fn search_from_below(
    surface: &OscillatingSurface,
    disk: &VerticalMotion,
    radius: Real,
    horizon: Real,
) -> RootSearch {
    search_gap(surface, disk, radius, horizon, -1.0)
}

/// Gap σ (z(τ) − s(τ)) − r with σ = +1 from above, −1 from below.
#[inline]
fn search_gap(
    surface: &OscillatingSurface,
    disk: &VerticalMotion,
    radius: Real,
    horizon: Real,
    sign: Real,
) -> RootSearch {
    let a = surface.amplitude;
    let w = surface.omega;
    let g = disk.g;
    // h = σ(z − level) − r + σ vz τ − σ ½ g τ² − σ A sin θ, θ = ω τ + phase.
    let h0 = sign * (disk.z - surface.level) - radius;
    let v = sign * disk.vz;
    let acc = -sign * g;
    let aw = a * w;
    let aw2 = aw * w;
    let aw3 = (aw2 * w).abs();
    // h'' = σ(−g + A ω² sin θ) ≥ −σ g − A ω²;  |h'''| = A |ω|³ |cos θ| ≤ A |ω|³.
    let bounds = DerivativeBounds { curvature_min: acc - aw2.abs(), jerk_max: aw3 };
    if a == 0.0 {
        let gap = move |t: Real| Jet { h: h0 + (v + 0.5 * acc * t) * t - sign * a, dh: v + acc * t, d2h: acc };
        return roots::search_earliest_approach(gap, bounds, horizon);
    }
    let sa = sign * a;
    let saw = sign * aw;
    let saw2 = sign * aw2;
    let phase = surface.phase;
    let gap = move |t: Real| {
        let (sin, cos) = (w * t + phase).sin_cos();
        Jet { h: h0 + (v + 0.5 * acc * t) * t - sa * sin, dh: v + acc * t - saw * cos, d2h: acc + saw2 * sin }
    };
    roots::search_earliest_approach(gap, bounds, horizon)
}

#[cfg(test)]
mod tests {
    use super::*;

    const R: Real = 1.5e-4;
    const G: Real = 9.81;

    fn plate(gamma: Real, phase: Real) -> OscillatingSurface {
        let omega = 2.0 * std::f64::consts::PI * 20.0;
        OscillatingSurface { level: 0.0, amplitude: gamma * G / (omega * omega), omega, phase }
    }

    #[test]
    fn fixed_floor_closed_form() {
        let s = plate(0.0, 0.3);
        let (h0, vz) = (2e-3, 0.3);
        let disk = VerticalMotion { z: R + h0, vz, g: G };
        let t = time_to_surface_from_above(&s, &disk, R, 1.0).unwrap();
        let want = (vz + (vz * vz + 2.0 * G * h0).sqrt()) / G;
        assert!((t - want).abs() < 1e-15, "{t} vs {want}");
    }

    #[test]
    fn fixed_lid_reached_or_not() {
        let lid = OscillatingSurface { level: 1e-2, amplitude: 0.0, omega: 100.0, phase: 0.0 };
        let up = |vz| VerticalMotion { z: 5e-3, vz, g: G };
        // Needs v² ≥ 2 g (h) with h = 1e-2 − 5e-3 − r.
        assert!(time_to_surface_from_below(&lid, &up(0.2), R, 1.0).is_none());
        let t = time_to_surface_from_below(&lid, &up(0.5), R, 1.0).unwrap();
        let h = 1e-2 - 5e-3 - R;
        let want = (0.5 - (0.25 - 2.0 * G * h).sqrt()) / G;
        assert!((t - want).abs() < 1e-14, "{t} vs {want}");
    }

    #[test]
    fn bounce_then_next_landing() {
        let s = plate(3.0, 1.0);
        let z = s.level + s.amplitude * s.phase.sin() + R;
        let v_plate = s.amplitude * s.omega * s.phase.cos();
        let disk = VerticalMotion { z, vz: v_plate + 0.2, g: G };
        let t = time_to_surface_from_above(&s, &disk, R, 0.2).unwrap();
        assert!(t > 1e-3, "{t}");
    }
}
