//! The event engine against an independent all-pairs reference scheduler
//! (`tests/suite/common/reference.rs`), with N = 200 disks in the paper's container: 200 d × 100 d,
//! Γ = 4, f = 20 Hz, the paper's restitution law, rough disks with δ = 0.28, walls Reverse,
//! starting as the paper does (at rest, spread uniformly).
//!
//! # Why the collision-by-collision comparison is re-synchronised
//!
//! The reference keeps every disk at one common time and predicts from scratch at each event,
//! so its arithmetic differs from the engine's (lazy per-disk times, predictions made at
//! other moments) in the last bits from the first event on. This system is strongly chaotic:
//! run free from the same initial state, the two agree event by event only for a few hundred
//! collisions (measured: time differences grow by a factor e about every 20 collisions, from
//! 1e-16 s to 1e-10 s within ~350 collisions, the first different collision after ~700; the
//! statistics test below prints the agreeing prefix of its free runs, ~200 collisions at the
//! tolerance used here), far short of 1e4. That is chaos, not a scheduling error.
//!
//! So the engine is checked against the reference one frame interval at a time: the engine
//! hands out its exact state at every frame (50 per drive cycle, ~10 collisions apart); from
//! each frame the reference, knowing nothing but that state, predicts and executes every
//! collision up to the next frame, all pairs and all surfaces at every step. Every one of the
//! ≥ 10 000 engine collisions is thus re-derived independently (same kind, same disks, the
//! same time to round-off) and so is the state at the next frame. Chaos has no room to grow
//! over ~10 collisions.
//!
//! # Corners, and the seed of the Reverse-walls comparison
//!
//! With these physics a disk pressed into a corner by the plate's upward acceleration (the
//! plate and a side wall, or the lid and a side wall) collides with the two surfaces in turn,
//! with no free flight in between: each wall contact's tangential reversal (e_w = 1) drives
//! it back into the other surface, and e(v) → 1 as v → 0 (eq. 2) lets the normal speed decay
//! only like n^(-4/3). In the model as written the sequence never ends. The engine used to
//! follow it until it stopped (`Stop::Stalled`): for seeds 1–12 of this scene, at rest or at
//! 0.3 m/s in random directions, every run did so after 0.09–1.6 s, and seed 8 from rest,
//! 1.58 s (15 200 collisions) first, was chosen for the comparison. The engine now gives a
//! disk touching a second surface no tangential impulse from the one it hits (counted as
//! `corner`; `disk_in_the_corner_of_plate_and_wall_is_not_trapped` in `hard_cases.rs`).
//!
//! The reference implements the model as written, without that rule: it is still trapped, and
//! at a corner collision the two differ by design. So the Reverse-walls comparison needs a run
//! with no corner collision in its ≥ 1e4 collisions, which most seeds do not give. With the
//! current engine, seeds 1, 2 and 3 (from rest, 31 cycles) fail it with "the reference stalled
//! in frame interval 673" (seed 1, at t = 0.6738 s), 572 (seed 2, 0.5725 s) and 681 (seed 3,
//! 0.6820 s). In each, after 6 200, 5 400 and 6 400 collisions compared, one disk (169, 196,
//! 120) chatters into the bottom-left corner; the two agree on its 4 200, 4 000 and 3 300
//! collisions with the wall and the plate until it touches both, where the engine applies its
//! corner rule and the reference, trapped, alternates between them at one instant. The engine
//! itself, with resting contact off as the comparison needs (the reference has none), ends
//! `pinned` in that corner soon after (the same disk, at t = 0.6869 s, 0.5991 s and 0.6882 s):
//! the corner rule takes the trap's tangential loop away, but a disk the plate presses into the
//! corner is freed by resting contact, not by impulses alone.
//! `corner_trap_is_in_the_reference_where_the_engine_uses_its_corner_rule` (ignored)
//! reproduces this. Seed 8 meets no corner in its 31 cycles (14 759 collisions), so the
//! Reverse-walls comparison keeps it and checks that its run has no corner collision: should a
//! change of the engine's round-off bring one in, the test says so instead of reporting a
//! disagreement.
//!
//! With smooth walls (tangential motion untouched at the container) there is no trap and no
//! corner rule, and any seed will do: that comparison runs seeds 1, 2 and 3 (~14 000 collisions
//! compared each), and the statistics below use the paper's seed 1.
//!
//! # Statistics and the reference calendar
//!
//! Beyond the one-by-one comparison, the engine and the reference, run free from the same
//! start, are compared by their statistics (collision rate per kind, energy) over 1e5 more
//! collisions. That takes ~220 cycles, in which a Reverse-walls run meets corners (see above),
//! so those runs use smooth walls, the one change; the scheduling under test is the same, and
//! the smooth-walls scene is also checked one by one. Finally the engine with its reference
//! calendar (`ScanCalendar`) must reproduce the production one bit for bit.

use crate::common;

use common::reference::{DiskState, Recorded, reference_at, reference_for};
use vibrobed::event::calendar::{HeapCalendar, ScanCalendar};
use vibrobed::event::engine::Stop;
use vibrobed::event::{Options, Report, simulate, simulate_with};
use vibrobed::math::Real;
use vibrobed::observer::{CollisionEvent, CollisionKind, Frame, Observer};
use vibrobed::physics::energy::DiskProperties;
use vibrobed::scene::load::{BUILTIN_ORIGIN, PAPER_SCENE, load_scene_str};
use vibrobed::scene::model::{self, InitialVelocities, Scene};
use vibrobed::scene::validate::validate;

/// Number of disks.
const N: usize = 200;
/// Collisions compared one by one.
const COMPARED: usize = 10_000;
/// Frames per drive cycle for the re-synchronised comparison (1 ms apart).
const FRAMES_PER_CYCLE: u32 = 50;
/// Drive cycles of the re-synchronised comparison: ~470 collisions per cycle, so ~14 700.
const CYCLES_EXACT: Real = 31.0;
/// Seed of the Reverse-walls comparison: its run meets no corner (see the module doc).
const REVERSE_WALLS_SEED: u64 = 8;
/// Seeds of the smooth-walls comparison: any will do (see the module doc).
const SMOOTH_WALLS_SEEDS: [u64; 3] = [1, 2, 3];
/// Largest gap disagreement allowed between the engine and the reference at an event, in d.
///
/// A time difference δt at a contact approached with normal speed v_n is a disagreement of
/// v_n·δt about where the surfaces are, so times are compared through it, which weights
/// grazing and slow (ill-conditioned) contacts correctly. Coordinates are ~0.06 m, so one ulp
/// is 7e-18 m = 2e-14 d; 1e-10 d = 3e-14 m leaves a factor 5000 for round-off and its
/// amplification over a frame interval, and is still 1e6 times below anything a scheduling
/// error (a missed or misplaced contact, a root off by more than round-off) would produce.
const GAP_TOLERANCE_D: Real = 1e-10;

/// The oracle's scene: the paper's container, physics and initial state (at rest, spread
/// uniformly, the paper's seed 1) with 200 disks, frames at `frames_per_cycle` per cycle from
/// t = 0.
fn oracle_scene(cycles: Real, frames_per_cycle: u32) -> Scene {
    let mut s = load_scene_str(BUILTIN_ORIGIN, PAPER_SCENE, &[]).expect("the built-in scene loads");
    assert_eq!((s.container.width_d, s.container.height_d), (200.0, 100.0));
    assert_eq!(s.drive, model::Drive::Sine { frequency_hz: 20.0, gamma: 4.0 });
    assert_eq!(s.restitution, model::Restitution::Paper { b: 2.2, alpha: 0.75, e: 0.75, v0_m_s: None });
    assert_eq!(s.rotation, model::Rotation::Rough { delta: 0.28, walls: model::WallTangential::Reverse });
    s.name = "oracle".into();
    assert_eq!((s.disks.velocities, s.seed), (InitialVelocities::Rest, 1));
    s.disks.count = N;
    s.run = model::Run { transient_cycles: 0.0, cycles, max_events: None, checkpoint_every_cycles: None };
    s.sampling = model::Sampling { frames_per_period: frames_per_cycle, period_cycles: 1 };
    // The pure model, without the TC regularisation (the reference does not implement it).
    s.collapse.response = Some(model::CollapseResponse::Stop);
    s.resting.speed_m_s = 0.0;
    let issues: Vec<String> = validate(&s).into_iter().map(|i| format!("{}: {}", i.path, i.message)).collect();
    assert!(issues.is_empty(), "{issues:?}");
    s
}

/// Records every collision, and at every frame its time, the number of collisions before
/// it, its energy and (while `keep_states`) the full state.
struct Recorder {
    events: Vec<Recorded>,
    frames: Vec<(Real, usize)>,
    energies: Vec<Real>,
    states: Vec<Vec<DiskState>>,
    keep_states: bool,
    disk: DiskProperties,
    gravity: Real,
}

impl Recorder {
    fn new(scene: &Scene, keep_states: bool) -> Self {
        let delta = match scene.rotation {
            model::Rotation::Off => None,
            model::Rotation::Rough { delta, .. } => Some(delta),
        };
        Recorder {
            events: Vec::new(),
            frames: Vec::new(),
            energies: Vec::new(),
            states: Vec::new(),
            keep_states,
            disk: DiskProperties::new(scene.disks.diameter_m, scene.disks.mass_kg, delta),
            gravity: scene.gravity_m_s2,
        }
    }
}

impl Observer for Recorder {
    fn collision(&mut self, e: &CollisionEvent) {
        self.events.push(Recorded { time: e.time, kind: e.kind, normal_speed: e.normal_speed });
    }

    fn frame(&mut self, f: &Frame<'_>) {
        self.frames.push((f.time, self.events.len()));
        let energy = (0..f.positions.len())
            .map(|i| self.disk.energy(f.positions[i].y, f.velocities[i], f.spins[i], self.gravity))
            .sum();
        self.energies.push(energy);
        if self.keep_states {
            self.states.push((0..f.positions.len()).map(|i| (f.positions[i], f.velocities[i], f.spins[i])).collect());
        }
    }
}

/// The oracle's scene with smooth walls.
fn smooth_walls(mut scene: Scene) -> Scene {
    scene.rotation = model::Rotation::Rough { delta: 0.28, walls: model::WallTangential::Smooth };
    scene
}

/// The scene of the Reverse-walls comparison, with its seed.
fn reverse_walls_comparison() -> Scene {
    let mut scene = oracle_scene(CYCLES_EXACT, FRAMES_PER_CYCLE);
    scene.seed = REVERSE_WALLS_SEED;
    scene
}

fn run_engine(scene: &Scene, keep_states: bool) -> (Report, Recorder) {
    let mut recorder = Recorder::new(scene, keep_states);
    let report = simulate(scene, &Options::default(), &mut recorder);
    (report, recorder)
}

/// The disks taking part in a collision (pairs order-insensitive).
fn disks(kind: CollisionKind) -> (usize, Option<usize>) {
    match kind {
        CollisionKind::Pair(i, j) => (i.min(j), Some(i.max(j))),
        CollisionKind::LeftWall(i) | CollisionKind::RightWall(i) | CollisionKind::Bottom(i) | CollisionKind::Lid(i) => {
            (i, None)
        }
    }
}

fn same_collision(a: CollisionKind, b: CollisionKind) -> bool {
    std::mem::discriminant(&a) == std::mem::discriminant(&b) && disks(a) == disks(b)
}

fn share_a_disk(a: CollisionKind, b: CollisionKind) -> bool {
    let ((a0, a1), (b0, b1)) = (disks(a), disks(b));
    a0 == b0 || Some(a0) == b1 || a1 == Some(b0) || (a1.is_some() && a1 == b1)
}

/// What the event-by-event comparison found.
#[derive(Debug, Default)]
struct Agreement {
    compared: usize,
    max_dt: Real,
    /// Largest v_n·|δt|, in d.
    max_gap_d: Real,
    /// Events the reference executed in another order, being simultaneous to round-off.
    reordered: usize,
}

/// Compares one stretch of engine collisions with the reference's, event by event.
///
/// Simultaneous events: two collisions of disjoint disks that fall within each other's time
/// tolerance may come out in either order (their times differ by less than round-off can
/// tell, and they commute). Such a reordering is accepted and counted; any other difference
/// of kind, disks or time is an error.
fn compare(
    engine: &[Recorded],
    reference: &[Recorded],
    d: Real,
    first: usize,
    found: &mut Agreement,
) -> Result<(), String> {
    let mut reference = reference.to_vec();
    let context = |k: usize, reference: &[Recorded]| {
        let lines: Vec<String> = (k.saturating_sub(2)..(k + 3).min(engine.len().max(reference.len())))
            .map(|m| format!("  #{}: engine {:?} | reference {:?}", first + m, engine.get(m), reference.get(m)))
            .collect();
        lines.join("\n")
    };
    for (k, e) in engine.iter().enumerate() {
        let tolerance = |r: &Recorded| GAP_TOLERANCE_D * d / e.normal_speed.max(r.normal_speed);
        if !reference.get(k).is_some_and(|r| same_collision(e.kind, r.kind)) {
            // A simultaneous event of disjoint disks executed earlier by the reference?
            let swap = (k + 1..reference.len())
                .take_while(|&m| (reference[m].time - e.time).abs() <= tolerance(&reference[m]))
                .find(|&m| same_collision(e.kind, reference[m].kind))
                .filter(|&m| reference[k..m].iter().all(|r| !share_a_disk(r.kind, e.kind)));
            match swap {
                Some(m) => {
                    reference[k..=m].rotate_right(1);
                    found.reordered += 1;
                }
                None => return Err(format!("collision #{} differs:\n{}", first + k, context(k, &reference))),
            }
        }
        let r = &reference[k];
        let dt = (e.time - r.time).abs();
        let gap = e.normal_speed.max(r.normal_speed) * dt / d;
        if gap > GAP_TOLERANCE_D {
            return Err(format!(
                "collision #{} at a time {dt:.3e} s off (gap disagreement {gap:.3e} d, normal speed {:.3e} m/s):\n{}",
                first + k,
                e.normal_speed,
                context(k, &reference)
            ));
        }
        found.max_dt = found.max_dt.max(dt);
        found.max_gap_d = found.max_gap_d.max(gap);
        found.compared += 1;
    }
    if reference.len() > engine.len() {
        return Err(format!(
            "the reference has {} more collisions:\n{}",
            reference.len() - engine.len(),
            context(engine.len(), &reference)
        ));
    }
    Ok(())
}

/// Largest differences between two states: positions (in d), velocities and surface speeds
/// r·ω (in m/s).
fn state_difference(a: &[DiskState], b: &[DiskState], d: Real) -> (Real, Real) {
    let mut dp: Real = 0.0;
    let mut dv: Real = 0.0;
    for (x, y) in a.iter().zip(b) {
        dp = dp.max((x.0 - y.0).norm() / d);
        dv = dv.max((x.1 - y.1).norm()).max(0.5 * d * (x.2 - y.2).abs());
    }
    (dp, dv)
}

/// Peak plate speed A ω of the scene, the natural velocity scale.
fn plate_speed(scene: &Scene) -> Real {
    match scene.drive {
        model::Drive::Sine { frequency_hz, gamma } => {
            gamma * scene.gravity_m_s2 / (2.0 * std::f64::consts::PI * frequency_hz)
        }
        model::Drive::Fixed { .. } => 1.0,
    }
}

/// Runs the engine with frames every 1/`FRAMES_PER_CYCLE` cycle and checks every collision
/// between two frames against the reference restarted at the first of them, and the state
/// at the second; returns the number of collisions compared.
///
/// States must agree to 10 × the per-event gap tolerance in position (1e-9 d) and to 1e-9 of
/// the peak plate speed in velocity and surface speed: an interval holds ~10 collisions, each
/// allowed that disagreement, passed on through impulses of the order of the approach speed.
///
/// The run must not use the engine's corner rule, which the reference does not have (see the
/// module doc).
fn check_collision_by_collision(scene: &Scene) -> usize {
    let d = scene.disks.diameter_m;
    let seed = scene.seed;
    let (report, engine) = run_engine(scene, true);
    assert_eq!(
        report.scheme.counters.corner,
        0,
        "seed {seed}: the engine used its corner rule, which the reference does not have, so this run cannot be \
         compared one by one (see the module doc); it ended with: {}",
        report.scheme.stop.describe()
    );
    let mut found = Agreement::default();
    let mut max_state: (Real, Real) = (0.0, 0.0);
    let mut reference_totals = (0, 0);
    let mut failures = Vec::new();
    // A stall (see the module doc) falls after the last frame: its interval is not compared.
    for k in 0..engine.frames.len() - 1 {
        let ((t0, first), (t1, end)) = (engine.frames[k], engine.frames[k + 1]);
        let mut reference = reference_at(scene, t0, &engine.states[k]);
        let mut executed = Vec::new();
        reference.run(t1, usize::MAX, &[], &mut executed, &mut Vec::new());
        let stats = reference.stats();
        assert_eq!(stats.stalled_at, None, "seed {seed}: the reference stalled in frame interval {k}");
        reference_totals = (reference_totals.0 + stats.receding, reference_totals.1 + stats.rechecks);
        if let Err(e) = compare(&engine.events[first..end], &executed, d, first, &mut found) {
            failures.push(format!("seed {seed}, frame interval {k} ({t0:.6} s to {t1:.6} s): {e}"));
        }
        let (dp, dv) = state_difference(&reference.state(), &engine.states[k + 1], d);
        if dp > 10.0 * GAP_TOLERANCE_D || dv > 1e-9 * plate_speed(scene) {
            failures.push(format!(
                "seed {seed}, frame interval {k} ({t0:.6} s to {t1:.6} s): states at the end differ by {dp:.3e} d in \
                 position, {dv:.3e} m/s in velocity"
            ));
        }
        max_state = (dp.max(max_state.0), dv.max(max_state.1));
    }
    eprintln!(
        "{:?}, seed {seed}: engine {} collisions, {} ({:?}); reference over {} frame intervals (receding {}, \
         re-checks {})",
        scene.rotation,
        report.scheme.counters.collisions(),
        report.scheme.stop.describe(),
        report.scheme.counters,
        engine.frames.len() - 1,
        reference_totals.0,
        reference_totals.1
    );
    eprintln!(
        "  compared {} collisions: largest |dt| {:.3e} s, largest v_n·|dt| {:.3e} d, {} reordered as simultaneous; \
         states at the next frame agree within {:.3e} d in position, {:.3e} m/s in velocity",
        found.compared, found.max_dt, found.max_gap_d, found.reordered, max_state.0, max_state.1
    );
    assert!(
        failures.is_empty(),
        "seed {seed}: {} disagreements over {} frame intervals; the first ones:\n{}",
        failures.len(),
        engine.frames.len() - 1,
        failures[..failures.len().min(3)].join("\n")
    );
    assert!(
        found.compared >= COMPARED,
        "seed {seed}: only {} collisions compared; the engine run ended with: {}",
        found.compared,
        report.scheme.stop.describe()
    );
    found.compared
}

/// Walls Reverse, with the seed whose run meets no corner (see the module doc).
#[test]
fn engine_matches_the_all_pairs_reference_collision_by_collision() {
    check_collision_by_collision(&reverse_walls_comparison());
}

/// Smooth walls, where no seed is special: three of them.
#[test]
fn engine_matches_the_all_pairs_reference_collision_by_collision_smooth_walls() {
    for seed in SMOOTH_WALLS_SEEDS {
        let mut scene = smooth_walls(oracle_scene(CYCLES_EXACT, FRAMES_PER_CYCLE));
        scene.seed = seed;
        check_collision_by_collision(&scene);
    }
}

/// Drive cycles before the statistics window: ≥ 1e4 collisions, the one-by-one span.
const STATS_START_CYCLES: usize = 24;
/// Cycles in the statistics window (~480 collisions per cycle: ≥ 1e5 collisions).
const STATS_CYCLES: usize = 230;
/// Cycles per block of the batch-means error estimate (long against the bed's memory, which
/// the free runs show is a few hundred collisions, i.e. about one cycle).
const BLOCK_CYCLES: usize = 10;
/// Allowed difference of a statistic, in standard deviations of that difference. 4 rather
/// than 3 because 6 statistics are tested at once (family-wise false-alarm rate ~4e-4).
const SIGMAS: Real = 4.0;

/// Which statistic a collision counts for: pairs, side walls, plate, lid.
fn kind_index(kind: CollisionKind) -> usize {
    match kind {
        CollisionKind::Pair(..) => 0,
        CollisionKind::LeftWall(_) | CollisionKind::RightWall(_) => 1,
        CollisionKind::Bottom(_) => 2,
        CollisionKind::Lid(_) => 3,
    }
}

/// Collisions per kind in each block of the window.
fn block_counts(events: &[Recorded], period: Real) -> Vec<[Real; 4]> {
    let mut blocks = vec![[0.0; 4]; STATS_CYCLES / BLOCK_CYCLES];
    for e in events {
        let cycle = (e.time / period).floor() as usize;
        if (STATS_START_CYCLES..STATS_START_CYCLES + STATS_CYCLES).contains(&cycle) {
            blocks[(cycle - STATS_START_CYCLES) / BLOCK_CYCLES][kind_index(e.kind)] += 1.0;
        }
    }
    blocks
}

/// Sample mean and variance.
fn mean_var(xs: impl Iterator<Item = Real> + Clone) -> (Real, Real) {
    let n = xs.clone().count() as Real;
    let mean = xs.clone().sum::<Real>() / n;
    (mean, xs.map(|x| (x - mean).powi(2)).sum::<Real>() / (n - 1.0))
}

/// Length of the prefix on which two free runs agree one by one (kinds, disks, gap tolerance).
fn agreeing_prefix(engine: &[Recorded], reference: &[Recorded], d: Real) -> usize {
    engine
        .iter()
        .zip(reference)
        .take_while(|(e, r)| {
            same_collision(e.kind, r.kind)
                && e.normal_speed.max(r.normal_speed) * (e.time - r.time).abs() <= GAP_TOLERANCE_D * d
        })
        .count()
}

#[test]
fn engine_and_reference_statistics_agree_over_1e5_collisions() {
    let cycles = STATS_START_CYCLES + STATS_CYCLES;
    // One frame per cycle: energies at phase 0.
    let scene = smooth_walls(oracle_scene(cycles as Real, 1));
    let d = scene.disks.diameter_m;
    let period = scene.drive.period_s();
    let end_time = cycles as Real * period;
    let (report, engine) = run_engine(&scene, false);
    assert_eq!(report.scheme.stop, Stop::Completed);
    let mut reference = reference_for(&scene);
    let frame_times: Vec<Real> = engine.frames.iter().map(|f| f.0).collect();
    let (mut events, mut energies) = (Vec::new(), Vec::new());
    reference.run(end_time, usize::MAX, &frame_times, &mut events, &mut energies);
    let stats = reference.stats();
    assert_eq!(stats.stalled_at, None);
    assert_eq!(reference.now(), end_time);
    assert_eq!(energies.len(), engine.energies.len());
    eprintln!(
        "seed {}: engine {} collisions; reference {} collisions ({stats:?}); the free runs agree one by one for \
         the first {} collisions",
        scene.seed,
        engine.events.len(),
        events.len(),
        agreeing_prefix(&engine.events, &events, d)
    );

    // The reference's own energy ledger closes (a check of the reference).
    let initial = energies[0].1;
    let ledger = initial + stats.wall_work_j - stats.dissipated_j;
    let scale = initial.abs().max(stats.wall_work_j.abs()).max(stats.dissipated_j);
    assert!(
        (reference.energy() - ledger).abs() <= 1e-9 * scale,
        "reference ledger: {} vs {ledger}",
        reference.energy()
    );
    assert_eq!(initial, engine.energies[0], "same initial state");

    let (e_blocks, r_blocks) = (block_counts(&engine.events, period), block_counts(&events, period));
    let before = engine.events.iter().filter(|e| e.time < STATS_START_CYCLES as Real * period).count();
    let in_window: Real = e_blocks.iter().flatten().sum();
    assert!(before >= COMPARED && in_window >= 1e5, "{before} collisions before the window, {in_window} in it");
    let mut failures = Vec::new();
    let names = ["disk-disk", "side wall", "plate", "lid"];
    let window_s = STATS_CYCLES as Real * period;
    let blocks = e_blocks.len() as Real;
    for (k, name) in names.iter().enumerate() {
        let (me, ve) = mean_var(e_blocks.iter().map(|b| b[k]));
        let (mr, vr) = mean_var(r_blocks.iter().map(|b| b[k]));
        // The totals' difference has variance blocks · (ve + vr) (independent blocks).
        let ne: Real = e_blocks.iter().map(|b| b[k]).sum();
        let nr: Real = r_blocks.iter().map(|b| b[k]).sum();
        debug_assert!((ne - blocks * me).abs() < 1e-6 * ne.max(1.0) && (nr - blocks * mr).abs() < 1e-6 * nr.max(1.0));
        let sigma = (blocks * (ve + vr)).sqrt();
        eprintln!(
            "  {name:9}: engine {ne:6} ({:8.1}/s), reference {nr:6} ({:8.1}/s), difference {:+6} = {:+.2} σ \
             (σ = {sigma:.1} from {BLOCK_CYCLES}-cycle blocks; Poisson would give {:.1})",
            ne / window_s,
            nr / window_s,
            ne - nr,
            (ne - nr) / sigma,
            (ne + nr).sqrt()
        );
        if (ne - nr).abs() > SIGMAS * sigma {
            failures.push(format!("{name} collisions: engine {ne}, reference {nr}, σ {sigma:.1}"));
        }
    }

    // Energies at phase 0: window means (batch means again) and the energy at the end.
    let window = STATS_START_CYCLES..cycles;
    let block_means = |e: &[Real]| -> Vec<Real> {
        e[window.clone()].chunks(BLOCK_CYCLES).map(|c| c.iter().sum::<Real>() / c.len() as Real).collect()
    };
    let engine_energies: Vec<Real> = engine.energies.clone();
    let reference_energies: Vec<Real> = energies.iter().map(|e| e.1).collect();
    let (me, ve) = mean_var(block_means(&engine_energies).into_iter());
    let (mr, vr) = mean_var(block_means(&reference_energies).into_iter());
    let sigma_mean = ((ve + vr) / blocks).sqrt();
    eprintln!(
        "  energy at phase 0, window mean: engine {me:.6e} J, reference {mr:.6e} J, difference {:+.2} σ",
        (me - mr) / sigma_mean
    );
    if (me - mr).abs() > SIGMAS * sigma_mean {
        failures.push(format!("mean energy: engine {me:e}, reference {mr:e}, σ {sigma_mean:e}"));
    }
    // One sample each at the end (phase 0 again): the spread of single phase-0 samples.
    let (_, se) = mean_var(engine_energies[window.clone()].iter().copied());
    let (_, sr) = mean_var(reference_energies[window.clone()].iter().copied());
    let sigma_end = (se + sr).sqrt();
    let (fe, fr) = (report.ledger.final_j, reference.energy());
    eprintln!(
        "  energy at the end ({end_time} s): engine {fe:.6e} J, reference {fr:.6e} J, difference {:+.2} σ; \
         engine ledger error {:.1e}",
        (fe - fr) / sigma_end,
        report.ledger.ledger_error_rel
    );
    if (fe - fr).abs() > SIGMAS * sigma_end {
        failures.push(format!("final energy: engine {fe:e}, reference {fr:e}, σ {sigma_end:e}"));
    }
    assert!(failures.is_empty(), "statistics differ:\n{}", failures.join("\n"));
}

/// Everything observable of a run, bit for bit: the collisions (time, kind, normal speed),
/// the final state and the rest of the report.
type Fingerprint = (Vec<(u64, CollisionKind, u64)>, Vec<[u64; 5]>, String);

fn fingerprint(report: &Report, recorder: &Recorder) -> Fingerprint {
    let events = recorder.events.iter().map(|e| (e.time.to_bits(), e.kind, e.normal_speed.to_bits())).collect();
    let state = report
        .final_state
        .iter()
        .map(|(p, v, w)| [p.x.to_bits(), p.y.to_bits(), v.x.to_bits(), v.y.to_bits(), w.to_bits()])
        .collect();
    let summary = format!(
        "{:?} {:?} {:?} {:?} {:?}",
        report.scheme.stop,
        report.simulated_time.to_bits(),
        report.scheme.counters,
        report.ledger,
        report.max_overlap_d.to_bits()
    );
    (events, state, summary)
}

/// `simulate` (the production calendar) against `ScanCalendar`, and `HeapCalendar` too: the
/// same collisions (bit-identical times and speeds), the same final state, the same report.
#[test]
fn scan_calendar_reproduces_the_production_calendar_bit_for_bit() {
    let scenes =
        [reverse_walls_comparison(), smooth_walls(oracle_scene((STATS_START_CYCLES + STATS_CYCLES) as Real, 1))];
    for scene in &scenes {
        let (production, production_recorder) = run_engine(scene, false);
        assert!(production.scheme.counters.total >= 100_000);
        let expected = fingerprint(&production, &production_recorder);
        for (name, run) in [
            ("scan", simulate_with::<ScanCalendar> as fn(&Scene, &Options<'_>, &mut dyn Observer) -> Report),
            ("heap", simulate_with::<HeapCalendar>),
        ] {
            let mut recorder = Recorder::new(scene, false);
            let report = run(scene, &Options::default(), &mut recorder);
            let got = fingerprint(&report, &recorder);
            assert_eq!(got.0.len(), expected.0.len(), "{name}: collision counts differ");
            if let Some(k) = (0..got.0.len()).find(|&k| got.0[k] != expected.0[k]) {
                panic!(
                    "{name}: collision #{k} differs: {:?} vs production {:?}",
                    recorder.events[k], production_recorder.events[k]
                );
            }
            assert!(got.1 == expected.1, "{name}: final states differ");
            assert_eq!(got.2, expected.2, "{name}: reports differ");
            assert!(recorder.energies == production_recorder.energies, "{name}: frame energies differ");
        }
        eprintln!(
            "{:?}, seed {}: {} events ({} collisions), {}: the same with scan and heap",
            scene.rotation,
            scene.seed,
            production.scheme.counters.total,
            production.scheme.counters.collisions(),
            production.scheme.stop.describe()
        );
    }
}

/// Reproduces the module doc's account of seeds 1, 2 and 3 in the Reverse-walls scene: before
/// 1e4 collisions the engine uses its corner rule, and the reference, restarted from the
/// engine's frame before that, agrees with it one by one up to a disk's collision with a
/// corner's surface (where the engine's corner rule and the reference's tangential reversal
/// part them), then is trapped: that disk alternating between a side wall and the plate (or
/// the lid) at one instant, while the engine goes on. Ignored because it documents why the
/// Reverse-walls comparison keeps seed 8, not a regression.
#[test]
#[ignore]
fn corner_trap_is_in_the_reference_where_the_engine_uses_its_corner_rule() {
    for seed in [1, 2, 3] {
        let mut scene = oracle_scene(CYCLES_EXACT, FRAMES_PER_CYCLE);
        scene.seed = seed;
        let d = scene.disks.diameter_m;
        let (report, engine) = run_engine(&scene, true);
        assert!(report.scheme.counters.corner > 0, "seed {seed}: {:?}", report.scheme.counters);
        let mut found = Agreement::default();
        let (k, executed) = (0..engine.frames.len() - 1)
            .find_map(|k| {
                let ((t0, first), (t1, end)) = (engine.frames[k], engine.frames[k + 1]);
                let mut reference = reference_at(&scene, t0, &engine.states[k]);
                let mut executed = Vec::new();
                reference.run(t1, usize::MAX, &[], &mut executed, &mut Vec::new());
                if reference.stats().stalled_at.is_some() {
                    return Some((k, executed));
                }
                let agree = compare(&engine.events[first..end], &executed, d, first, &mut found);
                agree.unwrap_or_else(|e| panic!("seed {seed}, frame interval {k}: {e}"));
                None
            })
            .unwrap_or_else(|| {
                panic!("seed {seed}: the reference was never trapped: {}", report.scheme.stop.describe())
            });
        let last = &executed[executed.len() - 4..];
        let (disk, _) = disks(last[0].kind);
        let wall =
            |kind: CollisionKind| matches!(kind, CollisionKind::LeftWall(i) | CollisionKind::RightWall(i) if i == disk);
        let surface =
            |kind: CollisionKind| matches!(kind, CollisionKind::Bottom(i) | CollisionKind::Lid(i) if i == disk);
        assert!(
            last.iter().all(|e| wall(e.kind) || surface(e.kind))
                && last.windows(2).all(|w| wall(w[0].kind) != wall(w[1].kind)),
            "seed {seed}: not a corner trap: {last:?}"
        );
        let trapped_at = last[3].time;
        // In that interval the two agree up to the trapped disk's corner collision, the
        // engine's corner rule and the reference's tangential reversal part them there.
        let ((_, first), (_, end)) = (engine.frames[k], engine.frames[k + 1]);
        let ours = &engine.events[first..end];
        let agreed = agreeing_prefix(ours, &executed, d);
        let of_disk = |e: &&Recorded| disks(e.kind).0 == disk || disks(e.kind).1 == Some(disk);
        let corner = ours[..agreed].iter().rev().find(of_disk).copied();
        assert!(
            corner.is_some_and(|c| (wall(c.kind) || surface(c.kind)) && c.time <= trapped_at),
            "seed {seed}: the last agreed collision of disk {disk} is {corner:?}, not one with the corner"
        );
        let next: Vec<Recorded> = ours[agreed..].iter().filter(of_disk).take(2).copied().collect();
        assert!(engine.events.last().is_some_and(|e| e.time > trapped_at), "seed {seed}: the engine stopped there");
        let at = |i: usize| report.final_state[i].0 / d;
        let stop = match report.scheme.stop {
            Stop::Pinned { disk, .. } => {
                format!("{} (disk {disk} at {:.3?} d)", report.scheme.stop.describe(), at(disk))
            }
            _ => report.scheme.stop.describe(),
        };
        eprintln!(
            "seed {seed}: {} collisions agree up to frame interval {k}, and {agreed} in it, the last of disk {disk} \
             (at {:.3?} d) {corner:?}; the engine goes on with {next:?}, the reference is trapped at \
             t = {trapped_at:.9} s ({:?}); the engine used its corner rule {} times and ended with: {stop}",
            found.compared,
            engine.states[k][disk].0 / d,
            last.iter().map(|e| e.kind).collect::<Vec<_>>(),
            report.scheme.counters.corner,
        );
    }
}
