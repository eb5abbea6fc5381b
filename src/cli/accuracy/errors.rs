//! How far a run is from the reference run: relative L2 distances of the ν, T and Ma profiles
//! (`stats::profiles`), |Δλ| (λ from C_xx) and the shock fronts (`stats::shocks`, the height of
//! Ma = 1 of the column-averaged profile, per phase); and the noise floor, the largest of these
//! distances between the reference and the event runs with other seeds.

use crate::output::summary::Summary;
use crate::stats::Statistics;
use crate::stats::profiles::Profiles;
use crate::stats::shocks::shocks;

/// What a run is compared by.
pub struct Measured {
    profiles: Profiles,
    /// The shock front's height in d per phase (None where that phase has none).
    fronts: Vec<Option<f64>>,
    wavelength_d: Option<f64>,
}

impl Measured {
    /// The profiles, fronts and λ of a finished run.
    pub fn of(summary: &Summary, statistics: &Statistics) -> Measured {
        let fields = statistics.fields();
        let fronts = shocks(&fields).iter().map(|s| s.front.map(|c| c.height_d)).collect();
        Measured { profiles: Profiles::of(&fields), fronts, wavelength_d: summary.statistics.wavelength_d }
    }
}

/// The distances of one run from the reference (None where undefined: no λ, no common front).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Distances {
    /// Relative L2 distance of the area-fraction profiles.
    pub area_fraction: Option<f64>,
    /// Relative L2 distance of the temperature profiles.
    pub temperature: Option<f64>,
    /// Relative L2 distance of the Mach-number profiles.
    pub mach: Option<f64>,
    /// |λ − λ_ref| in d, when both have a λ.
    pub wavelength_d: Option<f64>,
    /// Mean |front − front_ref| in d over the phases where both have a shock front.
    pub shock_front_d: Option<f64>,
    /// Phases where exactly one of the two has a shock front.
    pub shock_mismatch: usize,
}

impl Distances {
    /// The distances of `run` from `reference`.
    pub fn between(run: &Measured, reference: &Measured) -> Distances {
        let (mut sum, mut both, mut mismatch) = (0.0, 0usize, 0usize);
        for (a, b) in run.fronts.iter().zip(&reference.fronts) {
            match (a, b) {
                (Some(a), Some(b)) => {
                    sum += (a - b).abs();
                    both += 1;
                }
                (None, None) => {}
                _ => mismatch += 1,
            }
        }
        mismatch += run.fronts.len().abs_diff(reference.fronts.len());
        Distances {
            area_fraction: run.profiles.area_fraction_distance(&reference.profiles),
            temperature: run.profiles.temperature_distance(&reference.profiles),
            mach: run.profiles.mach_distance(&reference.profiles),
            wavelength_d: run.wavelength_d.zip(reference.wavelength_d).map(|(a, b)| (a - b).abs()),
            shock_front_d: (both > 0).then(|| sum / both as f64),
            shock_mismatch: mismatch,
        }
    }

    /// The field distances (ν, T, Ma).
    fn fields(&self) -> [Option<f64>; 3] {
        [self.area_fraction, self.temperature, self.mach]
    }
}

/// The noise floor: per column, the largest distance of an event run with another seed from
/// the reference (None without such runs, or where none of them has the column).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct NoiseFloor {
    /// Event runs with other seeds it is made of.
    pub seeds: usize,
    /// The floor of each column, as in [`Distances`] (`shock_mismatch` the largest count).
    pub floor: Distances,
}

fn larger(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(a), Some(b)) => Some(a.max(b)),
        (a, b) => a.or(b),
    }
}

impl NoiseFloor {
    /// The floor of the seed runs' distances.
    pub fn of(seed_runs: &[Distances]) -> NoiseFloor {
        let floor = seed_runs.iter().fold(Distances::default(), |f, d| Distances {
            area_fraction: larger(f.area_fraction, d.area_fraction),
            temperature: larger(f.temperature, d.temperature),
            mach: larger(f.mach, d.mach),
            wavelength_d: larger(f.wavelength_d, d.wavelength_d),
            shock_front_d: larger(f.shock_front_d, d.shock_front_d),
            shock_mismatch: f.shock_mismatch.max(d.shock_mismatch),
        });
        NoiseFloor { seeds: seed_runs.len(), floor }
    }

    /// Whether the field distances of a run (ν, T and Ma) are all within the floor; None
    /// without a floor. A column the run or the floor lacks does not count; a run with no
    /// field distance at all is not within.
    pub fn fields_within(&self, run: &Distances) -> Option<bool> {
        if self.seeds == 0 {
            return None;
        }
        let pairs: Vec<(f64, f64)> =
            run.fields().iter().zip(self.floor.fields()).filter_map(|(r, f)| r.zip(f)).collect();
        Some(!pairs.is_empty() && pairs.iter().all(|(r, f)| r <= f))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fields(nu: f64, t: f64, ma: Option<f64>) -> Distances {
        Distances { area_fraction: Some(nu), temperature: Some(t), mach: ma, ..Distances::default() }
    }

    #[test]
    fn the_floor_is_the_largest_seed_distance_and_runs_are_within_it_column_by_column() {
        let floor = NoiseFloor::of(&[fields(0.02, 0.05, None), fields(0.03, 0.04, Some(0.1))]);
        assert_eq!(floor.floor.area_fraction, Some(0.03));
        assert_eq!(floor.floor.temperature, Some(0.05));
        assert_eq!(floor.floor.mach, Some(0.1));
        assert_eq!(floor.fields_within(&fields(0.03, 0.01, Some(0.1))), Some(true));
        assert_eq!(floor.fields_within(&fields(0.031, 0.01, Some(0.1))), Some(false));
        assert_eq!(floor.fields_within(&fields(0.01, 0.01, None)), Some(true));
        assert_eq!(floor.fields_within(&Distances::default()), Some(false));
        assert_eq!(NoiseFloor::of(&[]).fields_within(&fields(0.0, 0.0, None)), None);
    }
}
