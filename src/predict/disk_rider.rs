//! Time until a free disk touches a disk riding an oscillating surface (resting contact): the
//! rider's centre follows the surface, so the distance is transcendental in time; the guaranteed
//! root finder of `roots` solves it.

use super::disk_plate::OscillatingSurface;
use super::roots::{DerivativeBounds, Jet, earliest_approach_root};
use crate::math::{Real, Vec2};

/// Ulps of the positions within which a side-by-side pair counts as apart.
const ROUND_OFF: Real = 16.0;

/// A disk riding a surface: horizontal position and velocity; its centre's height is the
/// surface's (`OscillatingSurface::level` already includes the radius).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rider {
    /// Horizontal position of the centre, in m.
    pub x: Real,
    /// Horizontal velocity, in m/s.
    pub vx: Real,
}

/// Earliest τ in [0, horizon] at which a free disk (centre `position`, velocity `velocity`,
/// gravity `g`) and the rider come within `sigma` while approaching, or None.
///
/// Gap h = |dr| − σ with dr = free − rider; its curvature is at least −|d²dr/dτ²| ≥
/// −(g + A ω²), which is all the root finder needs to be unable to skip a root.
pub fn time_to_contact_with_rider(
    position: Vec2,
    velocity: Vec2,
    g: Real,
    rider: Rider,
    surface: &OscillatingSurface,
    sigma: Real,
    horizon: Real,
) -> Option<Real> {
    // Side by side and not closing horizontally: |dr| ≥ |dx|, and dx alone (linear) keeps them
    // apart to the round-off of the positions over the horizon. Such a pair (disks moving on
    // together after a cluster was settled) would otherwise cost the root finder a step count
    // that grows without bound, the gap opening only at fourth order as the bottom carries the
    // rider by.
    let (dx, dvx) = (position.x - rider.x, velocity.x - rider.vx);
    let round_off = ROUND_OFF * Real::EPSILON * (position.x.abs() + rider.x.abs() + sigma);
    let (apart, later) = (sigma - round_off, dx + dvx * horizon);
    if dx.abs() >= apart && later.abs() >= apart && dx.signum() == later.signum() {
        return None;
    }
    let (a, w, phase) = (surface.amplitude, surface.omega, surface.phase);
    let gap = |tau: Real| {
        let (sin, cos) = (w * tau + phase).sin_cos();
        let dr = Vec2::new(
            position.x + velocity.x * tau - (rider.x + rider.vx * tau),
            position.y + (velocity.y - 0.5 * g * tau) * tau - (surface.level + a * sin),
        );
        let dv = Vec2::new(velocity.x - rider.vx, velocity.y - g * tau - a * w * cos);
        let da = Vec2::new(0.0, -g + a * w * w * sin);
        let distance = dr.norm();
        let rate = dr.dot(&dv) / distance;
        Jet { h: distance - sigma, dh: rate, d2h: (dv.norm_squared() + dr.dot(&da) - rate * rate) / distance }
    };
    // No usable bound on h''' (it grows as 1/|dr|): only the global curvature bound certifies.
    let bounds = DerivativeBounds { curvature_min: -(g + a * w * w), jerk_max: 1e30 };
    earliest_approach_root(gap, bounds, horizon)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::predict::roots::{MAX_ITERATIONS, search_earliest_approach};

    #[test]
    fn side_by_side_at_one_speed_never_meets_and_costs_nothing() {
        // A free disk touching a rider sideways, both sliding at 0.01 m/s, while the bottom
        // accelerates up: the rider is carried past the free disk, which only separates them.
        let (d, g, omega) = (3.0e-4, 9.81, 2.0 * std::f64::consts::PI * 20.0);
        let surface = OscillatingSurface { level: 0.5 * d, amplitude: 3.0 * g / (omega * omega), omega, phase: -1.2 };
        let rider = Rider { x: 0.0, vx: 0.01 };
        let (position, velocity) =
            (Vec2::new(d, surface.level + surface.amplitude * (-1.2f64).sin()), Vec2::new(0.01, 0.0));
        assert_eq!(time_to_contact_with_rider(position, velocity, g, rider, &surface, d, 0.02), None);
        // Closing sideways at 1e-3 m/s instead, from 1e-7 m apart: found.
        let closing = Vec2::new(-0.99e-2, 0.0);
        let apart = position + Vec2::new(1e-7, 0.0);
        let tau = time_to_contact_with_rider(apart, closing, g, rider, &surface, d, 0.02).expect("closing");
        assert!(tau > 0.0 && tau < 2e-4, "{tau}");
        // Without the sideways argument the guaranteed search cannot finish: its steps shrink
        // with the fourth-order gap (why the shortcut is taken).
        let gap = |tau: Real| {
            let (sin, cos) = (omega * tau - 1.2).sin_cos();
            let dr = Vec2::new(d, position.y - 0.5 * g * tau * tau - surface.level - surface.amplitude * sin);
            let dv = Vec2::new(0.0, -g * tau - surface.amplitude * omega * cos);
            let da = Vec2::new(0.0, -g + surface.amplitude * omega * omega * sin);
            let distance = dr.norm();
            let rate = dr.dot(&dv) / distance;
            Jet { h: distance - d, dh: rate, d2h: (dv.norm_squared() + dr.dot(&da) - rate * rate) / distance }
        };
        let bounds = DerivativeBounds { curvature_min: -(g + surface.amplitude * omega * omega), jerk_max: 1e30 };
        assert_eq!(search_earliest_approach(gap, bounds, 0.02).iterations, MAX_ITERATIONS);
    }

    /// Brute force: the first sampled sign change of the gap, refined by bisection.
    fn brute(f: impl Fn(Real) -> Real, horizon: Real) -> Option<Real> {
        let steps = 200_000;
        let mut previous = f(0.0);
        for k in 1..=steps {
            let tau = horizon * k as Real / steps as Real;
            let value = f(tau);
            if previous > 0.0 && value <= 0.0 {
                let (mut lo, mut hi) = (tau - horizon / steps as Real, tau);
                for _ in 0..80 {
                    let mid = 0.5 * (lo + hi);
                    if f(mid) > 0.0 { lo = mid } else { hi = mid }
                }
                return Some(lo);
            }
            previous = value;
        }
        None
    }

    #[test]
    fn agrees_with_brute_force_on_falling_disks() {
        let d = 3.0e-4;
        let g = 9.81;
        let omega = 2.0 * std::f64::consts::PI * 20.0;
        let surface = OscillatingSurface { level: 0.5 * d, amplitude: 0.8 * g / (omega * omega), omega, phase: 0.3 };
        let mut x: u64 = 5;
        let mut next = || {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (x >> 11) as Real / (1u64 << 53) as Real
        };
        let mut found = 0;
        for _ in 0..200 {
            let position = Vec2::new((next() - 0.5) * 4.0 * d, (1.5 + 3.0 * next()) * d);
            let velocity = Vec2::new((next() - 0.5) * 0.2, (next() - 0.7) * 0.3);
            let rider = Rider { x: 0.0, vx: (next() - 0.5) * 0.05 };
            let horizon = 0.02;
            let predicted = time_to_contact_with_rider(position, velocity, g, rider, &surface, d, horizon);
            let gap = |tau: Real| {
                let s = surface.level + surface.amplitude * (omega * tau + surface.phase).sin();
                let dx = position.x + velocity.x * tau - rider.x - rider.vx * tau;
                let dz = position.y + velocity.y * tau - 0.5 * g * tau * tau - s;
                (dx * dx + dz * dz).sqrt() - d
            };
            if gap(0.0) <= 0.0 {
                continue; // started overlapping: not a prediction case
            }
            let expected = brute(gap, horizon);
            match (predicted, expected) {
                (Some(p), Some(e)) => {
                    found += 1;
                    assert!((p - e).abs() < 1e-12, "predicted {p} brute force {e}");
                }
                (None, None) => {}
                (p, e) => panic!("predicted {p:?}, brute force {e:?}, {position:?} {velocity:?}"),
            }
        }
        assert!(found > 20, "only {found} contacts exercised");
    }
}
