//! The surface height profile and the wavelength at the peak of its power spectrum.
//!
//! Surface height of a column (2d wide in the paper's grid) in one frame: the height above the
//! plate surface of the disk centre at the [`SURFACE_QUANTILE`] quantile of the column's centre
//! heights (rank ⌈0.9 n⌉ of n, so the few highest, saltating disks do not count); 0 for an empty
//! column. Only full-width columns are used. Each frame's profile, less its mean, is multiplied by a Hann window
//! (suppressing leakage from the finite box), zero-padded to [`PADDING`] times its length and
//! Fourier transformed; the power spectra are averaged over frames.

use super::grid::Grid;
use super::peak::parabolic_offset;
use crate::math::Vec2;
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use std::f64::consts::PI;
use std::sync::Arc;

/// Quantile of a column's centre heights taken as its surface height.
pub const SURFACE_QUANTILE: f64 = 0.9;

/// Zero padding factor of the profile (at least; the length is rounded up to a power of 2).
pub const PADDING: usize = 16;

/// A spectral peak counts only if it is at least this many times the band's median power.
pub const PEAK_OVER_MEDIAN: f64 = 4.0;

/// Accumulates the power spectrum of the surface height profile.
pub struct SurfaceSpectrum {
    columns: usize,
    column_width_d: f64,
    width_d: f64,
    window: Vec<f64>,
    fft: Arc<dyn Fft<f64>>,
    buffer: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
    power: Vec<f64>,
    frames: u64,
    counts: Vec<usize>,
    heights: Vec<f64>,
    profile: Vec<f64>,
}

impl SurfaceSpectrum {
    /// The accumulated power spectrum and its frame count, exactly.
    pub fn save(&self) -> (Vec<f64>, u64) {
        (self.power.clone(), self.frames)
    }

    /// Puts back a spectrum saved from one of the same size.
    pub fn restore(&mut self, (power, frames): (Vec<f64>, u64)) -> Result<(), String> {
        super::replace(&mut self.power, power, "surface.power")?;
        self.frames = frames;
        Ok(())
    }

    /// For the full columns of `grid`.
    pub fn new(grid: &Grid) -> SurfaceSpectrum {
        let columns = grid.full_columns();
        let size = (PADDING * columns).next_power_of_two();
        let fft = FftPlanner::new().plan_fft_forward(size);
        let window = (0..columns).map(|i| (PI * (i as f64 + 0.5) / columns as f64).sin().powi(2)).collect();
        SurfaceSpectrum {
            columns,
            column_width_d: grid.cell_size().width_d,
            width_d: grid.width_d(),
            window,
            scratch: vec![Complex::default(); fft.get_inplace_scratch_len()],
            fft,
            buffer: vec![Complex::default(); size],
            power: vec![0.0; size],
            frames: 0,
            counts: vec![0; columns + 1],
            heights: Vec::new(),
            profile: vec![0.0; columns],
        }
    }

    /// Surface height (m above the plate surface) of every full column in one frame.
    pub fn profile(&mut self, grid: &Grid, positions: &[Vec2], plate_height: f64) -> &[f64] {
        // Counting sort of the heights by column, then one selection per column: O(N).
        self.counts.fill(0);
        let inside = |p: &Vec2| Some(grid.column(p.x)).filter(|&i| i < self.columns);
        for i in positions.iter().filter_map(inside) {
            self.counts[i + 1] += 1;
        }
        for i in 0..self.columns {
            self.counts[i + 1] += self.counts[i];
        }
        self.heights.resize(positions.len(), 0.0);
        let mut next = self.counts.clone();
        for p in positions {
            if let Some(i) = inside(p) {
                self.heights[next[i]] = p.y - plate_height;
                next[i] += 1;
            }
        }
        for i in 0..self.columns {
            let column = &mut self.heights[self.counts[i]..self.counts[i + 1]];
            self.profile[i] = if column.is_empty() {
                0.0
            } else {
                let rank = ((SURFACE_QUANTILE * column.len() as f64).ceil() as usize).clamp(1, column.len()) - 1;
                *column.select_nth_unstable_by(rank, f64::total_cmp).1
            };
        }
        &self.profile
    }

    /// The profile of the last frame added (m above the plate surface, full columns).
    pub fn last_profile(&self) -> &[f64] {
        &self.profile
    }

    /// Adds one frame's profile to the averaged power spectrum.
    pub fn add_frame(&mut self, grid: &Grid, positions: &[Vec2], plate_height: f64) {
        self.profile(grid, positions, plate_height);
        let total: f64 = self.window.iter().sum();
        let mean = self.profile.iter().zip(&self.window).map(|(h, w)| h * w).sum::<f64>() / total;
        self.buffer.fill(Complex::default());
        for i in 0..self.columns {
            self.buffer[i].re = (self.profile[i] - mean) * self.window[i];
        }
        self.fft.process_with_scratch(&mut self.buffer, &mut self.scratch);
        for (p, x) in self.power.iter_mut().zip(&self.buffer) {
            *p += x.norm_sqr();
        }
        self.frames += 1;
    }

    /// λ in d at the strongest peak of the averaged spectrum between wavelengths of two columns
    /// (Nyquist) and W/2, placed between bins by a parabola through log power; None if there is no
    /// frame, if the maximum lies on the band's edge or is below `PEAK_OVER_MEDIAN` × the median.
    pub fn wavelength_d(&self) -> Option<f64> {
        if self.frames == 0 {
            return None;
        }
        let size = self.power.len() as f64;
        // Bin q is the wavelength size · w / q for columns w wide.
        let lo = (2.0 * size * self.column_width_d / self.width_d).ceil() as usize;
        let hi = self.power.len() / 2;
        if lo + 2 > hi {
            return None;
        }
        let band = &self.power[lo..=hi];
        let top = (0..band.len()).max_by(|&a, &b| band[a].total_cmp(&band[b]))?;
        let mut sorted = band.to_vec();
        sorted.sort_by(f64::total_cmp);
        let median = sorted[sorted.len() / 2];
        if top == 0 || top + 1 == band.len() || band[top] < PEAK_OVER_MEDIAN * median || band[top] <= 0.0 {
            return None;
        }
        let ln = |k: usize| band[k].max(f64::MIN_POSITIVE).ln();
        let q = (lo + top) as f64 + parabolic_offset(ln(top - 1), ln(top), ln(top + 1));
        Some(size * self.column_width_d / q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::grid::CellSize;

    #[test]
    fn quantile_height() {
        let d = 1.0;
        let grid = Grid::new(d, 6.0, 30.0, CellSize::PAPER);
        let mut s = SurfaceSpectrum::new(&grid);
        // Column 0: ten disks at heights 1..=10 (0.9 quantile: the 9th, 9); column 1: one disk at
        // 4; column 2 empty. The plate is at 2.
        let mut p: Vec<Vec2> = (1..=10).map(|k| Vec2::new(0.5, 2.0 + k as f64)).collect();
        p.push(Vec2::new(3.0, 6.0));
        assert_eq!(s.profile(&grid, &p, 2.0), &[9.0, 4.0, 0.0]);
    }
}
