//! Figures of one or more run directories (`vibrobed plot`), as PNG and SVG, drawn with
//! plotters and the embedded DejaVu Sans (no system fonts):
//!
//! - `fig1-density-velocity` and `fig1-mach` ([`fig1`]): the paper's Fig. 1, four phases over one
//!   wavelength; with several runs, one pair per run, suffixed with the run's label;
//! - `fig2-snapshot` ([`fig2`]): the snapshots at 1.84π, one panel per run;
//! - `fig3-correlation` ([`fig3`]): C_xx and C_xx_fluct of all runs overlaid, λ marked.

pub mod draw;
pub mod fig1;
pub mod fig2;
pub mod fig3;
pub mod input;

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
}

impl Default for PlotOptions {
    fn default() -> Self {
        PlotOptions { start_column: 30, wavelength_d: None }
    }
}

/// Reads the run directories and makes their labels unique (the scene name, then the
/// directory's name when two runs share a scene name).
pub fn read_runs(dirs: &[PathBuf]) -> Result<Vec<input::RunData>, PlotError> {
    let mut runs = dirs.iter().map(|d| input::read_run(d)).collect::<Result<Vec<_>, _>>()?;
    let names: Vec<String> = runs.iter().map(|r| r.label.clone()).collect();
    for (k, run) in runs.iter_mut().enumerate() {
        if names.iter().filter(|n| **n == names[k]).count() > 1 {
            let dir = run.dir.file_name().map_or_else(|| format!("{k}"), |n| n.to_string_lossy().into_owned());
            run.label = format!("{} ({dir})", names[k]);
        }
    }
    Ok(runs)
}

/// A label made safe for a file name.
fn file_label(label: &str) -> String {
    label.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c } else { '_' }).collect()
}

/// Draws every figure of `dirs` into `out` (created if needed); returns the files written.
pub fn plot(dirs: &[PathBuf], out: &Path, options: &PlotOptions) -> Result<Vec<PathBuf>, PlotError> {
    let runs = read_runs(dirs)?;
    if runs.is_empty() {
        return Err(PlotError::Input("no run directory given".into()));
    }
    std::fs::create_dir_all(out).map_err(|e| PlotError::Input(format!("{}: cannot create: {e}", out.display())))?;
    let mut written = Vec::new();
    for run in &runs {
        let suffix = if runs.len() > 1 { format!("-{}", file_label(&run.label)) } else { String::new() };
        for (kind, name) in [(fig1::Kind::DensityVelocity, "fig1-density-velocity"), (fig1::Kind::Mach, "fig1-mach")] {
            let figure = fig1::Fig1::new(run, kind, options.start_column, options.wavelength_d);
            written.extend(draw::save(&out.join(format!("{name}{suffix}")), &figure)?);
        }
    }
    written.extend(draw::save(&out.join("fig2-snapshot"), &fig2::Fig2::new(&runs))?);
    written.extend(draw::save(&out.join("fig3-correlation"), &fig3::Fig3::new(&runs))?);
    Ok(written)
}
