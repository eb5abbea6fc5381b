//! The event-driven engine: builds the runtime state a scene calls for, specialised to its
//! effects (restitution law, rotation, drive) once at start-up, and runs it.

pub mod calendar;
pub mod cells;
pub mod collapse;
pub mod counters;
pub mod engine;
pub mod surfaces;

use crate::initial::initial_disks;
use crate::math::{Real, Vec2};
use crate::observer::Observer;
use crate::physics::drive::{FixedDrive, SineDrive};
use crate::physics::energy::DiskProperties;
use crate::physics::restitution::{ConstantLaw, PaperLaw, RestitutionLaw};
use crate::physics::tangential::{Frictionless, RoughReverseWalls, RoughSmoothWalls, Tangential};
use crate::scene::Derived;
use crate::scene::model::{self, Scene, WallTangential};
use calendar::{Calendar, TreeCalendar};
use collapse::{CollapseLog, CollapseRules};
use counters::{Counters, Ledger};
use engine::{Engine, Setup, Stop};
use std::time::Instant;
use surfaces::SurfacePredictor;

/// Run options that are not part of the physics.
#[derive(Clone, Copy, Default)]
pub struct Options<'a> {
    /// Check every pair for overlap after every event (O(N²) per event: debugging only).
    pub full_checks: bool,
    /// Called with the fraction of the run done, every 65 536 events.
    pub progress: Option<&'a dyn Fn(f64)>,
}

/// What a run did and where it ended.
#[derive(Debug, Clone)]
pub struct Report {
    /// Number of disks.
    pub disks: usize,
    /// Simulated time reached, in s.
    pub simulated_time: Real,
    /// Wall-clock time of the run (without set-up), in s.
    pub wall_time_s: f64,
    /// Events by kind.
    pub counters: Counters,
    /// The closed energy ledger.
    pub ledger: Ledger,
    /// Deepest overlap seen, in diameters.
    pub max_overlap_d: Real,
    /// Why the run ended.
    pub stop: Stop,
    /// Collapse episodes and TC collisions.
    pub collapse: CollapseLog,
    /// Position, velocity and spin of every disk at the end.
    pub final_state: Vec<(Vec2, Vec2, Real)>,
}

/// Runs `scene` with the production calendar.
pub fn simulate(scene: &Scene, options: &Options<'_>, observer: &mut dyn Observer) -> Report {
    simulate_with::<TreeCalendar>(scene, options, observer)
}

/// Runs `scene` with calendar `C` (the reference calendar checks the production one).
pub fn simulate_with<C: Calendar>(scene: &Scene, options: &Options<'_>, observer: &mut dyn Observer) -> Report {
    let run = Run { scene, options, observer };
    match scene.restitution {
        model::Restitution::Paper { b, alpha, e } => {
            run.with_law::<C, _>(PaperLaw::new(b, alpha, e, scene.gravity_m_s2, scene.disks.diameter_m))
        }
        model::Restitution::Constant(e) => run.with_law::<C, _>(ConstantLaw(e)),
    }
}

/// The pieces of a run, threaded through the effect dispatch.
struct Run<'a> {
    scene: &'a Scene,
    options: &'a Options<'a>,
    observer: &'a mut dyn Observer,
}

impl Run<'_> {
    fn with_law<C: Calendar, R: RestitutionLaw>(self, law: R) -> Report {
        match self.scene.rotation {
            model::Rotation::Off => self.with_tangential::<C, R, _>(law, Frictionless),
            model::Rotation::Rough { delta, walls: WallTangential::Reverse } => {
                self.with_tangential::<C, R, _>(law, RoughReverseWalls { delta })
            }
            model::Rotation::Rough { delta, walls: WallTangential::Smooth } => {
                self.with_tangential::<C, R, _>(law, RoughSmoothWalls { delta })
            }
        }
    }

    fn with_tangential<C: Calendar, R: RestitutionLaw, T: Tangential>(self, law: R, tangential: T) -> Report {
        match self.scene.drive {
            model::Drive::Sine { frequency_hz, gamma } => {
                let drive = SineDrive::from_gamma(frequency_hz, gamma, self.scene.gravity_m_s2);
                self.go::<C, R, T, _>(law, tangential, drive, drive.amplitude)
            }
            model::Drive::Fixed { .. } => self.go::<C, R, T, _>(law, tangential, FixedDrive, 0.0),
        }
    }

    fn go<C: Calendar, R: RestitutionLaw, T: Tangential, D: SurfacePredictor>(
        self,
        law: R,
        tangential: T,
        drive: D,
        amplitude: Real,
    ) -> Report {
        let scene = self.scene;
        let d = scene.disks.diameter_m;
        let delta = match scene.rotation {
            model::Rotation::Off => None,
            model::Rotation::Rough { delta, .. } => Some(delta),
        };
        let period = scene.drive.period_s();
        let sampling = &scene.sampling;
        let frame_spacing = period * sampling.period_cycles as Real / sampling.frames_per_period as Real;
        let setup = Setup {
            disk: DiskProperties::new(d, scene.disks.mass_kg, delta),
            gravity: scene.gravity_m_s2,
            width: scene.container.width_d * d,
            height: scene.container.height_d * d,
            amplitude,
            end_time: (scene.run.transient_cycles + scene.run.cycles) * period,
            frames: (scene.run.transient_cycles * period, frame_spacing, Derived::of(scene).frames),
            replan_interval: period,
            max_events: scene.run.max_events,
            stall_window: 1 << 20,
            stall_span: 1e-9 * period,
            full_checks: self.options.full_checks,
            collapse: CollapseRules {
                contact_time: match scene.collapse.response {
                    model::CollapseResponse::Stop => 0.0,
                    model::CollapseResponse::Tc { contact_s } => contact_s,
                },
                rapid_interval: scene.collapse.rapid_s,
                max_rapid: scene.collapse.max_rapid,
                stop: scene.collapse.response == model::CollapseResponse::Stop,
            },
            resting_speed: scene.resting.speed_m_s,
            periodic: (scene.container.sides == model::Sides::Periodic, scene.bottom == model::Bottom::Periodic),
        };
        let initial = initial_disks(scene);
        let mut engine = Engine::<R, T, D, C>::new(law, tangential, drive, setup, &initial);
        let started = Instant::now();
        let progress = self.options.progress;
        let stop = engine.run(self.observer, &mut |t| {
            if let Some(report) = progress {
                report(t / setup.end_time);
            }
        });
        let wall_time_s = started.elapsed().as_secs_f64();
        engine.finish();
        Report {
            disks: engine.len(),
            simulated_time: engine.now(),
            wall_time_s,
            counters: engine.counters,
            ledger: engine.ledger,
            max_overlap_d: engine.max_overlap / d,
            stop,
            collapse: engine.collapse.clone(),
            final_state: engine.state_at(engine.now()),
        }
    }
}
