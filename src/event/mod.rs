//! The event-driven engine: builds the runtime state a scene calls for, specialised to its
//! effects (restitution law, rotation, drive) once at start-up by the shared
//! [`dispatch`](crate::physics::effects::dispatch), and runs it.

pub mod calendar;
pub mod cells;
pub mod collapse;
pub mod counters;
pub mod engine;
pub mod instant;
pub mod pace;
pub mod settle;

use crate::math::Real;
use crate::observer::Observer;
use crate::physics::effects::{EffectVisitor, Effects, dispatch};
use crate::physics::restitution::RestitutionLaw;
use crate::physics::surfaces::SurfacePredictor;
use crate::physics::tangential::Tangential;
use crate::plan::RunPlan;
use crate::report::{RunReport, SchemePart};
use crate::resumable::{Resumable, fraction_of, run_to_end};
use crate::scene::model::{self, Scene};
use calendar::{Calendar, TreeCalendar};
use collapse::{CollapseLog, CollapseRules, ContactDuration, HertzTime};
use counters::Counters;
use engine::{Engine, EngineSetup, EngineState, Stop};
use std::marker::PhantomData;

/// Run options that are not part of the physics.
#[derive(Clone, Copy, Default)]
pub struct Options<'a> {
    /// Check every pair for overlap after every event (O(N²) per event: debugging only).
    pub full_checks: bool,
    /// Called with the fraction of the run done, every 65 536 events.
    pub progress: Option<&'a dyn Fn(f64)>,
}

/// The event engine's own part of a run's report.
#[derive(Debug, Clone)]
pub struct EventPart {
    /// Events by kind.
    pub counters: Counters,
    /// Why the run ended.
    pub stop: Stop,
    /// Collapse episodes and TC collisions.
    pub collapse: CollapseLog,
}

impl SchemePart for EventPart {
    const NAME: &'static str = "event";

    fn collisions(&self) -> u64 {
        self.counters.collisions()
    }

    fn stopped(&self) -> String {
        self.stop.describe()
    }
}

/// What an event-driven run did and where it ended.
pub type Report = RunReport<EventPart>;

/// Runs `scene` with the production calendar.
pub fn simulate(scene: &Scene, options: &Options<'_>, observer: &mut dyn Observer) -> Report {
    simulate_with::<TreeCalendar>(scene, options, observer)
}

/// Runs `scene` with calendar `C` (the reference calendar checks the production one).
pub fn simulate_with<C: Calendar>(scene: &Scene, options: &Options<'_>, observer: &mut dyn Observer) -> Report {
    let plan = RunPlan::of(scene);
    let run = start_with::<C>(scene, &plan, options);
    run_to_end(run, observer, options.progress)
}

/// An event-driven run in progress (pauses before the first event at or after `pause_at`).
pub type EventRun = dyn Resumable<State = EngineState, Stop = Stop, Report = Report>;

/// Builds the engine of `scene`, planned as `plan`, with the production calendar, at t = 0.
pub fn start(scene: &Scene, plan: &RunPlan, options: &Options<'_>) -> Box<EventRun> {
    start_with::<TreeCalendar>(scene, plan, options)
}

/// [`start`] with calendar `C` (the benchmarks compare the calendars).
pub fn start_with<C: Calendar>(scene: &Scene, plan: &RunPlan, options: &Options<'_>) -> Box<EventRun> {
    dispatch(scene, Start::<C> { scene, plan, options, calendar: PhantomData })
}

/// An engine and the diameter its report is scaled by.
struct Running<E> {
    engine: E,
    diameter: Real,
    end_time: Real,
}

impl<R, T, D, C> Resumable for Running<Engine<R, T, D, C>>
where
    R: RestitutionLaw,
    T: Tangential,
    D: SurfacePredictor,
    C: Calendar,
{
    type State = EngineState;
    type Stop = Stop;
    type Report = Report;

    fn advance(
        &mut self,
        observer: &mut dyn Observer,
        pause_at: Real,
        interrupted: &dyn Fn() -> bool,
        progress: Option<&dyn Fn(f64)>,
    ) -> Option<Stop> {
        self.engine.run_until(observer, &mut fraction_of(progress, self.end_time), pause_at, interrupted)
    }

    fn interrupted(&self) -> Stop {
        Stop::Interrupted { time: self.engine.now() }
    }

    fn now(&self) -> Real {
        self.engine.now()
    }

    fn save(&self) -> EngineState {
        self.engine.save()
    }

    fn restore(&mut self, state: EngineState) -> Result<(), String> {
        self.engine.restore(state)
    }

    fn finish(mut self: Box<Self>, stop: Stop, wall_time_s: f64) -> Report {
        let engine = &mut self.engine;
        let ledger = engine.finish();
        Report {
            disks: engine.len(),
            simulated_time: engine.now(),
            wall_time_s,
            ledger,
            max_overlap_d: engine.max_overlap() / self.diameter,
            final_state: engine.state_at(engine.now()),
            scheme: EventPart { counters: engine.counters, stop, collapse: engine.collapse.clone() },
        }
    }
}

/// What building an engine needs, handed to the effect dispatch.
struct Start<'a, C> {
    scene: &'a Scene,
    plan: &'a RunPlan,
    options: &'a Options<'a>,
    calendar: PhantomData<C>,
}

impl<C: Calendar> EffectVisitor for Start<'_, C> {
    type Output = Box<EventRun>;

    fn visit<R: RestitutionLaw, T: Tangential, D: SurfacePredictor>(self, effects: Effects<R, T, D>) -> Box<EventRun> {
        let Effects { law, tangential, drive } = effects;
        let scene = self.scene;
        let d = scene.disks.diameter_m;
        let period = scene.drive.period_s();
        let response = scene.collapse.response(&scene.restitution);
        let world = self.plan.world;
        let setup = EngineSetup {
            world,
            replan_interval: period,
            max_events: scene.run.max_events,
            stall_window: 1 << 20,
            stall_span: 1e-9 * period,
            full_checks: self.options.full_checks,
            collapse: CollapseRules {
                contact: match response {
                    model::CollapseResponse::Stop => ContactDuration::Off,
                    model::CollapseResponse::Tc { contact_fraction } => ContactDuration::FreeTime(contact_fraction),
                    model::CollapseResponse::Hertz { young_pa, poisson } => {
                        ContactDuration::Hertz(HertzTime::of(d, scene.disks.mass_kg, young_pa, poisson))
                    }
                },
                stop: response == model::CollapseResponse::Stop,
            },
            resting_speed: scene.resting.speed_m_s,
            dissipative: scene.dissipative(),
        };
        let engine = Engine::<R, T, D, C>::new(law, tangential, drive, setup, &self.plan.initial);
        Box::new(Running { engine, diameter: d, end_time: world.schedule.end_time })
    }
}
