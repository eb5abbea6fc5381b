//! Fig. 1's analogue: one wavelength of the cell fields at the phases 1.36π, 1.84π, 2.00π and
//! 2.40π (the nearest phase bins): area fraction ν shaded with the mean velocity relative to the
//! plate, v_b − v_p ẑ, as arrows (the frame the grid and the Mach number use); and the Mach
//! number shaded (blue subsonic, white sonic, red supersonic) with the shock front of
//! `stats::shocks` (all columns) dashed.

use super::draw::{ColorMap, FONT, Figure, NO_DATA, colorbar, d_chart, plot_error};
use super::fig2::bumps;
use super::input::{FieldRequest, RunData};
use crate::scene::model::{Drive, Scene};
use crate::stats::fields::CellField;
use crate::stats::grid::CellSize;
use crate::stats::phase::Phases;
use crate::stats::snapshot::nearest_phase;
use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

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
    layers: usize,
    clipped: bool,
    speed_ref: f64,
    panel_px: (u32, u32),
}

const PANEL_WIDTH_PX: u32 = 360;
const Y_AREA: u32 = 45;
const X_AREA: u32 = 40;
const CAPTION: u32 = 30;
const TITLE: u32 = 36;
const BAR_WIDTH: u32 = 110;

/// Largest height in pixels of a panel's plot area: the layers drawn are clipped to it (at the
/// window's scale, 7.8 px/d for the default 46 d window: 307 d). A figure is then at most
/// 1810 × 2526 px.
pub const MAX_PLOT_HEIGHT_PX: u32 = 2400;

/// Least height in pixels of a panel's plot area (a wide window of low layers is stretched to it).
const MIN_PLOT_HEIGHT_PX: u32 = 60;

/// Most cells of `fields.csv` kept and drawn for the four panels (about 130 bytes each in memory,
/// 100 in the SVG); the layers kept are cut to fit.
pub const MAX_KEPT_CELLS: usize = 400_000;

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

/// Pixels per d of the panels of a window `columns` cells wide.
fn px_per_d(cell: CellSize, columns: usize) -> f64 {
    f64::from(PANEL_WIDTH_PX) / (cell.width_d * columns as f64)
}

/// The cells Fig. 1 draws of a run of `scene` whose grid has `columns` columns: the phase bins
/// nearest [`PHASES_PI`]; one wavelength (`wavelength_d`, else the run's λ `run_wavelength_d`, else
/// [`FALLBACK_WAVELENGTH_D`]) of columns from column `start` (moved left if it does not fit);
/// as many layers as [`MAX_PLOT_HEIGHT_PX`] and [`MAX_KEPT_CELLS`] allow.
pub fn request(
    scene: &Scene,
    columns: usize,
    start: usize,
    wavelength_d: Option<f64>,
    run_wavelength_d: Option<f64>,
) -> FieldRequest {
    let sampling = &scene.sampling;
    let bins = Phases::new(1.0, sampling.frames_per_period as usize, sampling.period_cycles);
    let phases = PHASES_PI.iter().map(|&p| nearest_phase(&bins, p)).collect();
    let cell = CellSize { width_d: scene.statistics.cell_width_d, height_d: scene.statistics.cell_height_d };
    let lambda = wavelength_d.or(run_wavelength_d).unwrap_or(FALLBACK_WAVELENGTH_D);
    let columns = columns.max(1);
    let width = ((lambda / cell.width_d).round() as usize).max(4).min(columns);
    let start = start.min(columns - width);
    let by_pixels = (f64::from(MAX_PLOT_HEIGHT_PX) / (cell.height_d * px_per_d(cell, width))).floor() as usize;
    let by_memory = MAX_KEPT_CELLS / (PHASES_PI.len() * width);
    FieldRequest { phases, columns: start..start + width, layers: by_pixels.min(by_memory).max(1) }
}

impl<'a> Fig1<'a> {
    /// The figure of the window `run.fields` was read for (see [`request`]).
    pub fn new(run: &'a RunData, kind: Kind) -> Fig1<'a> {
        let f = &run.fields;
        let width = f.request.columns.len();
        // The highest layer whose area fraction, averaged over the window, reaches 0.05; at least
        // 8 d are drawn, and at most the layers kept.
        let top = f
            .window_nu
            .iter()
            .flat_map(|layers| layers.iter().enumerate().filter(|(_, nu)| **nu >= 0.05 * width as f64))
            .map(|(j, _)| j + 1)
            .max()
            .unwrap_or(0);
        let least = (8.0 / f.cell.height_d).ceil() as usize;
        let wanted = (top + 2).max(least).min(f.layers.max(least));
        let layers = wanted.min(f.request.layers);
        let clipped = (top + 2).min(f.layers) > layers;
        let speed_ref = (0..f.request.phases.len())
            .flat_map(|s| f.request.columns.clone().flat_map(move |i| (0..layers).filter_map(move |j| f.get(s, i, j))))
            .filter(|c| c.count >= ARROW_MIN_COUNT)
            .filter_map(|c| relative_velocity(run, c).map(|(x, z)| x.hypot(z)))
            .fold(0.0, f64::max);
        let plot_height = (layers as f64 * f.cell.height_d * px_per_d(f.cell, width))
            .round()
            .clamp(f64::from(MIN_PLOT_HEIGHT_PX), f64::from(MAX_PLOT_HEIGHT_PX)) as u32;
        Fig1 {
            run,
            kind,
            layers,
            clipped,
            speed_ref,
            panel_px: (PANEL_WIDTH_PX + Y_AREA + 20, plot_height + X_AREA + CAPTION + 20),
        }
    }

    /// The phase indices drawn.
    pub fn phases(&self) -> &[usize] {
        &self.run.fields.request.phases
    }

    fn map(&self) -> ColorMap {
        match self.kind {
            Kind::DensityVelocity => ColorMap::Density { max: 0.82 },
            Kind::Mach => ColorMap::Mach { max: 3.0 },
        }
    }

    fn title(&self) -> String {
        let name = &self.run.label;
        let columns = &self.run.fields.request.columns;
        let clipped = if self.clipped {
            format!(" (drawn up to z = {} d)", self.layers as f64 * self.run.fields.cell.height_d)
        } else {
            String::new()
        };
        let title = match self.kind {
            Kind::DensityVelocity => format!(
                "{name}: area fraction ν and v_b − v_plate (arrow {ARROW_D} d = {:.3} m/s), columns {}–{}",
                self.speed_ref, columns.start, columns.end
            ),
            Kind::Mach => format!(
                "{name}: Mach number |v_bz − v_plate|/c, dashed: shock front (Ma = 1 rising), columns {}–{}",
                columns.start, columns.end
            ),
        };
        title + &clipped
    }

    fn panel<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, slot: usize) -> Result<()> {
        let f = &self.run.fields;
        let phase_pi = f.phase_pi[slot];
        let columns = f.request.columns.clone();
        let (c0, c1) = (columns.start as f64, columns.end as f64);
        let caption = format!("phase {phase_pi:.2}π");
        let (w, h) = (f.cell.width_d, f.cell.height_d);
        let ranges = (c0..c1, 0.0..self.layers as f64 * h);
        let x_label = format!("L ({w} d columns)");
        let mut chart = d_chart(area, (&caption, 18), (X_AREA, Y_AREA), ranges, &x_label)?;
        let map = self.map();
        let cells: Vec<&CellField> =
            columns.flat_map(|i| (0..self.layers).filter_map(move |j| f.get(slot, i, j))).collect();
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
            .draw_series(bumps(&self.run.scene, c0 * w..c1 * w).into_iter().filter_map(|(a, b, h)| {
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
                if let Some(front) = f.fronts[slot] {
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
        for (slot, area) in panels.split_evenly((1, 4)).iter().enumerate().take(self.phases().len()) {
            self.panel(area, slot)?;
        }
        let label = match self.kind {
            Kind::DensityVelocity => "ν",
            Kind::Mach => "Ma",
        };
        colorbar(&bar, self.map(), label)
    }
}
