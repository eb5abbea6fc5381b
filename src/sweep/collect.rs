//! The table of a sweep directory (`vibrobed collect`, DIR/collected.csv): one row per point of
//! DIR/points.csv, in order, with its status, its summary.json flattened and its shock fronts.

use crate::output::plot::input::MAX_SUMMARY_BYTES;
use crate::output::tables::SHOCKS_HEADER;
use crate::output::tables::csv_cell;
use anyhow::Context;
use serde::de::{DeserializeSeed, Deserializer, IgnoredAny, MapAccess, SeqAccess, Visitor};
use std::collections::{HashMap, HashSet};
use std::path::{Component, Path, PathBuf};

/// Failure of `vibrobed collect`.
#[derive(Debug, thiserror::Error)]
pub enum CollectError {
    /// No sweep directory, a malformed input file (named, with its line) or a bad `--plot`.
    #[error("{0}")]
    Input(String),
    /// Anything else (writing, drawing).
    #[error(transparent)]
    Other(#[from] anyhow::Error),
}

/// What became of a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// It ran to its end.
    Completed,
    /// Its run stopped early (summary.json `stopped`).
    Stopped,
    /// Its run failed (no usable result).
    Failed,
    /// It has not run: no status file and no summary.json.
    Missing,
}

impl Status {
    /// Its name in collected.csv.
    pub fn name(self) -> &'static str {
        match self {
            Status::Completed => "completed",
            Status::Stopped => "stopped",
            Status::Failed => "failed",
            Status::Missing => "missing",
        }
    }
}

/// One point of the sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Its number (points.csv `point`).
    pub point: u64,
    /// What became of it.
    pub status: Status,
    /// Why, in words: its status line, or summary.json `stopped`.
    pub reason: String,
    /// Its cells, one per column of the table.
    pub cells: Vec<String>,
}

/// The table: `point`, the axis columns of points.csv, `status`, the summaries' keys and the
/// shock-front columns.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The axis columns (those of points.csv between `scene` and `overrides`).
    pub axes: Vec<String>,
    /// Every column.
    pub header: Vec<String>,
    /// One row per point, in the order of points.csv.
    pub rows: Vec<Row>,
}

impl Table {
    /// The index of column `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|c| c == name)
    }

    /// A row's axes as `path=value`, space-separated (axes it has no value for left out).
    pub fn label(&self, row: &Row) -> String {
        let axes = self.axes.iter().zip(&row.cells[1..]).filter(|(_, value)| !value.is_empty());
        axes.map(|(axis, value)| format!("{axis}={value}")).collect::<Vec<_>>().join(" ")
    }

    /// The text of collected.csv.
    pub fn csv(&self) -> String {
        let line = |cells: &[String]| cells.iter().map(|c| csv_cell(c)).collect::<Vec<_>>().join(",") + "\n";
        self.rows.iter().fold(line(&self.header), |text, row| text + &line(&row.cells))
    }
}

/// Largest points.csv or shocks.csv read (bytes).
const MAX_CSV_BYTES: u64 = 256 << 20;

/// Columns of points.csv before the axes, and after them.
const LEADING: [&str; 3] = ["point", "dir", "scene"];
const TRAILING: &str = "overrides";

/// The columns `shocks.csv` gives, after the summary's keys.
const FRONT_COLUMNS: [&str; 3] = ["front_phases", "front_mean_d", "max_mach"];

fn bad(path: &Path, line: usize, message: impl std::fmt::Display) -> CollectError {
    CollectError::Input(format!("{}:{line}: {message}", path.display()))
}

fn read_text(path: &Path, max_bytes: u64) -> Result<String, CollectError> {
    let cannot = |e: std::io::Error| CollectError::Input(format!("{}: {e}", path.display()));
    let text = crate::output::read_at_most(std::fs::File::open(path).map_err(cannot)?, max_bytes).map_err(cannot)?;
    text.ok_or_else(|| CollectError::Input(format!("{}: larger than {max_bytes} bytes", path.display())))
}

/// A CSV file's header and rows (with their line numbers), each row as many fields as the header
/// and every line complete.
type Csv<'a> = (Vec<&'a str>, Vec<(usize, Vec<&'a str>)>);

/// With `last_free`, the last field takes the rest of a line, commas and all (points.csv's
/// overrides).
fn split_csv<'a>(path: &Path, text: &'a str, last_free: bool) -> Result<Csv<'a>, CollectError> {
    if !text.ends_with('\n') {
        let line = text.lines().count().max(1);
        return Err(bad(path, line, "cut short (no end of line)"));
    }
    let mut lines = text.lines().map(|l| l.strip_suffix('\r').unwrap_or(l));
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let limit = if last_free { header.len() } else { usize::MAX };
    let lines = lines.map(|l| l.splitn(limit, ',').collect::<Vec<_>>());
    let rows: Vec<(usize, Vec<&str>)> = lines.enumerate().map(|(k, fields)| (k + 2, fields)).collect();
    for (line, fields) in &rows {
        if fields.len() != header.len() {
            let what = if fields == &[""] { "an empty line".into() } else { format!("{} fields", fields.len()) };
            return Err(bad(path, *line, format!("{what}, not the header's {} fields", header.len())));
        }
    }
    Ok((header, rows))
}

/// A point as points.csv plans it.
struct Planned {
    point: u64,
    dir: PathBuf,
    axes: Vec<String>,
}

/// The axis columns and the points of points.csv.
fn read_points(path: &Path) -> Result<(Vec<String>, Vec<Planned>), CollectError> {
    let text = read_text(path, MAX_CSV_BYTES)?;
    let (header, rows) = split_csv(path, &text, true)?;
    let n = header.len();
    if n < 4 || header[..3] != LEADING || header[n - 1] != TRAILING {
        return Err(bad(
            path,
            1,
            format!("the header is {:?}, not point,dir,scene,AXES...,overrides", header.join(",")),
        ));
    }
    let axes: Vec<String> = header[3..n - 1].iter().map(|a| a.to_string()).collect();
    let mut seen = HashSet::new();
    if let Some(axis) = axes.iter().find(|a| a.is_empty() || !seen.insert(*a)) {
        return Err(bad(path, 1, format!("axis column {axis:?} empty or repeated")));
    }
    let mut lines = HashMap::new();
    let mut points = Vec::with_capacity(rows.len());
    for (line, fields) in rows {
        let point =
            fields[0].parse::<u64>().map_err(|_| bad(path, line, format!("point {:?}: not a number", fields[0])))?;
        if let Some(first) = lines.insert(point, line) {
            return Err(bad(path, line, format!("point {point} again (also line {first})")));
        }
        let dir = PathBuf::from(fields[1]);
        if fields[1].is_empty() || !dir.components().all(|c| matches!(c, Component::Normal(_))) {
            return Err(bad(path, line, format!("dir {:?}: not a directory inside the sweep directory", fields[1])));
        }
        points.push(Planned { point, dir, axes: fields[3..n - 1].iter().map(|v| v.to_string()).collect() });
    }
    Ok((axes, points))
}

/// The status file's state and line (None if there is none).
fn read_status(path: &Path) -> Result<Option<(Status, String)>, CollectError> {
    if !path.exists() {
        return Ok(None);
    }
    let text = read_text(path, MAX_CSV_BYTES)?;
    let line = text.lines().next().unwrap_or_default().trim();
    let status = match line {
        "completed" => Status::Completed,
        _ if line.starts_with("stopped early") => Status::Stopped,
        _ if line.starts_with("failed") => Status::Failed,
        _ => {
            return Err(bad(
                path,
                1,
                format!("{line:?}: not completed, stopped early: REASON or failed (exit N): ..."),
            ));
        }
    };
    Ok(Some((status, line.to_string())))
}

/// Flattens a JSON value into `(dotted key, cell)` pairs, in the order of the text: null is an
/// empty cell, `warnings` its strings joined with ` | `, other arrays left out.
struct Flatten<'a> {
    key: String,
    out: &'a mut Vec<(String, String)>,
}

impl Flatten<'_> {
    fn cell<E>(self, text: String) -> Result<(), E> {
        self.out.push((self.key, text));
        Ok(())
    }
}

impl<'de> DeserializeSeed<'de> for Flatten<'_> {
    type Value = ();

    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<(), D::Error> {
        deserializer.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Flatten<'_> {
    type Value = ();

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a JSON value")
    }

    fn visit_bool<E>(self, v: bool) -> Result<(), E> {
        self.cell(v.to_string())
    }

    fn visit_i64<E>(self, v: i64) -> Result<(), E> {
        self.cell(v.to_string())
    }

    fn visit_u64<E>(self, v: u64) -> Result<(), E> {
        self.cell(v.to_string())
    }

    fn visit_f64<E>(self, v: f64) -> Result<(), E> {
        self.cell(format!("{v:?}"))
    }

    fn visit_str<E>(self, v: &str) -> Result<(), E> {
        self.cell(v.to_string())
    }

    fn visit_unit<E>(self) -> Result<(), E> {
        self.cell(String::new())
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        while let Some(name) = map.next_key::<String>()? {
            let key = if self.key.is_empty() { name } else { format!("{}.{name}", self.key) };
            map.next_value_seed(Flatten { key, out: &mut *self.out })?;
        }
        Ok(())
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        if self.key != "warnings" {
            while seq.next_element::<IgnoredAny>()?.is_some() {}
            return Ok(());
        }
        let mut warnings = Vec::new();
        while let Some(warning) = seq.next_element::<String>()? {
            warnings.push(warning);
        }
        self.cell(warnings.join(" | "))
    }
}

/// summary.json `text` (read from `path`) flattened: its keys joined with dots, in its order.
pub fn flatten(path: &Path, text: &str) -> Result<Vec<(String, String)>, CollectError> {
    if !text.trim_start().starts_with('{') {
        return Err(bad(path, 1, "not a JSON object"));
    }
    let mut out = Vec::new();
    let mut json = serde_json::Deserializer::from_str(text);
    Flatten { key: String::new(), out: &mut out }
        .deserialize(&mut json)
        .and_then(|()| json.end())
        .map_err(|e| bad(path, e.line(), e))?;
    Ok(out)
}

/// shocks.csv summed up: phases with a front, their mean front height in d, the largest Ma.
fn fronts(path: &Path) -> Result<[String; 3], CollectError> {
    if !path.exists() {
        return Ok(Default::default());
    }
    let text = read_text(path, MAX_CSV_BYTES)?;
    let (header, rows) = split_csv(path, &text, false)?;
    if header.join(",") != SHOCKS_HEADER {
        return Err(bad(path, 1, format!("the header is not {SHOCKS_HEADER:?}")));
    }
    let number = |line: usize, name: &str, cell: &str| match cell.parse::<f64>() {
        _ if cell.is_empty() => Ok(None),
        Ok(v) if v.is_finite() => Ok(Some(v)),
        _ => Err(bad(path, line, format!("{name} {cell:?}: not a number"))),
    };
    let (mut heights, mut max_mach) = (Vec::new(), None::<f64>);
    for (line, fields) in rows {
        heights.extend(number(line, "shock_layer_d", fields[3])?);
        if let Some(ma) = number(line, "max_mach", fields[4])? {
            max_mach = Some(max_mach.map_or(ma, |m| m.max(ma)));
        }
    }
    let mean = (!heights.is_empty()).then(|| heights.iter().sum::<f64>() / heights.len() as f64);
    let cell = |v: Option<f64>| v.map_or_else(String::new, |v| format!("{v:?}"));
    Ok([heights.len().to_string(), cell(mean), cell(max_mach)])
}

/// What one point's files say: its status, why, its summary's keys and its front columns.
struct Found {
    status: Status,
    reason: String,
    summary: Vec<(String, String)>,
    fronts: [String; 3],
}

fn read_point(dir: &Path, planned: &Planned) -> Result<Found, CollectError> {
    let name = planned.dir.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let status_path = dir.join("logs").join(format!("{name}.status"));
    let status = read_status(&status_path)?;
    let run = dir.join(&planned.dir);
    let summary_path = run.join("summary.json");
    let summary = if summary_path.exists() {
        Some(flatten(&summary_path, &read_text(&summary_path, MAX_SUMMARY_BYTES)?)?)
    } else {
        None
    };
    let (status, reason) = match (status, &summary) {
        (Some(status), _) => status,
        (None, Some(summary)) => match summary.iter().rev().find(|(k, _)| k == "stopped") {
            Some((_, why)) if why == "completed" => (Status::Completed, why.clone()),
            Some((_, why)) => (Status::Stopped, format!("stopped early: {why}")),
            None => (Status::Stopped, format!("{} has no key \"stopped\"", summary_path.display())),
        },
        (None, None) => (Status::Missing, format!("missing: not run (no {})", status_path.display())),
    };
    let fronts = fronts(&run.join("shocks.csv"))?;
    Ok(Found { status, reason, summary: summary.unwrap_or_default(), fronts })
}

/// Reads the sweep directory `dir` into its table. The summaries' keys are the union over the
/// points in order of first appearance, but a key that is null wherever its object is not.
pub fn read(dir: &Path) -> Result<Table, CollectError> {
    let path = dir.join("points.csv");
    if !path.is_file() {
        return Err(CollectError::Input(format!("{} is not a sweep directory (no points.csv)", dir.display())));
    }
    let (axes, planned) = read_points(&path)?;
    let found = planned.iter().map(|p| read_point(dir, p)).collect::<Result<Vec<_>, _>>()?;
    let summaries: Vec<HashMap<&str, &str>> =
        found.iter().map(|f| f.summary.iter().map(|(k, v)| (k.as_str(), v.as_str())).collect()).collect();
    let mut keys: Vec<&str> = Vec::new();
    let mut seen = HashSet::new();
    for (key, _) in found.iter().flat_map(|f| &f.summary) {
        if seen.insert(key.as_str()) {
            keys.push(key);
        }
    }
    let parent = |key: &str| keys.iter().any(|k| k.strip_prefix(key).is_some_and(|rest| rest.starts_with('.')));
    let empty = |key: &str| summaries.iter().all(|s| s.get(key).is_none_or(|v| v.is_empty()));
    let keys: Vec<&str> = keys.iter().copied().filter(|k| !(parent(k) && empty(k))).collect();
    let mut header = vec!["point".to_string()];
    header.extend(axes.iter().cloned());
    header.push("status".into());
    header.extend(keys.iter().map(|k| k.to_string()));
    header.extend(FRONT_COLUMNS.map(String::from));
    let rows = planned
        .into_iter()
        .zip(&found)
        .zip(&summaries)
        .map(|((planned, found), summary)| {
            let mut cells = vec![planned.point.to_string()];
            cells.extend(planned.axes);
            cells.push(found.status.name().into());
            cells.extend(keys.iter().map(|k| summary.get(k).map_or_else(String::new, |v| v.to_string())));
            cells.extend(found.fronts.iter().cloned());
            Row { point: planned.point, status: found.status, reason: found.reason.clone(), cells }
        })
        .collect();
    Ok(Table { axes, header, rows })
}

/// The name a file is written under beside `target` before it is renamed over it.
pub fn partial(target: &Path) -> PathBuf {
    let name = target.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    target.with_file_name(format!(".{name}.{}.partial", std::process::id()))
}

/// Renames each written file over its target, so that a reader sees the old file or the new one;
/// if `written` failed, or a rename does, removes the written files instead.
pub fn move_into_place(written: anyhow::Result<()>, moves: &[(PathBuf, PathBuf)]) -> anyhow::Result<()> {
    let result = written.and_then(|()| {
        moves.iter().try_for_each(|(from, to)| {
            std::fs::rename(from, to).with_context(|| format!("cannot move {} into place", to.display()))
        })
    });
    if result.is_err() {
        for (from, _) in moves {
            let _ = std::fs::remove_file(from);
        }
    }
    result
}

/// Writes `table` into DIR/collected.csv (replacing it); returns its path.
pub fn write(dir: &Path, table: &Table) -> anyhow::Result<PathBuf> {
    let target = dir.join("collected.csv");
    let temporary = partial(&target);
    let written =
        std::fs::write(&temporary, table.csv()).with_context(|| format!("cannot write {}", temporary.display()));
    move_into_place(written, &[(temporary, target.clone())])?;
    Ok(target)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(text: &str) -> Vec<(String, String)> {
        flatten(Path::new("summary.json"), text).unwrap()
    }

    fn pairs(list: &[(&str, &str)]) -> Vec<(String, String)> {
        list.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect()
    }

    #[test]
    fn a_summary_is_flattened_in_its_order() {
        let text = r#"{"scheme": "event", "events": {"disk_disk": 12, "total": 20}, "max_overlap_d": 1e-13,
            "collapse": {"first": {"time_s": 0.5, "disks": 3}, "latest": null}, "onset_cycle": 10.0,
            "wavelength_d": null, "detected": false, "warnings": ["a, b", "c"], "list": [1, [2], {"x": 3}],
            "stopped": "completed"}"#;
        let expected = pairs(&[
            ("scheme", "event"),
            ("events.disk_disk", "12"),
            ("events.total", "20"),
            ("max_overlap_d", "1e-13"),
            ("collapse.first.time_s", "0.5"),
            ("collapse.first.disks", "3"),
            ("collapse.latest", ""),
            ("onset_cycle", "10.0"),
            ("wavelength_d", ""),
            ("detected", "false"),
            ("warnings", "a, b | c"),
            ("stopped", "completed"),
        ]);
        assert_eq!(flat(text), expected);
    }

    #[test]
    fn a_summary_that_is_not_a_json_object_names_its_line() {
        let path = Path::new("p/summary.json");
        for (text, line) in [("{\n\"a\": 1,\n\"b\": 1 2\n}", 3), ("[1]", 1), ("{} x", 1), ("{\"warnings\": [1]}", 1)] {
            let error = flatten(path, text).unwrap_err().to_string();
            assert!(error.starts_with(&format!("p/summary.json:{line}:")), "{text}: {error}");
        }
    }

    #[test]
    fn cells_are_quoted_when_they_must_be() {
        let table = Table {
            axes: vec!["seed".into()],
            header: ["point", "seed", "status", "warnings"].map(String::from).to_vec(),
            rows: vec![Row {
                point: 0,
                status: Status::Completed,
                reason: "completed".into(),
                cells: ["0", "1", "completed", "say \"x\", then y"].map(String::from).to_vec(),
            }],
        };
        assert_eq!(table.csv(), "point,seed,status,warnings\n0,1,completed,\"say \"\"x\"\", then y\"\n");
        assert_eq!(table.label(&table.rows[0]), "seed=1");
    }
}
