//! Time until a free disk touches a disk riding an oscillating surface (resting contact): the
//! rider's centre follows the surface, so the distance is transcendental in time; the guaranteed
//! root finder of `roots` solves it.

use super::disk_plate::OscillatingSurface;
use super::roots::{DerivativeBounds, Jet, RootSearch, search_earliest_approach};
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

/// The earliest τ in [0, horizon] (`time`) at which a free disk (centre `position`, velocity
/// `velocity`, gravity `g`) and the rider come within `sigma` while approaching, or None, with
/// the search's cost (windows summed; `capped` if one hit the iteration cap, its time then a
/// conservative re-check time).
///
/// Gap h = |dr| − σ with dr = free − rider; its curvature is at least −|d²dr/dτ²| ≥
/// −(g + A ω²), which is all the root finder needs to be unable to skip a root. The search runs
/// in windows of doubling length, each with a bound on h''' for that window ([`jerk_bound`]),
/// so that near a grazing touch its steps are not those of the global curvature bound alone.
pub fn contact_with_rider(
    position: Vec2,
    velocity: Vec2,
    g: Real,
    rider: Rider,
    surface: &OscillatingSurface,
    sigma: Real,
    horizon: Real,
) -> RootSearch {
    let total = RootSearch { time: None, iterations: 0, capped: false };
    // Side by side and not closing horizontally: |dr| ≥ |dx|, and dx alone (linear) keeps them
    // apart to the round-off of the positions over the horizon. Such a pair (disks moving on
    // together after a cluster was settled) would otherwise cost the root finder a step count
    // that grows without bound, the gap opening only at fourth order as the bottom carries the
    // rider by.
    let (dx, dvx) = (position.x - rider.x, velocity.x - rider.vx);
    let round_off = ROUND_OFF * Real::EPSILON * (position.x.abs() + rider.x.abs() + sigma);
    let (apart, later) = (sigma - round_off, dx + dvx * horizon);
    if horizon.is_nan() || dx.abs() >= apart && later.abs() >= apart && dx.signum() == later.signum() {
        return total;
    }
    let (a, w, phase) = (surface.amplitude, surface.omega, surface.phase);
    let relative = |tau: Real| {
        let (sin, cos) = (w * tau + phase).sin_cos();
        let dr = Vec2::new(
            position.x + velocity.x * tau - (rider.x + rider.vx * tau),
            position.y + (velocity.y - 0.5 * g * tau) * tau - (surface.level + a * sin),
        );
        let dv = Vec2::new(velocity.x - rider.vx, velocity.y - g * tau - a * w * cos);
        let da = Vec2::new(0.0, -g + a * w * w * sin);
        (dr, dv, da)
    };
    let gap = |tau: Real| {
        let (dr, dv, da) = relative(tau);
        let distance = dr.norm();
        let rate = dr.dot(&dv) / distance;
        Jet { h: distance - sigma, dh: rate, d2h: (dv.norm_squared() + dr.dot(&da) - rate * rate) / distance }
    };
    let curvature = g + a * w * w;
    let (mut start, mut window, mut iterations) = (0.0, 0.0, 0);
    while start < horizon {
        let (dr, dv, _) = relative(start);
        // First window: about the time the relative velocity takes to double; then doubling.
        window = if window == 0.0 { (dv.norm() / curvature).max(1e-6 * horizon) } else { 2.0 * window };
        let length = window.min(horizon - start);
        let bounds = DerivativeBounds {
            curvature_min: -curvature,
            jerk_max: jerk_bound(dr, dv, curvature, a * w * w * w, sigma, length),
        };
        let search = search_earliest_approach(|u| gap(start + u), bounds, length);
        iterations += search.iterations;
        if let Some(u) = search.time {
            return RootSearch { time: Some(start + u), iterations, capped: search.capped };
        }
        start += length;
    }
    RootSearch { iterations, ..total }
}

/// A bound on |h'''| over a window of `length` from relative position `dr` and velocity `dv`.
/// With f = |dr|: f''' = (3 dr'·dr'' + dr·dr''' − 3 f' f'')/f, f'' = (|dr'|² − f'² + dr·dr'')/f;
/// dr'' and dr''' are vertical (|dr''| ≤ G = g + A ω², |dr'''| ≤ J₃ = A ω³), so over the window
/// |dr'| ≤ V = |dv| + G T, |dr_y| ≤ Y = |dr_y| + V T, |f''| ≤ (V² + Y G)/ρ and
/// |f'''| ≤ (3 V G + Y J₃ + 3 V |f''|)/ρ for f ≥ ρ. The search steps only through h ≥ 0 (f ≥ σ)
/// or, from an overlap by round-off, while f rises: ρ is half the smaller of σ and f now.
fn jerk_bound(dr: Vec2, dv: Vec2, curvature: Real, jerk: Real, sigma: Real, length: Real) -> Real {
    let rho = 0.5 * dr.norm().min(sigma);
    let speed = dv.norm() + curvature * length;
    let height = dr.y.abs() + speed * length;
    let bend = (speed * speed + height * curvature) / rho;
    let bound = (3.0 * speed * curvature + height * jerk + 3.0 * speed * bend) / rho;
    if bound.is_finite() { bound } else { Real::MAX }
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
        assert_eq!(contact_with_rider(position, velocity, g, rider, &surface, d, 0.02).time, None);
        // Closing sideways at 1e-3 m/s instead, from 1e-7 m apart: found.
        let closing = Vec2::new(-0.99e-2, 0.0);
        let apart = position + Vec2::new(1e-7, 0.0);
        let tau = contact_with_rider(apart, closing, g, rider, &surface, d, 0.02).time.expect("closing");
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
            let predicted = contact_with_rider(position, velocity, g, rider, &surface, d, horizon).time;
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

    #[test]
    fn a_rider_sliding_up_past_a_touching_disk_is_certified_apart_in_few_steps() {
        // Measured in the paper's scene with Constant(0.75): a free disk touching a rider sideways,
        // the bottom carrying the rider up past it at 3.5e-5 m/s while the disk closes sideways at
        // 1e-11 m/s, the normal speed ~0 at their contact point. With the global curvature bound
        // alone the search crept by h'/(g + A ω²) and returned its cap as a re-check 1e-11 s on,
        // over and over; with the bounds of each window it certifies the whole horizon.
        let (d, g, omega) = (3.0e-4, 9.81, 2.0 * std::f64::consts::PI * 20.0);
        let surface = OscillatingSurface { level: 0.5 * d, amplitude: 3.0 * g / (omega * omega), omega, phase: -1.2 };
        let rider = Rider { x: 0.0, vx: 0.0 };
        let (sin, cos) = surface.phase.sin_cos();
        let dy = -8.6e-11;
        let position = Vec2::new((d * d - dy * dy).sqrt(), surface.level + surface.amplitude * sin + dy);
        let velocity = Vec2::new(-1e-11, surface.amplitude * omega * cos - 3.5e-5);
        let horizon = 0.05;
        let search = contact_with_rider(position, velocity, g, rider, &surface, d, horizon);
        assert_eq!(search.time, None);
        assert!(!search.capped && search.iterations < 100, "{search:?}");
        let gap = |tau: Real| {
            let (sin, cos) = (omega * tau + surface.phase).sin_cos();
            let dr = Vec2::new(
                position.x + velocity.x * tau,
                position.y + (velocity.y - 0.5 * g * tau) * tau - surface.level - surface.amplitude * sin,
            );
            let dv = Vec2::new(velocity.x, velocity.y - g * tau - surface.amplitude * omega * cos);
            let da = Vec2::new(0.0, -g + surface.amplitude * omega * omega * sin);
            let distance = dr.norm();
            let rate = dr.dot(&dv) / distance;
            Jet { h: distance - d, dh: rate, d2h: (dv.norm_squared() + dr.dot(&da) - rate * rate) / distance }
        };
        assert_eq!(brute(|tau| gap(tau).h, horizon), None, "brute force finds a contact");
        let global = DerivativeBounds { curvature_min: -(g + surface.amplitude * omega * omega), jerk_max: 1e30 };
        assert!(search_earliest_approach(gap, global, horizon).capped);
    }
}
