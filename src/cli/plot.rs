//! `vibrobed plot DIR... [--out FIGDIR] [--column C] [--wavelength-d L] [--figure N]...`: the paper's
//! Figs. 1–3 and Fig. 4 (T_x, T_z) from run directories written by `vibrobed run` (see `output::plot`).

use super::CliError;
use crate::output::plot::{PlotError, PlotOptions, plot};
use std::path::PathBuf;

/// Arguments of `vibrobed plot`.
#[derive(Debug, clap::Args)]
pub struct PlotArgs {
    /// Run directories (each with summary.json, scene.ron, fields.csv, correlation.csv and
    /// snapshot.csv); several are overlaid in Figs. 2 and 3.
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// Where the figures go (default: DIR/figures for one run; required for several). Created if
    /// needed, never emptied; refused if it is a file or a symbolic link, `/`, the home directory,
    /// or the current directory or one of its ancestors.
    #[arg(long, value_name = "FIGDIR")]
    pub out: Option<PathBuf>,
    /// First 2d column of Fig. 1's one-wavelength window (the paper shows L = 30…55).
    #[arg(long, default_value_t = 30)]
    pub column: usize,
    /// Width of Fig. 1's window in d (default: the run's λ from C_xx, else 46 d).
    #[arg(long, value_name = "L")]
    pub wavelength_d: Option<f64>,
    /// Draw only Fig. N (1–4; repeat for several; default: all).
    #[arg(long = "figure", value_name = "N", value_parser = clap::value_parser!(u8).range(1..=4))]
    pub figures: Vec<u8>,
}

/// Draws the figures.
pub fn plot_command(args: &PlotArgs) -> Result<(), CliError> {
    let out = match (&args.out, args.dirs.as_slice()) {
        (Some(out), _) => out.clone(),
        (None, [dir]) => dir.join("figures"),
        (None, _) => return Err(CliError::Input("several run directories need --out FIGDIR".into())),
    };
    if let Some(l) = args.wavelength_d
        && !(l.is_finite() && l > 0.0)
    {
        return Err(CliError::Input(format!("--wavelength-d: must be a positive length in d, not {l}")));
    }
    let options =
        PlotOptions { start_column: args.column, wavelength_d: args.wavelength_d, figures: args.figures.clone() };
    let written = plot(&args.dirs, &out, &options).map_err(|e| match e {
        PlotError::Input(message) => CliError::Input(message),
        PlotError::Other(error) => CliError::Other(error),
    })?;
    super::say(format!("wrote {} files to {}", written.len(), out.display()));
    Ok(())
}
