//! Cancellation-free roots of the quadratics that gravity makes (Bannerman et al. 2014).

use crate::math::Real;

/// Later time τ ≥ 0 at which z(τ) = z0 + v τ − ½ g τ² comes down through a level `below`
/// that z0 sits at or above; round-off overlaps (z0 slightly below) give the downward root.
///
/// Infinite when it never comes down (g = 0 and v ≥ 0).
#[inline]
pub fn time_down_through(height_above: Real, v: Real, g: Real) -> Real {
    // Roots of −½ g τ² + v τ + h = 0 with h ≥ 0 (up to round-off): the larger one.
    let disc = (v * v + 2.0 * g * height_above).max(0.0);
    let s = disc.sqrt();
    if v > 0.0 {
        (v + s) / g
    } else {
        let denominator = s - v;
        if denominator > 0.0 {
            (2.0 * height_above / denominator).max(0.0)
        } else if g > 0.0 {
            0.0 // at rest on the level: falls through it now
        } else {
            Real::INFINITY // at rest without gravity: never moves
        }
    }
}

/// Earliest τ ≥ 0 at which z(τ) = z0 + v τ − ½ g τ² rises through a level `height_below` ≥ 0
/// above z0, or None if the trajectory turns before reaching it.
#[inline]
pub fn time_up_through(height_below: Real, v: Real, g: Real) -> Option<Real> {
    if v <= 0.0 {
        return None;
    }
    let disc = v * v - 2.0 * g * height_below;
    if disc < 0.0 {
        return None;
    }
    Some((2.0 * height_below / (v + disc.sqrt())).max(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_satisfy_the_trajectory() {
        let (g, v, h) = (9.81, 0.3, 2.0e-3);
        let z = |tau: Real, v: Real| v * tau - 0.5 * g * tau * tau;
        let down = time_down_through(h, v, g);
        assert!((z(down, v) + h).abs() < 1e-15);
        let down = time_down_through(h, -v, g);
        assert!((z(down, -v) + h).abs() < 1e-15 && down > 0.0);
        let up = time_up_through(h, v, g).unwrap();
        assert!((z(up, v) - h).abs() < 1e-15);
        assert!(time_up_through(1.0, v, g).is_none());
        assert!(time_up_through(h, -v, g).is_none());
        // No gravity: straight lines.
        assert!((time_down_through(h, -v, 0.0) - h / v).abs() < 1e-18);
        assert!(time_down_through(h, v, 0.0).is_infinite());
        assert!((time_up_through(h, v, 0.0).unwrap() - h / v).abs() < 1e-18);
    }
}
