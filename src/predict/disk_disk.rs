//! Time until two disks touch. Their relative motion is linear even under gravity.

use crate::math::{Real, Vec2};

/// Time until |dr + dv τ| = `sigma`, for separation `dr` = r2 − r1 and relative velocity
/// `dv` = v2 − v1, or None if they never touch.
///
/// Stable detection (Bannerman et al. 2014): disks overlapping by round-off and approaching
/// collide now (τ = 0); receding pairs never collide, however they overlap.
#[inline]
pub fn time_to_contact(dr: Vec2, dv: Vec2, sigma: Real) -> Option<Real> {
    time_to_contact_within(dr, dv, sigma, Real::INFINITY)
}

/// [`time_to_contact`], but None also when the contact is certainly later than `horizon`: a
/// bound checked before the square root and the division, so that a scan for the earliest
/// contact skips them for partners that cannot be it. The bound, τ ≥ c / (2|b|) (the root is
/// c / (√disc − b) with √disc ≤ |b|), is only trusted with a margin of 1e-9, far above its
/// round-off: whenever it answers None, the contact's computed time exceeds `horizon`, so a
/// scan that keeps strictly earlier contacts finds the same one with or without it.
#[inline]
pub fn time_to_contact_within(dr: Vec2, dv: Vec2, sigma: Real, horizon: Real) -> Option<Real> {
    let b = dr.dot(&dv);
    if b >= 0.0 {
        return None;
    }
    let c = dr.norm_squared() - sigma * sigma;
    if c <= 0.0 {
        return Some(0.0);
    }
    if c > -2.0 * b * horizon * (1.0 + 1e-9) {
        return None;
    }
    let a = dv.norm_squared();
    let disc = b * b - a * c;
    if disc < 0.0 {
        return None;
    }
    Some(c / (disc.sqrt() - b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn head_on_and_miss_and_overlap() {
        let t = time_to_contact(Vec2::new(3.0, 0.0), Vec2::new(-1.0, 0.0), 1.0).unwrap();
        assert!((t - 2.0).abs() < 1e-15);
        assert!(time_to_contact(Vec2::new(3.0, 0.0), Vec2::new(1.0, 0.0), 1.0).is_none());
        assert!(time_to_contact(Vec2::new(3.0, 1.5), Vec2::new(-1.0, 0.0), 1.0).is_none());
        let grazing = time_to_contact(Vec2::new(3.0, 1.0 - 1e-9), Vec2::new(-1.0, 0.0), 1.0);
        assert!(grazing.is_some());
        assert_eq!(time_to_contact(Vec2::new(0.999, 0.0), Vec2::new(-1.0, 0.0), 1.0), Some(0.0));
        assert_eq!(time_to_contact(Vec2::new(0.999, 0.0), Vec2::new(1.0, 0.0), 1.0), None);
    }

    /// The horizon only removes contacts later than itself: over random approaching pairs,
    /// every contact the bound drops is later than the horizon, and every one it keeps is the
    /// unbounded one, bit for bit.
    #[test]
    fn the_horizon_drops_only_later_contacts() {
        let mut x: u64 = 99;
        let mut uniform = || {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (x >> 11) as Real / (1u64 << 53) as Real
        };
        let (mut dropped, mut kept) = (0, 0);
        for _ in 0..200_000 {
            let dr = Vec2::new(4.0 * uniform() - 2.0, 4.0 * uniform() - 2.0);
            let dv = Vec2::new(2.0 * uniform() - 1.0, 2.0 * uniform() - 1.0);
            let horizon = 3.0 * uniform();
            let full = time_to_contact(dr, dv, 1.0);
            match time_to_contact_within(dr, dv, 1.0, horizon) {
                None => {
                    assert!(full.is_none_or(|tau| tau > horizon), "{dr:?} {dv:?} {horizon}: {full:?}");
                    dropped += u32::from(full.is_some());
                }
                some => {
                    assert_eq!(some.map(Real::to_bits), full.map(Real::to_bits));
                    kept += 1;
                }
            }
        }
        assert!(dropped > 1000 && kept > 1000, "dropped {dropped}, kept {kept}");
    }
}
