//! Earliest *approaching* root of a smooth gap function h(τ) whose curvature is bounded below
//! and whose jerk is bounded: a conservative stepping search (Frenkel's bounded search, as in
//! DynamO's oscillating plate) that cannot skip a root, grazing contacts included.
//!
//! From a time τ with h(τ) > 0, every step s is certified: some lower bound of h on
//! [τ, τ + s] built from h, h', h'' at τ and the global bounds stays positive there, so no
//! root is jumped. Candidate certificates (the longest wins):
//!
//! * global parabola: h(τ+u) ≥ h + h' u + ½ c u², with h'' ≥ c everywhere;
//! * local parabola: on [0, T], h'' ≥ m(T) = max(c, h''(τ) − J T) since |h'''| ≤ J, so
//!   h(τ+u) ≥ h + h' u + ½ m(T) u² there (a few trial lengths T);
//! * rising gap: while a lower bound of h'(τ+u) stays ≥ 0, h cannot decrease.
//!
//! Near a transversal root the steps converge to it from the safe side (faster than
//! quadratically when the local bound applies); near a miss they pass it in growing steps.

use crate::math::Real;

/// The gap and its first two derivatives at one time: what the search needs from the caller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jet {
    /// Gap h (negative when overlapping).
    pub h: Real,
    /// Rate h' (negative when approaching).
    pub dh: Real,
    /// Curvature h''.
    pub d2h: Real,
}

/// Bounds on the gap's derivatives valid for every τ ≥ 0; they make each step safe.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DerivativeBounds {
    /// A lower bound c of h'' (may be positive when h is convex everywhere).
    pub curvature_min: Real,
    /// An upper bound J ≥ 0 of |h'''| (0 when h'' is constant, e.g. a fixed surface).
    pub jerk_max: Real,
}

/// Result of one search with its cost, for tests and benchmarks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RootSearch {
    /// The earliest approaching contact time, as [`earliest_approach_root`] returns it.
    pub time: Option<Real>,
    /// Number of gap evaluations after the one at τ = 0.
    pub iterations: u32,
    /// True when [`MAX_ITERATIONS`] was hit and `time` is only a conservative re-check time.
    pub capped: bool,
}

/// Iteration cap of the search; hitting it yields a conservative re-check time (see
/// [`earliest_approach_root`]).
pub const MAX_ITERATIONS: u32 = 10_000;

/// Earliest τ in [0, `horizon`] at which the gap `f(τ)` reaches 0 while approaching, or None.
///
/// Requirements: `f` returns exact (to round-off) h, h', h'' and `bounds` hold for all
/// τ ≥ 0; `horizon` ≥ 0 should be finite (an infinite one works but may end at the cap).
///
/// Guarantee (exact arithmetic; in floating point up to round-off of h): no root of h in
/// [0, τ_returned) is skipped, and the returned τ is at or before the true root, where h ≥ 0
/// (computed h is within round-off of 0 and h' ≤ 0 to round-off). Stable detection: if
/// h(0) ≤ 0 and h'(0) < 0 the answer is Some(0); if h(0) ≤ 0 and h'(0) ≥ 0 the current
/// contact is ignored and the search continues until h > 0 (then the next approaching
/// root) or until h starts approaching while still ≤ 0 (that time is returned). A root
/// where h' > 0 is never returned; tangential touches (h' = 0 to round-off) may be.
///
/// If [`MAX_ITERATIONS`] is hit (pathological near-grazing, or a huge horizon such as +∞
/// with a gap that grows without bound) the current τ is returned: no approach was skipped
/// before it and h(τ) ≥ 0 (or the initial receding overlap persists), so the caller can
/// treat it as a re-check event and predict again from there.
#[inline]
pub fn earliest_approach_root<F: Fn(Real) -> Jet>(f: F, bounds: DerivativeBounds, horizon: Real) -> Option<Real> {
    search_earliest_approach(f, bounds, horizon).time
}

/// [`earliest_approach_root`] reporting its iteration count and whether the cap was hit.
pub fn search_earliest_approach<F: Fn(Real) -> Jet>(f: F, bounds: DerivativeBounds, horizon: Real) -> RootSearch {
    let c = bounds.curvature_min;
    let j = bounds.jerk_max;
    let done = |time, iterations| RootSearch { time, iterations, capped: false };
    let mut tau: Real = 0.0;
    let mut s = f(tau);
    if horizon.is_nan() || horizon < 0.0 || s.h.is_nan() || s.dh.is_nan() {
        return done(None, 0);
    }
    if s.h <= 0.0 && s.dh < 0.0 {
        return done(Some(0.0), 0);
    }
    for iteration in 1..=MAX_ITERATIONS {
        let step = if s.h > 0.0 {
            safe_step(s, c, j)
        } else {
            // Overlapping by round-off and receding (h' ≥ 0): wait while h' surely stays ≥ 0.
            rising_step(s, c, j)
        };
        let next = tau + step;
        if next.is_nan() || next > horizon || next == Real::INFINITY {
            // Beyond the horizon, never (infinite step) or NaN.
            return done(None, iteration - 1);
        }
        if next == tau {
            // The certified step is below round-off of τ: h ≈ 0 and the contact is now.
            return done(Some(tau), iteration - 1);
        }
        tau = next;
        s = f(tau);
        if s.h.is_nan() || s.dh.is_nan() {
            return done(None, iteration);
        }
        if s.h <= 0.0 && s.dh < 0.0 {
            // The step was certified, so h(τ) ≥ 0 exactly: computed h ≤ 0 is round-off.
            return done(Some(tau), iteration);
        }
    }
    RootSearch { time: Some(tau), iterations: MAX_ITERATIONS, capped: true }
}

/// First root u > 0 of h + dh u + ½ m u² given h ≥ 0, or +∞ if it stays positive.
#[inline]
fn first_root(h: Real, dh: Real, m: Real) -> Real {
    if m < 0.0 {
        let d = (dh * dh - 2.0 * m * h).sqrt();
        if dh < 0.0 { 2.0 * h / (d - dh) } else { (dh + d) / -m }
    } else if dh >= 0.0 {
        Real::INFINITY
    } else if m == 0.0 {
        h / -dh
    } else {
        let disc = dh * dh - 2.0 * m * h;
        if disc < 0.0 { Real::INFINITY } else { 2.0 * h / (disc.sqrt() - dh) }
    }
}

/// Length of the parabolic certificate on [0, t]: min(t, first root with curvature m(t)).
#[inline]
fn local_certificate(s: Jet, c: Real, j: Real, t: Real) -> Real {
    let m = (s.d2h - j * t).max(c);
    t.min(first_root(s.h, s.dh, m))
}

/// A step over which h surely stays positive, given h > 0: the longest certificate.
#[inline]
fn safe_step(s: Jet, c: Real, j: Real) -> Real {
    let mut step = first_root(s.h, s.dh, c);
    if j > 0.0 && s.d2h > c {
        let t0 = first_root(s.h, s.dh, s.d2h);
        if t0.is_finite() {
            // The parabola with today's curvature touches zero at t0: certify up to there,
            // or up to half of it when the curvature loss over t0 is too large.
            step = step.max(local_certificate(s, c, j, t0));
            step = step.max(local_certificate(s, c, j, 0.5 * t0));
        } else {
            // Today's parabola stays positive (d2h > m_crit). Any curvature above m_crit
            // keeps it positive: hold d2h − J T halfway between.
            let m_crit = if s.dh < 0.0 { s.dh * s.dh / (2.0 * s.h) } else { 0.0 };
            let t_half = (s.d2h - m_crit) / (2.0 * j);
            step = step.max(t_half);
            if s.dh < 0.0 {
                // Also try to reach today's minimum at |dh|/d2h.
                step = step.max(local_certificate(s, c, j, -s.dh / s.d2h));
            }
        }
    }
    if s.dh >= 0.0 {
        step = step.max(rising_step(s, c, j));
    }
    step
}

/// A step over which h' surely stays ≥ 0 (so h cannot decrease), given h' ≥ 0.
#[inline]
fn rising_step(s: Jet, c: Real, j: Real) -> Real {
    // h'(τ+u) ≥ h' + c u and h'(τ+u) ≥ h' + h'' u − ½ J u².
    let global = if c < 0.0 { s.dh / -c } else { Real::INFINITY };
    global.max(first_root(s.dh, s.d2h, -j))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parabola(h0: Real, v: Real, a: Real) -> impl Fn(Real) -> Jet {
        move |t| Jet { h: h0 + v * t + 0.5 * a * t * t, dh: v + a * t, d2h: a }
    }

    const FLAT: DerivativeBounds = DerivativeBounds { curvature_min: -9.81, jerk_max: 0.0 };

    #[test]
    fn exact_parabola_in_few_steps() {
        let r = search_earliest_approach(parabola(1e-3, 0.2, -9.81), FLAT, 1.0);
        let want = (0.2 + (0.04_f64 + 2.0 * 9.81 * 1e-3).sqrt()) / 9.81;
        let t = r.time.unwrap();
        assert!((t - want).abs() < 1e-15, "{t} vs {want}");
        assert!(r.iterations <= 3, "{r:?}");
    }

    #[test]
    fn horizon_and_convex_miss() {
        assert_eq!(earliest_approach_root(parabola(1e-3, 0.2, -9.81), FLAT, 0.01), None);
        let convex = DerivativeBounds { curvature_min: 9.81, jerk_max: 0.0 };
        assert_eq!(earliest_approach_root(parabola(1e-3, -0.1, 9.81), convex, 1.0), None);
        assert!(earliest_approach_root(parabola(1e-3, -0.2, 9.81), convex, 1.0).is_some());
        // Never, even with an infinite horizon.
        let never = parabola(1e-3, 0.1, 9.81);
        assert_eq!(earliest_approach_root(never, convex, Real::INFINITY), None);
    }

    #[test]
    fn stable_detection_rules() {
        // Overlapping and approaching: now.
        assert_eq!(earliest_approach_root(parabola(-1e-18, -1e-3, -9.81), FLAT, 1.0), Some(0.0));
        // Overlapping and receding: the next landing.
        let t = earliest_approach_root(parabola(-1e-18, 0.1, -9.81), FLAT, 1.0).unwrap();
        assert!((t - 0.2 / 9.81).abs() < 1e-12, "{t}");
        // Touching at rest and about to approach: (almost) now.
        let t = earliest_approach_root(parabola(0.0, 0.0, -9.81), FLAT, 1.0).unwrap();
        assert!(t < 1e-12);
    }

    #[test]
    fn first_root_cases() {
        assert_eq!(first_root(1.0, -1.0, 0.0), 1.0);
        assert_eq!(first_root(1.0, 1.0, 0.0), Real::INFINITY);
        assert!((first_root(1.0, 0.0, -2.0) - 1.0).abs() < 1e-15);
        assert!((first_root(1.0, -2.0, 2.0) - 1.0).abs() < 1e-7);
        assert_eq!(first_root(1.0, -1.0, 2.0), Real::INFINITY);
        assert_eq!(first_root(0.0, -1.0, -1.0), 0.0);
    }
}
