//! Numeric types shared by every module.
//!
//! Internal units are SI throughout (metres, seconds, kilograms, radians); scene files give lengths
//! in disk diameters where their field names say `_d`, and `scene` converts them once.

/// The floating-point type of every physical quantity.
pub type Real = f64;

/// A 2D vector: `x` horizontal, `y` vertical (the paper's z), up positive.
pub type Vec2 = nalgebra::Vector2<Real>;

/// The vector rotated by +90°: the tangent `t = (−n_y, n_x)` of MODEL.md for a normal `n`.
#[inline]
pub fn perp(n: Vec2) -> Vec2 {
    Vec2::new(-n.y, n.x)
}

/// Starts loading `record` into the cache: a hint, with no effect on results (the engine asks
/// for the records of a scan before reading any, so that their cache misses overlap).
#[inline(always)]
pub fn prefetch<T>(record: &T) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        // SAFETY: SSE is part of x86_64; a prefetch never faults, whatever the address.
        unsafe { _mm_prefetch::<_MM_HINT_T0>((record as *const T).cast()) };
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = record;
}
