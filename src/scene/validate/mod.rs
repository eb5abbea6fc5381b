//! Semantic checks of a parsed scene: the range of every number, the name, and whether the
//! disks fit.
//!
//! Each problem is an [`Issue`] naming the field by its dotted path (variants stepped through,
//! as in `--set`); `load` turns the first one into a positioned [`super::SceneError`].
//!
//! Checks come in three stages, run in this order by [`validate_with`] (and by `load`):
//! 1. [`ranges`]: every number finite and inside its documented range (the table in
//!    `docs/ranges.md`; the bounds are the constants below), the name a plain label, the
//!    structured bottom consistent. Nothing is allocated that depends on the scene's numbers.
//! 2. the resource budget ([`super::budget`]): the bytes a run would allocate and write,
//!    estimated from the numbers alone, against a limit.
//! 3. the placement (`placement.rs`): whether the disks fit — the placement itself is run (its
//!    grid is part of the estimate) and its disks kept in [`Valid`] — and List disks inside the
//!    box and apart.
//!
//! A later stage runs only on a scene that passed the earlier ones, so the placement code never
//! sees a scene whose estimate is over the limit.

mod placement;

use super::budget::{self, Estimate, Limits};
use super::model::{
    Bottom, CollapseResponse, Drive, InitialVelocities, Placement, Restitution, Rotation, Scene, Sides,
};
use crate::scene::initial::{CLOSE_PACKING, InitialDisk};

/// Most disks a scene may have (`disks.count`, or the entries of a `List`): 400 times the
/// paper's 2500.
pub const MAX_DISKS: usize = 1_000_000;
/// Disk diameter in m: from 1 µm (fine powders) to 1 m (boulders).
pub const DIAMETER_M: (f64, f64) = (1e-6, 1.0);
/// Disk mass in kg (only energies depend on it).
pub const MASS_KG: (f64, f64) = (1e-18, 1e3);
/// Largest speed (m/s) of an initial velocity, of a List disk's velocity components and of a
/// List disk's surface speed |ω| d/2: far beyond any granular experiment.
pub const MAX_SPEED_M_S: f64 = 1e3;
/// Container width and height in d.
pub const CONTAINER_D: (f64, f64) = (1.0, 1e6);
/// Gravity in m/s² (up to 100 g; 0 for a gas).
pub const GRAVITY_M_S2: (f64, f64) = (0.0, 1e3);
/// Drive frequency in Hz (the amplitude Γ g/(2πf)² at low frequencies is limited by the budget).
pub const FREQUENCY_HZ: (f64, f64) = (1e-3, 1e6);
/// Dimensionless peak acceleration Γ.
pub const GAMMA: (f64, f64) = (0.0, 100.0);
/// Cycle of a fixed container, in s.
pub const PERIOD_S: (f64, f64) = (1e-9, 1e9);
/// Widths of a structured bottom's bumps (d); its gaps are at least 1 d.
pub const BUMP_D: (f64, f64) = (0.01, 1e6);
/// Offset of a structured bottom, in d.
pub const OFFSET_D: f64 = 1e6;
/// B of the paper's restitution law (SI).
pub const RESTITUTION_B: (f64, f64) = (0.0, 1e3);
/// α of the paper's restitution law.
pub const RESTITUTION_ALPHA: (f64, f64) = (0.0, 10.0);
/// Range of the paper's law's cutoff speed v0 in m/s.
pub const RESTITUTION_V0: (f64, f64) = (0.0, 1e3);
/// Transient and sampled cycles (the freely cooling gas runs 1e9 "cycles" of 1 s).
pub const MAX_CYCLES: f64 = 1e12;
/// Frames per sampling period N_p (the paper: 50).
pub const FRAMES_PER_PERIOD: (u32, u32) = (1, 100_000);
/// Drive cycles per sampling period (the paper: 2).
pub const PERIOD_CYCLES: (u32, u32) = (1, 1_000_000_000);
/// Resting-contact landing speed in m/s (default 1e-4).
pub const RESTING_SPEED_M_S: (f64, f64) = (0.0, 10.0);
/// Smallest C_xx bin in d (the histogram has 5 sub-bins per bin); at most the width.
pub const MIN_CORRELATION_BIN_D: f64 = 0.01;
/// Smallest statistics cell side in d; at most the container's side (or the default 2 × 1 d).
pub const MIN_CELL_D: f64 = 0.05;
/// Onset threshold in d.
pub const ONSET_THRESHOLD_D: (f64, f64) = (0.0, 1e6);
/// Least mean count of a cell with a Mach number.
pub const MACH_MIN_COUNT: (f64, f64) = (0.0, 1e6);
/// TC contact duration as a fraction of a disk's free time (a tenth at most: the rule is for
/// collisions that the hard-disk dynamics cannot tell apart, not for ordinary ones).
pub const CONTACT_FRACTION: (f64, f64) = (0.0, 0.1);
/// Young's modulus of the disks' material in Pa (gels to diamond, with room on both sides).
pub const YOUNG_PA: (f64, f64) = (1e3, 1e13);
/// Poisson's ratio of the disks' material.
pub const POISSON: (f64, f64) = (-0.99, 0.5);
/// Longest scene name in bytes (it names the output directory).
pub const MAX_NAME_BYTES: usize = 200;

pub use super::error::Issue;

/// All issues of `scene` with the default [`Limits`] (half the machine's memory, 1 GiB of
/// output): ranges first, then the budget, then the placement; empty when the scene can be run.
pub fn validate(scene: &Scene) -> Vec<Issue> {
    validate_with(scene, &Limits::default()).err().unwrap_or_default()
}

/// What a scene that passed every check comes with: its resource estimate and its disks at
/// t = 0 (placed by the last check, so that nothing places them again).
#[derive(Debug, Clone)]
pub struct Valid {
    /// The bytes a run would allocate and write.
    pub estimate: Estimate,
    /// Every disk's position, velocity and spin at t = 0.
    pub initial: Vec<InitialDisk>,
}

/// The three stages (see the module doc) with `limits`: the estimate and the placed disks, or
/// the issues of the first stage that found any.
pub fn validate_with(scene: &Scene, limits: &Limits) -> Result<Valid, Vec<Issue>> {
    let issues = ranges(scene);
    if !issues.is_empty() {
        return Err(issues);
    }
    let estimate = budget::check(scene, limits).map_err(|issue| vec![issue])?;
    let mut v = Checker { issues: Vec::new() };
    match v.placement(scene) {
        Some(initial) if v.issues.is_empty() => Ok(Valid { estimate, initial }),
        _ => Err(v.issues),
    }
}

/// The first float of `scene` that is not finite (NaN or ±inf), as an issue; None if all are.
/// Used before `--set` overrides, which go through JSON where such numbers would turn into null.
pub fn non_finite(scene: &Scene) -> Option<Issue> {
    let mut v = Checker { issues: Vec::new() };
    for (path, x) in floats(scene) {
        if !v.finite(&path, x) {
            break;
        }
    }
    v.issues.into_iter().next()
}

/// Every float of the scene with its path.
fn floats(scene: &Scene) -> Vec<(String, f64)> {
    let mut out: Vec<(String, f64)> = Vec::new();
    let mut put = |p: &str, x: f64| out.push((p.to_string(), x));
    let d = &scene.disks;
    put("disks.diameter_m", d.diameter_m);
    put("disks.mass_kg", d.mass_kg);
    match &d.placement {
        Placement::Hexagonal(phi) => put("disks.placement", *phi),
        Placement::List(list) => {
            for (i, s) in list.iter().enumerate() {
                for (f, x) in [
                    ("x_d", s.x_d),
                    ("z_d", s.z_d),
                    ("vx_m_s", s.vx_m_s),
                    ("vz_m_s", s.vz_m_s),
                    ("spin_rad_s", s.spin_rad_s),
                ] {
                    put(&format!("disks.placement[{i}].{f}"), x);
                }
            }
        }
        Placement::Random => {}
    }
    if let InitialVelocities::RandomDirection(speed) = d.velocities {
        put("disks.velocities", speed);
    }
    put("container.width_d", scene.container.width_d);
    put("container.height_d", scene.container.height_d);
    put("gravity_m_s2", scene.gravity_m_s2);
    match scene.drive {
        Drive::Sine { frequency_hz, gamma } => {
            put("drive.frequency_hz", frequency_hz);
            put("drive.gamma", gamma);
        }
        Drive::Fixed { period_s } => put("drive.period_s", period_s),
    }
    if let Bottom::Structured { period_d, bump_d, gap_d, height_d, offset_d } = scene.bottom {
        for (f, x) in [
            ("period_d", period_d),
            ("bump_d", bump_d),
            ("gap_d", gap_d),
            ("height_d", height_d),
            ("offset_d", offset_d),
        ] {
            put(&format!("bottom.{f}"), x);
        }
    }
    match scene.restitution {
        Restitution::Paper { b, alpha, e, v0_m_s } => {
            put("restitution.b", b);
            put("restitution.alpha", alpha);
            put("restitution.e", e);
            if let Some(v0) = v0_m_s {
                put("restitution.v0_m_s", v0);
            }
        }
        Restitution::Constant(e) => put("restitution", e),
    }
    if let Rotation::Rough { delta, .. } = scene.rotation {
        put("rotation.delta", delta);
    }
    put("run.transient_cycles", scene.run.transient_cycles);
    put("run.cycles", scene.run.cycles);
    put("resting.speed_m_s", scene.resting.speed_m_s);
    let s = &scene.statistics;
    put("statistics.correlation_bin_d", s.correlation_bin_d);
    put("statistics.close_packing_fraction", s.close_packing_fraction);
    put("statistics.onset_threshold_d", s.onset_threshold_d);
    put("statistics.cell_width_d", s.cell_width_d);
    put("statistics.cell_height_d", s.cell_height_d);
    put("statistics.mach_min_count", s.mach_min_count);
    match scene.collapse.response(&scene.restitution) {
        CollapseResponse::Tc { contact_fraction } => put("collapse.response.contact_fraction", contact_fraction),
        CollapseResponse::Hertz { young_pa, poisson } => {
            put("collapse.response.young_pa", young_pa);
            put("collapse.response.poisson", poisson);
        }
        CollapseResponse::Stop => {}
    }
    out
}

/// Why `name` cannot be a scene name (it names the output directory `out/<name>`), if it cannot.
pub fn name_problem(name: &str) -> Option<String> {
    if name.trim().is_empty() {
        return Some("must not be empty".into());
    }
    if name.len() > MAX_NAME_BYTES {
        return Some(format!(
            "must be at most {MAX_NAME_BYTES} bytes long (it names the output directory), not {}",
            name.len()
        ));
    }
    if name == "." || name == ".." {
        return Some(format!(
            "`{name}` is not a name: the name labels the run and names its output directory out/<name>"
        ));
    }
    if name.starts_with('.') {
        return Some(
            "must not start with `.` (a hidden directory): the name labels the run and names out/<name>".into(),
        );
    }
    if let Some(c) = name.chars().find(|&c| c == '/' || c == '\\' || c.is_control()) {
        return Some(format!(
            "must be a label, not a path: {} is not allowed (the name names the output directory out/<name>)",
            match c {
                '/' => "`/`".to_string(),
                '\\' => "`\\`".to_string(),
                c => format!("the control character U+{:04X}", c as u32),
            }
        ));
    }
    if name.trim() != name {
        return Some("must not start or end with white space".into());
    }
    None
}

/// Stage 1: every number in range, the name a label, the structured bottom consistent.
pub fn ranges(scene: &Scene) -> Vec<Issue> {
    let mut v = Checker { issues: Vec::new() };
    if let Some(problem) = name_problem(&scene.name) {
        v.issue("name", &problem);
    }
    let disks = &scene.disks;
    match &disks.placement {
        Placement::List(list) => {
            if list.len() > MAX_DISKS {
                v.issue("disks.placement", &format!("a List may give at most {MAX_DISKS} disks, not {}", list.len()));
            }
        }
        _ => {
            if disks.count < 1 {
                v.issue("disks.count", "must be at least 1");
            } else if disks.count > MAX_DISKS {
                v.issue(
                    "disks.count",
                    &format!("must be at most {MAX_DISKS} (400 times the paper's 2500), not {}", disks.count),
                );
            }
        }
    }
    let diameter_ok = v.within("disks.diameter_m", disks.diameter_m, DIAMETER_M, "1 µm to 1 m");
    v.within("disks.mass_kg", disks.mass_kg, MASS_KG, "only energies depend on it");
    if let InitialVelocities::RandomDirection(speed) = disks.velocities {
        v.within("disks.velocities", speed, (0.0, MAX_SPEED_M_S), "m/s");
    }
    if let Placement::Hexagonal(phi) = disks.placement
        && v.finite("disks.placement", phi)
        && !(phi > 0.0 && phi <= CLOSE_PACKING)
    {
        v.issue("disks.placement", &format!("Hexagonal(φ) needs 0 < φ <= {CLOSE_PACKING} (close packing), not {phi}"));
    }
    if let Placement::List(list) = &disks.placement {
        for (i, s) in list.iter().enumerate() {
            let at = |f: &str| format!("disks.placement[{i}].{f}");
            v.finite(&at("x_d"), s.x_d);
            v.finite(&at("z_d"), s.z_d);
            for (f, x) in [("vx_m_s", s.vx_m_s), ("vz_m_s", s.vz_m_s)] {
                v.within(&at(f), x, (-MAX_SPEED_M_S, MAX_SPEED_M_S), "m/s");
            }
            if v.finite(&at("spin_rad_s"), s.spin_rad_s) && diameter_ok {
                let max = MAX_SPEED_M_S / (0.5 * disks.diameter_m);
                if s.spin_rad_s.abs() > max {
                    v.issue(
                        &at("spin_rad_s"),
                        &format!(
                            "must be at most {max:e} rad/s in size (a surface speed |ω| d/2 of {MAX_SPEED_M_S} m/s), not {}",
                            s.spin_rad_s
                        ),
                    );
                }
            }
        }
    }
    v.within("resting.speed_m_s", scene.resting.speed_m_s, RESTING_SPEED_M_S, "m/s; 0 turns resting contact off");
    match scene.collapse.response(&scene.restitution) {
        CollapseResponse::Tc { contact_fraction } => {
            v.within("collapse.response.contact_fraction", contact_fraction, CONTACT_FRACTION, "of a disk's free time");
        }
        CollapseResponse::Hertz { young_pa, poisson } => {
            v.within("collapse.response.young_pa", young_pa, YOUNG_PA, "Pa");
            v.within("collapse.response.poisson", poisson, POISSON, "dimensionless");
        }
        CollapseResponse::Stop => {}
    }
    let c = &scene.container;
    let width_ok = v.within("container.width_d", c.width_d, CONTAINER_D, "d");
    let height_ok = v.within("container.height_d", c.height_d, CONTAINER_D, "d");
    // Periodic axes need three cells of at least one diameter, so that images never repeat.
    if c.sides == Sides::Periodic && width_ok && c.width_d < 3.001 {
        v.issue("container.width_d", "must be at least 3.001 with periodic sides");
    }
    if scene.bottom == Bottom::Periodic {
        if height_ok && c.height_d < 3.001 {
            v.issue("container.height_d", "must be at least 3.001 with a periodic bottom");
        }
        if scene.gravity_m_s2 != 0.0 {
            v.issue("gravity_m_s2", "must be 0 with a periodic bottom (nothing would hold the disks)");
        }
        if !matches!(scene.drive, Drive::Fixed { .. }) {
            v.issue("drive", "must be Fixed with a periodic bottom (there is no plate to drive)");
        }
    }
    if let Bottom::Structured { period_d, bump_d, gap_d, height_d, offset_d } = scene.bottom {
        let widths_ok = v.within("bottom.period_d", period_d, (BUMP_D.0 + 1.0, BUMP_D.1 + CONTAINER_D.1), "d")
            & v.within("bottom.bump_d", bump_d, BUMP_D, "d")
            & v.within("bottom.gap_d", gap_d, (1.0, CONTAINER_D.1), "d; a disk must fit in");
        if widths_ok && (period_d - bump_d - gap_d).abs() > 1e-9 * period_d {
            v.related(
                "bottom.period_d",
                &["bottom.bump_d", "bottom.gap_d"],
                format!("must equal bump_d + gap_d = {}, not {period_d}", bump_d + gap_d),
            );
        }
        let height_fits = v.within("bottom.height_d", height_d, (0.5, CONTAINER_D.1), "d");
        if height_fits && height_ok && height_d > c.height_d - 1.0 {
            v.related(
                "bottom.height_d",
                &["container.height_d"],
                format!(
                    "must leave room for a disk above the bumps: at most container.height_d − 1 = {}, not {height_d}",
                    c.height_d - 1.0
                ),
            );
        }
        v.within("bottom.offset_d", offset_d, (-OFFSET_D, OFFSET_D), "d, taken modulo the period");
        if c.sides == Sides::Periodic {
            v.issue("container.sides", "must be Walls with a structured bottom");
        }
    }
    v.within("gravity_m_s2", scene.gravity_m_s2, GRAVITY_M_S2, "m/s², up to 100 g");
    match scene.drive {
        Drive::Sine { frequency_hz, gamma } => {
            v.positive_within("drive.frequency_hz", frequency_hz, FREQUENCY_HZ, "Hz");
            v.within("drive.gamma", gamma, GAMMA, "the paper: 2.5 to 4");
        }
        Drive::Fixed { period_s } => {
            v.positive_within("drive.period_s", period_s, PERIOD_S, "s");
        }
    }
    match scene.restitution {
        Restitution::Paper { b, alpha, e, v0_m_s } => {
            v.within("restitution.b", b, RESTITUTION_B, "SI; the paper: 2.2");
            v.positive_within("restitution.alpha", alpha, RESTITUTION_ALPHA, "the paper: 0.75");
            v.unit_interval("restitution.e", e);
            if let Some(v0) = v0_m_s {
                v.positive_within("restitution.v0_m_s", v0, RESTITUTION_V0, "m/s; default sqrt(g d)");
            }
            // Below v0 the law must not turn negative (e(v) falls towards v0).
            let v0 = Restitution::cutoff(v0_m_s, scene.gravity_m_s2, scene.disks.diameter_m);
            let lowest = 1.0 - b * v0.powf(alpha);
            if lowest.is_finite() && lowest < 0.0 {
                v.issue(
                    "restitution.b",
                    &format!("gives e = 1 − b v0^alpha = {lowest:.3} < 0 just below v0 = {v0:.4} m/s"),
                );
            }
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
    v.within("run.transient_cycles", scene.run.transient_cycles, (0.0, MAX_CYCLES), "cycles");
    v.within("run.cycles", scene.run.cycles, (0.0, MAX_CYCLES), "cycles");
    if scene.run.max_events == Some(0) {
        v.issue("run.max_events", "must be at least 1 (leave it out, or None, for no event budget)");
    }
    if scene.run.checkpoint_every_cycles == Some(0) {
        v.issue("run.checkpoint_every_cycles", "must be at least 1 (leave it out for a checkpoint every 5 minutes)");
    }
    v.count("sampling.frames_per_period", scene.sampling.frames_per_period, FRAMES_PER_PERIOD);
    v.count("sampling.period_cycles", scene.sampling.period_cycles, PERIOD_CYCLES);
    let stats = &scene.statistics;
    if v.within("statistics.correlation_bin_d", stats.correlation_bin_d, (MIN_CORRELATION_BIN_D, CONTAINER_D.1), "d")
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
    v.positive_within("statistics.onset_threshold_d", stats.onset_threshold_d, ONSET_THRESHOLD_D, "d");
    // A cell wider or higher than the container is one partial column or layer: allowed up to the
    // container's side or the default cell (2 d × 1 d), whichever is larger.
    for (path, size, side, default) in [
        ("statistics.cell_width_d", stats.cell_width_d, c.width_d, 2.0),
        ("statistics.cell_height_d", stats.cell_height_d, c.height_d, 1.0),
    ] {
        let largest = if side.is_finite() { side.max(default) } else { CONTAINER_D.1 };
        if v.within(path, size, (MIN_CELL_D, CONTAINER_D.1), "d") && size > largest {
            let container = if path.ends_with("width_d") { "container.width_d" } else { "container.height_d" };
            v.related(
                path,
                &[container],
                format!(
                    "must be at most the container's side ({side} d) or the default cell ({default} d), \
                     whichever is larger, not {size}: one cell already spans the container"
                ),
            );
        }
    }
    v.within("statistics.mach_min_count", stats.mach_min_count, MACH_MIN_COUNT, "disks per frame");
    output_ranges(&mut v, scene);
    v.issues
}

/// The trajectory options: a positive stride, phases that exist, a window that is not empty.
fn output_ranges(v: &mut Checker, scene: &Scene) {
    let output = &scene.output;
    if output.trajectory_every == Some(0) {
        v.issue("output.trajectory_every", "must be at least 1 (every K-th frame; leave it out for no trajectory)");
    }
    let phases = scene.sampling.frames_per_period;
    for (i, &phase) in output.trajectory_phases.iter().enumerate() {
        if phase >= phases {
            v.related(
                &format!("output.trajectory_phases[{i}]"),
                &["sampling.frames_per_period"],
                format!(
                    "phase {phase} does not exist: the phases are 0 … {} (frames_per_period − 1)",
                    phases.saturating_sub(1)
                ),
            );
        }
    }
    let window = [
        ("output.trajectory_from_cycle", output.trajectory_from_cycle),
        ("output.trajectory_to_cycle", output.trajectory_to_cycle),
    ];
    let mut ok = true;
    for (path, cycle) in window {
        if let Some(cycle) = cycle {
            ok &= v.within(path, cycle, (0.0, MAX_CYCLES), "cycles");
        }
    }
    if let (true, Some(from), Some(to)) = (ok, output.trajectory_from_cycle, output.trajectory_to_cycle)
        && from > to
    {
        v.related(
            "output.trajectory_to_cycle",
            &["output.trajectory_from_cycle"],
            format!("must not be before output.trajectory_from_cycle ({}), not {}", num(from), num(to)),
        );
    }
    if output.lammps_dump && !crate::trajectory::Selection::of(scene).is_on() {
        v.issue(
            "output.lammps_dump",
            "writes the trajectory's frames: choose them with output.trajectory_every, trajectory_phases or a window",
        );
    }
}

struct Checker {
    issues: Vec<Issue>,
}

/// A number as messages show it: plain in [1e-4, 1e6), else in exponent form (`1e-300`, `1e6`).
pub fn num(x: f64) -> String {
    if x == 0.0 || (1e-4..1e6).contains(&x.abs()) { format!("{x}") } else { format!("{x:e}") }
}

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

    /// Finite and in `[lo, hi]`; `unit` explains the range.
    fn within(&mut self, path: &str, x: f64, (lo, hi): (f64, f64), unit: &str) -> bool {
        if !self.finite(path, x) {
            return false;
        }
        let range = format!("range [{}, {}], {unit}", num(lo), num(hi));
        if x < lo {
            self.issue(path, &format!("must be >= {}, not {} ({range})", num(lo), num(x)));
            false
        } else if x > hi {
            self.issue(path, &format!("must be at most {}, not {} ({range})", num(hi), num(x)));
            false
        } else {
            true
        }
    }

    /// Finite, > 0 and in `[lo, hi]`.
    fn positive_within(&mut self, path: &str, x: f64, (lo, hi): (f64, f64), unit: &str) -> bool {
        if x.is_finite() && x <= 0.0 {
            self.issue(path, &format!("must be > 0, not {} (range [{}, {}], {unit})", num(x), num(lo), num(hi)));
            return false;
        }
        self.within(path, x, (lo, hi), unit)
    }

    fn count(&mut self, path: &str, x: u32, (lo, hi): (u32, u32)) -> bool {
        if x < lo {
            self.issue(path, &format!("must be at least {lo}, not {x} (range [{lo}, {hi}])"));
            false
        } else if x > hi {
            self.issue(path, &format!("must be at most {hi}, not {x} (range [{lo}, {hi}])"));
            false
        } else {
            true
        }
    }

    fn unit_interval(&mut self, path: &str, x: f64) -> bool {
        let ok = self.finite(path, x) && (0.0..=1.0).contains(&x);
        if x.is_finite() && !ok {
            self.issue(path, &format!("a restitution coefficient must lie in [0, 1], not {x}"));
        }
        ok
    }
}

#[cfg(test)]
mod tests;
