//! Resting contact on a vibrating plate. A disk whose landing speed relative to the plate is
//! below the scene's threshold rides the plate (its centre follows z_p + r) until the plate's
//! acceleration falls below −g, i.e. sin(ω t) > 1/Γ: it must leave exactly at the phase
//! arcsin(1/Γ); for Γ < 1 it never leaves, and riding must cost a bounded number of events per
//! cycle. The energy ledger includes the plate's work on a riding disk.

use std::f64::consts::{PI, TAU};
use vibrobed::event::{Options, simulate};
use vibrobed::math::{Real, Vec2};
use vibrobed::observer::Observer;
use vibrobed::scene::load::load_scene;

#[derive(Default)]
struct Takeoffs(Vec<Real>);

impl Observer for Takeoffs {
    fn takeoff(&mut self, _disk: usize, time: Real) {
        self.0.push(time);
    }
}

/// One disk dropped from 3 d onto the paper's plate at frequency 20 Hz and the given Γ, with
/// constant restitution e = 0.5 so that its bounces die out (with the paper's law, e → 1 at low
/// speed and a disk on a plate above Γ = 1 keeps bouncing).
fn one_disk(gamma: f64, cycles: f64) -> vibrobed::scene::Scene {
    let sets = [
        "restitution=Constant(0.5)".into(),
        format!("drive.gamma={gamma}"),
        "disks.placement=List([(x_d: 10.0, z_d: 3.0)])".into(),
        "container.width_d=20".into(),
        "container.height_d=10".into(),
        "run.transient_cycles=0".into(),
        format!("run.cycles={cycles}"),
    ];
    load_scene(None, &sets).expect("valid scene")
}

#[test]
fn below_gamma_one_a_disk_rides_the_plate_forever_at_bounded_cost() {
    let short = simulate(&one_disk(0.8, 10.0), &Options::default(), &mut Takeoffs::default());
    let long = simulate(&one_disk(0.8, 50.0), &Options::default(), &mut Takeoffs::default());
    for report in [&short, &long] {
        assert_eq!(report.scheme.stop.describe(), "completed");
        assert_eq!(report.scheme.counters.landing, 1, "{:?}", report.scheme.counters);
        assert_eq!(report.scheme.counters.takeoff, 0);
        assert!(report.max_overlap_d <= 1e-10, "{}", report.max_overlap_d);
        assert!(report.ledger.ledger_error_rel <= 1e-12, "{:?}", report.ledger);
    }
    // Riding costs cell crossings (the plate carries the centre through rows) and frames only.
    let per_cycle = (long.scheme.counters.total - short.scheme.counters.total) as f64 / 40.0;
    let frames_per_cycle = 25.0;
    assert!(
        per_cycle <= frames_per_cycle + 10.0,
        "{per_cycle} events per cycle while riding: {:?}",
        long.scheme.counters
    );
    assert_eq!(long.scheme.counters.plate, short.scheme.counters.plate, "no more plate collisions while riding");
}

#[test]
fn just_above_gamma_one_the_disk_takes_off_at_phase_arcsin_one_over_gamma() {
    let gamma = 1.2;
    let mut takeoffs = Takeoffs::default();
    let report = simulate(&one_disk(gamma, 10.0), &Options::default(), &mut takeoffs);
    assert_eq!(report.scheme.stop.describe(), "completed");
    assert!(takeoffs.0.len() >= 5, "{} takeoffs: {:?}", takeoffs.0.len(), report.scheme.counters);
    let omega = TAU * 20.0;
    let expected = (1.0 / gamma).asin();
    for &t in &takeoffs.0 {
        let phase = (omega * t).rem_euclid(TAU);
        assert!((phase - expected).abs() <= 1e-9, "takeoff at phase {phase}, expected {expected}");
    }
    assert!(expected < PI / 2.0);
    assert!(report.max_overlap_d <= 1e-10);
    assert!(report.ledger.ledger_error_rel <= 1e-12, "{:?}", report.ledger);
}

/// Two disks stacked on a fixed floor with e = 0.5: the bottom one comes to rest on the floor
/// (rides it) and the top one bounces on it ever lower (a two-body inelastic collapse) until
/// its normal speed falls below the resting speed; then it rests on the resting disk (a
/// stack). Before stacks existed this run stopped as `pinned`: the top disk touched with zero
/// normal speed while gravity pushed it in, which impulses cannot resolve.
#[test]
fn a_disk_landing_on_a_resting_disk_rests_on_it() {
    let sets = [
        "restitution=Constant(0.5)",
        "rotation=Off",
        "drive=Fixed(period_s: 0.05)",
        "disks.placement=List([(x_d: 5.0, z_d: 0.6), (x_d: 5.0, z_d: 2.0)])",
        "container.width_d=10",
        "container.height_d=10",
        "run.transient_cycles=0",
        "run.cycles=40",
        "run.max_events=100000",
    ];
    let scene = load_scene(None, &sets.map(String::from)).expect("valid scene");
    let report = simulate(&scene, &Options::default(), &mut Takeoffs::default());
    assert_eq!(report.scheme.stop.describe(), "completed", "{:?}", report.scheme.counters);
    assert!(report.scheme.counters.total < 10_000, "{:?}", report.scheme.counters);
    // Each bounce of the top disk knocks the bottom one off the floor, so it lands many times.
    assert!(report.scheme.counters.landing >= 1, "{:?}", report.scheme.counters);
    assert_eq!(report.scheme.counters.stacking, 1, "{:?}", report.scheme.counters);
    let d = 300e-6;
    let [(bottom, v0, _), (top, v1, _)] = report.final_state[..] else { panic!("two disks") };
    assert_eq!((v0, v1), (Vec2::zeros(), Vec2::zeros()), "both at rest");
    assert_eq!(bottom.y, 0.5 * d, "the bottom disk rests on the floor");
    assert!((top - bottom - Vec2::new(0.0, d)).norm() <= 1e-12 * d, "the top disk rests on it: {top:?}");
    assert!(report.max_overlap_d <= 1e-10, "{}", report.max_overlap_d);
    assert!(report.ledger.ledger_error_rel <= 1e-12, "{:?}", report.ledger);
}

/// Collisions and frames as they come.
#[derive(Default)]
struct Record {
    pairs: Vec<Real>,
    frames: Vec<(Real, Vec<Vec2>, Vec<Vec2>)>,
}

impl Observer for Record {
    fn collision(&mut self, event: &vibrobed::observer::CollisionEvent) {
        if let vibrobed::observer::CollisionKind::Pair(..) = event.kind {
            self.pairs.push(event.time);
        }
    }
    fn frame(&mut self, frame: &vibrobed::observer::Frame<'_>) {
        self.frames.push((frame.time, frame.positions.to_vec(), frame.velocities.to_vec()));
    }
}

/// The disks of `placement` (a `List([..])`) on a fixed floor in a 10 d × 10 d box, e = 0.5,
/// no rotation, run for 0.3 of a 0.05 s "cycle" with every collision and frame recorded.
fn on_a_fixed_floor(placement: &str) -> (vibrobed::event::Report, Record) {
    let sets = [
        "restitution=Constant(0.5)".to_string(),
        "rotation=Off".into(),
        "drive=Fixed(period_s: 0.05)".into(),
        format!("disks.placement={placement}"),
        "container.width_d=10".into(),
        "container.height_d=10".into(),
        "run.transient_cycles=0".into(),
        "run.cycles=0.3".into(),
    ];
    let scene = load_scene(None, &sets).expect("valid scene");
    let mut record = Record::default();
    let report = simulate(&scene, &Options::default(), &mut record);
    assert_eq!(report.scheme.stop.describe(), "completed", "{:?}", report.scheme.counters);
    (report, record)
}

/// A disk resting on a fixed floor struck obliquely from above (e = 0.5, no rotation): the
/// impulse presses it into the floor, so it stays resting and takes only the horizontal part;
/// the floor takes the vertical part. Closed form with the effective mass 1/(1/m + n_x²/m):
/// with n = (−0.4, −√0.84) from the striking disk to the struck one and approach u, both disks
/// leave with horizontal speeds ±J n_x/m, J/m = (1 + e) u/(1 + n_x²), and the striking disk
/// rises with −u0 + J |n_y|/m. Knocked off the floor instead (a free binary collision), the
/// struck disk would move down into it and bounce.
#[test]
fn a_resting_disk_struck_from_above_stays_resting_and_slides() {
    let (d, g, e) = (300e-6, 9.81, 0.5);
    let (nx, ny) = (-0.4, -(1.0f64 - 0.16).sqrt());
    let top = 2.0;
    let (report, record) = on_a_fixed_floor(&format!("List([(x_d: 5.0, z_d: 0.5), (x_d: {}, z_d: {top})])", 5.0 - nx));
    assert_eq!(report.scheme.counters.pressed, 1, "{:?}", report.scheme.counters);
    let fall = (top - 0.5 + ny) * d;
    let strike = (2.0 * fall / g).sqrt();
    assert!((record.pairs[0] - strike).abs() <= 1e-12, "struck at {} s, not {strike} s", record.pairs[0]);
    let u0 = g * strike;
    let approach = -ny * u0;
    let kick = (1.0 + e) * approach / (1.0 + nx * nx);
    let (time, positions, velocities) = record.frames.iter().find(|f| f.0 > strike).expect("a frame after the strike");
    let struck = Vec2::new(kick * nx, 0.0);
    let striker = Vec2::new(-kick * nx, -u0 - kick * ny - g * (time - strike));
    assert!((velocities[0] - struck).norm() <= 1e-12, "struck disk: {:?}, expected {struck:?}", velocities[0]);
    assert_eq!(positions[0].y, 0.5 * d, "the struck disk stays on the floor");
    assert!((velocities[1] - striker).norm() <= 1e-12, "striking disk: {:?}, expected {striker:?}", velocities[1]);
    assert!(report.ledger.ledger_error_rel <= 1e-12, "{:?}", report.ledger);
}

/// A disk flying diagonally into the top-left corner (no gravity, e = 0.5, rough disks with
/// `Reverse` walls) meets the wall and the lid at one instant. Touching the other surface at
/// each, it gets no tangential impulse there (a corner): it leaves with (e u, −e u) and no
/// spin. With the tangential reversal, each surface would send it back into the other at once
/// (at Γ = 20, a disk pressed into the lid so alternated with the side wall at 5e-13 s
/// intervals until the run stopped `pinned`).
#[test]
fn a_disk_in_a_corner_gets_no_tangential_impulse() {
    let (e, u) = (0.5, 0.05);
    let sets = [
        "restitution=Constant(0.5)".to_string(),
        // Not this law's default, the Hertz time, which makes the second contact elastic.
        "collapse.response=Tc(contact_fraction: 1e-9)".into(),
        "gravity_m_s2=0".into(),
        "drive=Fixed(period_s: 0.05)".into(),
        format!("disks.placement=List([(x_d: 2.5, z_d: 7.5, vx_m_s: {}, vz_m_s: {u})])", -u),
        "container.width_d=10".into(),
        "container.height_d=10".into(),
        "run.transient_cycles=0".into(),
        "run.cycles=1".into(),
    ];
    let scene = load_scene(None, &sets).expect("valid scene");
    let report = simulate(&scene, &Options::default(), &mut Record::default());
    assert_eq!(report.scheme.stop.describe(), "completed", "{:?}", report.scheme.counters);
    assert_eq!(report.scheme.counters.corner, 2, "{:?}", report.scheme.counters);
    assert_eq!(report.scheme.counters.side_wall + report.scheme.counters.lid, 2, "{:?}", report.scheme.counters);
    let (_, velocity, spin) = report.final_state[0];
    assert!((velocity - Vec2::new(e * u, -e * u)).norm() <= 1e-15, "{velocity:?}");
    assert_eq!(spin, 0.0);
}

/// A free disk meets a stack of two resting disks (one on the floor, one on it) slower than
/// the resting speed, at the apex of its flight, a little below the top disk's centre (so it
/// does not come to rest on it; e = 0.5, no rotation). Newton's rule at the contact with the
/// stack, one body of mass 2m sliding along x, the floor taking the vertical part. Closed form
/// with n from the striking disk to the struck one and u along x: J = (1 + e) u n_x /
/// (1/m + n_x²/(2m)); the striking disk leaves with (u, 0) − (J/m) n, the stack slides on at
/// J n_x/(2m), momentum along x kept. As a body of infinite mass (before), the stack stayed
/// put: a stack sliding into a free disk wedged against a neighbour drove through it
/// (2.9e-10 d of overlap at Γ = 1.2).
#[test]
fn a_free_disk_striking_a_stack_sideways_slowly_shares_its_momentum_with_the_stack() {
    let (d, g, e, u) = (300e-6, 9.81, 0.5, 5e-5);
    let (nx, ny) = ((1.0f64 - 0.05 * 0.05).sqrt(), 0.05);
    let gap = 1e-3;
    let flight = gap * d / u;
    let rise = 0.5 * g * flight * flight / d;
    let (report, record) = on_a_fixed_floor(&format!(
        "List([(x_d: 5.0, z_d: 0.5), (x_d: 5.0, z_d: 1.5), (x_d: {}, z_d: {}, vx_m_s: {u}, vz_m_s: {})])",
        5.0 - nx - gap,
        1.5 - ny - rise,
        g * flight
    ));
    assert_eq!(report.scheme.counters.stacking, 1, "only the top disk rests on another: {:?}", report.scheme.counters);
    let strike = *record.pairs.iter().find(|&&t| t > 0.5 * flight).expect("the strike");
    assert!((strike - flight).abs() <= 1e-9 * flight, "struck at {strike} s, not {flight} s");
    let kick = (1.0 + e) * u * nx / (1.0 + 0.5 * nx * nx);
    let (time, _, velocities) = record.frames.iter().find(|f| f.0 > strike).expect("a frame after the strike");
    for (k, disk) in ["floor disk", "top disk"].iter().enumerate() {
        let slide = Vec2::new(0.5 * kick * nx, 0.0);
        assert!((velocities[k] - slide).norm() <= 1e-9 * u, "{disk}: {:?}, expected {slide:?}", velocities[k]);
    }
    let striker = Vec2::new(u - kick * nx, -kick * ny - g * (time - strike));
    assert!((velocities[2] - striker).norm() <= 1e-9 * u, "striking disk: {:?}, expected {striker:?}", velocities[2]);
    assert!(report.ledger.ledger_error_rel <= 1e-12, "{:?}", report.ledger);
}

/// One frame: time, plate height, plate velocity, and each disk's height and vertical velocity.
type LidFrame = (Real, Real, Real, Vec<(Real, Real)>);

/// Takeoffs and frames.
#[derive(Default)]
struct LidRecord {
    takeoffs: Vec<Real>,
    frames: Vec<LidFrame>,
}

impl Observer for LidRecord {
    fn takeoff(&mut self, _disk: usize, time: Real) {
        self.takeoffs.push(time);
    }
    fn frame(&mut self, frame: &vibrobed::observer::Frame<'_>) {
        let disks = frame.positions.iter().zip(frame.velocities).map(|(p, v)| (p.y, v.y)).collect();
        self.frames.push((frame.time, frame.plate_height, frame.plate_velocity, disks));
    }
}

/// The disks of `placement` in a container 20 d wide and `height_d` tall at Γ = 3, 20 Hz, with
/// constant restitution `e` and no rotation, for 10 cycles.
fn under_a_low_lid(placement: &str, height_d: f64, e: f64) -> (vibrobed::event::Report, LidRecord) {
    let sets = [
        format!("restitution=Constant({e})"),
        "rotation=Off".into(),
        "drive.gamma=3".into(),
        format!("disks.placement={placement}"),
        "container.width_d=20".into(),
        format!("container.height_d={height_d}"),
        "run.transient_cycles=0".into(),
        "run.cycles=10".into(),
        "run.max_events=100000".into(),
    ];
    let scene = load_scene(None, &sets).expect("valid scene");
    let mut record = LidRecord::default();
    let report = simulate(&scene, &Options::default(), &mut record);
    (report, record)
}

/// A disk on the plate of a container 2 d tall at Γ = 3 takes off at the phase arcsin(1/Γ);
/// the container, pulled down faster than gravity, brings the lid down onto it. With e = 0 it
/// stays against the lid (resting contact, mirrored: its centre follows the lid exactly) while
/// the acceleration is below −g, and leaves it at the phase π − arcsin(1/Γ), when gravity wins
/// again; with e = 0.5 its bounces under the lid die out (an inelastic collapse onto the lid)
/// before it rests there. Before this rule the run stopped `pinned` at its first lid contact
/// (t = 0.011 s: the disk at the lid's velocity, pressed into it, touching with zero normal
/// speed at every later contact; the paper scene with `Constant(0)`, seed 4, at t = 0.97 s).
#[test]
fn a_disk_flung_against_the_lid_rests_against_it_until_the_pull_eases() {
    let (d, gamma): (Real, Real) = (300e-6, 3.0);
    let omega = TAU * 20.0;
    let leave = (1.0 / gamma).asin();
    for (e, height_d) in [(0.0, 2.0), (0.5, 1.5)] {
        let (report, record) = under_a_low_lid("List([(x_d: 10.0, z_d: 0.5)])", height_d, e);
        assert_eq!(report.scheme.stop.describe(), "completed", "e = {e}: {:?}", report.scheme.counters);
        assert!(report.scheme.counters.lid_landing >= 5, "e = {e}: {:?}", report.scheme.counters);
        let phases: Vec<Real> = record.takeoffs.iter().map(|t| (omega * t).rem_euclid(TAU)).collect();
        let from_lid = phases.iter().filter(|&&p| (p - (PI - leave)).abs() <= 1e-9).count();
        let from_plate = phases.iter().filter(|&&p| (p - leave).abs() <= 1e-9).count();
        assert_eq!(from_lid + from_plate, phases.len(), "e = {e}: takeoffs at other phases: {phases:?}");
        assert_eq!(from_lid as u64, report.scheme.counters.lid_landing, "e = {e}: each rest against the lid ends so");
        let at_lid: Vec<_> = record
            .frames
            .iter()
            .filter(|(_, plate, _, disks)| (plate + (height_d - 0.5) * d - disks[0].0).abs() <= 1e-12 * d)
            .collect();
        assert!(at_lid.len() >= 5, "e = {e}: {} frames against the lid", at_lid.len());
        for (t, _, lid_velocity, disks) in at_lid {
            let phase = (omega * t).rem_euclid(TAU);
            assert!(phase >= leave && phase <= PI - leave, "e = {e}: at the lid at phase {phase}");
            assert!((disks[0].1 - lid_velocity).abs() <= 1e-12, "e = {e}: moving {} against the lid", disks[0].1);
        }
        assert!(report.max_overlap_d <= 1e-10, "{}", report.max_overlap_d);
        assert!(report.ledger.ledger_error_rel <= 1e-12, "{:?}", report.ledger);
    }
}

/// Two disks, one on the other, on the plate of a container 3 d tall at Γ = 3 with e = 0: the
/// upper comes to rest against the lid and the lower against it from below (a stack hanging
/// from the lid, pressed up by the container's pull), until both leave at π − arcsin(1/Γ).
#[test]
fn two_disks_flung_against_the_lid_hang_from_it_as_a_stack() {
    let d = 300e-6;
    let (report, record) = under_a_low_lid("List([(x_d: 10.0, z_d: 0.5), (x_d: 10.0, z_d: 1.6)])", 3.0, 0.0);
    assert_eq!(report.scheme.stop.describe(), "completed", "{:?}", report.scheme.counters);
    assert!(
        report.scheme.counters.lid_landing >= 5 && report.scheme.counters.stacking >= 5,
        "{:?}",
        report.scheme.counters
    );
    let hanging = record.frames.iter().filter(|(_, plate, _, disks)| {
        (plate + 2.5 * d - disks[1].0).abs() <= 1e-12 * d && (plate + 1.5 * d - disks[0].0).abs() <= 1e-12 * d
    });
    assert!(hanging.count() >= 5, "frames with both disks hanging from the lid");
    assert!(report.max_overlap_d <= 1e-10, "{}", report.max_overlap_d);
    assert!(report.ledger.ledger_error_rel <= 1e-12, "{:?}", report.ledger);
}
