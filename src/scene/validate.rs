//! Semantic checks of a parsed scene: ranges of every number and whether the disks fit.
//!
//! Each problem is an [`Issue`] naming the field by its dotted path (variants stepped through,
//! as in `--set`); `load` turns the first one into a positioned [`super::SceneError`].

use super::model::{
    Bottom, CollapseResponse, Drive, InitialVelocities, Placement, Restitution, Rotation, Scene, Sides,
};
use crate::initial::{CLOSE_PACKING, RANDOM_MAX_AREA_FRACTION, blocked_by, hexagonal_sites, profile_d, random_sites};
use rand::SeedableRng;
use std::f64::consts::PI;

/// One thing wrong with a scene.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Issue {
    /// Dotted path of the offending field, e.g. `disks.placement[3].x_d`.
    pub path: String,
    /// Other fields that take part (e.g. `disks.count` for a placement that does not fit), so
    /// that an error caused by a `--set` of one of them is reported at that `--set`.
    pub related: Vec<String>,
    /// What is wrong, with the allowed range.
    pub message: String,
}

/// All issues of `scene`, in field order; empty when the scene can be run.
pub fn validate(scene: &Scene) -> Vec<Issue> {
    let mut v = Checker { issues: Vec::new() };
    if scene.name.trim().is_empty() {
        v.issue("name", "must not be empty");
    }
    let disks = &scene.disks;
    if !matches!(disks.placement, Placement::List(_)) && disks.count < 1 {
        v.issue("disks.count", "must be at least 1");
    }
    let diameter_ok = v.positive("disks.diameter_m", disks.diameter_m);
    v.positive("disks.mass_kg", disks.mass_kg);
    if let InitialVelocities::RandomDirection(speed) = disks.velocities {
        v.at_least("disks.velocities", speed, 0.0);
    }
    v.positive("collapse.rapid_s", scene.collapse.rapid_s);
    v.at_least("resting.speed_m_s", scene.resting.speed_m_s, 0.0);
    if scene.collapse.max_rapid < 2 {
        v.issue("collapse.max_rapid", "must be at least 2");
    }
    if let CollapseResponse::Tc { contact_s } = scene.collapse.response {
        v.at_least("collapse.response.contact_s", contact_s, 0.0);
    }
    let c = &scene.container;
    let width_ok = v.at_least("container.width_d", c.width_d, 1.0);
    let height_ok = v.at_least("container.height_d", c.height_d, 1.0);
    // Periodic axes need three cells of at least one diameter, so that images never repeat.
    if c.sides == Sides::Periodic && c.width_d < 3.001 {
        v.issue("container.width_d", "must be at least 3.001 with periodic sides");
    }
    if scene.bottom == Bottom::Periodic {
        if c.height_d < 3.001 {
            v.issue("container.height_d", "must be at least 3.001 with a periodic bottom");
        }
        if scene.gravity_m_s2 != 0.0 {
            v.issue("gravity_m_s2", "must be 0 with a periodic bottom (nothing would hold the disks)");
        }
        if !matches!(scene.drive, Drive::Fixed { .. }) {
            v.issue("drive", "must be Fixed with a periodic bottom (there is no plate to drive)");
        }
    }
    let mut bottom_ok = true;
    if let Bottom::Structured { period_d, bump_d, gap_d, height_d, offset_d } = scene.bottom {
        let widths_ok = v.positive("bottom.period_d", period_d)
            & v.positive("bottom.bump_d", bump_d)
            & v.at_least("bottom.gap_d", gap_d, 1.0);
        if widths_ok && (period_d - bump_d - gap_d).abs() > 1e-9 * period_d {
            v.related(
                "bottom.period_d",
                &["bottom.bump_d", "bottom.gap_d"],
                format!("must equal bump_d + gap_d = {}, not {period_d}", bump_d + gap_d),
            );
            bottom_ok = false;
        }
        let height_fits = v.at_least("bottom.height_d", height_d, 0.5);
        if height_fits && height_ok && height_d > c.height_d - 1.0 {
            v.related(
                "bottom.height_d",
                &["container.height_d"],
                format!(
                    "must leave room for a disk above the bumps: at most container.height_d − 1 = {}, not {height_d}",
                    c.height_d - 1.0
                ),
            );
            bottom_ok = false;
        }
        let offset_ok = v.finite("bottom.offset_d", offset_d);
        if c.sides == Sides::Periodic {
            v.issue("container.sides", "must be Walls with a structured bottom");
        }
        bottom_ok &= widths_ok && height_fits && offset_ok;
    }
    v.at_least("gravity_m_s2", scene.gravity_m_s2, 0.0);
    match scene.drive {
        Drive::Sine { frequency_hz, gamma } => {
            v.positive("drive.frequency_hz", frequency_hz);
            v.at_least("drive.gamma", gamma, 0.0);
        }
        Drive::Fixed { period_s } => {
            v.positive("drive.period_s", period_s);
        }
    }
    match scene.restitution {
        Restitution::Paper { b, alpha, e } => {
            v.at_least("restitution.b", b, 0.0);
            v.positive("restitution.alpha", alpha);
            v.unit_interval("restitution.e", e);
        }
        Restitution::Constant(e) => {
            v.unit_interval("restitution", e);
        }
    }
    if let Rotation::Rough { delta, .. } = scene.rotation
        && !(delta > 0.0 && delta < 1.0)
    {
        v.issue("rotation.delta", &format!("must lie in (0, 1) (0.28 in the paper), not {delta}"));
    }
    v.at_least("run.transient_cycles", scene.run.transient_cycles, 0.0);
    v.at_least("run.cycles", scene.run.cycles, 0.0);
    if scene.sampling.frames_per_period < 1 {
        v.issue("sampling.frames_per_period", "must be at least 1");
    }
    if scene.sampling.period_cycles < 1 {
        v.issue("sampling.period_cycles", "must be at least 1");
    }
    let stats = &scene.statistics;
    if v.positive("statistics.correlation_bin_d", stats.correlation_bin_d)
        && width_ok
        && stats.correlation_bin_d > c.width_d
    {
        v.related(
            "statistics.correlation_bin_d",
            &["container.width_d"],
            format!("must be at most the width ({} d), not {}", c.width_d, stats.correlation_bin_d),
        );
    }
    let packing = stats.close_packing_fraction;
    if v.finite("statistics.close_packing_fraction", packing) && !(packing > 0.0 && packing <= CLOSE_PACKING) {
        v.issue(
            "statistics.close_packing_fraction",
            &format!("must lie in (0, {CLOSE_PACKING}] (0.82, random close packing, by default), not {packing}"),
        );
    }
    v.positive("statistics.onset_threshold_d", stats.onset_threshold_d);
    // A cell wider or higher than the container is one partial column or layer: allowed.
    v.positive("statistics.cell_width_d", stats.cell_width_d);
    v.positive("statistics.cell_height_d", stats.cell_height_d);
    v.at_least("statistics.mach_min_count", stats.mach_min_count, 0.0);
    if diameter_ok && width_ok && height_ok && bottom_ok {
        v.placement(scene);
    }
    v.issues
}

struct Checker {
    issues: Vec<Issue>,
}

const GEOMETRY: [&str; 3] = ["disks.count", "container.width_d", "container.height_d"];

impl Checker {
    fn issue(&mut self, path: &str, message: &str) {
        self.issues.push(Issue { path: path.into(), related: Vec::new(), message: message.into() });
    }

    fn related(&mut self, path: &str, related: &[&str], message: String) {
        self.issues.push(Issue {
            path: path.into(),
            related: related.iter().map(|s| s.to_string()).collect(),
            message,
        });
    }

    fn finite(&mut self, path: &str, x: f64) -> bool {
        if !x.is_finite() {
            self.issue(path, &format!("must be a finite number, not {x}"));
        }
        x.is_finite()
    }

    fn positive(&mut self, path: &str, x: f64) -> bool {
        let ok = self.finite(path, x) && x > 0.0;
        if x.is_finite() && !ok {
            self.issue(path, &format!("must be > 0, not {x}"));
        }
        ok
    }

    fn at_least(&mut self, path: &str, x: f64, min: f64) -> bool {
        let ok = self.finite(path, x) && x >= min;
        if x.is_finite() && !ok {
            self.issue(path, &format!("must be >= {min}, not {x}"));
        }
        ok
    }

    fn unit_interval(&mut self, path: &str, x: f64) -> bool {
        let ok = self.finite(path, x) && (0.0..=1.0).contains(&x);
        if x.is_finite() && !ok {
            self.issue(path, &format!("a restitution coefficient must lie in [0, 1], not {x}"));
        }
        ok
    }

    fn placement(&mut self, scene: &Scene) {
        let (w, h) = (scene.container.width_d, scene.container.height_d);
        let n = scene.disks.count;
        let profile = profile_d(scene);
        let blocked = blocked_by(&profile);
        // The bumps of a structured bottom take part of the box.
        let solid: f64 = profile.as_ref().map_or(0.0, |p| p.stretches.iter().map(|s| (s.1 - s.0) * s.2).sum());
        match &scene.disks.placement {
            Placement::Random => {
                let fraction = n as f64 * PI / 4.0 / (w * h - solid);
                if fraction > RANDOM_MAX_AREA_FRACTION {
                    self.related(
                        "disks.placement",
                        &GEOMETRY,
                        format!(
                            "Random placement of {n} disks in {w} d × {h} d needs area fraction \
                             {fraction:.4}, above the limit {RANDOM_MAX_AREA_FRACTION} of random \
                             sequential addition; use fewer disks, a larger container or Hexagonal(φ)"
                        ),
                    );
                    return;
                }
                // The limit is not enough in thin containers: run the placement itself.
                let mut rng = rand_pcg::Pcg64::seed_from_u64(scene.seed);
                if let Err(placed) = random_sites(w, h, n, &blocked, &mut rng) {
                    self.related(
                        "disks.placement",
                        &GEOMETRY,
                        format!(
                            "random sequential addition placed only {placed} of {n} disks in \
                             {w} d × {h} d (area fraction {fraction:.4}); use fewer disks, a \
                             wider container or Hexagonal(φ)"
                        ),
                    );
                }
            }
            Placement::Hexagonal(phi) => {
                let phi = *phi;
                if !(phi > 0.0 && phi <= CLOSE_PACKING) {
                    self.issue(
                        "disks.placement",
                        &format!("Hexagonal(φ) needs 0 < φ <= {CLOSE_PACKING} (close packing), not {phi}"),
                    );
                    return;
                }
                let fits = hexagonal_sites(w, h, phi, n, &blocked).len();
                if fits < n {
                    self.related(
                        "disks.placement",
                        &GEOMETRY,
                        format!(
                            "a hexagonal lattice at area fraction {phi} holds only {fits} disks in \
                             {w} d × {h} d, not {n}; raise φ, enlarge the container or use fewer disks"
                        ),
                    );
                }
            }
            Placement::List(list) => {
                if list.is_empty() {
                    self.issue("disks.placement", "List([..]) must give at least one disk");
                    return;
                }
                let mut inside = Vec::with_capacity(list.len());
                for (i, s) in list.iter().enumerate() {
                    let at = |f: &str| format!("disks.placement[{i}].{f}");
                    let mut ok = true;
                    for (f, x) in [("vx_m_s", s.vx_m_s), ("vz_m_s", s.vz_m_s), ("spin_rad_s", s.spin_rad_s)] {
                        self.finite(&at(f), x);
                    }
                    for (f, x, top, what) in
                        [("x_d", s.x_d, w, "the side walls"), ("z_d", s.z_d, h, "the floor and the lid")]
                    {
                        if !self.finite(&at(f), x) {
                            ok = false;
                        } else if !(0.5..=top - 0.5).contains(&x) {
                            self.related(
                                &at(f),
                                &["container.width_d", "container.height_d"],
                                format!(
                                    "disk {i} at {f} = {x} is outside the container: its centre must be \
                                     at least r = 0.5 d from {what}, i.e. in [0.5, {}]",
                                    top - 0.5
                                ),
                            );
                            ok = false;
                        }
                    }
                    if ok && blocked(s.x_d, s.z_d) {
                        self.related(
                            &at("z_d"),
                            &["bottom", "container.width_d"],
                            format!("disk {i} at ({}, {}) d overlaps the structured bottom", s.x_d, s.z_d),
                        );
                        ok = false;
                    }
                    inside.push(ok);
                }
                for j in 1..list.len() {
                    for i in 0..j {
                        if !(inside[i] && inside[j]) {
                            continue;
                        }
                        let (a, b) = (&list[i], &list[j]);
                        let distance = ((a.x_d - b.x_d).powi(2) + (a.z_d - b.z_d).powi(2)).sqrt();
                        if distance < 1.0 - 1e-12 {
                            self.related(
                                &format!("disks.placement[{j}]"),
                                &[&format!("disks.placement[{i}]")],
                                format!(
                                    "disk {j} overlaps disk {i}: their centres are {distance:.6} d apart, \
                                     less than one diameter"
                                ),
                            );
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::load::{PAPER_SCENE, ron_options};
    use crate::scene::model::DiskStart;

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
        s.statistics.cell_width_d = 400.0;
        assert_eq!(first(&s), None, "one partial column");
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
}
