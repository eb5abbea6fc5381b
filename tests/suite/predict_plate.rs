//! The oscillating plate/lid predictor against an independent brute-force search: a fine grid
//! over [0, horizon], golden-section refinement of every grid minimum (to catch grazing
//! contacts between samples) and bisection of the first approaching root.

use proptest::prelude::*;
use std::f64::consts::PI;
use vibrobed::math::Real;
use vibrobed::predict::disk_plate::{
    OscillatingSurface, VerticalMotion, search_from_above, search_from_below, time_to_surface_from_above,
    time_to_surface_from_below,
};

const D: Real = 3e-4;
const R: Real = 0.5 * D;
const G: Real = 9.81;
const OMEGA: Real = 2.0 * PI * 20.0;
const LID: Real = 0.02;
/// Grazes whose minimum gap is within this of zero may be reported or not.
const AMBIGUOUS: Real = 1e-13;
const GRID: usize = 200_000;

#[derive(Debug, Clone, Copy)]
struct Case {
    surface: OscillatingSurface,
    disk: VerticalMotion,
    horizon: Real,
    above: bool,
}

impl Case {
    /// Gap and its rate, written independently of the predictor.
    fn gap(&self, t: Real) -> (Real, Real) {
        let s = &self.surface;
        let theta = s.omega * t + s.phase;
        let z = self.disk.z + self.disk.vz * t - 0.5 * self.disk.g * t * t;
        let vz = self.disk.vz - self.disk.g * t;
        let zs = s.level + s.amplitude * theta.sin();
        let vs = s.amplitude * s.omega * theta.cos();
        if self.above { (z - R - zs, vz - vs) } else { (zs - z - R, vs - vz) }
    }

    fn h(&self, t: Real) -> Real {
        self.gap(t).0
    }

    fn predict(&self) -> Option<Real> {
        if self.above {
            time_to_surface_from_above(&self.surface, &self.disk, R, self.horizon)
        } else {
            time_to_surface_from_below(&self.surface, &self.disk, R, self.horizon)
        }
    }

    fn iterations(&self) -> (u32, bool) {
        let r = if self.above {
            search_from_above(&self.surface, &self.disk, R, self.horizon)
        } else {
            search_from_below(&self.surface, &self.disk, R, self.horizon)
        };
        (r.iterations, r.capped)
    }
}

fn surface(level: Real, gamma: Real, phase: Real) -> OscillatingSurface {
    OscillatingSurface { level, amplitude: gamma * G / (OMEGA * OMEGA), omega: OMEGA, phase }
}

/// Surface height and velocity at time t.
fn surface_at(s: &OscillatingSurface, t: Real) -> (Real, Real) {
    let theta = s.omega * t + s.phase;
    (s.level + s.amplitude * theta.sin(), s.amplitude * s.omega * theta.cos())
}

/// A disk with gap `h0` and relative approach-positive velocity `v_rel` (gap rate) now.
fn case_now(above: bool, gamma: Real, phase: Real, h0: Real, v_rel: Real, horizon: Real) -> Case {
    let level = if above { 0.0 } else { LID };
    let surface = surface(level, gamma, phase);
    let (zs, vs) = surface_at(&surface, 0.0);
    let (z, vz) = if above { (zs + R + h0, vs + v_rel) } else { (zs - R - h0, vs - v_rel) };
    Case { surface, disk: VerticalMotion { z, vz, g: G }, horizon, above }
}

/// A disk whose gap has a stationary point of value `hm` at time `tm`.
fn case_grazing(above: bool, gamma: Real, phase: Real, tm: Real, hm: Real, horizon: Real) -> Case {
    let level = if above { 0.0 } else { LID };
    let surface = surface(level, gamma, phase);
    let (zs, vs) = surface_at(&surface, tm);
    let (zm, vm) = if above { (zs + R + hm, vs) } else { (zs - R - hm, vs) };
    let vz = vm + G * tm;
    let z = zm - vz * tm + 0.5 * G * tm * tm;
    Case { surface, disk: VerticalMotion { z, vz, g: G }, horizon, above }
}

#[derive(Debug, Clone, Copy)]
struct Event {
    t: Real,
    /// A graze within [`AMBIGUOUS`] of zero, or a start of approach at |h'| < 1e-9 m/s.
    ambiguous: bool,
    /// A start of approach while still overlapping (after an initial receding overlap).
    overlapped: bool,
}

fn bisect(f: impl Fn(Real) -> Real, mut a: Real, mut b: Real) -> Real {
    // f(a) > 0 ≥ f(b) (or the sign pattern of the caller's choice): shrink to round-off.
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b || b - a < 1e-17 {
            break;
        }
        if f(m) > 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    a
}

fn golden_min(f: impl Fn(Real) -> Real, mut a: Real, mut b: Real) -> (Real, Real) {
    let k = 0.5 * (5f64.sqrt() - 1.0);
    let mut x1 = b - k * (b - a);
    let mut x2 = a + k * (b - a);
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..80 {
        if f1 < f2 {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - k * (b - a);
            f1 = f(x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + k * (b - a);
            f2 = f(x2);
        }
    }
    if f1 < f2 { (x1, f1) } else { (x2, f2) }
}

/// Approaching contacts in order, up to and including the first unambiguous one.
fn brute_force(c: &Case) -> Vec<Event> {
    let (h0, dh0) = c.gap(0.0);
    if h0 <= 0.0 && dh0 < 0.0 {
        return vec![Event { t: 0.0, ambiguous: false, overlapped: false }];
    }
    let dt = c.horizon / GRID as Real;
    let time = |i: usize| if i == GRID { c.horizon } else { i as Real * dt };
    let hs: Vec<Real> = (0..=GRID).map(|i| c.h(time(i))).collect();
    let mut events = Vec::new();
    // Initial overlap, receding: skip until the gap opens, unless it starts approaching first
    // (h' < 0 at a sample, or at a refined minimum of h' between samples).
    let mut i0 = 0;
    if h0 <= 0.0 {
        let dh = |t: Real| c.gap(t).1;
        while i0 <= GRID && hs[i0] <= 0.0 {
            let overlapped = |t, ambiguous| Event { t, ambiguous, overlapped: true };
            if dh(time(i0)) < 0.0 {
                let t = bisect(dh, time(i0 - 1), time(i0));
                events.push(overlapped(t, false));
                return events;
            }
            if i0 > 0 && i0 < GRID {
                let (a, m, b) = (dh(time(i0 - 1)), dh(time(i0)), dh(time(i0 + 1)));
                if m <= a && m <= b {
                    let (tm, dm) = golden_min(dh, time(i0 - 1), time(i0 + 1));
                    if dm < 0.0 {
                        let ambiguous = dm >= -1e-9;
                        events.push(overlapped(bisect(dh, time(i0 - 1), tm), ambiguous));
                        if !ambiguous {
                            return events;
                        }
                    }
                }
            }
            i0 += 1;
        }
        if i0 > GRID {
            return events;
        }
    }
    let mut i = i0;
    while i < GRID {
        if hs[i] > 0.0 && hs[i + 1] <= 0.0 {
            let t = bisect(|t| c.h(t), time(i), time(i + 1));
            // Depth of the dip that follows: shallow ones are ambiguous.
            let mut k = i + 1;
            while k < GRID && hs[k + 1] < hs[k] {
                k += 1;
            }
            let (_, depth) = golden_min(|t| c.h(t), time(i), time((k + 1).min(GRID)));
            let ambiguous = depth >= -AMBIGUOUS;
            events.push(Event { t, ambiguous, overlapped: false });
            if !ambiguous {
                return events;
            }
        } else if hs[i] > 0.0 && i > 0 && hs[i] <= hs[i - 1] && hs[i] <= hs[i + 1] {
            let (tm, hm) = golden_min(|t| c.h(t), time(i - 1), time(i + 1));
            if hm <= AMBIGUOUS {
                let ambiguous = hm >= -AMBIGUOUS;
                let t = if hm <= 0.0 { bisect(|t| c.h(t), time(i - 1), tm) } else { tm };
                events.push(Event { t, ambiguous, overlapped: false });
                if !ambiguous {
                    return events;
                }
            }
        }
        i += 1;
    }
    events
}

/// Time tolerance of a root: absolute plus the round-off of h (terms' ulps and the phase's
/// rounding times A) over the approach speed.
fn tolerance(c: &Case, t: Real) -> Real {
    let s = &c.surface;
    let terms = c.disk.z.abs() + s.level.abs() + s.amplitude + (c.disk.vz * t).abs() + 0.5 * c.disk.g * t * t;
    let noise = 8.0 * Real::EPSILON * terms + s.amplitude * Real::EPSILON * (s.omega * t + s.phase);
    1e-12 + noise / c.gap(t).1.abs().max(1e-30)
}

fn check(c: &Case) -> Result<(), TestCaseError> {
    let predicted = c.predict();
    let (_, capped) = c.iterations();
    prop_assert!(!capped, "iteration cap hit: {c:?}");
    if let Some(p) = predicted {
        prop_assert!((0.0..=c.horizon).contains(&p), "{p} outside: {c:?}");
        let (h, dh) = c.gap(p);
        if p > 0.0 {
            // Overlaps only by round-off, or (starting overlapped and receding) no deeper.
            let h0 = c.h(0.0);
            prop_assert!(h > -1e-15 || h >= h0 - 1e-15, "overlap {h} at {p}: {c:?}");
            prop_assert!(h < 1e-12, "not a contact: h {h} at {p}: {c:?}");
        }
        prop_assert!(dh < 1e-9, "receding root dh {dh} at {p}: {c:?}");
    }
    let events = brute_force(c);
    for e in &events {
        if let Some(p) = predicted {
            let matches = match (e.ambiguous, e.overlapped) {
                (true, false) => (p - e.t).abs() <= 1e-6 && c.h(p).abs() <= 2.0 * AMBIGUOUS,
                (true, true) => (p - e.t).abs() <= 1e-6 && c.gap(p).1.abs() <= 1e-9,
                (false, false) => (p - e.t).abs() <= tolerance(c, e.t),
                (false, true) => (p - e.t).abs() <= 1e-9,
            };
            if matches {
                return Ok(());
            }
        }
        if !e.ambiguous {
            if predicted.is_none() && c.horizon - e.t <= tolerance(c, e.t) {
                return Ok(()); // root at the horizon by round-off
            }
            return Err(TestCaseError::fail(format!("predicted {predicted:?}, brute force {events:?}: {c:?}")));
        }
    }
    prop_assert!(predicted.is_none(), "predicted {predicted:?}, brute force {events:?}: {c:?}");
    Ok(())
}

fn gamma() -> impl Strategy<Value = Real> {
    prop_oneof![Just(0.0), 0.0..1.0, 0.0..20.0]
}

fn log_uniform(lo: Real, hi: Real) -> impl Strategy<Value = Real> {
    (lo.ln()..hi.ln()).prop_map(Real::exp)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn random_states_match_brute_force(
        above in any::<bool>(),
        gamma in gamma(),
        phase in 0.0..2.0 * PI,
        h0 in prop_oneof![Just(0.0), 0.0..20.0 * D],
        vz in -1.0..1.0,
        horizon in 0.0..0.1,
    ) {
        let mut c = case_now(above, gamma, phase, h0, 0.0, horizon);
        c.disk.vz = vz;
        check(&c)?;
    }

    #[test]
    fn nearly_resting_disks(
        above in any::<bool>(),
        gamma in prop_oneof![0.0..0.95, 1.05..20.0],
        phase in 0.0..2.0 * PI,
        h0 in log_uniform(1e-15, 1e-9),
        v_rel in -1e-9..1e-9,
    ) {
        check(&case_now(above, gamma, phase, h0, v_rel, 0.1))?;
    }

    #[test]
    fn grazing_contacts(
        above in any::<bool>(),
        gamma in 1.2..20.0_f64,
        u in prop_oneof![0.005..0.995_f64, 1e-7..1e-3, 0.999..1.0 - 1e-7],
        tm in 1e-4..0.05_f64,
        depth in prop_oneof![Just(1e-12), Just(-1e-12), -1e-11..1e-11, -1e-13..1e-13],
    ) {
        // A phase at tm making the gap's curvature there positive (a local minimum):
        // sin θ > 1/Γ from above, sin θ < 1/Γ from below.
        let a = (1.0 / gamma).asin();
        let theta_m: Real = if above { a + u * (PI - 2.0 * a) } else { PI - a + u * (PI + 2.0 * a) };
        let phase = (theta_m - OMEGA * tm).rem_euclid(2.0 * PI);
        let c = case_grazing(above, gamma, phase, tm, depth, 0.1);
        check(&c)?;
    }

    #[test]
    fn just_after_a_bounce(
        above in any::<bool>(),
        gamma in gamma(),
        phase in 0.0..2.0 * PI,
        h0 in prop_oneof![Just(0.0), Just(-1e-18), Just(-1e-16)],
        v_rel in log_uniform(1e-4, 1.0),
    ) {
        let c = case_now(above, gamma, phase, h0, v_rel, 0.1);
        check(&c)?;
        if let Some(t) = c.predict() {
            prop_assert!(t > 1e-9, "bounce re-detected at {t}: {c:?}");
        }
    }

    #[test]
    fn fixed_floor_closed_form(h0 in 0.0..20.0 * D, vz in -1.0..1.0) {
        let c = case_now(true, 0.0, 0.0, h0, vz, 1.0);
        let want = (vz + (vz * vz + 2.0 * G * h0).sqrt()) / G;
        let got = c.predict().unwrap();
        prop_assert!((got - want).abs() <= 1e-15 + 1e-13 * want, "{got} vs {want}");
    }
}

#[test]
fn specific_grazes() {
    // Gap minimum ±1e-12 m at 3 ms on a Γ = 5 plate.
    for &(above, depth) in &[(true, 1e-12), (true, -1e-12), (false, 1e-12), (false, -1e-12)] {
        let theta_m: Real = if above { 1.4 } else { -1.4 };
        let tm = 3e-3;
        let phase = (theta_m - OMEGA * tm).rem_euclid(2.0 * PI);
        let c = case_grazing(above, 5.0, phase, tm, depth, 0.01);
        let got = c.predict();
        if depth > 0.0 {
            assert!(got.is_none_or(|t| t > tm + 1e-4), "{got:?}: {c:?}");
        } else {
            let t = got.unwrap();
            assert!((t - tm).abs() < 1e-6 && t < tm, "{t}: {c:?}");
        }
        check(&c).unwrap();
    }
}

#[test]
fn co_moving_at_rest_below_one_g_contacts_now() {
    for &phase in &[0.0, 1.0, 2.5, 4.0, 5.5] {
        for &gamma in &[0.0, 0.3, 0.9] {
            let c = case_now(true, gamma, phase, 0.0, 0.0, 0.1);
            let t = c.predict().expect("contact");
            assert!(t < 1e-9, "{t}: {c:?}");
            let c = case_now(true, gamma, phase, 1e-15, 0.0, 0.1);
            let t = c.predict().expect("contact");
            assert!(t < 1e-6, "{t}: {c:?}");
            check(&c).unwrap();
        }
    }
}

#[test]
fn overlap_rules() {
    let c = case_now(true, 3.0, 1.0, -1e-15, -1e-6, 0.1);
    assert_eq!(c.predict(), Some(0.0));
    let c = case_now(false, 3.0, 1.0, -1e-15, -1e-6, 0.1);
    assert_eq!(c.predict(), Some(0.0));
    let c = case_now(true, 0.0, 0.0, 0.0, 0.5, 1.0);
    let t = c.predict().unwrap();
    assert!((t - 1.0 / G).abs() < 1e-14, "{t}");
}

/// Iteration counts over many random states (run with --nocapture to see them).
#[test]
fn iteration_counts() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let flights = (any::<bool>(), 0.0..20.0, 0.0..2.0 * PI, 0.0..20.0 * D, -1.0..1.0);
    let rests = (any::<bool>(), 0.0..20.0, 0.0..2.0 * PI, log_uniform(1e-15, 1e-9), -1e-9..1e-9);
    let report = |name: &str, cases: Vec<Case>| {
        let (mut total, mut max, mut hits) = (0u64, 0u32, 0usize);
        for c in &cases {
            let (n, capped) = c.iterations();
            assert!(!capped, "{c:?}");
            total += n as u64;
            max = max.max(n);
            hits += c.predict().is_some() as usize;
        }
        let mean = total as Real / cases.len() as Real;
        // The cost of a call is measured in `benches/engine.rs` (`predict`), not here.
        println!("{name}: mean {mean:.2} max {max} iterations, {hits}/{} contacts", cases.len());
        mean
    };
    let mut flight_cases = Vec::new();
    let mut rest_cases = Vec::new();
    for _ in 0..20_000 {
        let (above, gamma, phase, h0, vz) = flights.new_tree(&mut runner).unwrap().current();
        let mut c = case_now(above, gamma, phase, h0, 0.0, 0.1);
        c.disk.vz = vz;
        flight_cases.push(c);
        let (above, gamma, phase, h0, v) = rests.new_tree(&mut runner).unwrap().current();
        rest_cases.push(case_now(above, gamma, phase, h0, v, 0.1));
    }
    let mut graze_cases = Vec::new();
    for k in 0..2000 {
        let above = k % 2 == 0;
        let gamma = 1.5 + (k % 37) as Real * 0.5;
        let depth = [1e-12, -1e-12, 1e-10, 1e-14][k % 4];
        let theta_m: Real = if above { 1.2 + 0.001 * k as Real % 0.7 } else { -1.0 };
        let tm = 1e-3 + 1e-5 * k as Real;
        let phase = (theta_m - OMEGA * tm).rem_euclid(2.0 * PI);
        graze_cases.push(case_grazing(above, gamma, phase, tm, depth, 0.1));
    }
    let long: Vec<Case> = flight_cases.iter().map(|c| Case { horizon: 1.0, ..*c }).collect();
    let flight = report("random flights (horizon 0.1 s)", flight_cases);
    let flight_long = report("random flights (horizon 1 s)", long);
    let rest = report("nearly resting", rest_cases);
    let graze = report("grazing (min gap ~1e-14..1e-10 m)", graze_cases);
    assert!(flight < 40.0 && flight_long < 60.0 && rest < 40.0 && graze < 200.0);
}
