//! The pair correlation C_xx(L) of eq. 11 and the wavelength at its first peak.
//!
//! Per frame, the x positions of all disks go into a fine histogram of [`SUB_BINS`] bins per
//! C_xx bin, and the pair counts at every separation come from its autocorrelation, through the
//! power spectrum of the zero-padded histogram (O(N + M log M) per frame, M fine bins). The power
//! spectra are summed over frames (one inverse FFT at the end): that is the average of the
//! per-frame correlations. Averaging positions first would wash the standing wave out, since it
//! shifts by λ/2 every drive cycle.
//!
//! Approximation: a pair's separation is taken as the distance between the centres of its two
//! fine bins (an error below one fine bin, Δ/5), so C_xx bin j counts the separations in
//! [jΔ − Δ/2, jΔ + Δ/2) up to that rounding (bin 0 holds [0, Δ/2), self-pairs excluded).
//!
//! Normalisation: C_xx(L) = W² / (2 N(N−1)) · pairs(L) / ((W − L) Δ), eq. 11 times the constant
//! W²/2Δ (and N(N−1) for N², as i = j is left out), so that disks placed independently and
//! uniformly over the width give C_xx = 1. The wavelength is read from `C_xx_fluct`, the same sum
//! over the density fluctuation ρ − N/W: eq. 11 without its mean-density part, which oscillates
//! about 0. In a walled box that part leans the peaks of C_xx when λ does not divide W: by up to
//! 2 d (λ = 46 d) and 5 d (λ = 62 d) in W = 200 d for a static wave of amplitude half the mean
//! depth, against 0.6 d from C_xx_fluct (it cancels for a wave that flips every cycle).

use super::peak::first_peak;
use crate::math::Vec2;
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use std::sync::Arc;

/// Fine histogram bins per C_xx bin (odd, so that the bins are centred on multiples of Δ).
pub const SUB_BINS: usize = 5;

/// The averaged correlation, bin by bin.
#[derive(Debug, Clone, PartialEq)]
pub struct Correlation {
    /// Bin width Δ in d.
    pub bin_d: f64,
    /// Container width W in d.
    pub width_d: f64,
    /// Frames averaged.
    pub frames: u64,
    /// Bin centres L = jΔ in d.
    pub lag_d: Vec<f64>,
    /// C_xx(L), 1 for uncorrelated uniform disks.
    pub c_xx: Vec<f64>,
    /// The same for the density fluctuation, 0 for uncorrelated uniform disks.
    pub c_xx_fluct: Vec<f64>,
}

impl Correlation {
    /// λ in d at the first peak of `c_xx_fluct` with L ≤ W/2 (see `peak::first_peak`), a parabola
    /// through the peak bin and its neighbours placing it between bins; None without a peak.
    pub fn wavelength_d(&self) -> Option<f64> {
        let last = self.lag_d.iter().take_while(|&&l| l <= self.width_d / 2.0).count();
        first_peak(&self.c_xx_fluct[..last]).map(|j| j * self.bin_d)
    }
}

/// Accumulates the per-frame pair spectra.
pub struct PairCorrelation {
    width_d: f64,
    bin_d: f64,
    fine_d: f64,
    fine_bins: usize,
    forward: Arc<dyn Fft<f64>>,
    inverse: Arc<dyn Fft<f64>>,
    buffer: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
    uniform: Vec<Complex<f64>>,
    power: Vec<f64>,
    power_fluct: Vec<f64>,
    self_pairs: f64,
    frames: u64,
}

/// The accumulated part of a [`PairCorrelation`], as a checkpoint holds it.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct SavedCorrelation {
    power: Vec<f64>,
    power_fluct: Vec<f64>,
    self_pairs: f64,
    frames: u64,
}

impl PairCorrelation {
    /// The accumulated spectra, exactly.
    pub fn save(&self) -> SavedCorrelation {
        SavedCorrelation {
            power: self.power.clone(),
            power_fluct: self.power_fluct.clone(),
            self_pairs: self.self_pairs,
            frames: self.frames,
        }
    }

    /// Puts back spectra saved from a correlation of the same size.
    pub fn restore(&mut self, saved: SavedCorrelation) -> Result<(), String> {
        super::replace(&mut self.power, saved.power, "correlation.power")?;
        super::replace(&mut self.power_fluct, saved.power_fluct, "correlation.power_fluct")?;
        (self.self_pairs, self.frames) = (saved.self_pairs, saved.frames);
        Ok(())
    }

    /// For a container `width_d` wide and C_xx bins of `bin_d` (both in d).
    pub fn new(width_d: f64, bin_d: f64) -> PairCorrelation {
        let fine_d = bin_d / SUB_BINS as f64;
        let fine_bins = ((width_d / fine_d - 1e-9).ceil() as usize).max(1);
        let size = (2 * fine_bins).next_power_of_two();
        let mut planner = FftPlanner::new();
        let (forward, inverse) = (planner.plan_fft_forward(size), planner.plan_fft_inverse(size));
        let scratch_len = forward.get_inplace_scratch_len().max(inverse.get_inplace_scratch_len());
        let mut scratch = vec![Complex::default(); scratch_len];
        // Expected occupancy of each fine bin for uniform disks, in units of N fine_d / W.
        let mut uniform = vec![Complex::default(); size];
        for (a, u) in uniform.iter_mut().enumerate().take(fine_bins) {
            u.re = (width_d / fine_d - a as f64).min(1.0);
        }
        forward.process_with_scratch(&mut uniform, &mut scratch);
        PairCorrelation {
            width_d,
            bin_d,
            fine_d,
            fine_bins,
            forward,
            inverse,
            buffer: vec![Complex::default(); size],
            scratch,
            uniform,
            power: vec![0.0; size],
            power_fluct: vec![0.0; size],
            self_pairs: 0.0,
            frames: 0,
        }
    }

    /// Adds the x positions (m from the left wall) of every disk of one frame.
    pub fn add_frame(&mut self, positions: &[Vec2], diameter_m: f64) {
        let n = positions.len();
        if n < 2 {
            return;
        }
        self.buffer.fill(Complex::default());
        for p in positions {
            let u = p.x / diameter_m / self.fine_d;
            let a = if u > 0.0 { (u as usize).min(self.fine_bins - 1) } else { 0 };
            self.buffer[a].re += 1.0;
        }
        self.forward.process_with_scratch(&mut self.buffer, &mut self.scratch);
        let weight = 1.0 / (n as f64 * (n as f64 - 1.0));
        let mean = n as f64 * self.fine_d / self.width_d;
        for q in 0..self.buffer.len() {
            let x = self.buffer[q];
            self.power[q] += x.norm_sqr() * weight;
            self.power_fluct[q] += (x - self.uniform[q] * mean).norm_sqr() * weight;
        }
        self.self_pairs += n as f64 * weight;
        self.frames += 1;
    }

    /// The average of the per-frame correlations.
    pub fn result(&self) -> Correlation {
        let c_xx = self.binned(&self.power);
        let c_xx_fluct = self.binned(&self.power_fluct);
        let lag_d = (0..c_xx.len()).map(|j| j as f64 * self.bin_d).collect();
        Correlation { bin_d: self.bin_d, width_d: self.width_d, frames: self.frames, lag_d, c_xx, c_xx_fluct }
    }

    /// Pair counts per C_xx bin from a summed power spectrum, normalised as in the module doc.
    fn binned(&self, power: &[f64]) -> Vec<f64> {
        let mut spectrum: Vec<Complex<f64>> = power.iter().map(|&p| Complex::new(p, 0.0)).collect();
        let mut scratch = vec![Complex::default(); self.scratch.len()];
        self.inverse.process_with_scratch(&mut spectrum, &mut scratch);
        let size = spectrum.len() as f64;
        let half = SUB_BINS / 2;
        let bins = (self.fine_bins - 1).saturating_sub(half) / SUB_BINS + 1;
        let frames = self.frames.max(1) as f64;
        let w = self.width_d;
        (0..bins)
            .map(|j| {
                let fine = (SUB_BINS * j).saturating_sub(half)..=SUB_BINS * j + half;
                let pairs: f64 = fine
                    .map(|k| {
                        let a = spectrum[k].re / size;
                        if k == 0 { a - self.self_pairs } else { 2.0 * a }
                    })
                    .sum();
                let (width, centre) =
                    if j == 0 { (self.bin_d / 2.0, self.bin_d / 4.0) } else { (self.bin_d, j as f64 * self.bin_d) };
                pairs / frames * w * w / (2.0 * width * (w - centre))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_disks() {
        // Two disks 7.3 d apart in a 20 d box: one ordered pair each way, all in bin 7.
        let d = 1e-3;
        let mut c = PairCorrelation::new(20.0, 1.0);
        c.add_frame(&[Vec2::new(2.0 * d, 0.0), Vec2::new(9.3 * d, 0.0)], d);
        let r = c.result();
        assert_eq!(r.lag_d.len(), 20);
        for (j, &value) in r.c_xx.iter().enumerate() {
            // pairs/(N(N−1)) = 1 in bin 7: C = W²/(2 Δ (W − L)) = 400 / 26.
            let expected = if j == 7 { 400.0 / 26.0 } else { 0.0 };
            assert!((value - expected).abs() < 1e-9, "bin {j}: {value}");
        }
    }
}
