//! What the disks' colours show, and the colour range fixed over a whole movie.
//!
//! The range is robust: for each frame drawn, the 99th percentile of the shown magnitude (|v|,
//! or |ω| for spin) over its disks; the movie's range is the largest of these, so a few disks
//! shot off the plate do not wash out the rest, and a colour means the same in every frame
//! (values beyond the range get the end colour).

use crate::trajectory::read::TrajectoryFrame;
use plotters::style::RGBColor;

/// What the disks' colour shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ColorBy {
    /// The speed |v| in the lab frame (sequential map from 0).
    Speed,
    /// The spin ω about z (diverging map, symmetric about 0).
    Spin,
}

impl ColorBy {
    /// The shown value of disk `i` of `frame`.
    fn value(self, frame: &TrajectoryFrame, i: usize) -> f64 {
        match self {
            ColorBy::Speed => frame.velocities[i].norm(),
            ColorBy::Spin => frame.spins[i],
        }
    }

    /// The legend's label.
    pub fn label(self) -> &'static str {
        match self {
            ColorBy::Speed => "|v| (m/s)",
            ColorBy::Spin => "ω (rad/s)",
        }
    }
}

/// The percentile of the magnitudes that bounds each frame's range.
pub const PERCENTILE: f64 = 0.99;

/// The colours of a scale: disks get the nearest, so that a movie's palette holds them all
/// (odd, so that a diverging map has its middle).
pub const LEVELS: usize = 201;

/// The range used when every value is 0 (a layer at rest).
const FALLBACK_MAX: f64 = 1.0;

/// Finds the movie's colour range from the frames it draws.
#[derive(Debug, Clone)]
pub struct RangeScan {
    by: ColorBy,
    max: f64,
    magnitudes: Vec<f64>,
}

impl RangeScan {
    /// A scan for colours by `by`.
    pub fn new(by: ColorBy) -> RangeScan {
        RangeScan { by, max: 0.0, magnitudes: Vec::new() }
    }

    /// Takes `frame`'s 99th percentile of the magnitudes into the range.
    pub fn add(&mut self, frame: &TrajectoryFrame) {
        self.magnitudes.clear();
        self.magnitudes.extend((0..frame.positions.len()).map(|i| self.by.value(frame, i).abs()));
        if let Some(p) = percentile(&mut self.magnitudes, PERCENTILE) {
            self.max = self.max.max(p);
        }
    }

    /// The colour scale over the frames added.
    pub fn scale(&self) -> ColorScale {
        let max = if self.max > 0.0 { self.max } else { FALLBACK_MAX };
        ColorScale { by: self.by, max }
    }
}

/// The `q` quantile of `values` (reordered), linear between the ranks around q (n − 1);
/// None for none.
pub fn percentile(values: &mut [f64], q: f64) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let at = (values.len() - 1) as f64 * q;
    let (_, &mut lo, above) = values.select_nth_unstable_by(at.floor() as usize, f64::total_cmp);
    let hi = above.iter().copied().min_by(f64::total_cmp).unwrap_or(lo);
    Some(lo + (at - at.floor()) * (hi - lo))
}

/// A colour map over a fixed range: speed over [0, max], spin over [−max, max].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColorScale {
    /// What is shown.
    pub by: ColorBy,
    /// The end of the range.
    pub max: f64,
}

/// Viridis, sampled at five stops.
const SEQUENTIAL: [(f64, f64, f64); 5] =
    [(68.0, 1.0, 84.0), (59.0, 82.0, 139.0), (33.0, 145.0, 140.0), (94.0, 201.0, 98.0), (253.0, 231.0, 37.0)];

/// Blue, light grey (visible on white), red.
const DIVERGING: [(f64, f64, f64); 3] = [(33.0, 102.0, 172.0), (210.0, 210.0, 210.0), (178.0, 24.0, 43.0)];

/// The colour at `t` in [0, 1] (clamped) along the stops.
fn along(stops: &[(f64, f64, f64)], t: f64) -> RGBColor {
    let s = t.clamp(0.0, 1.0) * (stops.len() - 1) as f64;
    let k = (s.floor() as usize).min(stops.len() - 2);
    let (a, b, f) = (stops[k], stops[k + 1], s - k as f64);
    let c = |x: f64, y: f64| (x + (y - x) * f).round() as u8;
    RGBColor(c(a.0, b.0), c(a.1, b.1), c(a.2, b.2))
}

impl ColorScale {
    /// The lowest and highest values of the range.
    pub fn range(&self) -> (f64, f64) {
        match self.by {
            ColorBy::Speed => (0.0, self.max),
            ColorBy::Spin => (-self.max, self.max),
        }
    }

    /// The colour of `value`: the nearest of the scale's [`LEVELS`] levels (NaN gets the low end).
    pub fn color(&self, value: f64) -> RGBColor {
        let (lo, hi) = self.range();
        let t = ((value - lo) / (hi - lo)).clamp(0.0, 1.0);
        self.level((t * (LEVELS - 1) as f64).round() as usize)
    }

    /// Level `k` of [`LEVELS`], from the low end.
    fn level(&self, k: usize) -> RGBColor {
        let t = k as f64 / (LEVELS - 1) as f64;
        match self.by {
            ColorBy::Speed => along(&SEQUENTIAL, t),
            ColorBy::Spin => along(&DIVERGING, t),
        }
    }

    /// Every colour the scale gives, low to high.
    pub fn levels(&self) -> impl Iterator<Item = RGBColor> + '_ {
        (0..LEVELS).map(|k| self.level(k))
    }

    /// The colour of disk `i` of `frame`.
    pub fn disk(&self, frame: &TrajectoryFrame, i: usize) -> RGBColor {
        self.color(self.by.value(frame, i))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec2;

    fn frame(speeds: &[f64], spins: &[f64]) -> TrajectoryFrame {
        TrajectoryFrame {
            positions: vec![Vec2::zeros(); speeds.len()],
            velocities: speeds.iter().map(|&s| Vec2::new(0.6 * s, -0.8 * s)).collect(),
            spins: spins.to_vec(),
            ..TrajectoryFrame::default()
        }
    }

    #[test]
    fn percentile_ranks() {
        assert_eq!(percentile(&mut [], 0.99), None);
        assert_eq!(percentile(&mut [3.0], 0.99), Some(3.0));
        let mut v: Vec<f64> = (0..=100).rev().map(f64::from).collect();
        assert_eq!(percentile(&mut v, 0.99), Some(99.0));
        assert_eq!(percentile(&mut v, 0.5), Some(50.0));
        assert!((percentile(&mut [1.0, 0.0], 0.99).unwrap() - 0.99).abs() < 1e-15);
    }

    #[test]
    fn an_outlier_does_not_set_the_range() {
        let mut speeds = vec![0.1; 199];
        speeds.push(50.0);
        let mut scan = RangeScan::new(ColorBy::Speed);
        scan.add(&frame(&speeds, &[0.0; 200]));
        scan.add(&frame(&[0.2, 0.3], &[0.0; 2]));
        let scale = scan.scale();
        assert!((scale.max - 0.299).abs() < 1e-12, "{}", scale.max);
        assert_eq!(scale.range(), (0.0, scale.max));
        assert_eq!(scale.color(0.0), RGBColor(68, 1, 84));
        assert_eq!(scale.color(50.0), RGBColor(253, 231, 37));
        assert_eq!(scale.color(f64::NAN), RGBColor(68, 1, 84));
        assert_eq!(scale.levels().count(), LEVELS);
        assert!(scale.levels().any(|c| c == scale.color(0.123)));
    }

    #[test]
    fn spin_is_symmetric() {
        let mut scan = RangeScan::new(ColorBy::Spin);
        scan.add(&frame(&[0.0; 3], &[-8.0, 2.0, 4.0]));
        let scale = scan.scale();
        assert!((scale.max - 7.92).abs() < 1e-12, "{}", scale.max);
        assert_eq!(scale.range(), (-scale.max, scale.max));
        assert_eq!(scale.color(0.0), RGBColor(210, 210, 210));
        assert_eq!(scale.color(-9.0), RGBColor(33, 102, 172));
        assert_eq!(scale.color(8.0), RGBColor(178, 24, 43));
    }

    #[test]
    fn a_layer_at_rest_gets_a_unit_range() {
        let mut scan = RangeScan::new(ColorBy::Speed);
        scan.add(&frame(&[0.0; 4], &[0.0; 4]));
        scan.add(&frame(&[], &[]));
        assert_eq!(scan.scale().max, 1.0);
    }
}
