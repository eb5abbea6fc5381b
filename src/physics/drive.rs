//! The container's vertical motion: z_p(t), its velocity and acceleration, and takeoff phases.

use crate::math::Real;

/// Vertical motion of the container (bottom, walls and lid move together).
pub trait Drive: Copy + Send + Sync + std::fmt::Debug + 'static {
    /// Height of the plate above its mean position at time `t`.
    fn height(&self, t: Real) -> Real;
    /// Vertical velocity of the plate at time `t`.
    fn velocity(&self, t: Real) -> Real;
    /// Vertical acceleration of the plate at time `t`.
    fn acceleration(&self, t: Real) -> Real;
    /// A bound on |acceleration| over all times (used by guaranteed root finders).
    fn max_acceleration(&self) -> Real;
}

/// z_p(t) = A sin(ω t): phase 0 is the plate moving up at its fastest (MODEL.md).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SineDrive {
    /// Amplitude A in metres.
    pub amplitude: Real,
    /// Angular frequency ω = 2π f in rad/s.
    pub omega: Real,
}

impl SineDrive {
    /// The drive of frequency `f` (Hz) and peak acceleration Γ g: A = Γ g / ω².
    pub fn from_gamma(frequency_hz: Real, gamma: Real, gravity: Real) -> Self {
        let omega = 2.0 * std::f64::consts::PI * frequency_hz;
        SineDrive { amplitude: gamma * gravity / (omega * omega), omega }
    }

    /// Peak plate speed A ω.
    pub fn peak_speed(&self) -> Real {
        self.amplitude * self.omega
    }
}

impl Drive for SineDrive {
    #[inline]
    fn height(&self, t: Real) -> Real {
        self.amplitude * (self.omega * t).sin()
    }
    #[inline]
    fn velocity(&self, t: Real) -> Real {
        self.amplitude * self.omega * (self.omega * t).cos()
    }
    #[inline]
    fn acceleration(&self, t: Real) -> Real {
        -self.amplitude * self.omega * self.omega * (self.omega * t).sin()
    }
    fn max_acceleration(&self) -> Real {
        self.amplitude * self.omega * self.omega
    }
}

/// A container at rest.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FixedDrive;

impl Drive for FixedDrive {
    #[inline]
    fn height(&self, _t: Real) -> Real {
        0.0
    }
    #[inline]
    fn velocity(&self, _t: Real) -> Real {
        0.0
    }
    #[inline]
    fn acceleration(&self, _t: Real) -> Real {
        0.0
    }
    fn max_acceleration(&self) -> Real {
        0.0
    }
}

/// Phase (rad, in [0, π/2]) at which a layer leaves the plate: sin φ = 1/Γ; None for Γ ≤ 1.
pub fn takeoff_phase(gamma: Real) -> Option<Real> {
    (gamma > 1.0).then(|| (1.0 / gamma).asin())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_amplitude_is_8_28_diameters_at_gamma_4() {
        // MODEL.md: f = 20 Hz, Γ = 4 → A = 8.28 d, A ω = 0.312 m/s.
        let drive = SineDrive::from_gamma(20.0, 4.0, 9.81);
        assert!((drive.amplitude / 3.0e-4 - 8.28).abs() < 0.005);
        assert!((drive.peak_speed() - 0.312).abs() < 0.001);
        assert!((drive.max_acceleration() - 4.0 * 9.81).abs() < 1e-12);
    }
}
