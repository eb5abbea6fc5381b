//! Hard cases for the event engine: inelastic collapse onto a floor and in a column, a disk
//! chattering on a plate below takeoff, the three-disk collapse threshold of one dimension, a
//! dense elastic packing, grazing and near-tangent contacts, simultaneous collisions, disks that
//! start exactly touching, a disk travelling along a cell boundary, a violently shaken layer and
//! the paper's bottom corner.
//!
//! Every case must finish in a bounded number of events, with no overlap deeper than 1e-10 d
//! and with the energy ledger (initial + wall work − dissipated = final) closed to 1e-10 of the
//! energies in play. The bound is a runaway guard, not a wall-clock limit nor a count copied
//! from an earlier run: `common::budget::event_budget` derives it from the case's scene (its
//! frames and re-plans, and an allowance of events per disk per drive cycle that each case
//! argues from its physics and sets at least ten times what that physics needs).
//!
//! The structured-bottom cases (a corner hit head-on, the slot between a bump and a side wall,
//! the paper's model on the square-wave bottom) live beside the structure's other tests, in
//! `tests/suite/structured_bottom.rs` (`corner_hits_head_on_and_the_slot_at_the_wall_on_a_vibrating_plate`,
//! `paper_model_on_the_structured_bottom_with_200_disks`), with the same bounds.

use crate::common;

use common::budget::event_budget;
use common::event_runs::{Log, MAX_LEDGER_ERROR, assert_completed, assert_sound, disk, paper, run};
use common::reference::reference_for;
use vibrobed::event::Report;
use vibrobed::event::engine::Stop;
use vibrobed::math::{Real, Vec2};
use vibrobed::observer::CollisionKind;
use vibrobed::scene::model::*;

const D: Real = 3.0e-4;
const G: Real = 9.81;

/// Smooth disks listed one by one in a fixed container; gravity on, elastic, 10 frames per
/// "cycle" of 10 ms; the paper's defaults for everything else.
fn list_scene(list: Vec<DiskStart>, width_d: f64, height_d: f64, cycles: f64) -> Scene {
    Scene {
        name: "hard-case".into(),
        seed: 1,
        disks: Disks {
            count: list.len(),
            diameter_m: D,
            mass_kg: 1e-8,
            placement: Placement::List(list),
            velocities: InitialVelocities::Rest,
        },
        container: Container { width_d, height_d, sides: Sides::Walls },
        gravity_m_s2: G,
        drive: Drive::Fixed { period_s: 0.01 },
        bottom: Bottom::Flat,
        restitution: Restitution::Constant(1.0),
        rotation: Rotation::Off,
        run: Run { transient_cycles: 0.0, cycles, max_events: None, checkpoint_every_cycles: None },
        sampling: Sampling { frames_per_period: 10, period_cycles: 1 },
        // Everything else (collapse rules, bottom, options added later) as the paper's scene.
        ..paper(&[])
    }
}

// ---------------------------------------------------------------------------------------------
// 1. Collapse onto a fixed floor.

/// A disk dropped from rest with its centre h = 9.5 d above the contact level onto a fixed
/// floor with constant e = 0.5 bounces at t_1 = sqrt(2h/g), then at intervals 2 e^k v_1 / g
/// that sum to a finite time: the bounces accumulate at t_∞ = t_1 (1 + e)/(1 − e) = 3 t_1 =
/// 0.072 s (inelastic collapse onto the floor), after which the disk rests on it. The run goes
/// on to 1 s: the engine must get past t_∞ in a bounded number of events and leave the disk at
/// rest on the floor. It arrives at its k-th contact at e^k v_1 (v_1 = g t_1 = 0.24 m/s) and
/// rests once that is below the resting speed (1e-4 m/s): 12 bounces and the landing, each at
/// its closed-form time.
///
/// Budget: those 13 collisions and ~15 cell crossings (a fall of 9.5 d, then bounces lower
/// than that) are 0.3 events per cycle over the 100 cycles; the allowance is 5.
#[test]
fn disk_collapses_onto_a_fixed_floor() {
    let e = 0.5;
    let mut scene = list_scene(vec![disk(5.0, 10.0, 0.0, 0.0)], 10.0, 20.0, 100.0);
    scene.name = "floor collapse e = 0.5".into();
    scene.restitution = Restitution::Constant(e);
    let resting = scene.resting.speed_m_s;
    let budget = event_budget(&scene, 5);
    let (report, log) = run(scene, budget);
    assert_completed(&report, budget);
    let h = 9.5 * D;
    let t1 = (2.0 * h / G).sqrt();
    let bounces: Vec<_> = log.collisions.iter().filter(|c| matches!(c.kind, CollisionKind::Bottom(0))).collect();
    // Contacts k = 0, 1, ... at e^k v_1 until the first below the resting speed, which lands.
    let contacts = ((resting / (G * t1)).ln() / e.ln()).ceil() as usize + 1;
    assert_eq!(bounces.len(), contacts, "{:?}", report.scheme.counters);
    assert_eq!(report.scheme.counters.landing, 1, "{:?}", report.scheme.counters);
    let mut t = t1;
    for (k, bounce) in bounces.iter().take(20).enumerate() {
        assert!((bounce.time - t).abs() <= 1e-12 * t, "bounce {k} at {} s, expected {t} s", bounce.time);
        t += 2.0 * e.powi(k as i32 + 1) * t1; // 2 e^(k+1) v_1 / g with v_1 = g t_1
    }
    let (position, velocity, _) = report.final_state[0];
    assert!((position.y / D - 0.5).abs() <= 1e-10, "final height {} d", position.y / D);
    assert!(velocity.norm() <= 1e-10 * G * t1, "final velocity {velocity:?}");
}

// ---------------------------------------------------------------------------------------------
// 2. Below takeoff.

/// A disk resting on a plate vibrated at Γ = 0.8 (f = 20 Hz), with the paper's restitution
/// (e(v) → 1 as v → 0) and rough walls: the plate's acceleration never exceeds g, so a
/// perfectly inelastic disk would ride it; this one is knocked up by the plate's first push
/// (the plate moves up at its peak speed A ω = 6.2 cm/s at t = 0), then chatters on the plate
/// with bounces that must stay small, and comes to rest on it (resting contact). 20 cycles
/// (1 s).
///
/// Budget: below v_0 = sqrt(g d) the law is e(v) = 1 − B v^α (B = 2.2, α = 0.75), so a bounce
/// sequence adds α B to v^(−α) per bounce: from the first bounce (~0.1 m/s) down to the
/// resting speed (1e-4 m/s, v^(−α) = 1000) it takes ~1000 / (α B) ≈ 600 bounces, with a few
/// cell crossings for the first, high ones: ~35 events per cycle over 20 cycles; the
/// allowance is 400.
#[test]
fn disk_rides_a_plate_below_takeoff() {
    let mut scene = paper(&[
        "disks.count=1",
        "run.transient_cycles=0",
        "run.cycles=20",
        "drive.gamma=0.8",
        "container.width_d=10",
        "container.height_d=20",
    ]);
    scene.name = "plate below takeoff".into();
    scene.disks.placement = Placement::List(vec![disk(5.0, 0.5, 0.0, 0.0)]);
    let budget = event_budget(&scene, 400);
    let (report, log) = run(scene, budget);
    assert_completed(&report, budget);
    assert!(report.scheme.counters.landing > 0, "never came to rest: {:?}", report.scheme.counters);
    // The highest bounce: relative speed at most A ω (1 + e) ≈ 0.11 m/s, i.e. < 3 d.
    let highest = log.frames.iter().map(|f| f.1.y - f.2).fold(0.0, Real::max);
    assert!(highest / D < 3.0, "the disk rose {} d above the plate", highest / D);
}

// ---------------------------------------------------------------------------------------------
// 3. A collapsing column.

/// 30 smooth disks stacked with gaps of 0.05 d in a container 1.5 d wide (they cannot pass
/// each other; alternate disks are offset by ±0.2 d so that the contacts are oblique and the
/// walls take part) fall onto a fixed floor with e = 0.5. The column compacts: a 1D column of
/// this length and restitution collapses inelastically (e below the N-disk threshold), and the
/// engine has to get through it and leave a column at rest on the floor within 2 s. Each disk
/// leans on the one below and a wall: it comes to rest on the disk below (a stack, which slides
/// as one body and bounces off the walls as one until it is slower than the resting speed).
/// Regression: before stacks slid as one, the run stopped `pinned` at t = 5.57e-3 s (disk 1
/// leaning on disk 0 while disk 0 still slid into the wall).
///
/// Budget: each contact (with the floor, the disk below, a wall) runs bounce sequences that
/// end at the resting speed after ln(0.1 m/s / 1e-4 m/s) / ln(1/e) ≈ 10 collisions, again as
/// the column compacts: of order 100 collisions per disk, then resting contact, under 0.5
/// events per disk per cycle over the 200 cycles; the allowance is 5.
#[test]
fn column_of_thirty_disks_collapses_on_a_fixed_floor() {
    let list = (0..30).map(|k| disk(if k % 2 == 0 { 0.55 } else { 0.95 }, 0.55 + 1.05 * k as f64, 0.0, 0.0)).collect();
    let mut scene = list_scene(list, 1.5, 40.0, 200.0);
    scene.name = "column of 30, e = 0.5".into();
    scene.restitution = Restitution::Constant(0.5);
    let budget = event_budget(&scene, 5);
    let (report, _) = run(scene, budget);
    assert_completed(&report, budget);
    let kinetic: Real = report.final_state.iter().map(|s| s.1.norm_squared()).sum();
    assert!(kinetic.sqrt() <= 1e-6 * (G * D).sqrt(), "the column is still moving: |v| = {}", kinetic.sqrt());
}

/// 30 smooth disks one exactly above another (gaps 0.05 d) in a box 10 d wide fall onto a
/// fixed floor with e = 0.5. The contacts are all vertical, so the column is a 1D system: it
/// collapses inelastically, the bottom disk comes to rest on the floor and each disk above
/// comes to rest on the one below (a stack), all at rest, each exactly one diameter above the
/// previous, within a bounded number of events (the allowance of the oblique column, which
/// has the walls' contacts besides: 5 events per disk per cycle).
#[test]
fn upright_column_of_thirty_comes_to_rest_as_a_stack() {
    let list = (0..30).map(|k| disk(5.0, 0.55 + 1.05 * k as f64, 0.0, 0.0)).collect();
    let mut scene = list_scene(list, 10.0, 40.0, 200.0);
    scene.name = "upright column of 30, e = 0.5".into();
    scene.restitution = Restitution::Constant(0.5);
    let budget = event_budget(&scene, 5);
    let (report, _) = run(scene, budget);
    assert_completed(&report, budget);
    assert!(
        report.scheme.counters.stacking >= 29,
        "every disk but the lowest rests on another: {:?}",
        report.scheme.counters
    );
    for (k, (position, velocity, _)) in report.final_state.iter().enumerate() {
        assert_eq!(*velocity, Vec2::zeros(), "disk {k} still moves");
        let expected = (0.5 + k as Real) * D;
        assert!((position.y - expected).abs() <= 1e-12 * D, "disk {k} at {} d, not {} d", position.y / D, expected / D);
    }
}

/// The same upright column on a plate vibrating with Γ = 2 and e = 0.5: the stack rests on
/// the plate while it pushes up and the whole stack takes off when the plate's acceleration
/// falls below −g (every disk resting on another is set free with its support).
///
/// Budget: the cells are fixed in the lab, about d high; each cycle a disk rides the plate's
/// stroke 2A = 8.3 d up and down and flies ~3 d above it (takeoff at A ω cos 30° = 0.14 m/s),
/// ~25 cell crossings, and the landing stack compacts again in a few collisions per disk:
/// ~30 events per disk per cycle; the allowance is 300.
#[test]
fn upright_column_on_a_vibrating_plate_takes_off_as_a_whole() {
    let list = (0..30).map(|k| disk(5.0, 0.55 + 1.05 * k as f64, 0.0, 0.0)).collect();
    let mut scene = list_scene(list, 10.0, 200.0, 20.0);
    scene.name = "upright column of 30 on a plate, e = 0.5".into();
    scene.restitution = Restitution::Constant(0.5);
    scene.drive = Drive::Sine { frequency_hz: 20.0, gamma: 2.0 };
    scene.sampling = Sampling { frames_per_period: 10, period_cycles: 1 };
    let budget = event_budget(&scene, 300);
    let (report, _) = run(scene, budget);
    assert_completed(&report, budget);
    assert!(report.scheme.counters.stacking > 0 && report.scheme.counters.release > 0, "{:?}", report.scheme.counters);
}

// ---------------------------------------------------------------------------------------------
// 4. Three disks on a line.

/// Moves three disks of unit diameter on a line (positions `x`, velocities `v`, time `t`) to
/// their next collision and returns its pair (i, i + 1); None when no pair approaches.
fn to_next_collision(x: &mut [f64; 3], v: &[f64; 3], t: &mut f64) -> Option<usize> {
    let tau = |i: usize| {
        let closing = v[i] - v[i + 1];
        if closing > 0.0 { ((x[i + 1] - x[i] - 1.0) / closing).max(0.0) } else { f64::INFINITY }
    };
    let (t0, t1) = (tau(0), tau(1));
    let (i, tau) = if t0 <= t1 { (0, t0) } else { (1, t1) };
    if tau.is_infinite() {
        return None;
    }
    *t += tau;
    for k in 0..3 {
        x[k] += v[k] * tau;
    }
    Some(i)
}

/// The exact 1D sequence of collisions of three equal smooth disks of unit diameter (in d)
/// with constant restitution: returns the collision times (in units of d / speed) and the final
/// velocities, stopping when no pair approaches or after `max` collisions.
fn line_of_three(x: [f64; 3], v: [f64; 3], e: f64, max: usize) -> (Vec<f64>, [f64; 3]) {
    let (mut x, mut v, mut t) = (x, v, 0.0);
    let mut times = Vec::new();
    while times.len() < max {
        let Some(i) = to_next_collision(&mut x, &v, &mut t) else { break };
        let change = 0.5 * (1.0 + e) * (v[i] - v[i + 1]);
        v[i] -= change;
        v[i + 1] += change;
        times.push(t);
    }
    (times, v)
}

/// Three disks on a line, gravity off, no rotation: left and right move in at speed u, the
/// middle one at rest and off centre (x = 0, 1.2, 2.5 d). The collisions alternate between
/// the two pairs; two of them multiply the relative velocities by a matrix of determinant e²
/// and trace (1 − 6e + e²)/4, whose eigenvalues are complex (the sequence ends after finitely
/// many collisions, more as e comes down to the threshold) above e_c = 7 − 4√3 ≈ 0.0718 and
/// real below it, where this start collapses: the relative speeds shrink by λ ≈ 0.16 per two
/// collisions (e = 0.05) at collision times converging to a finite t*. Returns the run and
/// its event budget.
///
/// Budget: at most ~20 collisions (17 at e = 0.075 just above the threshold, 20 below it
/// before round-off ends the sequence) and a cell crossing per d a disk moves (each moves less
/// than 3 d): ~3 events per disk per cycle over the 3 cycles; the allowance is 30.
fn three_on_a_line(e: f64, response: CollapseResponse) -> (Report, Log, u64) {
    let u = 0.1;
    let list = vec![disk(50.0, 1.5, u, 0.0), disk(51.2, 1.5, 0.0, 0.0), disk(52.5, 1.5, -u, 0.0)];
    // Three collision-free "cycles" of d/u: the disks separate long before they reach a wall.
    let mut scene = list_scene(list, 100.0, 3.0, 3.0);
    scene.name = format!("three on a line, e = {e}");
    scene.drive = Drive::Fixed { period_s: D / u };
    scene.gravity_m_s2 = 0.0;
    scene.restitution = Restitution::Constant(e);
    scene.collapse = Collapse { response: Some(response) };
    let budget = event_budget(&scene, 30);
    let (report, log) = run(scene, budget);
    (report, log, budget)
}

/// Above the threshold: exactly the finite sequence of the 1D iteration, with its times and
/// final velocities (the alternating collisions are head-on: normals are exactly ±x).
#[test]
fn three_on_a_line_separate_above_the_collapse_threshold() {
    let e_c = 7.0 - 4.0 * 3f64.sqrt();
    let u = 0.1;
    for (e, expected) in [(0.5, 3), (0.2, 4), (0.1, 6), (0.08, 11), (0.075, 17)] {
        assert!(e > e_c);
        let (times, v) = line_of_three([0.0, 1.2, 2.5], [1.0, 0.0, -1.0], e, 10_000);
        assert_eq!(times.len(), expected, "1D iteration at e = {e}");
        let (report, log, budget) = three_on_a_line(e, CollapseResponse::Stop);
        assert_completed(&report, budget);
        assert_eq!(report.scheme.counters.side_wall, 0);
        assert_eq!(log.pairs(), expected, "e = {e}: {:?}", report.scheme.counters);
        // Times agree to round-off: a position error of a few ulps of 50 d (1e-13 d, the
        // engine works in metres from x0 + v t, the iteration in d from its own steps) over the
        // closing speed, which falls to 1e-6 u in the late collisions near the threshold.
        for (k, (c, t)) in log.collisions.iter().zip(&times).enumerate() {
            let t = t * D / u;
            let tolerance = 1e-12 * t + 1e-13 * D / c.normal_speed;
            assert!((c.time - t).abs() <= tolerance, "e = {e}, collision {k}: at {} s, 1D {t} s", c.time);
        }
        for (k, (s, v)) in report.final_state.iter().zip(v).enumerate() {
            assert!((s.1.x - v * u).abs() <= 1e-12 * u && s.1.y == 0.0, "e = {e}, disk {k}: {:?} vs {}", s.1, v * u);
        }
    }
}

/// Below the threshold (e = 0.05) the same start collapses: in the 1D iteration the relative
/// speeds fall by λ ≈ 0.16 per two collisions (below 1e-7 u after 20) while the collision
/// times converge to t* = 0.2714286 d/u. The engine follows the sequence until the gaps reach
/// the round-off of the positions (a disk still touches its previous partner): with
/// `collapse.response: Stop` it stops there with an inelastic-collapse report naming a disk of
/// the line, just before t*; with the default response the cluster is settled at once (see
/// `event::settle`), the episode is reported and the run completes.
#[test]
fn three_on_a_line_collapse_below_the_threshold() {
    let e = 0.05;
    let (times, v) = line_of_three([0.0, 1.2, 2.5], [1.0, 0.0, -1.0], e, 20);
    assert_eq!(times.len(), 20, "the 1D iteration collapses");
    assert!((v[0] - v[1]).abs().max((v[1] - v[2]).abs()) < 1e-7, "relative speeds {v:?}");
    let t_star = times[19];
    assert!(times[19] - times[18] < 1e-7 * (times[1] - times[0]), "{times:?}");
    assert!((t_star - 0.2714286).abs() < 1e-7, "t* = {t_star}");
    let t_star = t_star * D / 0.1;

    let (report, log, budget) = three_on_a_line(e, CollapseResponse::Stop);
    assert_sound(&report, budget, MAX_LEDGER_ERROR);
    eprintln!("{} {:?} {:?}", report.scheme.stop.describe(), report.scheme.counters, report.scheme.collapse.episodes);
    let Stop::Collapse(episode) = &report.scheme.stop else {
        panic!("expected a collapse stop: {}", report.scheme.stop.describe())
    };
    assert!(episode.disks[0] < 3 && !episode.regularised, "{episode:?}");
    assert!((episode.x_d - 51.0).abs() < 2.0, "{episode:?}");
    // Detected when the gaps reach the round-off of the positions (2e-8 of t* before it), and
    // the last intervals extrapolated to t* within 1e-8 (measured: 5e-9).
    assert!(episode.time_s < t_star && t_star - episode.time_s < 1e-6 * t_star, "{episode:?} vs t* = {t_star}");
    assert!((episode.accumulation_s - t_star).abs() < 1e-8 * t_star, "{episode:?} vs t* = {t_star}");
    assert!(
        episode.collisions >= vibrobed::event::collapse::ACCUMULATING && log.pairs() >= episode.collisions as usize
    );

    // With the default response the collapse, once at one instant, is settled at once: the
    // three move on together at their centre of mass velocity (0 here), where the sequence
    // left them 1e-7 u apart in speed.
    let (report, _, budget) = three_on_a_line(e, CollapseResponse::UNIT_FREE_TC);
    assert_completed(&report, budget);
    // One episode, the one round-off ends, which one settling then takes over: the collapse is
    // filed once.
    assert_eq!(
        (report.scheme.collapse.episodes, report.scheme.collapse.clusters, report.scheme.collapse.unsettled_clusters),
        (1, 1, 0)
    );
    let first = report.scheme.collapse.first.as_ref().expect("the episode is reported");
    assert!((first.accumulation_s - t_star).abs() < 1e-8 * t_star, "{first:?}");
    let v: Vec<Real> = report.final_state.iter().map(|s| s.1.x).collect();
    assert!(v.iter().all(|v| v.abs() <= 1e-15), "not moving together: {v:?}");
    assert_eq!(report.scheme.counters.side_wall, 0);
}

/// The 1D iteration of `line_of_three` (positions in d, speeds in u, times in d/u) with the
/// TC rule of a Hertz contact time: a collision while either disk is still in contact from
/// its previous one, t_c = `prefactor` · (normal speed)^(-1/5) long, is elastic. Returns the
/// collisions (whether each was elastic) and the final velocities.
fn line_of_three_hertz(x: [f64; 3], v: [f64; 3], e: f64, prefactor: f64) -> (Vec<bool>, [f64; 3]) {
    let (mut x, mut v, mut t) = (x, v, 0.0);
    let (mut until, mut elastic) = ([f64::NEG_INFINITY; 3], Vec::new());
    loop {
        let Some(i) = to_next_collision(&mut x, &v, &mut t) else { return (elastic, v) };
        let speed = v[i] - v[i + 1];
        let tc = t < until[i] || t < until[i + 1];
        let change = 0.5 * (1.0 + if tc { 1.0 } else { e }) * speed;
        v[i] -= change;
        v[i + 1] += change;
        for k in [i, i + 1] {
            until[k] = until[k].max(t + prefactor * speed.powf(-0.2));
        }
        elastic.push(tc);
    }
}

/// The same collapsing start with the TC model's Hertz contact time of glass (E = 63 GPa,
/// ν = 0.23; a few microseconds, while the first collisions are 6e-4 s apart): the sequence
/// follows the 1D iteration with the same rule, collision by collision, until the collisions
/// come within the contact of the previous ones and are elastic; the disks then separate, with
/// the iteration's velocities, and the run completes. With the free-time TC rule (the
/// default) the same start ends in a settling instead.
#[test]
fn three_on_a_line_below_the_threshold_with_the_hertz_contact_time() {
    let (e, u, mass, young, poisson): (Real, Real, Real, Real, Real) = (0.05, 0.1, 1e-8, 6.3e10, 0.23);
    let hertz = vibrobed::event::collapse::HertzTime::of(D, mass, young, poisson);
    // The prefactor in units of d/u · u^(1/5).
    let prefactor = hertz.disk * u.powf(-0.2) * u / D;
    let (elastic, v) = line_of_three_hertz([0.0, 1.2, 2.5], [1.0, 0.0, -1.0], e, prefactor);
    let inelastic = elastic.iter().filter(|&&tc| !tc).count();
    assert!(elastic.len() < 40 && inelastic >= 2 && inelastic < elastic.len(), "the iteration: {elastic:?}");
    let (report, log, budget) = three_on_a_line(e, CollapseResponse::Hertz { young_pa: young, poisson });
    assert_completed(&report, budget);
    eprintln!("{} {:?} {:?}", report.scheme.stop.describe(), report.scheme.counters, report.scheme.collapse);
    assert_eq!(log.pairs(), elastic.len(), "collisions");
    assert_eq!(report.scheme.collapse.tc_collisions as usize, elastic.len() - inelastic, "elastic collisions");
    assert_eq!(report.scheme.collapse.clusters, 0, "no settling");
    for (k, (s, v)) in report.final_state.iter().zip(v).enumerate() {
        assert!((s.1.x - v * u).abs() <= 1e-12 * u && s.1.y == 0.0, "disk {k}: {:?} vs {}", s.1, v * u);
    }
    // Apart, not moving together: the contact time ended the collapse.
    assert!(v[0] < v[1] && v[1] < v[2], "{v:?}");
}

// ---------------------------------------------------------------------------------------------
// 5. Dense elastic packing.

/// 1 000-odd smooth elastic disks (e = 1, g = 0) on a triangular lattice at area fraction 0.85
/// filling the container, started in random directions: every collision conserves kinetic
/// energy exactly up to round-off, so after 1e6 events (mostly collisions, at a mean free
/// path of a few hundredths of d) the energy must not have drifted by more than 1e-10.
///
/// Budget: at area fraction φ = 0.85 the gap between lattice neighbours is
/// ℓ = d (sqrt(φ_max / φ) − 1) = 0.033 d (φ_max = π / (2√3)), the free path, so a disk at
/// 0.1 m/s collides at a rate of order v / ℓ = 1e4 per second, 10 per 1 ms cycle; with the
/// calendar entries each collision makes stale and the rare cell crossings, ~20 events per
/// disk per cycle; the allowance is 200.
#[test]
fn dense_elastic_packing_keeps_its_energy() {
    // 32 rows of 31 sites (spacing a = 1.0329 d, rows 0.8945 d apart) fill 32.52 d × 28.74 d.
    let (n, width_d, height_d) = (992, 32.52, 28.74);
    let mut scene = list_scene(vec![disk(1.0, 1.0, 0.0, 0.0)], width_d, height_d, 1.0);
    scene.name = "hexagonal 0.85, elastic".into();
    scene.gravity_m_s2 = 0.0;
    scene.disks.count = n;
    scene.disks.placement = Placement::Hexagonal(0.85);
    scene.disks.velocities = InitialVelocities::RandomDirection(0.1);
    scene.drive = Drive::Fixed { period_s: 1e-3 };
    scene.run.cycles = 90.0;
    let fraction = n as f64 * std::f64::consts::FRAC_PI_4 / (width_d * height_d);
    let budget = event_budget(&scene, 200);
    let (report, _) = run(scene, budget);
    assert_completed(&report, budget);
    eprintln!("container fraction {fraction:.3}");
    assert!(report.scheme.counters.total >= 1_000_000, "{:?}", report.scheme.counters);
    assert_eq!(report.ledger.dissipated_j, 0.0);
    let drift = (report.ledger.final_j - report.ledger.initial_j).abs() / report.ledger.initial_j;
    assert!(drift <= 1e-10, "relative energy drift {drift:e}");
    // Elastic: nothing collapses, and the collapse watch must not say otherwise.
    assert_eq!((report.scheme.collapse.episodes, report.scheme.collapse.tc_collisions), (0, 0));
}

// ---------------------------------------------------------------------------------------------
// 6. Grazing and near-tangent contacts.

/// Disk 0 moves along x at speed u past disk 1 at rest, its path offset by b (centre line to
/// centre line): they touch if and only if b < d, with normal n = (sqrt(d² − b²), b)/d at
/// contact, normal speed g_n = u sqrt(1 − b²/d²) and, smooth disks with restitution e,
/// Δv_0 = −(1 + e) g_n n / 2 = −Δv_1. Returns the run, the offset actually represented (in
/// m) and the event budget.
///
/// Budget: one collision at most, and a cell crossing per d a disk moves (u = 0.1 m/s is
/// 3.3 d per 10 ms cycle): ~4 events per disk per cycle; the allowance is 40.
fn grazing(offset_d: f64, e: f64) -> (Report, Log, f64, u64) {
    let u = 0.1;
    let (z0, z1) = (5.0, 5.0 + offset_d);
    let mut scene = list_scene(vec![disk(2.0, z0, u, 0.0), disk(6.0, z1, 0.0, 0.0)], 20.0, 10.0, 4.0);
    scene.name = format!("grazing at offset {offset_d} d");
    scene.gravity_m_s2 = 0.0;
    scene.restitution = Restitution::Constant(e);
    let budget = event_budget(&scene, 40);
    let (report, log) = run(scene, budget);
    // Both heights are near 1.5e-3 m: their difference is exact (Sterbenz).
    (report, log, z1 * D - z0 * D, budget)
}

/// Offsets of d (1 ∓ 1e-12): a contact at a normal speed of 1.4e-6 u, or none. The engine's
/// contact discriminant, u² (d² − b²) ≈ ±2e-12 u² d², is a thousand times its round-off.
#[test]
fn grazing_paths_touch_or_miss_as_the_geometry_says() {
    let u = 0.1;
    for (offset_d, touch) in [(1.0 - 1e-12, true), (1.0 + 1e-12, false)] {
        let (report, log, b, budget) = grazing(offset_d, 0.5);
        assert_completed(&report, budget);
        assert_eq!(report.scheme.counters.side_wall, 0);
        assert_eq!(log.pairs(), touch as usize, "offset {offset_d} d: {:?}", report.scheme.counters);
        if touch {
            // d² − b² = (d − b)(d + b), d − b exact.
            let expected = u * ((D - b) * (D + b)).sqrt() / D;
            let seen = log.collisions[0].normal_speed;
            assert!((seen - expected).abs() <= 1e-3 * expected, "g_n = {seen}, expected {expected}");
        } else {
            assert_eq!(report.final_state[0].1.x, u);
            assert_eq!(report.final_state[1].1.norm(), 0.0);
        }
    }
}

/// A near-tangent approach, b = (1 − 1e-6) d: the contact normal is 1.4e-3 off the tangent;
/// the velocities after it are the closed form's to 1e-9 u.
#[test]
fn near_tangent_approach_deflects_as_the_closed_form() {
    let (u, e) = (0.1, 0.5);
    let (report, log, b, budget) = grazing(1.0 - 1e-6, e);
    assert_completed(&report, budget);
    assert_eq!(log.pairs(), 1);
    let n_x = ((D - b) * (D + b)).sqrt() / D;
    let n_z = b / D;
    let change = 0.5 * (1.0 + e) * u * n_x;
    let expected = [(u - change * n_x, -change * n_z), (change * n_x, change * n_z)];
    for (k, (s, (vx, vz))) in report.final_state.iter().zip(expected).enumerate() {
        assert!((s.1.x - vx).abs() <= 1e-9 * u && (s.1.y - vz).abs() <= 1e-9 * u, "disk {k}: {:?}", s.1);
    }
    assert!(report.ledger.dissipated_j > 0.0);
}

// ---------------------------------------------------------------------------------------------
// 7. Simultaneous collisions.

/// Newton's cradle: a striker at speed u hits the first of five touching disks at rest (centres
/// exactly d apart on a horizontal line, e = 1, smooth, g = 0). Hard disks resolve it as a chain
/// of binary collisions at one instant, each exchanging velocities: the last disk leaves with
/// u, every other one is left at rest; momentum m u and energy m u²/2 are unchanged.
///
/// Budget: five collisions at one instant, and a cell crossing per d the one moving disk
/// covers (3.3 d per cycle): under one event per disk per cycle; the allowance is 10.
#[test]
fn newtons_cradle_passes_the_striker_velocity_to_the_last_disk() {
    let u = 0.1;
    let mut list = vec![disk(2.0, 5.0, u, 0.0)];
    list.extend((0..5).map(|k| disk(5.0 + k as f64, 5.0, 0.0, 0.0)));
    let mut scene = list_scene(list, 30.0, 10.0, 3.0);
    scene.name = "Newton's cradle".into();
    scene.gravity_m_s2 = 0.0;
    let budget = event_budget(&scene, 10);
    let (report, log) = run(scene, budget);
    assert_completed(&report, budget);
    assert_eq!(log.pairs(), 5, "{:?}", report.scheme.counters);
    assert_eq!(report.scheme.counters.side_wall, 0);
    let hit = 2.0 * D / u;
    assert!(log.collisions.iter().all(|c| (c.time - hit).abs() <= 1e-12 * hit));
    let momentum: Real = report.final_state.iter().map(|s| s.1.x).sum();
    assert!((momentum - u).abs() <= 1e-15, "momentum / m = {momentum}");
    for (k, s) in report.final_state.iter().enumerate() {
        let expected = if k == 5 { u } else { 0.0 };
        assert!((s.1.x - expected).abs() <= 1e-12 * u && s.1.y == 0.0, "disk {k}: {:?}", s.1);
    }
    assert_eq!(report.ledger.dissipated_j, 0.0);
    assert!((report.ledger.final_j - report.ledger.initial_j).abs() <= 1e-12 * report.ledger.initial_j);
}

/// A disk at rest struck at the same instant from both sides by disks at ±u (e = 1): the
/// binary-collision sequence at that instant (left–middle, middle–right, middle–left) gives
/// the symmetric result of the simultaneous one, −u, 0, +u. With e = 0.5 the outcome of the
/// pure model (`Stop`: no TC) depends on the order, but momentum (zero) and the ledger must
/// hold and the disks must separate, and the default TC rule changes nothing.
///
/// Budget: three collisions, and a cell crossing per d the two moving disks cover (3.3 d in
/// the cycle): ~3 events per disk per cycle; the allowance is 40.
#[test]
fn disk_struck_from_both_sides_at_once() {
    let u = 0.1;
    for (e, response) in
        [(1.0, CollapseResponse::Stop), (0.5, CollapseResponse::Stop), (0.5, CollapseResponse::UNIT_FREE_TC)]
    {
        let list = vec![disk(3.0, 5.0, u, 0.0), disk(5.0, 5.0, 0.0, 0.0), disk(7.0, 5.0, -u, 0.0)];
        let mut scene = list_scene(list, 20.0, 10.0, 1.0);
        scene.name = format!("struck from both sides, e = {e}, {response:?}");
        scene.gravity_m_s2 = 0.0;
        scene.restitution = Restitution::Constant(e);
        scene.collapse.response = Some(response);
        let budget = event_budget(&scene, 40);
        let (report, log) = run(scene, budget);
        assert_completed(&report, budget);
        assert_eq!(report.scheme.counters.side_wall, 0);
        let momentum: Real = report.final_state.iter().map(|s| s.1.x).sum();
        assert!(momentum.abs() <= 1e-15, "e = {e}: momentum / m = {momentum}");
        let v: Vec<Real> = report.final_state.iter().map(|s| s.1.x).collect();
        assert!(v[0] <= v[1] && v[1] <= v[2], "e = {e}: not separating: {v:?}");
        assert!(log.collisions.iter().all(|c| (c.time - D / u).abs() <= 1e-12 * D / u));
        if e == 1.0 {
            assert_eq!(log.pairs(), 3, "{:?}", report.scheme.counters);
            for (k, expected) in [-u, 0.0, u].into_iter().enumerate() {
                assert!((v[k] - expected).abs() <= 1e-12 * u, "disk {k}: {v:?}");
            }
        }
        // Three collisions at one instant are a finite sequence, not a collapse: the TC rule,
        // for collapse in progress only, leaves them alone.
        assert_eq!((log.pairs(), report.scheme.collapse.tc_collisions, report.scheme.collapse.episodes), (3, 0, 0));
    }
}

// ---------------------------------------------------------------------------------------------
// 8. Disks that start in contact.

/// Pairs started exactly touching (centres exactly d apart along x, or along (0.6, 0.8) d,
/// which is d only up to round-off), elastic, smooth, g = 0: approaching along the normal
/// they collide at t = 0 and exchange their normal velocities; receding they never collide;
/// moving along the common tangent they separate (the distance grows as sqrt(d² + (u t)²))
/// with at most a round-off contact. A disk touching the left wall and moving into it
/// bounces at t = 0.
///
/// Budget: four collisions at t = 0, and a cell crossing per d a disk moves (3.3 d in the
/// cycle): ~4 events per disk per cycle; the allowance is 40.
#[test]
fn disks_started_exactly_touching() {
    let u = 0.1;
    let (nx, nz) = (0.6, 0.8);
    let list = vec![
        disk(5.0, 5.0, u, 0.0),
        disk(6.0, 5.0, 0.0, 0.0),
        disk(15.0, 5.0, -u, 0.0),
        disk(16.0, 5.0, u, 0.0),
        disk(25.0, 5.0, u * nx, u * nz),
        disk(25.0 + nx, 5.0 + nz, 0.0, 0.0),
        disk(35.0, 5.0, -u * nx, -u * nz),
        disk(35.0 + nx, 5.0 + nz, u * nx, u * nz),
        disk(45.0, 5.0, -u * nz, u * nx),
        disk(45.0 + nx, 5.0 + nz, 0.0, 0.0),
        disk(0.5, 2.0, -u, 0.0),
    ];
    let mut scene = list_scene(list.clone(), 60.0, 10.0, 1.0);
    scene.name = "started touching".into();
    scene.gravity_m_s2 = 0.0;
    let budget = event_budget(&scene, 40);
    let (report, log) = run(scene, budget);
    assert_completed(&report, budget);
    let pair = |a: usize| {
        log.collisions
            .iter()
            .filter(|c| c.kind == CollisionKind::Pair(a, a + 1) || c.kind == CollisionKind::Pair(a + 1, a))
            .count()
    };
    assert_eq!((pair(0), pair(2), pair(4), pair(6)), (1, 0, 1, 0), "{:?}", log.collisions);
    assert!(pair(8) <= 1);
    // At once: "exactly d apart" is d up to one rounding of k·d, a gap closed in < 1e-17 s.
    assert!(log.collisions.iter().all(|c| c.time <= 1e-15), "{:?}", log.collisions);
    assert_eq!(report.scheme.counters.side_wall, 1);
    let v: Vec<_> = report.final_state.iter().map(|s| s.1).collect();
    let expected = [
        (0.0, 0.0),
        (u, 0.0),
        (-u, 0.0),
        (u, 0.0),
        (0.0, 0.0),
        (u * nx, u * nz),
        (-u * nx, -u * nz),
        (u * nx, u * nz),
        (-u * nz, u * nx),
        (0.0, 0.0),
        (u, 0.0),
    ];
    for (k, (v, (ex, ez))) in v.iter().zip(expected).enumerate() {
        assert!((v.x - ex).abs() <= 1e-12 * u && (v.y - ez).abs() <= 1e-12 * u, "disk {k}: {v:?}");
    }
    let p = &report.final_state;
    assert!((p[9].0 - p[8].0).norm() > D, "the tangential pair did not separate");
}

// ---------------------------------------------------------------------------------------------
// 9. Cell boundaries.

/// d = 2⁻¹² m and a container 9 d × 9 d make the engine's cells exactly 9/8 d wide and high
/// (W / floor(W / (d (1 + 1e-6))) = 9 d / 8, all exact in binary), so x = 4.5 d and z = 4.5 d
/// lie exactly on cell faces. Disk 0 moves up along the face x = 4.5 d, disk 1 right along
/// z = 4.5 d, both at u, g = 0, e = 1: they meet when u t = (3.5 − 1/√2) d, with the normal
/// along (−1, 1)/√2, and exchange velocities; neither may be missed by the neighbour search.
///
/// Budget: one collision, and a crossing per 9/8 d cell a disk enters (d per cycle): about
/// one event per disk per cycle; the allowance is 10.
#[test]
fn disks_moving_along_cell_faces() {
    let d = (-12f64).exp2();
    let u = 0.1;
    let mut scene = list_scene(vec![disk(4.5, 1.0, 0.0, u), disk(1.0, 4.5, u, 0.0)], 9.0, 9.0, 6.0);
    scene.name = "along cell faces".into();
    scene.disks.diameter_m = d;
    scene.gravity_m_s2 = 0.0;
    scene.drive = Drive::Fixed { period_s: d / u };
    let columns = (9.0 * d / (d * (1.0 + 1e-6))).floor();
    assert_eq!((columns, 9.0 * d / columns / d), (8.0, 1.125), "cells are 9/8 d");
    let budget = event_budget(&scene, 10);
    let (report, log) = run(scene, budget);
    assert_completed(&report, budget);
    assert_eq!(log.pairs(), 1, "{:?}", report.scheme.counters);
    assert_eq!(report.scheme.counters.collisions(), 1);
    let hit = (3.5 - std::f64::consts::FRAC_1_SQRT_2) * d / u;
    assert!((log.collisions[0].time - hit).abs() <= 1e-12 * hit, "hit at {}, expected {hit}", log.collisions[0].time);
    let (a, b) = (report.final_state[0].1, report.final_state[1].1);
    assert!((a.x - u).abs() <= 1e-12 * u && a.y.abs() <= 1e-12 * u, "{a:?}");
    assert!(b.x.abs() <= 1e-12 * u && (b.y - u).abs() <= 1e-12 * u, "{b:?}");
}

/// The same grid with gravity: a disk released at rest on the cell corner (4.5 d, 3.375 d)
/// falls along the face x = 4.5 d and bounces elastically on the fixed floor; it keeps to the
/// face, never rises above its start, and energy is conserved. It falls h = 2.875 d = 0.70 mm
/// in t_1 = sqrt(2h/g) = 12.0 ms and, elastic, meets the floor at t_1, 3 t_1, 5 t_1, ...: 4
/// times in the 0.1 s.
///
/// Budget: those bounces, and a crossing per 9/8 d cell on the way down and up (~6 a
/// bounce): ~3 events per cycle over the 10 cycles; the allowance is 30.
#[test]
fn disk_bouncing_along_a_cell_face() {
    let d = (-12f64).exp2();
    let mut scene = list_scene(vec![disk(4.5, 3.375, 0.0, 0.0)], 9.0, 9.0, 10.0);
    scene.name = "bouncing along a cell face".into();
    scene.disks.diameter_m = d;
    scene.sampling.frames_per_period = 100;
    let duration = scene.run.cycles * scene.drive.period_s();
    let budget = event_budget(&scene, 30);
    let (report, log) = run(scene, budget);
    assert_completed(&report, budget);
    let t1 = (2.0 * 2.875 * d / G).sqrt();
    let bounces = ((duration / t1 + 1.0) / 2.0).floor() as u64;
    assert_eq!(report.scheme.counters.plate, bounces, "{:?}", report.scheme.counters);
    assert_eq!(report.final_state[0].0.x, 4.5 * d);
    let highest = log.frames.iter().map(|f| f.1.y - f.2).fold(0.0, Real::max);
    assert!(highest <= 3.375 * d * (1.0 + 1e-12), "rose to {} d", highest / d);
    assert!((report.ledger.final_j - report.ledger.initial_j).abs() <= 1e-12 * report.ledger.initial_j);
}

// ---------------------------------------------------------------------------------------------
// 10. A violent drive.

/// The paper's model at Γ = 20 (A = 41 d, peak plate speed 1.56 m/s = 29 sqrt(g d)) with 200
/// disks, 2 cycles: the layer is thrown against the lid and slammed back onto the plate every
/// cycle, at impact speeds far above those of Γ = 4; the plate root finder, the lid and the
/// collapse rules must all hold up.
///
/// Budget: the cells are fixed in the lab, about d high; each cycle a disk travels with the
/// container's stroke 2A = 83 d up and down and across its height (100 d) to the lid and back,
/// at most ~2 (83 + 100) ≈ 370 cell crossings, and makes some tens of collisions (lid, plate,
/// neighbours): ~400 events per disk per cycle; the allowance is 4000.
#[test]
fn paper_model_at_gamma_twenty() {
    let mut scene = paper(&["disks.count=200", "drive.gamma=20", "run.transient_cycles=0", "run.cycles=2"]);
    scene.name = "paper, Γ = 20".into();
    let budget = event_budget(&scene, 4000);
    let (report, _) = run(scene, budget);
    assert_completed(&report, budget);
    assert!(report.scheme.counters.lid > 0 && report.scheme.counters.plate > 0, "{:?}", report.scheme.counters);
}

// ---------------------------------------------------------------------------------------------
// 11. The corner.

/// The paper's physics with one disk started in the bottom-left corner, touching the plate
/// and the left wall and moving into the wall at 5 cm/s: the paper's restitution law, rough
/// disks (δ = 0.28), walls that reverse the tangential velocity (e_w = 1), resting contact and
/// drive (Γ = 4, 20 Hz), in a box 10 d wide, 20 cycles, with `collapse.response: Stop`.
///
/// The model as written traps such a disk: each surface's tangential reversal sends it back
/// into the other surface at once, and e(v) → 1 as v → 0 keeps its normal speed, so it
/// alternates between the wall and the plate at one instant for ever. The all-pairs reference
/// (`common::reference`, which applies the model as written) does so from this start: it
/// stalls, its last collisions the left wall and the plate in turn. The engine gives a disk
/// touching a second surface no tangential impulse from the one it hits (counted as
/// `corner`): it must apply that rule here, complete the 20 cycles and report no collapse
/// episode.
///
/// Budget: each cycle the disk is thrown ~15 d up (takeoff at A ω cos(arcsin 1/4) = 0.30 m/s)
/// while the plate moves its stroke 2A = 17 d, ~60 cell crossings, and each landing runs the
/// law's bounce sequence down to the resting speed, ~1000 / (α B) ≈ 600 bounces (see
/// `disk_rides_a_plate_below_takeoff`): ~700 events per cycle; the allowance is 7000.
#[test]
fn disk_in_the_corner_of_plate_and_wall_is_not_trapped() {
    let mut scene = paper(&["disks.count=1", "container.width_d=10", "run.transient_cycles=0", "run.cycles=20"]);
    scene.name = "one disk in the corner, Stop".into();
    scene.disks.placement = Placement::List(vec![disk(0.5, 0.5, -0.05, 0.0)]);
    scene.collapse.response = Some(CollapseResponse::Stop);
    assert_eq!(scene.rotation, Rotation::Rough { delta: 0.28, walls: WallTangential::Reverse });
    let budget = event_budget(&scene, 7000);
    let (report, _) = run(scene.clone(), budget);
    assert_completed(&report, budget);
    assert!(report.scheme.counters.corner > 0, "the corner rule was not used: {:?}", report.scheme.counters);
    assert_eq!(report.scheme.collapse.episodes, 0, "{:?}", report.scheme.collapse);

    // The model without the corner rule: trapped in this corner.
    let mut reference = reference_for(&scene);
    let mut executed = Vec::new();
    reference.run(scene.run.cycles * scene.drive.period_s(), usize::MAX, &[], &mut executed, &mut Vec::new());
    let stalled_at = reference.stats().stalled_at.expect("the reference is trapped in the corner");
    let last = &executed[executed.len() - 4..];
    eprintln!("reference stalled at t = {stalled_at:.9} s; its last collisions: {last:?}");
    assert!(
        last.iter().all(|c| matches!(c.kind, CollisionKind::LeftWall(0) | CollisionKind::Bottom(0)))
            && last.windows(2).all(|w| w[0].kind != w[1].kind),
        "not the corner trap: {last:?}"
    );
}

/// The paper's scene with 200 disks, seed 1, from rest, 30 cycles, with `collapse.response`
/// set to `response`.
fn paper_200_seed_1(response: CollapseResponse) -> Scene {
    let mut scene = paper(&["disks.count=200", "seed=1", "run.transient_cycles=0", "run.cycles=30"]);
    scene.name = format!("paper, 200 disks, seed 1, {response:?}");
    scene.disks.velocities = InitialVelocities::Rest;
    scene.collapse.response = Some(response);
    scene
}

/// Budget of `paper_200_seed_1`: each cycle a disk is thrown ~15 d up (takeoff at
/// A ω cos(arcsin 1/4) = 0.30 m/s) while the plate moves its stroke 2A = 17 d, ~60 crossings of
/// cells fixed in the lab, and the single layer makes a few collisions per disk: ~70 events per
/// disk per cycle; the allowance is 1000.
const PAPER_200_ALLOWANCE: u64 = 1000;

/// Regression: the paper's scene with 200 disks (seed 1, at rest) ran into the corner trap
/// (see `disk_in_the_corner_of_plate_and_wall_is_not_trapped`): with `collapse.response: Stop`
/// it stopped at t = 0.67376 s, disk 31 alternating between the left wall and the plate at one
/// instant. With the corner rule it completes its 30 cycles with no collapse episode, passing
/// through corners (`corner` collisions) on the way.
#[test]
fn paper_200_disks_no_longer_stop_in_the_bottom_left_corner() {
    let scene = paper_200_seed_1(CollapseResponse::Stop);
    let budget = event_budget(&scene, PAPER_200_ALLOWANCE);
    let (report, _) = run(scene, budget);
    assert_completed(&report, budget);
    assert_eq!(report.scheme.collapse.episodes, 0, "{:?}", report.scheme.collapse);
    assert!(report.scheme.counters.corner > 0, "{:?}", report.scheme.counters);
}

/// Regression: the same run with the default TC response completed with a 0.33 d overlap. A
/// free disk's contact with a disk riding the plate was searched only up to the free disk's
/// next cell crossing, and after the crossing only the newly adjacent cells are scanned, so
/// the rider (in a cell adjacent before and after) was never checked again. Rider contacts are
/// now searched up to the next contact or re-planning time, whatever the crossings: the run
/// completes its 30 cycles (1.5 s) with the overlap and ledger bounds.
#[test]
fn rider_contact_is_not_lost_after_a_cell_crossing() {
    let scene = paper_200_seed_1(CollapseResponse::UNIT_FREE_TC);
    let budget = event_budget(&scene, PAPER_200_ALLOWANCE);
    let (report, _) = run(scene, budget);
    assert_completed(&report, budget);
}

// ---------------------------------------------------------------------------------------------
// 12. The structured-bottom corner cases: see the module doc (tests/suite/structured_bottom.rs).

// ---------------------------------------------------------------------------------------------
// 13. Resting contact at one instant.

/// The paper's model in a box 10 d wide with 125 disks (seed 2, from rest) and a resting speed
/// of 1e-3 m/s: within two cycles stacks form at the bottom. Regression: this run stalled at
/// t = 0.093605 s (2²⁰ events at one instant). A disk resting on one stack and touched by
/// another was freed by the contact, fell back at once onto its support and took on its
/// velocity again, to be hit again at the same instant (stacks now collide as rigid bodies);
/// a free disk that knocked a resting disk off its support met it again at once, its approach
/// only reduced, until the impulse rounded away and the same null collision repeated forever
/// (a slow free disk now bounces off a resting one, and a contact whose impulse rounds away
/// is not searched again at that instant).
///
/// Budget: the layer is 12.5 rows deep; at each landing every contact in it (about 3 per disk)
/// runs the law's bounce sequence down to the resting speed, ~(1e-3)^(−α) / (α B) ≈ 110
/// collisions (see `disk_rides_a_plate_below_takeoff`), and each disk crosses ~60 cells
/// riding the stroke 2A = 17 d and flying ~15 d: ~400 events per disk per cycle; the allowance
/// is 4000.
#[test]
fn stacks_meeting_at_one_instant_do_not_stall() {
    let mut scene = paper(&[
        "disks.count=125",
        "container.width_d=10",
        "seed=2",
        "resting.speed_m_s=1e-3",
        "run.transient_cycles=0",
        "run.cycles=2",
    ]);
    scene.name = "paper, 10 d wide, resting 1e-3 m per s".into();
    let budget = event_budget(&scene, 4000);
    let (report, _) = run(scene, budget);
    assert_completed(&report, budget);
    assert!(report.scheme.counters.stacking > 0 && report.scheme.counters.halt > 0, "{:?}", report.scheme.counters);
}

// ---------------------------------------------------------------------------------------------
// 14. A crawl ends the run instead of running forever.

/// The paper's scene with `Constant(0)` (2500 disks, from rest) and the TC rule without a
/// contact time (not this law's default, the Hertz time) crawls after about 1.1 cycles: the
/// layer, just off the plate, is a dense cluster whose collisions, perfectly plastic, make
/// millions of events while simulated time barely moves. It stops `Crawling` within 8 windows
/// of 2²⁰ events of the crawl, naming the disks, at the place they are. (Until the strike from above kept resting disks resting,
/// the structured bottom with smooth walls crawled so; it now runs.)
///
/// Budget: only the crawl watch may end this run. The paper scene makes ~240 events per disk
/// per cycle (6e5 per cycle, validation/hard-cases); the allowance, 3000, is more than ten
/// times that, and the budget it gives (3.8e7 events) more than twice the bound the watch must
/// stop within (asserted below), so reaching it would mean the watch failed.
#[test]
fn a_crawl_is_reported_not_run_forever() {
    let overrides: Vec<String> = [
        "restitution=Constant(0.0)",
        "collapse.response=Tc(contact_fraction: 1e-9)",
        "run.transient_cycles=0",
        "run.cycles=5",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let mut scene = vibrobed::scene::load_scene(None, &overrides).unwrap();
    let budget = event_budget(&scene, 3000);
    scene.run.max_events = Some(budget);
    let report = vibrobed::event::simulate(&scene, &Default::default(), &mut vibrobed::observer::Silent);
    eprintln!("{} after {} events", report.scheme.stop.describe(), report.scheme.counters.total);
    let Stop::Crawling { disks, slowdown, x_d, .. } = &report.scheme.stop else {
        panic!("{}", report.scheme.stop.describe())
    };
    assert!(*slowdown > 50.0 && !disks.is_empty());
    assert!((0.0..=200.0).contains(x_d));
    assert!(report.scheme.counters.total < 16_000_000, "stopped within its windows: {}", report.scheme.counters.total);
    assert!(report.max_overlap_d <= 1e-10, "overlap {:e} d", report.max_overlap_d);
}
