//! Reading a run directory back, checked: `summary.json`, `scene.ron`, `fields.csv`,
//! `correlation.csv` (and `correlation_above.csv`) and `snapshot.csv`. Every failure is
//! [`PlotError::Input`] naming the file (and `file:line` for a bad CSV row):
//!
//! - `summary.json` is a JSON object whose `wavelength_d` is a positive number or null (and
//!   `wavelength_above_d` too, when `correlation_above.csv` is read);
//! - `scene.ron` is a valid scene, and its grid (columns of `statistics.cell_width_d` over
//!   `container.width_d`, layers of `cell_height_d`, `sampling.frames_per_period` phases) is the
//!   grid of `fields.csv`;
//! - every CSV has exactly the header `vibrobed run` writes (`fields.csv` also the header before
//!   T_x and T_z were added, without them), every line has all its fields and ends with a newline;
//!   numbers are finite; counts, ν, T, T_x, T_z, c and Ma are not negative, and T is the mean of
//!   T_x and T_z; a field is empty only where README says it may be (v, T, T_x, T_z and c of an
//!   always empty cell, Ma);
//! - `fields.csv` has exactly one row per (phase, column, layer) in the order `run` writes them
//!   (phase, then column, then layer), its `phase_pi` is the scene's phase and its ν is
//!   count · π/4 / cell area of the scene's cells;
//! - `correlation.csv` has at least one bin, with increasing L ≥ 0;
//! - `snapshot.csv` has one row per disk of the scene (numbered 0, 1, …), all of one frame, inside
//!   the container (to within 1 d).
//!
//! Nothing is allocated from a number read from a file before it is checked against what the file
//! can hold: `fields.csv` is read line by line and only the cells Fig. 1 draws are kept (the
//! request of [`FieldRequest`]) with Fig. 4's sums per (phase, layer), one for the columns of a
//! layer, so a legitimately huge `fields.csv` is read in bounded memory.

mod lines;
mod temperatures;

pub use temperatures::{AxisTemperatures, BANDS};

use super::PlotError;
use crate::math::Vec2;
use crate::output::tables::{CORRELATION_HEADER, FIELDS_HEADER, FIELDS_HEADER_WITHOUT_AXES, SNAPSHOT_HEADER};
use crate::scene::load::read_scene_str;
use crate::scene::model::{Placement, Scene};
use crate::stats::fields::CellField;
use crate::stats::grid::{CellSize, Grid};
use crate::stats::shocks::{Crossing, first_rise};
use lines::{Lines, at, input, open};
use std::ops::Range;
use std::path::{Path, PathBuf};

/// Largest `summary.json` read (bytes).
pub const MAX_SUMMARY_BYTES: u64 = 16 << 20;

/// Largest `scene.ron` read (bytes; a `List` placement of 10⁶ disks is about 60 MB).
pub const MAX_SCENE_BYTES: u64 = 256 << 20;

/// Most phases per sampling period `plot` accepts (`sampling.frames_per_period`).
pub const MAX_PHASES: u32 = 1_000_000;

/// Longest CSV line read (bytes; `run` writes lines of at most about 300).
pub const MAX_LINE_BYTES: u64 = 4096;

/// The shortest possible row of `fields.csv` in bytes: `0,0,0,0,0,0,,,,,,0` and its newline.
const MIN_FIELDS_ROW_BYTES: f64 = 19.0;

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
    /// What Fig. 1 draws of the phase-resolved fields.
    pub fields: FieldWindow,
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

/// Which cells of `fields.csv` to keep: Fig. 1's phases, its window of columns and at most
/// `layers` layers (the height it can draw).
#[derive(Debug, Clone, PartialEq)]
pub struct FieldRequest {
    /// Phase indices drawn (one slot each, repeats allowed).
    pub phases: Vec<usize>,
    /// Columns drawn.
    pub columns: Range<usize>,
    /// Most layers kept (from the bottom).
    pub layers: usize,
}

/// The part of `fields.csv` Fig. 1 draws, with what it needs of the rest: per drawn phase (slot)
/// the area fraction summed over the window per layer and the shock front of the
/// column-averaged Ma profile (`stats::shocks`, over all columns and layers); and Fig. 4's T_x
/// and T_z of every phase.
#[derive(Debug, Clone)]
pub struct FieldWindow {
    /// Size of the cells.
    pub cell: CellSize,
    /// Phases in the file (the scene's N_p).
    pub phases: usize,
    /// Columns in the file (the scene's grid).
    pub columns: usize,
    /// Layers in the file (up to the highest that ever held a disk).
    pub layers: usize,
    /// The request the cells were kept for.
    pub request: FieldRequest,
    /// Layers kept: min(layers, request.layers).
    pub kept_layers: usize,
    /// Phase in units of π of each slot.
    pub phase_pi: Vec<f64>,
    /// Per slot and layer (all layers), ν summed over the window's columns.
    pub window_nu: Vec<Vec<f64>>,
    /// Per slot, the shock front.
    pub fronts: Vec<Option<Crossing>>,
    /// T_x and T_z of every phase and layer, over all columns (None for a `fields.csv` of the
    /// versions before them).
    pub axis_temperatures: Option<AxisTemperatures>,
    /// The kept cells: slot-major, then window column, then layer (`kept_layers` per column).
    cells: Vec<CellField>,
}

impl FieldWindow {
    /// The cell of slot `slot` at (column, layer); None outside what was kept.
    pub fn get(&self, slot: usize, column: usize, layer: usize) -> Option<&CellField> {
        let window = &self.request.columns;
        let inside = slot < self.request.phases.len() && window.contains(&column) && layer < self.kept_layers;
        inside.then(|| &self.cells[(slot * window.len() + column - window.start) * self.kept_layers + layer])
    }
}

fn read_text(path: &Path, max_bytes: u64) -> Result<String, PlotError> {
    let text = crate::output::read_at_most(open(path)?, max_bytes).map_err(|e| input(path, e))?;
    text.ok_or_else(|| input(path, format!("larger than {max_bytes} bytes: not a file `vibrobed run` writes")))
}

/// The line (1-based) of the first occurrence of `"key"` in JSON `text` (1 if absent).
fn json_line(text: &str, key: &str) -> usize {
    text.find(&format!("\"{key}\"")).map_or(1, |i| text[..i].matches('\n').count() + 1)
}

/// `key` of the summary object: a positive number or null (absent counts as malformed).
fn wavelength(
    path: &Path,
    text: &str,
    summary: &serde_json::Map<String, serde_json::Value>,
    key: &str,
) -> Result<Option<f64>, PlotError> {
    match summary.get(key) {
        None => Err(input(path, format!("no key {key:?} (a number or null)"))),
        Some(serde_json::Value::Null) => Ok(None),
        Some(v) => match v.as_f64() {
            Some(l) if l.is_finite() && l > 0.0 => Ok(Some(l)),
            _ => Err(at(path, json_line(text, key), format!("{key}: must be a positive number of d or null, not {v}"))),
        },
    }
}

/// The number of disks of a scene.
fn disk_count(scene: &Scene) -> usize {
    match &scene.disks.placement {
        Placement::List(list) => list.len(),
        _ => scene.disks.count,
    }
}

/// Reads the run directory `dir`; `request` says which cells of `fields.csv` to keep, from the
/// scene, its grid's column count and the summary's λ.
pub fn read_run(
    dir: &Path,
    request: impl FnOnce(&Scene, usize, Option<f64>) -> FieldRequest,
) -> Result<RunData, PlotError> {
    if !dir.is_dir() {
        return Err(PlotError::Input(format!("{}: not a directory", dir.display())));
    }
    let summary_path = dir.join("summary.json");
    let text = read_text(&summary_path, MAX_SUMMARY_BYTES)?;
    let summary: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| at(&summary_path, e.line(), format!("column {}: {e}", e.column())))?;
    let Some(summary) = summary.as_object() else {
        return Err(input(&summary_path, "not a JSON object (is this a summary written by `vibrobed run`?)"));
    };
    let wavelength_d = wavelength(&summary_path, &text, summary, "wavelength_d")?;

    let scene_path = dir.join("scene.ron");
    // Parsed and range checked, but not budgeted for a run nor placed: plot sizes nothing from
    // it before checking it against fields.csv.
    let scene = read_scene_str(&scene_path.display().to_string(), &read_text(&scene_path, MAX_SCENE_BYTES)?)
        .map_err(|e| PlotError::Input(e.to_string()))?;
    if scene.sampling.frames_per_period > MAX_PHASES {
        return Err(input(
            &scene_path,
            format!(
                "sampling.frames_per_period: {} phases; plot draws at most {MAX_PHASES}",
                scene.sampling.frames_per_period
            ),
        ));
    }
    let cell = CellSize { width_d: scene.statistics.cell_width_d, height_d: scene.statistics.cell_height_d };
    let grid = Grid::new(scene.disks.diameter_m, scene.container.width_d, scene.container.height_d, cell);
    // The least rows the grid needs (one layer per column), against what fields.csv can hold,
    // before anything is sized from the scene.
    let fields_path = dir.join("fields.csv");
    let bytes = open(&fields_path)?.metadata().map_err(|e| input(&fields_path, e))?.len();
    let columns_f = (scene.container.width_d / cell.width_d - 1e-9).ceil().max(1.0);
    let least_rows = f64::from(scene.sampling.frames_per_period) * columns_f;
    if least_rows * MIN_FIELDS_ROW_BYTES > bytes as f64 {
        return Err(PlotError::Input(format!(
            "{}: {bytes} bytes cannot hold the {least_rows} rows (or more) of the {} phases × {columns_f} columns of \
             {} (sampling.frames_per_period; container.width_d / statistics.cell_width_d): cut short, or not \
             written with this scene",
            fields_path.display(),
            scene.sampling.frames_per_period,
            scene_path.display()
        )));
    }
    let request = request(&scene, grid.columns(), wavelength_d);
    let fields = read_fields(&fields_path, &scene, &grid, request)?;

    let correlation = read_correlation(&dir.join("correlation.csv"))?;
    let above_path = dir.join("correlation_above.csv");
    let correlation_above = if above_path.is_file() {
        let wavelength_d = wavelength(&summary_path, &text, summary, "wavelength_above_d")?;
        Some(AboveBumps { correlation: read_correlation(&above_path)?, wavelength_d })
    } else {
        None
    };
    let snapshot = read_snapshot(&dir.join("snapshot.csv"), &scene)?;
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

/// T_x and T_z of a `fields.csv` row (columns 12 and 13), both empty or both numbers ≥ 0 whose
/// mean is the row's T.
fn axis_temperature(row: &lines::Row<'_>, temperature: Option<f64>) -> Result<Option<Vec2>, PlotError> {
    let axes = match (row.optional(12, true)?, row.optional(13, true)?) {
        (Some(x), Some(z)) => Vec2::new(x, z),
        (None, None) => return Ok(None),
        _ => return Err(row.error("T_x_m2_s2 and T_z_m2_s2: one is empty, the other not")),
    };
    let mean = 0.5 * (axes.x + axes.y);
    match temperature {
        Some(t) if (t - mean).abs() <= 1e-9 * mean => Ok(Some(axes)),
        _ => Err(row.error(format!(
            "T_m2_s2 {} is not the mean {mean} of T_x_m2_s2 and T_z_m2_s2",
            temperature.map_or_else(|| "(empty)".to_string(), |t| t.to_string())
        ))),
    }
}

/// (phase, column, layer) of a row, for messages.
fn key_text((p, c, l): (usize, usize, usize)) -> String {
    format!("(phase {p}, column {c}, layer {l})")
}

/// Reads `fields.csv` of the scene's `grid`, checked (see the module doc), keeping what
/// `request` asks for.
pub fn read_fields(path: &Path, scene: &Scene, grid: &Grid, request: FieldRequest) -> Result<FieldWindow, PlotError> {
    let mut lines = Lines::open_any(path, &[FIELDS_HEADER, FIELDS_HEADER_WITHOUT_AXES])?;
    let with_axes = lines.columns() == FIELDS_HEADER.split(',').count();
    let phases = scene.sampling.frames_per_period as usize;
    let period_cycles = f64::from(scene.sampling.period_cycles);
    let (columns, grid_layers) = (grid.columns(), grid.layers());
    let cell = grid.cell_size();
    let slots = request.phases.len();
    let window = request.columns.clone();
    let mut out = FieldWindow {
        cell,
        phases,
        columns,
        layers: 0,
        kept_layers: 0,
        phase_pi: vec![0.0; slots],
        window_nu: vec![Vec::new(); slots],
        fronts: vec![None; slots],
        axis_temperatures: with_axes.then(|| AxisTemperatures::new(phases)),
        cells: Vec::new(),
        request,
    };
    // Per slot: the kept cells of each window column; (weight, weighted sum) of Ma per layer.
    let mut kept: Vec<Vec<Vec<CellField>>> = vec![vec![Vec::new(); window.len()]; slots];
    let mut mach: Vec<Vec<(f64, f64)>> = vec![Vec::new(); slots];
    let mut layers: Option<usize> = None;
    let mut last: Option<(usize, usize, usize)> = None;
    let mut last_line = 1;
    while let Some(row) = lines.next()? {
        let key = (row.index(0)?, row.index(2)?, row.index(3)?);
        let (phase, column, layer) = key;
        if phase >= phases {
            return Err(row.error(format!(
                "phase {phase}: the scene has {phases} phases (sampling.frames_per_period of scene.ron)"
            )));
        }
        if column >= columns {
            return Err(row.error(format!(
                "column {column}: the scene's grid has {columns} columns (container.width_d / \
                 statistics.cell_width_d of scene.ron)"
            )));
        }
        if layer >= grid_layers {
            return Err(row.error(format!(
                "layer {layer}: the scene's grid has {grid_layers} layers (container.height_d / \
                 statistics.cell_height_d of scene.ron)"
            )));
        }
        // The row expected here: (0, 0, 0) first, then layer by layer, column by column. The
        // layer count is known at the end of the first column.
        let mut also = None;
        let expected = match last {
            None => (0, 0, 0),
            Some((p, c, l)) => {
                if layers.is_none() && key != (p, c, l + 1) {
                    layers = Some(l + 1);
                    also = Some((p, c, l + 1));
                }
                match layers {
                    Some(n) if l + 1 >= n => {
                        if c + 1 < columns {
                            (p, c + 1, 0)
                        } else {
                            (p + 1, 0, 0)
                        }
                    }
                    _ => (p, c, l + 1),
                }
            }
        };
        if key != expected {
            let belongs = match also {
                Some(other) => format!("{} or {}", key_text(other), key_text(expected)),
                None => key_text(expected),
            };
            return Err(row.error(format!(
                "the row of {} where that of {belongs} belongs: fields.csv has one row per (phase, column, \
                 layer), in the order `vibrobed run` writes them (a row missing, repeated or moved?)",
                key_text(key),
            )));
        }
        last = Some(key);
        last_line = row.line;

        let phase_pi = row.number(1)?;
        let expected_pi = 2.0 * period_cycles * phase as f64 / phases as f64;
        if (phase_pi - expected_pi).abs() > 1e-9 * expected_pi.abs().max(1.0) {
            return Err(row.bad(1, &format!("not phase {phase}'s {expected_pi} of the scene's sampling")));
        }
        let count = row.non_negative(4)?;
        let area_fraction = row.non_negative(5)?;
        let cell_area = grid.column_width_d(column) * grid.layer_height_d(layer);
        let expected_nu = count * std::f64::consts::PI / 4.0 / cell_area;
        if (area_fraction - expected_nu).abs() > 1e-9 * expected_nu.abs() + 1e-12 {
            return Err(row.bad(
                5,
                &format!(
                    "not count·π/4 / cell area = {expected_nu} for the scene's {} d × {} d cells \
                     (statistics.cell_width_d, cell_height_d of scene.ron)",
                    cell.width_d, cell.height_d
                ),
            ));
        }
        let velocity = match (row.optional(6, false)?, row.optional(7, false)?) {
            (Some(x), Some(z)) => Some(Vec2::new(x, z)),
            (None, None) => None,
            _ => return Err(row.error("v_x_m_s and v_z_m_s: one is empty, the other not")),
        };
        let temperature = row.optional(8, true)?;
        let sound_speed = row.optional(9, true)?;
        let mach_number = row.optional(10, true)?;
        let axis_temperature = if with_axes { axis_temperature(&row, temperature)? } else { None };
        let occupied = count > 0.0;
        if occupied
            && (velocity.is_none()
                || temperature.is_none()
                || sound_speed.is_none()
                || (with_axes && axis_temperature.is_none()))
        {
            return Err(row.error(
                "a cell with disks (count > 0) has an empty v_x_m_s, v_z_m_s, T_m2_s2, c_m_s, T_x_m2_s2 or T_z_m2_s2",
            ));
        }
        if !occupied
            && (velocity.is_some()
                || temperature.is_some()
                || sound_speed.is_some()
                || mach_number.is_some()
                || axis_temperature.is_some())
        {
            return Err(row.error("an always empty cell (count 0) has values: its fields must be empty"));
        }
        let jammed = match row.values[11] {
            "0" => false,
            "1" => true,
            _ => return Err(row.bad(11, "not 0 or 1")),
        };
        if let (Some(sums), Some(axes)) = (&mut out.axis_temperatures, axis_temperature) {
            sums.add(phase, phase_pi, layer, count, axes);
        }
        for slot in (0..slots).filter(|&s| out.request.phases[s] == phase) {
            out.phase_pi[slot] = phase_pi;
            let profile = &mut mach[slot];
            if profile.len() <= layer {
                profile.resize(layer + 1, (0.0, 0.0));
                out.window_nu[slot].resize(layer + 1, 0.0);
            }
            if let Some(ma) = mach_number {
                profile[layer].0 += count;
                profile[layer].1 += count * ma;
            }
            if window.contains(&column) {
                out.window_nu[slot][layer] += area_fraction;
                if layer < out.request.layers {
                    kept[slot][column - window.start].push(CellField {
                        phase,
                        phase_pi,
                        column,
                        layer,
                        count,
                        area_fraction,
                        velocity_m_s: velocity,
                        temperature_m2_s2: temperature,
                        axis_temperature_m2_s2: axis_temperature,
                        sound_speed_m_s: sound_speed,
                        mach: mach_number,
                        jammed,
                    });
                }
            }
        }
    }
    let Some(last) = last else { return Err(input(path, "no rows")) };
    let layers = layers.unwrap_or(last.2 + 1);
    let end = (phases - 1, columns - 1, layers - 1);
    if last != end {
        return Err(at(
            path,
            last_line,
            format!(
                "the file ends with the row of {}; the scene's {phases} phases × {columns} columns × {layers} layers \
                 end with {} (a file cut short, or another scene.ron?)",
                key_text(last),
                key_text(end)
            ),
        ));
    }
    out.layers = layers;
    out.kept_layers = layers.min(out.request.layers);
    out.fronts = mach
        .iter()
        .map(|profile| {
            let values: Vec<Option<f64>> = profile.iter().map(|&(w, s)| (w > 0.0).then(|| s / w)).collect();
            first_rise(&values, cell)
        })
        .collect();
    out.cells = kept.into_iter().flatten().flatten().collect();
    Ok(out)
}

/// Reads `correlation.csv` (or `correlation_above.csv`): (L, C_xx, C_xx_fluct) per bin.
pub fn read_correlation(path: &Path) -> Result<Vec<(f64, f64, f64)>, PlotError> {
    /// Larger values are not a correlation of disks (and would overflow the axis ranges).
    const MAX_ABS: f64 = 1e30;
    let mut lines = Lines::open(path, CORRELATION_HEADER)?;
    let mut out: Vec<(f64, f64, f64)> = Vec::new();
    while let Some(row) = lines.next()? {
        let (l, c, f) = (row.number(0)?, row.number(1)?, row.number(2)?);
        if l < 0.0 || out.last().is_some_and(|p| l <= p.0) {
            return Err(row.bad(0, "the lags must be increasing from 0 on"));
        }
        for (k, v) in [(1, c), (2, f)] {
            if v.abs() > MAX_ABS {
                return Err(row.bad(k, "implausibly large"));
            }
        }
        out.push((l, c, f));
    }
    if out.is_empty() {
        return Err(input(path, "no rows (C_xx has at least one bin)"));
    }
    Ok(out)
}

/// Reads `snapshot.csv` of `scene`: one row per disk, of one frame.
pub fn read_snapshot(path: &Path, scene: &Scene) -> Result<SnapshotData, PlotError> {
    let mut lines = Lines::open(path, SNAPSHOT_HEADER)?;
    let disks = disk_count(scene);
    let (width, height) = (scene.container.width_d, scene.container.height_d);
    let mut s = SnapshotData::default();
    let mut frame: Option<(String, String, String)> = None;
    while let Some(row) = lines.next()? {
        let disk = row.index(0)?;
        let n = s.centres_d.len();
        if disk != n {
            return Err(row.bad(0, &format!("disks are numbered 0, 1, … in order; expected {n}")));
        }
        if n >= disks {
            return Err(row.error(format!("more rows than the scene's {disks} disks (scene.ron)")));
        }
        let (x, z) = (row.number(1)?, row.number(2)?);
        if !(-1.0..=width + 1.0).contains(&x) {
            return Err(row.bad(1, &format!("outside the container, 0…{width} d wide (scene.ron)")));
        }
        if !(-1.0..=height + 1.0).contains(&z) {
            return Err(row.bad(2, &format!("outside the container, 0…{height} d high (scene.ron)")));
        }
        let velocity = Vec2::new(row.number(3)?, row.number(4)?);
        row.number(5)?;
        for k in 6..row.values.len() {
            if k == 7 {
                row.index(k)?;
            } else {
                row.number(k)?;
            }
        }
        let this = (row.values[6].to_string(), row.values[7].to_string(), row.values[8].to_string());
        match &frame {
            None => {
                let phase = row.index(7)?;
                if phase >= scene.sampling.frames_per_period as usize {
                    return Err(row.bad(7, "beyond the scene's sampling.frames_per_period (scene.ron)"));
                }
                s.time_s = row.number(6)?;
                s.phase_pi = row.number(8)?;
                frame = Some(this);
            }
            Some(first) if *first != this => {
                return Err(row.error("time_s, phase and phase_pi differ from the first row's: one frame has one time"));
            }
            Some(_) => {}
        }
        s.centres_d.push(Vec2::new(x, z));
        s.velocities.push(velocity);
    }
    match s.centres_d.len() {
        0 => Err(input(path, "no rows (the run took no frame? the snapshot has one row per disk)")),
        n if n != disks => Err(input(path, format!("{n} rows, not one per disk of the scene's {disks} (scene.ron)"))),
        _ => Ok(s),
    }
}
