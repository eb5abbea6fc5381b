//! Fig. 2's analogue: the snapshot of each run (`snapshot.csv`, the last frame at 1.84π), disks
//! drawn to scale as circles above the bottom: a line for a flat plate, the square wave of a
//! structured bottom. Heights are above the plate surface (the floor of the gaps).

use super::draw::{Figure, d_chart, plot_error};
use super::input::RunData;
use crate::scene::model::{Bottom, Scene};
use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::ops::Range;

/// Most bumps drawn (more would be far narrower than a pixel).
pub const MAX_BUMPS: usize = 10_000;

/// The bumps of a structured bottom as (left, right, height) in d, clipped to the container and
/// to `range` (x in d), at most [`MAX_BUMPS`]; none for other bottoms.
pub fn bumps(scene: &Scene, range: Range<f64>) -> Vec<(f64, f64, f64)> {
    let width = scene.container.width_d;
    let Bottom::Structured { period_d, bump_d, height_d, offset_d, .. } = scene.bottom else { return Vec::new() };
    if period_d.is_nan() || period_d <= 0.0 {
        return Vec::new();
    }
    let (lo, hi) = (range.start.max(0.0), range.end.min(width));
    // The first bump whose right edge can reach `lo`.
    let skip = ((lo - offset_d.rem_euclid(period_d)) / period_d).floor().max(-1.0);
    let first = offset_d.rem_euclid(period_d) + skip * period_d;
    (0..MAX_BUMPS)
        .map(|k| first + k as f64 * period_d)
        .take_while(|&left| left < hi)
        .filter_map(|left| {
            let (a, b) = (left.max(lo), (left + bump_d).min(hi));
            (a < b).then_some((a, b, height_d))
        })
        .collect()
}

/// The snapshots of one or more runs, stacked, at one common scale.
pub struct Fig2<'a> {
    runs: &'a [RunData],
    px_per_d: f64,
    plot_width_px: u32,
    width_d: f64,
    tops_d: Vec<f64>,
}

const PLOT_WIDTH_PX: f64 = 1400.0;

/// Largest total height in pixels of the panels' plot areas: taller snapshots are drawn at a
/// smaller scale (with [`MIN_PLOT_WIDTH_PX`] and at most [`super::MAX_RUNS`] runs, a figure is at
/// most 1470 × 5920 px).
pub const MAX_PLOT_HEIGHT_PX: f64 = 4000.0;

/// Least width of the plot areas in pixels: a snapshot scaled down further is stretched
/// horizontally to it (the disks stay round, their x positions are spread).
pub const MIN_PLOT_WIDTH_PX: f64 = 400.0;

/// Least height of a panel's plot area in pixels (stretched vertically below it).
const MIN_PANEL_PLOT_PX: f64 = 30.0;
const Y_AREA: u32 = 50;
const X_AREA: u32 = 40;
const CAPTION: u32 = 30;
const BOTTOM_D: f64 = 1.5;

impl<'a> Fig2<'a> {
    /// The figure of `runs` (at least one).
    pub fn new(runs: &'a [RunData]) -> Fig2<'a> {
        let width_d = runs.iter().map(|r| r.scene.container.width_d).fold(1.0, f64::max);
        let tops_d: Vec<f64> = runs
            .iter()
            .map(|r| {
                let top = r.snapshot.centres_d.iter().map(|c| c.y).fold(0.0, f64::max) + 1.5;
                let bump =
                    bumps(&r.scene, 0.0..r.scene.container.width_d).iter().map(|b| b.2).fold(0.0, f64::max) + 1.0;
                top.max(bump).max(5.0).min(r.scene.container.height_d + 0.5)
            })
            .collect();
        let heights_d: f64 = tops_d.iter().map(|t| t + BOTTOM_D).sum();
        let px_per_d = (PLOT_WIDTH_PX / width_d).min(MAX_PLOT_HEIGHT_PX / heights_d);
        let plot_width_px = (width_d * px_per_d).max(MIN_PLOT_WIDTH_PX).round() as u32;
        Fig2 { runs, px_per_d, plot_width_px, width_d, tops_d }
    }

    fn panel_height(&self, top_d: f64) -> u32 {
        ((top_d + BOTTOM_D) * self.px_per_d).max(MIN_PANEL_PLOT_PX).round() as u32 + X_AREA + CAPTION + 20
    }

    fn panel<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, run: &RunData, top_d: f64) -> Result<()> {
        let s = &run.snapshot;
        let caption = format!(
            "{}: snapshot at t = {:.4} s, phase {:.2}π ({} disks)",
            run.label,
            s.time_s,
            s.phase_pi,
            s.centres_d.len()
        );
        let ranges = (0.0..self.width_d, -BOTTOM_D..top_d);
        let mut chart = d_chart(area, (&caption, 17), (X_AREA, Y_AREA), ranges, "x (d)")?;
        let wall = RGBColor(110, 110, 110);
        let w = run.scene.container.width_d;
        chart
            .draw_series(std::iter::once(Rectangle::new([(0.0, -BOTTOM_D), (w, 0.0)], wall.filled())))
            .map_err(plot_error)?;
        chart
            .draw_series(
                bumps(&run.scene, 0.0..w)
                    .into_iter()
                    .map(|(a, b, h)| Rectangle::new([(a, 0.0), (b, h)], wall.filled())),
            )
            .map_err(plot_error)?;
        let radius = 0.5 * self.px_per_d;
        let fill = RGBColor(70, 130, 180);
        chart
            .draw_series(s.centres_d.iter().map(|c| Circle::new((c.x, c.y), radius, fill.filled())))
            .map_err(plot_error)?;
        if radius >= 3.0 {
            chart
                .draw_series(
                    s.centres_d.iter().map(|c| Circle::new((c.x, c.y), radius, BLACK.mix(0.6).stroke_width(1))),
                )
                .map_err(plot_error)?;
        }
        Ok(())
    }
}

impl Figure for Fig2<'_> {
    fn size(&self) -> (u32, u32) {
        let height: u32 = self.tops_d.iter().map(|&t| self.panel_height(t)).sum();
        (self.plot_width_px + Y_AREA + 20, height)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let mut rest = root.clone();
        for (run, &top) in self.runs.iter().zip(&self.tops_d) {
            let (area, below) = rest.split_vertically(self.panel_height(top));
            self.panel(&area, run, top)?;
            rest = below;
        }
        Ok(())
    }
}
