//! Statistics against known answers: synthetic frames whose wavelength, temperature, flow and
//! cells are known by construction (MODEL.md, "Statistics"), fed through the `Observer` interface.

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use std::f64::consts::{PI, TAU};
use vibrobed::math::Vec2;
use vibrobed::observer::{Frame, Observer};
use vibrobed::output::tables::{
    CORRELATION_HEADER, FIELDS_HEADER, ONSET_HEADER, SHOCKS_HEADER, SNAPSHOT_HEADER, write_tables,
};
use vibrobed::plan::RunPlan;
use vibrobed::scene::load::load_scene_str;
use vibrobed::scene::model::TemperatureEstimate;
use vibrobed::stats::grid::CellSize;
use vibrobed::stats::sound::SoundModel;
use vibrobed::stats::{Statistics, StatsConfig};

/// Disk diameter (m).
const D: f64 = 3e-4;
/// The paper's drive: f = 20 Hz, 50 frames per 2 cycles, so frames 2 ms apart.
const F: f64 = 20.0;
const SPACING: f64 = 2.0 / F / 50.0;

fn config(width_d: f64, height_d: f64) -> StatsConfig {
    StatsConfig {
        diameter_m: D,
        width_d,
        height_d,
        frames_per_period: 50,
        period_cycles: 2,
        frame_spacing_s: SPACING,
        restitution: 0.75,
        close_packing_fraction: 0.82,
        correlation_bin_d: 1.0,
        temperature: TemperatureEstimate::Pooled,
        onset_threshold_d: 1.0,
        cell: CellSize::PAPER,
        mach_min_count: 0.0,
        correlation_above_d: None,
    }
}

/// Feeds one frame; spins are irrelevant to the statistics.
fn feed(stats: &mut Statistics, time: f64, plate: (f64, f64), positions: &[Vec2], velocities: &[Vec2]) {
    let spins = vec![0.0; positions.len()];
    stats.frame(&Frame { time, plate_height: plate.0, plate_velocity: plate.1, positions, velocities, spins: &spins });
}

/// A standard normal deviate (Box–Muller).
fn normal(rng: &mut Pcg64) -> f64 {
    let u = 1.0 - rng.random::<f64>();
    (-2.0 * u.ln()).sqrt() * (TAU * rng.random::<f64>()).cos()
}

/// `n` disk centres (m, lab frame) filling a layer on a plate at `plate` (m) whose top follows
/// depth(x) = depth + amplitude · cos(2π x / λ + phase) (all in d): x uniform with density ∝
/// depth(x), z uniform from r to the top.
fn wavy_layer(rng: &mut Pcg64, n: usize, width_d: f64, wave: (f64, f64, f64, f64), plate: f64) -> Vec<Vec2> {
    let (lambda, depth, amplitude, phase) = wave;
    let top = |x: f64| depth + amplitude * (TAU * x / lambda + phase).cos();
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let x = 0.5 + rng.random::<f64>() * (width_d - 1.0);
        if rng.random::<f64>() * (depth + amplitude.abs()) < top(x) {
            let z = 0.5 + rng.random::<f64>() * (top(x) - 0.5).max(0.0);
            out.push(Vec2::new(x * D, z * D + plate));
        }
    }
    out
}

/// Statistics of 400 frames of a surface wave of wavelength λ (d) in a walled box W d wide, on a
/// plate moving as the paper's. A standing wave (`flips`) has an amplitude ∝ cos(π f t): every
/// other cycle its peaks sit λ/2 further on, and at some phases the layer is flat.
fn surface_wave(lambda: f64, width_d: f64, phase: f64, flips: bool, seed: u64) -> Statistics {
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut stats = Statistics::new(config(width_d, 60.0));
    let (amplitude, omega) = (4.0 * 9.81 / (TAU * F).powi(2), TAU * F);
    let start = 20.0 / F;
    for j in 0..400 {
        let t = start + j as f64 * SPACING;
        let plate = (amplitude * (omega * t).sin(), amplitude * omega * (omega * t).cos());
        let sign = if flips { (PI * F * t).cos() } else { 1.0 };
        let positions = wavy_layer(&mut rng, 2500, width_d, (lambda, 6.0, 3.0 * sign, phase), plate.0);
        let velocities = vec![Vec2::zeros(); positions.len()];
        feed(&mut stats, t, plate, &positions, &velocities);
    }
    stats
}

#[test]
fn wavelength_of_a_surface_wave_from_correlation_and_spectrum() {
    // λ = 46 d (the paper's), 33 d and 62 d do not divide W = 200 d; 40 d does. The static waves
    // are the cases where eq. 11's mean-density part would lean the C_xx peak by 2 d and 5 d.
    let cases = [(46.0, 0.0, true), (46.0, 1.1, true), (46.0, 2.3, true), (40.0, 0.7, true), (33.0, 2.0, true)]
        .into_iter()
        .chain([(46.0, PI / 2.0, false), (62.0, 2.36, false)]);
    for (k, (lambda, phase, flips)) in cases.enumerate() {
        let stats = surface_wave(lambda, 200.0, phase, flips, 7 + k as u64);
        let from_cxx = stats.wavelength_d().expect("a peak of C_xx");
        let from_fft = stats.wavelength_fft_d().expect("a spectral peak");
        let case = format!("λ = {lambda}, φ = {phase}, flips: {flips}");
        assert!((from_cxx - lambda).abs() < 1.0, "{case}: C_xx gives {from_cxx}");
        assert!((from_fft - lambda).abs() < 1.0, "{case}: the spectrum gives {from_fft}");
    }
}

#[test]
fn correlation_of_uniform_disks_is_flat_and_has_no_spectral_peak() {
    // Independent positions uniform over the width: C_xx = 1 and C_xx_fluct = 0 at every L up to
    // noise (about 1.5e-3 over 200 frames of 2500 disks), and a flat layer has no surface wave.
    let mut rng = Pcg64::seed_from_u64(3);
    let mut stats = Statistics::new(config(200.0, 60.0));
    for j in 0..200 {
        let positions: Vec<Vec2> = (0..2500)
            .map(|_| Vec2::new(rng.random::<f64>() * 200.0 * D, (0.5 + 5.0 * rng.random::<f64>()) * D))
            .collect();
        feed(&mut stats, j as f64 * SPACING, (0.0, 0.0), &positions, &vec![Vec2::zeros(); 2500]);
    }
    let c = stats.correlation();
    assert_eq!(c.frames, 200);
    for j in 1..=100 {
        assert!((c.c_xx[j] - 1.0).abs() < 4e-3, "C_xx({}) = {}", c.lag_d[j], c.c_xx[j]);
        assert!(c.c_xx_fluct[j].abs() < 4e-3, "C_xx_fluct({}) = {}", c.lag_d[j], c.c_xx_fluct[j]);
    }
    assert_eq!(stats.wavelength_fft_d(), None);
}

/// Statistics of `frames` frames at phase 0 with `per_frame` disks in the cell (column 3, layer
/// 2), velocities Gaussian about `flow` with the variances `t` = (T_x, T_z) (m²/s²) per component.
fn maxwellian_cell(frames: usize, per_frame: usize, t: Vec2, flow: Vec2, estimate: TemperatureEstimate) -> Statistics {
    let mut rng = Pcg64::seed_from_u64(11);
    let mut stats = Statistics::new(StatsConfig { temperature: estimate, ..config(20.0, 10.0) });
    let plate = 0.7 * D;
    for j in 0..frames {
        let positions: Vec<Vec2> = (0..per_frame)
            .map(|_| Vec2::new((6.0 + 2.0 * rng.random::<f64>()) * D, plate + (2.0 + rng.random::<f64>()) * D))
            .collect();
        let velocities: Vec<Vec2> = (0..per_frame)
            .map(|_| flow + t.map(f64::sqrt).component_mul(&Vec2::new(normal(&mut rng), normal(&mut rng))))
            .collect();
        feed(&mut stats, (50 * j) as f64 * SPACING, (plate, 0.0), &positions, &velocities);
    }
    stats
}

#[test]
fn pooled_temperatures_of_an_anisotropic_maxwellian() {
    // T_x = 4e-3, T_z = 1e-3 m²/s²: eq. 7's T is their mean, 2.5e-3.
    let (axes, flow) = (Vec2::new(4e-3, 1e-3), Vec2::new(0.12, -0.31));
    let t = 0.5 * (axes.x + axes.y);
    for estimate in [TemperatureEstimate::Pooled, TemperatureEstimate::PerFrame] {
        let fields = maxwellian_cell(500, 400, axes, flow, estimate).fields();
        let cell = fields.get(0, 3, 2).unwrap();
        assert_eq!(cell.count, 400.0);
        let measured = cell.temperature_m2_s2.unwrap();
        assert!((measured / t - 1.0).abs() < 0.01, "{estimate:?}: T = {measured}, expected {t}");
        let measured_axes = cell.axis_temperature_m2_s2.unwrap();
        for (m, e) in [(measured_axes.x, axes.x), (measured_axes.y, axes.y)] {
            assert!((m / e - 1.0).abs() < 0.01, "{estimate:?}: (T_x, T_z) = {measured_axes}, expected {axes}");
        }
        assert_eq!(measured, 0.5 * (measured_axes.x + measured_axes.y), "T is the mean of T_x and T_z");
        assert_eq!(fields.get(0, 3, 1).unwrap().axis_temperature_m2_s2, None);
        let v = cell.velocity_m_s.unwrap();
        assert!((v - flow).norm() < 1e-3, "v_b = {v}");
        assert_eq!(fields.get(0, 3, 1).unwrap().temperature_m2_s2, None);
        assert_eq!(fields.get(1, 3, 2).unwrap().count, 0.0);
    }
}

#[test]
fn a_lone_disk_per_frame_has_temperature_only_when_pooled() {
    // Eq. 7 per frame gives 0 for one disk; pooling over frames recovers the spread.
    let t = 1e-3;
    let pooled = maxwellian_cell(20_000, 1, Vec2::new(t, t), Vec2::zeros(), TemperatureEstimate::Pooled).fields();
    let measured = pooled.get(0, 3, 2).unwrap().temperature_m2_s2.unwrap();
    assert!((measured / t - 1.0).abs() < 0.03, "pooled T = {measured}");
    let per_frame = maxwellian_cell(20_000, 1, Vec2::new(t, t), Vec2::zeros(), TemperatureEstimate::PerFrame).fields();
    assert_eq!(per_frame.get(0, 3, 2).unwrap().temperature_m2_s2, Some(0.0));
}

#[test]
fn uniform_flow_has_zero_temperature() {
    let flow = Vec2::new(0.3127, -0.7091);
    let mut rng = Pcg64::seed_from_u64(5);
    let mut stats = Statistics::new(config(40.0, 20.0));
    for j in 0..300 {
        let positions = wavy_layer(&mut rng, 500, 40.0, (20.0, 8.0, 2.0, 0.0), 0.0);
        feed(&mut stats, j as f64 * SPACING, (0.0, 0.1), &positions, &vec![flow; 500]);
    }
    let fields = stats.fields();
    let mut occupied = 0;
    for c in fields.cells.iter().filter(|c| c.count > 0.0) {
        occupied += 1;
        assert!(c.temperature_m2_s2.unwrap() <= 1e-15 * flow.norm_squared(), "{c:?}");
        assert!((c.velocity_m_s.unwrap() - flow).norm() <= 1e-15, "{c:?}");
        assert_eq!(c.sound_speed_m_s, Some(0.0));
        assert_eq!(c.mach, None, "Ma is unknown where c = 0, never NaN or ∞");
    }
    assert!(occupied > 1000, "{occupied} cells");
}

#[test]
fn sound_speed_against_a_finite_difference_derivative() {
    // Eq. 10 with dχ/dν from a central difference of χ (step 1e-6: error ~1e-12 relative).
    let (e, nu_m, t) = (0.75, 0.82, 3e-3);
    let law = SoundModel::new(e, nu_m);
    let chi = |nu: f64| 1.0 + 2.0 * (1.0 + e) * nu / (1.0 - (nu / nu_m).powf(4.0 * nu_m / 3.0));
    for nu in [0.01, 0.1, 0.3, 0.5, 0.7, 0.8, 0.815] {
        let h = 1e-6;
        let derivative = (chi(nu + h) - chi(nu - h)) / (2.0 * h);
        assert!((law.chi(nu) / chi(nu) - 1.0).abs() < 1e-14);
        assert!((law.dchi_dnu(nu) / derivative - 1.0).abs() < 1e-6, "ν = {nu}");
        let c = (t * chi(nu) * (1.0 + chi(nu) + nu / chi(nu) * derivative)).sqrt();
        let sound = law.sound(t, nu);
        assert!(!sound.jammed);
        assert!((sound.speed_m_s / c - 1.0).abs() < 1e-6, "ν = {nu}: {} vs {c}", sound.speed_m_s);
    }
}

#[test]
fn jammed_cells_are_flagged_with_a_finite_sound_speed() {
    let law = SoundModel::new(0.75, 0.82);
    let below = law.sound(1e-3, 0.8199).speed_m_s;
    for nu in [0.82, 0.85, 0.9069, 1.5] {
        let s = law.sound(1e-3, nu);
        assert!(s.jammed, "ν = {nu}");
        assert!(s.speed_m_s.is_finite() && s.speed_m_s > 0.0 && s.speed_m_s < below, "ν = {nu}: {}", s.speed_m_s);
    }
    // Through the fields: three disks per frame in one 2d × d cell, ν = 3 π/4 / 2 = 1.18.
    let mut stats = Statistics::new(config(10.0, 5.0));
    for j in 0..10 {
        let positions = [0.5, 1.0, 1.5].map(|x| Vec2::new(x * D, 0.5 * D));
        let velocities = [-0.01, 0.0, 0.01 * (j % 3) as f64].map(|vx| Vec2::new(vx, 0.02));
        feed(&mut stats, 0.0, (0.0, 0.0), &positions, &velocities);
    }
    let cell = *stats.fields().get(0, 0, 0).unwrap();
    assert!((cell.area_fraction - 3.0 * PI / 8.0).abs() < 1e-12);
    assert!(cell.jammed);
    let (c, ma) = (cell.sound_speed_m_s.unwrap(), cell.mach.unwrap());
    assert!(c.is_finite() && c > 0.0 && ma.is_finite(), "c = {c}, Ma = {ma}");
}

#[test]
fn mach_number_uses_the_plate_velocity_of_the_phase() {
    // Two disks per frame in cell (1, 4) at phase 7 with velocities (±a, w): v_b = (0, w),
    // T = a²/2, ν = 2 (π/4) / 2; the plate moves at v_p at that phase.
    let (a, w, v_p) = (0.02, -0.15, 0.21);
    let mut stats = Statistics::new(config(10.0, 10.0));
    for j in 0..4 {
        let t = (7 + 50 * j) as f64 * SPACING;
        let plate = 1.3 * D;
        let positions = [Vec2::new(2.5 * D, plate + 4.5 * D), Vec2::new(3.5 * D, plate + 4.2 * D)];
        feed(&mut stats, t, (plate, v_p), &positions, &[Vec2::new(a, w), Vec2::new(-a, w)]);
    }
    let cell = *stats.fields().get(7, 1, 4).unwrap();
    let nu = PI / 4.0;
    let c = SoundModel::new(0.75, 0.82).sound(a * a / 2.0, nu).speed_m_s;
    assert!((cell.area_fraction - nu).abs() < 1e-12);
    assert!((cell.temperature_m2_s2.unwrap() / (a * a / 2.0) - 1.0).abs() < 1e-12);
    // All of it horizontal: T_x = a², T_z = 0 (both disks move down at w).
    let axes = cell.axis_temperature_m2_s2.unwrap();
    assert!((axes.x / (a * a) - 1.0).abs() < 1e-12 && axes.y == 0.0, "(T_x, T_z) = {axes}");
    assert!((cell.mach.unwrap() - (w - v_p).abs() / c).abs() < 1e-12 * cell.mach.unwrap());
    assert!((cell.phase_pi - 7.0 * 0.08).abs() < 1e-12);
}

#[test]
fn a_cell_below_the_least_count_has_no_mach_number() {
    // Cell (1, 4) holds two disks in every frame of phase 7, cell (3, 4) one disk in one frame of
    // four (count 0.25). With `mach_min_count` 0.5 only the first keeps its Ma, unchanged.
    let fields = |min: f64| {
        let mut stats = Statistics::new(StatsConfig { mach_min_count: min, ..config(10.0, 10.0) });
        for j in 0..4 {
            let t = (7 + 50 * j) as f64 * SPACING;
            let mut positions = vec![Vec2::new(2.5 * D, 4.5 * D), Vec2::new(3.5 * D, 4.2 * D)];
            let mut velocities = vec![Vec2::new(0.02, -0.1), Vec2::new(-0.02, -0.1)];
            if j == 0 {
                positions.push(Vec2::new(6.5 * D, 4.5 * D));
                velocities.push(Vec2::new(0.0, 0.3));
            }
            feed(&mut stats, t, (0.0, 0.0), &positions, &velocities);
        }
        stats.fields()
    };
    let (all, dense) = (fields(0.0), fields(0.5));
    assert_eq!(all.get(7, 3, 4).unwrap().count, 0.25);
    assert!(all.get(7, 3, 4).unwrap().mach.is_none(), "a lone disk has T = 0 and no Ma");
    assert!(all.get(7, 1, 4).unwrap().mach.is_some());
    assert_eq!(dense.get(7, 1, 4).unwrap().mach, all.get(7, 1, 4).unwrap().mach);
    assert_eq!(fields(2.5).get(7, 1, 4).unwrap().mach, None);
    assert_eq!(fields(2.0).get(7, 1, 4).unwrap().mach, all.get(7, 1, 4).unwrap().mach);
}

#[test]
fn cells_of_another_size() {
    // 4 d × 0.5 d cells in a 10 d box: a disk at x = 5 d, 2.3 d above the plate is in column 1,
    // layer 4, area fraction (π/4) / 2; the last column is 2 d wide; the shock height is in d
    // (layer centres 0.25, 0.75, ... d).
    let cell = CellSize { width_d: 4.0, height_d: 0.5 };
    let mut stats = Statistics::new(StatsConfig { cell, ..config(10.0, 10.0) });
    let plate = 1.1 * D;
    let positions = [Vec2::new(5.0 * D, plate + 2.3 * D), Vec2::new(9.0 * D, plate + 0.3 * D)];
    feed(&mut stats, 0.0, (plate, 0.0), &positions, &[Vec2::zeros(); 2]);
    let fields = stats.fields();
    assert_eq!((fields.columns, fields.cell), (3, cell));
    let c = fields.get(0, 1, 4).unwrap();
    assert_eq!(c.count, 1.0);
    assert!((c.area_fraction - PI / 4.0 / 2.0).abs() < 1e-15);
    assert!((fields.get(0, 2, 0).unwrap().area_fraction - PI / 4.0).abs() < 1e-15);
    assert_eq!(fields.get(0, 1, 3).unwrap().count, 0.0);
    let rise = vibrobed::stats::shocks::first_rise(&[Some(0.5), Some(1.5)], cell).unwrap();
    assert!((rise.height_d - 0.5).abs() < 1e-15);
}

#[test]
fn the_correlation_above_the_bumps_sees_the_wave_not_the_gaps() {
    // Below z = 8.5 d: disks in 10 d gaps every 20 d (the bump period, about as many as on the
    // paper's bottom); above: a layer whose depth follows a standing wave of λ = 46 d. All disks
    // together peak at a multiple of the 20 d period; the disks above the bumps alone show the
    // wave.
    let mut rng = Pcg64::seed_from_u64(21);
    let width = 200.0;
    let mut stats = Statistics::new(StatsConfig { correlation_above_d: Some(8.5), ..config(width, 60.0) });
    for j in 0..200 {
        let t = j as f64 * SPACING;
        let sign = (PI * F * t).cos();
        let mut positions: Vec<Vec2> = (0..800)
            .map(|_| {
                let x = 20.0 * rng.random_range(0..10) as f64 + 10.0 + 10.0 * rng.random::<f64>();
                Vec2::new(x * D, (0.5 + 7.5 * rng.random::<f64>()) * D)
            })
            .collect();
        positions.extend(wavy_layer(&mut rng, 1500, width, (46.0, 4.0, 3.0 * sign, 0.4), 8.5 * D));
        let velocities = vec![Vec2::zeros(); positions.len()];
        feed(&mut stats, t, (0.0, 0.0), &positions, &velocities);
    }
    let all = stats.wavelength_d().expect("a peak of C_xx of all disks");
    let above = stats.wavelength_above_d().expect("a peak of C_xx above the bumps");
    assert!((all / 20.0 - (all / 20.0).round()).abs() < 0.05, "all disks: {all}");
    assert!((above - 46.0).abs() < 1.0, "above the bumps: {above}");
    assert!(Statistics::new(config(width, 60.0)).correlation_above().is_none());
}

#[test]
fn the_grid_follows_the_plate() {
    // The same disks lifted with the plate by 3.37 d land in the same layers; lifted without the
    // plate they do not.
    let mut rng = Pcg64::seed_from_u64(9);
    let positions = wavy_layer(&mut rng, 400, 40.0, (20.0, 8.0, 3.0, 0.0), 0.0);
    let lift = 3.37 * D;
    let lifted: Vec<Vec2> = positions.iter().map(|p| p + Vec2::new(0.0, lift)).collect();
    let velocities = vec![Vec2::zeros(); 400];
    let counts = |positions: &[Vec2], plate: f64| {
        let mut stats = Statistics::new(config(40.0, 30.0));
        feed(&mut stats, 0.0, (plate, 0.0), positions, &velocities);
        let fields = stats.fields();
        (0..20)
            .flat_map(|i| (0..20).map(move |k| (i, k)))
            .map(|(i, k)| fields.get(0, i, k).map_or(0.0, |c| c.count))
            .collect::<Vec<_>>()
    };
    let at_rest = counts(&positions, 0.0);
    assert_eq!(counts(&lifted, lift), at_rest);
    assert_ne!(counts(&lifted, 0.0), at_rest);
    assert_eq!(at_rest.iter().sum::<f64>(), 400.0);
}

#[test]
fn frames_are_binned_by_phase() {
    // Over three sampling periods, the frame at phase k holds one disk in column k; frame times
    // carry round-off. Phase k is 0.08 k π (f_s = f/2, N_p = 50).
    let mut stats = Statistics::new(config(100.0, 10.0));
    let start = 20.0 / F;
    for j in 0..150usize {
        let t = (start + j as f64 * SPACING) * (1.0 + 1e-9 * if j % 2 == 0 { 1.0 } else { -1.0 });
        let k = j % 50;
        feed(&mut stats, t, (0.0, 0.0), &[Vec2::new((2 * k + 1) as f64 * D, 0.5 * D)], &[Vec2::zeros()]);
    }
    assert_eq!(stats.frames(), 150);
    let fields = stats.fields();
    for k in 0..50 {
        for i in 0..50 {
            let cell = fields.get(k, i, 0).unwrap();
            assert_eq!(cell.count, if i == k { 1.0 } else { 0.0 }, "phase {k}, column {i}");
            assert!((cell.phase_pi - 0.08 * k as f64).abs() < 1e-12);
        }
    }
}

#[test]
fn scene_options_reach_the_statistics() {
    let text = std::fs::read_to_string("scenarios/huang-fig1.ron").unwrap();
    let scene = load_scene_str("huang-fig1.ron", &text, &[]).unwrap();
    let config = RunPlan::of(&scene).statistics;
    assert_eq!(config.correlation_bin_d, 1.0);
    assert_eq!(config.close_packing_fraction, 0.82);
    assert_eq!(config.temperature, TemperatureEstimate::Pooled);
    assert_eq!(config.restitution, 0.75);
    assert_eq!(config.onset_threshold_d, 2.5);
    assert!((config.frame_spacing_s - 0.002).abs() < 1e-15);
    let set = [
        "restitution=Constant(0.9)",
        "statistics.correlation_bin_d=0.5",
        "statistics.close_packing_fraction=0.8",
        "statistics.temperature=PerFrame",
    ]
    .map(String::from);
    let scene = load_scene_str("huang-fig1.ron", &text, &set).unwrap();
    let config = RunPlan::of(&scene).statistics;
    assert_eq!(
        (config.restitution, config.correlation_bin_d, config.close_packing_fraction, config.temperature),
        (0.9, 0.5, 0.8, TemperatureEstimate::PerFrame)
    );
    let bad = load_scene_str("huang-fig1.ron", &text, &["statistics.correlation_bin_d=-1".into()]);
    assert!(bad.unwrap_err().to_string().contains("statistics.correlation_bin_d"));
    let scene = load_scene_str("huang-fig1.ron", &text, &["statistics.onset_threshold_d=4".into()]).unwrap();
    assert_eq!(RunPlan::of(&scene).statistics.onset_threshold_d, 4.0);
    let bad = load_scene_str("huang-fig1.ron", &text, &["statistics.onset_threshold_d=0".into()]);
    assert!(bad.unwrap_err().to_string().contains("statistics.onset_threshold_d"));
}

#[test]
fn files_have_one_row_per_cell_and_bin() {
    let mut stats = Statistics::new(config(10.0, 10.0));
    let positions = [Vec2::new(0.5 * D, 0.5 * D), Vec2::new(3.0 * D, 2.5 * D)];
    let velocities = [Vec2::new(0.1, 0.2), Vec2::new(-0.1, 0.0)];
    feed(&mut stats, 3.0 * SPACING, (0.0, 0.0), &positions, &velocities);
    let dir = std::env::temp_dir().join(format!("vibrobed-stats-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    write_tables(&dir, &stats).unwrap();
    let fields = std::fs::read_to_string(dir.join("fields.csv")).unwrap();
    let correlation = std::fs::read_to_string(dir.join("correlation.csv")).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();

    let lines: Vec<&str> = fields.lines().collect();
    assert_eq!(lines[0], FIELDS_HEADER);
    // 50 phases × 5 columns × 3 layers (the highest occupied layer is 2).
    assert_eq!(lines.len(), 1 + 50 * 5 * 3);
    // Phase 3, column 1, layer 2 holds the second disk: one disk alone has T = 0, so c = 0 and no Ma.
    let row = (3 * 5 + 1) * 3 + 2;
    assert_eq!(lines[1 + row], format!("3,0.24,1,2,1,{},-0.1,0,0,0,,0,0,0", PI / 8.0));
    assert_eq!(lines[1], "0,0,0,0,0,0,,,,,,0,,");
    let lines: Vec<&str> = correlation.lines().collect();
    assert_eq!(lines[0], CORRELATION_HEADER);
    assert_eq!(lines.len(), 1 + 10);
    assert!(lines[1].starts_with("0,"));
}

#[test]
fn a_shock_where_a_falling_cold_layer_meets_a_hot_layer_at_rest() {
    // Layers 0–5: disks at rest on average with T = 0.01 m²/s² (Ma ≈ 0); layers 6–9: disks falling
    // at 1 m/s onto the plate (at rest) with T = 1e-6 m²/s² (c ≈ 2e-3 m/s, Ma ≫ 1). The column
    // averaged Ma crosses 1 between the centres of layers 5 and 6.
    let mut rng = Pcg64::seed_from_u64(21);
    let mut stats = Statistics::new(config(20.0, 20.0));
    for j in 0..80 {
        let mut positions = Vec::new();
        let mut velocities = Vec::new();
        // One disk per cell and frame on average: ν = 0.39, well below ν_m.
        for _ in 0..100 {
            let (x, z) = (rng.random::<f64>() * 20.0, rng.random::<f64>() * 10.0);
            let (mean, t): (f64, f64) = if z < 6.0 { (0.0, 0.01) } else { (-1.0, 1e-6) };
            positions.push(Vec2::new(x * D, z * D));
            velocities.push(Vec2::new(0.0, mean) + t.sqrt() * Vec2::new(normal(&mut rng), normal(&mut rng)));
        }
        feed(&mut stats, (50 * j) as f64 * SPACING, (0.0, 0.0), &positions, &velocities);
    }
    let shocks = vibrobed::stats::shocks::shocks(&stats.fields());
    assert_eq!(shocks.len(), 50);
    let s = &shocks[0];
    let front = s.front.expect("a shock");
    assert_eq!(front.layer, 6);
    assert!(front.height_d > 5.5 && front.height_d < 5.6, "{}", front.height_d);
    assert!(s.max_mach.unwrap().0 > 100.0);
    assert_eq!(s.columns_with_shock, 10);
    // Phases without frames have no Mach number at all, hence no shock.
    assert_eq!((shocks[1].front, shocks[1].max_mach), (None, None));
}

#[test]
fn onset_is_the_period_from_which_the_surface_stays_modulated() {
    // A layer 6 d deep whose surface wave (λ = 20 d) grows period by period: amplitudes 0, 0, 1,
    // 6, 8, 8 d. The 0.9-quantile surface of a wave of amplitude a has σ ≈ 0.9 a/√2 over the
    // columns: 0.6 d, then 3.8 d > 2.5 d from the fourth period (cycle 6) on.
    let mut rng = Pcg64::seed_from_u64(5);
    let mut stats = Statistics::new(StatsConfig { onset_threshold_d: 2.5, ..config(100.0, 40.0) });
    for (period, amplitude) in [0.0, 0.0, 1.0, 6.0, 8.0, 8.0].into_iter().enumerate() {
        for k in [0, 12, 25, 37] {
            let positions = wavy_layer(&mut rng, 2000, 100.0, (20.0, 10.0, amplitude, 0.3), 0.0);
            let velocities = vec![Vec2::zeros(); positions.len()];
            feed(&mut stats, (50 * period + k) as f64 * SPACING, (0.0, 0.0), &positions, &velocities);
        }
    }
    let onset = stats.onset();
    let periods = onset.periods();
    assert_eq!(periods.len(), 6);
    assert!(periods.iter().all(|p| p.frames == 4));
    assert_eq!(periods.iter().map(|p| p.cycle).collect::<Vec<_>>(), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
    assert!(periods[1].modulation_d < 0.5, "{:?}", periods[1]);
    assert!((periods[2].modulation_d - 0.64).abs() < 0.3, "{:?}", periods[2]);
    assert!((periods[4].modulation_d - 5.1).abs() < 0.6, "{:?}", periods[4]);
    assert_eq!(onset.onset_cycle(), Some(6.0));
}

#[test]
fn the_snapshot_is_the_last_frame_at_1_84_pi() {
    // Phase 23 of 50 over two cycles is 1.84π; frames at phases 22–24 of three periods.
    let mut stats = Statistics::new(config(10.0, 10.0));
    assert!(stats.snapshot().is_none());
    for period in 0..3 {
        for k in 22..25 {
            let m = 50 * period + k;
            let positions = [Vec2::new(1.0 * D, (2.0 + m as f64) * D), Vec2::new(5.0 * D, 1.5 * D)];
            feed(&mut stats, m as f64 * SPACING, (0.5 * D, 0.1), &positions, &[Vec2::zeros(); 2]);
        }
    }
    let s = stats.snapshot().unwrap();
    assert_eq!((s.phase, s.phase_pi), (23, 1.84));
    assert!((s.time_s - 123.0 * SPACING).abs() < 1e-15);
    let dir = std::env::temp_dir().join(format!("vibrobed-stats-snapshot-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    write_tables(&dir, &stats).unwrap();
    let text = std::fs::read_to_string(dir.join("snapshot.csv")).unwrap();
    let shocks = std::fs::read_to_string(dir.join("shocks.csv")).unwrap();
    let onset = std::fs::read_to_string(dir.join("onset.csv")).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], SNAPSHOT_HEADER);
    assert_eq!(lines.len(), 3);
    // x from the left wall, z above the plate surface (at 0.5 d), in d.
    let first: Vec<f64> = lines[1].split(',').map(|v| v.parse().unwrap()).collect();
    assert_eq!(first[..2], [0.0, 1.0]);
    assert!((first[2] - (2.0 + 123.0 - 0.5)).abs() < 1e-9);
    assert_eq!(first[7..], [23.0, 1.84, 0.5, 0.1]);
    assert_eq!(shocks.lines().next(), Some(SHOCKS_HEADER));
    assert_eq!(shocks.lines().count(), 51);
    assert_eq!(onset.lines().next(), Some(ONSET_HEADER));
    assert_eq!(onset.lines().count(), 4);
}
