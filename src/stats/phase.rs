//! Phase of a frame within the sampling period.
//!
//! Frames come at exact multiples of the spacing Δt = period · period_cycles / frames_per_period
//! (from the end of the transient on), and phase 0 is t = 0, when the plate moves up fastest. So
//! a frame at time t has phase index k = round(t / Δt) mod N_p; rounding absorbs the round-off of
//! t. Phase k is ω t = 2π k period_cycles / N_p, i.e. 2 k period_cycles / N_p in units of π.

/// The phase bins of one sampling period.
#[derive(Debug, Clone, PartialEq)]
pub struct Phases {
    spacing_s: f64,
    count: usize,
    period_cycles: u32,
}

impl Phases {
    /// `count` (N_p) phases `spacing_s` apart, spanning `period_cycles` drive cycles.
    pub fn new(spacing_s: f64, count: usize, period_cycles: u32) -> Phases {
        Phases { spacing_s, count, period_cycles }
    }

    /// Number of phases N_p.
    pub fn count(&self) -> usize {
        self.count
    }

    /// Phase index of a frame at `time` (s).
    pub fn index(&self, time: f64) -> usize {
        let k = (time / self.spacing_s).round() as i64;
        k.rem_euclid(self.count as i64) as usize
    }

    /// Phase k in units of π.
    pub fn phase_pi(&self, k: usize) -> f64 {
        (2 * self.period_cycles as usize * k) as f64 / self.count as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_phases() {
        // f = 20 Hz, 50 frames per 2 cycles: Δt = 2 ms, phases 0, 0.08π, …, 3.92π.
        let p = Phases::new(0.1 / 50.0, 50, 2);
        assert_eq!(p.index(20.0 / 20.0), 0); // end of a 20-cycle transient
        assert_eq!(p.index(1.0 + 17.0 * 0.002 * (1.0 + 1e-13)), 17);
        assert_eq!(p.index(1.0 + 49.0 * 0.002 * (1.0 - 1e-13)), 49);
        assert_eq!(p.index(1.0 + 50.0 * 0.002), 0);
        assert!((p.phase_pi(17) - 1.36).abs() < 1e-12);
        assert!((p.phase_pi(23) - 1.84).abs() < 1e-12);
    }
}
