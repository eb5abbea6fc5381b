//! `vibrobed resume DIR`: continue an unfinished run into DIR from its latest checkpoint (in
//! its staging directory when it was killed or failed, in DIR when it was interrupted), and
//! finish it into DIR exactly as the uninterrupted run would have: the same files, bit for
//! bit, but the wall-clock times. A run that stopped early (a crawl, a stall, a collapse, its
//! event budget) kept its last checkpoint: `--set` continues it from there with the collapse
//! response or the event budget changed, and summary.json records the change.

use super::run::finish;
use super::session::{self, Checkpoints, Resumed, Scheme};
use super::{CliError, ResourceArgs};
use crate::checkpoint::FILE_NAME as CHECKPOINT;
use crate::checkpoint::{Checkpoint, SavedScheme, SceneChange, program};
use crate::output::directory::PendingDirectory;
use crate::plan::RunPlan;
use crate::scene::load::load_scene_str_with;
use std::path::PathBuf;

/// Arguments of `vibrobed resume`.
#[derive(Debug, clap::Args)]
pub struct ResumeArgs {
    /// The output directory of the interrupted run (as given to `run --out`).
    pub dir: PathBuf,
    /// Change the scene from the checkpoint on, e.g. `--set 'collapse.response=Hertz(young_pa:
    /// 6.3e10, poisson: 0.23)'` or `--set run.max_events=null`: only these two, which the saved
    /// state does not depend on.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
    /// The resource limits, as for `run`.
    #[command(flatten)]
    pub limits: ResourceArgs,
}

/// The scene paths `resume --set` may change: the saved state does not depend on them.
const CHANGEABLE: [&str; 2] = ["collapse.response", "run.max_events"];

/// Refuses an override of a path outside [`CHANGEABLE`] (or a malformed one), naming it.
fn check_changeable(set: &str) -> Result<(), CliError> {
    let Some((path, _)) = set.split_once('=') else {
        return Err(CliError::Input(format!("--set {set}: expected PATH=VALUE")));
    };
    let path = path.trim();
    let within = |root: &str| path == root || path.strip_prefix(root).is_some_and(|rest| rest.starts_with('.'));
    if CHANGEABLE.iter().any(|root| within(root)) {
        return Ok(());
    }
    Err(CliError::Input(format!(
        "--set {set}: a resumed run can change only {} (its saved state depends on the rest of the scene)",
        CHANGEABLE.join(" and ")
    )))
}

/// Continues the run and writes its results.
pub fn resume(args: &ResumeArgs) -> Result<(), CliError> {
    for set in &args.set {
        check_changeable(set)?;
    }
    session::listen_for_interrupts();
    let (mut directory, from) = PendingDirectory::reopen(&args.dir)?;
    let limits = args.limits.limits();
    let checkpoint = Checkpoint::read(&from, limits.memory).map_err(CliError::Input)?;
    let path = directory.path().join(CHECKPOINT);
    if checkpoint.program != program() {
        eprintln!("note: {} was written by {}, resumed by {}", from.display(), checkpoint.program, program());
    }
    let origin = format!("{} (its scene)", from.display());
    let (scene, valid) = load_scene_str_with(&origin, &checkpoint.scene_ron, &args.set, &limits)?;
    directory.set_force(checkpoint.force)?;
    let scheme = match checkpoint.scheme {
        SavedScheme::Event { full_checks } => Scheme::Event { full_checks },
        SavedScheme::Step { dt } => Scheme::Step { dt },
    };
    if matches!(scheme, Scheme::Step { .. }) && args.set.iter().any(|set| set.trim_start().starts_with("collapse")) {
        return Err(CliError::Input("--set collapse.response: the step scheme has no collapse response".into()));
    }
    let mut scene_changes = checkpoint.scene_changes.clone();
    let scene_ron = if args.set.is_empty() {
        checkpoint.scene_ron.clone()
    } else {
        scene_changes.push(SceneChange { time_s: checkpoint.time(), sets: args.set.clone() });
        crate::output::tables::scene_text(&scene)?
    };
    let changed = if args.set.is_empty() { String::new() } else { format!(" with {}", args.set.join(", ")) };
    eprintln!("resuming {} at t = {:.6} s from {}{changed}", scene.name, checkpoint.time(), from.display());
    let checkpoints = Checkpoints {
        path,
        scene_ron,
        force: checkpoint.force,
        cadence: checkpoint.cadence,
        results_bytes: valid.estimate.output_bytes(),
        scene_changes,
    };
    let plan = RunPlan::new(&scene, valid.initial);
    let dir = from.parent().map_or_else(|| PathBuf::from("."), PathBuf::from);
    finish(directory, &scene, &plan, scheme, checkpoints, Some(Resumed { checkpoint, dir }), &args.dir)
}

#[cfg(test)]
mod tests {
    use super::check_changeable;

    #[test]
    fn only_the_response_and_the_budget_can_change() {
        for set in ["collapse.response=Stop", " collapse.response.young_pa = 1e9", "run.max_events=5"] {
            assert!(check_changeable(set).is_ok(), "{set}");
        }
        for set in ["collapse.responses=Stop", "collapse=()", "run.cycles=3", "run.max_events", "disks.count=2"] {
            assert!(check_changeable(set).unwrap_err().to_string().contains(set.split('=').next().unwrap()), "{set}");
        }
    }
}
