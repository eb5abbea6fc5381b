//! A sweep file (RON): one or more grids, each a base scene, `--set` overrides for every point
//! and axes whose values multiply out into points; and the points it expands to, in order
//! (the first axis varies slowest).

use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Most points a sweep may have (each is a run and a directory).
pub const MAX_POINTS: usize = 100_000;

/// The sweep file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sweep {
    /// Names the default output directory, `out/sweep-NAME`, and the Slurm jobs.
    pub name: String,
    /// The grids; the sweep's points are theirs, grid after grid.
    pub grids: Vec<Grid>,
}

/// One base scene and the axes over it.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grid {
    /// The scene file, relative to the sweep file (None: the built-in paper scene).
    #[serde(default)]
    pub scene: Option<String>,
    /// `PATH=VALUE` overrides of every point of the grid.
    #[serde(default)]
    pub set: Vec<String>,
    /// The axes; every combination of their values is a point.
    pub axes: Vec<Axis>,
}

/// One axis of a grid.
#[derive(Debug, Clone, Deserialize)]
pub enum Axis {
    /// The values of one `--set` path (numbers or text, as `--set` takes them).
    Values {
        /// A scene field path, e.g. `drive.frequency_hz` or `seed`.
        path: String,
        /// Its values.
        values: Vec<Value>,
    },
    /// Named bundles of overrides (a variant may have none: the base scene).
    Variants(Vec<(String, Vec<String>)>),
}

/// A value of an axis: a number or a text, as written after `PATH=`.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum Value {
    /// A whole number.
    Integer(i64),
    /// Any other number.
    Number(f64),
    /// A text (an enum variant such as `Periodic`, a RON value).
    Text(String),
}

impl Value {
    /// The text `--set` is given.
    pub fn text(&self) -> String {
        match self {
            Value::Integer(k) => k.to_string(),
            Value::Number(x) => ryu::Buffer::new().format(*x).to_string(),
            Value::Text(text) => text.clone(),
        }
    }
}

/// An axis as a column name and its values, each with the overrides it stands for.
type Column = (String, Vec<(String, Vec<String>)>);

/// One run of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Its number, from 0, in the order of the grids and their axes.
    pub index: usize,
    /// The scene file (None: built-in), resolved against the sweep file's folder.
    pub scene: Option<PathBuf>,
    /// The scene as the sweep names it (`built-in` for None).
    pub scene_label: String,
    /// The point's value on each of its grid's axes: (column, value); a `Variants` axis is
    /// the column `variant`.
    pub coordinates: Vec<(String, String)>,
    /// Every `--set` override of the point: the grid's, then the axes'.
    pub overrides: Vec<String>,
}

impl Point {
    /// `column=value ...`, for messages.
    pub fn label(&self) -> String {
        let parts: Vec<String> = self.coordinates.iter().map(|(c, v)| format!("{c}={v}")).collect();
        parts.join(" ")
    }
}

/// Reads and checks a sweep file: its sweep, or the message (file:line:col for RON errors).
pub fn read(path: &Path) -> Result<(Sweep, String), String> {
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{origin}: cannot read the sweep: {e}"))?;
    let sweep: Sweep = ron::Options::default()
        .from_str(&text)
        .map_err(|e| format!("{origin}:{}:{}: {}", e.span.start.line, e.span.start.col, e.code))?;
    if let Some(problem) = crate::scene::validate::name_problem(&sweep.name) {
        return Err(format!("{origin}: name: {problem}"));
    }
    Ok((sweep, text))
}

/// Checks an axis value, a variant's name or a scene's: no comma or line break (points.csv
/// holds them unquoted); overrides may hold commas, but no line break.
fn plain(what: &str, text: &str) -> Result<(), String> {
    let forbidden: &[char] = if what == "override" { &['\n', '\r'] } else { &[',', '\n', '\r'] };
    if text.contains(forbidden) {
        Err(format!("{what} `{text}`: a comma or line break cannot be written to points.csv here"))
    } else {
        Ok(())
    }
}

/// The points of `sweep`, whose file is in `folder`, checked: every axis has values, no path
/// is swept twice in a grid, overrides are `PATH=VALUE`, at most [`MAX_POINTS`].
pub fn points(sweep: &Sweep, folder: &Path) -> Result<Vec<Point>, String> {
    if sweep.grids.is_empty() {
        return Err("grids: a sweep needs at least one grid".into());
    }
    let mut points = Vec::new();
    for (g, grid) in sweep.grids.iter().enumerate() {
        let at = |message: String| format!("grids[{g}]: {message}");
        let mut columns: Vec<Column> = Vec::new();
        for (a, axis) in grid.axes.iter().enumerate() {
            let (column, values) = match axis {
                Axis::Values { path, values } => {
                    let values = values.iter().map(|v| (v.text(), vec![format!("{path}={}", v.text())])).collect();
                    (path.clone(), values)
                }
                Axis::Variants(variants) => ("variant".to_string(), variants.clone()),
            };
            if values.is_empty() {
                return Err(at(format!("axes[{a}] ({column}) has no values")));
            }
            if columns.iter().any(|(c, _)| *c == column) {
                return Err(at(format!("axes[{a}]: `{column}` is swept twice")));
            }
            for (name, overrides) in &values {
                plain(&format!("axes[{a}] value"), name).map_err(at)?;
                for o in overrides {
                    plain("override", o).map_err(at)?;
                    if !o.contains('=') {
                        return Err(at(format!("override `{o}`: expected PATH=VALUE")));
                    }
                }
            }
            columns.push((column, values));
        }
        for o in &grid.set {
            plain("override", o).map_err(at)?;
        }
        let count = columns.iter().try_fold(1usize, |n, (_, v)| n.checked_mul(v.len()));
        if count.is_none_or(|n| points.len() + n > MAX_POINTS) {
            return Err(at(format!("more than {MAX_POINTS} points")));
        }
        let scene = grid.scene.as_ref().map(|s| folder.join(s));
        let scene_label = grid.scene.clone().unwrap_or_else(|| "built-in".into());
        plain("scene", &scene_label).map_err(at)?;
        for k in 0..count.unwrap_or(0) {
            // Mixed radix, the last axis fastest.
            let (mut rest, mut picks) = (k, vec![0; columns.len()]);
            for (j, (_, values)) in columns.iter().enumerate().rev() {
                picks[j] = rest % values.len();
                rest /= values.len();
            }
            let mut coordinates = Vec::new();
            let mut overrides = grid.set.clone();
            for ((column, values), &pick) in columns.iter().zip(&picks) {
                coordinates.push((column.clone(), values[pick].0.clone()));
                overrides.extend(values[pick].1.iter().cloned());
            }
            points.push(Point {
                index: points.len(),
                scene: scene.clone(),
                scene_label: scene_label.clone(),
                coordinates,
                overrides,
            });
        }
    }
    Ok(points)
}

/// The axis columns of all points, in order of first appearance.
pub fn columns(points: &[Point]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for (column, _) in points.iter().flat_map(|p| &p.coordinates) {
        if !out.contains(column) {
            out.push(column.clone());
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sweep(text: &str) -> Result<Vec<Point>, String> {
        let sweep: Sweep = ron::from_str(text).map_err(|e| e.to_string())?;
        points(&sweep, Path::new("/s"))
    }

    #[test]
    fn a_grid_multiplies_out_the_last_axis_fastest() {
        let p = sweep(
            r#"Sweep(name: "t", grids: [
                Grid(scene: Some("a.ron"), set: ["run.cycles=2"], axes: [
                    Values(path: "drive.frequency_hz", values: [15, 22.5]),
                    Variants([("base", []), ("smooth", ["rotation.walls=Smooth", "seed=3"])]),
                ]),
                Grid(axes: [Values(path: "seed", values: ["1", 2])]),
            ])"#,
        )
        .unwrap();
        assert_eq!(p.len(), 6);
        assert_eq!(p[1].coordinates, [("drive.frequency_hz".into(), "15".into()), ("variant".into(), "smooth".into())]);
        assert_eq!(p[1].overrides, ["run.cycles=2", "drive.frequency_hz=15", "rotation.walls=Smooth", "seed=3"]);
        assert_eq!(p[2].overrides, ["run.cycles=2", "drive.frequency_hz=22.5"]);
        assert_eq!((p[0].scene.as_deref(), p[4].scene.as_deref()), (Some(Path::new("/s/a.ron")), None));
        assert_eq!((p[5].index, p[5].scene_label.as_str(), p[5].label()), (5, "built-in", "seed=2".to_string()));
        assert_eq!(columns(&p), ["drive.frequency_hz", "variant", "seed"]);
    }

    #[test]
    fn bad_grids_are_refused() {
        let grid = |axes: &str| sweep(&format!(r#"Sweep(name: "t", grids: [Grid(axes: [{axes}])])"#));
        assert!(grid(r#"Values(path: "seed", values: [])"#).unwrap_err().contains("no values"));
        let twice = r#"Values(path: "seed", values: [1]), Values(path: "seed", values: [2])"#;
        assert!(grid(twice).unwrap_err().contains("swept twice"));
        assert!(grid(r#"Values(path: "seed", values: ["1,2"])"#).unwrap_err().contains("comma"));
        assert!(grid(r#"Variants([("h", ["collapse.response=Hertz(young_pa:1e9,poisson:0.2)"])])"#).is_ok());
        assert!(grid(r#"Variants([("h", ["seed=1\n"])])"#).unwrap_err().contains("line break"));
        assert!(grid(r#"Variants([("x", ["seed"])])"#).unwrap_err().contains("PATH=VALUE"));
        let many =
            format!(r#"Values(path: "a", values: [{0}]), Values(path: "b", values: [{0}])"#, vec!["1"; 400].join(","));
        assert!(grid(&many).unwrap_err().contains("more than"));
        assert!(sweep(r#"Sweep(name: "t", grids: [])"#).unwrap_err().contains("at least one"));
    }
}
