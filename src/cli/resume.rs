//! `vibrobed resume DIR`: continue an unfinished run into DIR from its latest checkpoint (in
//! its staging directory when it was killed or failed, in DIR when it was interrupted), and
//! finish it into DIR exactly as the uninterrupted run would have: the same files, bit for
//! bit, but the wall-clock times.

use super::run::finish;
use super::session::{self, Checkpoints, Resumed, Scheme};
use super::{CliError, ResourceArgs};
use crate::checkpoint::FILE_NAME as CHECKPOINT;
use crate::checkpoint::{Checkpoint, SavedScheme, program};
use crate::output::directory::PendingDirectory;
use crate::plan::RunPlan;
use crate::scene::load::load_scene_str_with;
use std::path::PathBuf;

/// Arguments of `vibrobed resume`.
#[derive(Debug, clap::Args)]
pub struct ResumeArgs {
    /// The output directory of the interrupted run (as given to `run --out`).
    pub dir: PathBuf,
    /// The resource limits, as for `run`.
    #[command(flatten)]
    pub limits: ResourceArgs,
}

/// Continues the run and writes its results.
pub fn resume(args: &ResumeArgs) -> Result<(), CliError> {
    session::listen_for_interrupts();
    let (mut directory, from) = PendingDirectory::reopen(&args.dir)?;
    let limits = args.limits.limits();
    let checkpoint = Checkpoint::read(&from, limits.memory).map_err(CliError::Input)?;
    let path = directory.path().join(CHECKPOINT);
    if checkpoint.program != program() {
        eprintln!("note: {} was written by {}, resumed by {}", from.display(), checkpoint.program, program());
    }
    let origin = format!("{} (its scene)", from.display());
    let (scene, valid) = load_scene_str_with(&origin, &checkpoint.scene_ron, &[], &limits)?;
    directory.set_force(checkpoint.force)?;
    let scheme = match checkpoint.scheme {
        SavedScheme::Event { full_checks } => Scheme::Event { full_checks },
        SavedScheme::Step { dt } => Scheme::Step { dt },
    };
    eprintln!("resuming {} at t = {:.6} s from {}", scene.name, checkpoint.time(), from.display());
    let checkpoints = Checkpoints {
        path,
        scene_ron: checkpoint.scene_ron.clone(),
        force: checkpoint.force,
        cadence: checkpoint.cadence,
        results_bytes: valid.estimate.output_bytes(),
    };
    let plan = RunPlan::new(&scene, valid.initial);
    let dir = from.parent().map_or_else(|| PathBuf::from("."), PathBuf::from);
    finish(directory, &scene, &plan, scheme, checkpoints, Some(Resumed { checkpoint, dir }), &args.dir)
}
