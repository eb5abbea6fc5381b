//! Vertical profiles per phase (area fraction, temperature and Mach number against the layer,
//! over all columns) and their relative L2 distance: how `vibrobed validate` and `vibrobed
//! accuracy` compare two runs.

use super::fields::Fields;
use super::shocks::mach_profile;

/// Area fraction, temperature and Mach number per (phase, layer), averaged over the columns.
#[derive(Debug, Clone, PartialEq)]
pub struct Profiles {
    /// Number of phases.
    pub phases: usize,
    /// Number of layers.
    pub layers: usize,
    /// Mean area fraction over the columns, phase-major.
    pub area_fraction: Vec<f64>,
    /// Count-weighted mean temperature over the columns in m²/s² (None where no disk was seen).
    pub temperature: Vec<Option<f64>>,
    /// Count-weighted mean Mach number over the columns (the profile of `shocks.csv`, None where
    /// no cell has one).
    pub mach: Vec<Option<f64>>,
}

impl Profiles {
    /// The profiles of `fields`.
    pub fn of(fields: &Fields) -> Profiles {
        let mut area_fraction = Vec::with_capacity(fields.phases * fields.layers);
        let mut temperature = Vec::with_capacity(fields.phases * fields.layers);
        let mut mach = Vec::with_capacity(fields.phases * fields.layers);
        for phase in 0..fields.phases {
            mach.extend(mach_profile(fields, phase).0);
            for layer in 0..fields.layers {
                let cells = (0..fields.columns).filter_map(|column| fields.get(phase, column, layer));
                let (mut nu, mut weight, mut heat) = (0.0, 0.0, 0.0);
                for cell in cells {
                    nu += cell.area_fraction;
                    if let Some(t) = cell.temperature_m2_s2 {
                        weight += cell.count;
                        heat += cell.count * t;
                    }
                }
                area_fraction.push(nu / fields.columns.max(1) as f64);
                temperature.push((weight > 0.0).then(|| heat / weight));
            }
        }
        Profiles { phases: fields.phases, layers: fields.layers, area_fraction, temperature, mach }
    }

    /// Value at (phase, layer), with layers beyond the table reading as empty.
    fn area_fraction_at(&self, phase: usize, layer: usize) -> f64 {
        if layer < self.layers { self.area_fraction[phase * self.layers + layer] } else { 0.0 }
    }

    fn temperature_at(&self, phase: usize, layer: usize) -> Option<f64> {
        if layer < self.layers { self.temperature[phase * self.layers + layer] } else { None }
    }

    fn mach_at(&self, phase: usize, layer: usize) -> Option<f64> {
        if layer < self.layers { self.mach[phase * self.layers + layer] } else { None }
    }

    /// |self − reference|₂ / |reference|₂ of the area-fraction profiles (None if the phases
    /// differ or the reference is empty).
    pub fn area_fraction_distance(&self, reference: &Profiles) -> Option<f64> {
        self.distance(reference, |p, k, l| Some(p.area_fraction_at(k, l)))
    }

    /// The same for the temperature profiles, over the (phase, layer) where both have one.
    pub fn temperature_distance(&self, reference: &Profiles) -> Option<f64> {
        self.distance(reference, |p, k, l| p.temperature_at(k, l))
    }

    /// The same for the Mach-number profiles, over the (phase, layer) where both have one.
    pub fn mach_distance(&self, reference: &Profiles) -> Option<f64> {
        self.distance(reference, |p, k, l| p.mach_at(k, l))
    }

    fn distance(&self, reference: &Profiles, value: impl Fn(&Profiles, usize, usize) -> Option<f64>) -> Option<f64> {
        if self.phases != reference.phases {
            return None;
        }
        let (mut difference, mut norm) = (0.0, 0.0);
        for phase in 0..self.phases {
            for layer in 0..self.layers.max(reference.layers) {
                if let (Some(a), Some(b)) = (value(self, phase, layer), value(reference, phase, layer)) {
                    difference += (a - b) * (a - b);
                    norm += b * b;
                }
            }
        }
        (norm > 0.0).then(|| (difference / norm).sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::fields::CellField;

    fn fields(values: &[(f64, Option<f64>)]) -> Fields {
        with_mach(values, &vec![None; values.len()])
    }

    fn with_mach(values: &[(f64, Option<f64>)], mach: &[Option<f64>]) -> Fields {
        let cells = values
            .iter()
            .enumerate()
            .map(|(layer, &(nu, t))| CellField {
                phase: 0,
                phase_pi: 0.0,
                column: 0,
                layer,
                count: 1.0,
                area_fraction: nu,
                velocity_m_s: None,
                temperature_m2_s2: t,
                axis_temperature_m2_s2: t.map(|t| crate::math::Vec2::new(t, t)),
                sound_speed_m_s: None,
                mach: mach[layer],
                jammed: false,
            })
            .collect();
        Fields { cell: crate::stats::grid::CellSize::PAPER, phases: 1, columns: 1, layers: values.len(), cells }
    }

    #[test]
    fn distance_is_relative_l2_and_zero_against_itself() {
        let reference = Profiles::of(&fields(&[(0.6, Some(1.0)), (0.8, Some(2.0))]));
        let other = Profiles::of(&fields(&[(0.6, Some(1.0)), (0.2, None), (0.1, Some(5.0))]));
        assert_eq!(reference.area_fraction_distance(&reference), Some(0.0));
        let expected = ((0.6f64 * 0.6 + 0.1 * 0.1) / (0.36 + 0.64)).sqrt();
        assert!((other.area_fraction_distance(&reference).unwrap() - expected).abs() < 1e-15);
        // Only layer 0 has a temperature in both.
        assert_eq!(other.temperature_distance(&reference), Some(0.0));
    }

    #[test]
    fn mach_profiles_are_compared_where_both_have_one() {
        let reference = Profiles::of(&with_mach(&[(0.6, Some(1.0)), (0.8, Some(2.0))], &[Some(0.5), Some(2.0)]));
        let other = Profiles::of(&with_mach(&[(0.6, Some(1.0)), (0.8, Some(2.0))], &[Some(1.0), None]));
        assert_eq!(reference.mach, vec![Some(0.5), Some(2.0)]);
        assert_eq!(reference.mach_distance(&reference), Some(0.0));
        assert_eq!(other.mach_distance(&reference), Some(1.0));
    }
}
