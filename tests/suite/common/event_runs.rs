//! Running a small scene with the event engine under an event budget, logging its collisions
//! and disk 0 at every frame, and the bounds every hard case must meet.

use vibrobed::event::engine::Stop;
use vibrobed::event::{Options, Report, simulate};
use vibrobed::math::{Real, Vec2};
use vibrobed::observer::{CollisionEvent, CollisionKind, Frame, Observer};
use vibrobed::scene::load::{BUILTIN_ORIGIN, PAPER_SCENE, load_scene_str};
use vibrobed::scene::model::{DiskStart, Scene};
use vibrobed::scene::validate::validate;

/// Deepest overlap a case may show, in diameters.
pub const MAX_OVERLAP_D: Real = 1e-10;
/// Largest relative closing error of the energy ledger.
pub const MAX_LEDGER_ERROR: Real = 1e-10;

/// A disk at (x_d, z_d) with velocity (vx, vz) in m/s and no spin.
pub fn disk(x_d: f64, z_d: f64, vx_m_s: f64, vz_m_s: f64) -> DiskStart {
    DiskStart { x_d, z_d, vx_m_s, vz_m_s, spin_rad_s: 0.0 }
}

/// The paper's scene (built in) with `--set` overrides.
pub fn paper(overrides: &[&str]) -> Scene {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    load_scene_str(BUILTIN_ORIGIN, PAPER_SCENE, &overrides).expect("valid overrides")
}

/// A scene file of the repository (path relative to its root) with `--set` overrides.
pub fn scene_file(path: &str, overrides: &[&str]) -> Scene {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    vibrobed::scene::load_scene(Some(&path), &overrides).expect("valid overrides")
}

/// Every collision and, for each frame, the time, disk 0's centre and the plate's height.
#[derive(Default)]
pub struct Log {
    pub collisions: Vec<CollisionEvent>,
    pub frames: Vec<(Real, Vec2, Real)>,
}

impl Log {
    /// Disk–disk collisions logged.
    pub fn pairs(&self) -> usize {
        self.collisions.iter().filter(|c| matches!(c.kind, CollisionKind::Pair(..))).count()
    }
}

impl Observer for Log {
    fn collision(&mut self, event: &CollisionEvent) {
        self.collisions.push(*event);
    }
    fn frame(&mut self, frame: &Frame<'_>) {
        self.frames.push((frame.time, frame.positions[0], frame.plate_height));
    }
}

/// Runs a validated `scene` with an event budget of `budget`, printing what happened.
pub fn run(mut scene: Scene, budget: u64) -> (Report, Log) {
    assert_eq!(validate(&scene), vec![], "the test scene must be valid");
    scene.run.max_events = Some(budget);
    let mut log = Log::default();
    let report = simulate(&scene, &Options::default(), &mut log);
    let c = &report.scheme.counters;
    eprintln!(
        "{}: {} events ({} collisions) to t = {:.6e} s in {:.2} s, stop: {}, overlap {:.2e} d, ledger {:.2e}, \
         episodes {}, TC collisions {}\n  {:?}",
        scene.name,
        c.total,
        c.collisions(),
        report.simulated_time,
        report.wall_time_s,
        report.scheme.stop.describe(),
        report.max_overlap_d,
        report.ledger.ledger_error_rel,
        report.scheme.collapse.episodes,
        report.scheme.collapse.tc_collisions,
        c
    );
    (report, log)
}

/// The bounds every case must meet, whatever its stop: the budget was not reached, no overlap
/// deeper than 1e-10 d, the ledger closed to `ledger_bound`.
pub fn assert_sound(report: &Report, budget: u64, ledger_bound: Real) {
    assert!(
        report.scheme.counters.total < budget && !matches!(report.scheme.stop, Stop::EventBudget(_)),
        "event budget {budget} reached: {}",
        report.scheme.stop.describe()
    );
    assert!(report.max_overlap_d <= MAX_OVERLAP_D, "overlap {:e} d", report.max_overlap_d);
    assert!(report.ledger.ledger_error_rel <= ledger_bound, "ledger error {:e}", report.ledger.ledger_error_rel);
}

/// `assert_sound` with the default ledger bound, and the run completed.
pub fn assert_completed(report: &Report, budget: u64) {
    assert_sound(report, budget, MAX_LEDGER_ERROR);
    assert_eq!(report.scheme.stop, Stop::Completed, "{}", report.scheme.stop.describe());
}
