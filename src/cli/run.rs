//! `vibrobed run`: simulate a scene with either scheme and write DIR/summary.json and the
//! statistics files (fields.csv, correlation.csv, shocks.csv, mach_profile.csv, onset.csv,
//! snapshot.csv) and scene.ron.

use super::session::{self, Checkpoints, Resumed, Scheme};
use super::{CliError, SceneArgs, say};
use crate::checkpoint::Cadence;
use crate::checkpoint::FILE_NAME as CHECKPOINT;
use crate::output::directory::PendingDirectory;
use crate::output::run_files::write_run;
use crate::output::summary::Summary;
use crate::physics::effects::Schedule;
use crate::plan::RunPlan;
use crate::scene::model::Scene;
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
    /// Save a checkpoint every K drive cycles of simulated time (default: the scene's
    /// `run.checkpoint_every_cycles`; always also every 5 minutes of wall time, and on SIGINT or
    /// SIGTERM).
    #[arg(long, value_name = "K")]
    pub checkpoint_every: Option<u32>,
}

/// Smallest time step of the step scheme, as a fraction of the drive period (below it a run of
/// one cycle takes more than 10⁷ steps, hours for the paper's scene).
pub const MIN_DT_PERIODS: f64 = 1e-7;

/// Checks a time step given on the command line.
pub fn checked_dt(dt: f64) -> Result<f64, CliError> {
    if dt.is_finite() && dt > 0.0 {
        Ok(dt)
    } else {
        Err(CliError::Input(format!("--dt: the time step must be a positive number of seconds, not {dt}")))
    }
}

/// Checks that the step scheme can run `scene` with step `dt`: at least [`MIN_DT_PERIODS`] of
/// the drive period and no longer than the run.
pub fn check_dt_for(dt: f64, scene: &Scene) -> Result<(), CliError> {
    let period = scene.drive.period_s();
    let end = Schedule::of(scene).end_time;
    if dt < MIN_DT_PERIODS * period {
        return Err(CliError::Input(format!(
            "--dt {dt:e}: below {MIN_DT_PERIODS:e} of the drive period ({period:e} s): more than 10^7 steps per cycle"
        )));
    }
    if dt > end {
        return Err(CliError::Input(format!("--dt {dt:e}: longer than the whole run ({end:e} s)")));
    }
    Ok(())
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
    let above = summary
        .statistics
        .wavelength_above_d
        .map_or(String::new(), |w| format!(" / {} (C_xx above the bumps)", wavelength(w)));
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
        wavelength(summary.statistics.wavelength_d),
        wavelength(summary.statistics.wavelength_fft_d),
    )
}

/// Runs the scene and writes its summary and statistics.
pub fn run(args: &RunArgs) -> Result<(), CliError> {
    let scheme = args.scheme()?;
    let (scene, valid) = args.scene.load()?;
    if let Scheme::Step { dt } = scheme {
        check_dt_for(dt, &scene)?;
    }
    let every_cycles = args.checkpoint_every.or(scene.run.checkpoint_every_cycles);
    if every_cycles == Some(0) {
        return Err(CliError::Input("--checkpoint-every (run.checkpoint_every_cycles): at least 1 drive cycle".into()));
    }
    let target = args.out.clone().unwrap_or_else(|| PathBuf::from("out").join(&scene.name));
    session::listen_for_interrupts();
    let directory = PendingDirectory::create(&target, args.force)?;
    // The checkpoint of t = 0, written before any work, proves the place writable.
    let scene_ron = crate::output::tables::scene_text(&scene)?;
    let cadence =
        Cadence { every_cycles: args.checkpoint_every, next: 1, wall_interval_s: session::DEFAULT_WALL_INTERVAL_S };
    let checkpoints = Checkpoints {
        path: directory.path().join(CHECKPOINT),
        scene_ron,
        force: args.force,
        cadence,
        results_bytes: valid.estimate.output_bytes(),
        scene_changes: Vec::new(),
    };
    let plan = RunPlan::new(&scene, valid.initial);
    finish(directory, &scene, &plan, scheme, checkpoints, None, &target)
}

/// Simulates (from the start or from `resume`), then writes the results into the target, with
/// the latest checkpoint when the run was interrupted or stopped early (a stop can be resumed
/// from its last checkpoint with the collapse response or event budget changed). An early stop
/// is exit code 3.
pub fn finish(
    directory: PendingDirectory,
    scene: &Scene,
    plan: &RunPlan,
    scheme: Scheme,
    checkpoints: Checkpoints,
    resume: Option<Resumed>,
    shown: &Path,
) -> Result<(), CliError> {
    let outcome = match session::simulate(scene, plan, scheme, &scene.name, Some(checkpoints), resume) {
        Ok(outcome) => outcome,
        Err(error) if directory.path().join(CHECKPOINT).is_file() => {
            let kept = directory.keep();
            return Err(CliError::Other(error.context(format!(
                "the run failed; its last checkpoint is kept in {} (`vibrobed resume {}` continues from it)",
                kept.display(),
                shown.display()
            ))));
        }
        Err(error) => return Err(error.into()),
    };
    let summary = &outcome.summary;
    for warning in &summary.warnings {
        eprintln!("warning: {warning}");
    }
    write_run(directory.path(), scene, summary, &outcome.statistics)?;
    say(describe(summary));
    if outcome.interrupted {
        let written = directory.commit_interrupted()?;
        return Err(CliError::Stopped(format!(
            "{} at t = {:.6} s; the partial results and the checkpoint are in {} (`vibrobed resume {}` \
             continues the run)",
            summary.stopped,
            summary.simulated_time_s,
            written.display(),
            shown.display()
        )));
    }
    let completed = summary.stopped == "completed";
    let kept = outcome.checkpoint_time_s.filter(|_| !completed && directory.path().join(CHECKPOINT).is_file());
    let written = if kept.is_some() { directory.commit_interrupted()? } else { directory.commit()? };
    say(format!("wrote {}", written.display()));
    match kept {
        _ if completed => Ok(()),
        None => Err(CliError::Stopped(summary.stopped.clone())),
        Some(time) => Err(CliError::Stopped(format!(
            "{}; the results so far and the last checkpoint (t = {time:.6} s) are in {}: `vibrobed resume {} \
             --set PATH=VALUE` continues from it with collapse.response or run.max_events changed",
            summary.stopped,
            written.display(),
            shown.display()
        ))),
    }
}
