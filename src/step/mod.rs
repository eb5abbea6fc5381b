//! The paper's time-driven scheme (Huang et al., section 2.1): "after every fixed time-step …
//! we find particles that are going to collide with each other, bottom or side walls in the
//! time step. For the particles found we update locations, translational and angular
//! velocities according to the collision model … only binary collisions occur."
//!
//! It is the baseline the event-driven engine is validated against, so it is kept a plain
//! reading of that sentence, not an event engine in disguise: contacts are looked for once per
//! step, from the state at the step's start, and never re-predicted inside the step.
//!
//! # One step, from t to t + h (h = dt, shorter only for the run's last step)
//! Steps start at t_k = k·dt exactly (k·dt is computed, not accumulated).
//! 1. **Detect.** All disks are at time t. A Verlet neighbour list (`neighbours.rs`) gives the
//!    candidate pairs: every pair closer than d + S when it was built (S = 0.5 d, or 2 D_v h if
//!    that is larger), kept over many steps and rebuilt from a cell list only once
//!    D_u + D_v h > S, D_u and D_v the diagonals of the bounding boxes of the disks'
//!    displacements since the build and of their velocities. No pair outside the list can then
//!    overlap at t or touch within the step (the argument is in `neighbours.rs`). A listed pair
//!    is asked only if it may overlap or closes in fast enough to touch within h (with
//!    b = dr·dv and c = |dr|² − d², c < 0, or b < 0 and c < −2bh), a surface only by a disk that
//!    can reach it within h (|vₓ| h from a side wall; for the plate and lid, its vertical speed
//!    plus the plate's peak speed, and gravity plus the plate's peak acceleration); both bounds
//!    are widened by 10⁻⁹ so that round-off cannot drop a contact. Those are asked for the
//!    time τ ∈ [0, h) of their first contact *while approaching*, by the shared predictors of
//!    `predict/`: disk–disk by the stable quadratic (relative motion is linear under gravity),
//!    side walls linearly, the plate and lid by the drive's predictor (the exact quadratic for
//!    a fixed container; for z_p = A sin ωt the guaranteed earliest-root search of
//!    `predict/disk_plate.rs`, with the horizon h). A contact whose
//!    time is h or later belongs to the next step. Pairs or disk–surface pairs already
//!    overlapping and approaching at t get τ = 0 (they collide at the step's start);
//!    overlapping and receding ones are left alone. What is found does not depend on the list,
//!    the bounds or the order in which pairs are asked: they only skip pairs and surfaces that
//!    cannot contribute, and step 2 sorts by a total order.
//! 2. **Order.** The contacts are sorted by τ. Ties, which in practice are the contacts found
//!    overlapping at the step's start (all τ = 0), go deepest overlap first, then by the lower
//!    disk number, then pairs (by partner number) before left wall, right wall, plate, lid.
//!    Deepest first matters: ordering τ = 0 ties by disk number alone lets the same contact of
//!    a disk pressed between two partners lose every step, and its overlap grows without bound
//!    (in the paper scene over two cycles with dt = 1e-5 s: deepest overlap 0.97 d by disk
//!    number, 0.22 d deepest first). The order is deterministic.
//! 3. **Collide, each disk at most once.** In that order, a contact whose disks have not yet
//!    collided in this step is processed: its disk(s) move in free flight to t + τ, the shared
//!    operator (`physics::collide::disk_disk` or `disk_surface`, with the scene's restitution
//!    law and tangential rule, the container's velocity (0, ż_p(t+τ)) for a surface) is applied
//!    there, and the disk(s) are marked used. **A disk meeting two partners in one step:** its
//!    earliest contact wins; every later contact in the step that involves a used disk is
//!    skipped and counted in `unprocessed_contacts` (it was predicted from a trajectory that no
//!    longer holds). The skipped partner, if unused, keeps flying and may still take a later
//!    contact of its own. Nothing is predicted again within the step: a used disk flies on with
//!    its new velocity to the step's end even if that takes it into a neighbour or a wall; the
//!    overlap is seen at the step's end, and the next step finds the pair overlapping and
//!    approaching and collides it at τ = 0. A contact found not approaching when processed
//!    (round-off at grazing incidence) applies no impulse and is counted in `receding_contacts`.
//! 4. **Drift.** Every disk moves from its stored time (t, or its collision time) to t + h on
//!    the exact parabola of free flight (x += vₓ s, z += (v_z − g s/2) s, v_z −= g s). On a
//!    periodic axis positions are folded back into the box.
//!
//! Why collide at the predicted time τ rather than at the step's end: the paper says particles
//! "going to collide … in the time step" are found, which is a prediction; colliding at τ makes
//! an isolated collision exact (no error of order dt in its time or place), so every error of
//! the scheme comes from what the paper's rule itself leaves out: a second contact of a disk
//! within one step, and contacts created by a collision within the step.
//!
//! # What the scheme gets wrong, counted
//! - `overlapping_pairs`: disk pairs overlapping by more than [`OVERLAP_TOLERANCE_D`] at a step
//!   boundary (the initial state, the end of every step), counted once per pair and step;
//!   `container_overlaps` the same for a disk reaching into a wall, the plate or the lid.
//! - `max_overlap_d`: the deepest overlap (disk–disk or disk–container) at any step boundary,
//!   in diameters.
//! - `unprocessed_contacts`: contacts found in a step but skipped because a disk had already
//!   collided in it.
//!
//! A resting disk, or a dense bed pressed on the plate by gravity, collides once per step at most
//! and sinks into its support: with constant e a disk on a fixed floor settles into a state where
//! it sinks by g dt² (1 − e)/(2(1 + e)) per step (`tests/suite/step_scheme.rs` checks this). In the
//! paper's scene, once the layer has landed (first two cycles from rest), about 400 pairs overlap
//! at every step end with dt = 1e-5 s (deepest 0.22 d), and about 13 with dt = 1e-6 s (0.018 d).
//!
//! # Cost
//! Per step, in the paper's scene: one pass over the listed pairs (about 2.6 per disk with
//! S = 0.5 d) and one over the disks, the sort of the step's few hundred contacts, their
//! collisions and the drift; a rebuild (cell list and pair scan) every ~20 steps at
//! dt = 1e-5 s and ~100 at 2e-6 s. Nothing is allocated per step: the list, the contacts and
//! the scratch of close pairs keep their buffers (they grow only when a step needs more than
//! any before). The choice of S and the measurements are in `validation/accuracy/lammps/`.
//!
//! # Frames
//! Frames come at exactly the event scheme's times ([`Schedule`]: the first at the end of the
//! transient, then every sampling period / frames per period, `Derived::frames` of them), to
//! the same [`Observer`]. Steps are *not* shortened for them: a frame inside a step is taken,
//! in time order with the step's collisions, by drifting a copy of every disk from its stored
//! state (its state at the step's start, or just after its collision) to the frame time. The
//! scheme's state never depends on when frames are taken. A frame at the same instant as a
//! collision sees the state before it.
//!
//! # What the event engine has and this scheme does not need
//! - The TC collapse rule: a disk collides at most once per step, so collisions cannot
//!   accumulate at one instant; `scene.collapse` is ignored.
//! - Resting contact (`scene.resting`): a fixed step never stalls on infinitely many bounces
//!   in finite time; a disk at rest on the plate just collides about once per step.
//! - `scene.run.max_events`: the step budget is [`StepOptions::max_steps`].
//!
//! Periodic sides and a periodic bottom work as in the event engine (nearest image, folded
//! positions). A structured bottom too: its tops, floors, faces and corners near a disk's
//! sweep over the step are asked by the event engine's predictors, collided with the same
//! normals, and counted in `collisions.structure` (floors in `plate`); its overlaps enter the
//! container overlaps.

mod cells;
mod neighbours;
mod scheme;

pub use scheme::{OVERLAP_TOLERANCE_D, StepperState};

use crate::math::Real;
use crate::observer::Observer;
use crate::physics::effects::{EffectVisitor, Effects, dispatch};
use crate::physics::restitution::RestitutionLaw;
use crate::physics::surfaces::SurfacePredictor;
use crate::physics::tangential::Tangential;
use crate::plan::RunPlan;
use crate::report::{RunReport, SchemePart};
use crate::resumable::{Resumable, fraction_of, run_to_end};
use crate::scene::model::Scene;
use scheme::{StepSetup, Stepper};
use serde::{Deserialize, Serialize};

/// Relative margin by which the scheme's cheap bounds (neighbour cutoff, which pairs and
/// surfaces are asked) are widened, so that round-off never hides a contact.
const ROUND_OFF_MARGIN: Real = 1e-9;

/// Deepest overlap of a run, in d, above which it warns (stderr and summary.json `warnings`):
/// its disks then collide at places hard disks never reach, a sign that dt is too long.
pub const OVERLAP_WARNING_D: Real = 0.01;

/// Run options that are not part of the physics.
#[derive(Clone, Copy, Default)]
pub struct StepOptions<'a> {
    /// Called with the fraction of the run done, every 1024 steps.
    pub progress: Option<&'a dyn Fn(f64)>,
    /// Stop after this many steps (none by default).
    pub max_steps: Option<u64>,
}

/// Collisions processed, by kind.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct StepCollisions {
    /// Disk–disk collisions.
    pub disk_disk: u64,
    /// Collisions with the left or right wall.
    pub side_wall: u64,
    /// Collisions with the plate (the bottom).
    pub plate: u64,
    /// Collisions with the lid.
    pub lid: u64,
    /// Collisions with the structured bottom's tops, faces and corners (its floors: `plate`).
    pub structure: u64,
}

impl StepCollisions {
    /// Collisions of every kind.
    pub fn total(&self) -> u64 {
        self.disk_disk + self.side_wall + self.plate + self.lid + self.structure
    }
}

/// Why a time-driven run ended.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StepStop {
    /// The run reached its end time.
    Completed,
    /// [`StepOptions::max_steps`] steps were taken.
    StepBudget(u64),
    /// SIGINT or SIGTERM at this simulated time (s): checkpointed, can be resumed.
    Interrupted(Real),
}

impl StepStop {
    /// The `stopped` string of summary.json.
    pub fn describe(&self) -> String {
        match self {
            StepStop::Completed => "completed".into(),
            StepStop::StepBudget(n) => format!("step budget of {n} steps used up"),
            StepStop::Interrupted(_) => "interrupted".into(),
        }
    }
}

/// The time-driven scheme's own part of a run's report: its steps and what it got wrong.
#[derive(Debug, Clone)]
pub struct StepPart {
    /// The time step, in s.
    pub dt_s: Real,
    /// Steps taken.
    pub steps: u64,
    /// Collisions processed, by kind.
    pub collisions: StepCollisions,
    /// Disk pairs overlapping at a step boundary, counted once per pair and step.
    pub overlapping_pairs: u64,
    /// Disks reaching into a wall, the plate or the lid at a step boundary, once per disk and step.
    pub container_overlaps: u64,
    /// Contacts found in a step but skipped because one of its disks had already collided in it.
    pub unprocessed_contacts: u64,
    /// Contacts found not approaching when processed (no impulse applied).
    pub receding_contacts: u64,
    /// Frames handed to the observer.
    pub frames: u64,
    /// Why the run ended.
    pub stop: StepStop,
}

impl SchemePart for StepPart {
    const NAME: &'static str = "step";

    fn collisions(&self) -> u64 {
        self.collisions.total()
    }

    fn stopped(&self) -> String {
        self.stop.describe()
    }
}

/// What a time-driven run did and what it got wrong (its deepest overlap: at any step
/// boundary, disk–disk or disk–container).
pub type StepReport = RunReport<StepPart>;

/// Runs `scene` with the paper's time-driven scheme and fixed step `dt` (s), from the same
/// initial state as the event scheme, reporting collisions and frames to `observer`.
///
/// Panics if `dt` is not a positive finite number.
pub fn simulate_step(scene: &Scene, dt: Real, options: &StepOptions<'_>, observer: &mut dyn Observer) -> StepReport {
    run_to_end(start_step(scene, &RunPlan::of(scene), dt, options), observer, options.progress)
}

/// A time-driven run in progress (pauses between steps, at the first step end at or after
/// `pause_at`).
pub type StepRun = dyn Resumable<State = StepperState, Stop = StepStop, Report = StepReport>;

/// Builds the time-driven scheme of `scene`, planned as `plan`, with step `dt` (s), at t = 0.
///
/// Panics if `dt` is not a positive finite number.
pub fn start_step(scene: &Scene, plan: &RunPlan, dt: Real, options: &StepOptions<'_>) -> Box<StepRun> {
    assert!(dt.is_finite() && dt > 0.0, "the time step must be positive and finite, not {dt}");
    dispatch(scene, Start { scene, plan, dt, options })
}

/// A stepper and what its report needs.
struct Running<S> {
    stepper: S,
    diameter: Real,
    dt: Real,
    end_time: Real,
}

impl<R: RestitutionLaw, T: Tangential, D: SurfacePredictor> Resumable for Running<Stepper<R, T, D>> {
    type State = StepperState;
    type Stop = StepStop;
    type Report = StepReport;

    fn advance(
        &mut self,
        observer: &mut dyn Observer,
        pause_at: Real,
        interrupted: &dyn Fn() -> bool,
        progress: Option<&dyn Fn(f64)>,
    ) -> Option<StepStop> {
        self.stepper.run_until(observer, &mut fraction_of(progress, self.end_time), pause_at, interrupted)
    }

    fn now(&self) -> Real {
        self.stepper.now
    }

    fn save(&self) -> StepperState {
        self.stepper.save()
    }

    fn restore(&mut self, state: StepperState) -> Result<(), String> {
        self.stepper.restore(state)
    }

    fn interrupted(&self) -> StepStop {
        StepStop::Interrupted(self.stepper.now)
    }

    fn finish(mut self: Box<Self>, stop: StepStop, wall_time_s: f64) -> StepReport {
        let stepper = &mut self.stepper;
        let ledger = stepper.finish();
        StepReport {
            disks: stepper.len(),
            simulated_time: stepper.now,
            wall_time_s,
            ledger,
            max_overlap_d: stepper.max_overlap / self.diameter,
            final_state: stepper.state(),
            scheme: StepPart {
                dt_s: self.dt,
                steps: stepper.steps,
                collisions: stepper.collisions,
                overlapping_pairs: stepper.overlapping_pairs,
                container_overlaps: stepper.container_overlaps,
                unprocessed_contacts: stepper.unprocessed_contacts,
                receding_contacts: stepper.receding_contacts,
                frames: stepper.frames_taken(),
                stop,
            },
        }
    }
}

/// What building a stepper needs, handed to the effect dispatch.
struct Start<'a> {
    scene: &'a Scene,
    plan: &'a RunPlan,
    dt: Real,
    options: &'a StepOptions<'a>,
}

impl EffectVisitor for Start<'_> {
    type Output = Box<StepRun>;

    fn visit<R: RestitutionLaw, T: Tangential, D: SurfacePredictor>(self, effects: Effects<R, T, D>) -> Box<StepRun> {
        let Effects { law, tangential, drive } = effects;
        let world = self.plan.world;
        let setup = StepSetup { world, dt: self.dt, max_steps: self.options.max_steps };
        let stepper = Stepper::new(law, tangential, drive, setup, &self.plan.initial);
        Box::new(Running {
            stepper,
            diameter: self.scene.disks.diameter_m,
            dt: self.dt,
            end_time: world.schedule.end_time,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observer::Silent;
    use crate::scene::load::load_scene;
    use std::alloc::{GlobalAlloc, Layout, System};
    use std::cell::Cell;

    thread_local! {
        /// Allocations made by this thread (each test runs on its own).
        static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
    }

    /// The system allocator, counting allocations per thread.
    struct Counting;

    // SAFETY: every call is forwarded to the system allocator unchanged.
    unsafe impl GlobalAlloc for Counting {
        unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
            ALLOCATIONS.with(|count| count.set(count.get() + 1));
            // SAFETY: the caller's guarantees for `layout` are the system allocator's.
            unsafe { System.alloc(layout) }
        }

        unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
            // SAFETY: `ptr` came from `alloc` above, that is from the system allocator.
            unsafe { System.dealloc(ptr, layout) }
        }
    }

    #[global_allocator]
    static ALLOCATOR: Counting = Counting;

    /// Once its buffers have grown, the paper scene's steps allocate nothing: over 1000 steps
    /// (neighbour-list rebuilds, hundreds of contacts and collisions a step, frames) only the
    /// rare growth of a buffer past its largest size so far.
    #[test]
    fn steps_allocate_nothing_once_warm() {
        let scene = load_scene(None, &["run.transient_cycles=0".into(), "run.cycles=1".into()]).expect("valid scene");
        let mut run = start_step(&scene, &RunPlan::of(&scene), 1e-5, &StepOptions::default());
        run.advance(&mut Silent, 0.01, &|| false, None);
        let before = ALLOCATIONS.with(Cell::get);
        run.advance(&mut Silent, 0.02, &|| false, None);
        let allocations = ALLOCATIONS.with(Cell::get) - before;
        assert!(allocations <= 10, "{allocations} allocations in 1000 steps");
    }
}
