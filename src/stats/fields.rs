//! Phase-resolved fields per cell: density, area fraction, mean velocity, temperature, sound
//! speed and Mach number (eqs. 7–10), and the horizontal and vertical temperatures T_x, T_z,
//! built from the pooled moments.

use super::grid::{CellSize, Grid};
use super::moments::Moments;
use super::phase::Phases;
use super::sound::SoundModel;
use crate::math::Vec2;
use crate::scene::model::TemperatureEstimate;
use std::f64::consts::PI;

/// The fields of one (phase, column, layer).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellField {
    /// Phase index k, 0 ≤ k < N_p.
    pub phase: usize,
    /// Phase in units of π.
    pub phase_pi: f64,
    /// Column, counted from the left wall.
    pub column: usize,
    /// Layer, counted from the plate surface.
    pub layer: usize,
    /// Mean number of disks per frame (the paper's density D).
    pub count: f64,
    /// Area fraction ν = count · π r² / cell area.
    pub area_fraction: f64,
    /// Mean velocity v_b in m/s (None for a cell that was always empty).
    pub velocity_m_s: Option<Vec2>,
    /// Temperature T in m²/s² (None for an always empty cell): the mean of T_x and T_z.
    pub temperature_m2_s2: Option<f64>,
    /// (T_x, T_z) in m²/s², the variances of v_x and v_z by the same estimator as T (None for an
    /// always empty cell): how the agitation divides between horizontal and vertical motion.
    pub axis_temperature_m2_s2: Option<Vec2>,
    /// Sound speed c in m/s, finite and ≥ 0 (None for an always empty cell).
    pub sound_speed_m_s: Option<f64>,
    /// Mach number |v_bz − v_p| / c (None where c is unknown or 0, or the count is below
    /// `statistics.mach_min_count`).
    pub mach: Option<f64>,
    /// ν ≥ ν_m: c is a lower bound evaluated just below ν_m (see `sound`).
    pub jammed: bool,
}

/// How the fields are formed from the moments (the scene's `statistics` options).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldOptions {
    /// Pooled or per-frame temperature.
    pub temperature: TemperatureEstimate,
    /// Least mean count per frame of a cell with a Mach number.
    pub mach_min_count: f64,
}

/// Every (phase, column, layer) up to the highest layer that ever held a disk.
#[derive(Debug, Clone, PartialEq)]
pub struct Fields {
    /// Size of the cells.
    pub cell: CellSize,
    /// Number of phases N_p.
    pub phases: usize,
    /// Number of columns.
    pub columns: usize,
    /// Number of layers kept (layers above never held a disk).
    pub layers: usize,
    /// The cells, phase-major, then column, then layer.
    pub cells: Vec<CellField>,
}

impl Fields {
    /// Builds the table from the moments.
    pub fn build(grid: &Grid, phases: &Phases, moments: &Moments, sound: &SoundModel, options: FieldOptions) -> Fields {
        let layers = (0..grid.layers())
            .rev()
            .find(|&k| (0..grid.columns()).any(|i| moments.ever_occupied(i * grid.layers() + k)))
            .map_or(1, |k| k + 1);
        let disk_area_d2 = PI / 4.0;
        let mut cells = Vec::with_capacity(phases.count() * grid.columns() * layers);
        for phase in 0..phases.count() {
            let plate_velocity = moments.plate_velocity(phase);
            for column in 0..grid.columns() {
                for layer in 0..layers {
                    let m = moments.cell(phase, column * grid.layers() + layer);
                    let cell_area_d2 = grid.column_width_d(column) * grid.layer_height_d(layer);
                    let area_fraction = m.count * disk_area_d2 / cell_area_d2;
                    let axis_temperature = match options.temperature {
                        TemperatureEstimate::Pooled => m.pooled_axis_temperature,
                        TemperatureEstimate::PerFrame => m.per_frame_axis_temperature,
                    };
                    let temperature = axis_temperature.map(|t| 0.5 * (t.x + t.y));
                    let sound = temperature.map(|t| sound.sound(t, area_fraction));
                    let c = sound.map(|s| s.speed_m_s);
                    let mach = match (m.mean_velocity, c) {
                        (Some(v), Some(c)) if c > 0.0 && m.count >= options.mach_min_count => {
                            Some(((v.y - plate_velocity) / c).abs())
                        }
                        _ => None,
                    };
                    cells.push(CellField {
                        phase,
                        phase_pi: phases.phase_pi(phase),
                        column,
                        layer,
                        count: m.count,
                        area_fraction,
                        velocity_m_s: m.mean_velocity,
                        temperature_m2_s2: temperature,
                        axis_temperature_m2_s2: axis_temperature,
                        sound_speed_m_s: c,
                        mach,
                        jammed: sound.is_some_and(|s| s.jammed),
                    });
                }
            }
        }
        Fields { cell: grid.cell_size(), phases: phases.count(), columns: grid.columns(), layers, cells }
    }

    /// The cell at (phase, column, layer); None out of range (layers from `self.layers` on were
    /// never occupied).
    pub fn get(&self, phase: usize, column: usize, layer: usize) -> Option<&CellField> {
        let inside = phase < self.phases && column < self.columns && layer < self.layers;
        inside.then(|| &self.cells[(phase * self.columns + column) * self.layers + layer])
    }
}
