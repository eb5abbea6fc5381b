//! A grid of line and scatter panels on linear or logarithmic axes, saved as PNG and SVG with
//! the embedded font: for studies whose figures are curves and markers (the collapse studies).

use super::draw::{FONT, Figure, draw_legend, plot_error};
use anyhow::Result;
use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// How a series is drawn: a solid or dashed line, or one of the point markers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Style {
    /// A solid line through the points.
    Line,
    /// A dashed line through the points.
    Dashed,
    /// Filled circles of radius 3 px.
    Points,
    /// Filled circles of radius 2 px (many points, as in a snapshot).
    Dots,
    /// Open circles of radius 5 px.
    Hollow,
    /// Diagonal crosses.
    Cross,
    /// Open triangles.
    Triangle,
    /// Open squares.
    Square,
    /// Open diamonds.
    Diamond,
    /// Upright plus signs.
    Plus,
}

/// One set of points drawn in one colour and style; a label puts it in the panel's legend
/// (an empty label keeps it out, a labelled series without points is a legend entry alone).
#[derive(Debug, Clone)]
pub struct Series {
    /// The legend text, empty for none.
    pub label: String,
    /// The colour of its line or markers.
    pub color: RGBColor,
    /// How it is drawn.
    pub style: Style,
    /// The data points (x, y); those outside the panel's ranges are left out.
    pub points: Vec<(f64, f64)>,
}

impl Series {
    /// A series of `points` drawn as `style` in `color`, labelled `label` (empty for no legend).
    pub fn new(label: &str, color: RGBColor, style: Style, points: Vec<(f64, f64)>) -> Self {
        Series { label: label.into(), color, style, points }
    }

    /// The same series without a legend entry, for a panel repeating another's series.
    pub fn unlabelled(self) -> Self {
        Series { label: String::new(), ..self }
    }
}

/// One axis of a panel: its description, its range and whether it is logarithmic.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The text under (x) or beside (y) the axis.
    pub label: String,
    /// The range shown, (low, high); low > 0 on a logarithmic axis.
    pub range: (f64, f64),
    /// Logarithmic (ticks at powers of ten) rather than linear.
    pub log: bool,
}

impl Axis {
    /// A linear axis over `range`.
    pub fn linear(label: &str, range: (f64, f64)) -> Self {
        Axis { label: label.into(), range, log: false }
    }

    /// A logarithmic axis over `range` (both ends > 0).
    pub fn log(label: &str, range: (f64, f64)) -> Self {
        Axis { label: label.into(), range, log: true }
    }

    fn contains(&self, v: f64) -> bool {
        v >= self.range.0 && v <= self.range.1 && (!self.log || v > 0.0)
    }
}

/// One chart of a figure: a title, two axes, a legend position and the series drawn.
#[derive(Debug, Clone)]
pub struct Panel {
    /// The caption above the chart.
    pub title: String,
    /// The horizontal axis.
    pub x: Axis,
    /// The vertical axis.
    pub y: Axis,
    /// Where the legend of the labelled series goes.
    pub legend: SeriesLabelPosition,
    /// The series, drawn in order (later ones on top).
    pub series: Vec<Series>,
}

impl Panel {
    /// A panel of `series` over the axes `x` and `y`, with its legend in the upper right.
    pub fn new(title: impl Into<String>, x: Axis, y: Axis, series: Vec<Series>) -> Self {
        Panel { title: title.into(), x, y, legend: SeriesLabelPosition::UpperRight, series }
    }

    /// The same panel with its legend at `position`.
    pub fn legend(self, position: SeriesLabelPosition) -> Self {
        Panel { legend: position, ..self }
    }
}

/// Writes `stem.png` and `stem.svg` of `size` pixels with `panels` laid out in `layout` (rows,
/// columns, filled row by row); returns both paths.
pub fn save(stem: &Path, size: (u32, u32), layout: (usize, usize), panels: &[Panel]) -> Result<[PathBuf; 2]> {
    super::draw::save(stem, &Grid { size, layout, panels })
}

/// The panels of one figure as a [`Figure`].
struct Grid<'a> {
    size: (u32, u32),
    layout: (usize, usize),
    panels: &'a [Panel],
}

impl Figure for Grid<'_> {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        for (area, panel) in root.split_evenly(self.layout).iter().zip(self.panels) {
            let (x, y) = (panel.x.range.0..panel.x.range.1, panel.y.range.0..panel.y.range.1);
            match (panel.x.log, panel.y.log) {
                (false, false) => draw_panel(area, panel, x, y)?,
                (false, true) => draw_panel(area, panel, x, y.log_scale())?,
                (true, false) => draw_panel(area, panel, x.log_scale(), y)?,
                (true, true) => draw_panel(area, panel, x.log_scale(), y.log_scale())?,
            }
        }
        Ok(())
    }
}

/// A tick label: powers of ten on log axes, short decimals on linear ones.
fn tick(v: f64, log: bool) -> String {
    if log {
        let k = v.log10();
        if (k - k.round()).abs() < 1e-6 {
            return match k.round() as i32 {
                0 => "1".into(),
                1 => "10".into(),
                k => format!("1e{k}"),
            };
        }
        return format!("{v:.1e}");
    }
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() || s == "-" { "0".into() } else { s.to_string() }
}

/// The outline of a square, diamond or plus marker centred on the pixel `c`.
fn marker_path(style: Style, c: (i32, i32), color: RGBColor) -> PathElement<(i32, i32)> {
    let (x, y) = c;
    let r = 5;
    let points = match style {
        Style::Square => vec![(x - r, y - r), (x + r, y - r), (x + r, y + r), (x - r, y + r), (x - r, y - r)],
        Style::Diamond => vec![(x, y - r - 1), (x + r + 1, y), (x, y + r + 1), (x - r - 1, y), (x, y - r - 1)],
        // A plus: down the middle, then across (the path retraces to the centre).
        _ => vec![(x, y - r - 1), (x, y + r + 1), (x, y), (x - r - 1, y), (x + r + 1, y)],
    };
    PathElement::new(points, color.stroke_width(2))
}

/// The legend sample of a series of `style` in `color`, at the legend's pixel `(lx, ly)`.
fn legend_mark<DB: DrawingBackend>(
    style: Style,
    color: RGBColor,
    (lx, ly): (i32, i32),
) -> DynElement<'static, DB, (i32, i32)> {
    match style {
        Style::Line | Style::Dashed => {
            PathElement::new(vec![(lx, ly), (lx + 20, ly)], color.stroke_width(2)).into_dyn()
        }
        Style::Points | Style::Dots => Circle::new((lx + 10, ly), 3, color.filled()).into_dyn(),
        Style::Hollow => Circle::new((lx + 10, ly), 5, color.stroke_width(1)).into_dyn(),
        Style::Cross => Cross::new((lx + 10, ly), 5, color.stroke_width(2)).into_dyn(),
        Style::Triangle => TriangleMarker::new((lx + 10, ly), 6, color.stroke_width(2)).into_dyn(),
        Style::Square | Style::Diamond | Style::Plus => marker_path(style, (lx + 10, ly), color).into_dyn(),
    }
}

fn draw_panel<DB, X, Y>(area: &DrawingArea<DB, Shift>, p: &Panel, x: X, y: Y) -> Result<()>
where
    DB: DrawingBackend,
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, (FONT, 20))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(x, y)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .x_desc(&p.x.label)
        .y_desc(&p.y.label)
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .light_line_style(WHITE.mix(0.0))
        .x_label_formatter(&|v| tick(*v, p.x.log))
        .y_label_formatter(&|v| tick(*v, p.y.log))
        .draw()
        .map_err(plot_error)?;
    let mut labelled = false;
    for s in &p.series {
        let color = s.color;
        let points: Vec<(f64, f64)> =
            s.points.iter().copied().filter(|&(a, b)| p.x.contains(a) && p.y.contains(b)).collect();
        let drawn = match s.style {
            Style::Line => chart.draw_series(LineSeries::new(points, color.stroke_width(2))),
            Style::Dashed => chart.draw_series(DashedLineSeries::new(points, 8, 6, color.stroke_width(2))),
            Style::Points => chart.draw_series(points.into_iter().map(|q| Circle::new(q, 3, color.filled()))),
            Style::Dots => chart.draw_series(points.into_iter().map(|q| Circle::new(q, 2, color.filled()))),
            Style::Hollow => chart.draw_series(points.into_iter().map(|q| Circle::new(q, 5, color.stroke_width(1)))),
            Style::Cross => chart.draw_series(points.into_iter().map(|q| Cross::new(q, 5, color.stroke_width(2)))),
            Style::Triangle => {
                chart.draw_series(points.into_iter().map(|q| TriangleMarker::new(q, 6, color.stroke_width(2))))
            }
            Style::Square | Style::Diamond | Style::Plus => {
                chart.draw_series(points.into_iter().map(|q| EmptyElement::at(q) + marker_path(s.style, (0, 0), color)))
            }
        }
        .map_err(plot_error)?;
        if !s.label.is_empty() {
            labelled = true;
            let style = s.style;
            drawn.label(s.label.as_str()).legend(move |at| legend_mark::<DB>(style, color, at));
        }
    }
    if labelled {
        draw_legend(&mut chart, p.legend.clone(), 13)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saves_a_two_panel_figure_as_png_and_svg() {
        let dir = std::env::temp_dir().join(format!("vibrobed-panels-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let line = Series::new("a line", BLUE, Style::Line, vec![(0.0, 1.0), (1.0, 2.0)]);
        let marks = Series::new("markers", RED, Style::Diamond, vec![(0.5, 1e-3), (0.8, 1e-1)]);
        let panels = [
            Panel::new("linear", Axis::linear("x", (0.0, 1.0)), Axis::linear("y", (0.0, 3.0)), vec![line]),
            Panel::new("log y", Axis::linear("x", (0.0, 1.0)), Axis::log("y", (1e-4, 1.0)), vec![marks])
                .legend(SeriesLabelPosition::LowerLeft),
        ];
        let files = save(&dir.join("two-panels"), (400, 600), (2, 1), &panels).unwrap();
        for file in &files {
            let len = std::fs::metadata(file).map(|m| m.len()).unwrap_or(0);
            assert!(len > 0, "{} is missing or empty", file.display());
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
