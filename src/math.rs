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
