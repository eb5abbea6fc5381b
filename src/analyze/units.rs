//! The units of another code's trajectory, mapped to the scene's SI: lengths in metres or in
//! disk diameters d, times in seconds or in √(d/g) (LAMMPS runs in d and √(d/g) are common).

use std::str::FromStr;

/// The trajectory's unit of length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LengthUnit {
    /// Metres (vibrobed's own files).
    Metre,
    /// The scene's disk diameter d.
    Diameter,
    /// This many metres.
    Metres(f64),
}

/// The trajectory's unit of time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TimeUnit {
    /// Seconds (vibrobed's own files).
    Second,
    /// τ = √(d/g) of the scene.
    Tau,
    /// This many seconds.
    Seconds(f64),
}

/// A positive, finite number of SI units.
fn positive(text: &str, what: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
        _ => Err(format!("expected {what}, or a positive number of SI units, not `{text}`")),
    }
}

impl FromStr for LengthUnit {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        match text {
            "m" => Ok(LengthUnit::Metre),
            "d" => Ok(LengthUnit::Diameter),
            _ => positive(text, "`m` or `d`").map(LengthUnit::Metres),
        }
    }
}

impl FromStr for TimeUnit {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        match text {
            "s" => Ok(TimeUnit::Second),
            "tau" => Ok(TimeUnit::Tau),
            _ => positive(text, "`s` or `tau`").map(TimeUnit::Seconds),
        }
    }
}

/// The SI value of one trajectory unit of length and of time.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Units {
    /// Metres per unit of length.
    pub length_m: f64,
    /// Seconds per unit of time.
    pub time_s: f64,
}

impl Units {
    /// The units for a scene of disk diameter `diameter_m` (m) under gravity `gravity` (m/s²);
    /// τ needs g > 0.
    pub fn new(length: LengthUnit, time: TimeUnit, diameter_m: f64, gravity: f64) -> Result<Units, String> {
        let length_m = match length {
            LengthUnit::Metre => 1.0,
            LengthUnit::Diameter => diameter_m,
            LengthUnit::Metres(m) => m,
        };
        let time_s = match time {
            TimeUnit::Second => 1.0,
            TimeUnit::Tau if gravity > 0.0 => (diameter_m / gravity).sqrt(),
            TimeUnit::Tau => return Err("--time-unit tau: τ = √(d/g) needs gravity, and the scene has none".into()),
            TimeUnit::Seconds(s) => s,
        };
        Ok(Units { length_m, time_s })
    }

    /// Metres per second per unit of velocity.
    pub fn velocity_m_s(&self) -> f64 {
        self.length_m / self.time_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diameters_and_tau() {
        let u = Units::new("d".parse().unwrap(), "tau".parse().unwrap(), 3e-4, 9.81).unwrap();
        assert_eq!(u.length_m, 3e-4);
        assert!((u.time_s - (3e-4f64 / 9.81).sqrt()).abs() < 1e-18);
        assert!((u.velocity_m_s() - (9.81f64 * 3e-4).sqrt()).abs() < 1e-15);
        let si = Units::new("m".parse().unwrap(), "s".parse().unwrap(), 3e-4, 9.81).unwrap();
        assert_eq!((si.length_m, si.time_s, si.velocity_m_s()), (1.0, 1.0, 1.0));
        let n = Units::new("1e-3".parse().unwrap(), "2".parse().unwrap(), 3e-4, 0.0).unwrap();
        assert_eq!((n.length_m, n.time_s), (1e-3, 2.0));
    }

    #[test]
    fn bad_units_are_refused() {
        assert!("-1".parse::<LengthUnit>().unwrap_err().contains("`-1`"));
        assert!("inch".parse::<LengthUnit>().is_err());
        assert!("0".parse::<TimeUnit>().is_err());
        assert!("nan".parse::<TimeUnit>().is_err());
        assert!(Units::new(LengthUnit::Metre, TimeUnit::Tau, 3e-4, 0.0).unwrap_err().contains("gravity"));
    }
}
