//! The checks against hand-made scenes: each range, name and placement problem is found and named.

use super::*;
use crate::scene::load::PAPER_SCENE;
use crate::scene::model::DiskStart;
use crate::scene::source::ron_options;

fn paper() -> Scene {
    ron_options().from_str(PAPER_SCENE).unwrap()
}

fn first(scene: &Scene) -> Option<Issue> {
    validate(scene).into_iter().next()
}

#[test]
fn paper_scene_is_valid() {
    assert_eq!(validate(&paper()), vec![]);
}

#[test]
fn ranges() {
    let mut s = paper();
    s.drive = Drive::Sine { frequency_hz: 20.0, gamma: -1.0 };
    assert_eq!(first(&s).unwrap().path, "drive.gamma");
    let mut s = paper();
    s.restitution = Restitution::Constant(1.5);
    assert_eq!(first(&s).unwrap().path, "restitution");
    // The paper's law may not turn negative below its cutoff: 1 − 30 · 0.0542^0.75 < 0.
    let mut s = paper();
    s.restitution = Restitution::Paper { b: 30.0, alpha: 0.75, e: 0.75, v0_m_s: None };
    let issue = first(&s).unwrap();
    assert_eq!(issue.path, "restitution.b");
    assert!(issue.message.contains("< 0 just below v0 = 0.0542"), "{}", issue.message);
    // With a lower cutoff the same B stays positive (1 − 30 · 0.005^0.75 = 0.66).
    s.restitution = Restitution::Paper { b: 30.0, alpha: 0.75, e: 0.75, v0_m_s: Some(0.005) };
    assert_eq!(validate(&s), vec![]);
    s.restitution = Restitution::Paper { b: 2.2, alpha: 0.75, e: 0.75, v0_m_s: Some(-1.0) };
    assert_eq!(first(&s).unwrap().path, "restitution.v0_m_s");
    let mut s = paper();
    s.rotation = Rotation::Rough { delta: 1.0, walls: Default::default() };
    assert_eq!(first(&s).unwrap().path, "rotation.delta");
    let mut s = paper();
    s.disks.diameter_m = f64::NAN;
    assert_eq!(first(&s).unwrap().path, "disks.diameter_m");
    let mut s = paper();
    s.sampling.frames_per_period = 0;
    assert_eq!(first(&s).unwrap().path, "sampling.frames_per_period");
    let mut s = paper();
    s.statistics.correlation_bin_d = 0.0;
    assert_eq!(first(&s).unwrap().path, "statistics.correlation_bin_d");
    s.statistics.correlation_bin_d = 200.5;
    assert!(first(&s).unwrap().message.contains("at most the width"));
    s.statistics.correlation_bin_d = 200.0;
    assert_eq!(first(&s), None);
    s.statistics.close_packing_fraction = 0.95;
    assert_eq!(first(&s).unwrap().path, "statistics.close_packing_fraction");
    s.statistics.close_packing_fraction = f64::NAN;
    assert_eq!(first(&s).unwrap().path, "statistics.close_packing_fraction");
    let mut s = paper();
    s.statistics.onset_threshold_d = 0.0;
    assert_eq!(first(&s).unwrap().path, "statistics.onset_threshold_d");
    s.statistics.onset_threshold_d = f64::INFINITY;
    assert_eq!(first(&s).unwrap().path, "statistics.onset_threshold_d");
    let mut s = paper();
    s.statistics.cell_width_d = 0.0;
    assert_eq!(first(&s).unwrap().path, "statistics.cell_width_d");
    s.statistics.cell_width_d = 200.0;
    assert_eq!(first(&s), None, "one column");
    s.statistics.cell_width_d = 400.0;
    assert_eq!(first(&s).unwrap().path, "statistics.cell_width_d", "more than the container");
    s.statistics.cell_width_d = 200.0;
    s.statistics.cell_height_d = f64::NAN;
    assert_eq!(first(&s).unwrap().path, "statistics.cell_height_d");
    s.statistics.cell_height_d = 0.5;
    s.statistics.mach_min_count = -1.0;
    assert_eq!(first(&s).unwrap().path, "statistics.mach_min_count");
    s.statistics.mach_min_count = 0.5;
    assert_eq!(first(&s), None);
}

#[test]
fn placements() {
    let mut s = paper();
    s.disks.count = 20_000;
    let issue = first(&s).unwrap();
    assert_eq!(issue.path, "disks.placement");
    assert!(issue.message.contains("0.5"), "{}", issue.message);
    s.container.width_d = 3.0;
    s.container.height_d = 3.0;
    s.disks.count = 5; // area fraction 0.44, but random addition jams in so small a box
    assert!(first(&s).unwrap().message.contains("placed only"));
    s.container.width_d = 200.0;
    s.container.height_d = 100.0;
    s.disks.count = 20_000;
    s.disks.placement = Placement::Hexagonal(0.8);
    assert_eq!(first(&s), None);
    s.disks.placement = Placement::Hexagonal(0.95);
    assert_eq!(first(&s).unwrap().path, "disks.placement");
    s.disks.placement = Placement::Hexagonal(0.2);
    assert!(first(&s).unwrap().message.contains("holds only"));

    let disk = |x_d, z_d| DiskStart { x_d, z_d, vx_m_s: 0.0, vz_m_s: 0.0, spin_rad_s: 0.0 };
    s.disks.placement = Placement::List(vec![disk(1.0, 1.0), disk(2.0, 1.0), disk(2.5, 1.5)]);
    assert_eq!(first(&s).unwrap().path, "disks.placement[2]");
    s.disks.placement = Placement::List(vec![disk(1.0, 1.0), disk(0.4, 1.0)]);
    assert_eq!(first(&s).unwrap().path, "disks.placement[1].x_d");
    s.disks.placement = Placement::List(vec![disk(1.0, 99.6)]);
    assert_eq!(first(&s).unwrap().path, "disks.placement[0].z_d");
    s.disks.placement = Placement::List(vec![disk(0.5, 0.5), disk(1.5, 0.5)]);
    assert_eq!(first(&s), None);
}
