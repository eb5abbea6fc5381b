//! Reading a run directory back: `summary.json`, `scene.ron`, `fields.csv`, `correlation.csv`
//! and `snapshot.csv`. Every failure names the file (and the line for a bad CSV row).

use super::PlotError;
use crate::math::Vec2;
use crate::scene::load::load_scene_str;
use crate::scene::model::Scene;
use crate::stats::fields::{CellField, Fields};
use crate::stats::grid::CellSize;
use std::path::{Path, PathBuf};

/// Everything the figures need from one run directory.
#[derive(Debug, Clone)]
pub struct RunData {
    /// The directory.
    pub dir: PathBuf,
    /// A name for legends and file names (the scene's name, made unique by the caller).
    pub label: String,
    /// The resolved scene (`scene.ron`).
    pub scene: Scene,
    /// λ in d from summary.json (`wavelength_d`), if it had one.
    pub wavelength_d: Option<f64>,
    /// The phase-resolved fields.
    pub fields: Fields,
    /// C_xx per bin: (L in d, C_xx, C_xx_fluct).
    pub correlation: Vec<(f64, f64, f64)>,
    /// On a structured bottom, C_xx of the disks above the bumps (`correlation_above.csv`).
    pub correlation_above: Option<AboveBumps>,
    /// The snapshot (`snapshot.csv`).
    pub snapshot: SnapshotData,
}

/// C_xx of the disks above a structured bottom's bumps.
#[derive(Debug, Clone)]
pub struct AboveBumps {
    /// Per bin: (L in d, C_xx, C_xx_fluct).
    pub correlation: Vec<(f64, f64, f64)>,
    /// Its λ in d (summary.json `wavelength_above_d`), if it had one.
    pub wavelength_d: Option<f64>,
}

/// The disks of `snapshot.csv`.
#[derive(Debug, Clone, Default)]
pub struct SnapshotData {
    /// Time of the frame in s.
    pub time_s: f64,
    /// Phase in units of π.
    pub phase_pi: f64,
    /// Disk centres: x from the left wall, z above the plate surface, in d.
    pub centres_d: Vec<Vec2>,
    /// Disk velocities (lab frame) in m/s.
    pub velocities: Vec<Vec2>,
}

fn input(path: &Path, message: impl std::fmt::Display) -> PlotError {
    PlotError::Input(format!("{}: {message}", path.display()))
}

fn read_text(path: &Path) -> Result<String, PlotError> {
    if !path.is_file() {
        return Err(input(path, "missing (is this a directory written by `vibrobed run`?)"));
    }
    std::fs::read_to_string(path).map_err(|e| input(path, e))
}

/// Reads the run directory `dir`.
pub fn read_run(dir: &Path) -> Result<RunData, PlotError> {
    if !dir.is_dir() {
        return Err(PlotError::Input(format!("{}: not a directory", dir.display())));
    }
    let summary_path = dir.join("summary.json");
    let summary: serde_json::Value =
        serde_json::from_str(&read_text(&summary_path)?).map_err(|e| input(&summary_path, e))?;
    let wavelength_d = summary.get("wavelength_d").and_then(serde_json::Value::as_f64);
    let scene_path = dir.join("scene.ron");
    let scene = load_scene_str(&scene_path.display().to_string(), &read_text(&scene_path)?, &[])
        .map_err(|e| PlotError::Input(e.to_string()))?;
    let cell = CellSize { width_d: scene.statistics.cell_width_d, height_d: scene.statistics.cell_height_d };
    let fields = read_fields(&dir.join("fields.csv"), cell)?;
    let correlation = read_correlation(&dir.join("correlation.csv"))?;
    let above_path = dir.join("correlation_above.csv");
    let correlation_above = if above_path.is_file() {
        let wavelength_d = summary.get("wavelength_above_d").and_then(serde_json::Value::as_f64);
        Some(AboveBumps { correlation: read_correlation(&above_path)?, wavelength_d })
    } else {
        None
    };
    let snapshot = read_snapshot(&dir.join("snapshot.csv"))?;
    Ok(RunData {
        dir: dir.to_path_buf(),
        label: scene.name.clone(),
        scene,
        wavelength_d,
        fields,
        correlation,
        correlation_above,
        snapshot,
    })
}

/// A CSV file whose columns are found by name.
struct Csv<'a> {
    path: &'a Path,
    text: String,
    index: Vec<usize>,
}

/// One row, with its required columns in the order asked for.
struct Row<'a> {
    path: &'a Path,
    line: usize,
    values: Vec<&'a str>,
    names: &'a [&'a str],
}

impl Row<'_> {
    fn text(&self, k: usize) -> &str {
        self.values[k]
    }

    fn number(&self, k: usize) -> Result<f64, PlotError> {
        self.values[k].parse::<f64>().map_err(|_| self.bad(k))
    }

    fn optional(&self, k: usize) -> Result<Option<f64>, PlotError> {
        if self.values[k].is_empty() { Ok(None) } else { self.number(k).map(Some) }
    }

    fn index(&self, k: usize) -> Result<usize, PlotError> {
        self.values[k].parse::<usize>().map_err(|_| self.bad(k))
    }

    fn bad(&self, k: usize) -> PlotError {
        PlotError::Input(format!(
            "{}:{}: column {}: not a number: {:?}",
            self.path.display(),
            self.line,
            self.names[k],
            self.values[k]
        ))
    }
}

impl<'a> Csv<'a> {
    fn open(path: &'a Path, names: &[&str]) -> Result<Csv<'a>, PlotError> {
        let text = read_text(path)?;
        let header: Vec<&str> = text.lines().next().unwrap_or("").split(',').map(str::trim).collect();
        let index = names
            .iter()
            .map(|name| {
                header
                    .iter()
                    .position(|h| h == name)
                    .ok_or_else(|| input(path, format!("no column {name:?} in the header")))
            })
            .collect::<Result<_, _>>()?;
        Ok(Csv { path, text, index })
    }

    fn rows<'b>(
        &'b self,
        names: &'b [&'b str],
        mut each: impl FnMut(Row<'b>) -> Result<(), PlotError>,
    ) -> Result<(), PlotError> {
        for (k, line) in self.text.lines().enumerate().skip(1) {
            if line.trim().is_empty() {
                continue;
            }
            let all: Vec<&str> = line.split(',').collect();
            let values = self
                .index
                .iter()
                .map(|&i| all.get(i).copied())
                .collect::<Option<Vec<&str>>>()
                .ok_or_else(|| PlotError::Input(format!("{}:{}: too few columns", self.path.display(), k + 1)))?;
            each(Row { path: self.path, line: k + 1, values, names })?;
        }
        Ok(())
    }
}

/// Reads `fields.csv` of cells of size `cell` back into [`Fields`] (rows in any order; every cell
/// must be present).
pub fn read_fields(path: &Path, cell: CellSize) -> Result<Fields, PlotError> {
    const NAMES: [&str; 12] = [
        "phase", "phase_pi", "column", "layer", "count", "nu", "v_x_m_s", "v_z_m_s", "T_m2_s2", "c_m_s", "Ma", "jammed",
    ];
    let csv = Csv::open(path, &NAMES)?;
    let mut cells = Vec::new();
    csv.rows(&NAMES, |r| {
        let velocity = match (r.optional(6)?, r.optional(7)?) {
            (Some(x), Some(z)) => Some(Vec2::new(x, z)),
            _ => None,
        };
        cells.push(CellField {
            phase: r.index(0)?,
            phase_pi: r.number(1)?,
            column: r.index(2)?,
            layer: r.index(3)?,
            count: r.number(4)?,
            area_fraction: r.number(5)?,
            velocity_m_s: velocity,
            temperature_m2_s2: r.optional(8)?,
            sound_speed_m_s: r.optional(9)?,
            mach: r.optional(10)?,
            jammed: r.text(11) == "1",
        });
        Ok(())
    })?;
    let size = |f: fn(&CellField) -> usize| cells.iter().map(f).max().map_or(0, |m| m + 1);
    let (phases, columns, layers) = (size(|c| c.phase), size(|c| c.column), size(|c| c.layer));
    if cells.is_empty() || cells.len() != phases * columns * layers {
        return Err(input(
            path,
            format!("{} rows, not one per phase ({phases}), column ({columns}) and layer ({layers})", cells.len()),
        ));
    }
    cells.sort_by_key(|c| (c.phase, c.column, c.layer));
    Ok(Fields { cell, phases, columns, layers, cells })
}

/// Reads `correlation.csv`: (L, C_xx, C_xx_fluct) per bin.
pub fn read_correlation(path: &Path) -> Result<Vec<(f64, f64, f64)>, PlotError> {
    const NAMES: [&str; 3] = ["L_d", "C_xx", "C_xx_fluct"];
    let csv = Csv::open(path, &NAMES)?;
    let mut out = Vec::new();
    csv.rows(&NAMES, |r| {
        out.push((r.number(0)?, r.number(1)?, r.number(2)?));
        Ok(())
    })?;
    Ok(out)
}

/// Reads `snapshot.csv`.
pub fn read_snapshot(path: &Path) -> Result<SnapshotData, PlotError> {
    const NAMES: [&str; 6] = ["x_d", "z_d", "v_x_m_s", "v_z_m_s", "time_s", "phase_pi"];
    let csv = Csv::open(path, &NAMES)?;
    let mut s = SnapshotData::default();
    csv.rows(&NAMES, |r| {
        s.centres_d.push(Vec2::new(r.number(0)?, r.number(1)?));
        s.velocities.push(Vec2::new(r.number(2)?, r.number(3)?));
        s.time_s = r.number(4)?;
        s.phase_pi = r.number(5)?;
        Ok(())
    })?;
    Ok(s)
}
