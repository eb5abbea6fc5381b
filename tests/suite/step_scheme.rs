//! The paper's time-driven scheme (`vibrobed::step`) against closed forms, against its own error
//! model, and against the event engine's frame times: isolated collisions are exact at any step,
//! the errors come only from disks that would need more than one collision in a step, and the
//! scheme counts them.

use vibrobed::event::{Options, simulate};
use vibrobed::math::{Real, Vec2};
use vibrobed::observer::{CollisionEvent, CollisionKind, Frame, Observer, Silent};
use vibrobed::scene::Scene;
use vibrobed::scene::load::load_scene;
use vibrobed::step::{StepOptions, StepReport, StepStop, simulate_step};

const D: Real = 3.0e-4;
const G: Real = 9.81;

/// The built-in paper scene with `sets` applied (through the same overrides as `--set`).
fn scene(sets: &[&str]) -> Scene {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    load_scene(None, &sets).expect("valid scene")
}

/// A fixed container without rotation, constant restitution, no transient: `extra` adds the rest.
fn fixed_box(extra: &[&str]) -> Scene {
    let mut sets = vec!["drive=Fixed(period_s: 0.01)", "rotation=Off", "run.transient_cycles=0"];
    sets.extend_from_slice(extra);
    scene(&sets)
}

#[derive(Default)]
struct Log {
    collisions: Vec<CollisionEvent>,
    frames: Vec<(Real, Real, Vec<Vec2>, Vec<Vec2>)>,
}

impl Observer for Log {
    fn collision(&mut self, event: &CollisionEvent) {
        self.collisions.push(*event);
    }
    fn frame(&mut self, frame: &Frame<'_>) {
        self.frames.push((frame.time, frame.plate_height, frame.positions.to_vec(), frame.velocities.to_vec()));
    }
}

fn run(scene: &Scene, dt: Real) -> (StepReport, Log) {
    let mut log = Log::default();
    let report = simulate_step(scene, dt, &StepOptions::default(), &mut log);
    (report, log)
}

/// A disk dropped from rest with its centre h above the contact level on a fixed floor with
/// constant e bounces at t_1 = sqrt(2h/g), t_{k+1} = t_k + 2 e^k v_1/g (v_1 = g t_1), and comes
/// to rest at t_∞ = t_1 (1 + e)/(1 − e) after infinitely many bounces.
///
/// (a) The scheme predicts each contact within the step and collides at the predicted time, so
/// every bounce whose flight is longer than two steps is exact to round-off, for every dt.
/// (b) What converges with dt is the end: once the flights are shorter than a step the disk can
/// bounce only once per step. It then settles into a fixed point of the step map (at each
/// step's start it is below the floor moving down at v* = g dt/(1 + e), collides at τ = 0,
/// rises with e v* and falls g dt in the step), in which it sinks by g dt² (1 − e)/(2(1 + e))
/// per step: the error of the height at a fixed time T > t_∞ is of first order,
/// ≈ g dt (1 − e)/(2(1 + e)) (T − t_∞). Measured (e = 0.5, T = 0.5 s, t_∞ = 0.0723 s), height
/// error in d: dt = 1e-4 s: 2.3315e-1, 5e-5: 1.1656e-1, 2.5e-5: 5.8276e-2, 1.25e-5: 2.9137e-2;
/// observed order 1.000 between each pair; each within 0.03 % of the sinking model. The test
/// asserts an order ≥ 0.9 between successive dt and the model within 2 %.
#[test]
fn dropped_disk_bounces_exactly_and_settles_with_first_order_error() {
    let e: Real = 0.5;
    let z0_d = 10.0;
    let end = 0.5;
    let scene = fixed_box(&[
        "restitution=Constant(0.5)",
        "container.width_d=10",
        "container.height_d=20",
        "disks.placement=List([(x_d: 5.0, z_d: 10.0)])",
        "run.cycles=50",
    ]);
    let h = (z0_d - 0.5) * D;
    let t1 = (2.0 * h / G).sqrt();
    let v1 = G * t1;
    let t_rest = t1 * (1.0 + e) / (1.0 - e);
    let mut errors = Vec::new();
    for dt in [1e-4, 5e-5, 2.5e-5, 1.25e-5] {
        let (report, log) = run(&scene, dt);
        assert_eq!(report.scheme.stop, StepStop::Completed);
        assert!((report.simulated_time - end).abs() < 1e-12);
        // (a) Every bounce with a flight longer than two steps, against the closed form.
        let mut t = t1;
        let mut checked = 0;
        for (k, bounce) in log.collisions.iter().enumerate() {
            let speed = e.powi(k as i32) * v1;
            let flight = 2.0 * speed * e / G;
            assert!(matches!(bounce.kind, CollisionKind::Bottom(0)));
            assert!((bounce.time - t).abs() <= 1e-12 * t, "dt {dt}: bounce {k} at {} expected {t}", bounce.time);
            assert!((bounce.normal_speed - speed).abs() <= 1e-12 * v1, "dt {dt}: bounce {k} speed");
            checked += 1;
            if flight < 2.0 * dt {
                break;
            }
            t += flight;
        }
        assert!(checked >= 8, "dt {dt}: only {checked} exact bounces");
        // (b) The height at the end against rest on the floor (centre at r).
        let z = report.final_state[0].0.y;
        let error = (0.5 * D - z).abs();
        let model = G * dt * (1.0 - e) / (2.0 * (1.0 + e)) * (end - t_rest);
        eprintln!(
            "dt {dt:e}: height error {:.4e} d, sinking model {:.4e} d, {} bounces, deepest overlap {:.3e} d",
            error / D,
            model / D,
            report.scheme.collisions.plate,
            report.max_overlap_d
        );
        assert!((error - model).abs() <= 0.02 * model, "dt {dt}: error {error:e} vs model {model:e}");
        assert!(z < 0.5 * D, "the settled disk sinks into the floor");
        assert!(report.scheme.container_overlaps > 0 && report.max_overlap_d > 0.0);
        // Round-off of ~4·10⁴ free-flight steps, relative to the initial energy.
        assert!(report.ledger.ledger_error_rel <= 1e-10, "{:?}", report.ledger);
        errors.push(error);
    }
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        eprintln!("observed order {order:.4}");
        assert!(order >= 0.9, "order {order} from errors {errors:?}");
    }
}

/// Elastic (e = 1) gases without gravity: the scheme's own collisions keep the energy to
/// round-off (rough disks, spins included: e_s = 1 and e_w = 1 lose nothing), and the momentum
/// of smooth disks in a walled box changes only at the walls: the sum of the wall impulses
/// ±2 m g_n reproduces it. In a fully periodic box it does not change at all.
#[test]
fn elastic_gas_keeps_energy_and_momentum_changes_only_at_walls() {
    let common = [
        "gravity_m_s2=0",
        "restitution=Constant(1.0)",
        "container.width_d=40",
        "container.height_d=40",
        "disks.count=400",
        "disks.velocities=RandomDirection(0.5)",
        "run.cycles=3",
    ];
    // Rough disks: energy only.
    let mut sets = common.to_vec();
    sets.push("rotation=Rough(delta: 0.28, walls: Reverse)");
    let (report, _) = run(&fixed_box(&sets), 2e-5);
    let ledger = report.ledger;
    assert!(report.scheme.collisions.disk_disk > 5_000, "{:?}", report.scheme.collisions);
    assert_eq!((ledger.dissipated_j, ledger.wall_work_j), (0.0, 0.0));
    let drift = (ledger.final_j - ledger.initial_j).abs() / ledger.initial_j;
    assert!(drift <= 1e-12, "energy drift {drift:e}");
    assert!(ledger.ledger_error_rel <= 1e-12);

    // Smooth disks in a walled box: momentum from the wall impulses.
    let scene = fixed_box(&common);
    let mass = scene.disks.mass_kg;
    let initial = vibrobed::scene::initial::initial_disks(&scene);
    let (report, log) = run(&scene, 2e-5);
    let before: Vec2 = initial.iter().map(|k| k.velocity * mass).sum();
    let after: Vec2 = report.final_state.iter().map(|s| s.1 * mass).sum();
    let mut impulses = Vec2::zeros();
    for c in &log.collisions {
        let j = 2.0 * mass * c.normal_speed;
        impulses += match c.kind {
            CollisionKind::LeftWall(_) => Vec2::new(j, 0.0),
            CollisionKind::RightWall(_) => Vec2::new(-j, 0.0),
            CollisionKind::Bottom(_) => Vec2::new(0.0, j),
            CollisionKind::Lid(_) => Vec2::new(0.0, -j),
            CollisionKind::Pair(_, _) => Vec2::zeros(),
        };
    }
    assert!(
        report.scheme.collisions.side_wall > 100 && report.scheme.collisions.plate + report.scheme.collisions.lid > 100
    );
    let scale = mass * 0.5 * 400.0;
    assert!((after - before - impulses).norm() <= 1e-12 * scale, "{before:?} + {impulses:?} vs {after:?}");
    let drift = (report.ledger.final_j - report.ledger.initial_j).abs() / report.ledger.initial_j;
    assert!(drift <= 1e-12, "energy drift {drift:e}");

    // Fully periodic: no walls, the momentum stays.
    let mut sets = common.to_vec();
    sets.extend_from_slice(&["container.sides=Periodic", "bottom=Periodic"]);
    let scene = fixed_box(&sets);
    let (report, _) = run(&scene, 2e-5);
    let after: Vec2 = report.final_state.iter().map(|s| s.1 * mass).sum();
    assert_eq!(report.scheme.collisions.total(), report.scheme.collisions.disk_disk);
    assert!((after - before).norm() <= 1e-12 * scale, "{before:?} → {after:?}");
    assert!(report.ledger.ledger_error_rel <= 1e-12);
    for (p, _, _) in &report.final_state {
        assert!(p.x >= 0.0 && p.x < 40.0 * D && p.y >= 0.0 && p.y < 40.0 * D, "{p:?} left the box");
    }
}

/// Two disks 4 d apart (centres) approach head-on at 0.1 m/s each: they touch when the gap of
/// 3 d has closed, at t_c = 3 d / 0.2 m/s = 4.5 ms, in the middle of the fifth 1 ms step, and
/// leave with ∓e · 0.1 m/s. Every frame (every 10 µs) sits on the closed-form trajectories, also
/// those inside the step of the collision, and the frames come at exactly the event engine's
/// times.
#[test]
fn head_on_pair_collides_at_the_closed_form_time_and_frames_follow_it() {
    let e = 0.8;
    let scene = fixed_box(&[
        "gravity_m_s2=0",
        "restitution=Constant(0.8)",
        "container.width_d=10",
        "container.height_d=10",
        "disks.placement=List([(x_d: 3.0, z_d: 5.0, vx_m_s: 0.1), (x_d: 7.0, z_d: 5.0, vx_m_s: -0.1)])",
        "run.cycles=1",
        "sampling.frames_per_period=1000",
        "sampling.period_cycles=1",
    ]);
    let (report, log) = run(&scene, 1e-3);
    let tc = 3.0 * D / 0.2;
    assert_eq!(report.scheme.collisions.disk_disk, 1);
    assert_eq!(report.scheme.collisions.total(), 1);
    let hit = log.collisions[0];
    assert_eq!(hit.kind, CollisionKind::Pair(0, 1));
    assert!((hit.time - tc).abs() <= 1e-15, "{} vs {tc}", hit.time);
    assert!((hit.normal_speed - 0.2).abs() <= 1e-15);
    let x_left = |t: Real| if t <= tc { 3.0 * D + 0.1 * t } else { 4.5 * D - e * 0.1 * (t - tc) };
    let v_left = |t: Real| if t <= tc { 0.1 } else { -e * 0.1 };
    assert_eq!(log.frames.len(), 1000);
    for (t, _, positions, velocities) in &log.frames {
        assert!((positions[0].x - x_left(*t)).abs() <= 1e-15, "frame at {t}: {:?}", positions[0]);
        assert!((positions[1].x - (10.0 * D - x_left(*t))).abs() <= 1e-15, "frame at {t}");
        assert_eq!(positions[0].y, 5.0 * D);
        if (t - tc).abs() > 1e-12 {
            assert!((velocities[0].x - v_left(*t)).abs() <= 1e-15, "frame at {t}: {:?}", velocities[0]);
        }
    }
    let (p, v, _) = report.final_state[0];
    assert!((p.x - x_left(0.01)).abs() <= 1e-15 && (v.x + e * 0.1).abs() <= 1e-15, "{p:?} {v:?}");
    assert_eq!((report.scheme.unprocessed_contacts, report.scheme.overlapping_pairs), (0, 0));
    assert!(report.max_overlap_d <= 1e-12);
    // The event engine takes its frames at the very same times (bit for bit) and sees the same.
    let mut event_log = Log::default();
    simulate(&scene, &Options::default(), &mut event_log);
    assert_eq!(event_log.frames.len(), log.frames.len());
    for (a, b) in log.frames.iter().zip(&event_log.frames) {
        assert_eq!(a.0.to_bits(), b.0.to_bits(), "frame times differ");
        assert!((a.2[0] - b.2[0]).norm() <= 1e-15);
    }
}

/// Newton's cradle in three steps: B rests at 10 d, A comes from 8.5 d and C from 11.7 d, both
/// at 0.1 m/s towards it. A meets B at 1.5 ms; B (now moving) meets C at 1.8 ms, and B, sent
/// back, meets A again at 2.1 ms; elastic and head-on, the velocities end as (−0.1, 0, 0.1).
///
/// With dt = 0.1 ms (not a divisor of those times) every contact has a step of its own: exact
/// times, nothing skipped, no overlap. With dt = 2.5 ms the first step finds both contacts of B
/// (A–B at 1.5 ms, B–C at 2.1 ms on the old trajectories): A–B wins, B–C is counted
/// unprocessed, B and C overlap at the step's end (0.47 d), collide at the next step's start,
/// which sends B back into A unseen: A and B overlap at the end of that step (0.5 d) and
/// collide at the start of the third. One unprocessed contact, two overlapping pairs, three
/// collisions, and the same final velocities.
#[test]
fn a_disk_meeting_two_partners_in_one_step_takes_the_first_and_the_rest_is_counted() {
    let scene = fixed_box(&[
        "gravity_m_s2=0",
        "restitution=Constant(1.0)",
        "container.width_d=30",
        "container.height_d=10",
        "disks.placement=List([(x_d: 8.5, z_d: 5.0, vx_m_s: 0.1), (x_d: 10.0, z_d: 5.0), (x_d: 11.7, z_d: 5.0, vx_m_s: -0.1)])",
        "run.cycles=1",
    ]);
    let (fine, log) = run(&scene, 1e-4 * 0.97);
    assert_eq!(fine.scheme.collisions.disk_disk, 3);
    assert_eq!((fine.scheme.unprocessed_contacts, fine.scheme.overlapping_pairs), (0, 0));
    assert!(fine.max_overlap_d <= 1e-12, "{}", fine.max_overlap_d);
    let times: Vec<Real> = log.collisions.iter().map(|c| c.time).collect();
    for (got, want) in times.iter().zip([1.5e-3, 1.8e-3, 2.1e-3]) {
        assert!((got - want).abs() <= 1e-15, "{times:?}");
    }
    let (coarse, log) = run(&scene, 2.5e-3);
    assert_eq!(coarse.scheme.collisions.disk_disk, 3, "{:?}", log.collisions);
    assert_eq!(coarse.scheme.unprocessed_contacts, 1);
    assert_eq!(coarse.scheme.overlapping_pairs, 2);
    assert!((coarse.max_overlap_d - 0.5).abs() < 1e-9, "{}", coarse.max_overlap_d);
    let pairs: Vec<CollisionKind> = log.collisions.iter().map(|c| c.kind).collect();
    assert_eq!(pairs, [CollisionKind::Pair(0, 1), CollisionKind::Pair(1, 2), CollisionKind::Pair(0, 1)]);
    assert_eq!((log.collisions[1].time, log.collisions[2].time), (2.5e-3, 5e-3), "at the steps' starts");
    for report in [&fine, &coarse] {
        let v: Vec<Real> = report.final_state.iter().map(|s| s.1.x).collect();
        assert_eq!(v, [-0.1, 0.0, 0.1]);
    }
}

/// Two disks 1 d from the left and right faces of a periodic box approach each other through
/// the face: centres 2 d apart across it, so they touch after (2 d − d)/(0.2 m/s).
#[test]
fn periodic_box_collides_across_the_face_at_the_closed_form_time() {
    let scene = fixed_box(&[
        "container.sides=Periodic",
        "bottom=Periodic",
        "gravity_m_s2=0",
        "restitution=Constant(1.0)",
        "container.width_d=10",
        "container.height_d=10",
        "disks.placement=List([(x_d: 1.0, z_d: 5.0, vx_m_s: -0.1), (x_d: 9.0, z_d: 5.0, vx_m_s: 0.1)])",
        "run.cycles=1",
    ]);
    let (report, log) = run(&scene, 3.3e-4);
    assert_eq!(report.scheme.collisions.total(), 1);
    assert!((log.collisions[0].time - D / 0.2).abs() <= 1e-15, "{}", log.collisions[0].time);
    assert_eq!(report.max_overlap_d, 0.0);
}

/// The paper's scene (2500 disks, Γ = 4, f = 20 Hz, the paper's restitution law, rough disks)
/// for one drive cycle (0.05 s) with dt = 1e-5 s: the ledger closes (collisions move energy only
/// into heat and wall work, free flight is exact), and frames come at the event engine's times.
/// The layer falling onto the plate already needs more than one collision per disk and step:
/// measured 4159 unprocessed contacts, 14 945 overlapping pair-steps, deepest overlap 0.029 d.
/// The bound 0.05 d is one and a half steps of the fastest approach in this cycle (a disk falls
/// at most 100 d, 0.77 m/s, onto a plate rising at 0.31 m/s: 1.1 m/s × 1e-5 s = 0.036 d).
#[test]
fn paper_scene_for_one_cycle_closes_its_ledger() {
    let scene = scene(&["run.transient_cycles=0", "run.cycles=1"]);
    let (report, log) = run(&scene, 1e-5);
    eprintln!("{:?}", report.scheme);
    assert_eq!(report.scheme.stop, StepStop::Completed);
    assert_eq!(report.scheme.steps, 5000);
    assert!(report.ledger.ledger_error_rel < 1e-9, "{:?}", report.ledger);
    assert!(report.ledger.dissipated_j > 0.0 && report.ledger.wall_work_j != 0.0);
    assert!(
        report.scheme.collisions.disk_disk > 10_000 && report.scheme.collisions.plate > 1_000,
        "{:?}",
        report.scheme.collisions
    );
    assert_eq!(report.scheme.frames, 25);
    let period: Real = 0.05;
    for (k, frame) in log.frames.iter().enumerate() {
        assert_eq!(frame.0.to_bits(), (period * 2.0 / 50.0 * k as Real).to_bits());
    }
    assert!(report.scheme.unprocessed_contacts > 0 && report.scheme.overlapping_pairs > 0, "the errors are counted");
    assert!(report.max_overlap_d < 0.05, "deepest overlap {} d", report.max_overlap_d);
}

/// Frames of a vibrated scene come at the event engine's times bit for bit, with the same plate
/// position, when the transient is not a whole number of frame spacings.
#[test]
fn frames_of_both_schemes_come_at_the_same_times() {
    let scene = scene(&[
        "disks.count=60",
        "container.width_d=20",
        "container.height_d=30",
        "run.transient_cycles=0.37",
        "run.cycles=2",
    ]);
    let mut step_log = Log::default();
    let report = simulate_step(&scene, 1e-5, &StepOptions::default(), &mut step_log);
    let mut event_log = Log::default();
    simulate(&scene, &Options::default(), &mut event_log);
    assert_eq!(report.scheme.frames, 50);
    assert_eq!(step_log.frames.len(), event_log.frames.len());
    for (a, b) in step_log.frames.iter().zip(&event_log.frames) {
        assert_eq!((a.0.to_bits(), a.1.to_bits()), (b.0.to_bits(), b.1.to_bits()));
    }
    let budget = simulate_step(&scene, 1e-5, &StepOptions { max_steps: Some(100), ..Default::default() }, &mut Silent);
    assert_eq!((budget.scheme.stop, budget.scheme.steps), (StepStop::StepBudget(100), 100));
    assert!((budget.simulated_time - 1e-3).abs() < 1e-15);
}
