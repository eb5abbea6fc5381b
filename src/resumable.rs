//! A simulation in progress, whichever scheme and effects it runs: advanced in stretches, its
//! exact state saved between them (checkpoints) and put back, then finished into its report.
//! Both schemes build one behind a `Box<dyn Resumable>` once, at start-up, so the run loop
//! inside stays specialised to the scene's effects.

use crate::math::Real;
use crate::observer::Observer;
use std::time::Instant;

/// A run that can pause, be saved and continue exactly.
pub trait Resumable {
    /// The exact changing state (serialised into a checkpoint).
    type State;
    /// Why the run ended.
    type Stop;
    /// What the finished run reports.
    type Report;

    /// Runs on until the run ends (Some) or pauses (None): before going past `pause_at`, or
    /// soon after `interrupted()` turns true. A pause changes nothing: a run paused and
    /// continued, saved and restored or not, is bit for bit the run that never paused.
    fn advance(
        &mut self,
        observer: &mut dyn Observer,
        pause_at: Real,
        interrupted: &dyn Fn() -> bool,
        progress: Option<&dyn Fn(f64)>,
    ) -> Option<Self::Stop>;
    /// Simulated time now, in s.
    fn now(&self) -> Real;
    /// The changing state, exactly.
    fn save(&self) -> Self::State;
    /// Puts back a state saved from a run of the same scene.
    fn restore(&mut self, state: Self::State) -> Result<(), String>;
    /// The stop to report for a run interrupted now.
    fn interrupted(&self) -> Self::Stop;
    /// Closes the ledger and reports; `wall_time_s` is the wall-clock time the run took.
    fn finish(self: Box<Self>, stop: Self::Stop, wall_time_s: f64) -> Self::Report;
}

/// A progress callback for a run ending at `end`: the fraction done at simulated time t.
pub fn fraction_of(progress: Option<&dyn Fn(f64)>, end: Real) -> impl FnMut(Real) + '_ {
    move |t| {
        if let Some(report) = progress {
            report(t / end);
        }
    }
}

/// Runs `run` to its end without pauses or checkpoints and reports, timing the run loop alone.
pub fn run_to_end<S: Resumable + ?Sized>(
    mut run: Box<S>,
    observer: &mut dyn Observer,
    progress: Option<&dyn Fn(f64)>,
) -> S::Report {
    let started = Instant::now();
    let stop = run.advance(observer, Real::INFINITY, &|| false, progress).expect("no pause was asked for");
    run.finish(stop, started.elapsed().as_secs_f64())
}
