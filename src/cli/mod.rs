//! Subcommands of the `vibrobed` program, one file each, and the exit-code contract:
//! 0 success, 2 bad input (file:line:col and the field), 1 anything else.

pub mod check;
pub mod plot;
pub mod run;
pub mod validate;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Event-driven simulation of inelastic, rotating disks in a vibrated container.
#[derive(Debug, Parser)]
#[command(name = "vibrobed", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a scene (the paper's flat-bottom scene when none is given) and write DIR/summary.json,
    /// DIR/scene.ron and the statistics (fields, correlation, shocks, Mach profiles, onset,
    /// snapshot).
    Run(run::RunArgs),
    /// Validate a scene and print its derived quantities.
    Check(check::CheckArgs),
    /// Run a scene with the event scheme and with the step scheme at each `--dt`, and
    /// tabulate the differences (DIR/validate.csv).
    Validate(validate::ValidateArgs),
    /// Draw the paper's Figs. 1–3 (PNG and SVG) from one or more run directories.
    Plot(plot::PlotArgs),
}

/// Where a scene comes from and what to override in it; shared by every subcommand.
#[derive(Debug, Clone, clap::Args)]
pub struct SceneArgs {
    /// The scene file (RON); without it, the paper's flat-bottom scene built into the binary.
    pub scene: Option<PathBuf>,
    /// Override a field by its path, e.g. `--set disks.count=500` or `--set drive.gamma=3`.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub overrides: Vec<String>,
}

/// Failure of a subcommand, sorted by exit code.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Bad input: exit code 2.
    #[error("{0}")]
    Input(String),
    /// Anything else: exit code 1.
    #[error(transparent)]
    Other(#[from] anyhow::Error),
}

impl From<crate::scene::SceneError> for CliError {
    fn from(error: crate::scene::SceneError) -> Self {
        CliError::Input(error.to_string())
    }
}

/// Runs the parsed command line and maps failures to exit codes.
pub fn main(cli: Cli) -> ExitCode {
    let result = match cli.command {
        Command::Run(args) => run::run(&args),
        Command::Check(args) => check::check(&args),
        Command::Validate(args) => validate::validate(&args),
        Command::Plot(args) => plot::plot_command(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError::Input(message)) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
        Err(CliError::Other(error)) => {
            eprintln!("error: {error:#}");
            ExitCode::from(1)
        }
    }
}
