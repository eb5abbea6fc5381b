//! Restitution laws e(v): the paper's velocity-dependent eq. 2 and a constant coefficient.

use crate::math::Real;
use crate::scene::model::Restitution;

/// A restitution coefficient as a function of the impact speed (m/s, never negative).
pub trait RestitutionLaw: Copy + Send + Sync + std::fmt::Debug + 'static {
    /// e(v) for a relative speed `speed` ≥ 0.
    fn coefficient(&self, speed: Real) -> Real;
}

/// The paper's law (eq. 2): e(v) = 1 − B v^α for v < v0, e for v ≥ v0, with v0 = sqrt(g d)
/// unless a scene sets it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperLaw {
    /// B in SI units (s^α m^−α).
    pub b: Real,
    /// The exponent α.
    pub alpha: Real,
    /// The coefficient above the cutoff.
    pub e: Real,
    /// The cutoff speed v0 in m/s: sqrt(g d) by default (MODEL.md: the paper's sqrt(g/d) is not
    /// a speed).
    pub v0: Real,
}

impl PaperLaw {
    /// The law with the cutoff `v0_m_s`, or with v0 = sqrt(g d) as MODEL.md reads the paper
    /// (see [`Restitution::cutoff`]).
    pub fn new(b: Real, alpha: Real, e: Real, v0_m_s: Option<Real>, gravity: Real, diameter: Real) -> Self {
        PaperLaw { b, alpha, e, v0: Restitution::cutoff(v0_m_s, gravity, diameter) }
    }
}

impl RestitutionLaw for PaperLaw {
    #[inline]
    fn coefficient(&self, speed: Real) -> Real {
        if speed < self.v0 { 1.0 - self.b * speed.powf(self.alpha) } else { self.e }
    }
}

/// The same coefficient at every speed (inelastic-collapse studies, elastic gases with e = 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantLaw(pub Real);

impl RestitutionLaw for ConstantLaw {
    #[inline]
    fn coefficient(&self, _speed: Real) -> Real {
        self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_law_is_nearly_continuous_at_v0_and_one_at_rest() {
        let law = PaperLaw::new(2.2, 0.75, 0.75, None, 9.81, 3.0e-4);
        assert!((law.v0 - 0.054249).abs() < 1e-6);
        assert_eq!(law.coefficient(0.0), 1.0);
        let below = law.coefficient(law.v0 * (1.0 - 1e-12));
        // MODEL.md: 1 − 2.2 · 0.0542^0.75 = 0.753 just below v0, 0.75 above.
        assert!((below - 0.7527).abs() < 5e-4, "{below}");
        assert_eq!(law.coefficient(law.v0), 0.75);
        assert_eq!(law.coefficient(1.0), 0.75);
    }
}
