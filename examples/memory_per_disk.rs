//! Peak memory per disk of the event engine alone (no statistics, no output): the benchmark gas
//! (`scenarios/bench-elastic-gas.ron`, area fraction 0.5) at N disks, run for 2 N events.
//!
//! `cargo run --release --example memory_per_disk -- 1000000` prints the process's peak
//! resident set (VmHWM of /proc/self/status, Linux) before and after, and the bytes per disk of
//! the difference. The scene's initial state and placement grid are freed before the engine
//! runs, but their peak is part of the difference when they were larger than what followed.

use anyhow::{Context, Result, bail};
use std::f64::consts::PI;
use vibrobed::event::{Options, start};
use vibrobed::observer::Silent;
use vibrobed::plan::RunPlan;
use vibrobed::scene::load::load_scene;
use vibrobed::scene::model::Placement;

/// The process's peak resident set in bytes, from /proc/self/status.
fn peak_rss() -> Result<u64> {
    let status = std::fs::read_to_string("/proc/self/status").context("reading /proc/self/status")?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:")).context("no VmHWM in /proc/self/status")?;
    let kib: u64 = line.split_whitespace().nth(1).context("VmHWM has no value")?.parse()?;
    Ok(kib * 1024)
}

fn main() -> Result<()> {
    let count: usize = match std::env::args().nth(1) {
        Some(text) => text.parse().with_context(|| format!("N must be a number of disks, not {text:?}"))?,
        None => 1_000_000,
    };
    if count < 100 {
        bail!("N must be at least 100");
    }
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/bench-elastic-gas.ron");
    let mut scene = load_scene(Some(std::path::Path::new(path)), &[])?;
    let side = (count as f64 * PI / 4.0 / 0.5).sqrt();
    scene.disks.count = count;
    scene.disks.placement = Placement::Hexagonal(0.52);
    (scene.container.width_d, scene.container.height_d) = (side, side);
    scene.run.max_events = Some(2 * count as u64);
    let before = peak_rss()?;
    let plan = RunPlan::of(&scene);
    let mut run = start(&scene, &plan, &Options::default());
    drop(plan);
    let stop = run.advance(&mut Silent, f64::INFINITY, &|| false, None);
    let after = peak_rss()?;
    let events = run.save().counters().total;
    println!(
        "N = {count}: {events} events ({stop:?}); peak RSS {:.1} MB before the engine, {:.1} MB after: {:.0} B per disk",
        before as f64 / 1e6,
        after as f64 / 1e6,
        (after - before) as f64 / count as f64
    );
    Ok(())
}
