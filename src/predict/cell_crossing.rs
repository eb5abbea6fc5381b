//! Time until a disk's centre leaves its cell: linear horizontally, a quadratic vertically.

use super::quadratic::{time_down_through, time_up_through};
use crate::math::Real;

/// Which face of its cell a disk's centre crosses next.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Face {
    /// x decreases through the left face.
    Left,
    /// x increases through the right face.
    Right,
    /// z decreases through the bottom face.
    Bottom,
    /// z increases through the top face.
    Top,
}

/// Time until the centre (x, z) with velocity (vx, vz) under gravity `g` leaves the cell
/// [left, right] × [bottom, top], and through which face. Positions on a face count as inside,
/// so a disk that has just crossed does not cross back at once.
#[inline]
pub fn time_to_exit(
    x: Real,
    z: Real,
    vx: Real,
    vz: Real,
    g: Real,
    (left, right): (Real, Real),
    (bottom, top): (Real, Real),
) -> (Real, Face) {
    let horizontal = if vx > 0.0 {
        (((right - x) / vx).max(0.0), Face::Right)
    } else if vx < 0.0 {
        (((left - x) / vx).max(0.0), Face::Left)
    } else {
        (Real::INFINITY, Face::Right)
    };
    let vertical = match time_up_through((top - z).max(0.0), vz, g) {
        Some(up) => (up, Face::Top),
        None => (time_down_through(z - bottom, vz, g), Face::Bottom),
    };
    if vertical.0 < horizontal.0 { vertical } else { horizontal }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exits_through_the_right_faces() {
        let cell = ((0.0, 1.0), (0.0, 1.0));
        assert_eq!(time_to_exit(0.5, 0.5, 1.0, 0.0, 0.0, cell.0, cell.1), (0.5, Face::Right));
        assert_eq!(time_to_exit(0.5, 0.5, -1.0, 0.0, 0.0, cell.0, cell.1), (0.5, Face::Left));
        // Thrown up but not high enough: falls out of the bottom.
        let (t, face) = time_to_exit(0.5, 0.5, 0.0, 1.0, 10.0, cell.0, cell.1);
        assert_eq!(face, Face::Bottom);
        let z = 0.5 + t - 5.0 * t * t;
        assert!(z.abs() < 1e-14);
        // Just entered from below (on the bottom face, moving up): leaves through the top.
        assert_eq!(time_to_exit(0.5, 0.0, 0.0, 1.0, 0.0, cell.0, cell.1).1, Face::Top);
        // Just entered from above on the top face moving down: not the top again.
        let (t, face) = time_to_exit(0.5, 1.0, 0.0, -1.0, 0.0, cell.0, cell.1);
        assert_eq!((t, face), (1.0, Face::Bottom));
    }
}
