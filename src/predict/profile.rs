//! Geometry of the structured bottom: a square-wave profile on the plate, moving rigidly with it
//! (MODEL.md, section 3.2 of the paper). Heights are measured from the plate's surface z_p(t), x
//! from the left wall, everything in metres.
//!
//! The profile is cut into features, each met by a disk in one way only:
//! * flat stretches (bump tops at the bump height, gap floors at 0), met from above by the
//!   disk's lowest point while its centre is over the stretch;
//! * faces, the vertical steps x = c, met sideways while the disk's centre is between the
//!   floor and the top (0 ≤ ζ ≤ height);
//! * corners, the convex points (c, height) on top of each face, met from above and outside.
//!
//! If a disk does not overlap the profile, its first contact with it is the earliest of the
//! first contacts with these features, each searched only where it is valid (a stretch over its
//! x-range, a face over its z-range); a corner's first root outside its quadrant can only come
//! after a contact with a neighbouring top or face, so it is never the earliest.

use crate::math::Real;

/// The square wave, in metres: bumps `bump` wide and `height` high, one every `period`, the
/// left edge of one at `offset` (modulo the period).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SquareWave {
    /// Period (bump + gap).
    pub period: Real,
    /// Width of a bump.
    pub bump: Real,
    /// Height of a bump above the plate.
    pub height: Real,
    /// x of a bump's left edge, modulo the period.
    pub offset: Real,
}

/// One piece of the profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Feature {
    /// A flat stretch [left, right] at `level` above the plate: a gap floor (0) or a top.
    Stretch {
        /// Left end.
        left: Real,
        /// Right end.
        right: Real,
        /// Height above the plate.
        level: Real,
    },
    /// Face number `index`: the vertical step at `x`; `bump_on_right` when the bump is on its
    /// right (a disk meets it from the left, moving right).
    Face {
        /// Index in [`Profile::faces`].
        index: u32,
        /// Position of the step.
        x: Real,
        /// Whether the bump lies at x > `x`.
        bump_on_right: bool,
    },
    /// The convex corner on top of face `index`, at (`x`, height).
    Corner {
        /// Index in [`Profile::faces`].
        index: u32,
        /// Position of the corner.
        x: Real,
    },
}

/// The profile across a container of width `width` (bumps cut off by the side walls).
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// The square wave.
    pub shape: SquareWave,
    /// Width of the container.
    pub width: Real,
    /// The steps strictly inside (0, width), left to right: x and whether the bump is on the right.
    pub faces: Vec<(Real, bool)>,
    /// Flat stretches from wall to wall, left to right: (left, right, level).
    pub stretches: Vec<(Real, Real, Real)>,
}

impl Profile {
    /// The profile of `shape` between side walls `width` apart.
    pub fn new(shape: SquareWave, width: Real) -> Profile {
        let SquareWave { period, bump, offset, .. } = shape;
        let margin = 1e-12 * width;
        let mut faces = Vec::new();
        let first = ((-offset) / period).floor() as i64 - 1;
        let last = ((width - offset) / period).ceil() as i64 + 1;
        for k in first..=last {
            let left = offset + k as Real * period;
            for (x, bump_on_right) in [(left, true), (left + bump, false)] {
                if x > margin && x < width - margin {
                    faces.push((x, bump_on_right));
                }
            }
        }
        let mut edges = vec![0.0];
        edges.extend(faces.iter().map(|f| f.0));
        edges.push(width);
        let stretches = edges
            .windows(2)
            .map(|w| {
                let level = if shape.in_bump(0.5 * (w[0] + w[1])) { shape.height } else { 0.0 };
                (w[0], w[1], level)
            })
            .collect();
        Profile { shape, width, faces, stretches }
    }

    /// The features a disk of radius `r` whose centre stays in [lo, hi] can touch: the
    /// stretches overlapping [lo, hi] and the faces and corners within r of it.
    pub fn features_in(&self, lo: Real, hi: Real, r: Real) -> impl Iterator<Item = Feature> + '_ {
        let first_stretch = self.stretches.partition_point(|s| s.1 < lo);
        let stretches = self.stretches[first_stretch..]
            .iter()
            .take_while(move |s| s.0 <= hi)
            .map(|s| Feature::Stretch { left: s.0, right: s.1, level: s.2 });
        let first_face = self.faces.partition_point(|f| f.0 < lo - r);
        let faces = self.faces.iter().enumerate().skip(first_face).take_while(move |(_, f)| f.0 <= hi + r).flat_map(
            |(k, f)| {
                [
                    Feature::Face { index: k as u32, x: f.0, bump_on_right: f.1 },
                    Feature::Corner { index: k as u32, x: f.0 },
                ]
            },
        );
        stretches.chain(faces)
    }

    /// The stretch under a centre at `x`: (left, right, level).
    pub fn stretch_at(&self, x: Real) -> (Real, Real, Real) {
        let k = self.stretches.partition_point(|s| s.1 < x).min(self.stretches.len() - 1);
        self.stretches[k]
    }

    /// How deep a disk of radius `r` with centre at `x`, `zeta` above the plate reaches into the
    /// profile (the plate included); ≤ 0 if it does not touch it.
    pub fn overlap(&self, x: Real, zeta: Real, r: Real) -> Real {
        let h = self.shape.height;
        let mut depth = r - zeta;
        let start = self.stretches.partition_point(|s| s.1 < x - r);
        for &(left, right, level) in &self.stretches[start..] {
            if left > x + r {
                break;
            }
            if level == 0.0 {
                continue;
            }
            let dx = (left - x).max(x - right).max(0.0);
            let dz = (zeta - h).max(0.0);
            let inside = if dx == 0.0 && dz == 0.0 { r + (h - zeta).min(x - left).min(right - x) } else { Real::MIN };
            depth = depth.max(inside).max(r - dx.hypot(dz));
        }
        depth
    }
}

impl SquareWave {
    /// Whether `x` lies inside a bump (edges excluded).
    pub fn in_bump(&self, x: Real) -> bool {
        let u = (x - self.offset).rem_euclid(self.period);
        u > 0.0 && u < self.bump
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> Profile {
        Profile::new(SquareWave { period: 20.0, bump: 10.0, height: 8.0, offset: 0.0 }, 200.0)
    }

    #[test]
    fn paper_profile_has_ten_bumps() {
        let p = paper();
        // A bump at the left wall: its left edge is the wall; 19 steps inside the box.
        assert_eq!(p.faces.len(), 19);
        assert_eq!(p.faces[0], (10.0, false));
        assert_eq!(p.faces[1], (20.0, true));
        assert_eq!(p.stretches.len(), 20);
        assert_eq!(p.stretches[0], (0.0, 10.0, 8.0));
        assert_eq!(p.stretches[19], (190.0, 200.0, 0.0));
        let shifted = Profile::new(SquareWave { offset: 5.0, ..p.shape }, 200.0);
        assert_eq!(shifted.faces.len(), 20);
        assert_eq!(shifted.stretches[0], (0.0, 5.0, 0.0));
    }

    #[test]
    fn overlap_depths() {
        let p = paper();
        let r = 0.5;
        assert_eq!(p.overlap(15.0, 0.5, r), 0.0); // on a gap floor
        assert_eq!(p.overlap(5.0, 8.5, r), 0.0); // on a top
        assert!((p.overlap(10.5, 4.0, r) - 0.0).abs() < 1e-15); // touching a face
        assert!((p.overlap(10.25, 4.0, r) - 0.25).abs() < 1e-15); // into a face
        let c = 0.5 / 2f64.sqrt();
        assert!(p.overlap(10.0 + c, 8.0 + c, r).abs() < 1e-15); // touching a corner
        assert!(p.overlap(10.3, 8.3, r) > 0.0 && p.overlap(10.3, 8.3, r) < 0.5);
        assert!(p.overlap(5.0, 4.0, r) > r); // inside a bump
        assert!(p.overlap(15.0, 2.0, r) < 0.0);
    }

    #[test]
    fn features_near_a_column() {
        let p = paper();
        let f: Vec<Feature> = p.features_in(19.0, 20.0, 0.5).collect();
        assert!(f.contains(&Feature::Stretch { left: 10.0, right: 20.0, level: 0.0 }));
        assert!(f.contains(&Feature::Stretch { left: 20.0, right: 30.0, level: 8.0 }));
        assert!(f.contains(&Feature::Face { index: 1, x: 20.0, bump_on_right: true }));
        assert!(f.contains(&Feature::Corner { index: 1, x: 20.0 }));
        assert_eq!(f.len(), 4);
        assert_eq!(p.features_in(13.0, 14.0, 0.5).count(), 1);
        assert_eq!(p.stretch_at(25.0), (20.0, 30.0, 8.0));
    }
}
