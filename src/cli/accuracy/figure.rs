//! The frontier figure of `vibrobed accuracy` (DIR/accuracy.png and .svg, drawn with the plot
//! helpers and the embedded font): error against wall time, log–log. Per error series (ν L2 and
//! T L2 against the reference; or, for a scene with a closed form, the height error against
//! it): the step runs as circles joined in order of dt and labelled by dt, the event runs with
//! other settings as triangles labelled by setting, the other seeds as crosses, the noise floor
//! as a dashed horizontal line; the reference event run's wall time as a grey dashed vertical.
//! Errors of 0 (the reference itself) cannot be drawn on a log axis and are left out, except in
//! the closed-form figure, where they sit on the bottom axis (said in the caption).

use super::table::Row;
use crate::output::plot::draw::{FONT, Figure, SERIES_COLORS, draw_legend, plot_error};
use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

/// One point: wall time (s), error, label.
struct Point {
    wall_s: f64,
    value: f64,
    label: String,
}

/// One error measure over the runs.
struct Series {
    name: &'static str,
    color: RGBColor,
    step: Vec<Point>,
    event: Vec<Point>,
    seeds: Vec<Point>,
    floor: Option<f64>,
}

/// The figure.
pub struct AccuracyFigure {
    title: String,
    y_desc: &'static str,
    series: Vec<Series>,
    reference_wall_s: f64,
    /// Errors of 0 are drawn on the bottom axis (closed-form figure) instead of left out.
    zeros_on_axis: bool,
}

/// Shortest wall time drawn, in s (an instant run).
const MIN_WALL_S: f64 = 1e-6;

impl AccuracyFigure {
    /// The figure of `rows` (the reference first); `floors` are the noise floor of ν and T;
    /// `exact` draws the closed-form error instead of the field distances.
    pub fn new(scene: &str, rows: &[Row], floors: [Option<f64>; 2], exact: Option<&str>) -> AccuracyFigure {
        let point = |row: &Row, value: Option<f64>| {
            let label = match row.dt() {
                Some(dt) => format!("{dt:.0e} s"),
                None if row.setting == "scene" => "reference".to_string(),
                None => row.setting.clone(),
            };
            value.map(|value| Point { wall_s: row.summary.wall_time_s.max(MIN_WALL_S), value, label })
        };
        let series = |name, color, value: &dyn Fn(&Row) -> Option<f64>, floor| {
            let mut steps: Vec<&Row> = rows.iter().filter(|r| r.is_step()).collect();
            steps.sort_by(|a, b| b.dt().unwrap_or(0.0).total_cmp(&a.dt().unwrap_or(0.0)));
            let (seeds, events): (Vec<&Row>, Vec<&Row>) =
                rows.iter().filter(|r| !r.is_step()).partition(|r| r.is_seed_run());
            let zeros = exact.is_some();
            let keep = |p: &Point| p.value > 0.0 || zeros;
            Series {
                name,
                color,
                step: steps.iter().filter_map(|r| point(r, value(r))).filter(keep).collect(),
                event: events.iter().filter_map(|r| point(r, value(r))).filter(keep).collect(),
                seeds: seeds.iter().filter_map(|r| point(r, value(r))).filter(keep).collect(),
                floor,
            }
        };
        let reference_wall_s = rows.first().map_or(1.0, |r| r.summary.wall_time_s.max(MIN_WALL_S));
        match exact {
            Some(form) => AccuracyFigure {
                title: format!("{scene}: deviation from the closed form ({form}) against wall time"),
                y_desc: "largest |z − z_exact| over the frames (d)",
                series: vec![series("height error", SERIES_COLORS[0], &|r: &Row| r.exact_d, None)],
                reference_wall_s,
                zeros_on_axis: true,
            },
            None => AccuracyFigure {
                title: format!("{scene}: field error against wall time (reference: event run, scene settings)"),
                y_desc: "relative L2 distance from the reference",
                series: vec![
                    series("area fraction ν", SERIES_COLORS[0], &|r: &Row| r.distances.area_fraction, floors[0]),
                    series("temperature T", SERIES_COLORS[1], &|r: &Row| r.distances.temperature, floors[1]),
                ],
                reference_wall_s,
                zeros_on_axis: false,
            },
        }
    }

    fn all_points(&self) -> impl Iterator<Item = &Point> {
        self.series.iter().flat_map(|s| s.step.iter().chain(&s.event).chain(&s.seeds))
    }

    /// Decade-padded ranges (x, y) holding every point, floor and the reference.
    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let walls = self.all_points().map(|p| p.wall_s).chain([self.reference_wall_s]);
        let (x0, x1) = walls.fold((f64::INFINITY, 0.0f64), |(a, b), w| (a.min(w), b.max(w)));
        let values = self.all_points().map(|p| p.value).chain(self.series.iter().filter_map(|s| s.floor));
        let (y0, y1) = values.filter(|v| *v > 0.0).fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
        let (y0, y1) = if y0 <= y1 { (y0, y1) } else { (1e-6, 1.0) };
        (decades(x0, x1), decades(y0, y1))
    }
}

/// The range of whole decades holding `lo..hi` with room around both (at least a decade
/// above the largest value, for the labels and the legend).
fn decades(lo: f64, hi: f64) -> (f64, f64) {
    let below = (lo.log10() - 0.15).floor();
    let above = (hi.log10() + 0.15).ceil().max(below + 1.0) + 1.0;
    (10f64.powf(below), 10f64.powf(above))
}

/// A log axis's label: the powers of ten only.
fn decade_label(v: &f64) -> String {
    let exponent = v.log10();
    if (exponent - exponent.round()).abs() < 1e-6 { format!("1e{}", exponent.round()) } else { String::new() }
}

impl Figure for AccuracyFigure {
    fn size(&self) -> (u32, u32) {
        (1000, 720)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let ((x0, x1), (y0, y1)) = self.ranges();
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, (FONT, 18))
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .x_desc(if self.zeros_on_axis {
                "wall time (s); an error of 0 is drawn on the bottom axis"
            } else {
                "wall time (s)"
            })
            .y_desc(self.y_desc)
            .x_label_formatter(&decade_label)
            .y_label_formatter(&decade_label)
            .label_style((FONT, 13))
            .axis_desc_style((FONT, 15))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(plot_error)?;
        let at = |p: &Point| (p.wall_s, p.value.max(y0));
        let grey = RGBColor(120, 120, 120);
        chart
            .draw_series(DashedLineSeries::new(
                vec![(self.reference_wall_s, y0), (self.reference_wall_s, y1)],
                6,
                5,
                grey.stroke_width(1),
            ))
            .map_err(plot_error)?
            .label("reference event run (wall time)")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey));
        for (k, series) in self.series.iter().enumerate() {
            let color = series.color;
            if !series.step.is_empty() {
                chart
                    .draw_series(LineSeries::new(series.step.iter().map(at), color.stroke_width(2)))
                    .map_err(plot_error)?
                    .label(format!("{}, step scheme (by dt)", series.name))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
                chart
                    .draw_series(series.step.iter().map(|p| Circle::new(at(p), 5, color.filled())))
                    .map_err(plot_error)?;
            }
            if !series.event.is_empty() {
                chart
                    .draw_series(series.event.iter().map(|p| TriangleMarker::new(at(p), 8, color.filled())))
                    .map_err(plot_error)?
                    .label(format!("{}, event scheme (by setting)", series.name))
                    .legend(move |(x, y)| TriangleMarker::new((x + 10, y), 6, color.filled()));
            }
            if !series.seeds.is_empty() {
                chart
                    .draw_series(series.seeds.iter().map(|p| Cross::new(at(p), 6, color.stroke_width(2))))
                    .map_err(plot_error)?
                    .label(format!("{}, event scheme, other seeds", series.name))
                    .legend(move |(x, y)| Cross::new((x + 10, y), 5, color.stroke_width(2)));
            }
            if let Some(floor) = series.floor.filter(|f| *f > 0.0) {
                chart
                    .draw_series(DashedLineSeries::new(vec![(x0, floor), (x1, floor)], 10, 6, color.stroke_width(1)))
                    .map_err(plot_error)?
                    .label(format!("{}, noise floor (largest seed distance)", series.name))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 8, y), (x + 12, y), (x + 20, y)], color));
            }
            // Labels once, beside the first series' points.
            if k == 0 {
                let style = (FONT, 12).into_font().color(&BLACK);
                for p in series.step.iter().chain(&series.event).chain(&series.seeds) {
                    let (x, y) = at(p);
                    chart
                        .draw_series(std::iter::once(Text::new(p.label.clone(), (x * 1.08, y * 1.15), style.clone())))
                        .map_err(plot_error)?;
                }
            }
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight, 13)
    }
}
