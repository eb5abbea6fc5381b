//! Time until a disk touches a convex corner of the structured bottom: a point (x_c, level +
//! z_p(τ)) moving vertically with the plate. The gap |x_disk(τ) − x_c| − r is transcendental in
//! time; the guaranteed root finder of `roots` solves it.

use super::disk_plate::OscillatingSurface;
use super::disk_rider::{Rider, contact_with_rider};
use crate::math::{Real, Vec2};

/// A convex corner: the top of the face at `x`, `surface.level` above the plate's mean height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CornerPoint {
    /// Horizontal position, in m.
    pub x: Real,
    /// Whether the bump lies at x > `x` (the corner is its left one): a disk meets the corner
    /// from the left of it, and from the right when false.
    pub bump_on_right: bool,
}

/// Earliest τ in [0, horizon] at which a free disk (centre `position`, velocity `velocity`,
/// gravity `g`, radius `radius`) touches the corner, whose height is
/// `surface.level + A sin(ω τ + φ)`, while approaching, or None.
///
/// Gap h = |dr| − r with dr = centre − corner. Its curvature is
/// h'' = (|dr'|² − (dr·dr'/|dr|)² + dr·dr'')/|dr| ≥ −|dr''|, and dr'' = (0, −g + A ω² sin), so
/// h'' ≥ −K with K = g + A ω² everywhere: the global bound the root finder needs to be unable to
/// skip the earliest root, grazing contacts included (the rider contact of `disk_rider`, with a
/// rider of zero radius standing still, is the same gap: one implementation).
///
/// The corner is met only from its side: while the centre is over the bump (x on the bump's
/// side of the face, or on the line) the bump's top is met instead, so the search starts when
/// the centre moves out over the gap, and never if it does not. A disk sliding off a top over
/// the corner starts touching it (h = 0, h' = 0), where the finder, having no bound on h''',
/// cannot certify a step; if it moves fast enough to leave the corner, |dv|² > r K, then
/// |dr(τ)| ≥ sqrt(r² + |dv|² τ²) − ½ K τ² ≥ r up to τ_s = sqrt((2|dv|²/K − r)² − r²)/|dv|, and
/// the search starts there.
#[inline]
pub fn time_to_corner(
    position: Vec2,
    velocity: Vec2,
    g: Real,
    corner: CornerPoint,
    surface: &OscillatingSurface,
    radius: Real,
    horizon: Real,
) -> Option<Real> {
    let out = if corner.bump_on_right { -1.0 } else { 1.0 };
    let ahead = (position.x - corner.x) * out;
    let start = if ahead > 0.0 {
        0.0
    } else if velocity.x * out > 0.0 {
        -ahead / (velocity.x * out)
    } else {
        return None;
    };
    let (a, w) = (surface.amplitude, surface.omega);
    let k = g + a * w * w;
    let state = |tau: Real| {
        let p = Vec2::new(position.x + velocity.x * tau, position.y + (velocity.y - 0.5 * g * tau) * tau);
        (p, Vec2::new(velocity.x, velocity.y - g * tau), surface.phase + w * tau)
    };
    let (p, v, phase) = state(start);
    let dr = Vec2::new(p.x - corner.x, p.y - surface.level - a * phase.sin());
    let dv = Vec2::new(v.x, v.y - a * w * phase.cos());
    let mut begin = start;
    if dr.norm() - radius <= 1e-9 * radius && dr.dot(&dv) >= -1e-12 * radius * dv.norm() {
        // Touching and not approaching: leaving over the corner if fast enough.
        let speed2 = dv.norm_squared();
        let reach = 2.0 * speed2 / k - radius;
        if reach > radius {
            begin += ((reach * reach - radius * radius).sqrt() / speed2.sqrt()).min(Real::MAX);
        }
    }
    if begin.is_nan() || begin > horizon {
        return None;
    }
    let (p, v, phase) = state(begin);
    let shifted = OscillatingSurface { phase: phase.rem_euclid(std::f64::consts::TAU), ..*surface };
    let rider = Rider { x: corner.x, vx: 0.0 };
    contact_with_rider(p, v, g, rider, &shifted, radius, horizon - begin).time.map(|tau| begin + tau)
}
