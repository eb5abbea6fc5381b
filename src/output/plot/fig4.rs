//! Fig. 4 (not one of the paper's): the horizontal and vertical temperatures T_x, T_z through the
//! sampling period, to test the paper's claim that after the impact "vertical kinetic energy is
//! transferred into horizontal motion". Top, the plate's height; middle, T_x (solid) and T_z
//! (dashed), count-weighted over the bed; bottom, T_x / T_z of the bottom, middle and top third
//! of the disks (darkest at the bottom), with 1 (isotropy) dashed. Runs overlaid by colour; runs
//! whose `fields.csv` has no T_x, T_z are left out.

use super::draw::{FONT, Figure, SERIES_COLORS, draw_legend, padded_span, plot_error};
use super::input::{AxisTemperatures, BANDS, RunData};
use crate::math::Vec2;
use crate::physics::effects::plate_at;
use anyhow::Result;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// Names of the thirds, from the plate up.
const BAND_NAMES: [&str; BANDS] = ["bottom third", "middle third", "top third"];

/// The temperature figure.
pub struct Fig4<'a> {
    runs: Vec<(&'a RunData, &'a AxisTemperatures)>,
    colors: Vec<RGBColor>,
}

impl<'a> Fig4<'a> {
    /// The figure of those `runs` that have T_x and T_z; None if none has.
    pub fn new(runs: &'a [RunData]) -> Option<Fig4<'a>> {
        let (runs, colors): (Vec<_>, Vec<_>) = runs
            .iter()
            .enumerate()
            .filter_map(|(k, r)| {
                r.fields.axis_temperatures.as_ref().map(|t| ((r, t), SERIES_COLORS[k % SERIES_COLORS.len()]))
            })
            .unzip();
        (!runs.is_empty()).then_some(Fig4 { runs, colors })
    }

    /// The largest phase of any run, in π.
    fn max_phase(&self) -> f64 {
        self.runs.iter().map(|(r, _)| 2.0 * f64::from(r.scene.sampling.period_cycles)).fold(1.0, f64::max)
    }

    /// A line of `value` at each phase of `t` where it has one, closed over the period (the
    /// first phase repeated at its end).
    fn series(run: &RunData, t: &AxisTemperatures, value: impl Fn(usize) -> Option<f64>) -> Vec<(f64, f64)> {
        let end = 2.0 * f64::from(run.scene.sampling.period_cycles);
        let mut points: Vec<(f64, f64)> =
            (0..t.phases()).filter_map(|k| value(k).map(|v| (t.phase_pi[k], v))).collect();
        if let Some(&(0.0, v)) = points.first() {
            points.push((end, v));
        }
        points
    }

    fn chart<'b, DB: DrawingBackend>(
        &self,
        area: &'b DrawingArea<DB, Shift>,
        title: &str,
        y_desc: &str,
        (lo, hi): (f64, f64),
        decimals: usize,
    ) -> Result<ChartContext<'b, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>> {
        let mut chart = ChartBuilder::on(area)
            .caption(title, (FONT, 17))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..self.max_phase(), lo..hi)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .light_line_style(WHITE.mix(0.0))
            .x_desc("phase (π)")
            .y_desc(y_desc)
            .x_label_formatter(&|v| format!("{v:.1}"))
            .y_label_formatter(&|v| format!("{v:.decimals$}"))
            .label_style((FONT, 13))
            .axis_desc_style((FONT, 15))
            .draw()
            .map_err(plot_error)?;
        Ok(chart)
    }

    fn plate<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let curves: Vec<Vec<(f64, f64)>> = self
            .runs
            .iter()
            .map(|(run, _)| {
                let end = 2.0 * f64::from(run.scene.sampling.period_cycles);
                (0..=400)
                    .map(|k| {
                        let phase = end * k as f64 / 400.0;
                        let time = 0.5 * phase * run.scene.drive.period_s();
                        (phase, plate_at(&run.scene, time).0 / run.scene.disks.diameter_m)
                    })
                    .collect()
            })
            .collect();
        let range = padded_span(curves.iter().flatten().map(|p| p.1));
        let mut chart = self.chart(area, "plate height", "z_p (d)", range, 0)?;
        for (curve, color) in curves.into_iter().zip(&self.colors) {
            chart.draw_series(LineSeries::new(curve, color.stroke_width(2))).map_err(plot_error)?;
        }
        Ok(())
    }

    fn temperatures<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let lines: Vec<[Vec<(f64, f64)>; 2]> = self
            .runs
            .iter()
            .map(|&(run, t)| [0, 1].map(|axis| Self::series(run, t, |k| t.bed(k).map(|v| v[axis]))))
            .collect();
        let range = padded_span(lines.iter().flatten().flatten().map(|p| p.1));
        let mut chart =
            self.chart(area, "T_x (solid) and T_z (dashed) of the bed, count-weighted", "T (m²/s²)", range, 4)?;
        for ((&(run, _), [x, z]), &color) in self.runs.iter().zip(lines).zip(&self.colors) {
            let style = color.stroke_width(2);
            chart
                .draw_series(LineSeries::new(x, style))
                .map_err(plot_error)?
                .label(format!("{}: T_x", run.label))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
            chart
                .draw_series(DashedLineSeries::new(z, 6, 4, style))
                .map_err(plot_error)?
                .label(format!("{}: T_z", run.label))
                .legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (7, 0)], style)
                        + PathElement::new(vec![(13, 0), (20, 0)], style)
                });
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight, 13)
    }

    fn anisotropy<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let ratio = |v: Vec2| (v.y > 0.0).then(|| v.x / v.y);
        let lines: Vec<Vec<Vec<(f64, f64)>>> = self
            .runs
            .iter()
            .map(|&(run, t)| {
                (0..BANDS).map(|band| Self::series(run, t, |k| t.bands(k)[band].and_then(ratio))).collect()
            })
            .collect();
        let (lo, hi) = padded_span(lines.iter().flatten().flatten().map(|p| p.1).chain([1.0]));
        let mut chart =
            self.chart(area, "T_x / T_z by thirds of the disks, from the plate up", "T_x / T_z", (lo, hi), 1)?;
        chart
            .draw_series(DashedLineSeries::new(
                vec![(0.0, 1.0), (self.max_phase(), 1.0)],
                6,
                5,
                BLACK.mix(0.5).stroke_width(1),
            ))
            .map_err(plot_error)?;
        for ((&(run, _), bands), &color) in self.runs.iter().zip(lines).zip(&self.colors) {
            for (band, line) in bands.into_iter().enumerate() {
                let style = color.mix(1.0 - 0.3 * band as f64).stroke_width(2);
                chart
                    .draw_series(LineSeries::new(line, style))
                    .map_err(plot_error)?
                    .label(format!("{}: {}", run.label, BAND_NAMES[band]))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
            }
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight, 13)
    }
}

impl Figure for Fig4<'_> {
    fn size(&self) -> (u32, u32) {
        (1100, 1000)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let (top, rest) = root.split_vertically(200);
        let (middle, bottom) = rest.split_vertically(400);
        self.plate(&top)?;
        self.temperatures(&middle)?;
        self.anisotropy(&bottom)
    }
}
