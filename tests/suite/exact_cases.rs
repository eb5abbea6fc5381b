//! Closed-form cases run through the whole event engine: a disk dropped on a fixed floor with
//! constant restitution, and an elastic gas without gravity whose energy must not drift.

use vibrobed::event::{Options, simulate};
use vibrobed::math::Real;
use vibrobed::observer::{CollisionEvent, CollisionKind, Observer};
use vibrobed::scene::model::*;

const D: Real = 3.0e-4;
const G: Real = 9.81;

fn base_scene(disks: Disks, width_d: f64, height_d: f64) -> Scene {
    Scene {
        name: "test".into(),
        seed: 7,
        disks,
        container: Container { width_d, height_d, sides: Sides::Walls },
        gravity_m_s2: G,
        drive: Drive::Fixed { period_s: 0.01 },
        bottom: Bottom::Flat,
        restitution: Restitution::Constant(0.9),
        rotation: Rotation::Off,
        run: Run { transient_cycles: 0.0, cycles: 30.0, max_events: None, checkpoint_every_cycles: None },
        sampling: Sampling { frames_per_period: 10, period_cycles: 1 },
        collapse: Collapse::default(),
        resting: Resting::default(),
        statistics: Default::default(),
        output: Default::default(),
    }
}

#[derive(Default)]
struct Log(Vec<CollisionEvent>);

impl Observer for Log {
    fn collision(&mut self, event: &CollisionEvent) {
        self.0.push(*event);
    }
}

/// A disk released at rest with its centre h above the contact level bounces at
/// t_1 = sqrt(2h/g), t_{k+1} = t_k + 2 e^k v_1 / g with impact speeds e^k v_1, v_1 = g t_1
/// (so bounce heights e^{2k} h).
#[test]
fn disk_dropped_on_a_fixed_floor_bounces_as_the_closed_form() {
    let e = 0.9;
    let z0_d = 10.0;
    let start = DiskStart { x_d: 5.0, z_d: z0_d, vx_m_s: 0.0, vz_m_s: 0.0, spin_rad_s: 0.0 };
    let mut scene = base_scene(
        Disks {
            count: 1,
            diameter_m: D,
            mass_kg: 1e-8,
            placement: Placement::List(vec![start]),
            velocities: InitialVelocities::Rest,
        },
        10.0,
        20.0,
    );
    scene.restitution = Restitution::Constant(e);
    // Bounce 20 comes at 0.405 s; the bounces accumulate (inelastic collapse) at 0.458 s.
    scene.run.cycles = 45.0;
    let mut log = Log::default();
    let report = simulate(&scene, &Options::default(), &mut log);
    let h = (z0_d - 0.5) * D;
    let t1 = (2.0 * h / G).sqrt();
    let v1 = G * t1;
    let bounces: Vec<_> = log.0.iter().filter(|c| matches!(c.kind, CollisionKind::Bottom(0))).collect();
    assert!(bounces.len() >= 20, "only {} bounces", bounces.len());
    let mut t = t1;
    for (k, bounce) in bounces.iter().take(20).enumerate() {
        let speed = e.powi(k as i32) * v1;
        assert!((bounce.time - t).abs() <= 1e-12 * t, "bounce {k}: t = {} expected {t}", bounce.time);
        assert!(
            (bounce.normal_speed - speed).abs() <= 1e-12 * speed,
            "bounce {k}: v = {} expected {speed}",
            bounce.normal_speed
        );
        let height = speed * speed / (2.0 * G);
        let expected_height = e.powi(2 * k as i32) * h;
        assert!((height - expected_height).abs() <= 1e-12 * expected_height);
        t += 2.0 * speed * e / G;
    }
    assert_eq!(report.scheme.counters.disk_disk, 0);
    assert!(report.max_overlap_d <= 1e-12, "overlap {}", report.max_overlap_d);
}

/// e = 1, no gravity, no rotation: kinetic energy is a constant of the motion, and no pair
/// may ever overlap by more than round-off.
#[test]
fn elastic_gas_keeps_its_energy_over_a_million_events() {
    let mut scene = base_scene(
        Disks {
            count: 1000,
            diameter_m: D,
            mass_kg: 1e-8,
            placement: Placement::Random,
            velocities: InitialVelocities::RandomDirection(0.5),
        },
        60.0,
        60.0,
    );
    scene.gravity_m_s2 = 0.0;
    scene.restitution = Restitution::Constant(1.0);
    scene.run = Run { transient_cycles: 0.0, cycles: 1e6, max_events: Some(1_000_000), checkpoint_every_cycles: None };
    let report = simulate(&scene, &Options::default(), &mut vibrobed::observer::Silent);
    assert_eq!(report.scheme.counters.total, 1_000_000);
    assert!(report.scheme.counters.disk_disk > 100_000, "{:?}", report.scheme.counters);
    assert_eq!(report.ledger.dissipated_j, 0.0);
    let drift = (report.ledger.final_j - report.ledger.initial_j).abs() / report.ledger.initial_j;
    assert!(drift <= 1e-12, "relative energy drift {drift:e}");
    assert!(report.ledger.ledger_error_rel <= 1e-12);
    assert!(report.max_overlap_d <= 1e-12, "overlap {} d", report.max_overlap_d);
    assert!(report.scheme.counters.sample > 10, "frames checked for overlap: {}", report.scheme.counters.sample);
}
