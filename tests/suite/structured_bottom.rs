//! The structured bottom (the paper's section 3.2): a square-wave profile moving with the plate,
//! whose tops, vertical faces and convex corners disks meet.
//!
//! * Predictors against brute force (dense sampling of the gap, golden-section refinement of
//!   sampled minima to catch grazes, bisection of the first root): corner hits on a corner moving
//!   with a Γ = 3 plate, face hits on a face that exists only between the moving floor and top.
//! * Closed forms in the engine: a disk bouncing elastically between the faces and on the floor
//!   of a gap (fixed container), a disk hitting a corner head-on along its diagonal (it comes
//!   straight back), a disk grazing a corner at a given height, a disk sliding along a top off
//!   its end (fast: it flies off and lands on the floor at t_edge + sqrt(2 Δh / g); slow: it
//!   stops at the edge), and the step scheme finding the same contacts at the same times.
//! * Hard cases: the paper's scene with 200 disks on the structured bottom for 10 cycles (disks
//!   wedged between faces, floors, tops and the side walls; TC resolves the collapse episodes), and
//!   the paper's structured scene itself (2500 disks, Γ = 3, f = 20 Hz) for two cycles.
//!
//! Every run must finish within its event budget, with no overlap deeper than 1e-10 d and the
//! energy ledger (initial + work by the moving container − dissipated = final) closed to 1e-10.

use crate::common;
use proptest::prelude::*;
use std::f64::consts::PI;
use std::path::Path;

use common::event_runs::{Log, MAX_OVERLAP_D, assert_completed, disk, paper, run};
use vibrobed::event::{Options, Report, simulate};
use vibrobed::math::{Real, Vec2};
use vibrobed::predict::disk_corner::{CornerPoint, time_to_corner};
use vibrobed::predict::disk_face::{FaceSpan, time_to_face};
use vibrobed::predict::disk_plate::OscillatingSurface;
use vibrobed::scene::load::load_scene;
use vibrobed::scene::model::*;
use vibrobed::scene::validate::validate;
use vibrobed::step::{StepOptions, simulate_step};

const D: Real = 3.0e-4;
const R: Real = 0.5 * D;
const G: Real = 9.81;
const OMEGA: Real = 2.0 * PI * 20.0;
/// Bump height of the paper's profile, in d.
const HEIGHT_D: Real = 8.0;

// ---------------------------------------------------------------------------------------------
// Brute force.

const GRID: usize = 100_000;
/// Grazes whose minimum gap is within this of zero (m) may be reported or not.
const AMBIGUOUS: Real = 1e-13;

/// The first root of `h` in (0, horizon] (h(0) > 0): the first sampled point with h ≤ 0, or a
/// sampled local minimum refined by golden section to h ≤ 0, then bisection. Also returns the
/// smallest gap found, to tell grazes apart.
fn brute(h: &dyn Fn(Real) -> Real, horizon: Real) -> (Option<Real>, Real) {
    let step = horizon / GRID as Real;
    let mut lowest = h(0.0);
    let (mut a, mut b, mut c);
    (b, c) = (h(0.0), h(0.0));
    for k in 1..=GRID {
        let t = k as Real * step;
        (a, b, c) = (b, c, h(t));
        lowest = lowest.min(c);
        let bracket = if c <= 0.0 {
            Some((t - step, t))
        } else if k >= 2 && b <= a && b <= c {
            // A sampled minimum: refine it, the gap may dip below zero between samples.
            let (mut lo, mut hi) = (t - 2.0 * step, t);
            for _ in 0..100 {
                let m1 = hi - 0.618 * (hi - lo);
                let m2 = lo + 0.618 * (hi - lo);
                if h(m1) < h(m2) { hi = m2 } else { lo = m1 }
            }
            let m = 0.5 * (lo + hi);
            lowest = lowest.min(h(m));
            (h(m) <= 0.0).then_some((t - 2.0 * step, m))
        } else {
            None
        };
        if let Some((mut lo, mut hi)) = bracket {
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if h(mid) > 0.0 { lo = mid } else { hi = mid }
            }
            return (Some(hi), lowest);
        }
    }
    (None, lowest)
}

fn plate(gamma: Real, phase: Real, level: Real) -> OscillatingSurface {
    OscillatingSurface { level, amplitude: gamma * G / (OMEGA * OMEGA), omega: OMEGA, phase }
}

fn height_of(s: &OscillatingSurface, t: Real) -> Real {
    s.level + s.amplitude * (s.omega * t + s.phase).sin()
}

/// Largest |Δt| seen between predictor and brute force, over all cases of a test (printed).
fn compare(label: &str, predicted: Option<Real>, expected: (Option<Real>, Real), tolerance: Real) -> Option<Real> {
    match (predicted, expected.0) {
        (Some(p), Some(e)) => {
            assert!((p - e).abs() <= tolerance, "{label}: predicted {p}, brute force {e}");
            Some((p - e).abs())
        }
        (None, None) => None,
        (Some(p), None) => {
            assert!(expected.1 <= AMBIGUOUS, "{label}: predicted {p}, brute force none (lowest gap {:e})", expected.1);
            None
        }
        (None, Some(e)) => {
            assert!(expected.1 >= -AMBIGUOUS, "{label}: missed the contact at {e} (lowest gap {:e})", expected.1);
            None
        }
    }
}

/// One corner case: a disk at (x, z) d thrown at `speed` m/s roughly at the left corner of a
/// bump (at x = 0, 8 d above a Γ = 3 plate at `phase`; direction off by `aim` rad) from the gap
/// side. Returns |Δt| when both the predictor and the brute force find a contact (None if both
/// find none, or the start overlaps).
fn corner_case(x: Real, z: Real, speed: Real, aim: Real, phase: Real) -> Option<Real> {
    let surface = plate(3.0, phase, HEIGHT_D * D);
    let position = Vec2::new(x * D, z * D);
    let angle = (HEIGHT_D - z).atan2(-x) + aim;
    let velocity = speed * Vec2::new(angle.cos(), angle.sin());
    let gap = |t: Real| {
        let p = Vec2::new(position.x + velocity.x * t, position.y + (velocity.y - 0.5 * G * t) * t);
        (p - Vec2::new(0.0, height_of(&surface, t))).norm() - R
    };
    if gap(0.0) <= 1e-3 * D {
        return None;
    }
    let horizon = 0.02;
    let corner = CornerPoint { x: 0.0, bump_on_right: true };
    let predicted = time_to_corner(position, velocity, G, corner, &surface, R, horizon);
    compare("corner", predicted, brute(&gap, horizon), 1e-12)
}

/// One face case: a disk in a gap at (x, z) d (z above the floor of a Γ = 3 plate at `phase`)
/// thrown at a face at x = 0 (the bump on its right, 8 d high): contact when its rim reaches the
/// face while its centre is between floor and top.
fn face_case(x: Real, z: Real, vx: Real, vz: Real, phase: Real) -> Option<Real> {
    let floor = plate(3.0, phase, 0.0);
    let position = Vec2::new(x * D, z * D + height_of(&floor, 0.0));
    let velocity = Vec2::new(vx, vz);
    let face = FaceSpan { x: 0.0, height: HEIGHT_D * D, from_left: true };
    let horizon = 0.01;
    let predicted = time_to_face(position, velocity, G, face, &floor, R).filter(|&t| t <= horizon);
    let line = |t: Real| -(position.x + velocity.x * t) - R;
    let (root, lowest) = brute(&line, horizon);
    let root = root.filter(|&t| {
        let zeta = position.y + (velocity.y - 0.5 * G * t) * t - height_of(&floor, t);
        (0.0..=face.height).contains(&zeta)
    });
    compare("face", predicted, (root, lowest), 1e-12)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Random corner hits on a moving corner agree with brute force.
    #[test]
    fn corner_hits_agree_with_brute_force(
        x in -4.0..-0.3f64, z in 6.0..14.0f64, speed in 0.02..0.6f64, aim in -0.6..0.6f64, phase in 0.0..(2.0 * PI),
    ) {
        corner_case(x, z, speed, aim, phase);
    }

    /// Random face hits on a face moving with the plate agree with brute force.
    #[test]
    fn face_hits_agree_with_brute_force(
        x in -6.0..-0.55f64, z in 0.6..9.0f64, vx in -0.2..0.6f64, vz in -0.3..0.3f64, phase in 0.0..(2.0 * PI),
    ) {
        face_case(x, z, vx, vz, phase);
    }
}

/// The same cases from a fixed generator, counting the contacts exercised and printing the
/// largest disagreement (the number quoted in the report).
#[test]
fn predictor_errors_measured() {
    let mut state: u64 = 7;
    let mut next = |lo: Real, hi: Real| {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((state >> 11) as Real / (1u64 << 53) as Real)
    };
    let (mut corners, mut faces) = (Vec::new(), Vec::new());
    for _ in 0..400 {
        let case = (next(-4.0, -0.3), next(6.0, 14.0), next(0.02, 0.6), next(-0.6, 0.6), next(0.0, 2.0 * PI));
        corners.extend(corner_case(case.0, case.1, case.2, case.3, case.4));
        let case = (next(-6.0, -0.55), next(0.6, 9.0), next(-0.2, 0.6), next(-0.3, 0.3), next(0.0, 2.0 * PI));
        faces.extend(face_case(case.0, case.1, case.2, case.3, case.4));
    }
    let worst = |v: &[Real]| v.iter().copied().fold(0.0, Real::max);
    eprintln!(
        "corner hits {}: max |Δt| {:.2e} s; face hits {}: max |Δt| {:.2e} s",
        corners.len(),
        worst(&corners),
        faces.len(),
        worst(&faces)
    );
    assert!(corners.len() > 40 && faces.len() > 100, "{} corner and {} face hits", corners.len(), faces.len());
}

/// A disk that starts over the bump and moves out over the gap is searched from the moment its
/// centre crosses the face line; one moving further over the bump never meets the corner.
#[test]
fn corner_search_starts_where_the_corner_can_be_met() {
    let surface = plate(0.0, 0.0, HEIGHT_D * D);
    let corner = CornerPoint { x: 0.0, bump_on_right: true };
    // Over the top, 0.6 d above the corner's height, moving left at 0.1 m/s without gravity: it
    // passes 0.6 d > r above the corner.
    let p = Vec2::new(5.0 * D, (HEIGHT_D + 0.6) * D);
    assert_eq!(time_to_corner(p, Vec2::new(-0.1, 0.0), 0.0, corner, &surface, R, 1.0), None);
    // 0.02 d above the top, moving out at 0.02 m/s: it leaves the top (at 0.75 ms) after falling
    // 0.009 d, and falls onto the corner after (slower than sqrt(r g): it cannot fly over it).
    let v = Vec2::new(-0.02, 0.0);
    let p = Vec2::new(0.05 * D, (HEIGHT_D + 0.52) * D);
    let t = time_to_corner(p, v, G, corner, &surface, R, 1.0).expect("it falls onto the corner");
    let cross = 0.05 * D / 0.02;
    assert!(t > cross, "{t} before the centre leaves the top at {cross}");
    let gap = |t: Real| {
        let q = Vec2::new(p.x + v.x * t, p.y - 0.5 * G * t * t);
        (q - Vec2::new(0.0, HEIGHT_D * D)).norm() - R
    };
    assert!(gap(t).abs() < 1e-15, "gap {:e} at the contact", gap(t));
    // Moving further over the bump: never.
    assert_eq!(time_to_corner(p, Vec2::new(0.1, 0.0), G, corner, &surface, R, 1.0), None);
}

// ---------------------------------------------------------------------------------------------
// Scenes.

/// Smooth disks listed one by one in a fixed container 40 d × 20 d on the paper's profile
/// (bumps [0, 10] d, [20, 30] d; gaps [10, 20] d, [30, 40] d), elastic, 10 frames per "cycle"
/// of 10 ms.
fn list_scene(list: Vec<DiskStart>, gravity: Real, cycles: f64) -> Scene {
    Scene {
        name: "structured".into(),
        disks: Disks {
            count: list.len(),
            diameter_m: D,
            mass_kg: 1e-8,
            placement: Placement::List(list),
            velocities: InitialVelocities::Rest,
        },
        container: Container { width_d: 40.0, height_d: 20.0, sides: Sides::Walls },
        gravity_m_s2: gravity,
        drive: Drive::Fixed { period_s: 0.01 },
        bottom: Bottom::paper_structured(),
        restitution: Restitution::Constant(1.0),
        rotation: Rotation::Off,
        run: Run { transient_cycles: 0.0, cycles, max_events: None, checkpoint_every_cycles: None },
        sampling: Sampling { frames_per_period: 10, period_cycles: 1 },
        ..paper(&[])
    }
}

/// A smooth elastic disk in the gap [10, 20] d, 4 d above the floor, moving right at 0.1 m/s
/// under gravity in a fixed container: it bounces between the faces (x = 10 d and 20 d, centre
/// at 10.5 d and 19.5 d) at t = (19.5 d − x0)/v + k · 9 d/v, and on the floor at
/// t = t1 (2k + 1) with t1 = sqrt(2 (4 d − r)/g); it never rises above the bumps (8 d). Every
/// collision time matches the merged closed-form sequence to 1e-12 relative.
#[test]
fn disk_bounces_between_the_faces_of_a_gap() {
    let (x0, z0, v) = (15.0, 4.0, 0.1);
    let scene = list_scene(vec![disk(x0, z0, v, 0.0)], G, 20.0);
    let budget = 100_000;
    let (report, log) = run(scene, budget);
    assert_completed(&report, budget);
    let end = report.simulated_time;
    let mut expected = Vec::new();
    let mut t = (19.5 - x0) * D / v;
    while t < end {
        expected.push(t);
        t += 9.0 * D / v;
    }
    let t1 = (2.0 * (z0 - 0.5) * D / G).sqrt();
    let mut k = 0.0;
    while t1 * (2.0 * k + 1.0) < end {
        expected.push(t1 * (2.0 * k + 1.0));
        k += 1.0;
    }
    expected.sort_by(Real::total_cmp);
    let times: Vec<Real> = log.collisions.iter().map(|c| c.time).collect();
    assert_eq!(times.len(), expected.len(), "collisions {:?}", report.scheme.counters);
    let worst = times.iter().zip(&expected).map(|(a, b)| (a - b).abs() / b).fold(0.0, Real::max);
    eprintln!("gap bounces: {} collisions, worst relative time error {worst:.2e}", times.len());
    assert!(worst <= 1e-12, "worst relative error {worst:e}");
    assert!(
        report.scheme.counters.structure_face >= 7 && report.scheme.counters.plate >= 7,
        "{:?}",
        report.scheme.counters
    );
    assert_eq!(report.scheme.counters.structure_top + report.scheme.counters.structure_corner, 0);
    assert_eq!(report.scheme.counters.landing, 0);
}

/// Head-on: a disk moving along the corner's diagonal (45°, no gravity) hits the left corner of
/// the bump at x = 20 d, 8 d high, with its centre on the diagonal: the normal is parallel to its
/// velocity, so an elastic smooth collision sends it straight back. Contact when the centre is
/// r from the corner: at t = (√2 (20 − x0) d − r)/|v| from (x0, 8 − (20 − x0)) d.
#[test]
fn corner_hit_head_on_sends_the_disk_straight_back() {
    let (x0, speed) = (15.0, 0.1);
    let c = speed / 2f64.sqrt();
    let scene = list_scene(vec![disk(x0, HEIGHT_D + (20.0 - x0), c, -c)], 0.0, 4.0);
    let budget = 10_000;
    let (report, log) = run(scene, budget);
    assert_completed(&report, budget);
    let hit = log.collisions[0];
    let want = (2f64.sqrt() * (20.0 - x0) * D - R) / speed;
    assert!((hit.time - want).abs() <= 1e-12 * want, "corner hit at {} s, expected {want} s", hit.time);
    assert_eq!(report.scheme.counters.structure_corner, 1, "{:?}", report.scheme.counters);
    assert!((hit.normal_speed - speed).abs() < 1e-12, "normal speed {}", hit.normal_speed);
    // Straight back along the diagonal: at a frame after the hit the disk is back on it.
    let &(t, p, _) = log.frames.iter().find(|f| f.0 > hit.time && f.0 < 2.0 * want).expect("a frame");
    let back = Vec2::new(x0 * D, (HEIGHT_D + 20.0 - x0) * D) + Vec2::new(c, -c) * (2.0 * want - t);
    assert!((p - back).norm() < 1e-9 * D, "at {t} s: {p:?}, expected {back:?}");
}

/// A disk flying level at height δ = 0.3 d above the corner's height toward the bump at x = 20 d
/// (no gravity) grazes the corner when its centre is sqrt(r² − δ²) = 0.4 d short of it, and is
/// deflected by the elastic collision with normal (0.4, −0.3)/0.5.
#[test]
fn level_flight_grazes_the_corner() {
    let speed = 0.1;
    let scene = list_scene(vec![disk(15.0, HEIGHT_D + 0.3, speed, 0.0)], 0.0, 3.0);
    let budget = 10_000;
    let (report, log) = run(scene, budget);
    assert_completed(&report, budget);
    let hit = log.collisions[0];
    let want = (20.0 - 0.4 - 15.0) * D / speed;
    assert!((hit.time - want).abs() <= 1e-12 * want, "corner at {} s, expected {want} s", hit.time);
    assert!((hit.normal_speed - 0.8 * speed).abs() < 1e-12, "normal speed {}", hit.normal_speed);
    assert_eq!(report.scheme.counters.structure_corner, 1, "{:?}", report.scheme.counters);
}

/// A disk placed on the top of the bump [20, 30] d, sliding left at `speed`: it lands at once
/// (resting contact), slides to the top's end at x = 20 d, t_edge = (x0 − 20) d / v, and then
/// either leaves (|v|² > r g: it cannot touch the corner again) and falls to the floor 8 d below,
/// landing at t_edge + sqrt(2 · 8 d / g), or (slower) stops at the edge and stays there.
fn slide_off_a_top(speed: Real) -> (Report, Log, Real) {
    let x0 = 25.0;
    let mut scene = list_scene(vec![disk(x0, HEIGHT_D + 0.5, -speed, 0.0)], G, 20.0);
    scene.restitution = Restitution::Constant(0.5);
    let budget = 100_000;
    let (report, log) = run(scene, budget);
    assert_completed(&report, budget);
    (report, log, (x0 - 20.0) * D / speed)
}

#[test]
fn disk_sliding_fast_along_a_top_flies_off_its_corner() {
    let (report, log, edge) = slide_off_a_top(0.1);
    assert_eq!(report.scheme.counters.structure_corner, 0, "{:?}", report.scheme.counters);
    assert_eq!(report.scheme.counters.takeoff, 1, "{:?}", report.scheme.counters);
    let floor = log.collisions.iter().find(|c| c.time > edge).expect("it lands on the floor");
    let want = edge + (2.0 * HEIGHT_D * D / G).sqrt();
    assert!((floor.time - want).abs() <= 1e-12 * want, "landed at {} s, expected {want} s", floor.time);
    assert!((floor.normal_speed - (2.0 * G * HEIGHT_D * D).sqrt()).abs() < 1e-9);
}

#[test]
fn disk_sliding_slowly_along_a_top_stops_at_its_edge() {
    let (report, _, _) = slide_off_a_top(0.01);
    assert_eq!(report.scheme.counters.halt, 1, "{:?}", report.scheme.counters);
    let (p, v, _) = report.final_state[0];
    assert!((p.x - 20.0 * D).abs() < 1e-15, "final x {} d", p.x / D);
    assert!((p.y - (HEIGHT_D + 0.5) * D).abs() < 1e-15 && v.norm() == 0.0, "{p:?} {v:?}");
}

/// Sliding off a top's end wherever the end lies. A resting disk's x is kept on a grid of
/// powers of two (README, "Resting contact"), which could put a disk that had just left the end
/// a few ulps back over the top: there it met the top again at once, landed, reached the end
/// again, for ever (the sweep point h8-p10 seed 3 of validation/structured stalled so at
/// t = 1.197 s). With the bump [20, 30] d shifted by 0.05 d steps, a disk sliding fast off its
/// left or right end leaves it once, in free flight, and falls to the floor 8 d below.
#[test]
fn a_disk_leaves_a_tops_end_wherever_the_end_lies() {
    let speed = 0.1;
    for k in 0..40 {
        let shift = 0.05 * k as Real;
        for direction in [-1.0, 1.0] {
            let mut scene = list_scene(vec![disk(25.0 + shift, HEIGHT_D + 0.5, direction * speed, 0.0)], G, 20.0);
            scene.restitution = Restitution::Constant(0.5);
            let Bottom::Structured { offset_d, .. } = &mut scene.bottom else { unreachable!() };
            *offset_d = shift;
            let budget = 100_000;
            let (report, log) = run(scene, budget);
            let case =
                format!("bump shifted by {shift:.2} d, sliding {}", if direction < 0.0 { "left" } else { "right" });
            assert!(report.scheme.counters.total < budget, "{case}: {}", report.scheme.stop.describe());
            assert_completed(&report, budget);
            assert_eq!(report.scheme.counters.takeoff, 1, "{case}: {:?}", report.scheme.counters);
            let edge = 5.0 * D / speed;
            let floor = log.collisions.iter().find(|c| c.time > edge).unwrap_or_else(|| panic!("{case}: no landing"));
            let want = edge + (2.0 * HEIGHT_D * D / G).sqrt();
            assert!((floor.time - want).abs() <= 1e-9 * want, "{case}: landed at {} s, expected {want} s", floor.time);
        }
    }
}

/// The step scheme uses the same predictors: in the gap-bounce scene every collision is
/// isolated, so at dt = 1e-4 s it makes the same collisions and ends in the same state.
#[test]
fn step_scheme_finds_the_same_structure_contacts() {
    let mut scene = list_scene(vec![disk(15.0, 4.0, 0.1, 0.0), disk(35.0, 12.0, -0.07, 0.05)], G, 10.0);
    scene.name = "structured, step vs event".into();
    let event = simulate(&scene, &Options::default(), &mut Log::default());
    let step = simulate_step(&scene, 1e-4, &StepOptions::default(), &mut Log::default());
    eprintln!("event {:?}\nstep {:?}", event.scheme.counters, step.scheme.collisions);
    let structure = event.scheme.counters.structure_face
        + event.scheme.counters.structure_top
        + event.scheme.counters.structure_corner;
    assert!(structure >= 5 && step.scheme.collisions.structure == structure, "{:?}", step.scheme.collisions);
    assert_eq!(step.scheme.collisions.plate, event.scheme.counters.plate);
    assert_eq!(step.scheme.collisions.total(), event.scheme.counters.collisions());
    for (a, b) in event.final_state.iter().zip(&step.final_state) {
        assert!((a.0 - b.0).norm() < 1e-9 * D, "event {:?} step {:?}", a.0, b.0);
    }
    assert!(step.max_overlap_d <= MAX_OVERLAP_D, "step overlap {:e} d", step.max_overlap_d);
}

/// Head-on hard cases on a vibrating structured bottom with the paper's law and rough disks
/// (e_w = 1), Γ = 3, f = 20 Hz, 20 cycles, bumps [1.2, 11.2] d, [21.2, 31.2] d (offset 1.2 d), so
/// that a slot 1.2 d wide is left between the left wall and the first bump: one disk dropped
/// into the slot (it rattles between the wall, the face and the floor, the corner trap of issue
/// 3 with a second wall), one dropped exactly above a convex corner (x = 11.2 d: head-on, met as
/// the top's end), one dropped onto the corner at 21.2 d along its diagonal. Bounded events,
/// no overlap, the ledger closed.
#[test]
fn corner_hits_head_on_and_the_slot_at_the_wall_on_a_vibrating_plate() {
    let mut scene = paper(&["drive.gamma=3", "run.transient_cycles=0", "run.cycles=20"]);
    scene.name = "structured hard cases".into();
    scene.container = Container { width_d: 40.0, height_d: 30.0, sides: Sides::Walls };
    scene.bottom = Bottom::Structured { period_d: 20.0, bump_d: 10.0, gap_d: 10.0, height_d: HEIGHT_D, offset_d: 1.2 };
    let diagonal = 21.2 - 3.0 / 2f64.sqrt();
    scene.disks.placement = Placement::List(vec![
        disk(0.6, 12.0, 0.0, 0.0),
        disk(11.2, 14.0, 0.0, 0.0),
        disk(diagonal, HEIGHT_D + 3.0 / 2f64.sqrt(), 0.05, -0.05),
    ]);
    let budget = 3_000_000;
    let (report, _) = run(scene, budget);
    assert_completed(&report, budget);
    let c = &report.scheme.counters;
    assert!(c.structure_corner > 0 && c.structure_face > 0 && c.structure_top > 0, "{c:?}");
}

/// The hard case left open by issue 3: the paper's scene (rough disks, eq. 2, Γ = 3, f = 20 Hz)
/// with 200 disks on the structured bottom for 10 cycles. Disks are wedged between faces and
/// floors (concave corners), between the bump at the left wall and the wall, and knocked off
/// the convex corners; collapse episodes are resolved by TC. Bounded events, no overlap, ledger.
#[test]
fn paper_model_on_the_structured_bottom_with_200_disks() {
    let mut scene = paper(&["disks.count=200", "drive.gamma=3", "run.transient_cycles=0", "run.cycles=10"]);
    scene.name = "paper, 200 disks, structured".into();
    scene.bottom = Bottom::paper_structured();
    let budget = 5_000_000;
    let (report, _) = run(scene, budget);
    assert_completed(&report, budget);
    let c = &report.scheme.counters;
    assert!(c.structure_top > 0 && c.structure_face > 0 && c.structure_corner > 0, "{c:?}");
}

/// The paper's structured scene (scenarios/huang-fig2-structured.ron: 2500 disks, Γ = 3,
/// f = 20 Hz) for two cycles from rest.
#[test]
fn paper_structured_scene_two_cycles() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/huang-fig2-structured.ron");
    let overrides = ["run.transient_cycles=0".to_string(), "run.cycles=2".to_string()];
    let scene = load_scene(Some(&path), &overrides).expect("the scenario loads");
    let budget = 50_000_000;
    let (report, _) = run(scene, budget);
    assert_completed(&report, budget);
    let c = &report.scheme.counters;
    let per = |n: u64| n as Real / (2500.0 * 2.0);
    eprintln!(
        "per disk per cycle: disk–disk {:.1}, floor {:.2}, top {:.2}, face {:.2}, corner {:.3}, wall {:.3}; \
         {:.3e} events/s",
        per(c.disk_disk),
        per(c.plate),
        per(c.structure_top),
        per(c.structure_face),
        per(c.structure_corner),
        per(c.side_wall),
        c.total as Real / report.wall_time_s
    );
    assert!(c.structure_top > 0 && c.structure_face > 0 && c.structure_corner > 0, "{c:?}");
}

// ---------------------------------------------------------------------------------------------
// The scene format.

/// What validation says about structured bottoms: each rule names its field.
#[test]
fn structured_bottoms_are_validated() {
    let structured = |f: &dyn Fn(&mut Scene)| {
        let mut s = paper(&[]);
        s.bottom = Bottom::paper_structured();
        f(&mut s);
        validate(&s).into_iter().next().map(|issue| issue.path)
    };
    assert_eq!(structured(&|_| {}), None);
    let set = |period_d: f64, bump_d: f64, gap_d: f64, height_d: f64| {
        move |s: &mut Scene| s.bottom = Bottom::Structured { period_d, bump_d, gap_d, height_d, offset_d: 3.0 }
    };
    assert_eq!(structured(&set(20.0, 10.0, 10.0, 8.0)), None);
    assert_eq!(structured(&set(18.0, 10.0, 10.0, 8.0)).as_deref(), Some("bottom.period_d"));
    assert_eq!(structured(&set(10.5, 10.0, 0.5, 8.0)).as_deref(), Some("bottom.gap_d"));
    assert_eq!(structured(&set(20.0, 0.0, 20.0, 8.0)).as_deref(), Some("bottom.bump_d"));
    assert_eq!(structured(&set(20.0, 10.0, 10.0, 0.2)).as_deref(), Some("bottom.height_d"));
    assert_eq!(structured(&set(20.0, 10.0, 10.0, 99.5)).as_deref(), Some("bottom.height_d"));
    assert_eq!(structured(&|s| s.container.sides = Sides::Periodic).as_deref(), Some("container.sides"));
    let inside = |s: &mut Scene| s.disks.placement = Placement::List(vec![disk(5.0, 4.0, 0.0, 0.0)]);
    assert_eq!(structured(&inside).as_deref(), Some("disks.placement[0].z_d"));
    let corner = |s: &mut Scene| s.disks.placement = Placement::List(vec![disk(10.3, 8.3, 0.0, 0.0)]);
    assert_eq!(structured(&corner).as_deref(), Some("disks.placement[0].z_d"));
    let clear = |s: &mut Scene| s.disks.placement = Placement::List(vec![disk(10.5, 0.5, 0.0, 0.0)]);
    assert_eq!(structured(&clear), None);
    // `--set` reaches the variant's fields.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/huang-fig2-structured.ron");
    let scene = load_scene(Some(&path), &["bottom.height_d=4".to_string()]).expect("a lower profile");
    assert!(matches!(scene.bottom, Bottom::Structured { height_d: 4.0, .. }), "{:?}", scene.bottom);
}

/// Random and hexagonal placements leave the bumps free.
#[test]
fn placements_avoid_the_bumps() {
    for placement in [Placement::Random, Placement::Hexagonal(0.6)] {
        let mut s = paper(&["disks.count=1500"]);
        s.bottom = Bottom::paper_structured();
        s.disks.placement = placement.clone();
        assert_eq!(validate(&s), vec![], "{placement:?}");
        let profile = vibrobed::scene::initial::profile_d(&s).expect("structured");
        let disks = vibrobed::scene::initial::initial_disks(&s);
        assert_eq!(disks.len(), 1500);
        let deepest =
            disks.iter().map(|k| profile.overlap(k.position.x / D, k.position.y / D, 0.5)).fold(Real::MIN, Real::max);
        assert!(deepest <= 0.0, "{placement:?}: a disk reaches {deepest} d into the profile");
        if let Placement::Hexagonal(_) = placement {
            // Filled from the bottom: the gaps hold disks.
            assert!(disks.iter().any(|k| k.position.y < 2.0 * D), "no disk in the gaps");
        }
    }
}
