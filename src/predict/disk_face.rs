//! The structured bottom's straight pieces: when a disk's centre is over a flat stretch (a
//! bump's top or a gap floor, searched there like the plate), and when it touches a vertical
//! face, which exists only between the floor and the top, both moving with the plate.

use super::disk_line::time_to_vertical_wall;
use super::disk_plate::OscillatingSurface;
use crate::math::{Real, Vec2};

/// The times [τ1, τ2] ⊂ [0, horizon], τ1 < τ2, during which a centre at `x` moving with `vx` lies over the
/// stretch [left, right] (ends included), or None if it never does within the horizon.
///
/// A stretch is searched like the plate but only over this window: a disk that does not overlap
/// the profile enters the window above the stretch (or it would have met a face or a corner
/// first), so the window's first approaching root is its first contact with the stretch.
#[inline]
pub fn time_over_stretch(x: Real, vx: Real, left: Real, right: Real, horizon: Real) -> Option<(Real, Real)> {
    let (start, end) = if vx > 0.0 {
        ((left - x) / vx, (right - x) / vx)
    } else if vx < 0.0 {
        ((right - x) / vx, (left - x) / vx)
    } else if (left..=right).contains(&x) {
        (0.0, Real::INFINITY)
    } else {
        return None;
    };
    let (start, end) = (start.max(0.0), end.min(horizon));
    (start < end).then_some((start, end))
}

/// A vertical face of the profile: the step at `x`, from the floor (the surface) up to `height`
/// above it, met from the left when `from_left` (the bump is on its right).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceSpan {
    /// Position of the step, in m.
    pub x: Real,
    /// Height of the face above the floor, in m.
    pub height: Real,
    /// Whether a disk meets it from the left.
    pub from_left: bool,
}

/// Time until a free disk (centre `position`, velocity `velocity`, gravity `g`, radius
/// `radius`) touches the face, whose floor is `floor` (the plate), or None if it moves away
/// or passes above or below it.
///
/// The face is the line x = `face.x`, so the contact time is linear in x (the disk's rim reaches
/// the line); it is a contact with the face only if the centre is then between the floor and
/// the top (0 ≤ ζ ≤ height, ζ its height above the floor). A disk passing above the top meets
/// the corner instead (`disk_corner`). The centre must be on the face's side of the line now.
/// Overlapping by round-off and approaching gives 0.
#[inline]
pub fn time_to_face(
    position: Vec2,
    velocity: Vec2,
    g: Real,
    face: FaceSpan,
    floor: &OscillatingSurface,
    radius: Real,
) -> Option<Real> {
    let on_side = if face.from_left { position.x < face.x } else { position.x > face.x };
    if !on_side {
        return None;
    }
    let tau = time_to_vertical_wall(position.x, velocity.x, radius, face.x, !face.from_left)?;
    let z = position.y + (velocity.y - 0.5 * g * tau) * tau;
    let zeta = z - (floor.level + floor.amplitude * (floor.omega * tau + floor.phase).sin());
    (0.0..=face.height).contains(&zeta).then_some(tau)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stretch_windows() {
        assert_eq!(time_over_stretch(0.0, 1.0, 1.0, 3.0, 10.0), Some((1.0, 3.0)));
        assert_eq!(time_over_stretch(4.0, -1.0, 1.0, 3.0, 10.0), Some((1.0, 3.0)));
        assert_eq!(time_over_stretch(2.0, 1.0, 1.0, 3.0, 10.0), Some((0.0, 1.0)));
        assert_eq!(time_over_stretch(2.0, 0.0, 1.0, 3.0, 10.0), Some((0.0, 10.0)));
        assert_eq!(time_over_stretch(0.0, 0.0, 1.0, 3.0, 10.0), None);
        assert_eq!(time_over_stretch(0.0, 1.0, 1.0, 3.0, 0.5), None);
        assert_eq!(time_over_stretch(4.0, 1.0, 1.0, 3.0, 10.0), None);
    }

    #[test]
    fn face_hit_or_passed_over() {
        let floor = OscillatingSurface { level: 0.0, amplitude: 0.0, omega: 0.0, phase: 0.0 };
        let face = FaceSpan { x: 1.0, height: 1.0, from_left: true };
        // Level flight at half the face's height: hits it when the rim reaches x = 1.
        let t = time_to_face(Vec2::new(0.0, 0.5), Vec2::new(1.0, 0.0), 0.0, face, &floor, 0.25).unwrap();
        assert!((t - 0.75).abs() < 1e-15);
        // Above the top: passes over (the corner's business).
        assert_eq!(time_to_face(Vec2::new(0.0, 1.5), Vec2::new(1.0, 0.0), 0.0, face, &floor, 0.25), None);
        // Moving away, or on the other side.
        assert_eq!(time_to_face(Vec2::new(0.0, 0.5), Vec2::new(-1.0, 0.0), 0.0, face, &floor, 0.25), None);
        assert_eq!(time_to_face(Vec2::new(2.0, 0.5), Vec2::new(-1.0, 0.0), 0.0, face, &floor, 0.25), None);
        let right = FaceSpan { from_left: false, ..face };
        let t = time_to_face(Vec2::new(2.0, 0.5), Vec2::new(-1.0, 0.0), 0.0, right, &floor, 0.25).unwrap();
        assert!((t - 0.75).abs() < 1e-15);
    }
}
