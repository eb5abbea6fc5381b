//! The run plan: what a run of either scheme is made of, built once from a validated scene —
//! the world (container, drive amplitude, disks' properties, gravity, frame schedule), the
//! disks at t = 0 (as validation placed them) and the statistics' configuration — so that the
//! event engine, the time-driven scheme and the statistics start from one description instead
//! of each assembling its own.

use crate::math::Real;
use crate::physics::boundary::{Periodic, structure_of};
use crate::physics::effects::{Schedule, disk_properties};
use crate::physics::energy::DiskProperties;
use crate::predict::profile::SquareWave;
use crate::scene::Derived;
use crate::scene::initial::{InitialDisk, initial_disks};
use crate::scene::model::{Bottom, Restitution, Scene};
use crate::stats::StatsConfig;
use crate::stats::grid::CellSize;

/// The container, its disks' properties, gravity and the frame schedule, all SI: the world
/// both schemes simulate.
#[derive(Debug, Clone, Copy)]
pub struct World {
    /// Disk properties.
    pub disk: DiskProperties,
    /// Gravity g ≥ 0 (m/s²), pointing down.
    pub gravity: Real,
    /// Inner width of the container.
    pub width: Real,
    /// Inner height of the container (bottom to lid).
    pub height: Real,
    /// Largest excursion of the container from its mean position (the drive's amplitude A,
    /// 0 for a fixed container).
    pub amplitude: Real,
    /// Whether x (no side walls) and z (no bottom, no lid, no gravity) are periodic.
    pub periodic: Periodic,
    /// The structured bottom, in m (None: a flat bottom).
    pub structure: Option<SquareWave>,
    /// The end time and the exact frame times.
    pub schedule: Schedule,
}

/// A run's plan: its world, its disks at t = 0 and what its statistics measure.
#[derive(Debug, Clone)]
pub struct RunPlan {
    /// The world the run simulates.
    pub world: World,
    /// Every disk's position, velocity and spin at t = 0 (deterministic for the scene's seed).
    pub initial: Vec<InitialDisk>,
    /// The statistics' cells, phases and options.
    pub statistics: StatsConfig,
}

impl RunPlan {
    /// The plan of a validated scene, placing its disks (a loaded scene has them placed
    /// already: use [`RunPlan::new`]).
    pub fn of(scene: &Scene) -> RunPlan {
        RunPlan::new(scene, initial_disks(scene))
    }

    /// The plan of a validated scene whose disks at t = 0 are `initial` (as validation placed
    /// them, [`crate::scene::validate::Valid`]).
    pub fn new(scene: &Scene, initial: Vec<InitialDisk>) -> RunPlan {
        let d = scene.disks.diameter_m;
        let world = World {
            disk: disk_properties(scene),
            gravity: scene.gravity_m_s2,
            width: scene.container.width_d * d,
            height: scene.container.height_d * d,
            amplitude: Derived::of(scene).amplitude_m,
            periodic: Periodic::of(scene),
            structure: structure_of(scene),
            schedule: Schedule::of(scene),
        };
        RunPlan { world, initial, statistics: statistics_of(scene) }
    }
}

/// The statistics' configuration a validated scene asks for.
pub fn statistics_of(scene: &Scene) -> StatsConfig {
    let sampling = &scene.sampling;
    StatsConfig {
        diameter_m: scene.disks.diameter_m,
        width_d: scene.container.width_d,
        height_d: scene.container.height_d,
        frames_per_period: sampling.frames_per_period as usize,
        period_cycles: sampling.period_cycles,
        frame_spacing_s: Derived::of(scene).frame_spacing_s,
        restitution: match scene.restitution {
            Restitution::Paper { e, .. } => e,
            Restitution::Constant(e) => e,
        },
        close_packing_fraction: scene.statistics.close_packing_fraction,
        correlation_bin_d: scene.statistics.correlation_bin_d,
        temperature: scene.statistics.temperature,
        onset_threshold_d: scene.statistics.onset_threshold_d,
        cell: CellSize { width_d: scene.statistics.cell_width_d, height_d: scene.statistics.cell_height_d },
        mach_min_count: scene.statistics.mach_min_count,
        correlation_above_d: match scene.bottom {
            Bottom::Structured { height_d, .. } => Some(height_d + 0.5),
            Bottom::Flat | Bottom::Periodic => None,
        },
    }
}
