//! Closed-form checks of the collision operators of MODEL.md: conservation of momentum and of
//! angular momentum about any point, the post-collision contact velocities, and the energy loss
//! formula; for a disk against a moving plate, energy change = work − dissipation.

use approx::assert_relative_eq;
use vibrobed::math::{Real, Vec2, perp};
use vibrobed::physics::collide::{Motion, disk_disk, disk_surface};
use vibrobed::physics::energy::DiskProperties;
use vibrobed::physics::restitution::{PaperLaw, RestitutionLaw};
use vibrobed::physics::tangential::{RoughReverseWalls, RoughSmoothWalls};

const D: Real = 3.0e-4;
const M: Real = 3.5e-8;
const DELTA: Real = 0.28;

fn cross(a: Vec2, b: Vec2) -> Real {
    a.x * b.y - a.y * b.x
}

fn law() -> PaperLaw {
    PaperLaw::new(2.2, 0.75, 0.75, None, 9.81, D)
}

/// Oblique collisions at speeds below and above v0 = sqrt(g d) = 0.054 m/s, with spin.
fn cases() -> Vec<(Vec2, Motion, Motion)> {
    let mut cases = Vec::new();
    for (k, scale) in [0.002, 0.03, 0.3, 1.2].into_iter().enumerate() {
        let angle = 0.3 + 0.7 * k as Real;
        let n = Vec2::new(angle.cos(), angle.sin());
        let a = Motion { velocity: Vec2::new(1.0, -0.4) * scale, spin: 150.0 * scale / 0.3 };
        let b = Motion { velocity: Vec2::new(-0.7, 0.2) * scale, spin: -40.0 * scale / 0.3 };
        cases.push((n, a, b));
    }
    cases
}

#[test]
fn disk_disk_conserves_momentum_and_angular_momentum_about_any_point() {
    let disk = DiskProperties::new(D, M, Some(DELTA));
    let law = law();
    for (n, a, b) in cases() {
        let out = disk_disk(&law, &RoughReverseWalls { delta: DELTA }, &disk, n, a, b);
        let (a2, b2) = out.apply(a, b);
        let p_before = M * (a.velocity + b.velocity);
        let p_after = M * (a2.velocity + b2.velocity);
        assert_relative_eq!(p_before, p_after, epsilon = 1e-22);
        let x1 = Vec2::new(0.1, 0.2);
        let x2 = x1 + D * n;
        for point in [Vec2::zeros(), Vec2::new(-3.0, 7.0), x1 + 0.5 * D * n] {
            let l = |m1: Motion, m2: Motion| {
                M * cross(x1 - point, m1.velocity)
                    + M * cross(x2 - point, m2.velocity)
                    + disk.inertia * (m1.spin + m2.spin)
            };
            let (before, after) = (l(a, b), l(a2, b2));
            assert!((before - after).abs() <= 1e-13 * before.abs().max(1e-12), "{before} vs {after}");
        }
    }
}

#[test]
fn disk_disk_contact_velocities_and_energy_loss_follow_the_model() {
    let disk = DiskProperties::new(D, M, Some(DELTA));
    let law = law();
    let r = 0.5 * D;
    for (n, a, b) in cases() {
        let t = perp(n);
        let g_n = (a.velocity - b.velocity).dot(&n);
        let g_t = (a.velocity - b.velocity).dot(&t) + r * (a.spin + b.spin);
        let (e_n, e_s) = (law.coefficient(g_n.abs()), law.coefficient(g_t.abs()));
        let out = disk_disk(&law, &RoughReverseWalls { delta: DELTA }, &disk, n, a, b);
        let (a2, b2) = out.apply(a, b);
        let g_n2 = (a2.velocity - b2.velocity).dot(&n);
        let g_t2 = (a2.velocity - b2.velocity).dot(&t) + r * (a2.spin + b2.spin);
        assert_relative_eq!(g_n2, -e_n * g_n, max_relative = 1e-12);
        assert_relative_eq!(g_t2, -e_s * g_t, max_relative = 1e-12);
        let kinetic = |x: Motion| disk.kinetic_energy(x.velocity, x.spin);
        let lost = kinetic(a) + kinetic(b) - kinetic(a2) - kinetic(b2);
        let formula = M / 4.0 * (1.0 - e_n * e_n) * g_n * g_n + M * DELTA / 4.0 * (1.0 - e_s * e_s) * g_t * g_t;
        assert_relative_eq!(lost, formula, max_relative = 1e-9);
        assert_relative_eq!(out.dissipated, formula, max_relative = 1e-12);
    }
}

#[test]
fn disk_against_moving_plate_energy_change_is_work_minus_dissipation() {
    let disk = DiskProperties::new(D, M, Some(DELTA));
    let law = law();
    let r = 0.5 * D;
    for (n_wall, plate_speed) in
        [(Vec2::new(0.0, -1.0), 0.31), (Vec2::new(0.0, -1.0), -0.2), (Vec2::new(-1.0, 0.0), 0.25)]
    {
        for (_, a, _) in cases() {
            // Make the disk approach the surface: relative normal speed > 0.
            let u = Vec2::new(0.0, plate_speed);
            let mut a = a;
            let approach = (a.velocity - u).dot(&n_wall);
            if approach <= 0.0 {
                a.velocity -= 2.0 * approach * n_wall - 0.01 * n_wall;
            }
            let t = perp(n_wall);
            let g_n = (a.velocity - u).dot(&n_wall);
            let g_t = (a.velocity - u).dot(&t) + r * a.spin;
            let out = disk_surface(&law, &RoughReverseWalls { delta: DELTA }, &disk, n_wall, u, a);
            let a2 = out.apply(a);
            assert_relative_eq!((a2.velocity - u).dot(&n_wall), -law.coefficient(g_n) * g_n, max_relative = 1e-12);
            // e_w = 1: the surface velocity reverses.
            assert_relative_eq!((a2.velocity - u).dot(&t) + r * a2.spin, -g_t, max_relative = 1e-12);
            let change = disk.kinetic_energy(a2.velocity, a2.spin) - disk.kinetic_energy(a.velocity, a.spin);
            let scale = disk.kinetic_energy(a.velocity, a.spin) + out.work.abs();
            assert!(
                (change - (out.work - out.dissipated)).abs() <= 1e-13 * scale,
                "{change} vs {}",
                out.work - out.dissipated
            );
            assert_relative_eq!(out.work, M * (a2.velocity - a.velocity).dot(&u), max_relative = 1e-12);
            // Angular momentum about the contact point is unchanged (the force acts there).
            let contact = r * n_wall;
            let l = |x: Motion| M * cross(-contact, x.velocity) + disk.inertia * x.spin;
            assert!((l(a) - l(a2)).abs() <= 1e-13 * l(a).abs().max(M * r * 1e-3));
            // A smooth wall leaves the tangential part alone.
            let smooth = disk_surface(&law, &RoughSmoothWalls { delta: DELTA }, &disk, n_wall, u, a).apply(a);
            assert_relative_eq!(smooth.velocity.dot(&t), a.velocity.dot(&t), max_relative = 1e-12);
            assert_eq!(smooth.spin, a.spin);
        }
    }
}
