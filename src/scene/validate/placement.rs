//! Stage 3 of the checks: whether the disks fit — the placement itself is run (and kept, so
//! that a run does not place its disks again), List disks must lie inside the box and apart,
//! lattices must fit their rows.

use super::Checker;
use crate::scene::initial::{InitialDisk, RANDOM_MAX_AREA_FRACTION, Unplaced, blocked_by, place, profile_d};
use crate::scene::model::{DiskStart, Placement, Scene};
use std::collections::HashMap;
use std::f64::consts::PI;

/// The fields that decide whether the disks fit, named with every placement issue.
const GEOMETRY: [&str; 3] = ["disks.count", "container.width_d", "container.height_d"];

impl Checker {
    /// The disks at t = 0, or None with the issues that keep them from fitting.
    pub(super) fn placement(&mut self, scene: &Scene) -> Option<Vec<InitialDisk>> {
        let (w, h) = (scene.container.width_d, scene.container.height_d);
        let n = scene.disks.count;
        let profile = profile_d(scene);
        let blocked = blocked_by(&profile);
        // The bumps of a structured bottom take part of the box.
        let solid: f64 = profile.as_ref().map_or(0.0, |p| p.stretches.iter().map(|s| (s.1 - s.0) * s.2).sum());
        match &scene.disks.placement {
            Placement::Random => {
                let fraction = n as f64 * PI / 4.0 / (w * h - solid);
                if fraction.is_nan() || fraction > RANDOM_MAX_AREA_FRACTION {
                    self.related(
                        "disks.placement",
                        &GEOMETRY,
                        format!(
                            "Random placement of {n} disks in {w} d × {h} d needs area fraction \
                             {fraction:.4}, above the limit {RANDOM_MAX_AREA_FRACTION} of random \
                             sequential addition; use fewer disks, a larger container or Hexagonal(φ)"
                        ),
                    );
                    return None;
                }
                // The limit is not enough in thin containers: the placement itself decides.
                self.placed(scene, |placed| {
                    format!(
                        "random sequential addition placed only {placed} of {n} disks in \
                         {w} d × {h} d (area fraction {fraction:.4}); use fewer disks, a \
                         wider container or Hexagonal(φ)"
                    )
                })
            }
            Placement::Hexagonal(phi) => self.placed(scene, |fits| {
                format!(
                    "a hexagonal lattice at area fraction {phi} holds only {fits} disks in \
                     {w} d × {h} d, not {n}; raise φ, enlarge the container or use fewer disks"
                )
            }),
            Placement::List(list) => {
                let issues = self.issues.len();
                self.list(list, w, h, &blocked);
                if self.issues.len() > issues { None } else { self.placed(scene, |_| unreachable!()) }
            }
        }
    }

    /// Places the disks; if they do not all fit, the issue `message(how many did)`.
    fn placed(&mut self, scene: &Scene, message: impl Fn(usize) -> String) -> Option<Vec<InitialDisk>> {
        match place(scene) {
            Ok(disks) => Some(disks),
            Err(Unplaced::Random(count) | Unplaced::Hexagonal(count)) => {
                self.related("disks.placement", &GEOMETRY, message(count));
                None
            }
        }
    }

    fn list(&mut self, list: &[DiskStart], w: f64, h: f64, blocked: &dyn Fn(f64, f64) -> bool) {
        if list.is_empty() {
            self.issue("disks.placement", "List([..]) must give at least one disk");
            return;
        }
        let mut inside = Vec::with_capacity(list.len());
        for (i, s) in list.iter().enumerate() {
            let at = |f: &str| format!("disks.placement[{i}].{f}");
            let mut ok = true;
            for (f, x, top, what) in [("x_d", s.x_d, w, "the side walls"), ("z_d", s.z_d, h, "the floor and the lid")] {
                if !(0.5..=top - 0.5).contains(&x) {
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
        // Overlaps: disks binned into cells of 1 d, each compared with the disks of its own and
        // the neighbouring cells that came before it in the list (O(N) for disks that do not
        // overlap: a cell holds at most four centres 1 d apart, so the scan stops early).
        let mut cells: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
        let cell = |x: f64, z: f64| (x.floor() as i64, z.floor() as i64);
        for (j, b) in list.iter().enumerate() {
            if !inside[j] {
                continue;
            }
            let (cx, cz) = cell(b.x_d, b.z_d);
            let mut first: Option<(usize, f64)> = None;
            for dz in -1..=1 {
                for dx in -1..=1 {
                    for &i in cells.get(&(cx + dx, cz + dz)).map_or(&[][..], Vec::as_slice) {
                        let a = &list[i];
                        let distance = ((a.x_d - b.x_d).powi(2) + (a.z_d - b.z_d).powi(2)).sqrt();
                        if distance < 1.0 - 1e-12 && first.is_none_or(|(k, _)| i < k) {
                            first = Some((i, distance));
                        }
                    }
                }
            }
            if let Some((i, distance)) = first {
                self.related(
                    &format!("disks.placement[{j}]"),
                    &[&format!("disks.placement[{i}]")],
                    format!(
                        "disk {j} overlaps disk {i}: their centres are {distance:.6} d apart, \
                         less than one diameter"
                    ),
                );
                // One report per disk; an overlapping disk is not binned, so that a pile of
                // disks at one spot stays linear too.
                continue;
            }
            cells.entry((cx, cz)).or_default().push(j);
        }
    }
}
