//! Events per second of the event-driven engine: an elastic gas (N = 10⁴, area fraction 0.5,
//! no gravity) with each calendar, the same gas with each effect switched on, and the paper's
//! scene; and the cost of one prediction of a disk's contact with the sinusoidal plate.
//!
//! Run with `cargo bench --bench engine`; the collisions/events ratio of each case is printed
//! once before it is measured, so collisions per second = events per second × that ratio.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rand::{RngExt, SeedableRng};
use std::f64::consts::PI;
use std::hint::black_box;
use vibrobed::event::calendar::{Calendar, HeapCalendar, TreeCalendar};
use vibrobed::event::{Options, simulate_with};
use vibrobed::observer::Silent;
use vibrobed::predict::disk_plate::{OscillatingSurface, VerticalMotion, time_to_surface_from_above};
use vibrobed::scene::load::load_scene;
use vibrobed::scene::model::*;

const EVENTS: u64 = 1_000_000;

fn gas(restitution: Restitution, rotation: Rotation) -> Scene {
    Scene {
        name: "elastic-gas".into(),
        seed: 3,
        disks: Disks {
            count: 10_000,
            diameter_m: 3.0e-4,
            mass_kg: 1e-8,
            placement: Placement::Hexagonal(0.5),
            velocities: InitialVelocities::RandomDirection(1.0),
        },
        container: Container { width_d: 133.0, height_d: 119.0, sides: Sides::Walls },
        gravity_m_s2: 0.0,
        drive: Drive::Fixed { period_s: 1.0 },
        bottom: Bottom::Flat,
        restitution,
        rotation,
        run: Run { transient_cycles: 0.0, cycles: 1e9, max_events: Some(EVENTS), checkpoint_every_cycles: None },
        sampling: Sampling { frames_per_period: 1, period_cycles: 1 },
        collapse: Collapse::default(),
        resting: Resting::default(),
        statistics: Statistics::default(),
        output: Default::default(),
    }
}

fn measure<C: Calendar>(c: &mut Criterion, name: &str, scene: &Scene) {
    let report = simulate_with::<C>(scene, &Options::default(), &mut Silent);
    println!(
        "{name}: {} events, {} collisions ({:.3} per event), {}",
        report.scheme.counters.total,
        report.scheme.counters.collisions(),
        report.scheme.counters.collisions() as f64 / report.scheme.counters.total as f64,
        report.scheme.stop.describe()
    );
    let mut group = c.benchmark_group("engine");
    group.sample_size(10);
    group.throughput(Throughput::Elements(report.scheme.counters.total));
    group.bench_function(name, |b| b.iter(|| black_box(simulate_with::<C>(scene, &Options::default(), &mut Silent))));
    group.finish();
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
    plate_predictor(c);
    let rough = Rotation::Rough { delta: 0.28, walls: WallTangential::Reverse };
    let paper = Restitution::Paper { b: 2.2, alpha: 0.75, e: 0.75, v0_m_s: None };
    let elastic = gas(Restitution::Constant(1.0), Rotation::Off);
    measure::<TreeCalendar>(c, "elastic gas N=1e4 phi=0.5", &elastic);
    measure::<HeapCalendar>(c, "elastic gas, priority-queue calendar", &elastic);
    measure::<TreeCalendar>(c, "gas + rotation", &gas(Restitution::Constant(1.0), rough));
    measure::<TreeCalendar>(c, "gas + rotation + paper restitution", &gas(paper, rough));
    let mut scene = load_scene(None, &[]).expect("built-in scene");
    scene.run = Run { transient_cycles: 0.0, cycles: 4.0, max_events: Some(EVENTS), checkpoint_every_cycles: None };
    measure::<TreeCalendar>(c, "paper scene (first 1e6 events)", &scene);
}

// No HTML plots: the crate's plotters is built with an embedded font only (for the validation
// figures), which criterion's plot backend cannot use.
criterion_group! {
    name = engine;
    config = Criterion::default().without_plots();
    targets = benches
}
criterion_main!(engine);
