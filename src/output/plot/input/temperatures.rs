//! The horizontal and vertical temperatures T_x, T_z of `fields.csv` summed over the columns per
//! (phase, layer), and what Fig. 4 draws of them: count-weighted means over the whole bed and
//! over the bottom, middle and top third of its disks at each phase.

use crate::math::Vec2;

/// Per phase and layer (all columns): Σ count and Σ count · (T_x, T_z).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AxisTemperatures {
    /// Phase in units of π, per phase.
    pub phase_pi: Vec<f64>,
    /// Per phase, per layer from the plate up: (Σ count, Σ count · (T_x, T_z)) in m²/s².
    sums: Vec<Vec<(f64, Vec2)>>,
}

/// Thirds of a phase's disks counted from the plate up.
pub const BANDS: usize = 3;

impl AxisTemperatures {
    /// Room for `phases` phases, none seen yet.
    pub fn new(phases: usize) -> AxisTemperatures {
        AxisTemperatures { phase_pi: vec![0.0; phases], sums: vec![Vec::new(); phases] }
    }

    /// Adds a cell of `count` disks per frame with temperatures `axes` = (T_x, T_z).
    pub fn add(&mut self, phase: usize, phase_pi: f64, layer: usize, count: f64, axes: Vec2) {
        self.phase_pi[phase] = phase_pi;
        let layers = &mut self.sums[phase];
        if layers.len() <= layer {
            layers.resize(layer + 1, (0.0, Vec2::zeros()));
        }
        layers[layer].0 += count;
        layers[layer].1 += count * axes;
    }

    /// The number of phases.
    pub fn phases(&self) -> usize {
        self.sums.len()
    }

    /// The count-weighted (T_x, T_z) of all disks at `phase` (None without disks).
    pub fn bed(&self, phase: usize) -> Option<Vec2> {
        let (weight, sum) = self.sums[phase].iter().fold((0.0, Vec2::zeros()), |(w, s), &(c, t)| (w + c, s + t));
        (weight > 0.0).then(|| sum / weight)
    }

    /// The count-weighted (T_x, T_z) of the bottom, middle and top third of the disks at
    /// `phase`: a layer belongs to the third that holds the middle of its count, counted from
    /// the plate up (None for a third without a layer).
    pub fn bands(&self, phase: usize) -> [Option<Vec2>; BANDS] {
        let layers = &self.sums[phase];
        let total: f64 = layers.iter().map(|l| l.0).sum();
        let mut bands = [(0.0, Vec2::zeros()); BANDS];
        let mut below = 0.0;
        for &(count, sum) in layers.iter().filter(|l| l.0 > 0.0) {
            let band = ((BANDS as f64 * (below + 0.5 * count) / total) as usize).min(BANDS - 1);
            bands[band].0 += count;
            bands[band].1 += sum;
            below += count;
        }
        bands.map(|(weight, sum)| (weight > 0.0).then(|| sum / weight))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn means_and_thirds_by_hand() {
        let mut t = AxisTemperatures::new(2);
        // Phase 1: layer 0 holds 2 disks (T_x, T_z) = (1, 4) in one column and 1 disk (4, 1) in
        // another; layer 1 is empty; layers 2 and 3 hold 3 disks each at (2, 2) and (6, 0).
        t.add(1, 0.5, 0, 2.0, Vec2::new(1.0, 4.0));
        t.add(1, 0.5, 0, 1.0, Vec2::new(4.0, 1.0));
        t.add(1, 0.5, 1, 0.0, Vec2::new(9.0, 9.0));
        t.add(1, 0.5, 2, 3.0, Vec2::new(2.0, 2.0));
        t.add(1, 0.5, 3, 3.0, Vec2::new(6.0, 0.0));
        assert_eq!(t.phases(), 2);
        assert_eq!(t.phase_pi[1], 0.5);
        // Σ count = 9; Σ count · T = (2 + 4 + 6 + 18, 8 + 1 + 6 + 0) = (30, 15).
        assert_eq!(t.bed(1), Some(Vec2::new(30.0 / 9.0, 15.0 / 9.0)));
        assert_eq!(t.bed(0), None);
        // Middles of the layers at 1.5, 4.5, 7.5 of 9 disks: thirds 0, 1 and 2.
        assert_eq!(t.bands(1), [Some(Vec2::new(2.0, 3.0)), Some(Vec2::new(2.0, 2.0)), Some(Vec2::new(6.0, 0.0))]);
        assert_eq!(t.bands(0), [None, None, None]);
    }
}
