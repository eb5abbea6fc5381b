//! Running a scene with either scheme to its end, checkpointing on the way and stopping cleanly
//! on SIGINT or SIGTERM: the run pauses between events (or steps), its exact state and the
//! statistics are saved atomically, and it goes on, or, when interrupted, ends with a partial
//! report. Pauses change nothing, so a run with checkpoints, a run without, and a run resumed
//! from any of its checkpoints end bit for bit alike.

use crate::checkpoint::{Cadence, Checkpoint, SavedScheme, SceneChange, SchemeState, program};
use crate::event::{self, Options};
use crate::observer::{Observer, Tee};
use crate::output::summary::Summary;
use crate::plan::RunPlan;
use crate::resumable::Resumable;
use crate::scene::model::Scene;
use crate::stats::Statistics;
use crate::step::{self, StepOptions};
use crate::trajectory::{Recorder, Selection};
use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use std::cell::Cell;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};
use std::time::Instant;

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

/// Wall time between checkpoints when `--checkpoint-every` is not given, in s.
pub const DEFAULT_WALL_INTERVAL_S: f64 = 300.0;

/// The flag SIGINT and SIGTERM set. A repeated signal does not end the process at once: tools
/// such as `timeout` deliver SIGTERM twice (to the process and to its group), and the run must
/// still save its checkpoint. SIGKILL or SIGQUIT (Ctrl-\) end it at once.
fn interrupt_flag() -> &'static Arc<AtomicBool> {
    static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();
    FLAG.get_or_init(|| {
        let flag = Arc::new(AtomicBool::new(false));
        for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
            // Registration fails only for forbidden signals, which these are not.
            let _ = signal_hook::flag::register(signal, Arc::clone(&flag));
        }
        flag
    })
}

/// Listens for SIGINT and SIGTERM from now on (before a run starts, so that one arriving
/// during set-up is seen by the run).
pub fn listen_for_interrupts() {
    interrupt_flag();
}

/// Where and how often a run saves checkpoints.
pub struct Checkpoints {
    /// The checkpoint file (in the run's staging directory).
    pub path: PathBuf,
    /// The scene as scene.ron.
    pub scene_ron: String,
    /// `--force` of the run.
    pub force: bool,
    /// When the next checkpoints are due.
    pub cadence: Cadence,
    /// Bytes the results will take (the scene's estimate): a run from t = 0 checks, after its
    /// first checkpoint, that the file system has room for them and two more checkpoints.
    pub results_bytes: f64,
    /// The changes of the scene made at resumes so far (saved with every checkpoint, listed in
    /// the summary).
    pub scene_changes: Vec<SceneChange>,
}

/// An interrupted run to continue: its checkpoint and the directory it was read from (where
/// that run's trajectory files are).
pub struct Resumed {
    /// The checkpoint.
    pub checkpoint: Checkpoint,
    /// The directory holding it.
    pub dir: PathBuf,
}

/// How a run ended.
pub struct Outcome {
    /// Its summary (partial when interrupted).
    pub summary: Summary,
    /// Its statistics.
    pub statistics: Statistics,
    /// Whether SIGINT or SIGTERM stopped it (its checkpoint is then the latest state).
    pub interrupted: bool,
    /// Simulated time of the latest checkpoint saved (or resumed from), in s; None when the run
    /// keeps none.
    pub checkpoint_time_s: Option<f64>,
}

/// Runs `scene`, planned as `plan`, with `scheme` from t = 0, or from `resume`, saving
/// `checkpoints` if given, and with them the trajectory the scene asks for (beside the
/// checkpoint); shows progress on a terminal, labelled `label`.
pub fn simulate(
    scene: &Scene,
    plan: &RunPlan,
    scheme: Scheme,
    label: &str,
    checkpoints: Option<Checkpoints>,
    resume: Option<Resumed>,
) -> anyhow::Result<Outcome> {
    simulate_watched(scene, plan, scheme, label, checkpoints, resume, None)
}

/// [`simulate`], with `watcher` (if any) fed the same collisions and frames as the statistics
/// (`vibrobed accuracy` compares a disk's frames with a closed form). It only reads, so the run
/// is the same with or without it.
pub fn simulate_watched(
    scene: &Scene,
    plan: &RunPlan,
    scheme: Scheme,
    label: &str,
    checkpoints: Option<Checkpoints>,
    resume: Option<Resumed>,
    watcher: Option<&mut dyn Observer>,
) -> anyhow::Result<Outcome> {
    let bar = ProgressBar::new(1000);
    bar.set_style(
        ProgressStyle::with_template("{spinner} {msg} [{bar:40}] {percent}% ({elapsed} elapsed, ~{eta} left)")
            .expect("valid template"),
    );
    bar.set_message(label.to_string());
    let progress = |fraction: f64| bar.set_position((fraction * 1000.0) as u64);
    let mut statistics = Statistics::new(plan.statistics.clone());
    let recorder = match checkpoints.as_ref().and_then(|c| c.path.parent()) {
        Some(dir) => {
            let mark = resume.as_ref().map(|r| (r.checkpoint.trajectory.as_ref(), r.dir.as_path()));
            let mark = match mark {
                Some((Some(saved), from)) => Some((saved, from)),
                Some((None, _)) if Selection::of(scene).is_on() => {
                    anyhow::bail!("the checkpoint holds no trajectory, but its scene writes one")
                }
                _ => None,
            };
            Recorder::start(scene, dir, mark).context("starting the trajectory")?
        }
        None => None,
    };
    let (wall_before, saved_at, state) = match resume {
        Some(Resumed { checkpoint, .. }) => {
            let time = checkpoint.time();
            statistics.restore(checkpoint.statistics).map_err(|e| anyhow::anyhow!("the checkpoint: {e}"))?;
            (checkpoint.wall_time_s, Some(time), Some(checkpoint.state))
        }
        None => (0.0, None, None),
    };
    let fresh = state.is_none();
    let mut driver = Driver {
        scene,
        checkpoints,
        recorder,
        watcher,
        fresh,
        wall_before,
        saved_at,
        started: Instant::now(),
        progress: &progress,
    };
    let (mut summary, interrupted) = match (scheme, state) {
        (Scheme::Event { full_checks }, state) => {
            let mut run = event::start(scene, plan, &Options { full_checks, progress: None });
            if let Some(state) = state {
                let SchemeState::Event(state) = state else { anyhow::bail!("the checkpoint is of the step scheme") };
                run.restore(*state).map_err(|e| anyhow::anyhow!("the checkpoint: {e}"))?;
            }
            let saved = SavedScheme::Event { full_checks };
            let (report, interrupted) =
                driver.drive(run, &mut statistics, saved, |state| SchemeState::Event(Box::new(state)))?;
            (Summary::of_event_run(&scene.name, &report, &statistics), interrupted)
        }
        (Scheme::Step { dt }, state) => {
            let mut run = step::start_step(scene, plan, dt, &StepOptions::default());
            if let Some(state) = state {
                let SchemeState::Step(state) = state else { anyhow::bail!("the checkpoint is of the event scheme") };
                run.restore(*state).map_err(|e| anyhow::anyhow!("the checkpoint: {e}"))?;
            }
            let (report, interrupted) = driver
                .drive(run, &mut statistics, SavedScheme::Step { dt }, |state| SchemeState::Step(Box::new(state)))?;
            (Summary::of_step_run(&scene.name, &report, &statistics), interrupted)
        }
    };
    summary.trajectory = driver.recorder.take().map(Recorder::finish).transpose().context("writing the trajectory")?;
    summary.scene_changes = driver.checkpoints.as_ref().map_or_else(Vec::new, |c| c.scene_changes.clone());
    bar.finish_and_clear();
    let checkpoint_time_s = driver.checkpoints.as_ref().and(driver.saved_at);
    Ok(Outcome { summary, statistics, interrupted, checkpoint_time_s })
}

/// One run's loop of stretches between checkpoints.
struct Driver<'a, 'w> {
    scene: &'a Scene,
    checkpoints: Option<Checkpoints>,
    /// The trajectory being written, if any.
    recorder: Option<Recorder>,
    /// Another observer of the run, if any.
    watcher: Option<&'w mut dyn Observer>,
    /// A run from t = 0 saves a checkpoint before it starts: the output directory is then
    /// known to take one before any work is done.
    fresh: bool,
    wall_before: f64,
    /// Simulated time of the latest checkpoint saved or resumed from, in s.
    saved_at: Option<f64>,
    started: Instant,
    progress: &'a dyn Fn(f64),
}

impl Driver<'_, '_> {
    fn wall_time(&self) -> f64 {
        self.wall_before + self.started.elapsed().as_secs_f64()
    }

    /// Saves a checkpoint of `run`, `statistics` and the trajectory's place now, if
    /// checkpoints are kept (the trajectory's files flushed first).
    fn save<S: Resumable + ?Sized>(
        &mut self,
        run: &S,
        statistics: &Statistics,
        scheme: SavedScheme,
        wrap: fn(S::State) -> SchemeState,
    ) -> anyhow::Result<()> {
        let trajectory = self.recorder.as_mut().map(Recorder::sync).transpose().context("writing the trajectory")?;
        let Some(checkpoints) = &self.checkpoints else { return Ok(()) };
        let checkpoint = Checkpoint {
            program: program(),
            scene_ron: checkpoints.scene_ron.clone(),
            scheme,
            force: checkpoints.force,
            cadence: checkpoints.cadence,
            wall_time_s: self.wall_time(),
            state: wrap(run.save()),
            statistics: statistics.save(),
            trajectory,
            scene_changes: checkpoints.scene_changes.clone(),
        };
        checkpoint.write(&checkpoints.path).with_context(|| {
            format!("writing the checkpoint {} (the previous one, if any, is kept)", checkpoints.path.display())
        })?;
        self.saved_at = Some(run.now());
        Ok(())
    }

    /// Refuses to start when the checkpoint's file system lacks room for the results and two
    /// checkpoints (the new one is written beside the old).
    fn check_space(&self) -> anyhow::Result<()> {
        let Some(checkpoints) = &self.checkpoints else { return Ok(()) };
        let size = std::fs::metadata(&checkpoints.path)?.len() as f64;
        let Ok(fs) = rustix::fs::statvfs(&checkpoints.path) else { return Ok(()) };
        let free = fs.f_bavail as f64 * fs.f_frsize as f64;
        let need = checkpoints.results_bytes + 2.0 * size;
        if free < need {
            // Nothing was simulated: the checkpoint of t = 0 is not worth keeping.
            let _ = std::fs::remove_file(&checkpoints.path);
            anyhow::bail!(
                "{} has {} free, the results and checkpoints of this run need about {}: nothing was simulated",
                checkpoints.path.parent().unwrap_or(&checkpoints.path).display(),
                crate::scene::budget::format_bytes(free),
                crate::scene::budget::format_bytes(need)
            );
        }
        Ok(())
    }

    /// Advances `run` to its end, saving checkpoints when due; returns its report and whether
    /// it was interrupted. `wrap` files the scheme's state for the checkpoint.
    fn drive<S: Resumable + ?Sized>(
        &mut self,
        mut run: Box<S>,
        statistics: &mut Statistics,
        scheme: SavedScheme,
        wrap: fn(S::State) -> SchemeState,
    ) -> anyhow::Result<(S::Report, bool)> {
        let flag = interrupt_flag();
        let span = |every: u32| f64::from(every) * self.scene.drive.period_s();
        if self.fresh {
            self.save(&*run, statistics, scheme, wrap)?;
            self.check_space()?;
        }
        let mut last_save = Instant::now();
        let writer_failed = self.recorder.as_ref().map(Recorder::failure_flag);
        loop {
            let cadence = self.checkpoints.as_ref().map(|c| c.cadence);
            let pause_at =
                cadence.and_then(|c| c.every_cycles.map(|every| c.next as f64 * span(every))).unwrap_or(f64::INFINITY);
            let wall_interval = cadence.map_or(f64::INFINITY, |c| c.wall_interval_s);
            let asked = Cell::new(false);
            let due = || {
                let yes = flag.load(Ordering::Relaxed)
                    || last_save.elapsed().as_secs_f64() >= wall_interval
                    || writer_failed.as_ref().is_some_and(|f| f.load(Ordering::Relaxed));
                asked.set(asked.get() || yes);
                yes
            };
            let progress = Some(self.progress);
            let stopped = match (&mut self.recorder, self.watcher.as_deref_mut()) {
                (Some(recorder), Some(watcher)) => {
                    run.advance(&mut Tee(statistics, &mut Tee(recorder, watcher)), pause_at, &due, progress)
                }
                (Some(recorder), None) => run.advance(&mut Tee(statistics, recorder), pause_at, &due, progress),
                (None, Some(watcher)) => run.advance(&mut Tee(statistics, watcher), pause_at, &due, progress),
                (None, None) => run.advance(statistics, pause_at, &due, progress),
            };
            if let Some(stop) = stopped {
                let wall = self.wall_time();
                return Ok((run.finish(stop, wall), false));
            }
            let interrupted = flag.load(Ordering::Relaxed);
            if let Some(checkpoints) = &mut self.checkpoints
                && !asked.get()
                && let Some(every) = checkpoints.cadence.every_cycles
            {
                let passed = (run.now() / span(every)).floor() as u64 + 1;
                checkpoints.cadence.next = (checkpoints.cadence.next + 1).max(passed);
            }
            self.save(&*run, statistics, scheme, wrap)?;
            last_save = Instant::now();
            if interrupted {
                let stop = run.interrupted();
                let wall = self.wall_time();
                return Ok((run.finish(stop, wall), true));
            }
        }
    }
}
