//! The resource budget of a scene: the bytes a run will allocate and write, estimated from the
//! scene's numbers before anything is allocated, and checked against [`Limits`].
//!
//! Every term names the allocation it stands for (file and field), and is computed in `f64`
//! (no overflow, whatever the numbers); sizes of the element types are those of the current
//! code (a `Vec2` is 16 bytes, a `Complex<f64>` 16). The estimate is of one run with the event
//! scheme or the step scheme, whichever needs more, its statistics and its files; `validate`
//! keeps up to two runs' statistics alive, which the limit's margin (half the memory) covers.
//!
//! The budget runs on a scene that passed [`super::validate::ranges`] (finite numbers in range)
//! and before the placement: the initial placement's grid is one of its terms.

use super::error::Issue;
use super::model::{Bottom, Disks, Drive, Placement, Scene};
use crate::physics::effects::Schedule;
use crate::trajectory::Selection;
use crate::trajectory::format::frame_bytes_bound;
use std::f64::consts::PI;
use std::fmt;

/// Default cap on the files of one run: 1 GiB.
pub const DEFAULT_OUTPUT_LIMIT: u64 = 1 << 30;

/// Memory limit when `/proc/meminfo` cannot be read: 4 GiB.
pub const FALLBACK_MEMORY_LIMIT: u64 = 4 << 30;

/// Typical bytes of a row of `fields.csv` for a cell that was always empty (its fields blank).
pub const EMPTY_ROW_BYTES: f64 = 32.0;

/// The process itself (binary, libraries, stacks, allocator slack), measured: ~16 MiB.
pub const BASELINE_BYTES: f64 = 16.0 * 1024.0 * 1024.0;

/// The fraction of the machine's physical memory (`MemTotal`) a run may use by default.
pub const DEFAULT_MEMORY_FRACTION: f64 = 0.5;

/// Typical bytes of a row of `fields.csv` for an occupied cell (14 columns, most of them
/// full-precision floats; 166 B on average in the paper's run).
pub const FIELDS_ROW_BYTES: f64 = 170.0;

/// The limits a scene's estimate is checked against.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Limits {
    /// Bytes of memory a run may allocate.
    pub memory: u64,
    /// Where the memory limit comes from (shown in messages), e.g. `--max-memory`.
    pub memory_source: String,
    /// Bytes a run may write.
    pub output: u64,
    /// Where the output limit comes from.
    pub output_source: String,
}

impl Default for Limits {
    /// [`DEFAULT_MEMORY_FRACTION`] of `MemTotal` (or [`FALLBACK_MEMORY_LIMIT`]) and
    /// [`DEFAULT_OUTPUT_LIMIT`].
    fn default() -> Self {
        let (memory, memory_source) = match physical_memory() {
            Some(total) => ((total as f64 * DEFAULT_MEMORY_FRACTION) as u64, "half the physical memory".to_string()),
            None => (FALLBACK_MEMORY_LIMIT, "the default, /proc/meminfo being unreadable".to_string()),
        };
        Limits { memory, memory_source, output: DEFAULT_OUTPUT_LIMIT, output_source: "the default".to_string() }
    }
}

impl Limits {
    /// The default limits with the memory and/or the output limit given (by `--max-memory`,
    /// `--max-output`).
    pub fn with(memory: Option<u64>, output: Option<u64>) -> Limits {
        let mut limits = Limits::default();
        if let Some(memory) = memory {
            limits.memory = memory;
            limits.memory_source = "--max-memory".into();
        }
        if let Some(output) = output {
            limits.output = output;
            limits.output_source = "--max-output".into();
        }
        limits
    }
}

/// `MemTotal` of `/proc/meminfo`, in bytes.
pub fn physical_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kib.checked_mul(1024)
}

/// Parses a size: bytes (`1000000`), or a number with a binary suffix `K`, `M`, `G`, `T`
/// (optionally followed by `B` or `iB`: `512M`, `8G`, `1.5GiB`).
pub fn parse_size(text: &str) -> Result<u64, String> {
    let t = text.trim();
    let split = t.find(|c: char| !(c.is_ascii_digit() || c == '.')).unwrap_or(t.len());
    let (number, suffix) = t.split_at(split);
    let scale: f64 = match suffix.trim().to_ascii_uppercase().as_str() {
        "" | "B" => 1.0,
        "K" | "KB" | "KIB" => 1024.0,
        "M" | "MB" | "MIB" => 1024f64.powi(2),
        "G" | "GB" | "GIB" => 1024f64.powi(3),
        "T" | "TB" | "TIB" => 1024f64.powi(4),
        _ => return Err(format!("`{text}` is not a size: write bytes or a number with K, M, G or T, e.g. 512M, 8G")),
    };
    let value: f64 = number.parse().map_err(|_| format!("`{text}` is not a size: e.g. 512M, 8G, 1000000"))?;
    let bytes = value * scale;
    if !(bytes >= 1.0 && bytes < 2f64.powi(63)) {
        return Err(format!("`{text}`: a size must be at least 1 byte and below 8 EiB"));
    }
    Ok(bytes as u64)
}

/// Bytes as text: `512 B`, `3.2 KiB`, `12.0 MiB`, `1.50 GiB`, `3.0e6 GiB` for the absurd.
pub fn format_bytes(bytes: f64) -> String {
    const KIB: f64 = 1024.0;
    if bytes < KIB {
        format!("{bytes:.0} B")
    } else if bytes < KIB * KIB {
        format!("{:.1} KiB", bytes / KIB)
    } else if bytes < KIB.powi(3) {
        format!("{:.1} MiB", bytes / KIB.powi(2))
    } else if bytes < 1e6 * KIB.powi(3) {
        format!("{:.2} GiB", bytes / KIB.powi(3))
    } else {
        format!("{:.1e} GiB", bytes / KIB.powi(3))
    }
}

/// What a part of the estimate is: memory, or a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Allocated by any run.
    Memory,
    /// Allocated only by the event scheme.
    Event,
    /// Allocated only by the step scheme.
    Step,
    /// Written to the output directory.
    Output,
}

/// One term of the estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// What it is (and where it is allocated).
    pub name: &'static str,
    /// Memory or file.
    pub kind: Kind,
    /// Bytes.
    pub bytes: f64,
}

/// The estimated memory and output of a run of a scene, part by part.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// The parts.
    pub parts: Vec<Part>,
}

impl Estimate {
    /// Bytes of memory: the parts common to both schemes plus the larger scheme's.
    pub fn memory_bytes(&self) -> f64 {
        let sum = |kind: Kind| self.parts.iter().filter(|p| p.kind == kind).map(|p| p.bytes).sum::<f64>();
        sum(Kind::Memory) + sum(Kind::Event).max(sum(Kind::Step))
    }

    /// Bytes of the output files.
    pub fn output_bytes(&self) -> f64 {
        self.parts.iter().filter(|p| p.kind == Kind::Output).map(|p| p.bytes).sum()
    }

    /// The largest part of `kinds`.
    fn largest(&self, kinds: &[Kind]) -> Option<&Part> {
        self.parts.iter().filter(|p| kinds.contains(&p.kind)).max_by(|a, b| a.bytes.total_cmp(&b.bytes))
    }
}

impl fmt::Display for Estimate {
    /// Two summary lines, then one line per part.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "memory (estimate)      {}", format_bytes(self.memory_bytes()))?;
        writeln!(f, "output (estimate)      {}", format_bytes(self.output_bytes()))?;
        for p in &self.parts {
            let kind = match p.kind {
                Kind::Memory => "memory",
                Kind::Event => "memory, event scheme",
                Kind::Step => "memory, step scheme",
                Kind::Output => "file",
            };
            writeln!(f, "  {:<58} {:>11}  ({kind})", p.name, format_bytes(p.bytes))?;
        }
        Ok(())
    }
}

fn next_power_of_two(x: f64) -> f64 {
    if x <= 1.0 { 1.0 } else { 2f64.powf(x.log2().ceil()) }
}

/// The scene's estimate (see the module doc; meaningful for a scene that passed the range checks).
pub fn estimate(scene: &Scene) -> Estimate {
    let (n, list) = match &scene.disks.placement {
        Placement::List(list) => (list.len(), true),
        _ => (scene.disks.count, false),
    };
    estimate_for(scene, n as f64, list)
}

/// [`estimate`] for `n` disks, given in a List if `list` (the scene's own placement is not read
/// for these two).
fn estimate_for(scene: &Scene, n: f64, list: bool) -> Estimate {
    let mut parts = Vec::new();
    let mut part = |name: &'static str, kind: Kind, bytes: f64| parts.push(Part { name, kind, bytes });
    let d = scene.disks.diameter_m;
    let (w, h) = (scene.container.width_d, scene.container.height_d);
    // Plate amplitude in d (effects.rs: SineDrive::from_gamma, A = Γ g / ω²).
    let amplitude_d = match scene.drive {
        Drive::Sine { frequency_hz, gamma } => gamma * scene.gravity_m_s2 / (2.0 * PI * frequency_hz).powi(2) / d,
        Drive::Fixed { .. } => 0.0,
    };

    // event/cells.rs Grid::new: cells of 1 d (× 1 + 1e-6) over W × (H + 2A), `capacity` u32
    // slots per cell (`slots`) and one u8 count per cell (`counts`).
    let size = 1.0 + 1e-6;
    let columns = (w / size).floor().max(1.0);
    let rows = ((h + 2.0 * amplitude_d) / size).floor().max(1.0);
    let per_side = |length: f64| (length * std::f64::consts::SQRT_2 / (1.0 - 1e-3)).floor() + 1.0;
    let capacity = per_side(w / columns) * per_side((h + 2.0 * amplitude_d) / rows);
    let cells = columns * rows;
    part("event cell grid (event/cells.rs Grid)", Kind::Event, cells * (capacity * 4.0 + 1.0));
    // event/engine/: `disks` (disk.rs Disk, 64 B, one cache line), `booked` (8 B) and
    // collapse.rs `bursts` (80 B; neither in a lossless scene), `plans` (predict.rs Plan, 32 B), pace.rs
    // `hits` (4 B), the frame buffers (positions, velocities, spins: 40 B) and `final_state`
    // (40 B); the structured bottom's per-column feature ranges (8 B a column).
    let structure = if matches!(scene.bottom, Bottom::Structured { .. }) { columns * 8.0 } else { 0.0 };
    let bursts_and_booked = if scene.dissipative() { 80.0 + 8.0 } else { 0.0 };
    part(
        "event per-disk state (event/engine/)",
        Kind::Event,
        n * (64.0 + 32.0 + bursts_and_booked + 4.0 + 80.0) + structure,
    );
    // calendar.rs TreeCalendar::with_keys(n + 2): 2 (n + 2) nodes of u128.
    part("event calendar (event/calendar.rs)", Kind::Event, 2.0 * (n + 2.0) * 16.0);
    // step/scheme.rs: position, velocity (16 B each), spin, clock (8 B), used (1 B), contacts
    // (~40 B), frame copies (32 B); step/neighbours.rs: `anchor`, `folded` (16 B each) and
    // `pairs` (8 B a pair, about 2.6 a disk in a bed with the 0.5 d skin: 8 counted); step/cells.rs:
    // `cell_of`, `members` (4 B a disk) and `start`, `fill` (4 B a cell each) over at most the
    // span of the container and the plate.
    part(
        "step scheme per-disk state (step/scheme.rs, step/neighbours.rs)",
        Kind::Step,
        n * (16.0 * 2.0 + 8.0 * 2.0 + 1.0 + 40.0 + 32.0 + 8.0 + 16.0 * 2.0 + 8.0 * 8.0),
    );
    part("step scheme cell list (step/cells.rs)", Kind::Step, cells * 8.0);
    // initial.rs: the initial disks (40 B each), and for Random the placement's grid of 1 d
    // cells (`head`, 4 B a cell over ceil(W) × ceil(H)), `next` and `sites` (4 + 16 B a disk).
    let placement_grid = match scene.disks.placement {
        Placement::Random if !list => w.ceil().max(1.0) * h.ceil().max(1.0) * 4.0 + n * 20.0,
        _ => 0.0,
    };
    part("initial state and placement grid (initial.rs)", Kind::Memory, n * 40.0 + placement_grid);
    part("process baseline (binary, libraries, stacks)", Kind::Memory, BASELINE_BYTES);

    // stats/grid.rs Grid::new: columns × layers of the statistics cells.
    let stats = &scene.statistics;
    let count = |span: f64| (span - 1e-9).ceil().max(1.0);
    let stat_columns = count(w / stats.cell_width_d);
    let layers = count(h / stats.cell_height_d);
    let stat_cells = stat_columns * layers;
    let phases = f64::from(scene.sampling.frames_per_period);
    // stats/moments.rs Moments::new: `reference` (Vec2, 16 B), `pooled` (Sums, 32 B) and
    // `per_frame` ((f64, u64), 16 B) per (phase, cell); `scratch` (32 B) and `touched` (8 B)
    // per cell; `frames`, `plate_velocity` per phase.
    part(
        "statistics moments (stats/moments.rs)",
        Kind::Memory,
        phases * stat_cells * 64.0 + stat_cells * 40.0 + phases * 16.0,
    );
    // stats/fields.rs Fields::build: one CellField (~128 B) per (phase, column, layer), built
    // when the files are written; stats/shocks.rs, profiles.rs: per (phase, layer), small.
    part(
        "statistics fields table (stats/fields.rs)",
        Kind::Memory,
        phases * stat_cells * 128.0 + phases * layers * 48.0,
    );
    // stats/correlation.rs PairCorrelation::new: M = ceil(5 W / Δ) fine bins, FFT size
    // S = next_pow2(2M); `buffer`, `scratch`, `uniform` (Complex, 16 B), `power`, `power_fluct`
    // (8 B), the forward and inverse plans' twiddles (~16 B each) and, at the end, `binned`'s
    // spectrum and scratch (16 B each): ~128 B per S. Twice on a structured bottom.
    let fine = (w / (stats.correlation_bin_d / 5.0) - 1e-9).ceil().max(1.0);
    let fft = next_power_of_two(2.0 * fine);
    let correlations = if matches!(scene.bottom, Bottom::Structured { .. }) { 2.0 } else { 1.0 };
    part("statistics C_xx histogram (stats/correlation.rs)", Kind::Memory, correlations * fft * 128.0);
    // stats/surface.rs SurfaceSpectrum::new: FFT of next_pow2(16 × full columns): `buffer`,
    // `scratch` (16 B), `power` (8 B), the plan (16 B); `window`, `profile`, `counts` (8 B a
    // column); `heights` (8 B a disk); stats/mod.rs `cells` (8 B a disk), `above` (16 B a
    // disk), the snapshot copy (stats/snapshot.rs, 40 B a disk).
    let full_columns = (w / stats.cell_width_d + 1e-9).floor().clamp(1.0, stat_columns);
    let surface_fft = next_power_of_two(16.0 * full_columns);
    part(
        "statistics surface spectrum, snapshot (stats/surface.rs)",
        Kind::Memory,
        surface_fft * 56.0 + full_columns * 24.0 + n * (8.0 + 8.0 + 16.0 + 40.0),
    );
    // stats/onset.rs: one PeriodModulation (40 B) per sampling period with frames.
    let frames = (scene.run.cycles * phases / f64::from(scene.sampling.period_cycles)).floor().max(0.0);
    let frames = scene.run.max_events.map_or(frames, |m| frames.min(m as f64));
    let periods = (frames / phases).ceil() + 1.0;
    part("statistics onset periods (stats/onset.rs)", Kind::Memory, periods * 40.0);

    // The files (output/tables.rs, output/summary.rs).
    // fields.csv: every (phase, column, layer) up to the highest layer reached; a row of an
    // occupied cell ~FIELDS_ROW_BYTES, of an empty one ~EMPTY_ROW_BYTES. At most one cell per disk
    // and frame is occupied.
    let rows = phases * stat_cells;
    let occupied = rows.min(n * frames.max(1.0));
    part("fields.csv", Kind::Output, occupied * FIELDS_ROW_BYTES + (rows - occupied) * EMPTY_ROW_BYTES);
    let bins = (fine / 5.0).floor() + 1.0;
    part("correlation.csv (and correlation_above.csv)", Kind::Output, correlations * bins * 60.0);
    part("shocks.csv, mach_profile.csv", Kind::Output, phases * 120.0 + phases * layers * 60.0);
    part("onset.csv", Kind::Output, periods * 80.0);
    part("snapshot.csv", Kind::Output, n * 200.0);
    part("summary.json, scene.ron", Kind::Output, 8192.0 + if list { n * 120.0 } else { 0.0 });
    part(
        "fields.pvd, fields/ (output/vtk)",
        Kind::Output,
        crate::output::vtk::estimated_bytes(phases as usize, stat_columns as usize, layers as usize),
    );
    // trajectory/format.rs: the selected frames (at most `frames`) in each format asked for.
    let selection = Selection::of(scene);
    if selection.is_on() {
        let schedule = Schedule::of(scene);
        let written =
            selection.count_bound(frames as u64, schedule.first_frame, schedule.frame_spacing, phases as usize);
        let (xyz, lammps) = frame_bytes_bound(n);
        part("trajectory.xyz (output.trajectory_*)", Kind::Output, written as f64 * xyz);
        if scene.output.lammps_dump {
            part("trajectory.lammpstrj (output.lammps_dump)", Kind::Output, written as f64 * lammps);
        }
    }
    Estimate { parts }
}

/// A change of one field to a modest value (the paper's).
type Change = Box<dyn Fn(&mut Scene)>;

/// The fields that can drive an estimate up, each with a modest value (the paper's) to try in
/// its place: the one whose modest value lowers the estimate most is named in the error.
fn candidates(scene: &Scene) -> Vec<(&'static str, Change)> {
    let mut out: Vec<(&'static str, Change)> = vec![
        ("disks.count", Box::new(|s| s.disks.count = s.disks.count.min(2500))),
        ("container.width_d", Box::new(|s| s.container.width_d = s.container.width_d.min(200.0))),
        ("container.height_d", Box::new(|s| s.container.height_d = s.container.height_d.min(100.0))),
    ];
    if let Drive::Sine { frequency_hz, gamma } = scene.drive {
        out.push((
            "drive.frequency_hz",
            Box::new(move |s| s.drive = Drive::Sine { frequency_hz: frequency_hz.max(20.0), gamma }),
        ));
        out.push(("drive.gamma", Box::new(move |s| s.drive = Drive::Sine { frequency_hz, gamma: gamma.min(4.0) })));
    }
    out.push(("gravity_m_s2", Box::new(|s| s.gravity_m_s2 = s.gravity_m_s2.min(9.81))));
    out.push(("disks.diameter_m", Box::new(|s| s.disks.diameter_m = s.disks.diameter_m.max(3e-4))));
    out.push((
        "sampling.frames_per_period",
        Box::new(|s| s.sampling.frames_per_period = s.sampling.frames_per_period.min(50)),
    ));
    out.push(("statistics.cell_width_d", Box::new(|s| s.statistics.cell_width_d = s.statistics.cell_width_d.max(2.0))));
    out.push((
        "statistics.cell_height_d",
        Box::new(|s| s.statistics.cell_height_d = s.statistics.cell_height_d.max(1.0)),
    ));
    out.push((
        "statistics.correlation_bin_d",
        Box::new(|s| s.statistics.correlation_bin_d = s.statistics.correlation_bin_d.max(1.0)),
    ));
    out.push(("run.cycles", Box::new(|s| s.run.cycles = s.run.cycles.min(200.0))));
    out.push(("output.trajectory_every", Box::new(|s| s.output = Default::default())));
    out
}

/// The field whose modest value lowers `measure` most (`fallback` if none lowers it), and the
/// others that lower it (related fields: a `--set` of one of them is blamed).
fn driver(scene: &Scene, measure: fn(&Estimate) -> f64, fallback: &'static str) -> (&'static str, Vec<String>) {
    let now = measure(&estimate(scene));
    // A List's disks are not needed for the estimate, only their number: the changes are tried
    // on a copy without them, whose `count` is that number.
    let (count, list) = match &scene.disks.placement {
        Placement::List(disks) => (disks.len(), true),
        _ => (scene.disks.count, false),
    };
    let d = &scene.disks;
    let disks = Disks {
        count,
        diameter_m: d.diameter_m,
        mass_kg: d.mass_kg,
        placement: if list { Placement::Random } else { d.placement.clone() },
        velocities: d.velocities,
    };
    let base = Scene {
        name: String::new(),
        seed: scene.seed,
        disks,
        container: scene.container.clone(),
        gravity_m_s2: scene.gravity_m_s2,
        drive: scene.drive,
        bottom: scene.bottom,
        restitution: scene.restitution,
        rotation: scene.rotation,
        run: scene.run.clone(),
        sampling: scene.sampling.clone(),
        collapse: scene.collapse,
        resting: scene.resting,
        statistics: scene.statistics,
        output: scene.output.clone(),
    };
    let mut tried: Vec<(&'static str, f64)> = Vec::new();
    for (path, change) in candidates(scene) {
        let mut s = base.clone();
        change(&mut s);
        let x = measure(&estimate_for(&s, s.disks.count as f64, list));
        if x < now {
            tried.push((path, x));
        }
    }
    tried.sort_by(|a, b| a.1.total_cmp(&b.1));
    match tried.first() {
        Some(&(path, _)) => (path, tried[1..].iter().map(|t| t.0.to_string()).collect()),
        None => (fallback, Vec::new()),
    }
}

/// Checks the estimate of `scene` against `limits`: the estimate, or an issue naming the field
/// that drives the estimate most, with the estimate, its largest part and the limit.
pub fn check(scene: &Scene, limits: &Limits) -> Result<Estimate, Issue> {
    let estimate = estimate(scene);
    let memory = estimate.memory_bytes();
    if memory > limits.memory as f64 {
        let (path, related) = driver(scene, Estimate::memory_bytes, "disks.count");
        let largest = estimate.largest(&[Kind::Memory, Kind::Event, Kind::Step]).expect("the estimate has parts");
        return Err(Issue {
            path: path.to_string(),
            related,
            message: format!(
                "the run would need about {} of memory (largest part: {}, {}), over the limit of {} ({}); \
                 change this field, or raise the limit with --max-memory",
                format_bytes(memory),
                largest.name,
                format_bytes(largest.bytes),
                format_bytes(limits.memory as f64),
                limits.memory_source,
            ),
        });
    }
    let output = estimate.output_bytes();
    if output > limits.output as f64 {
        let (path, related) = driver(scene, Estimate::output_bytes, "statistics.cell_height_d");
        let largest = estimate.largest(&[Kind::Output]).expect("the estimate has files");
        return Err(Issue {
            path: path.to_string(),
            related,
            message: format!(
                "the run would write about {} of files (largest: {}, {}), over the limit of {} ({}); \
                 change this field (larger statistics cells write fewer rows), or raise the limit with --max-output",
                format_bytes(output),
                largest.name,
                format_bytes(largest.bytes),
                format_bytes(limits.output as f64),
                limits.output_source,
            ),
        });
    }
    Ok(estimate)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::load::PAPER_SCENE;
    use crate::scene::source::ron_options;

    fn paper() -> Scene {
        ron_options().from_str(PAPER_SCENE).unwrap()
    }

    fn limits() -> Limits {
        Limits::with(Some(4 << 30), None)
    }

    #[test]
    fn sizes() {
        assert_eq!(parse_size("512M"), Ok(512 << 20));
        assert_eq!(parse_size("8G"), Ok(8 << 30));
        assert_eq!(parse_size("1.5GiB"), Ok(3 << 29));
        assert_eq!(parse_size("1000"), Ok(1000));
        assert!(parse_size("-1G").is_err() && parse_size("x").is_err() && parse_size("0").is_err());
        assert!(parse_size("1e30").is_err() && parse_size("99999999999T").is_err());
        assert_eq!(format_bytes(512.0), "512 B");
        assert_eq!(format_bytes(1.5 * 1024.0 * 1024.0 * 1024.0), "1.50 GiB");
    }

    #[test]
    fn the_paper_scene_is_small() {
        let e = check(&paper(), &limits()).unwrap();
        assert!(e.memory_bytes() < 200e6, "{e}");
        // fields.csv and the VTK fields: 50 phases × 100 columns × 100 layers of ~170 B each.
        assert!(e.output_bytes() > 100e6 && e.output_bytes() < 200e6, "{e}");
    }

    #[test]
    fn the_drivers_are_named() {
        let field = |change: &dyn Fn(&mut Scene)| {
            let mut s = paper();
            change(&mut s);
            check(&s, &limits()).map(|_| ()).map_err(|i| i.path)
        };
        assert_eq!(
            field(&|s| s.drive = Drive::Sine { frequency_hz: 0.01, gamma: 4.0 }),
            Err("drive.frequency_hz".into())
        );
        assert_eq!(field(&|s| s.sampling.frames_per_period = 100_000), Err("sampling.frames_per_period".into()));
        assert_eq!(field(&|s| s.statistics.correlation_bin_d = 1e-5), Err("statistics.correlation_bin_d".into()));
        assert_eq!(field(&|s| s.statistics.cell_height_d = 0.05), Err("statistics.cell_height_d".into()));
        assert_eq!(field(&|s| s.container.height_d = 1e5), Err("container.height_d".into()));
        assert_eq!(field(&|s| s.container.width_d = 1e6), Err("container.width_d".into()));
        assert_eq!(field(&|s| s.container.width_d = 1e4), Err("container.width_d".into()), "fields.csv 6 GB");
        assert_eq!(
            field(&|s| {
                s.container.width_d = 1e4;
                s.statistics.cell_width_d = 50.0;
            }),
            Ok(())
        );
    }
}
