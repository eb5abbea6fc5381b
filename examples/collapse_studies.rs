//! Inelastic-collapse studies: three disks on a line, a vibrated column, a freely cooling gas.
//!
//! `cargo run --release --example collapse_studies` regenerates everything in
//! `validation/collapse/` (figures as PNG and SVG, CSV data and `tables.md`); the README there
//! says what each study shows. The scenes are `scenarios/collapse-*.ron`, loaded and varied
//! field by field. Runs are spread over two threads.

use anyhow::{Context, Result, anyhow};
use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;
use vibrobed::event::engine::Stop;
use vibrobed::event::observer::{CollisionEvent, CollisionKind, Frame, Observer, Silent};
use vibrobed::event::{Options, Report, simulate};
use vibrobed::scene::Scene;
use vibrobed::scene::load::load_scene_str;
use vibrobed::scene::model::{CollapseResponse, DiskStart, Drive, Placement, Restitution};

const THREE_DISKS: &str = include_str!("../scenarios/collapse-three-disks.ron");
const COLUMN: &str = include_str!("../scenarios/collapse-column.ron");
const COOLING_GAS: &str = include_str!("../scenarios/collapse-cooling-gas.ron");
/// DejaVu Sans (Bitstream Vera licence, see validation/collapse/DejaVuSans-LICENSE.txt).
const FONT_BYTES: &[u8] = include_bytes!("../validation/collapse/DejaVuSans.ttf");
const FONT: &str = "sans-serif";

/// The known three-particle threshold of McNamara & Young (1992).
fn e_c() -> f64 {
    7.0 - 4.0 * 3f64.sqrt()
}

fn main() -> Result<()> {
    plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES)
        .map_err(|_| anyhow!("the embedded font is not a valid TTF"))?;
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("validation/collapse");
    std::fs::create_dir_all(&out)?;
    let started = Instant::now();
    let mut tables =
        String::from("<!-- Written by `cargo run --release --example collapse_studies`; do not edit. -->\n\n");
    let t = Instant::now();
    three_disks(&out, &mut tables)?;
    eprintln!("(a) three disks: {:.1} s", t.elapsed().as_secs_f64());
    let t = Instant::now();
    column(&out, &mut tables)?;
    eprintln!("(b) column: {:.1} s", t.elapsed().as_secs_f64());
    let t = Instant::now();
    cooling_gas(&out, &mut tables)?;
    eprintln!("(c) cooling gas: {:.1} s", t.elapsed().as_secs_f64());
    let total = started.elapsed().as_secs_f64();
    writeln!(tables, "Total wall time of the example: {total:.0} s (2 threads).")?;
    std::fs::write(out.join("tables.md"), &tables)?;
    eprintln!("total: {total:.1} s; wrote {}", out.display());
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Running

fn load(origin: &str, text: &str) -> Result<Scene> {
    load_scene_str(origin, text, &[]).map_err(|e| anyhow!("{e}"))
}

/// Runs `f` on every item on two threads; results in item order.
fn parallel_map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<R>>> = Mutex::new((0..items.len()).map(|_| None).collect());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= items.len() {
                        break;
                    }
                    let r = f(&items[i]);
                    results.lock().unwrap()[i] = Some(r);
                }
            });
        }
    });
    results.into_inner().unwrap().into_iter().map(|r| r.expect("every item ran")).collect()
}

/// How a run ended, in one word, and the text of the engine.
fn outcome(stop: &Stop) -> &'static str {
    match stop {
        Stop::Completed => "completed",
        Stop::EventBudget(_) => "budget",
        Stop::Collapse(_) => "collapse",
        Stop::Pinned { .. } => "pinned",
        Stop::Stalled { .. } => "stalled",
        Stop::Crowded { .. } => "crowded",
        Stop::Escaped { .. } => "escaped",
    }
}

fn tc(contact_s: f64) -> CollapseResponse {
    CollapseResponse::Tc { contact_s }
}

fn response_name(r: CollapseResponse) -> String {
    match r {
        CollapseResponse::Stop => "TC off (Stop)".into(),
        CollapseResponse::Tc { contact_s } => format!("TC t_c = {contact_s:.0e} s"),
    }
}

// ---------------------------------------------------------------------------------------------
// (a) Three disks on a line

/// Counts disk–disk and wall collisions.
#[derive(Default)]
struct CollisionCounter {
    pairs: u64,
    walls: u64,
}

impl Observer for CollisionCounter {
    fn collision(&mut self, event: &CollisionEvent) {
        match event.kind {
            CollisionKind::Pair(..) => self.pairs += 1,
            _ => self.walls += 1,
        }
    }
}

struct ThreeDiskRun {
    pairs: u64,
    walls: u64,
    stop: Stop,
    /// The disks move apart in order (v_left ≤ v_mid ≤ v_right): no collision can follow.
    separated: bool,
    tc_collisions: u64,
    episodes: u64,
    /// At the end: the largest closing speed of neighbours (m/s, ≤ 0 when separated) and the
    /// smallest surface gap (d).
    closing: f64,
    gap_d: f64,
    receding: u64,
}

/// A collapse response of the three-disk study: TC off with a detection threshold, or TC.
#[derive(Clone, Copy)]
enum ThreeResponse {
    Stop(u32),
    Tc(f64),
}

fn run_three(base: &Scene, e: f64, response: ThreeResponse) -> ThreeDiskRun {
    let mut scene = base.clone();
    scene.restitution = Restitution::Constant(e);
    match response {
        ThreeResponse::Stop(max_rapid) => {
            scene.collapse.response = CollapseResponse::Stop;
            scene.collapse.max_rapid = max_rapid;
        }
        ThreeResponse::Tc(contact_s) => scene.collapse.response = tc(contact_s),
    }
    let mut counter = CollisionCounter::default();
    let report = simulate(&scene, &Options::default(), &mut counter);
    let mut disks: Vec<(f64, f64)> = report.final_state.iter().map(|(p, v, _)| (p.x, v.x)).collect();
    disks.sort_by(|a, b| a.0.total_cmp(&b.0));
    let separated = disks.windows(2).all(|w| w[0].1 <= w[1].1);
    let d = base.disks.diameter_m;
    let closing = disks.windows(2).map(|w| w[0].1 - w[1].1).fold(f64::NEG_INFINITY, f64::max);
    let gap_d = disks.windows(2).map(|w| (w[1].0 - w[0].0 - d) / d).fold(f64::INFINITY, f64::min);
    ThreeDiskRun {
        closing,
        gap_d,
        receding: report.counters.receding,
        pairs: counter.pairs,
        walls: counter.walls,
        stop: report.stop,
        separated,
        tc_collisions: report.collapse.tc_collisions,
        episodes: report.collapse.episodes,
    }
}

/// The same three disks as a one-dimensional event sequence in f64 (no engine).
struct Reference {
    /// Collisions until no pair approaches, None past the cap.
    count: Option<u64>,
    /// Time of the last collision, s.
    last: f64,
    /// Largest |v_i − v_{i+1}| at the end relative to the initial speed: ~1e-16 when the
    /// sequence ended on round-off (collapse), O(1) when the disks separated.
    spread: f64,
}

fn three_disk_reference(base: &Scene, e: f64, cap: u64) -> Reference {
    let Placement::List(list) = &base.disks.placement else { panic!("a List placement") };
    let d = base.disks.diameter_m;
    let mut x: Vec<f64> = list.iter().map(|s| s.x_d * d).collect();
    let mut v: Vec<f64> = list.iter().map(|s| s.vx_m_s).collect();
    let mut count = 0;
    let mut now = 0.0;
    let v0 = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    loop {
        // The earliest contact of an approaching neighbour pair.
        let mut next: Option<(f64, usize)> = None;
        for i in 0..2 {
            let closing = v[i] - v[i + 1];
            if closing > 0.0 {
                let t = ((x[i + 1] - x[i] - d) / closing).max(0.0);
                if next.is_none_or(|(best, _)| t < best) {
                    next = Some((t, i));
                }
            }
        }
        let Some((t, i)) = next else {
            let spread = v.windows(2).map(|w| (w[0] - w[1]).abs()).fold(0.0, f64::max) / v0;
            return Reference { count: Some(count), last: now, spread };
        };
        now += t;
        for k in 0..3 {
            x[k] += v[k] * t;
        }
        let dv = 0.5 * (1.0 + e) * (v[i] - v[i + 1]);
        v[i] -= dv;
        v[i + 1] += dv;
        count += 1;
        if count > cap {
            return Reference { count: None, last: now, spread: 0.0 };
        }
    }
}

/// How a three-disk run ended.
fn three_class(run: &ThreeDiskRun) -> &'static str {
    if matches!(run.stop, Stop::Collapse(_)) {
        "collapse detected"
    } else if !matches!(run.stop, Stop::Completed) {
        outcome(&run.stop)
    } else if run.separated {
        "separated"
    } else if run.closing < 1e-290 {
        "round-off floor"
    } else {
        "still approaching"
    }
}

fn three_disks(out: &Path, tables: &mut String) -> Result<()> {
    let base = load("scenarios/collapse-three-disks.ron", THREE_DISKS)?;
    let run_end = (base.run.transient_cycles + base.run.cycles) * base.drive.period_s();
    // A grid of step 0.001 from 0.01 to 0.5, and of step 0.00002 across e_c.
    let mut grid: Vec<f64> = (10..=500).map(|k| k as f64 / 1000.0).collect();
    grid.extend((0..=75).map(|k| 0.071 + k as f64 * 0.00002));
    grid.sort_by(f64::total_cmp);
    grid.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    let responses =
        [ThreeResponse::Stop(1000), ThreeResponse::Stop(100), ThreeResponse::Tc(1e-9), ThreeResponse::Tc(1e-6)];
    let nr = responses.len();
    let jobs: Vec<(f64, ThreeResponse)> = grid.iter().flat_map(|&e| responses.iter().map(move |&r| (e, r))).collect();
    let runs = parallel_map(&jobs, |&(e, r)| run_three(&base, e, r));
    let run = |k: usize, r: usize| &runs[nr * k + r];
    let cap = 1_000_000;
    let reference: Vec<Reference> = grid.iter().map(|&e| three_disk_reference(&base, e, cap)).collect();

    let mut csv = String::from("e,map_count,map_last_collision_s,map_final_spread");
    for name in ["stop1000", "stop100", "tc1e-9", "tc1e-6"] {
        write!(csv, ",{name}_pairs,{name}_class,{name}_closing_m_s,{name}_gap_d,{name}_tc_collisions,{name}_receding")?;
    }
    csv.push_str(",walls\n");
    let mut walls = 0;
    for (k, &e) in grid.iter().enumerate() {
        let rf = &reference[k];
        write!(csv, "{e:.5},{},{:.6e},{:.3e}", rf.count.map_or("inf".into(), |n| n.to_string()), rf.last, rf.spread)?;
        let mut w = 0;
        for r in 0..nr {
            let x = run(k, r);
            w += x.walls;
            write!(
                csv,
                ",{},{},{:.3e},{:.3e},{},{}",
                x.pairs,
                three_class(x),
                x.closing,
                x.gap_d,
                x.tc_collisions,
                x.receding
            )?;
        }
        writeln!(csv, ",{w}")?;
        walls += w;
    }
    std::fs::write(out.join("three-disks.csv"), csv)?;

    // Where the collision count diverges: the map ends on round-off (spread ~ 1e-16) below it.
    let floor = |k: usize| reference[k].spread < 1e-290;
    let map_last_floor = grid.iter().enumerate().filter(|&(k, _)| floor(k)).map(|(_, &e)| e).fold(f64::NAN, f64::max);
    let map_first_sep = grid.iter().copied().find(|&e| e > map_last_floor).unwrap_or(f64::NAN);
    let engine_last = |r: usize, class: &[&str]| {
        grid.iter()
            .enumerate()
            .filter(|&(k, _)| class.contains(&three_class(run(k, r))))
            .map(|(_, &e)| e)
            .fold(f64::NAN, f64::max)
    };
    let stop_last_nonsep = engine_last(0, &["collapse detected", "round-off floor"]);
    let stop_first_sep = grid.iter().copied().find(|&e| e > stop_last_nonsep).unwrap_or(f64::NAN);
    let detected_1000 = engine_last(0, &["collapse detected"]);
    let detected_100 = engine_last(1, &["collapse detected"]);
    let count_classes = |r: usize| {
        let mut names: Vec<(&str, usize)> = Vec::new();
        for k in 0..grid.len() {
            let c = three_class(run(k, r));
            match names.iter_mut().find(|(n, _)| *n == c) {
                Some(entry) => entry.1 += 1,
                None => names.push((c, 1)),
            }
        }
        names.iter().map(|(n, c)| format!("{n}: {c}")).collect::<Vec<_>>().join(", ")
    };
    let mismatches: Vec<String> = grid
        .iter()
        .enumerate()
        .filter(|&(k, _)| !floor(k) && reference[k].count != Some(run(k, 0).pairs))
        .map(|(k, &e)| {
            format!(
                "e = {e:.5}: map {} (last collision at {:.3} s), engine {} ({})",
                reference[k].count.map_or("∞".into(), |n| n.to_string()),
                reference[k].last,
                run(k, 0).pairs,
                three_class(run(k, 0))
            )
        })
        .collect();

    writeln!(tables, "## (a) Three disks on a line\n")?;
    writeln!(
        tables,
        "{} values of e (step 0.001 from 0.01 to 0.5, step 0.00002 from 0.071 to 0.0725); run length {run_end} s; \
         wall collisions in all runs: {walls}. e_c = 7 − 4√3 = {:.6}.\n\n\
         - f64 1D map: ends on underflow (final relative speeds below 1e-290 v) up to e = {map_last_floor:.5}; the disks \
         separate from e = {map_first_sep:.5} on.\n\
         - Engine, TC off (max_rapid = 1000, the default): disks not separated at the end up to e = {stop_last_nonsep:.5}; \
         separated from e = {stop_first_sep:.5} on. Collapse detected (run stopped) up to e = {detected_1000:.3}. Classes: {}.\n\
         - Engine, TC off with max_rapid = 100: collapse detected up to e = {detected_100:.5}. Classes: {}.\n\
         - Engine, TC t_c = 1e-9 s: {}. TC t_c = 1e-6 s: {}.\n\
         - Engine (max_rapid = 1000) ≠ map where the map separates: {}.\n",
        grid.len(),
        e_c(),
        count_classes(0),
        count_classes(1),
        count_classes(2),
        count_classes(3),
        if mismatches.is_empty() { "none".to_string() } else { mismatches.join("; ") }
    )?;
    writeln!(
        tables,
        "| e | f64 1D map | TC off, max_rapid 1000 | TC off, max_rapid 100 | TC t_c = 1e-9 s (TC collisions) | TC t_c = 1e-6 s (TC collisions) |"
    )?;
    writeln!(tables, "| --- | --- | --- | --- | --- | --- |")?;
    let shown = [
        0.01, 0.03, 0.05, 0.06, 0.07, 0.071, 0.0716, 0.0717, 0.07178, 0.0718, 0.07182, 0.0719, 0.072, 0.073, 0.075,
        0.08, 0.09, 0.1, 0.15, 0.2, 0.3, 0.305, 0.306, 0.4, 0.5,
    ];
    for &e in &shown {
        let k = grid.iter().position(|&g| (g - e).abs() < 1e-9).context("grid point")?;
        let rf = &reference[k];
        let cell = |r: usize| {
            let x = run(k, r);
            if r >= 2 {
                format!("{} ({}; {})", x.pairs, x.tc_collisions, three_class(x))
            } else {
                format!("{} ({})", x.pairs, three_class(x))
            }
        };
        writeln!(
            tables,
            "| {e} | {} ({}) | {} | {} | {} | {} |",
            rf.count.map_or("∞".to_string(), |n| n.to_string()),
            if floor(k) { "round-off floor" } else { "separated" },
            cell(0),
            cell(1),
            cell(2),
            cell(3)
        )?;
    }
    let episodes_tc: u64 = (0..grid.len()).map(|k| run(k, 2).episodes).sum();
    writeln!(tables, "\nCollapse episodes detected in the TC 1e-9 s runs (the run goes on): {episodes_tc}.\n")?;

    // Figure: collisions against e, over the whole grid and across e_c.
    let pick = |r: usize, class: &'static str| -> Vec<(f64, f64)> {
        grid.iter()
            .enumerate()
            .filter(|&(k, _)| class.is_empty() || three_class(run(k, r)) == class)
            .map(|(k, &e)| (e, run(k, r).pairs as f64))
            .collect()
    };
    let ymax = runs.iter().map(|r| r.pairs).max().unwrap_or(10) as f64 * 2.0;
    let map_points: Vec<(f64, f64)> =
        grid.iter().zip(&reference).filter_map(|(&e, r)| r.count.map(|n| (e, n as f64))).collect();
    let series = || {
        vec![
            Series::new("f64 1D map (no engine)", BLACK, Style::Line, map_points.clone()),
            Series::new("TC off: separated", BLUE, Style::Points, pick(0, "separated")),
            Series::new("TC off: ended on round-off, not separated", PURPLE, Style::Points, pick(0, "round-off floor")),
            Series::new("TC off: collapse detected (max_rapid 1000)", RED, Style::Cross, pick(0, "collapse detected")),
            Series::new(
                "TC off: collapse detected (max_rapid 100)",
                ORANGE,
                Style::Cross,
                pick(1, "collapse detected"),
            ),
            Series::new("TC on, t_c = 1e-9 s", GREEN_DARK, Style::Hollow, pick(2, "")),
            Series::new("TC on, t_c = 1e-6 s", GREY, Style::Hollow, pick(3, "")),
            Series::new("e_c = 7 - 4√3", GREY, Style::Dashed, vec![(e_c(), 1.0), (e_c(), ymax)]),
        ]
    };
    let panels = [
        Panel {
            title: "Three disks on a line: disk-disk collisions until the run ends".into(),
            x_label: "restitution e".into(),
            y_label: "disk-disk collisions".into(),
            x: (0.0, 0.5),
            y: (1.0, ymax),
            log_x: false,
            log_y: true,
            legend: SeriesLabelPosition::UpperRight,
            series: series(),
        },
        Panel {
            title: "the same across e_c".into(),
            x_label: "restitution e".into(),
            y_label: "disk-disk collisions".into(),
            x: (0.0709, 0.0726),
            y: (1.0, ymax),
            log_x: false,
            log_y: true,
            legend: SeriesLabelPosition::UpperRight,
            series: series().into_iter().map(Series::unlabelled).collect(),
        },
    ];
    save(&out.join("three-disks"), (1100, 1100), (2, 1), &panels)?;
    Ok(())
}

const GREEN_DARK: RGBColor = RGBColor(0, 140, 0);
const ORANGE: RGBColor = RGBColor(230, 130, 0);
const GREY: RGBColor = RGBColor(120, 120, 120);
const PURPLE: RGBColor = RGBColor(140, 40, 180);

// ---------------------------------------------------------------------------------------------
// (b) A column on a vibrated plate

const COLUMN_GAMMAS: [f64; 3] = [0.8, 2.0, 4.0];
const COLUMN_ES: [f64; 4] = [0.3, 0.5, 0.7, 0.9];
const COLUMN_NS: [usize; 3] = [5, 10, 20];

/// A collapse response and whether resting contact on the plate is on (the scene's default
/// threshold) or off.
#[derive(Clone, Copy, PartialEq)]
struct ColumnConfig {
    response: CollapseResponse,
    resting: bool,
}

impl ColumnConfig {
    fn name(&self) -> String {
        format!("{}, resting contact {}", response_name(self.response), if self.resting { "on" } else { "off" })
    }
}

const COLUMN_CONFIGS: [ColumnConfig; 5] = [
    ColumnConfig { response: CollapseResponse::Stop, resting: false },
    ColumnConfig { response: CollapseResponse::Stop, resting: true },
    ColumnConfig { response: CollapseResponse::Tc { contact_s: 1e-9 }, resting: false },
    ColumnConfig { response: CollapseResponse::Tc { contact_s: 1e-9 }, resting: true },
    ColumnConfig { response: CollapseResponse::Tc { contact_s: 1e-5 }, resting: true },
];

#[derive(Clone, Copy)]
struct ColumnJob {
    gamma: f64,
    e: f64,
    n: usize,
    config: ColumnConfig,
}

struct ColumnRun {
    job: ColumnJob,
    report: Report,
    cycles: f64,
}

impl ColumnRun {
    fn rate(&self) -> f64 {
        self.report.counters.collisions() as f64 / (self.job.n as f64 * self.cycles.max(1e-300))
    }
    /// Most events were predicted contacts found receding (no impulse): the engine loops.
    fn receding_loop(&self) -> bool {
        2 * self.report.counters.receding > self.report.counters.total
    }
}

fn column_scene(base: &Scene, job: &ColumnJob) -> Scene {
    let mut scene = base.clone();
    let Drive::Sine { frequency_hz, .. } = base.drive else { panic!("the column scene has a Sine drive") };
    scene.drive = Drive::Sine { frequency_hz, gamma: job.gamma };
    scene.restitution = Restitution::Constant(job.e);
    scene.collapse.response = job.config.response;
    if !job.config.resting {
        scene.resting.speed_m_s = 0.0;
    }
    // The same stacking rule as the scene file: 0.01 d gaps, centres alternating ±0.05 d.
    scene.disks.placement = Placement::List(
        (0..job.n)
            .map(|i| DiskStart {
                x_d: if i % 2 == 0 { 0.70 } else { 0.80 },
                z_d: 0.51 + 1.01 * i as f64,
                vx_m_s: 0.0,
                vz_m_s: 0.0,
                spin_rad_s: 0.0,
            })
            .collect(),
    );
    scene.disks.count = job.n;
    scene.container.height_d = job.n as f64 + 40.0;
    scene
}

fn column_cell(r: &ColumnRun) -> String {
    let rate = r.rate();
    let looped = if r.receding_loop() { " **R**" } else { "" };
    match &r.report.stop {
        Stop::Collapse(ep) => format!(
            "collapse at {:.3} cyc, disk {} z = {:.2} d ({} disks){looped}",
            r.cycles,
            ep.disks[0],
            ep.z_d,
            ep.disks.len()
        ),
        Stop::Completed => format!("completes, {rate:.0}/disk/cyc{looped}"),
        Stop::EventBudget(_) => format!("budget at {:.3} cyc, {rate:.2e}/disk/cyc{looped}", r.cycles),
        Stop::Stalled { .. } => format!("stalled at {:.4} cyc{looped}", r.cycles),
        other => format!("{} at {:.3} cyc{looped}", outcome(other), r.cycles),
    }
}

fn column(out: &Path, tables: &mut String) -> Result<()> {
    let base = load("scenarios/collapse-column.ron", COLUMN)?;
    let mut jobs = Vec::new();
    for &config in &COLUMN_CONFIGS {
        for &n in &COLUMN_NS {
            for &gamma in &COLUMN_GAMMAS {
                for &e in &COLUMN_ES {
                    jobs.push(ColumnJob { gamma, e, n, config });
                }
            }
        }
    }
    let period = base.drive.period_s();
    let runs = parallel_map(&jobs, |job| {
        let scene = column_scene(&base, job);
        let report = simulate(&scene, &Options::default(), &mut Silent);
        let cycles = report.simulated_time / period;
        ColumnRun { job: *job, report, cycles }
    });

    let Drive::Sine { frequency_hz, .. } = base.drive else { unreachable!() };
    let budget = base.run.max_events.unwrap_or(0);
    let mut csv = String::from(
        "config,N,gamma,e,outcome,cycles_reached,events,collisions,collisions_per_disk_per_cycle,receding,landings,\
         takeoffs,episodes,tc_collisions,first_episode_cycles,first_episode_disk,first_episode_z_d,max_overlap_d\n",
    );
    for r in &runs {
        let ep = r.report.collapse.first.as_ref();
        let c = &r.report.counters;
        writeln!(
            csv,
            "{},{},{},{},{},{:.6},{},{},{:.6e},{},{},{},{},{},{},{},{},{:.3e}",
            r.job.config.name(),
            r.job.n,
            r.job.gamma,
            r.job.e,
            outcome(&r.report.stop),
            r.cycles,
            c.total,
            c.collisions(),
            r.rate(),
            c.receding,
            c.landing,
            c.takeoff,
            r.report.collapse.episodes,
            r.report.collapse.tc_collisions,
            ep.map_or(String::new(), |e| format!("{:.6}", e.time_s / period)),
            ep.map_or(String::new(), |e| e.disks[0].to_string()),
            ep.map_or(String::new(), |e| format!("{:.3}", e.z_d)),
            r.report.max_overlap_d,
        )?;
    }
    std::fs::write(out.join("column.csv"), csv)?;

    let loops = runs.iter().filter(|r| r.receding_loop()).count();
    writeln!(
        tables,
        "## (b) Column on a vibrated plate\n\nf = {frequency_hz} Hz, {} cycles at most, budget {budget} events per run; \
         disk 0 is the bottom one (the column keeps its order: the box is too narrow to pass). Rates are \
         collisions per disk per cycle over the simulated time. **R**: more than half of the run's events were \
         predicted contacts found receding (no impulse) — {loops} of {} runs.\n",
        base.run.cycles,
        runs.len()
    )?;
    for &config in &COLUMN_CONFIGS {
        writeln!(tables, "### {}\n", config.name())?;
        writeln!(tables, "| N | Γ | e = 0.3 | e = 0.5 | e = 0.7 | e = 0.9 |")?;
        writeln!(tables, "| --- | --- | --- | --- | --- | --- |")?;
        for &n in &COLUMN_NS {
            for &gamma in &COLUMN_GAMMAS {
                let cells: Vec<String> = COLUMN_ES
                    .iter()
                    .map(|&e| {
                        let r = runs
                            .iter()
                            .find(|r| r.job.n == n && r.job.gamma == gamma && r.job.e == e && r.job.config == config)
                            .expect("run");
                        column_cell(r)
                    })
                    .collect();
                writeln!(tables, "| {n} | {gamma} | {} |", cells.join(" | "))?;
            }
        }
        writeln!(tables)?;
    }

    // Figure: how far each run got, and how it ended.
    let colors = [BLUE, RED, GREEN_DARK];
    let mut panels = Vec::new();
    for (row, &config) in COLUMN_CONFIGS.iter().enumerate() {
        for &n in &COLUMN_NS {
            let mut series = Vec::new();
            for (gi, &gamma) in COLUMN_GAMMAS.iter().enumerate() {
                let pick = |ok: &dyn Fn(&Stop) -> bool| -> Vec<(f64, f64)> {
                    runs.iter()
                        .filter(|r| {
                            r.job.n == n && r.job.gamma == gamma && r.job.config == config && ok(&r.report.stop)
                        })
                        // Spread the Γ values a little so that markers do not hide each other.
                        .map(|r| (r.job.e + 0.015 * (gi as f64 - 1.0), r.cycles.max(1e-5)))
                        .collect()
                };
                let label = |what: &str| {
                    if row == 0 && n == COLUMN_NS[0] { format!("Γ = {gamma}: {what}") } else { String::new() }
                };
                series.push(Series::new(
                    &label("collapse"),
                    colors[gi],
                    Style::Cross,
                    pick(&|s| matches!(s, Stop::Collapse(_))),
                ));
                series.push(Series::new(
                    &label("completed"),
                    colors[gi],
                    Style::Points,
                    pick(&|s| matches!(s, Stop::Completed)),
                ));
                series.push(Series::new(
                    &label("budget"),
                    colors[gi],
                    Style::Hollow,
                    pick(&|s| matches!(s, Stop::EventBudget(_))),
                ));
                series.push(Series::new(
                    &label("stalled"),
                    colors[gi],
                    Style::Triangle,
                    pick(&|s| matches!(s, Stop::Stalled { .. })),
                ));
            }
            panels.push(Panel {
                title: format!("{}, N = {n}", config.name()),
                x_label: "restitution e".into(),
                y_label: "cycles simulated".into(),
                x: (0.2, 1.0),
                y: (1e-5, 3.0 * base.run.cycles),
                log_x: false,
                log_y: true,
                legend: SeriesLabelPosition::LowerRight,
                series,
            });
        }
    }
    save(&out.join("column"), (1500, 2000), (COLUMN_CONFIGS.len(), COLUMN_NS.len()), &panels)?;
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// (c) A freely cooling gas

const GAS_ES: [f64; 5] = [0.5, 0.7, 0.8, 0.9, 0.95];

/// Records the energy dissipated (compensated sum) against the number of disk–disk
/// collisions, and keeps the first frame (the initial state).
struct Cooling {
    every: u64,
    pairs: u64,
    walls: u64,
    dissipated: f64,
    compensation: f64,
    samples: Vec<(u64, f64, f64)>,
    initial: Option<Vec<(f64, f64)>>,
}

impl Cooling {
    fn new(every: u64) -> Self {
        Cooling {
            every,
            pairs: 0,
            walls: 0,
            dissipated: 0.0,
            compensation: 0.0,
            samples: vec![(0, 0.0, 0.0)],
            initial: None,
        }
    }
}

impl Observer for Cooling {
    fn collision(&mut self, event: &CollisionEvent) {
        // Kahan summation: E0 − D is read down to ~1e-15 E0.
        let y = event.dissipated - self.compensation;
        let t = self.dissipated + y;
        self.compensation = (t - self.dissipated) - y;
        self.dissipated = t;
        match event.kind {
            CollisionKind::Pair(..) => {
                self.pairs += 1;
                if self.pairs.is_multiple_of(self.every) {
                    self.samples.push((self.pairs, self.dissipated, event.time));
                }
            }
            _ => self.walls += 1,
        }
    }

    fn frame(&mut self, frame: &Frame<'_>) {
        if self.initial.is_none() {
            self.initial = Some(frame.positions.iter().map(|p| (p.x, p.y)).collect());
        }
    }
}

struct GasRun {
    e: f64,
    response: CollapseResponse,
    report: Report,
    cooling: Cooling,
}

impl GasRun {
    fn tau(&self, pairs: u64) -> f64 {
        2.0 * pairs as f64 / self.report.disks as f64
    }
    /// (τ, E/E0) while E/E0 is above the resolution of E0 − D.
    fn energy_curve(&self) -> Vec<(f64, f64)> {
        let e0 = self.report.ledger.initial_j;
        self.cooling
            .samples
            .iter()
            .map(|&(p, d, _)| (self.tau(p), (e0 - d) / e0))
            .take_while(|&(_, r)| r > 1e-13)
            .collect::<Vec<_>>()
            .thin(1500)
    }
    /// (t, E/E0), the same samples against time.
    fn energy_in_time(&self) -> Vec<(f64, f64)> {
        let e0 = self.report.ledger.initial_j;
        self.cooling
            .samples
            .iter()
            .map(|&(_, d, t)| (t, (e0 - d) / e0))
            .take_while(|&(_, r)| r > 1e-13)
            .collect::<Vec<_>>()
            .thin(1500)
    }
    /// The initial collision rate per disk ω0, measured over the first τ ≈ 2 (1/s).
    fn initial_rate(&self) -> f64 {
        let &(p, _, t) = self.cooling.samples.iter().find(|s| self.tau(s.0) >= 2.0).unwrap_or(&(0, 0.0, 1.0));
        self.tau(p) / t
    }
}

/// Keeps at most about `max` evenly spaced points of a curve, and its last point.
trait Thin {
    fn thin(self, max: usize) -> Self;
}

impl Thin for Vec<(f64, f64)> {
    fn thin(self, max: usize) -> Self {
        let step = self.len().div_ceil(max).max(1);
        let last = self.last().copied();
        let mut out: Vec<(f64, f64)> = self.into_iter().step_by(step).collect();
        if let Some(p) = last
            && out.last() != Some(&p)
        {
            out.push(p);
        }
        out
    }
}

/// Variance over mean of the number of disks in square cells of `cell_d` diameters.
fn cell_count_dispersion(positions: &[(f64, f64)], width: f64, cell: f64) -> f64 {
    let cells = (width / cell).floor() as usize;
    let mut counts = vec![0u32; cells * cells];
    for &(x, y) in positions {
        let i = ((x / width * cells as f64) as usize).min(cells - 1);
        let j = ((y / width * cells as f64) as usize).min(cells - 1);
        counts[i * cells + j] += 1;
    }
    let mean = positions.len() as f64 / counts.len() as f64;
    let var = counts.iter().map(|&c| (c as f64 - mean).powi(2)).sum::<f64>() / counts.len() as f64;
    var / mean
}

fn cooling_gas(out: &Path, tables: &mut String) -> Result<()> {
    let base = load("scenarios/collapse-cooling-gas.ron", COOLING_GAS)?;
    let n = base.disks.count;
    let d = base.disks.diameter_m;
    let width = base.container.width_d * d;
    let responses = [CollapseResponse::Stop, tc(1e-9)];
    let jobs: Vec<(f64, CollapseResponse)> =
        responses.iter().flat_map(|&r| GAS_ES.iter().map(move |&e| (e, r))).collect();
    let runs = parallel_map(&jobs, |&(e, response)| {
        let mut scene = base.clone();
        scene.restitution = Restitution::Constant(e);
        scene.collapse.response = response;
        let mut cooling = Cooling::new((n / 20) as u64);
        let report = simulate(&scene, &Options::default(), &mut cooling);
        GasRun { e, response, report, cooling }
    });

    let cell_d = 5.0;
    let initial = runs[0].cooling.initial.clone().context("a frame at t = 0")?;
    let initial_dispersion = cell_count_dispersion(&initial, width, cell_d * d);
    let mut csv = String::from("response,e,tau,energy_ratio\n");
    for r in &runs {
        for (tau, ratio) in r.energy_curve() {
            writeln!(csv, "{},{},{tau:.3},{ratio:.6e}", response_name(r.response), r.e)?;
        }
    }
    std::fs::write(out.join("cooling-gas-energy.csv"), csv)?;

    writeln!(
        tables,
        "## (c) Freely cooling gas\n\nN = {n}, {} d × {} d box with walls (not periodic), area fraction {:.3}, \
         budget {} events per run. τ = 2 × (disk–disk collisions) / N. Dispersion = variance / mean of the \
         counts in {cell_d} d × {cell_d} d cells ({:.0} disks per cell on average); initial state: {initial_dispersion:.3}.\n",
        base.container.width_d,
        base.container.height_d,
        n as f64 * std::f64::consts::PI / 4.0 / (base.container.width_d * base.container.height_d),
        base.run.max_events.unwrap_or(0),
        n as f64 / (base.container.width_d / cell_d).powi(2),
    )?;
    writeln!(
        tables,
        "| e | TC off: outcome | τ at stop | t at stop (s) | where (x, z in d) | disks in the episode | TC on: τ reached | \
         E/E0 at end | Haff exp(−(1−e²)τ/2) at that τ | episodes | TC collisions | wall / disk–disk collisions | dispersion at end |"
    )?;
    writeln!(tables, "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")?;
    let mut summary = Vec::new();
    for (k, &e) in GAS_ES.iter().enumerate() {
        let (off, on) = (&runs[k], &runs[GAS_ES.len() + k]);
        let on_final: Vec<(f64, f64)> = on.report.final_state.iter().map(|(p, _, _)| (p.x, p.y)).collect();
        let dispersion = cell_count_dispersion(&on_final, width, cell_d * d);
        let tau_on = on.tau(on.cooling.pairs);
        let ratio = on.report.ledger.final_j / on.report.ledger.initial_j;
        let (where_, members) = match &off.report.stop {
            Stop::Collapse(ep) => (format!("({:.1}, {:.1})", ep.x_d, ep.z_d), ep.disks.len().to_string()),
            _ => ("–".into(), "–".into()),
        };
        writeln!(
            tables,
            "| {e} | {} | {:.1} | {:.4} | {where_} | {members} | {tau_on:.1} ({}) | {ratio:.3e} | {:.3e} | {} | {} | {:.4} | {dispersion:.2} |",
            outcome(&off.report.stop),
            off.tau(off.cooling.pairs),
            off.report.simulated_time,
            outcome(&on.report.stop),
            (-(1.0 - e * e) * tau_on / 2.0).exp(),
            on.report.collapse.episodes,
            on.report.collapse.tc_collisions,
            on.cooling.walls as f64 / on.cooling.pairs.max(1) as f64,
        )?;
        summary.push((e, off.tau(off.cooling.pairs), matches!(off.report.stop, Stop::Collapse(_)), dispersion));
    }
    writeln!(tables)?;

    // Energy against collisions per disk (two ranges) and against time.
    let colors = [RED, ORANGE, GREEN_DARK, BLUE, PURPLE];
    let tau_max = runs.iter().flat_map(|r| r.energy_curve().last().map(|p| p.0)).fold(1.0, f64::max);
    let mut tau_series = Vec::new();
    let mut time_series = Vec::new();
    let mut t_max: f64 = 1.0;
    for (k, &e) in GAS_ES.iter().enumerate() {
        let on = &runs[GAS_ES.len() + k];
        let c = (1.0 - e * e) / 2.0;
        tau_series.push(Series::new(&format!("e = {e}, TC on"), colors[k], Style::Line, on.energy_curve()));
        tau_series.push(Series::new(
            "",
            colors[k],
            Style::Dashed,
            (0..=400).map(|i| tau_max * i as f64 / 400.0).map(|t| (t, (-c * t).exp())).collect(),
        ));
        let off = &runs[k];
        if matches!(off.report.stop, Stop::Collapse(_)) {
            let e0 = off.report.ledger.initial_j;
            tau_series.push(Series::new(
                "",
                colors[k],
                Style::Cross,
                vec![(off.tau(off.cooling.pairs), (e0 - off.cooling.dissipated) / e0)],
            ));
        }
        // Haff in time: E/E0 = (1 + t/t0)^-2 with t0 = 4 / ((1 − e²) ω0), ω0 measured.
        let t0 = 4.0 / ((1.0 - e * e) * on.initial_rate());
        let curve = on.energy_in_time();
        t_max = t_max.max(curve.last().map_or(1.0, |p| p.0));
        time_series.push(Series::new(&format!("e = {e}, TC on"), colors[k], Style::Line, curve));
        time_series.push(Series::new(
            "",
            colors[k],
            Style::Dashed,
            (0..=160).map(|i| 10f64.powf(-4.0 + i as f64 / 20.0)).map(|t| (t, (1.0 + t / t0).powi(-2))).collect(),
        ));
    }
    tau_series.push(Series::new("Haff: exp(-(1-e²)τ/2) (dashed)", GREY, Style::Dashed, vec![]));
    tau_series.push(Series::new("TC off: stopped by collapse", BLACK, Style::Cross, vec![]));
    time_series.push(Series::new("Haff: (1 + t/t0)^-2, t0 = 4/((1-e²)ω0) (dashed)", GREY, Style::Dashed, vec![]));
    let energy_panel = |title: String, x_max: f64, series: Vec<Series>| Panel {
        title,
        x_label: "collisions per disk τ".into(),
        y_label: "E / E0".into(),
        x: (0.0, x_max),
        y: (1e-13, 1.5),
        log_x: false,
        log_y: true,
        legend: SeriesLabelPosition::UpperRight,
        series,
    };
    let whole: Vec<Series> = tau_series.iter().cloned().map(Series::unlabelled).collect();
    let panels = [
        energy_panel(
            format!("Freely cooling gas, N = {n}: energy against collisions per disk, τ ≤ 150"),
            150.0,
            tau_series,
        ),
        energy_panel("the same, whole runs".into(), tau_max * 1.02, whole),
        Panel {
            title: "the same against time".into(),
            x_label: "time t (s)".into(),
            y_label: "E / E0".into(),
            x: (1e-3, t_max * 2.0),
            y: (1e-13, 1.5),
            log_x: true,
            log_y: true,
            legend: SeriesLabelPosition::LowerLeft,
            series: time_series,
        },
    ];
    save(&out.join("cooling-gas-energy"), (1100, 1800), (3, 1), &panels)?;

    // Snapshots: the initial state and the end of the TC runs for two values of e.
    let snapshot = |title: String, points: Vec<(f64, f64)>, color: RGBColor| Panel {
        title,
        x_label: "x / d".into(),
        y_label: "z / d".into(),
        x: (0.0, base.container.width_d),
        y: (0.0, base.container.height_d),
        log_x: false,
        log_y: false,
        legend: SeriesLabelPosition::UpperRight,
        series: vec![Series::new("", color, Style::Dots, points.iter().map(|&(x, y)| (x / d, y / d)).collect())],
    };
    let mut panels = vec![snapshot(format!("initial state (dispersion {initial_dispersion:.2})"), initial, BLACK)];
    for &e in &[0.9, 0.5] {
        let k = GAS_ES.iter().position(|&g| g == e).context("e")?;
        let on = &runs[GAS_ES.len() + k];
        let points: Vec<(f64, f64)> = on.report.final_state.iter().map(|(p, _, _)| (p.x, p.y)).collect();
        let dispersion = cell_count_dispersion(&points, width, cell_d * d);
        panels.push(snapshot(
            format!("e = {e}, TC on, τ = {:.0} (dispersion {dispersion:.2})", on.tau(on.cooling.pairs)),
            points,
            if e == 0.9 { BLUE } else { RED },
        ));
    }
    save(&out.join("cooling-gas-snapshots"), (1650, 600), (1, 3), &panels)?;

    // Collapse onset against e.
    let onset = Panel {
        title: "Cooling gas: collisions per disk before the first collapse (TC off)".into(),
        x_label: "restitution e".into(),
        y_label: "τ at the end of the run".into(),
        x: (0.45, 1.0),
        y: (0.1, tau_max * 3.0),
        log_x: false,
        log_y: true,
        legend: SeriesLabelPosition::UpperLeft,
        series: vec![
            Series::new(
                "stopped by collapse",
                RED,
                Style::Cross,
                summary.iter().filter(|s| s.2).map(|s| (s.0, s.1)).collect(),
            ),
            Series::new(
                "no collapse within the budget",
                BLUE,
                Style::Hollow,
                summary.iter().filter(|s| !s.2).map(|s| (s.0, s.1)).collect(),
            ),
        ],
    };
    save(&out.join("cooling-gas-collapse"), (900, 600), (1, 1), &[onset])?;
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Plotting (plotters with the embedded font; no system fonts are used)

#[derive(Clone, Copy, PartialEq)]
enum Style {
    Line,
    Dashed,
    Points,
    Dots,
    Hollow,
    Cross,
    Triangle,
}

#[derive(Clone)]
struct Series {
    label: String,
    color: RGBColor,
    style: Style,
    points: Vec<(f64, f64)>,
}

impl Series {
    fn new(label: &str, color: RGBColor, style: Style, points: Vec<(f64, f64)>) -> Self {
        Series { label: label.into(), color, style, points }
    }
    fn unlabelled(self) -> Self {
        Series { label: String::new(), ..self }
    }
}

struct Panel {
    title: String,
    x_label: String,
    y_label: String,
    x: (f64, f64),
    y: (f64, f64),
    log_x: bool,
    log_y: bool,
    legend: SeriesLabelPosition,
    series: Vec<Series>,
}

/// A tick label: powers of ten on log axes, short decimals on linear ones.
fn tick(v: f64, log: bool) -> String {
    if log {
        let k = v.log10();
        if (k - k.round()).abs() < 1e-6 {
            return match k.round() as i32 {
                0 => "1".into(),
                1 => "10".into(),
                k => format!("1e{k}"),
            };
        }
        return format!("{v:.1e}");
    }
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() || s == "-" { "0".into() } else { s.to_string() }
}

fn plot_error<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("plotting failed: {e:?}")
}

/// Writes `stem.png` and `stem.svg` with `panels` laid out in `layout` (rows, columns).
fn save(stem: &Path, size: (u32, u32), layout: (usize, usize), panels: &[Panel]) -> Result<()> {
    let png: PathBuf = stem.with_extension("png");
    let svg: PathBuf = stem.with_extension("svg");
    {
        let root = BitMapBackend::new(&png, size).into_drawing_area();
        draw_all(&root, layout, panels)?;
        root.present().map_err(plot_error)?;
    }
    {
        let root = SVGBackend::new(&svg, size).into_drawing_area();
        draw_all(&root, layout, panels)?;
        root.present().map_err(plot_error)?;
    }
    Ok(())
}

fn draw_all<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, layout: (usize, usize), panels: &[Panel]) -> Result<()> {
    root.fill(&WHITE).map_err(plot_error)?;
    let areas = root.split_evenly(layout);
    for (area, panel) in areas.iter().zip(panels) {
        let (x, y) = (panel.x.0..panel.x.1, panel.y.0..panel.y.1);
        match (panel.log_x, panel.log_y) {
            (false, false) => draw_panel(area, panel, x, y)?,
            (false, true) => draw_panel(area, panel, x, y.log_scale())?,
            (true, false) => draw_panel(area, panel, x.log_scale(), y)?,
            (true, true) => draw_panel(area, panel, x.log_scale(), y.log_scale())?,
        }
    }
    Ok(())
}

fn draw_panel<DB, X, Y>(area: &DrawingArea<DB, Shift>, p: &Panel, x: X, y: Y) -> Result<()>
where
    DB: DrawingBackend,
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, (FONT, 20))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(x, y)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .x_desc(&p.x_label)
        .y_desc(&p.y_label)
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .light_line_style(WHITE.mix(0.0))
        .x_label_formatter(&|v| tick(*v, p.log_x))
        .y_label_formatter(&|v| tick(*v, p.log_y))
        .draw()
        .map_err(plot_error)?;
    let inside = |&(a, b): &(f64, f64)| {
        a >= p.x.0 && a <= p.x.1 && b >= p.y.0 && b <= p.y.1 && (!p.log_x || a > 0.0) && (!p.log_y || b > 0.0)
    };
    let mut labelled = false;
    for s in &p.series {
        let color = s.color;
        let points: Vec<(f64, f64)> = s.points.iter().copied().filter(inside).collect();
        let drawn = match s.style {
            Style::Line => chart.draw_series(LineSeries::new(points, color.stroke_width(2))),
            Style::Dashed => chart.draw_series(DashedLineSeries::new(points, 8, 6, color.stroke_width(2))),
            Style::Points => chart.draw_series(points.into_iter().map(|q| Circle::new(q, 3, color.filled()))),
            Style::Dots => chart.draw_series(points.into_iter().map(|q| Circle::new(q, 2, color.filled()))),
            Style::Hollow => chart.draw_series(points.into_iter().map(|q| Circle::new(q, 5, color.stroke_width(1)))),
            Style::Cross => chart.draw_series(points.into_iter().map(|q| Cross::new(q, 5, color.stroke_width(2)))),
            Style::Triangle => {
                chart.draw_series(points.into_iter().map(|q| TriangleMarker::new(q, 6, color.stroke_width(2))))
            }
        }
        .map_err(plot_error)?;
        if !s.label.is_empty() {
            labelled = true;
            let style = s.style;
            drawn.label(s.label.as_str()).legend(move |(lx, ly)| -> DynElement<'static, DB, (i32, i32)> {
                match style {
                    Style::Line | Style::Dashed => {
                        PathElement::new(vec![(lx, ly), (lx + 20, ly)], color.stroke_width(2)).into_dyn()
                    }
                    Style::Points | Style::Dots => Circle::new((lx + 10, ly), 3, color.filled()).into_dyn(),
                    Style::Hollow => Circle::new((lx + 10, ly), 5, color.stroke_width(1)).into_dyn(),
                    Style::Cross => Cross::new((lx + 10, ly), 5, color.stroke_width(2)).into_dyn(),
                    Style::Triangle => TriangleMarker::new((lx + 10, ly), 6, color.stroke_width(2)).into_dyn(),
                }
            });
        }
    }
    if labelled {
        chart
            .configure_series_labels()
            .position(p.legend.clone())
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font((FONT, 13))
            .draw()
            .map_err(plot_error)?;
    }
    Ok(())
}
