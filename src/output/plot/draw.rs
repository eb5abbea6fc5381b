//! Shared drawing helpers: the embedded font, PNG + SVG output, colour maps and colour bars.

use anyhow::{Result, anyhow};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Once;

/// DejaVu Sans (Bitstream Vera licence, `assets/fonts/DejaVuSans-LICENSE.txt`), embedded so
/// that no system font is needed.
const FONT_BYTES: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

/// The family name the embedded font is registered under.
pub const FONT: &str = "vibrobed-sans";

/// Registers the embedded font with plotters (once).
pub fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES)
            .unwrap_or_else(|_| panic!("the embedded font is a valid TTF"));
    });
}

/// A plotters failure as an error.
pub fn plot_error<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("plotting failed: {e:?}")
}

/// Draws the legend of `chart`'s labelled series at `position`: a white box with a black
/// border, text in the embedded font of `size` px.
pub fn draw_legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
    size: u32,
) -> Result<()> {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT, size))
        .draw()
        .map_err(plot_error)
}

/// (lo, hi) of the finite `values` padded by 5 % each way, or about 0 (±1) without a spread.
pub fn padded_span(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) =
        values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    let (lo, hi) = if lo < hi { (lo, hi) } else { (lo.min(0.0) - 1.0, hi.max(0.0) + 1.0) };
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// Something drawn the same way on any backend.
pub trait Figure {
    /// Size in pixels.
    fn size(&self) -> (u32, u32);
    /// Draws onto the (white) root area.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>;
}

/// Writes `stem.png` and `stem.svg`; returns both paths.
pub fn save(stem: &Path, figure: &impl Figure) -> Result<[PathBuf; 2]> {
    register_font();
    let png = stem.with_extension("png");
    let svg = stem.with_extension("svg");
    {
        let root = BitMapBackend::new(&png, figure.size()).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        figure.draw(&root)?;
        root.present().map_err(plot_error)?;
    }
    {
        let root = SVGBackend::new(&svg, figure.size()).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        figure.draw(&root)?;
        root.present().map_err(plot_error)?;
    }
    Ok([png, svg])
}

fn mix(a: (f64, f64, f64), b: (f64, f64, f64), t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let c = |x: f64, y: f64| (x + (y - x) * t).round().clamp(0.0, 255.0) as u8;
    RGBColor(c(a.0, b.0), c(a.1, b.1), c(a.2, b.2))
}

/// A colour map over a value range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ColorMap {
    /// White (0) to dark blue (`max`): area fraction.
    Density {
        /// Value drawn darkest.
        max: f64,
    },
    /// Blue (0) to white (1) to red (`max` and above): Mach number, sonic cells white.
    Mach {
        /// Value drawn reddest.
        max: f64,
    },
}

/// Colour of cells without a value.
pub const NO_DATA: RGBColor = RGBColor(225, 225, 225);

impl ColorMap {
    /// The colour of `value`.
    pub fn color(&self, value: f64) -> RGBColor {
        const WHITE_: (f64, f64, f64) = (255.0, 255.0, 255.0);
        match *self {
            ColorMap::Density { max } => mix(WHITE_, (8.0, 48.0, 107.0), value / max),
            ColorMap::Mach { max } => {
                if value <= 1.0 {
                    mix((33.0, 102.0, 172.0), WHITE_, value)
                } else {
                    mix(WHITE_, (178.0, 24.0, 43.0), (value - 1.0) / (max - 1.0))
                }
            }
        }
    }

    /// The range drawn on a colour bar.
    pub fn range(&self) -> (f64, f64) {
        match *self {
            ColorMap::Density { max } | ColorMap::Mach { max } => (0.0, max),
        }
    }
}

/// A vertical colour bar for `map` in `area`, labelled `label`.
pub fn colorbar<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, map: ColorMap, label: &str) -> Result<()> {
    let (lo, hi) = map.range();
    let mut chart = ChartBuilder::on(area)
        .margin_top(40)
        .margin_bottom(50)
        .margin_right(10)
        .y_label_area_size(45)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .disable_x_axis()
        .disable_y_mesh()
        .y_desc(label)
        .y_labels(6)
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .draw()
        .map_err(plot_error)?;
    let steps = 100;
    let step = (hi - lo) / steps as f64;
    chart
        .draw_series((0..steps).map(|k| {
            let v = lo + step * k as f64;
            Rectangle::new([(0.0, v), (1.0, v + step)], map.color(v + 0.5 * step).filled())
        }))
        .map_err(plot_error)?;
    Ok(())
}

/// Distinct colours for overlaid runs.
pub const SERIES_COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

/// A chart over (x, z) in diameters with plain axes (no grid), as the field and snapshot panels
/// draw it: the caption, label areas `label_px` = (x axis, y axis) in pixels, `x_desc` under it.
pub fn d_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: (&str, u32),
    label_px: (u32, u32),
    ranges: (Range<f64>, Range<f64>),
    x_desc: &str,
) -> Result<ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>> {
    let mut chart = ChartBuilder::on(area)
        .caption(caption.0, (FONT, caption.1))
        .margin(10)
        .x_label_area_size(label_px.0)
        .y_label_area_size(label_px.1)
        .build_cartesian_2d(ranges.0, ranges.1)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(x_desc)
        .y_desc("z (d)")
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .draw()
        .map_err(plot_error)?;
    Ok(chart)
}
