//! `vibrobed run`: simulate a scene and write DIR/summary.json.

use super::{CliError, SceneArgs};
use crate::event::{Options, simulate};
use crate::observer::Silent;
use crate::output::directory::PendingDirectory;
use crate::output::summary::Summary;
use crate::scene::load::load_scene;
use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;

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
    /// Check every pair for overlap after every event (O(N²) per event; for debugging).
    #[arg(long)]
    pub full_checks: bool,
}

/// Runs the scene and writes its summary.
pub fn run(args: &RunArgs) -> Result<(), CliError> {
    let scene = load_scene(args.scene.scene.as_deref(), &args.scene.overrides)?;
    let target = args.out.clone().unwrap_or_else(|| PathBuf::from("out").join(&scene.name));
    let directory = PendingDirectory::create(&target, args.force).map_err(|e| CliError::Input(format!("{e:#}")))?;

    let bar = ProgressBar::new(1000);
    bar.set_style(
        ProgressStyle::with_template("{spinner} {msg} [{bar:40}] {percent}% ({elapsed} elapsed, ~{eta} left)")
            .expect("valid template"),
    );
    bar.set_message(scene.name.clone());
    let progress = |fraction: f64| bar.set_position((fraction * 1000.0) as u64);
    let options = Options { full_checks: args.full_checks, progress: Some(&progress) };
    let report = simulate(&scene, &options, &mut Silent);
    bar.finish_and_clear();

    let summary = Summary::of_event_run(&scene.name, &report);
    let json = serde_json::to_string_pretty(&summary).context("encoding summary.json")?;
    std::fs::write(directory.file("summary.json"), json + "\n").context("writing summary.json")?;
    let written = directory.commit()?;
    println!(
        "{}: {} after {:.4} s simulated in {:.2} s wall: {} events ({:.3e}/s), {} collisions ({:.3e}/s), \
         deepest overlap {:.3e} d, ledger error {:.2e}",
        scene.name,
        summary.stopped,
        summary.simulated_time_s,
        summary.wall_time_s,
        summary.events.total,
        summary.events_per_second,
        summary.collisions,
        summary.collisions_per_second,
        summary.max_overlap_d,
        summary.energy.ledger_error_rel,
    );
    println!("wrote {}", written.join("summary.json").display());
    Ok(())
}
