//! Onset of the surface waves: when the modulation of the surface height first exceeds a
//! threshold (scene option `statistics.onset_threshold_d`).
//!
//! Per frame, the spread is the standard deviation over the full 2d columns of the surface height
//! (the 0.9-quantile height of [`super::surface`]), in d: a flat layer has only the scatter of its
//! quantile heights, a standing wave of amplitude a adds a/√2. Per sampling period (frames m with
//! ⌊m / N_p⌋ equal, m = round(t / Δt)), the modulation is the mean of the spreads over its frames
//! (the largest is written too; it follows single saltating disks). The onset cycle is the start
//! (t · f, in drive cycles from t = 0) of the first sampling period from which on the modulation
//! exceeds the threshold in every period to the end of the run: "first exceeds" without counting
//! the first period, in which the disks of the initial state, spread over the container, fall
//! to the plate (σ ≈ 4 d in the paper's scene), nor a single noisy period.
//!
//! The default threshold, 2.5 d, lies well above the modulation of a fluidised layer without
//! waves and below the plateau of developed waves. In the paper's scene (2500 disks, f = 20 Hz,
//! from rest, spread over the container): at Γ = 2.5 the modulation stays at 1.3–1.5 d (C_xx finds
//! no wavelength); at Γ = 3 it grows from 1.4 d (cycle 2) through 2.6 d (cycle 8) to about 3.5 d
//! (λ ≈ 55 d); at Γ = 4 from 1.5 d (cycle 2) through 3.1 d (cycle 8) to about 6 d from cycle 24 on
//! (λ ≈ 50 d). Both reach the threshold at cycle 8.
//!
//! Frames only come after `run.transient_cycles`, so an onset study runs with
//! `transient_cycles: 0`.

/// Modulation of one sampling period.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PeriodModulation {
    /// Index of the sampling period, counted from t = 0.
    pub period: i64,
    /// Drive cycle at the start of the period (t · f).
    pub cycle: f64,
    /// Frames seen in the period.
    pub frames: u32,
    /// Mean over the period's frames of the standard deviation of the surface height, in d.
    pub modulation_d: f64,
    /// Largest per-frame standard deviation of the surface height, in d.
    pub max_d: f64,
}

/// Standard deviation of a profile (population form; 0 for fewer than two values).
pub fn standard_deviation(profile: &[f64]) -> f64 {
    if profile.len() < 2 {
        return 0.0;
    }
    let n = profile.len() as f64;
    let mean = profile.iter().sum::<f64>() / n;
    (profile.iter().map(|h| (h - mean) * (h - mean)).sum::<f64>() / n).sqrt()
}

/// The cycle at the start of the first period from which on every period's modulation exceeds
/// `threshold_d` (None if the last one does not); the first period of the run (period 0, the
/// initial fall) never counts, so a run of that period alone has no onset.
pub fn onset_cycle(periods: &[PeriodModulation], threshold_d: f64) -> Option<f64> {
    let below = periods.iter().rposition(|p| p.modulation_d <= threshold_d);
    let first = below.map_or(0, |k| k + 1);
    periods[first.min(periods.len())..].iter().find(|p| p.period > 0).map(|p| p.cycle)
}

/// Collects the per-period modulation.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Onset {
    spacing_s: f64,
    frames_per_period: usize,
    period_cycles: u32,
    threshold_d: f64,
    periods: Vec<PeriodModulation>,
}

impl Onset {
    /// Frames `spacing_s` apart, `frames_per_period` per period of `period_cycles` drive cycles.
    pub fn new(spacing_s: f64, frames_per_period: usize, period_cycles: u32, threshold_d: f64) -> Onset {
        Onset { spacing_s, frames_per_period, period_cycles, threshold_d, periods: Vec::new() }
    }

    /// Adds a frame at `time` (s) whose surface profile (full columns) is `profile_d` (in d).
    pub fn add_frame(&mut self, time: f64, profile_d: &[f64]) {
        let m = (time / self.spacing_s).round() as i64;
        let period = m.div_euclid(self.frames_per_period as i64);
        let sigma = standard_deviation(profile_d);
        match self.periods.last_mut() {
            Some(p) if p.period == period => {
                p.max_d = p.max_d.max(sigma);
                p.modulation_d += (sigma - p.modulation_d) / f64::from(p.frames + 1);
                p.frames += 1;
            }
            _ => self.periods.push(PeriodModulation {
                period,
                cycle: (period * i64::from(self.period_cycles)) as f64,
                frames: 1,
                modulation_d: sigma,
                max_d: sigma,
            }),
        }
    }

    /// The periods seen, in order.
    pub fn periods(&self) -> &[PeriodModulation] {
        &self.periods
    }

    /// The threshold in d.
    pub fn threshold_d(&self) -> f64 {
        self.threshold_d
    }

    /// The onset cycle (None if the modulation does not stay above the threshold).
    pub fn onset_cycle(&self) -> Option<f64> {
        onset_cycle(&self.periods, self.threshold_d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn standard_deviation_of_a_sine() {
        // a sin over whole periods has σ = a/√2.
        let p: Vec<f64> = (0..100).map(|i| 3.0 * (std::f64::consts::TAU * i as f64 / 25.0).sin()).collect();
        assert!((standard_deviation(&p) - 3.0 / 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(standard_deviation(&[5.0]), 0.0);
    }

    #[test]
    fn periods_average_their_frames_and_onset_is_where_the_modulation_stays_above() {
        // 4 frames per period of 2 cycles, 0.5 cycles apart (1 s cycles); a wave that grows.
        let mut onset = Onset::new(0.5, 4, 2, 1.0);
        for m in 0..12 {
            let a = 0.4 * (m / 4) as f64 * if m % 2 == 0 { 1.0 } else { 0.0 };
            let profile: Vec<f64> = (0..40).map(|i| a * if i % 2 == 0 { 1.0 } else { -1.0 }).collect();
            onset.add_frame(m as f64 * 0.5 * (1.0 + 1e-14), &profile);
        }
        let periods = onset.periods();
        assert_eq!(periods.len(), 3);
        assert_eq!(periods.iter().map(|p| p.frames).collect::<Vec<_>>(), vec![4, 4, 4]);
        assert!((periods[2].max_d - 0.8).abs() < 1e-12);
        assert!((periods[2].modulation_d - 0.4).abs() < 1e-12);
        assert_eq!(periods[2].cycle, 4.0);
        assert_eq!(onset.onset_cycle(), None);
        assert_eq!(onset_cycle(periods, 0.3), Some(4.0));
        assert_eq!(onset_cycle(periods, 0.1), Some(2.0));
        // A first period above the threshold (the initial fall) and a dip do not count.
        let p = |cycle: f64, m: f64| PeriodModulation {
            period: (cycle / 2.0) as i64,
            cycle,
            frames: 1,
            modulation_d: m,
            max_d: m,
        };
        let run = [p(0.0, 4.0), p(2.0, 1.0), p(4.0, 3.5), p(6.0, 2.9), p(8.0, 3.2), p(10.0, 6.0)];
        assert_eq!(onset_cycle(&run, 3.0), Some(8.0));
        assert_eq!(onset_cycle(&run[..4], 3.0), None);
        assert_eq!(onset_cycle(&run, 0.5), Some(2.0));
        assert_eq!(onset_cycle(&run[..1], 0.5), None, "a run of the first period alone has no onset");
        assert_eq!(onset_cycle(&[], 0.5), None);
    }
}
