//! What the comparing subcommands (`validate`, `accuracy`) share: checking their lists, the
//! scene with other seeds, running a scene without checkpoints, writing each run's own files
//! into a subdirectory of the pending output and the exit code of runs that stopped early.

use super::CliError;
use super::session::{self, Outcome, Scheme};
use crate::observer::Observer;
use crate::output::directory::PendingDirectory;
use crate::output::run_files::write_run;
use crate::output::summary::Summary;
use crate::output::target::write_marker;
use crate::plan::RunPlan;
use crate::scene::Limits;
use crate::scene::model::Scene;
use crate::scene::validate::validate_with;
use crate::stats::Statistics;
use anyhow::Context;
use std::path::PathBuf;

/// The options the comparing subcommands share: the seeds of the noise floor and where the
/// runs go.
#[derive(Debug, clap::Args)]
pub struct ComparisonArgs {
    /// Seeds of extra event runs whose distance from the first run is the noise floor (e.g. `2,3`).
    #[arg(long, value_name = "S,T", value_delimiter = ',')]
    pub seeds: Vec<u64>,
    /// Output directory (default: out/COMMAND-SCENE-NAME, e.g. out/accuracy-huang-fig1).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace an existing output directory.
    #[arg(long)]
    pub force: bool,
}

impl ComparisonArgs {
    /// Starts the output directory: `--out`, or out/COMMAND-SCENE (the scene's name), pending
    /// until the comparison has written everything; interrupts are listened for from now on.
    pub fn open(&self, command: &str, scene: &Scene) -> Result<PendingDirectory, CliError> {
        let target = self.out.clone().unwrap_or_else(|| PathBuf::from("out").join(format!("{command}-{}", scene.name)));
        session::listen_for_interrupts();
        Ok(PendingDirectory::create(&target, self.force)?)
    }
}

/// Refuses a list that names one value twice (as a number: `1e-4` and `0.0001` are one).
pub fn refuse_duplicates<T: PartialEq + std::fmt::Display>(flag: &str, values: &[T]) -> Result<(), CliError> {
    for (k, value) in values.iter().enumerate() {
        if values[..k].contains(value) {
            return Err(CliError::Input(format!("{flag}: {value} is given twice")));
        }
    }
    Ok(())
}

/// `scene` with each of `seeds` instead of its own, checked (a random placement may not fit
/// with another seed) and planned; a seed equal to the scene's own is bad input.
pub fn reseeded(scene: &Scene, seeds: &[u64], limits: &Limits) -> Result<Vec<(Scene, RunPlan)>, CliError> {
    refuse_duplicates("--seeds", seeds)?;
    if seeds.contains(&scene.seed) {
        return Err(CliError::Input(format!("--seeds: {} is the scene's own seed", scene.seed)));
    }
    let mut runs = Vec::with_capacity(seeds.len());
    for &seed in seeds {
        let scene = Scene { seed, ..scene.clone() };
        let valid = validate_with(&scene, limits).map_err(|issues| {
            let issue = &issues[0];
            CliError::Input(format!("--seeds {seed}: field `{}`: {}", issue.path, issue.message))
        })?;
        let plan = RunPlan::new(&scene, valid.initial);
        runs.push((scene, plan));
    }
    Ok(runs)
}

/// One run of a comparison, without checkpoints, `watcher` (if any) seeing its collisions and
/// frames; an interruption ends the whole `command`, which then writes nothing.
pub fn simulate_once(
    command: &str,
    scene: &Scene,
    plan: &RunPlan,
    scheme: Scheme,
    label: &str,
    watcher: Option<&mut dyn Observer>,
) -> Result<(Summary, Statistics), CliError> {
    let Outcome { summary, statistics, interrupted, .. } =
        session::simulate_watched(scene, plan, scheme, label, None, None, watcher)?;
    if interrupted {
        return Err(CliError::Stopped(format!(
            "{} in the run \"{label}\"; {command} keeps no checkpoints, so nothing was written",
            summary.stopped
        )));
    }
    Ok((summary, statistics))
}

/// Writes a run's own files (as `vibrobed run` does) into the subdirectory `name` of
/// `directory`, marked as vibrobed's.
pub fn write_run_dir(
    directory: &PendingDirectory,
    name: &str,
    scene: &Scene,
    summary: &Summary,
    statistics: &Statistics,
) -> anyhow::Result<()> {
    let dir = directory.path().join(name);
    std::fs::create_dir(&dir).with_context(|| format!("creating {}", dir.display()))?;
    write_run(&dir, scene, summary, statistics)?;
    write_marker(&dir).with_context(|| format!("marking {}", dir.display()))
}

/// The scheme-specific columns of a row: dt, steps or events, overlapping pairs and
/// unprocessed contacts (the step scheme's), each as text or `blank` for the event scheme.
pub fn scheme_columns(s: &Summary, dt_format: fn(f64) -> String, blank: &str) -> (String, u64, String, String) {
    match (&s.step, &s.events) {
        (Some(step), _) => (
            dt_format(step.dt_s),
            step.steps,
            step.overlapping_pairs.to_string(),
            step.unprocessed_contacts.to_string(),
        ),
        (None, events) => (blank.into(), events.map_or(0, |e| e.total), blank.into(), blank.into()),
    }
}

/// Exit code 3, naming them, when any of the runs (a label and its summary each) stopped early.
pub fn refuse_early_stops<'a>(runs: impl IntoIterator<Item = (String, &'a Summary)>) -> Result<(), CliError> {
    let early: Vec<String> = runs
        .into_iter()
        .filter(|(_, summary)| summary.stopped != "completed")
        .map(|(label, summary)| format!("{label}: {}", summary.stopped))
        .collect();
    if early.is_empty() { Ok(()) } else { Err(CliError::Stopped(early.join("; "))) }
}
