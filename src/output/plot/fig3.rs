//! Fig. 3's analogue: C_xx(L) (eq. 11) and its fluctuation part C_xx_fluct of one or more runs,
//! overlaid, for 0 < L ≤ W/2, with each run's λ (summary.json `wavelength_d`), 2λ and 3λ dashed;
//! a structured-bottom run adds the C_xx of its disks above the bumps, in a lighter shade.

use super::draw::{FONT, Figure, SERIES_COLORS, draw_legend, padded_span, plot_error};
use super::input::RunData;
use anyhow::Result;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// One C_xx curve: its bins (L, C_xx, C_xx_fluct), its λ, and whether it counts only the disks
/// above the bumps.
struct Curve<'a> {
    bins: &'a [(f64, f64, f64)],
    wavelength_d: Option<f64>,
    above: bool,
}

/// The correlation figure.
pub struct Fig3<'a> {
    runs: &'a [RunData],
}

impl<'a> Fig3<'a> {
    /// The figure of `runs` (at least one).
    pub fn new(runs: &'a [RunData]) -> Fig3<'a> {
        Fig3 { runs }
    }

    fn max_lag(&self) -> f64 {
        self.runs.iter().map(|r| r.scene.container.width_d / 2.0).fold(1.0, f64::max)
    }

    /// The curves of a run: C_xx of all disks, then (structured bottom) of those above the bumps.
    fn curves(run: &RunData) -> Vec<Curve<'_>> {
        let mut curves = vec![Curve { bins: &run.correlation, wavelength_d: run.wavelength_d, above: false }];
        if let Some(above) = &run.correlation_above {
            curves.push(Curve { bins: &above.correlation, wavelength_d: above.wavelength_d, above: true });
        }
        curves
    }

    fn points(correlation: &[(f64, f64, f64)], which: usize, max_lag: f64) -> Vec<(f64, f64)> {
        correlation
            .iter()
            .filter(|c| c.0 > 0.0 && c.0 <= max_lag)
            .map(|&(l, c, f)| (l, if which == 0 { c } else { f }))
            .collect()
    }

    /// λ, 2λ and 3λ (those up to the largest lag) as dashed verticals from `lo` to `hi`.
    fn multiples<DB: DrawingBackend>(
        chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
        wavelength: Option<f64>,
        (lo, hi, max_lag): (f64, f64, f64),
        color: RGBAColor,
    ) -> Result<()> {
        let Some(lambda) = wavelength else { return Ok(()) };
        for l in (1..=3).map(|n| n as f64 * lambda).filter(|&l| l <= max_lag) {
            chart
                .draw_series(DashedLineSeries::new(vec![(l, lo), (l, hi)], 6, 5, color.stroke_width(1)))
                .map_err(plot_error)?;
        }
        Ok(())
    }

    fn panel<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, which: usize) -> Result<()> {
        let max_lag = self.max_lag();
        let values: Vec<f64> = self
            .runs
            .iter()
            .flat_map(Self::curves)
            .flat_map(|c| Self::points(c.bins, which, max_lag))
            .map(|p| p.1)
            .collect();
        let (lo, hi) = padded_span(values.into_iter());
        let (title, y) = if which == 0 {
            ("C_xx(L), eq. 11 (1 for uniform disks)", "C_xx")
        } else {
            ("C_xx_fluct(L): the density fluctuation part (λ from its first peak)", "C_xx_fluct")
        };
        let mut chart = ChartBuilder::on(area)
            .caption(title, (FONT, 18))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..max_lag, lo..hi)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .light_line_style(WHITE.mix(0.0))
            .x_desc("L (d)")
            .y_desc(y)
            .x_label_formatter(&|v| format!("{v:.0}"))
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 16))
            .draw()
            .map_err(plot_error)?;
        if which == 1 {
            chart.draw_series(LineSeries::new(vec![(0.0, 0.0), (max_lag, 0.0)], BLACK.mix(0.4))).map_err(plot_error)?;
        }
        for (k, run) in self.runs.iter().enumerate() {
            for curve in Self::curves(run) {
                let base = SERIES_COLORS[k % SERIES_COLORS.len()];
                let color = if curve.above { base.mix(0.45) } else { base.to_rgba() };
                let name =
                    if curve.above { format!("{}, disks above the bumps", run.label) } else { run.label.clone() };
                let label = match curve.wavelength_d {
                    Some(l) => format!("{name} (λ = {l:.1} d)"),
                    None => format!("{name} (no λ)"),
                };
                chart
                    .draw_series(LineSeries::new(Self::points(curve.bins, which, max_lag), color.stroke_width(2)))
                    .map_err(plot_error)?
                    .label(label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
                Self::multiples(&mut chart, curve.wavelength_d, (lo, hi, max_lag), color)?;
            }
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight, 14)
    }
}

impl Figure for Fig3<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 800)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let areas = root.split_evenly((2, 1));
        self.panel(&areas[0], 0)?;
        self.panel(&areas[1], 1)
    }
}
