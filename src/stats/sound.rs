//! Sound speed of eq. 10: c = sqrt(T χ (1 + χ + (ν/χ) dχ/dν)), with
//! χ = 1 + 2(1+e) ν / [1 − (ν/ν_m)^(4ν_m/3)] and dχ/dν taken analytically.
//!
//! χ diverges at ν_m. A cell at or above ν_m is jammed: its sound speed is reported at
//! ν = [`JAM_CAP`] · ν_m instead. c grows with ν, so that is a finite lower bound on c (and the
//! Mach number built on it an upper bound), never NaN.

/// Fraction of ν_m at which the sound speed of a jammed cell is evaluated.
pub const JAM_CAP: f64 = 0.99;

/// The sound-speed law for restitution `e` and close packing ν_m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SoundModel {
    restitution: f64,
    close_packing: f64,
}

/// Sound speed of a cell and whether it is jammed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sound {
    /// c in m/s, finite and ≥ 0.
    pub speed_m_s: f64,
    /// True when ν ≥ ν_m (c is then evaluated at `JAM_CAP` ν_m).
    pub jammed: bool,
}

impl SoundModel {
    /// The law with restitution `restitution` (e) and close-packed fraction `close_packing` (ν_m).
    pub fn new(restitution: f64, close_packing: f64) -> SoundModel {
        SoundModel { restitution, close_packing }
    }

    /// (ν/ν_m)^(4ν_m/3) and the exponent 4ν_m/3.
    fn power(&self, nu: f64) -> (f64, f64) {
        let a = 4.0 * self.close_packing / 3.0;
        ((nu / self.close_packing).powf(a), a)
    }

    /// χ(ν), for 0 ≤ ν < ν_m.
    pub fn chi(&self, nu: f64) -> f64 {
        let (u, _) = self.power(nu);
        1.0 + 2.0 * (1.0 + self.restitution) * nu / (1.0 - u)
    }

    /// dχ/dν = 2(1+e) (1 − u + a u) / (1 − u)², with u = (ν/ν_m)^a, a = 4ν_m/3.
    pub fn dchi_dnu(&self, nu: f64) -> f64 {
        let (u, a) = self.power(nu);
        let gap = 1.0 - u;
        2.0 * (1.0 + self.restitution) * (gap + a * u) / (gap * gap)
    }

    /// Sound speed at temperature `temperature` (m²/s²) and area fraction `nu`.
    pub fn sound(&self, temperature: f64, nu: f64) -> Sound {
        let jammed = nu >= self.close_packing;
        let nu = if jammed { JAM_CAP * self.close_packing } else { nu.max(0.0) };
        let chi = self.chi(nu);
        let c2 = temperature.max(0.0) * chi * (1.0 + chi + nu / chi * self.dchi_dnu(nu));
        Sound { speed_m_s: c2.sqrt(), jammed }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dilute_limit() {
        // ν → 0: χ = 1, c = sqrt(2T).
        let s = SoundModel::new(0.75, 0.82);
        assert_eq!(s.chi(0.0), 1.0);
        assert_eq!(s.dchi_dnu(0.0), 3.5);
        assert!((s.sound(2e-3, 0.0).speed_m_s - (4e-3f64).sqrt()).abs() < 1e-15);
    }
}
