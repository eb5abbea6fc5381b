//! Subcommands of the `vibrobed` program, one file each, and the exit-code contract:
//! 0 success, 3 a simulation that stopped early (the reason on stderr), 2 bad input
//! (file:line:col and the field), 1 anything else. A closed stdout is not a failure.

pub mod accuracy;
pub mod analyze;
pub mod check;
pub mod collect;
pub mod compare;
pub mod movie;
pub mod plot;
pub mod resume;
pub mod run;
pub mod session;
pub mod sweep;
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
    /// Error against wall time of the step scheme at each `--dt` and of the event scheme at each
    /// `--event-settings`, against the event run with the scene's own settings, its seed-to-seed
    /// noise floor and, for a one-disk scene with a closed form, the exact motion
    /// (DIR/accuracy.csv, DIR/accuracy.png and .svg).
    Accuracy(accuracy::AccuracyArgs),
    /// Draw the paper's Figs. 1–3 (PNG and SVG) from one or more run directories.
    Plot(plot::PlotArgs),
    /// Continue an interrupted run into its output directory from its last checkpoint.
    Resume(resume::ResumeArgs),
    /// The paper's statistics of a trajectory from any simulator (vibrobed's extended XYZ, a
    /// LAMMPS dump) on a scene's container, drive and sampling: the files of a run, for `plot`.
    Analyze(analyze::AnalyzeArgs),
    /// Run a sweep: a scene over a grid of overrides, a run per point in DIR/points/, locally
    /// or as a Slurm job array (`--slurm`); resumable.
    Sweep(sweep::SweepArgs),
    /// Draw a run's trajectory.xyz into an animated GIF (DIR/movie.gif): the container at the
    /// plate's height and the disks coloured by speed or spin.
    Movie(movie::MovieArgs),
    /// Tabulate a sweep directory's points (DIR/collected.csv: each point's axes, status,
    /// summary and shock fronts) and draw results against an axis (`--plot RESULT:PATH`).
    Collect(collect::CollectArgs),
}

/// Where a scene comes from, what to override in it and the resources a run of it may use;
/// shared by every subcommand that loads a scene.
#[derive(Debug, Clone, clap::Args)]
pub struct SceneArgs {
    /// The scene file (RON); without it, the paper's flat-bottom scene built into the binary.
    pub scene: Option<PathBuf>,
    /// Override a field by its path, e.g. `--set disks.count=500` or `--set drive.gamma=3`.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub overrides: Vec<String>,
    /// The resource limits.
    #[command(flatten)]
    pub resources: ResourceArgs,
}

/// The resource limits a scene is checked against before anything is allocated.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct ResourceArgs {
    /// Memory a run may use, e.g. `512M`, `8G` or bytes (default: half the physical memory);
    /// a scene whose estimate is larger is bad input.
    #[arg(long, value_name = "SIZE", value_parser = parse_size_arg)]
    pub max_memory: Option<u64>,
    /// Bytes a run may write, e.g. `4G` (default 1G); a scene whose files would be larger is
    /// bad input.
    #[arg(long, value_name = "SIZE", value_parser = parse_size_arg)]
    pub max_output: Option<u64>,
}

impl ResourceArgs {
    /// The limits given, the defaults for the rest.
    pub fn limits(&self) -> crate::scene::Limits {
        crate::scene::Limits::with(self.max_memory, self.max_output)
    }
}

fn parse_size_arg(text: &str) -> Result<u64, String> {
    crate::scene::budget::parse_size(text)
}

impl SceneArgs {
    /// The limits the scene's estimate is checked against.
    pub fn limits(&self) -> crate::scene::Limits {
        self.resources.limits()
    }

    /// Loads the scene, applies the overrides and validates it (ranges, then the resource
    /// budget, then the placement), as every subcommand must before it allocates anything the
    /// scene sizes: the scene, its estimate and its placed disks, or bad input (exit code 2).
    pub fn load(&self) -> Result<(crate::scene::Scene, crate::scene::validate::Valid), CliError> {
        Ok(crate::scene::load_scene_with(self.scene.as_deref(), &self.overrides, &self.limits())?)
    }
}

/// Failure of a subcommand, sorted by exit code.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Bad input: exit code 2.
    #[error("{0}")]
    Input(String),
    /// A simulation that stopped before its end (its files are written): exit code 3.
    #[error("{0}")]
    Stopped(String),
    /// Anything else: exit code 1.
    #[error(transparent)]
    Other(#[from] anyhow::Error),
}

impl From<crate::output::directory::OutputError> for CliError {
    fn from(error: crate::output::directory::OutputError) -> Self {
        match error {
            crate::output::directory::OutputError::Refused(message) => CliError::Input(message),
            crate::output::directory::OutputError::Io(message) => CliError::Other(anyhow::anyhow!(message)),
        }
    }
}

/// Prints `text` and a newline on stdout; a reader that went away (a closed pipe) is not an
/// error of the run, so it is ignored.
pub fn say(text: impl std::fmt::Display) {
    use std::io::Write;
    let _ = writeln!(std::io::stdout().lock(), "{text}");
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
        Command::Accuracy(args) => accuracy::accuracy(&args),
        Command::Plot(args) => plot::plot_command(&args),
        Command::Resume(args) => resume::resume(&args),
        Command::Movie(args) => movie::movie(&args),
        Command::Analyze(args) => analyze::analyze(&args),
        Command::Collect(args) => collect::collect(&args),
        Command::Sweep(args) => sweep::sweep(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError::Input(message)) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
        Err(CliError::Stopped(message)) => {
            eprintln!("stopped early: {message}");
            ExitCode::from(3)
        }
        Err(CliError::Other(error)) => {
            eprintln!("error: {error:#}");
            ExitCode::from(1)
        }
    }
}
