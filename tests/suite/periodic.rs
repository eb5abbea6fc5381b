//! Periodic boundaries: a collision across the periodic face happens at the closed-form time;
//! a fully periodic elastic gas conserves energy and momentum exactly (no walls to absorb
//! momentum); the paper's scene with periodic sides runs with no side-wall collisions.

use vibrobed::event::{Options, simulate};
use vibrobed::observer::{CollisionEvent, CollisionKind, Observer};
use vibrobed::scene::load::load_scene;

#[derive(Default)]
struct Log(Vec<CollisionEvent>);

impl Observer for Log {
    fn collision(&mut self, event: &CollisionEvent) {
        self.0.push(*event);
    }
}

fn periodic_box(extra: &[&str]) -> vibrobed::scene::Scene {
    let mut sets: Vec<String> = [
        "container.sides=Periodic",
        "bottom=Periodic",
        "gravity_m_s2=0",
        "drive=Fixed(period_s: 0.01)",
        "rotation=Off",
        "restitution=Constant(1.0)",
        "run.transient_cycles=0",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    sets.extend(extra.iter().map(|s| s.to_string()));
    load_scene(None, &sets).expect("valid scene")
}

/// Two disks 1 d from the left and right faces approach each other through the periodic face:
/// their centres are 2 d apart across it, so they touch after (2 d − d) / (2 v).
#[test]
fn disks_collide_across_the_periodic_face_at_the_closed_form_time() {
    let scene = periodic_box(&[
        "container.width_d=10",
        "container.height_d=10",
        "disks.placement=List([(x_d: 1.0, z_d: 5.0, vx_m_s: -0.1), (x_d: 9.0, z_d: 5.0, vx_m_s: 0.1)])",
        "run.cycles=1",
    ]);
    let mut log = Log::default();
    let report = simulate(&scene, &Options::default(), &mut log);
    let d = 3.0e-4;
    let first = log.0.first().expect("a collision");
    assert!(matches!(first.kind, CollisionKind::Pair(_, _)), "{:?}", first.kind);
    // Centres 2 d apart through the face; contact at distance d; closing speed 0.2 m/s.
    let expected = d / 0.2;
    assert!((first.time - expected).abs() <= 1e-15, "{} vs {expected}", first.time);
    assert_eq!(report.scheme.counters.side_wall + report.scheme.counters.plate + report.scheme.counters.lid, 0);
    assert!(report.max_overlap_d <= 1e-12);
}

#[test]
fn fully_periodic_elastic_gas_conserves_energy_and_momentum() {
    let scene = periodic_box(&[
        "container.width_d=40",
        "container.height_d=40",
        "disks.count=500",
        "disks.velocities=RandomDirection(0.5)",
        "run.cycles=1000000",
        "run.max_events=500000",
    ]);
    let initial = vibrobed::scene::initial::initial_disks(&scene);
    let momentum = |velocities: &mut dyn Iterator<Item = vibrobed::math::Vec2>| {
        velocities.fold(vibrobed::math::Vec2::zeros(), |sum, v| sum + v)
    };
    let before = momentum(&mut initial.iter().map(|disk| disk.velocity));
    let report = simulate(&scene, &Options::default(), &mut vibrobed::observer::Silent);
    let after = momentum(&mut report.final_state.iter().map(|state| state.1));
    assert_eq!(report.scheme.counters.total, 500_000);
    assert_eq!(report.scheme.counters.side_wall + report.scheme.counters.plate + report.scheme.counters.lid, 0);
    assert!(report.scheme.counters.disk_disk > 100_000);
    assert!((after - before).norm() <= 1e-12 * 0.5 * 500.0, "momentum {before:?} → {after:?}");
    assert!(report.ledger.ledger_error_rel <= 1e-12, "{:?}", report.ledger);
    assert!(report.max_overlap_d <= 1e-12, "{}", report.max_overlap_d);
    // Every disk is still inside the box.
    let (w, h) = (40.0 * 3.0e-4, 40.0 * 3.0e-4);
    for (position, _, _) in &report.final_state {
        assert!((-1e-12..w + 1e-12).contains(&position.x) && (-1e-12..h + 1e-12).contains(&position.y));
    }
}

#[test]
fn paper_scene_with_periodic_sides_has_no_side_walls() {
    let sets = ["container.sides=Periodic", "disks.count=500", "run.transient_cycles=0", "run.cycles=2"];
    let scene = load_scene(None, &sets.map(String::from)).expect("valid scene");
    let report = simulate(&scene, &Options::default(), &mut vibrobed::observer::Silent);
    assert_eq!(report.scheme.stop.describe(), "completed");
    assert_eq!(report.scheme.counters.side_wall, 0);
    assert!(report.scheme.counters.plate > 500);
    assert!(report.max_overlap_d <= 1e-10, "{}", report.max_overlap_d);
    assert!(report.ledger.ledger_error_rel <= 1e-10, "{:?}", report.ledger);
}
