//! Fig. 1's analogue: one wavelength of the cell fields at the phases 1.36π, 1.84π, 2.00π and
//! 2.40π (the nearest phase bins): area fraction ν shaded with the mean velocity relative to the
//! plate, v_b − v_p ẑ, as arrows (the frame the grid and the Mach number use); and the Mach
//! number shaded (blue subsonic, white sonic, red supersonic) with the shock front of
//! `stats::shocks` (all columns) dashed.

use super::draw::{ColorMap, FONT, Figure, NO_DATA, colorbar, d_chart, plot_error};
use super::fig2::bumps;
use super::input::RunData;
use crate::scene::model::Drive;
use crate::stats::fields::CellField;
use crate::stats::phase::Phases;
use crate::stats::shocks::shock;
use crate::stats::snapshot::nearest_phase;
use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::ops::Range;

/// The paper's four phases, in units of π.
pub const PHASES_PI: [f64; 4] = [1.36, 1.84, 2.00, 2.40];

/// λ in d when the run has none (the paper's flat-bottom value).
pub const FALLBACK_WAVELENGTH_D: f64 = 46.0;

/// Cells with fewer disks per frame than this get no arrow (their mean velocity is noise).
pub const ARROW_MIN_COUNT: f64 = 0.2;

/// Length in d of the longest arrow.
pub const ARROW_D: f64 = 2.0;

/// Which of the two figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// ν shading and velocity arrows.
    DensityVelocity,
    /// Ma shading and the shock front.
    Mach,
}

/// One of Fig. 1's figures for one run.
pub struct Fig1<'a> {
    run: &'a RunData,
    kind: Kind,
    phases: Vec<usize>,
    columns: Range<usize>,
    layers: usize,
    speed_ref: f64,
    panel_px: (u32, u32),
}

const PANEL_WIDTH_PX: u32 = 360;
const Y_AREA: u32 = 45;
const X_AREA: u32 = 40;
const CAPTION: u32 = 30;
const TITLE: u32 = 36;
const BAR_WIDTH: u32 = 110;

/// Plate velocity at phase `phase_pi` (units of π).
pub fn plate_velocity(run: &RunData, phase_pi: f64) -> f64 {
    match run.scene.drive {
        Drive::Sine { frequency_hz, gamma } => {
            let omega = 2.0 * std::f64::consts::PI * frequency_hz;
            gamma * run.scene.gravity_m_s2 / omega * (std::f64::consts::PI * phase_pi).cos()
        }
        Drive::Fixed { .. } => 0.0,
    }
}

impl<'a> Fig1<'a> {
    /// The figure over one wavelength (`wavelength_d`, else the run's λ from C_xx, else
    /// [`FALLBACK_WAVELENGTH_D`]) starting at column `start` (moved left if it does not fit).
    pub fn new(run: &'a RunData, kind: Kind, start: usize, wavelength_d: Option<f64>) -> Fig1<'a> {
        let f = &run.fields;
        let sampling = &run.scene.sampling;
        let bins = Phases::new(1.0, sampling.frames_per_period as usize, sampling.period_cycles);
        let phases: Vec<usize> = PHASES_PI.iter().map(|&p| nearest_phase(&bins, p).min(f.phases - 1)).collect();
        let lambda = wavelength_d.or(run.wavelength_d).unwrap_or(FALLBACK_WAVELENGTH_D);
        let width = ((lambda / f.cell.width_d).round() as usize).max(4).min(f.columns);
        let start = start.min(f.columns - width);
        let columns = start..start + width;
        let cells = || {
            phases
                .iter()
                .flat_map(|&k| columns.clone().flat_map(move |i| (0..f.layers).filter_map(move |j| f.get(k, i, j))))
        };
        // The highest layer whose area fraction, averaged over the window, reaches 0.05; at least
        // 8 d are drawn.
        let top = phases
            .iter()
            .flat_map(|&k| (0..f.layers).map(move |j| (k, j)))
            .filter(|&(k, j)| {
                let nu: f64 = columns.clone().filter_map(|i| f.get(k, i, j)).map(|c| c.area_fraction).sum();
                nu >= 0.05 * width as f64
            })
            .map(|(_, j)| j + 1)
            .max()
            .unwrap_or(0);
        let least = (8.0 / f.cell.height_d).ceil() as usize;
        let layers = (top + 2).max(least).min(f.layers.max(least));
        let speed_ref = cells()
            .filter(|c| c.count >= ARROW_MIN_COUNT)
            .filter_map(|c| relative_velocity(run, c).map(|(x, z)| x.hypot(z)))
            .fold(0.0, f64::max);
        let px_per_d = f64::from(PANEL_WIDTH_PX) / (f.cell.width_d * width as f64);
        let plot_height = (layers as f64 * f.cell.height_d * px_per_d).round() as u32;
        Fig1 {
            run,
            kind,
            phases,
            columns,
            layers,
            speed_ref,
            panel_px: (PANEL_WIDTH_PX + Y_AREA + 20, plot_height + X_AREA + CAPTION + 20),
        }
    }

    /// The phase indices drawn.
    pub fn phases(&self) -> &[usize] {
        &self.phases
    }

    fn map(&self) -> ColorMap {
        match self.kind {
            Kind::DensityVelocity => ColorMap::Density { max: 0.82 },
            Kind::Mach => ColorMap::Mach { max: 3.0 },
        }
    }

    fn title(&self) -> String {
        let name = &self.run.label;
        match self.kind {
            Kind::DensityVelocity => format!(
                "{name}: area fraction ν and v_b − v_plate (arrow {ARROW_D} d = {:.3} m/s), columns {}–{}",
                self.speed_ref, self.columns.start, self.columns.end
            ),
            Kind::Mach => format!(
                "{name}: Mach number |v_bz − v_plate|/c, dashed: shock front (Ma = 1 rising), columns {}–{}",
                self.columns.start, self.columns.end
            ),
        }
    }

    fn panel<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, phase: usize) -> Result<()> {
        let f = &self.run.fields;
        let phase_pi = f.get(phase, 0, 0).map_or(0.0, |c| c.phase_pi);
        let (c0, c1) = (self.columns.start as f64, self.columns.end as f64);
        let caption = format!("phase {phase_pi:.2}π");
        let (w, h) = (f.cell.width_d, f.cell.height_d);
        let ranges = (c0..c1, 0.0..self.layers as f64 * h);
        let x_label = format!("L ({w} d columns)");
        let mut chart = d_chart(area, (&caption, 18), (X_AREA, Y_AREA), ranges, &x_label)?;
        let map = self.map();
        let cells: Vec<&CellField> = self
            .columns
            .clone()
            .flat_map(|i| (0..self.layers.min(f.layers)).filter_map(move |j| f.get(phase, i, j)))
            .collect();
        chart
            .draw_series(cells.iter().map(|c| {
                let color = match self.kind {
                    Kind::DensityVelocity => map.color(c.area_fraction),
                    Kind::Mach => match c.mach {
                        Some(ma) => map.color(ma),
                        None if c.count > 0.0 => NO_DATA,
                        None => WHITE,
                    },
                };
                let (x, z) = (c.column as f64, c.layer as f64 * h);
                Rectangle::new([(x, z), (x + 1.0, z + h)], color.filled())
            }))
            .map_err(plot_error)?;
        // The bumps of a structured bottom, x in the columns' units.
        let gray = RGBColor(150, 150, 150);
        chart
            .draw_series(bumps(&self.run.scene).into_iter().filter_map(|(a, b, h)| {
                let (a, b) = ((a / w).max(c0), (b / w).min(c1));
                (a < b).then(|| Rectangle::new([(a, 0.0), (b, h)], gray.filled()))
            }))
            .map_err(plot_error)?;
        match self.kind {
            Kind::DensityVelocity if self.speed_ref > 0.0 => {
                let scale = ARROW_D / self.speed_ref;
                for c in cells.iter().filter(|c| c.count >= ARROW_MIN_COUNT) {
                    let Some((vx, vz)) = relative_velocity(self.run, c) else { continue };
                    let (x, z) = (w * (c.column as f64 + 0.5), f.cell.layer_centre_d(c.layer));
                    let (dx, dz) = (vx * scale, vz * scale);
                    let tip = (x + dx, z + dz);
                    let len = dx.hypot(dz);
                    let to_plot = |(x, z): (f64, f64)| (x / w, z);
                    chart
                        .draw_series(std::iter::once(PathElement::new(vec![to_plot((x, z)), to_plot(tip)], BLACK)))
                        .map_err(plot_error)?;
                    if len > 1e-3 {
                        let head = (0.35 * len).min(0.7);
                        let (ux, uz) = (dx / len, dz / len);
                        let side = |s: f64| {
                            let (c, sn) = (0.42f64.cos(), s * 0.42f64.sin());
                            let (rx, rz) = (ux * c - uz * sn, ux * sn + uz * c);
                            to_plot((tip.0 - head * rx, tip.1 - head * rz))
                        };
                        chart
                            .draw_series(std::iter::once(PathElement::new(
                                vec![side(1.0), to_plot(tip), side(-1.0)],
                                BLACK,
                            )))
                            .map_err(plot_error)?;
                    }
                }
            }
            Kind::Mach => {
                if let Some(front) = shock(f, phase).front {
                    let z = front.height_d;
                    chart
                        .draw_series(DashedLineSeries::new(vec![(c0, z), (c1, z)], 8, 5, BLACK.stroke_width(2)))
                        .map_err(plot_error)?;
                }
            }
            Kind::DensityVelocity => {}
        }
        Ok(())
    }
}

/// v_b − v_p ẑ of a cell (m/s), if it has a mean velocity.
fn relative_velocity(run: &RunData, c: &CellField) -> Option<(f64, f64)> {
    c.velocity_m_s.map(|v| (v.x, v.y - plate_velocity(run, c.phase_pi)))
}

impl Figure for Fig1<'_> {
    fn size(&self) -> (u32, u32) {
        (4 * self.panel_px.0 + BAR_WIDTH, self.panel_px.1 + TITLE)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let root = root.titled(&self.title(), (FONT, 17)).map_err(plot_error)?;
        let (panels, bar) = root.split_horizontally(4 * self.panel_px.0);
        for (area, &phase) in panels.split_evenly((1, 4)).iter().zip(&self.phases) {
            self.panel(area, phase)?;
        }
        let label = match self.kind {
            Kind::DensityVelocity => "ν",
            Kind::Mach => "Ma",
        };
        colorbar(&bar, self.map(), label)
    }
}
