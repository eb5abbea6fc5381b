//! `vibrobed sweep SWEEP.ron [--out DIR] [--workers N] [--slurm] [--point K] [--max-memory SIZE]
//! [--max-output SIZE]`: every point of a sweep run into DIR (see `crate::sweep`), locally with N
//! workers, or as a Slurm job array (`--slurm` writes the scripts), or one point (`--point`, what
//! each array task runs).

use super::{CliError, ResourceArgs, say};
use crate::scene::budget::{estimate, format_bytes};
use crate::scene::load::load_scene_unplaced;
use crate::sweep::model::{self, Point};
use crate::sweep::run::{Layout, Outcome, prepare, run_all, run_point};
use crate::sweep::slurm::{Paths, write_scripts};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Arguments of `vibrobed sweep`.
#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// The sweep file (RON; see README, "Sweeps").
    #[arg(value_name = "SWEEP")]
    pub sweep: PathBuf,
    /// The sweep directory (default: out/sweep-NAME); an existing one of the same sweep is resumed.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Runs at once (default: the number of cores); they share --max-memory.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub workers: Option<u32>,
    /// Write a Slurm job array and a gather job into DIR/slurm/ instead of running.
    #[arg(long, conflicts_with = "point")]
    pub slurm: bool,
    /// Run only point K (what each Slurm array task does).
    #[arg(long, value_name = "K")]
    pub point: Option<usize>,
    /// The resource limits: the memory of the whole sweep (shared by its workers), the output of each run.
    #[command(flatten)]
    pub resources: ResourceArgs,
}

/// Checks every point's scene (ranges and budget) before anything runs; the largest memory
/// estimate of a run.
fn check_points(points: &[Point], limits: &crate::scene::Limits) -> Result<f64, CliError> {
    let mut largest: f64 = 0.0;
    for point in points {
        let scene = load_scene_unplaced(point.scene.as_deref(), &point.overrides, limits)
            .map_err(|e| CliError::Input(format!("point {} ({}): {e}", point.index, point.label())))?;
        largest = largest.max(estimate(&scene).memory_bytes());
    }
    Ok(largest)
}

/// Runs or prepares the sweep.
pub fn sweep(args: &SweepArgs) -> Result<(), CliError> {
    let (sweep, text) = model::read(&args.sweep).map_err(CliError::Input)?;
    let folder = args.sweep.parent().unwrap_or(Path::new("."));
    let points =
        model::points(&sweep, folder).map_err(|e| CliError::Input(format!("{}: {e}", args.sweep.display())))?;
    if let Some(k) = args.point.filter(|&k| k >= points.len()) {
        return Err(CliError::Input(format!("--point {k}: the sweep has points 0 to {}", points.len() - 1)));
    }
    let workers = match (args.point, args.workers) {
        (Some(_), _) => 1,
        (None, Some(n)) => n as usize,
        (None, None) => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let limits = args.resources.limits();
    let share = limits.memory / workers as u64;
    // An array task checks its own point; a local sweep every point before any runs.
    let checked = match args.point {
        Some(k) => &points[k..=k],
        None => &points[..],
    };
    let largest = check_points(checked, &limits)?;
    if largest > share as f64 {
        return Err(CliError::Input(format!(
            "a run of this sweep needs up to {}, and {workers} workers sharing {} ({}) get {} each: give fewer \
             --workers or more --max-memory",
            format_bytes(largest),
            format_bytes(limits.memory as f64),
            limits.memory_source,
            format_bytes(share as f64)
        )));
    }
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from("out").join(format!("sweep-{}", sweep.name)));
    let layout = Layout::new(&out, points.len());
    prepare(&layout, &text, &points).map_err(CliError::Input)?;
    // The limits each run is given: its memory (a worker's share here, a whole node's on Slurm)
    // and the output limit.
    let limit_args =
        |memory: u64| vec!["--max-memory".into(), memory.to_string(), "--max-output".into(), limits.output.to_string()];
    let passed: Vec<String> = limit_args(share);
    let exe = std::env::current_exe().map_err(|e| CliError::Other(anyhow::anyhow!("cannot find this program: {e}")))?;
    if args.slurm {
        let absolute =
            |p: &Path| p.canonicalize().map_err(|e| CliError::Other(anyhow::anyhow!("{}: {e}", p.display())));
        let paths = Paths { exe, sweep: absolute(&args.sweep)?, dir: absolute(&out)? };
        let folder =
            write_scripts(&paths, &sweep.name, points.len(), &limit_args(limits.memory)).map_err(CliError::Input)?;
        say(format!(
            "wrote {} ({} array tasks and the gather job): submit with {}/submit.sh",
            folder.display(),
            points.len(),
            folder.display()
        ));
        return Ok(());
    }
    // On SIGINT or SIGTERM no further point starts, and running ones are interrupted in turn.
    let stop = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        // Registration fails only for forbidden signals, which these are not.
        let _ = signal_hook::flag::register(signal, Arc::clone(&stop));
    }
    if let Some(k) = args.point {
        let (outcome, ran) =
            run_point(&exe, &layout, &points[k], &passed, &stop).map_err(|e| CliError::Other(anyhow::anyhow!(e)))?;
        say(format!(
            "point {k} ({}): {}{}",
            points[k].label(),
            outcome.status_line(),
            if ran { "" } else { " (before)" }
        ));
        return point_result(&[(k, Some(outcome))], &points);
    }
    say(format!(
        "sweep {}: {} points, {workers} at a time (a run needs up to {}), into {}",
        sweep.name,
        points.len(),
        format_bytes(largest),
        out.display()
    ));
    let finished = AtomicUsize::new(0);
    let total = points.len();
    let done = |point: &Point, outcome: &Outcome, ran: bool, seconds: f64| {
        let n = finished.fetch_add(1, Ordering::Relaxed) + 1;
        let when = if ran { format!("{seconds:.1} s") } else { "done before".into() };
        say(format!("[{n}/{total}] point {} ({}): {} ({when})", point.index, point.label(), outcome.status_line()));
    };
    let outcomes = run_all(&exe, &layout, &points, workers, &passed, &stop, &done)
        .map_err(|e| CliError::Other(anyhow::anyhow!(e)))?;
    let outcomes: Vec<(usize, Option<Outcome>)> = outcomes.into_iter().enumerate().collect();
    point_result(&outcomes, &points)
}

/// Tells how the points ended (stderr for those that did not complete): exit code 3 if any did not.
fn point_result(outcomes: &[(usize, Option<Outcome>)], points: &[Point]) -> Result<(), CliError> {
    let mut not = Vec::new();
    for (k, outcome) in outcomes {
        match outcome {
            Some(Outcome::Completed) => {}
            Some(other) => not.push(format!("point {k} ({}): {}", points[*k].label(), other.status_line())),
            None => {
                not.push(format!("point {k} ({}): not run (interrupted; the same command resumes)", points[*k].label()))
            }
        }
    }
    if !not.is_empty() {
        for line in &not {
            eprintln!("{line}");
        }
        return Err(CliError::Stopped(format!("{} of {} points did not complete", not.len(), outcomes.len())));
    }
    say(format!("{} points completed", outcomes.len()));
    Ok(())
}
