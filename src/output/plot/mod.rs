//! Figures of one or more run directories (`vibrobed plot`), as PNG and SVG, drawn with
//! plotters and the embedded DejaVu Sans (no system fonts):
//!
//! - `fig1-density-velocity` and `fig1-mach` ([`fig1`]): the paper's Fig. 1, four phases over one
//!   wavelength; with several runs, one pair per run, suffixed with the run's label;
//! - `fig2-snapshot` ([`fig2`]): the snapshots at 1.84π, one panel per run;
//! - `fig3-correlation` ([`fig3`]): C_xx and C_xx_fluct of all runs overlaid, λ marked;
//! - `fig4-temperatures` ([`fig4`], not one of the paper's): T_x and T_z through the sampling
//!   period, of the runs whose `fields.csv` has them (none drawn if no run has).
//!
//! Never destroying data:
//!
//! - every run directory is read and checked ([`input`]) before anything is written: bad input
//!   leaves no figure folder behind;
//! - the figure folder is created if needed and never emptied; it must not be a regular file or a
//!   symbolic link, nor resolve to `/`, the home directory, or the current directory or one of
//!   its ancestors;
//! - the figures are drawn into a fresh private staging folder inside it (`.vibrobed-plot-*`,
//!   removed afterwards) and then renamed into place: an existing `fig*.png`/`fig*.svg` of the
//!   same name is replaced, and if it is a symbolic link the link itself is replaced, never the
//!   file it points to (nothing is ever written through a link); a directory of that name is an
//!   error, before any figure is moved;
//! - every file written has its own name: runs sharing a label get `-2`, `-3`, … suffixes, so the
//!   count reported is the number of files that exist.
//!
//! Bounded: at most [`MAX_RUNS`] runs; Fig. 1 is at most 1810 × 2526 px (its layers clipped, see
//! [`fig1::MAX_PLOT_HEIGHT_PX`]), Fig. 2 at most 1470 × 5920 px (scaled down,
//! [`fig2::MAX_PLOT_HEIGHT_PX`]), Fig. 3 1000 × 800 px, Fig. 4 1100 × 1000 px.

pub mod draw;
pub mod fig1;
pub mod fig2;
pub mod fig3;
pub mod fig4;
pub mod input;
pub mod panels;

use std::path::{Path, PathBuf};

/// Failure of `vibrobed plot`.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// A missing or malformed input file (named in the message).
    #[error("{0}")]
    Input(String),
    /// Anything else (drawing, writing).
    #[error(transparent)]
    Other(#[from] anyhow::Error),
}

/// What to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotOptions {
    /// First column of Fig. 1's window (the paper shows L = 30…55).
    pub start_column: usize,
    /// Width of Fig. 1's window in d (default: each run's λ from C_xx, else 46 d).
    pub wavelength_d: Option<f64>,
    /// The figures drawn, by number (1–4; empty: all).
    pub figures: Vec<u8>,
}

impl PlotOptions {
    /// True if Fig. `n` is drawn.
    fn draws(&self, n: u8) -> bool {
        self.figures.is_empty() || self.figures.contains(&n)
    }
}

impl Default for PlotOptions {
    fn default() -> Self {
        PlotOptions { start_column: 30, wavelength_d: None, figures: Vec::new() }
    }
}

/// Most run directories one `plot` draws.
pub const MAX_RUNS: usize = 16;

/// Longest run label in a file name (characters).
const MAX_FILE_LABEL: usize = 64;

/// Reads and checks the run directories and makes their labels unique: the scene name, then
/// with the directory's name when two runs share a scene name, then with the path as given,
/// then numbered.
pub fn read_runs(dirs: &[PathBuf], options: &PlotOptions) -> Result<Vec<input::RunData>, PlotError> {
    if dirs.len() > MAX_RUNS {
        return Err(PlotError::Input(format!("{} run directories: plot draws at most {MAX_RUNS}", dirs.len())));
    }
    let mut runs = dirs
        .iter()
        .map(|d| {
            input::read_run(d, |scene, columns, lambda| {
                fig1::request(scene, columns, options.start_column, options.wavelength_d, lambda)
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let names: Vec<String> = runs.iter().map(|r| r.label.clone()).collect();
    let shared = |labels: &[String], k: usize| labels.iter().filter(|n| **n == labels[k]).count() > 1;
    for (k, run) in runs.iter_mut().enumerate() {
        if shared(&names, k) {
            let dir = run.dir.file_name().map_or_else(|| format!("{k}"), |n| n.to_string_lossy().into_owned());
            run.label = format!("{} ({dir})", names[k]);
        }
    }
    let labels: Vec<String> = runs.iter().map(|r| r.label.clone()).collect();
    for (k, run) in runs.iter_mut().enumerate() {
        if shared(&labels, k) {
            run.label = format!("{} ({})", names[k], run.dir.display());
        }
    }
    let labels: Vec<String> = runs.iter().map(|r| r.label.clone()).collect();
    for (k, run) in runs.iter_mut().enumerate() {
        let n = labels[..k].iter().filter(|l| **l == labels[k]).count();
        if n > 0 {
            run.label = format!("{} #{}", labels[k], n + 1);
        }
    }
    Ok(runs)
}

/// A label made safe for a file name (ASCII letters, digits, `-` and `_`; at most
/// [`MAX_FILE_LABEL`] characters; `run` if nothing is left).
fn file_label(label: &str) -> String {
    let safe: String = label
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c } else { '_' })
        .take(MAX_FILE_LABEL)
        .collect();
    if safe.is_empty() { "run".into() } else { safe }
}

/// The file-name suffix of each run's Fig. 1: none for one run; else `-<label>`, made unique
/// (ignoring case) by appending `-2`, `-3`, ….
pub fn file_suffixes(labels: &[&str]) -> Vec<String> {
    if labels.len() == 1 {
        return vec![String::new()];
    }
    let mut taken = std::collections::HashSet::new();
    labels
        .iter()
        .map(|label| {
            let base = file_label(label);
            let mut name = base.clone();
            let mut n = 1;
            while !taken.insert(name.to_ascii_lowercase()) {
                n += 1;
                name = format!("{base}-{n}");
            }
            format!("-{name}")
        })
        .collect()
}

/// Refuses a figure folder `out` that is a file or a symbolic link, or that resolves to `/`, the
/// home directory, or the current directory or one of its ancestors.
pub fn check_out(out: &Path) -> Result<(), PlotError> {
    let refuse = |why: &str| PlotError::Input(format!("{}: {why}; give a folder for the figures", out.display()));
    // Without a trailing `/`, which would make the link's target the one looked at.
    let out: PathBuf = out.components().collect();
    if let Ok(meta) = std::fs::symlink_metadata(&out) {
        if meta.file_type().is_symlink() {
            return Err(refuse("is a symbolic link (plot writes into no folder it did not see made)"));
        }
        if !meta.is_dir() {
            return Err(refuse("exists and is not a directory"));
        }
    }
    crate::output::target::resolve(&out)
        .map(|_| ())
        .map_err(|why| PlotError::Input(format!("figure folder {why}; give a folder for the figures")))
}

/// A staging folder of this process inside the figure folder, removed when dropped.
struct Staging(PathBuf);

impl Staging {
    fn create(out: &Path) -> Result<Staging, PlotError> {
        for k in 0..1000 {
            let path = out.join(format!(".vibrobed-plot-{}-{k}", std::process::id()));
            match std::fs::create_dir(&path) {
                Ok(()) => return Ok(Staging(path)),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(e) => return Err(anyhow::anyhow!("{}: cannot create: {e}", path.display()).into()),
            }
        }
        Err(anyhow::anyhow!("{}: no free staging folder name", out.display()).into())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        // Only files this process drew are in it.
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Draws every figure of `dirs` into `out` (created if needed); returns the files written, all
/// distinct (see the module doc for what is refused and how files are replaced).
pub fn plot(dirs: &[PathBuf], out: &Path, options: &PlotOptions) -> Result<Vec<PathBuf>, PlotError> {
    if dirs.is_empty() {
        return Err(PlotError::Input("no run directory given".into()));
    }
    check_out(out)?;
    let runs = read_runs(dirs, options)?;
    if options.figures.contains(&4) && runs.iter().all(|r| r.fields.axis_temperatures.is_none()) {
        return Err(PlotError::Input(
            "--figure 4: no run's fields.csv has T_x_m2_s2 and T_z_m2_s2 (written by a version before them)".into(),
        ));
    }
    let labels: Vec<&str> = runs.iter().map(|r| r.label.as_str()).collect();
    let suffixes = file_suffixes(&labels);
    std::fs::create_dir_all(out).map_err(|e| PlotError::Input(format!("{}: cannot create: {e}", out.display())))?;
    let staging = Staging::create(out)?;
    let mut drawn = Vec::new();
    for (run, suffix) in runs.iter().zip(&suffixes).filter(|_| options.draws(1)) {
        for (kind, name) in [(fig1::Kind::DensityVelocity, "fig1-density-velocity"), (fig1::Kind::Mach, "fig1-mach")] {
            let figure = fig1::Fig1::new(run, kind);
            drawn.extend(draw::save(&staging.0.join(format!("{name}{suffix}")), &figure)?);
        }
    }
    if options.draws(2) {
        drawn.extend(draw::save(&staging.0.join("fig2-snapshot"), &fig2::Fig2::new(&runs))?);
    }
    if options.draws(3) {
        drawn.extend(draw::save(&staging.0.join("fig3-correlation"), &fig3::Fig3::new(&runs))?);
    }
    if let Some(figure) = fig4::Fig4::new(&runs).filter(|_| options.draws(4)) {
        drawn.extend(draw::save(&staging.0.join("fig4-temperatures"), &figure)?);
    }
    let targets: Vec<PathBuf> =
        drawn.iter().map(|f| out.join(f.file_name().expect("a drawn figure has a file name"))).collect();
    for target in &targets {
        if std::fs::symlink_metadata(target).is_ok_and(|m| m.is_dir()) {
            return Err(PlotError::Input(format!(
                "{}: is a directory, not a figure; nothing was replaced",
                target.display()
            )));
        }
    }
    for (from, to) in drawn.iter().zip(&targets) {
        std::fs::rename(from, to).map_err(|e| anyhow::anyhow!("{}: cannot move into place: {e}", to.display()))?;
    }
    drop(staging);
    Ok(targets)
}
