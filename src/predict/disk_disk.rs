//! Time until two disks touch. Their relative motion is linear even under gravity.

use crate::math::{Real, Vec2};

/// Time until |dr + dv τ| = `sigma`, for separation `dr` = r2 − r1 and relative velocity
/// `dv` = v2 − v1, or None if they never touch.
///
/// Stable detection (Bannerman et al. 2014): disks overlapping by round-off and approaching
/// collide now (τ = 0); receding pairs never collide, however they overlap.
#[inline]
pub fn time_to_contact(dr: Vec2, dv: Vec2, sigma: Real) -> Option<Real> {
    let b = dr.dot(&dv);
    if b >= 0.0 {
        return None;
    }
    let c = dr.norm_squared() - sigma * sigma;
    if c <= 0.0 {
        return Some(0.0);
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
}
