//! `vibrobed run`: simulate a scene with either scheme and write DIR/summary.json and the
//! statistics files (fields.csv, correlation.csv, shocks.csv, mach_profile.csv, onset.csv,
//! snapshot.csv) and scene.ron.

use super::{CliError, SceneArgs};
use crate::event::{Options, simulate};
use crate::output::directory::PendingDirectory;
use crate::output::summary::Summary;
use crate::scene::load::load_scene;
use crate::scene::model::Scene;
use crate::stats::Statistics;
use crate::step::{StepOptions, simulate_step};
use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};

/// How simulated time advances.
#[derive(Debug, Clone, Copy, PartialEq, clap::ValueEnum)]
pub enum SchemeName {
    /// Event-driven: exact, collision by collision.
    Event,
    /// The paper's time-driven scheme with a fixed step `--dt`.
    Step,
}

/// Arguments of `vibrobed run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    #[command(flatten)]
    /// The scene and overrides.
    pub scene: SceneArgs,
    /// Output directory (default: out/SCENE-NAME).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace an existing output directory.
    #[arg(long)]
    pub force: bool,
    /// Which scheme advances time.
    #[arg(long, value_enum, default_value = "event")]
    pub scheme: SchemeName,
    /// Time step in s (required with `--scheme step`, refused otherwise).
    #[arg(long, value_name = "SECONDS")]
    pub dt: Option<f64>,
    /// Check every pair for overlap after every event (O(N²) per event; event scheme, for debugging).
    #[arg(long)]
    pub full_checks: bool,
}

/// A scheme with its parameters, checked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scheme {
    /// Event-driven, optionally checking all pairs after every event.
    Event {
        /// `--full-checks`.
        full_checks: bool,
    },
    /// Time-driven with this step in s.
    Step {
        /// The time step in s.
        dt: f64,
    },
}

/// Checks a time step given on the command line.
pub fn checked_dt(dt: f64) -> Result<f64, CliError> {
    if dt.is_finite() && dt > 0.0 {
        Ok(dt)
    } else {
        Err(CliError::Input(format!("--dt: the time step must be a positive number of seconds, not {dt}")))
    }
}

impl RunArgs {
    fn scheme(&self) -> Result<Scheme, CliError> {
        match (self.scheme, self.dt) {
            (SchemeName::Event, None) => Ok(Scheme::Event { full_checks: self.full_checks }),
            (SchemeName::Event, Some(_)) => {
                Err(CliError::Input("--dt is for the time-driven scheme: add --scheme step".into()))
            }
            (SchemeName::Step, None) => Err(CliError::Input("--scheme step needs a time step: --dt SECONDS".into())),
            (SchemeName::Step, Some(_)) if self.full_checks => {
                Err(CliError::Input("--full-checks is for the event scheme".into()))
            }
            (SchemeName::Step, Some(dt)) => Ok(Scheme::Step { dt: checked_dt(dt)? }),
        }
    }
}

/// Runs `scene` with `scheme`, statistics attached, showing progress on a terminal (labelled
/// `label`); returns the summary and the statistics.
pub fn simulate_scene(scene: &Scene, scheme: Scheme, label: &str) -> (Summary, Statistics) {
    let bar = ProgressBar::new(1000);
    bar.set_style(
        ProgressStyle::with_template("{spinner} {msg} [{bar:40}] {percent}% ({elapsed} elapsed, ~{eta} left)")
            .expect("valid template"),
    );
    bar.set_message(label.to_string());
    let progress = |fraction: f64| bar.set_position((fraction * 1000.0) as u64);
    let mut stats = Statistics::for_scene(scene);
    let summary = match scheme {
        Scheme::Event { full_checks } => {
            let options = Options { full_checks, progress: Some(&progress) };
            let report = simulate(scene, &options, &mut stats);
            Summary::of_event_run(&scene.name, &report, &stats)
        }
        Scheme::Step { dt } => {
            let options = StepOptions { progress: Some(&progress), ..StepOptions::default() };
            let report = simulate_step(scene, dt, &options, &mut stats);
            Summary::of_step_run(&scene.name, &report, &stats)
        }
    };
    bar.finish_and_clear();
    (summary, stats)
}

/// Writes summary.json, fields.csv and correlation.csv into `dir`.
pub fn write_run(dir: &Path, summary: &Summary, stats: &Statistics) -> anyhow::Result<()> {
    let json = serde_json::to_string_pretty(summary).context("encoding summary.json")?;
    std::fs::write(dir.join("summary.json"), json + "\n").context("writing summary.json")?;
    stats.write_files(dir)
}

/// One line saying how a run went.
pub fn describe(summary: &Summary) -> String {
    let work = match (&summary.events, &summary.step) {
        (Some(events), _) => {
            format!("{} events ({:.3e}/s)", events.total, summary.events_per_second.unwrap_or(0.0))
        }
        (None, Some(step)) => format!("{} steps of {:e} s ({:.3e}/s)", step.steps, step.dt_s, step.steps_per_second),
        (None, None) => String::new(),
    };
    let wavelength = |w: Option<f64>| w.map_or("none".to_string(), |w| format!("{w:.1} d"));
    let above =
        summary.wavelength_above_d.map_or(String::new(), |w| format!(" / {} (C_xx above the bumps)", wavelength(w)));
    format!(
        "{}: {} after {:.4} s simulated in {:.2} s wall: {work}, {} collisions ({:.3e}/s), deepest overlap \
         {:.3e} d, ledger error {:.2e}, λ {} (C_xx) / {} (spectrum){above}",
        summary.scene,
        summary.stopped,
        summary.simulated_time_s,
        summary.wall_time_s,
        summary.collisions,
        summary.collisions_per_second,
        summary.max_overlap_d,
        summary.energy.ledger_error_rel,
        wavelength(summary.wavelength_d),
        wavelength(summary.wavelength_fft_d),
    )
}

/// Runs the scene and writes its summary and statistics.
pub fn run(args: &RunArgs) -> Result<(), CliError> {
    let scheme = args.scheme()?;
    let scene = load_scene(args.scene.scene.as_deref(), &args.scene.overrides)?;
    let target = args.out.clone().unwrap_or_else(|| PathBuf::from("out").join(&scene.name));
    let directory = PendingDirectory::create(&target, args.force).map_err(|e| CliError::Input(format!("{e:#}")))?;
    let (summary, stats) = simulate_scene(&scene, scheme, &scene.name);
    write_run(directory.path(), &summary, &stats)?;
    let written = directory.commit()?;
    println!("{}", describe(&summary));
    println!("wrote {}", written.display());
    Ok(())
}
