//! The run plan: what a run of either scheme is made of, built once from a validated scene —
//! the world (container, drive amplitude, disks' properties, gravity, frame schedule) and the
//! disks at t = 0 — so that the event engine and the time-driven scheme start from one
//! description instead of each assembling its own.

use crate::math::Real;
use crate::physics::boundary::{Periodic, structure_of};
use crate::physics::effects::{Schedule, disk_properties};
use crate::physics::energy::DiskProperties;
use crate::predict::profile::SquareWave;
use crate::scene::Derived;
use crate::scene::initial::{InitialDisk, initial_disks};
use crate::scene::model::Scene;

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

/// A run's plan: its world and its disks at t = 0.
#[derive(Debug, Clone)]
pub struct RunPlan {
    /// The world the run simulates.
    pub world: World,
    /// Every disk's position, velocity and spin at t = 0 (deterministic for the scene's seed).
    pub initial: Vec<InitialDisk>,
}

impl RunPlan {
    /// The plan of a validated scene.
    pub fn of(scene: &Scene) -> RunPlan {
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
        RunPlan { world, initial: initial_disks(scene) }
    }
}
