//! Shock fronts (MODEL.md: "a shock is where Ma rises from below 1 to above 1 along z").
//!
//! Per phase, the Mach-number profile over the layers is the count-weighted mean over the columns
//! of the cells' Ma (cells without a Mach number, i.e. always empty or with c = 0, do not count):
//! a dilute cell visited a few times weighs little against the dense layer. Going up from the
//! plate, the shock is the first layer whose Ma is above 1 with a layer below it whose Ma is
//! below 1 (layers without a value are skipped; a value of exactly 1 is neither). Its height in d
//! above the plate surface is interpolated linearly between the centres (layer j + ½) of that
//! supersonic layer and the last subsonic one below it. So a profile that is supersonic from the
//! lowest layer on has no shock until it has dropped below 1 and risen again: the paper's shocks
//! rise out of subsonic matter (Ma ≈ 0 at z = 10 to 3 at z = 17 at 1.36π; 1 ≤ z ≤ 3 at 1.84π).
//! The same rule applied to each column alone gives how many columns have a shock and the
//! median of their shock heights.

use super::fields::Fields;
use super::grid::CellSize;

/// The shock of one phase.
#[derive(Debug, Clone, PartialEq)]
pub struct Shock {
    /// Phase index k.
    pub phase: usize,
    /// Phase in units of π.
    pub phase_pi: f64,
    /// The column-averaged Ma per layer (None where no column has a value).
    pub profile: Vec<Option<f64>>,
    /// Mean disks per frame in each layer, summed over the columns.
    pub layer_count: Vec<f64>,
    /// The crossing of the column-averaged profile, if any.
    pub front: Option<Crossing>,
    /// Highest value of the column-averaged profile and the height (d, layer centre) where it is.
    pub max_mach: Option<(f64, f64)>,
    /// Columns whose own Ma profile has a shock.
    pub columns_with_shock: usize,
    /// Median of the per-column shock heights in d (None if no column has one).
    pub column_median_d: Option<f64>,
}

/// Where a profile first rises from below 1 to above 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// Index of the first supersonic layer.
    pub layer: usize,
    /// Height of Ma = 1 in d above the plate surface, interpolated between layer centres.
    pub height_d: f64,
}

/// The first rise of `profile` (values per layer of `cell`, from the plate up) from below 1 to
/// above 1.
pub fn first_rise(profile: &[Option<f64>], cell: CellSize) -> Option<Crossing> {
    let mut below: Option<(usize, f64)> = None;
    for (layer, value) in profile.iter().enumerate() {
        let Some(ma) = *value else { continue };
        if ma < 1.0 {
            below = Some((layer, ma));
        } else if ma > 1.0
            && let Some((j, low)) = below
        {
            let (zb, za) = (cell.layer_centre_d(j), cell.layer_centre_d(layer));
            let height_d = zb + (1.0 - low) / (ma - low) * (za - zb);
            return Some(Crossing { layer, height_d });
        }
    }
    None
}

/// The column-averaged Ma profile (count-weighted) and the summed count per layer at `phase`.
pub fn mach_profile(fields: &Fields, phase: usize) -> (Vec<Option<f64>>, Vec<f64>) {
    let mut profile = Vec::with_capacity(fields.layers);
    let mut counts = Vec::with_capacity(fields.layers);
    for layer in 0..fields.layers {
        let (mut weight, mut sum, mut count) = (0.0, 0.0, 0.0);
        for cell in (0..fields.columns).filter_map(|column| fields.get(phase, column, layer)) {
            count += cell.count;
            if let Some(ma) = cell.mach {
                weight += cell.count;
                sum += cell.count * ma;
            }
        }
        profile.push((weight > 0.0).then(|| sum / weight));
        counts.push(count);
    }
    (profile, counts)
}

/// The shock of every phase of `fields`.
pub fn shocks(fields: &Fields) -> Vec<Shock> {
    (0..fields.phases).map(|phase| shock(fields, phase)).collect()
}

/// The shock at one phase.
pub fn shock(fields: &Fields, phase: usize) -> Shock {
    let (profile, layer_count) = mach_profile(fields, phase);
    let front = first_rise(&profile, fields.cell);
    let max_mach = profile
        .iter()
        .enumerate()
        .filter_map(|(layer, v)| v.map(|ma| (ma, fields.cell.layer_centre_d(layer))))
        .max_by(|a, b| a.0.total_cmp(&b.0));
    let mut heights: Vec<f64> = (0..fields.columns)
        .filter_map(|column| {
            let column_profile: Vec<Option<f64>> =
                (0..fields.layers).map(|layer| fields.get(phase, column, layer).and_then(|c| c.mach)).collect();
            first_rise(&column_profile, fields.cell).map(|c| c.height_d)
        })
        .collect();
    heights.sort_by(f64::total_cmp);
    let column_median_d = match heights.len() {
        0 => None,
        n if n % 2 == 1 => Some(heights[n / 2]),
        n => Some(0.5 * (heights[n / 2 - 1] + heights[n / 2])),
    };
    let phase_pi = fields.get(phase, 0, 0).map_or(0.0, |c| c.phase_pi);
    Shock { phase, phase_pi, profile, layer_count, front, max_mach, columns_with_shock: heights.len(), column_median_d }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::fields::CellField;

    /// Fields of one phase from Ma per (column, layer), every cell holding `count` disks.
    fn fields(columns: &[Vec<(f64, Option<f64>)>]) -> Fields {
        let layers = columns[0].len();
        let mut cells = Vec::new();
        for (column, values) in columns.iter().enumerate() {
            for (layer, &(count, mach)) in values.iter().enumerate() {
                cells.push(CellField {
                    phase: 0,
                    phase_pi: 1.36,
                    column,
                    layer,
                    count,
                    area_fraction: 0.0,
                    velocity_m_s: None,
                    temperature_m2_s2: None,
                    axis_temperature_m2_s2: None,
                    sound_speed_m_s: None,
                    mach,
                    jammed: false,
                });
            }
        }
        Fields { cell: CellSize::PAPER, phases: 1, columns: columns.len(), layers, cells }
    }

    #[test]
    fn rise_is_interpolated_between_layer_centres() {
        // 0.2 at layer 1 (centre 1.5 d), 3.0 at layer 2 (centre 2.5 d): Ma = 1 at 1.5 + 0.8/2.8.
        let c = first_rise(&[Some(0.1), Some(0.2), Some(3.0), Some(0.5)], CellSize::PAPER).unwrap();
        assert_eq!(c.layer, 2);
        assert!((c.height_d - (1.5 + 0.8 / 2.8)).abs() < 1e-12);
    }

    #[test]
    fn a_profile_supersonic_from_the_plate_needs_a_dip_first() {
        assert_eq!(first_rise(&[Some(2.0), Some(1.5)], CellSize::PAPER), None);
        let c = first_rise(&[Some(2.0), Some(0.5), None, Some(1.0), Some(1.5)], CellSize::PAPER).unwrap();
        // The last subsonic layer is 1 (exactly 1 is neither), the rise is at layer 4.
        assert_eq!(c.layer, 4);
        assert!((c.height_d - (1.5 + 0.5 / 1.0 * 3.0)).abs() < 1e-12);
        assert_eq!(first_rise(&[None, Some(0.5), Some(0.9)], CellSize::PAPER), None);
        assert_eq!(first_rise(&[], CellSize::PAPER), None);
    }

    #[test]
    fn column_average_is_count_weighted_and_per_column_fronts_are_counted() {
        // Column 0: a dense subsonic layer under a supersonic one (shock at layer 1); column 1:
        // subsonic all the way, but few disks at layer 1. Averaged at layer 1:
        // (4 · 2.0 + 1 · 0.5) / 5 = 1.7 > 1.
        let f = fields(&[
            vec![(4.0, Some(0.1)), (4.0, Some(2.0)), (0.0, None)],
            vec![(4.0, Some(0.3)), (1.0, Some(0.5)), (0.2, None)],
        ]);
        let (profile, counts) = mach_profile(&f, 0);
        assert_eq!(profile[0], Some(0.2));
        assert!((profile[1].unwrap() - 1.7).abs() < 1e-12);
        assert_eq!(profile[2], None);
        assert_eq!(counts, vec![8.0, 5.0, 0.2]);
        let s = shock(&f, 0);
        assert_eq!(s.phase_pi, 1.36);
        assert_eq!(s.front.unwrap().layer, 1);
        assert!((s.front.unwrap().height_d - (0.5 + 0.8 / 1.5)).abs() < 1e-12);
        assert_eq!(s.max_mach, Some((1.7, 1.5)));
        assert_eq!(s.columns_with_shock, 1);
        assert!((s.column_median_d.unwrap() - (0.5 + 0.9 / 1.9)).abs() < 1e-12);
    }

    #[test]
    fn no_shock_without_a_supersonic_layer() {
        let f = fields(&[vec![(1.0, Some(0.1)), (1.0, Some(0.9))]]);
        let s = shock(&f, 0);
        assert_eq!((s.front, s.columns_with_shock, s.column_median_d), (None, 0, None));
        assert_eq!(s.max_mach, Some((0.9, 1.5)));
    }
}
