//! Speed of the event-driven engine, measured after melting (`cargo bench --bench engine`):
//! - `gas/…`: `scenarios/bench-elastic-gas.ron` (elastic disks, area fraction 0.5, N = 10⁴,
//!   periodic), with each calendar;
//! - `size/…` and `density/…`: the same gas at N = 10³ … 10⁶ and at area fraction 0.1 … 0.8;
//! - `effect/…`: the gas in a walled box with no effect, then with each effect switched on
//!   alone (rotation, the paper's restitution, gravity, the plate, the structured bottom,
//!   periodic sides, resting contact, the TC rule, statistics) and with all of them;
//! - `predict/…`: one prediction of a disk's contact with the sinusoidal plate.
//!
//! Each case first runs its scene for one melting interval, saves the engine's state, and then
//! measures runs of about [`EVENTS`] events from that state (criterion's throughput is events;
//! the collisions per event of each case are printed before it is measured). Set
//! `VIBROBED_BENCH=gas` (or `size`, `density`, `effect`, `predict`) to run one group only.

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use rand::{RngExt, SeedableRng};
use std::f64::consts::PI;
use std::hint::black_box;
use vibrobed::event::calendar::{Calendar, HeapCalendar, TreeCalendar};
use vibrobed::event::engine::EngineState;
use vibrobed::event::{EventRun, Options, start_with};
use vibrobed::observer::{Observer, Silent};
use vibrobed::plan::RunPlan;
use vibrobed::predict::disk_plate::{OscillatingSurface, VerticalMotion, time_to_surface_from_above};
use vibrobed::scene::load::load_scene;
use vibrobed::scene::model::*;
use vibrobed::stats::Statistics;

/// Events in one measured run, about.
const EVENTS: f64 = 1.0e6;

/// The benchmark gas as the scene file gives it.
fn bench_gas() -> Scene {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/bench-elastic-gas.ron");
    load_scene(Some(std::path::Path::new(path)), &[]).expect("scenarios/bench-elastic-gas.ron loads")
}

/// The gas with `count` disks at area fraction `phi` (a square box; the lattice it starts on
/// is a little denser, so that it fits).
fn gas_of(count: usize, phi: f64) -> Scene {
    let mut scene = bench_gas();
    let side = (count as f64 * PI / 4.0 / phi).sqrt();
    scene.disks.count = count;
    scene.disks.placement = Placement::Hexagonal((phi * 1.04).min(0.88));
    scene.container.width_d = side;
    scene.container.height_d = side;
    scene
}

/// A scene melted for its transient: the plan, the state after it and the rate of events and
/// collisions per simulated second just after it (from a probe run of one tenth of a cycle).
struct Melted {
    scene: Scene,
    plan: RunPlan,
    state: EngineState,
    melt_time: f64,
    span: f64,
}

fn silent_start<C: Calendar>(scene: &Scene, plan: &RunPlan) -> Box<EventRun> {
    start_with::<C>(scene, plan, &Options::default())
}

/// Melts `scene` for its transient cycles (at least one) and sizes a run of about `EVENTS`.
fn melt<C: Calendar>(name: &str, mut scene: Scene) -> Melted {
    scene.run.max_events = None;
    scene.run.cycles = 1e6;
    scene.run.transient_cycles = scene.run.transient_cycles.max(1.0);
    let plan = RunPlan::of(&scene);
    let melt_time = scene.run.transient_cycles * scene.drive.period_s();
    let mut run = silent_start::<C>(&scene, &plan);
    run.advance(&mut Silent, melt_time, &|| false, None);
    let state = run.save();
    let probe = 0.1 * scene.drive.period_s();
    let before = state.counters();
    run.advance(&mut Silent, melt_time + probe, &|| false, None);
    let after = run.save().counters();
    let (events, collisions) = (after.total - before.total, after.collisions() - before.collisions());
    let span = probe * EVENTS / events.max(1) as f64;
    println!(
        "{name}: N = {}, {:.3} collisions per event, {:.3e} events per simulated second",
        scene.disks.count,
        collisions as f64 / events.max(1) as f64,
        events as f64 / probe
    );
    Melted { scene, plan, state, melt_time, span }
}

/// Measures runs of `melted.span` simulated seconds from the melted state, each observed by a
/// fresh `observer()`.
fn measure<C: Calendar, O: Observer>(
    c: &mut Criterion,
    group: &str,
    name: &str,
    melted: &Melted,
    observer: impl Fn() -> O,
) {
    let mut run = silent_start::<C>(&melted.scene, &melted.plan);
    run.restore(melted.state.clone()).expect("same scene");
    let before = melted.state.counters().total;
    run.advance(&mut observer(), melted.melt_time + melted.span, &|| false, None);
    let events = run.save().counters().total - before;
    let mut group = c.benchmark_group(group);
    group.sample_size(10);
    group.throughput(Throughput::Elements(events));
    group.bench_function(name, |b| {
        b.iter_batched(
            || {
                let mut run = silent_start::<C>(&melted.scene, &melted.plan);
                run.restore(melted.state.clone()).expect("same scene");
                (run, observer())
            },
            |(mut run, mut observer)| {
                black_box(run.advance(&mut observer, melted.melt_time + melted.span, &|| false, None))
            },
            BatchSize::PerIteration,
        )
    });
    group.finish();
}

fn silent() -> Silent {
    Silent
}

/// The gas with each calendar.
fn gas(c: &mut Criterion) {
    let melted = melt::<TreeCalendar>("gas", bench_gas());
    measure::<TreeCalendar, _>(c, "gas", "bench-elastic-gas (tree calendar)", &melted, silent);
    measure::<HeapCalendar, _>(c, "gas", "bench-elastic-gas (priority-queue calendar)", &melted, silent);
}

/// Time per event against the number of disks (area fraction 0.5).
fn size(c: &mut Criterion) {
    for count in [1_000, 10_000, 100_000, 1_000_000] {
        let melted = melt::<TreeCalendar>(&format!("size N={count}"), gas_of(count, 0.5));
        measure::<TreeCalendar, _>(c, "size", &format!("N={count}"), &melted, silent);
    }
}

/// Time per event against the area fraction (N = 10⁴).
fn density(c: &mut Criterion) {
    for phi in [0.1, 0.3, 0.5, 0.7, 0.8] {
        let melted = melt::<TreeCalendar>(&format!("density phi={phi}"), gas_of(10_000, phi));
        measure::<TreeCalendar, _>(c, "density", &format!("phi={phi}"), &melted, silent);
    }
}

/// An effect: its name and how it switches a scene on.
type Effect = (&'static str, fn(&mut Scene));

/// A group of benchmarks: its name (for `VIBROBED_BENCH`) and what runs it.
type Group = (&'static str, fn(&mut Criterion));

/// The effects a scene can switch on, one at a time, on a walled elastic gas.
fn effects() -> Vec<Effect> {
    vec![
        ("rotation", |s| s.rotation = Rotation::Rough { delta: 0.28, walls: WallTangential::Reverse }),
        ("paper restitution", |s| s.restitution = Restitution::Paper { b: 2.2, alpha: 0.75, e: 0.75, v0_m_s: None }),
        ("gravity", |s| s.gravity_m_s2 = 9.81),
        ("plate", |s| {
            // Γ is relative to g: the plate needs gravity (A = Γ g / ω², 0.003 d at 1 kHz).
            s.gravity_m_s2 = 9.81;
            s.drive = Drive::Sine { frequency_hz: 1000.0, gamma: 4.0 };
        }),
        ("structured bottom", |s| {
            s.bottom = Bottom::paper_structured();
            s.disks.placement = Placement::Hexagonal(0.56);
        }),
        ("periodic sides", |s| s.container.sides = Sides::Periodic),
        ("resting contact", |s| s.resting.speed_m_s = 1e-4),
        ("TC rule", |s| s.collapse.response = Some(CollapseResponse::UNIT_FREE_TC)),
    ]
}

/// The walled gas with no effect: smooth elastic disks, no gravity, a fixed container, no
/// resting contact, collapse detected but not regularised.
fn plain_gas() -> Scene {
    let mut scene = bench_gas();
    scene.container.sides = Sides::Walls;
    scene.bottom = Bottom::Flat;
    scene.resting.speed_m_s = 0.0;
    scene.collapse.response = Some(CollapseResponse::Stop);
    scene
}

/// The cost of each effect alone and of all together (statistics as the observer).
fn effect(c: &mut Criterion) {
    let plain = melt::<TreeCalendar>("effect none", plain_gas());
    measure::<TreeCalendar, _>(c, "effect", "none", &plain, silent);
    let statistics = || Statistics::new(plain.plan.statistics.clone());
    measure::<TreeCalendar, _>(c, "effect", "statistics", &plain, statistics);
    let mut all = plain_gas();
    for (name, switch_on) in effects() {
        let mut scene = plain_gas();
        switch_on(&mut scene);
        switch_on(&mut all);
        let melted = melt::<TreeCalendar>(&format!("effect {name}"), scene);
        measure::<TreeCalendar, _>(c, "effect", name, &melted, silent);
    }
    let melted = melt::<TreeCalendar>("effect all", all);
    let statistics = || Statistics::new(melted.plan.statistics.clone());
    measure::<TreeCalendar, _>(c, "effect", "all, with statistics", &melted, statistics);
}

/// One prediction of a disk's next contact with the plate (f = 20 Hz, d = 0.3 mm), over 20 000
/// flights drawn once: Γ up to 20, any phase, the disk up to 20 d above the plate, |v_z| < 1
/// m/s, within one tenth of a second (the test `predict_plate::iteration_counts` counts the
/// root finder's iterations on the same kind of states).
fn plate_predictor(c: &mut Criterion) {
    let (r, g, omega) = (1.5e-4, 9.81, 2.0 * PI * 20.0);
    let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
    let cases: Vec<(OscillatingSurface, VerticalMotion)> = (0..20_000)
        .map(|_| {
            let gamma = 20.0 * rng.random::<f64>();
            let phase = 2.0 * PI * rng.random::<f64>();
            let surface = OscillatingSurface { level: 0.0, amplitude: gamma * g / (omega * omega), omega, phase };
            let z = surface.amplitude * phase.sin() + r + 20.0 * 3e-4 * rng.random::<f64>();
            (surface, VerticalMotion { z, vz: 2.0 * rng.random::<f64>() - 1.0, g })
        })
        .collect();
    let mut group = c.benchmark_group("predict");
    group.throughput(Throughput::Elements(cases.len() as u64));
    group.bench_function("plate contact, 20 000 flights", |b| {
        b.iter(|| cases.iter().filter_map(|(s, d)| time_to_surface_from_above(s, d, r, 0.1)).count())
    });
    group.finish();
}

fn benches(c: &mut Criterion) {
    let only = std::env::var("VIBROBED_BENCH").ok();
    let groups: [Group; 5] =
        [("predict", plate_predictor), ("gas", gas), ("size", size), ("density", density), ("effect", effect)];
    for (name, group) in groups {
        if only.as_deref().is_none_or(|only| only == name) {
            group(c);
        }
    }
}

// No HTML plots: the crate's plotters is built with an embedded font only (for the validation
// figures), which criterion's plot backend cannot use.
criterion_group! {
    name = engine;
    config = Criterion::default().without_plots();
    targets = benches
}
criterion_main!(engine);
