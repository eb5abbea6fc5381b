//! The figures of `vibrobed collect --plot RESULT:PATH` (DIR/plots/RESULT-vs-PATH.png and .svg):
//! a column of the table against an axis, one line per combination of the other axes but
//! `seed`, the points at one x averaged over the seeds, their standard deviation as error bars.
//! An axis with a value that is not a number (a `Variants` axis, a RON value) is categorical:
//! its values are placed side by side in the order of the sweep, named under the axis.

use super::collect::{CollectError, Table, move_into_place, partial};
use crate::output::plot::draw::{FONT, Figure, SERIES_COLORS, draw_legend, plot_error, save};
use anyhow::{Context, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// A `--plot RESULT:PATH`: the column drawn and the axis it is drawn against.
#[derive(Debug, Clone, PartialEq)]
pub struct Request {
    /// A column of collected.csv, e.g. `wavelength_d`.
    pub result: String,
    /// An axis column, e.g. `drive.frequency_hz`.
    pub path: String,
}

impl std::str::FromStr for Request {
    type Err = String;

    fn from_str(text: &str) -> Result<Request, String> {
        match text.split_once(':') {
            Some((result, path)) if !result.is_empty() && !path.is_empty() => {
                Ok(Request { result: result.into(), path: path.into() })
            }
            _ => Err(format!("{text:?}: not RESULT:PATH, e.g. wavelength_d:drive.frequency_hz")),
        }
    }
}

/// The mean of the values at one x, their standard deviation (two or more) and their number.
#[derive(Debug, Clone, PartialEq)]
pub struct Mean {
    /// The axis value.
    pub x: f64,
    /// The mean.
    pub y: f64,
    /// The sample standard deviation, with two values or more.
    pub sd: Option<f64>,
    /// How many values (seeds).
    pub seeds: usize,
}

/// One line: the other axes' values (`path=value ...`) and its means by increasing x.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Its label.
    pub label: String,
    /// Its points.
    pub means: Vec<Mean>,
}

/// A figure ready to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct Plot {
    request: Request,
    /// The lines, in the order their first point appears in the table.
    pub series: Vec<Series>,
    /// Points left out: no numeric value of the result.
    pub without_value: usize,
    /// Points left out: no value of the axis.
    pub without_x: usize,
    /// The values of a categorical axis, at x = 0, 1, …; empty for a numeric axis.
    pub categories: Vec<String>,
}

/// A finite number, if `cell` is one.
fn number(cell: &str) -> Option<f64> {
    cell.parse::<f64>().ok().filter(|v| v.is_finite())
}

fn mean(x: f64, values: &[f64]) -> Mean {
    let n = values.len() as f64;
    let y = values.iter().sum::<f64>() / n;
    let sd = (values.len() > 1).then(|| (values.iter().map(|v| (v - y).powi(2)).sum::<f64>() / (n - 1.0)).sqrt());
    Mean { x, y, sd, seeds: values.len() }
}

/// The values of one line at each x.
type ByX = Vec<(f64, Vec<f64>)>;

/// The figure `request` asks for, from `table`; an unknown column or axis is bad input.
pub fn prepare(table: &Table, request: &Request) -> Result<Plot, CollectError> {
    let flag = format!("--plot {}:{}", request.result, request.path);
    let result = table.column(&request.result).ok_or_else(|| {
        CollectError::Input(format!(
            "{flag}: no column {:?}; the columns are {}",
            request.result,
            table.header.join(", ")
        ))
    })?;
    if !table.axes.contains(&request.path) {
        let axes = if table.axes.is_empty() { "none".into() } else { table.axes.join(", ") };
        return Err(CollectError::Input(format!("{flag}: {:?} is not an axis; the axes are {axes}", request.path)));
    }
    let x_column = table.column(&request.path).expect("an axis is a column");
    let others: Vec<usize> =
        table.axes.iter().filter(|a| **a != request.path && *a != "seed").filter_map(|a| table.column(a)).collect();
    let values = || table.rows.iter().map(|row| &row.cells[x_column]).filter(|cell| !cell.is_empty());
    let mut categories: Vec<String> = Vec::new();
    if values().any(|cell| number(cell).is_none()) {
        for cell in values() {
            if !categories.contains(cell) {
                categories.push(cell.clone());
            }
        }
    }
    let mut plot = Plot { request: request.clone(), series: Vec::new(), without_value: 0, without_x: 0, categories };
    let mut groups: Vec<(String, ByX)> = Vec::new();
    for row in &table.rows {
        let cell = &row.cells[x_column];
        if cell.is_empty() {
            plot.without_x += 1;
            continue;
        }
        let category = plot.categories.iter().position(|c| c == cell);
        let x = category.map_or_else(|| number(cell).expect("a numeric axis"), |k| k as f64);
        let Some(y) = number(&row.cells[result]) else {
            plot.without_value += 1;
            continue;
        };
        let labels = others.iter().filter(|&&c| !row.cells[c].is_empty());
        let label = labels.map(|&c| format!("{}={}", table.header[c], row.cells[c])).collect::<Vec<_>>().join(" ");
        let k = groups.iter().position(|g| g.0 == label).unwrap_or_else(|| {
            groups.push((label, Vec::new()));
            groups.len() - 1
        });
        match groups[k].1.iter_mut().find(|(at, _)| *at == x) {
            Some((_, values)) => values.push(y),
            None => groups[k].1.push((x, vec![y])),
        }
    }
    for (label, mut points) in groups {
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        let label = if label.is_empty() { request.result.clone() } else { label };
        plot.series.push(Series { label, means: points.iter().map(|(x, values)| mean(*x, values)).collect() });
    }
    Ok(plot)
}

/// `points` of them, with the noun in the plural when it must be.
fn count(points: usize, what: &str) -> String {
    format!("{points} point{} {what}", if points == 1 { "" } else { "s" })
}

/// `lo..hi` with room around it (a unit around a single value).
fn padded(values: impl Iterator<Item = f64>) -> Range<f64> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    match hi - lo {
        span if span > 0.0 => lo - 0.05 * span..hi + 0.05 * span,
        _ if lo.is_finite() => lo - lo.abs().max(1.0) * 0.1..lo + lo.abs().max(1.0) * 0.1,
        _ => 0.0..1.0,
    }
}

impl Series {
    /// Its legend entry: the label and the number of seeds per point.
    fn legend(&self) -> String {
        let seeds = self.means.iter().map(|m| m.seeds);
        let (lo, hi) = seeds.fold((usize::MAX, 0), |(a, b), n| (a.min(n), b.max(n)));
        match (lo, hi) {
            (1, 1) => format!("{} (1 seed)", self.label),
            _ if lo == hi => format!("{} ({lo} seeds)", self.label),
            _ => format!("{} ({lo}–{hi} seeds)", self.label),
        }
    }
}

impl Plot {
    /// The file name of the figure, without extension: `RESULT-vs-PATH`, characters other than
    /// ASCII letters, digits, `.`, `-` and `_` replaced by `_`.
    pub fn file_name(&self) -> String {
        let safe = |s: &str| -> String {
            s.chars().map(|c| if c.is_ascii_alphanumeric() || "._-".contains(c) { c } else { '_' }).collect()
        };
        format!("{}-vs-{}", safe(&self.request.result), safe(&self.request.path))
    }

    fn title(&self) -> String {
        let mut title = format!(
            "{} against {}: mean over seeds, bars ±1 standard deviation",
            self.request.result, self.request.path
        );
        if self.without_value > 0 {
            title += &format!("; {}", count(self.without_value, "without a value"));
        }
        if self.without_x > 0 {
            title += &format!("; {}", count(self.without_x, &format!("without {}", self.request.path)));
        }
        title
    }
}

impl Figure for Plot {
    fn size(&self) -> (u32, u32) {
        (1000, 700)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let means = || self.series.iter().flat_map(|s| &s.means);
        let named = self.categories.len();
        let x = if named > 0 { -0.5..named as f64 - 0.5 } else { padded(means().map(|m| m.x)) };
        let y = padded(means().flat_map(|m| [m.y - m.sd.unwrap_or(0.0), m.y + m.sd.unwrap_or(0.0)]));
        let mut chart = ChartBuilder::on(root)
            .caption(self.title(), (FONT, 17))
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(x, y)
            .map_err(plot_error)?;
        // A categorical axis gets a tick at each whole x (the finest "nice" step fits), named.
        let category = |x: &f64| {
            let k = x.round();
            let name = (k >= 0.0 && (x - k).abs() < 1e-6).then(|| self.categories.get(k as usize)).flatten();
            name.cloned().unwrap_or_default()
        };
        let mut mesh = chart.configure_mesh();
        if named > 0 {
            mesh.x_labels(named).x_label_formatter(&category);
        }
        mesh.light_line_style(WHITE.mix(0.0))
            .x_desc(&self.request.path)
            .y_desc(&self.request.result)
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 16))
            .draw()
            .map_err(plot_error)?;
        for (k, series) in self.series.iter().enumerate() {
            let color = SERIES_COLORS[k % SERIES_COLORS.len()];
            let points: Vec<(f64, f64)> = series.means.iter().map(|m| (m.x, m.y)).collect();
            chart
                .draw_series(LineSeries::new(points.clone(), color.stroke_width(2)))
                .map_err(plot_error)?
                .label(series.legend())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
            chart.draw_series(points.into_iter().map(|p| Circle::new(p, 4, color.filled()))).map_err(plot_error)?;
            for m in series.means.iter().filter(|m| m.sd.is_some()) {
                let (lo, hi) = (m.y - m.sd.unwrap_or(0.0), m.y + m.sd.unwrap_or(0.0));
                let cap = |y| EmptyElement::at((m.x, y)) + PathElement::new(vec![(-5, 0), (5, 0)], color);
                chart.draw_series([PathElement::new(vec![(m.x, lo), (m.x, hi)], color)]).map_err(plot_error)?;
                chart.draw_series([cap(lo), cap(hi)]).map_err(plot_error)?;
            }
        }
        if self.series.is_empty() {
            return Ok(());
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight, 14)
    }
}

/// Draws `plot` into DIR/plots/ (created if needed) as PNG and SVG, each drawn under a temporary
/// name and renamed over the figure of that name; returns both files.
pub fn save_plot(dir: &Path, plot: &Plot) -> Result<[PathBuf; 2]> {
    let plots = dir.join("plots");
    std::fs::create_dir_all(&plots).with_context(|| format!("cannot create {}", plots.display()))?;
    let name = plot.file_name();
    let stem = partial(&plots.join(&name));
    let targets = ["png", "svg"].map(|ext| plots.join(format!("{name}.{ext}")));
    let moves = ["png", "svg"].map(|ext| stem.with_extension(ext)).into_iter().zip(targets.clone()).collect::<Vec<_>>();
    move_into_place(save(&stem, plot).map(|_| ()), &moves)?;
    Ok(targets)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::collect::{Row, Status};

    /// A table over `drive.frequency_hz`, `drive.gamma` and `seed` with a `wavelength_d` column.
    fn table(rows: &[[&str; 4]]) -> Table {
        let header = ["point", "drive.frequency_hz", "drive.gamma", "seed", "status", "wavelength_d"];
        Table {
            axes: header[1..4].iter().map(|a| a.to_string()).collect(),
            header: header.map(String::from).to_vec(),
            rows: rows
                .iter()
                .enumerate()
                .map(|(k, [f, g, s, l])| Row {
                    point: k as u64,
                    status: Status::Completed,
                    reason: "completed".into(),
                    cells: [&k.to_string(), *f, *g, *s, "completed", *l].map(String::from).to_vec(),
                })
                .collect(),
        }
    }

    fn request(text: &str) -> Request {
        text.parse().unwrap()
    }

    #[test]
    fn seeds_are_averaged_per_x_and_line() {
        let rows = [
            ["25", "3", "1", "40"],
            ["20", "3", "1", "44"],
            ["20", "3", "2", "46"],
            ["20", "3", "3", ""],
            ["20", "4", "1", "50"],
            ["25", "3", "2", "42"],
            ["30", "4", "1", "x"],
            ["", "4", "1", "9"],
        ];
        let plot = prepare(&table(&rows), &request("wavelength_d:drive.frequency_hz")).unwrap();
        assert_eq!((plot.without_value, plot.without_x), (2, 1));
        let sd = 2f64.sqrt();
        let three = Series {
            label: "drive.gamma=3".into(),
            means: vec![
                Mean { x: 20.0, y: 45.0, sd: Some(sd), seeds: 2 },
                Mean { x: 25.0, y: 41.0, sd: Some(sd), seeds: 2 },
            ],
        };
        let four = Series { label: "drive.gamma=4".into(), means: vec![Mean { x: 20.0, y: 50.0, sd: None, seeds: 1 }] };
        assert_eq!(plot.series, vec![three, four]);
        assert_eq!(plot.series[1].legend(), "drive.gamma=4 (1 seed)");
        assert!(plot.title().ends_with("; 2 points without a value; 1 point without drive.frequency_hz"));
        assert_eq!(plot.file_name(), "wavelength_d-vs-drive.frequency_hz");
    }

    #[test]
    fn unknown_columns_and_axes_are_bad_input() {
        let table = table(&[["20", "3", "1", "44"]]);
        let error = |text: &str| prepare(&table, &request(text)).unwrap_err().to_string();
        assert!(error("nope:seed").contains("the columns are point, drive.frequency_hz"));
        assert!(error("wavelength_d:status").contains("the axes are drive.frequency_hz, drive.gamma, seed"));
        assert!("nothing".parse::<Request>().is_err() && ":x".parse::<Request>().is_err());
    }

    #[test]
    fn an_axis_with_text_is_categorical_in_the_order_of_the_sweep() {
        let rows = [["h8", "3", "1", "40"], ["2", "3", "1", "44"], ["h8", "3", "2", "42"], ["", "3", "1", "1"]];
        let plot = prepare(&table(&rows), &request("wavelength_d:drive.frequency_hz")).unwrap();
        assert_eq!(plot.categories, ["h8", "2"]);
        let means = &plot.series[0].means;
        assert_eq!((means[0].x, means[0].y, means[0].seeds), (0.0, 41.0, 2));
        assert_eq!((means[1].x, means[1].y, means[1].seeds), (1.0, 44.0, 1));
        assert_eq!(plot.without_x, 1);
        let numeric = prepare(&table(&rows[1..2]), &request("wavelength_d:drive.frequency_hz")).unwrap();
        assert!(numeric.categories.is_empty() && numeric.series[0].means[0].x == 2.0);
    }
}
