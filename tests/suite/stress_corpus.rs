//! The stress corpus of issue 11 in short form, for CI: the scene classes of
//! `validation/hard-cases/stress.sh`, seed 1, cut to a few cycles, with the corpus' criteria:
//! the run completes (no pinned, stalled, crawling or budget stop), the deepest overlap is at
//! most 1e-11 d and the energy ledger closes to 1e-11; the paper scene's variants also make at
//! most 5 times the events per cycle of the paper scene with its own law.
//!
//! A constant restitution below 1 runs with its default response, the Hertz contact time of
//! glass; the strongly dissipative layers (`Constant(e ≤ 0.5)`) need it: with the TC rule for
//! collapse in progress alone they crawl. The full corpus (5 seeds, 20 cycles) is
//! `validation/hard-cases/stress.sh`.

use crate::common;

use common::event_runs::{paper, run, scene_file as file};
use vibrobed::event::Report;
use vibrobed::event::engine::Stop;
use vibrobed::scene::model::Scene;

/// Deepest overlap the corpus allows, in diameters.
const OVERLAP_D: f64 = 1e-11;
/// Largest relative closing error of the ledger the corpus allows.
const LEDGER: f64 = 1e-11;
/// Events per cycle a variant of the paper scene may make, over the paper scene's own.
const EVENTS_PER_CYCLE: f64 = 5.0;
/// No class needs anywhere near this many events in its short form.
const BUDGET: u64 = 20_000_000;

/// A class: its label and scene (seed 1, short).
struct Class {
    label: String,
    scene: Scene,
    /// Whether it is a variant of the paper scene (held to its events per cycle).
    paper_variant: bool,
}

fn class(label: impl Into<String>, scene: Scene, paper_variant: bool) -> Class {
    Class { label: label.into(), scene, paper_variant }
}

/// The paper scene from rest, two cycles, with `overrides`.
fn paper_short(overrides: &[&str]) -> Scene {
    paper(&[&["run.transient_cycles=0", "run.cycles=2"], overrides].concat())
}

/// A narrow box of the paper's depth at a resting speed.
fn narrow_box(width: u32, resting: &str) -> Scene {
    let count = format!("disks.count={}", 2500 * width / 200);
    let (width, resting) = (format!("container.width_d={width}"), format!("resting.speed_m_s={resting}"));
    paper_short(&[&width, &count, &resting])
}

/// The paper's structured bottom from rest, two cycles, with side walls `walls`.
fn structured(walls: &str) -> Class {
    let walls_set = format!("rotation.walls={walls}");
    let scene = file("scenarios/huang-fig2-structured.ron", &["run.transient_cycles=0", "run.cycles=2", &walls_set]);
    class(format!("structured bottom, {walls} walls"), scene, false)
}

/// The zig-zag column of 30 disks in a channel 1.5 d wide on a plate at Γ = 2, with TC.
fn zigzag_column() -> Scene {
    file("scenarios/collapse-column.ron", &["collapse.response=Tc(contact_fraction: 1e-9)", "run.cycles=5"])
}

/// 500 disks in a Hexagonal(0.85) packing on a plate at Γ = 0.5 (the layer never leaves it).
fn hexagonal() -> Scene {
    paper_short(&[
        "disks.count=500",
        "container.width_d=40",
        "container.height_d=40",
        "disks.placement=Hexagonal(0.85)",
        "drive.gamma=0.5",
    ])
}

/// A freely cooling gas, periodic or walled, for a tenth of a second.
fn gas(e: f64, walled: bool) -> Class {
    let restitution = format!("restitution=Constant({e})");
    let mut overrides = vec!["run.cycles=0.1", "collapse.response=Tc(contact_fraction: 1e-9)", &restitution];
    if walled {
        overrides.extend(["container.sides=Walls", "bottom=Flat"]);
    }
    let label = format!("gas {} e = {e}", if walled { "walled" } else { "periodic" });
    class(label, file("scenarios/collapse-cooling-gas.ron", &overrides), false)
}

/// The events per cycle of a run.
fn events_per_cycle(report: &Report, scene: &Scene) -> f64 {
    report.scheme.counters.total as f64 / (report.simulated_time / scene.drive.period_s())
}

/// Runs the classes against the criteria; returns what each failed (empty: all met them).
fn check(classes: Vec<Class>) -> Vec<String> {
    let (reference, _) = run(paper_short(&[]), BUDGET);
    let reference = events_per_cycle(&reference, &paper_short(&[]));
    let mut failures = Vec::new();
    for Class { label, scene, paper_variant } in classes {
        let (report, _) = run(scene.clone(), BUDGET);
        let mut problems = Vec::new();
        if report.scheme.stop != Stop::Completed {
            problems.push(report.scheme.stop.describe());
        }
        if report.max_overlap_d > OVERLAP_D {
            problems.push(format!("overlap {:e} d", report.max_overlap_d));
        }
        if report.ledger.ledger_error_rel > LEDGER {
            problems.push(format!("ledger {:e}", report.ledger.ledger_error_rel));
        }
        let ratio = events_per_cycle(&report, &scene) / reference;
        if paper_variant && ratio > EVENTS_PER_CYCLE {
            problems.push(format!("{ratio:.1} times the paper scene's events per cycle"));
        }
        eprintln!(
            "{label}: {} in {:.1} s; {ratio:.2} × the paper's events per cycle; {} episodes, {} TC collisions, \
             {} clusters settled",
            report.scheme.stop.describe(),
            report.wall_time_s,
            report.scheme.collapse.episodes,
            report.scheme.collapse.tc_collisions,
            report.scheme.collapse.clusters
        );
        if !problems.is_empty() {
            failures.push(format!("{label}: {}", problems.join("; ")));
        }
    }
    failures
}

/// The classes that meet the criteria today.
#[test]
fn classes_that_complete() {
    let mut classes = vec![
        class("paper scene, its law", paper_short(&[]), true),
        class("paper scene, Constant(0.9)", paper_short(&["restitution=Constant(0.9)"]), true),
        class("paper scene, Γ = 20", paper_short(&["drive.gamma=20"]), true),
        structured("Reverse"),
        class("upright column", file("validation/hard-cases/upright-column.ron", &["run.cycles=5"]), false),
        class("zig-zag column", zigzag_column(), false),
        class("Hexagonal(0.85) on a plate, Γ = 0.5", hexagonal(), true),
        class("paper scene, Constant(0.75)", paper_short(&["restitution=Constant(0.75)"]), true),
        structured("Smooth"),
    ];
    classes.extend(
        [0.5, 0.9, 1.2]
            .map(|g| class(format!("paper scene, Γ = {g}"), paper_short(&[&format!("drive.gamma={g}")]), true)),
    );
    classes.extend([10, 20, 40].map(|w| class(format!("box {w} d, resting 1e-4 m/s"), narrow_box(w, "1e-4"), true)));
    classes.extend([10, 20, 40].map(|w| class(format!("box {w} d, resting 1e-3 m/s"), narrow_box(w, "1e-3"), true)));
    for e in [0.3, 0.5, 0.7, 0.9, 0.95] {
        classes.extend([gas(e, false), gas(e, true)]);
    }
    let failures = check(classes);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A run of the full corpus that stopped `pinned` at t = 0.868 s: the walled gas at e = 0.3,
/// seed 3, where a settling that changed velocities only within its tolerance (1e-67 m/s in a
/// cluster moving at 1e-4 m/s) renewed its members' contacts at one instant, over and over.
#[test]
fn the_walled_gas_that_was_pinned_completes() {
    let overrides = [
        "seed=3",
        "run.cycles=0.9",
        "collapse.response=Tc(contact_fraction: 1e-9)",
        "restitution=Constant(0.3)",
        "container.sides=Walls",
        "bottom=Flat",
    ];
    let failures =
        check(vec![class("gas walled e = 0.3, seed 3", file("scenarios/collapse-cooling-gas.ron", &overrides), false)]);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The strongly dissipative layers, `Constant(e ≤ 0.5)`, with their default response, the TC
/// model's Hertz contact time of glass: they complete (with the TC rule for collapse in
/// progress alone they crawl: `tests/suite/hard_cases.rs`, `a_crawl_is_reported_not_run_forever`).
#[test]
fn dissipative_layers_complete_with_the_default_response() {
    let classes: Vec<Class> = [0.0, 0.3, 0.5]
        .map(|e| {
            let restitution = format!("restitution=Constant({e})");
            class(format!("paper scene, Constant({e})"), paper_short(&[&restitution]), true)
        })
        .into();
    let failures = check(classes);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
