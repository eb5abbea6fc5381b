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
use vibrobed::event::{Options, Report, simulate};
use vibrobed::math::Vec2;
use vibrobed::observer::{CollisionEvent, CollisionKind, Frame, Observer, Silent};
use vibrobed::physics::drive::{Drive as _, SineDrive};
use vibrobed::scene::Scene;
use vibrobed::scene::load::load_scene_str;
use vibrobed::scene::model::{Bottom, CollapseResponse, DiskStart, Drive, Placement, Restitution, Sides};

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
        Stop::Crawling { .. } => "crawling",
        Stop::Interrupted { .. } => "interrupted",
    }
}

/// Every word `outcome` can return, in the order the column tables and figure list them.
const OUTCOMES: [&str; 9] =
    ["completed", "collapse", "pinned", "budget", "stalled", "crawling", "crowded", "escaped", "interrupted"];

/// A CSV field: quoted (with inner quotes doubled) when it holds a comma, a quote or a newline.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_string() }
}

/// Checks that every row of `csv` has as many fields as its header (quotes respected).
fn check_csv(name: &str, csv: &str) -> Result<()> {
    let fields = |line: &str| {
        let (mut n, mut quoted) = (1, false);
        for c in line.chars() {
            match c {
                '"' => quoted = !quoted,
                ',' if !quoted => n += 1,
                _ => {}
            }
        }
        n
    };
    let mut lines = csv.lines();
    let header = fields(lines.next().context("a header")?);
    for (i, line) in lines.enumerate() {
        anyhow::ensure!(
            fields(line) == header,
            "{name}: row {} has {} fields, the header {header}",
            i + 1,
            fields(line)
        );
    }
    Ok(())
}

fn tc(contact_fraction: f64) -> CollapseResponse {
    CollapseResponse::Tc { contact_fraction }
}

fn response_name(r: CollapseResponse) -> String {
    match r {
        CollapseResponse::Stop => "TC off (Stop)".into(),
        CollapseResponse::Tc { contact_fraction } => format!("TC contact fraction {contact_fraction:.0e}"),
        CollapseResponse::Hertz { young_pa, poisson } => format!("TC Hertz time, E = {young_pa:.2e} Pa, ν = {poisson}"),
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
    /// The detector's verdict: an episode was filed (with `Stop`, the run stopped at it).
    detected: bool,
    /// The first episode: accumulating collisions of its disk in a row, the estimated
    /// accumulation time (s) and whether TC took it over.
    first_episode: Option<(u32, f64, bool)>,
    /// At the end: the largest closing speed of neighbours (m/s, ≤ 0 when separated) and the
    /// smallest surface gap (d).
    closing: f64,
    gap_d: f64,
    receding: u64,
}

fn run_three(base: &Scene, e: f64, response: CollapseResponse) -> ThreeDiskRun {
    let mut scene = base.clone();
    scene.restitution = Restitution::Constant(e);
    scene.collapse.response = Some(response);
    let mut counter = CollisionCounter::default();
    let report = simulate(&scene, &Options::default(), &mut counter);
    let mut disks: Vec<(f64, f64)> = report.final_state.iter().map(|(p, v, _)| (p.x, v.x)).collect();
    disks.sort_by(|a, b| a.0.total_cmp(&b.0));
    let separated = disks.windows(2).all(|w| w[0].1 <= w[1].1);
    let d = base.disks.diameter_m;
    let closing = disks.windows(2).map(|w| w[0].1 - w[1].1).fold(f64::NEG_INFINITY, f64::max);
    let gap_d = disks.windows(2).map(|w| (w[1].0 - w[0].0 - d) / d).fold(f64::INFINITY, f64::min);
    let detected = report.collapse.episodes > 0 || matches!(report.stop, Stop::Collapse(_));
    let first_episode = match (&report.stop, &report.collapse.first) {
        (_, Some(ep)) | (Stop::Collapse(ep), None) => Some((ep.collisions, ep.accumulation_s, ep.regularised)),
        _ => None,
    };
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
        detected,
        first_episode,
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
    /// The first collision whose time equals the previous one's in f64 (the interval was zero
    /// or below the resolution of the time), if any.
    first_unresolved: Option<u64>,
}

fn three_disk_reference(base: &Scene, e: f64, cap: u64) -> Reference {
    let Placement::List(list) = &base.disks.placement else { panic!("a List placement") };
    let d = base.disks.diameter_m;
    let mut x: Vec<f64> = list.iter().map(|s| s.x_d * d).collect();
    let mut v: Vec<f64> = list.iter().map(|s| s.vx_m_s).collect();
    let mut count = 0;
    let mut now: f64 = 0.0;
    let mut first_unresolved = None;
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
            return Reference { count: Some(count), last: now, spread, first_unresolved };
        };
        if count > 0 && now + t == now && first_unresolved.is_none() {
            first_unresolved = Some(count + 1);
        }
        now += t;
        for k in 0..3 {
            x[k] += v[k] * t;
        }
        let dv = 0.5 * (1.0 + e) * (v[i] - v[i + 1]);
        v[i] -= dv;
        v[i + 1] += dv;
        count += 1;
        if count > cap {
            return Reference { count: None, last: now, spread: 0.0, first_unresolved };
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

/// The grid values at the indices `ks` (ascending) as runs of consecutive grid points:
/// "0.010–0.050 (41 values), 0.07180".
fn e_ranges(grid: &[f64], ks: &[usize]) -> String {
    if ks.is_empty() {
        return "none".into();
    }
    let mut parts = Vec::new();
    let mut start = 0;
    for j in 1..=ks.len() {
        if j == ks.len() || ks[j] != ks[j - 1] + 1 {
            let (a, b) = (ks[start], ks[j - 1]);
            parts.push(if a == b {
                format!("{:.5}", grid[a])
            } else {
                format!("{:.5}–{:.5} ({} values)", grid[a], grid[b], b - a + 1)
            });
            start = j;
        }
    }
    parts.join(", ")
}

/// A grid value with at most five decimals and no trailing zeros: 0.0718, 0.01.
fn short(e: f64) -> String {
    let s = format!("{e:.5}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// Half-width of the band around e_c in which the detector's verdicts are counted apart.
const NEAR_E_C: f64 = 0.002;

fn three_disks(out: &Path, tables: &mut String) -> Result<()> {
    let base = load("scenarios/collapse-three-disks.ron", THREE_DISKS)?;
    let run_end = (base.run.transient_cycles + base.run.cycles) * base.drive.period_s();
    // A grid of step 0.001 from 0.01 to 0.5, and of step 0.00002 across e_c.
    let mut grid: Vec<f64> = (10..=500).map(|k| k as f64 / 1000.0).collect();
    grid.extend((0..=75).map(|k| 0.071 + k as f64 * 0.00002));
    grid.sort_by(f64::total_cmp);
    grid.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    let responses = [CollapseResponse::Stop, tc(1e-9), tc(1e-6), tc(1e-3)];
    let names = ["stop", "tc1e-9", "tc1e-6", "tc1e-3"];
    let nr = responses.len();
    let jobs: Vec<(f64, CollapseResponse)> =
        grid.iter().flat_map(|&e| responses.iter().map(move |&r| (e, r))).collect();
    let runs = parallel_map(&jobs, |&(e, r)| run_three(&base, e, r));
    let run = |k: usize, r: usize| &runs[nr * k + r];
    let cap = 1_000_000;
    let reference: Vec<Reference> = grid.iter().map(|&e| three_disk_reference(&base, e, cap)).collect();
    // The map's verdict: it ends on underflow (final relative speeds below 1e-290 v, or past the
    // cap) below e_c, a collapse; it separates after finitely many collisions above.
    let floor = |k: usize| reference[k].spread < 1e-290;
    let agrees = |k: usize, r: usize| run(k, r).detected == floor(k);
    let near = |k: usize| (grid[k] - e_c()).abs() <= NEAR_E_C;

    let mut csv = String::from("e,map_count,map_last_collision_s,map_final_spread,map_first_unresolved,map_verdict");
    for name in names {
        write!(
            csv,
            ",{name}_pairs,{name}_class,{name}_episodes,{name}_first_episode_collisions,\
             {name}_first_episode_accumulation_s,{name}_first_episode_regularised,{name}_verdict_agrees,\
             {name}_closing_m_s,{name}_gap_d,{name}_tc_collisions,{name}_receding"
        )?;
    }
    csv.push_str(",walls\n");
    let mut walls = 0;
    for (k, &e) in grid.iter().enumerate() {
        let rf = &reference[k];
        write!(
            csv,
            "{e:.5},{},{:.6e},{:.3e},{},{}",
            rf.count.map_or("inf".into(), |n| n.to_string()),
            rf.last,
            rf.spread,
            rf.first_unresolved.map_or(String::new(), |n| n.to_string()),
            if floor(k) { "collapse" } else { "finite" }
        )?;
        let mut w = 0;
        for r in 0..nr {
            let x = run(k, r);
            w += x.walls;
            let ep = x.first_episode;
            write!(
                csv,
                ",{},{},{},{},{},{},{},{:.3e},{:.3e},{},{}",
                x.pairs,
                three_class(x),
                x.episodes,
                ep.map_or(String::new(), |p| p.0.to_string()),
                ep.map_or(String::new(), |p| format!("{:.9e}", p.1)),
                ep.map_or(String::new(), |p| p.2.to_string()),
                agrees(k, r),
                x.closing,
                x.gap_d,
                x.tc_collisions,
                x.receding
            )?;
        }
        writeln!(csv, ",{w}")?;
        walls += w;
    }
    check_csv("three-disks.csv", &csv)?;
    std::fs::write(out.join("three-disks.csv"), csv)?;

    // Where the collision count diverges: the map ends on round-off (spread ~ 1e-16) below it.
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
    let indices = |f: &dyn Fn(usize) -> bool| (0..grid.len()).filter(|&k| f(k)).collect::<Vec<usize>>();
    let near_total = indices(&near).len();
    let far_total = grid.len() - near_total;
    // Per response: the detector's verdict against the map's, near e_c and farther from it.
    let verdicts = |r: usize| -> Result<String> {
        let wrong_near = indices(&|k| near(k) && !agrees(k, r)).len();
        let wrong_far = indices(&|k| !near(k) && !agrees(k, r)).len();
        let detected = indices(&|k| run(k, r).detected);
        let false_alarms = indices(&|k| run(k, r).detected && !floor(k));
        let missed = indices(&|k| !run(k, r).detected && floor(k));
        let mut s = String::new();
        write!(
            s,
            "episode detected at {} of {} e ({}); verdict ≠ map at {wrong_near} of {near_total} e within \
             {NEAR_E_C} of e_c and {wrong_far} of {far_total} farther: episode where the map separates at {}; \
             no episode where the map collapses at {}",
            detected.len(),
            grid.len(),
            e_ranges(&grid, &detected),
            e_ranges(&grid, &false_alarms),
            e_ranges(&grid, &missed),
        )?;
        Ok(s)
    };
    let episodes_of = |r: usize| (0..grid.len()).map(|k| run(k, r).episodes).sum::<u64>();
    let tc_of = |r: usize| (0..grid.len()).map(|k| run(k, r).tc_collisions).sum::<u64>();
    // The Stop episodes: the run of accumulating collisions, and the estimated accumulation
    // time against the map's last collision (where the map too ends on round-off).
    let stop_episodes: Vec<(usize, (u32, f64, bool))> =
        (0..grid.len()).filter_map(|k| run(k, 0).first_episode.map(|p| (k, p))).collect();
    let accumulation_error = range_text(
        stop_episodes
            .iter()
            .filter(|(k, _)| floor(*k))
            .map(|(k, p)| (p.1 - reference[*k].last).abs() / reference[*k].last),
        |v| format!("{v:.1e}"),
    );
    let mismatches: Vec<String> = grid
        .iter()
        .enumerate()
        .filter(|&(k, _)| !floor(k) && !run(k, 0).detected && reference[k].count != Some(run(k, 0).pairs))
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
    // Where the map's own collision times stop advancing in f64, against the Stop verdict.
    let unresolved = |k: usize| reference[k].first_unresolved.map(|n| n as f64);
    let collapsing = indices(&floor);
    let unresolved_finite = indices(&|k| !floor(k) && reference[k].first_unresolved.is_some());
    let resolved_finite = indices(&|k| !floor(k) && reference[k].first_unresolved.is_none());
    let int = |v: f64| format!("{v:.0}");
    let detected_stop = indices(&|k| run(k, 0).detected);
    let unresolved_text = format!(
        "where the map collapses, from collision {} on (of {} it makes before the speeds underflow); where it \
         separates, at {} of {} e ({}), from collision {} on, of {} in all; the Stop detector filed an episode at \
         {} of these and at {} of the {} finite sequences whose times stay resolved. Stop episodes: the engine's \
         collisions when it stopped minus the map's first unresolved collision: {}",
        range_text(collapsing.iter().filter_map(|&k| unresolved(k)), int),
        range_text(collapsing.iter().filter_map(|&k| reference[k].count.map(|n| n as f64)), int),
        unresolved_finite.len(),
        grid.len() - collapsing.len(),
        e_ranges(&grid, &unresolved_finite),
        range_text(unresolved_finite.iter().filter_map(|&k| unresolved(k)), int),
        range_text(unresolved_finite.iter().filter_map(|&k| reference[k].count.map(|n| n as f64)), int),
        unresolved_finite.iter().filter(|&&k| run(k, 0).detected).count(),
        resolved_finite.iter().filter(|&&k| run(k, 0).detected).count(),
        resolved_finite.len(),
        range_text(
            detected_stop.iter().filter_map(|&k| unresolved(k).map(|u| run(k, 0).pairs as f64 - u)),
            |v| format!("{v:+.0}")
        ),
    );

    let mut tc_lines = String::new();
    for (r, &response) in responses.iter().enumerate().skip(1) {
        let firsts: Vec<bool> = (0..grid.len()).filter_map(|k| run(k, r).first_episode.map(|p| p.2)).collect();
        writeln!(
            tc_lines,
            "- Engine, {}: {}; classes: {}; the first episode of a run was taken over by the TC rule at {} of {} e \
             (round-off ended it at the others); {} episodes and {} TC collisions in all, {} TC collisions per run.",
            response_name(response),
            verdicts(r)?,
            count_classes(r),
            firsts.iter().filter(|&&x| x).count(),
            firsts.len(),
            episodes_of(r),
            tc_of(r),
            range_text((0..grid.len()).map(|k| run(k, r).tc_collisions as f64), |v| format!("{v:.0}")),
        )?;
    }

    writeln!(tables, "## (a) Three disks on a line\n")?;
    writeln!(
        tables,
        "{} values of e (step 0.001 from 0.01 to 0.5, step 0.00002 from 0.071 to 0.0725); run length {run_end} s; \
         wall collisions in all runs: {walls}. e_c = 7 − 4√3 = {:.6}; {near_total} values of e lie within \
         {NEAR_E_C} of it, {far_total} farther. The detector's verdict is \"collapse\" when an episode was filed \
         (with Stop the run stops at it); the map's is \"collapse\" when it ends on underflow and \"finite\" when \
         the disks separate.\n\n\
         - f64 1D map: ends on underflow (final relative speeds below 1e-290 v) up to e = {map_last_floor:.5}; the disks \
         separate from e = {map_first_sep:.5} on.\n\
         - Engine, TC off (Stop): disks not separated at the end up to e = {stop_last_nonsep:.5}; separated from \
         e = {stop_first_sep:.5} on. Classes: {}.\n\
         - Engine, TC off (Stop): {}.\n\
         - Stop episodes: {} accumulating collisions of the first disk; estimated accumulation time against the \
         map's last collision (where the map collapses), relative difference {accumulation_error}.\n\
         {tc_lines}\
         - The map's collision times stop advancing in f64 (an interval of zero or below the resolution of t): \
         {unresolved_text}.\n\
         - Engine (Stop) collision count ≠ map where the map separates and no episode was detected: {}.\n",
        grid.len(),
        e_c(),
        count_classes(0),
        verdicts(0)?,
        range_text(stop_episodes.iter().map(|(_, p)| p.0 as f64), |v| format!("{v:.0}")),
        if mismatches.is_empty() { "none".to_string() } else { mismatches.join("; ") }
    )?;
    writeln!(
        tables,
        "Table: disk–disk collisions (for TC: TC collisions; how the run ended; episode ✓/✗: whether an episode \
         was detected, ✓ where the verdict agrees with the map, ✗ where not). The rows are a selection; the \
         lists above give every e where a verdict disagrees.\n"
    )?;
    writeln!(
        tables,
        "| e | f64 1D map | TC off (Stop) | TC contact fraction 1e-9 | TC contact fraction 1e-6 | TC contact fraction 1e-3 |"
    )?;
    writeln!(tables, "| --- | --- | --- | --- | --- | --- |")?;
    let shown = [
        0.01, 0.011, 0.03, 0.031, 0.05, 0.06, 0.068, 0.07, 0.071, 0.0714, 0.0716, 0.0717, 0.07178, 0.0718, 0.07182,
        0.0719, 0.072, 0.0725, 0.073, 0.075, 0.08, 0.09, 0.1, 0.15, 0.2, 0.3, 0.305, 0.306, 0.4, 0.5,
    ];
    let rows: Vec<usize> = shown
        .iter()
        .map(|&e| grid.iter().position(|&g| (g - e).abs() < 1e-9).context("grid point"))
        .collect::<Result<_>>()?;
    for k in rows {
        let rf = &reference[k];
        let cell = |r: usize| {
            let x = run(k, r);
            let verdict = format!(
                "{} {}",
                if x.detected { "episode" } else { "no episode" },
                if agrees(k, r) { "✓" } else { "✗" }
            );
            if r >= 1 {
                format!("{} ({}; {}; {verdict})", x.pairs, x.tc_collisions, three_class(x))
            } else {
                format!("{} ({}; {verdict})", x.pairs, three_class(x))
            }
        };
        writeln!(
            tables,
            "| {} | {} ({}) | {} | {} | {} | {} |",
            short(grid[k]),
            rf.count.map_or("∞".to_string(), |n| n.to_string()),
            if floor(k) { "round-off floor" } else { "separated" },
            cell(0),
            cell(1),
            cell(2),
            cell(3)
        )?;
    }
    writeln!(tables)?;

    // Figure: collisions against e, over the whole grid and across e_c.
    let pick = |r: usize, class: &'static str| -> Vec<(f64, f64)> {
        grid.iter()
            .enumerate()
            .filter(|&(k, _)| class.is_empty() || three_class(run(k, r)) == class)
            .map(|(k, &e)| (e, run(k, r).pairs as f64))
            .collect()
    };
    let disagreeing = |r: usize| -> Vec<(f64, f64)> {
        grid.iter().enumerate().filter(|&(k, _)| !agrees(k, r)).map(|(k, &e)| (e, run(k, r).pairs as f64)).collect()
    };
    let ymax =
        runs.iter().map(|r| r.pairs).chain(reference.iter().filter_map(|r| r.count)).max().unwrap_or(10) as f64 * 2.0;
    let map_points: Vec<(f64, f64)> =
        grid.iter().zip(&reference).filter_map(|(&e, r)| r.count.map(|n| (e, n as f64))).collect();
    let colors = [RED, GREEN_DARK, GREY, ORANGE];
    let series = || {
        let mut s = vec![
            Series::new("f64 1D map (no engine)", BLACK, Style::Line, map_points.clone()),
            Series::new("TC off: separated", BLUE, Style::Points, pick(0, "separated")),
            Series::new("TC off: ended on round-off, not separated", PURPLE, Style::Points, pick(0, "round-off floor")),
            Series::new("TC off: collapse detected (run stopped)", RED, Style::Cross, pick(0, "collapse detected")),
            Series::new("TC on, contact fraction 1e-9", GREEN_DARK, Style::Hollow, pick(1, "")),
            Series::new("TC on, contact fraction 1e-6", GREY, Style::Hollow, pick(2, "")),
            Series::new("TC on, contact fraction 1e-3", ORANGE, Style::Hollow, pick(3, "")),
        ];
        for (r, (&response, &color)) in responses.iter().zip(&colors).enumerate() {
            let points = disagreeing(r);
            if !points.is_empty() {
                let label = format!("{}: episode verdict ≠ map", response_name(response));
                s.push(Series::new(&label, color, Style::Diamond, points));
            }
        }
        s.push(Series::new("e_c = 7 - 4√3", GREY, Style::Dashed, vec![(e_c(), 1.0), (e_c(), ymax)]));
        s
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
    ColumnConfig { response: CollapseResponse::Tc { contact_fraction: 1e-9 }, resting: false },
    ColumnConfig { response: CollapseResponse::Tc { contact_fraction: 1e-9 }, resting: true },
    ColumnConfig { response: CollapseResponse::Tc { contact_fraction: 1e-3 }, resting: true },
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
    /// For a pinned stop: the disk the stop names and the gap between it and the plate at the
    /// stop (centre height above the plate surface minus d/2, in d).
    pinned: Option<(usize, f64)>,
}

impl ColumnRun {
    fn rate(&self) -> f64 {
        self.report.counters.collisions() as f64 / (self.job.n as f64 * self.cycles.max(1e-300))
    }
}

fn column_scene(base: &Scene, job: &ColumnJob) -> Scene {
    let mut scene = base.clone();
    let Drive::Sine { frequency_hz, .. } = base.drive else { panic!("the column scene has a Sine drive") };
    scene.drive = Drive::Sine { frequency_hz, gamma: job.gamma };
    scene.restitution = Restitution::Constant(job.e);
    scene.collapse.response = Some(job.config.response);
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
    match &r.report.stop {
        Stop::Collapse(ep) => format!(
            "collapse at {:.3} cyc, disk {} z = {:.2} d ({} disk{})",
            r.cycles,
            ep.disks[0],
            ep.z_d,
            ep.disks.len(),
            if ep.disks.len() == 1 { "" } else { "s" }
        ),
        Stop::Completed => format!("completes, {rate:.0}/disk/cyc"),
        Stop::EventBudget(_) => format!("budget at {:.3} cyc, {rate:.2e}/disk/cyc", r.cycles),
        Stop::Pinned { .. } => {
            let (disk, gap) = r.pinned.expect("a pinned run has its disk");
            let gap = if gap == 0.0 { "0".to_string() } else { format!("{gap:.0e}") };
            format!("pinned at {:.3} cyc, disk {disk}, gap {gap} d", r.cycles)
        }
        Stop::Stalled { .. } => format!("stalled at {:.4} cyc", r.cycles),
        other => format!("{} at {:.3} cyc", outcome(other), r.cycles),
    }
}

/// "a–b" of the smallest and largest value (one value when they agree at this precision).
fn range_text(values: impl IntoIterator<Item = f64>, fmt: impl Fn(f64) -> String) -> String {
    let (lo, hi) = values.into_iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if lo > hi {
        return "–".into();
    }
    let (a, b) = (fmt(lo), fmt(hi));
    if a == b { a } else { format!("{a} to {b}") }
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
    let Drive::Sine { frequency_hz, .. } = base.drive else { unreachable!() };
    let d = base.disks.diameter_m;
    let runs = parallel_map(&jobs, |job| {
        let scene = column_scene(&base, job);
        let report = simulate(&scene, &Options::default(), &mut Silent);
        let cycles = report.simulated_time / period;
        let pinned = match report.stop {
            Stop::Pinned { disk, time, .. } => {
                let plate = SineDrive::from_gamma(frequency_hz, job.gamma, scene.gravity_m_s2).height(time);
                Some((disk, (report.final_state[disk].0.y - plate) / d - 0.5))
            }
            _ => None,
        };
        ColumnRun { job: *job, report, cycles, pinned }
    });

    let budget = base.run.max_events.unwrap_or(0);
    let mut csv = String::from(
        "config,N,gamma,e,outcome,cycles_reached,events,collisions,collisions_per_disk_per_cycle,receding,landings,\
         takeoffs,episodes,tc_collisions,first_episode_cycles,first_episode_disk,first_episode_z_d,pinned_disk,\
         pinned_gap_d,max_overlap_d\n",
    );
    for r in &runs {
        let ep = r.report.collapse.first.as_ref();
        let c = &r.report.counters;
        writeln!(
            csv,
            "{},{},{},{},{},{:.6},{},{},{:.6e},{},{},{},{},{},{},{},{},{},{},{:.3e}",
            csv_field(&r.job.config.name()),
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
            r.pinned.map_or(String::new(), |p| p.0.to_string()),
            r.pinned.map_or(String::new(), |p| format!("{:.3e}", p.1)),
            r.report.max_overlap_d,
        )?;
    }
    check_csv("column.csv", &csv)?;
    std::fs::write(out.join("column.csv"), csv)?;

    // How the runs ended, by configuration; every outcome that occurs gets a column.
    let present: Vec<&str> =
        OUTCOMES.iter().copied().filter(|&k| runs.iter().any(|r| outcome(&r.report.stop) == k)).collect();
    let count = |config: Option<ColumnConfig>, kind: &str| {
        runs.iter().filter(|r| config.is_none_or(|c| r.job.config == c) && outcome(&r.report.stop) == kind).count()
    };
    writeln!(
        tables,
        "## (b) Column on a vibrated plate\n\nf = {frequency_hz} Hz, {} cycles at most, budget {budget} events per run; \
         disk 0 is the bottom one (the column keeps its order: the box is too narrow to pass). Rates are \
         collisions per disk per cycle over the simulated time. For a pinned run: the disk named by the stop and \
         its gap to the plate at the stop (centre height above the plate surface minus d/2).\n",
        base.run.cycles,
    )?;
    writeln!(
        tables,
        "| configuration | {} | all | runs with an episode | episodes | TC collisions |",
        present.join(" | ")
    )?;
    writeln!(tables, "| --- |{} --- | --- | --- | --- |", " --- |".repeat(present.len()))?;
    for config in COLUMN_CONFIGS.iter().map(Some).chain([None]) {
        let cells: Vec<String> = present.iter().map(|k| count(config.copied(), k).to_string()).collect();
        let these: Vec<&ColumnRun> = runs.iter().filter(|r| config.is_none_or(|c| r.job.config == *c)).collect();
        writeln!(
            tables,
            "| {} | {} | {} | {} | {} | {} |",
            config.map_or("all".to_string(), |c| c.name()),
            cells.join(" | "),
            these.len(),
            these.iter().filter(|r| r.report.collapse.episodes > 0).count(),
            these.iter().map(|r| r.report.collapse.episodes).sum::<u64>(),
            these.iter().map(|r| r.report.collapse.tc_collisions).sum::<u64>(),
        )?;
    }
    let pinned: Vec<&ColumnRun> = runs.iter().filter(|r| r.pinned.is_some()).collect();
    let mut pinned_disks: Vec<usize> = pinned.iter().filter_map(|r| r.pinned.map(|p| p.0)).collect();
    pinned_disks.sort_unstable();
    pinned_disks.dedup();
    writeln!(
        tables,
        "\nPinned runs: {} of {}; the stop names disk(s) {}; gap to the plate at the stop {} d; \
         {} events; {} cycles. Landings on the plate before the stop (all disks) in the pinned runs with \
         resting contact on: {}.\n",
        pinned.len(),
        runs.len(),
        pinned_disks.iter().map(|k| k.to_string()).collect::<Vec<_>>().join(", "),
        range_text(pinned.iter().map(|r| r.pinned.map_or(0.0, |p| p.1)), |v| format!("{v:.1e}")),
        range_text(pinned.iter().map(|r| r.report.counters.total as f64), |v| format!("{v:.0}")),
        range_text(pinned.iter().map(|r| r.cycles), |v| format!("{v:.4}")),
        range_text(
            pinned.iter().filter(|r| r.job.config.resting).map(|r| r.report.counters.landing as f64),
            |v| format!("{v:.0}")
        ),
    )?;
    // The runs that used up their budget, and how much of the TC runs the rule made elastic.
    let budget_runs: Vec<&ColumnRun> = runs.iter().filter(|r| matches!(r.report.stop, Stop::EventBudget(_))).collect();
    let tc_share =
        |r: &ColumnRun| 100.0 * r.report.collapse.tc_collisions as f64 / r.report.counters.collisions().max(1) as f64;
    let tc_completed: Vec<&ColumnRun> = runs
        .iter()
        .filter(|r| {
            matches!(r.job.config.response, CollapseResponse::Tc { .. }) && outcome(&r.report.stop) == "completed"
        })
        .collect();
    writeln!(
        tables,
        "Budget runs: {} of {}; TC collisions {} % of their collisions; stopped at {} cycles. Runs with TC on that \
         complete: {}; TC collisions {} % of their collisions.\n",
        budget_runs.len(),
        runs.len(),
        range_text(budget_runs.iter().map(|r| tc_share(r)), |v| format!("{v:.2}")),
        range_text(budget_runs.iter().map(|r| r.cycles), |v| format!("{v:.3}")),
        tc_completed.len(),
        range_text(tc_completed.iter().map(|r| tc_share(r)), |v| format!("{v:.2}")),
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

    // Figure: how far each run got, and how it ended. Colour: Γ; marker: the outcome. Every
    // outcome has a marker, and the figure is checked to show every run.
    let colors = [BLUE, RED, GREEN_DARK];
    let marker = |kind: &str| match kind {
        "completed" => Style::Points,
        "collapse" => Style::Cross,
        "pinned" => Style::Triangle,
        "budget" => Style::Hollow,
        "stalled" => Style::Square,
        "crowded" => Style::Diamond,
        _ => Style::Plus,
    };
    let y_range = (1e-5, 3.0 * base.run.cycles);
    let mut panels = Vec::new();
    let mut drawn = 0;
    for (row, &config) in COLUMN_CONFIGS.iter().enumerate() {
        for &n in &COLUMN_NS {
            let mut series = Vec::new();
            let first = row == 0 && n == COLUMN_NS[0];
            for (gi, &gamma) in COLUMN_GAMMAS.iter().enumerate() {
                for kind in OUTCOMES {
                    let points: Vec<(f64, f64)> = runs
                        .iter()
                        .filter(|r| {
                            r.job.n == n
                                && r.job.gamma == gamma
                                && r.job.config == config
                                && outcome(&r.report.stop) == kind
                        })
                        // Spread the Γ values a little so that markers do not hide each other.
                        .map(|r| (r.job.e + 0.015 * (gi as f64 - 1.0), r.cycles.clamp(y_range.0, y_range.1)))
                        .collect();
                    drawn += points.len();
                    series.push(Series::new("", colors[gi], marker(kind), points));
                }
            }
            if first {
                for (gi, &gamma) in COLUMN_GAMMAS.iter().enumerate() {
                    series.push(Series::new(&format!("Γ = {gamma}"), colors[gi], Style::Line, vec![]));
                }
                for kind in &present {
                    series.push(Series::new(
                        &format!("{kind} ({} runs)", count(None, kind)),
                        BLACK,
                        marker(kind),
                        vec![],
                    ));
                }
            }
            panels.push(Panel {
                title: format!("{}, N = {n}", config.name()),
                x_label: "restitution e".into(),
                y_label: "cycles simulated".into(),
                x: (0.2, 1.0),
                y: y_range,
                log_x: false,
                log_y: true,
                legend: SeriesLabelPosition::LowerRight,
                series,
            });
        }
    }
    anyhow::ensure!(drawn == runs.len(), "the column figure shows {drawn} of {} runs", runs.len());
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
    /// (disk–disk collisions, energy dissipated so far in J, time in s).
    samples: Vec<(u64, f64, f64)>,
    initial: Option<InitialFrame>,
}

/// The first frame: time, positions and velocities.
struct InitialFrame {
    time: f64,
    positions: Vec<(f64, f64)>,
    velocities: Vec<Vec2>,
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
            self.initial = Some(InitialFrame {
                time: frame.time,
                positions: frame.positions.iter().map(|p| (p.x, p.y)).collect(),
                velocities: frame.velocities.to_vec(),
            });
        }
    }
}

/// Centre-of-mass velocity and the kinetic energy in the centre-of-mass frame (J) of disks of
/// mass `m`.
fn centre_of_mass(velocities: &[Vec2], m: f64) -> (Vec2, f64) {
    let v_cm = velocities.iter().sum::<Vec2>() / velocities.len() as f64;
    let thermal = 0.5 * m * velocities.iter().map(|v| (v - v_cm).norm_squared()).sum::<f64>();
    (v_cm, thermal)
}

struct GasRun {
    e: f64,
    response: CollapseResponse,
    report: Report,
    cooling: Cooling,
    /// Centre-of-mass velocity of the initial state (m/s), conserved without walls.
    v_cm: Vec2,
    /// ½ M V_cm² and the thermal energy E0 − ½ M V_cm² of the initial state, in J.
    e_cm: f64,
    e_th0: f64,
}

impl GasRun {
    fn new(e: f64, response: CollapseResponse, report: Report, cooling: Cooling, mass: f64) -> Result<Self> {
        let initial = cooling.initial.as_ref().context("a frame")?;
        anyhow::ensure!(initial.time == 0.0, "the first frame is at t = {} s, not 0", initial.time);
        let (v_cm, _) = centre_of_mass(&initial.velocities, mass);
        let e_cm = 0.5 * mass * initial.velocities.len() as f64 * v_cm.norm_squared();
        let e_th0 = report.ledger.initial_j - e_cm;
        Ok(GasRun { e, response, report, cooling, v_cm, e_cm, e_th0 })
    }
    fn tau(&self, pairs: u64) -> f64 {
        2.0 * pairs as f64 / self.report.disks as f64
    }
    /// Total energy over E0 after `dissipated` J.
    fn total(&self, dissipated: f64) -> f64 {
        (self.report.ledger.initial_j - dissipated) / self.report.ledger.initial_j
    }
    /// Thermal (peculiar) energy over its initial value after `dissipated` J.
    fn thermal(&self, dissipated: f64) -> f64 {
        (self.report.ledger.initial_j - dissipated - self.e_cm) / self.e_th0
    }
    /// Haff's law at τ: exp(−(1 − e²)τ/2).
    fn haff(&self, tau: f64) -> f64 {
        (-(1.0 - self.e * self.e) * tau / 2.0).exp()
    }
    /// (τ, E_th/E_th0) while E_th/E_th0 is above the resolution of E0 − D.
    fn thermal_curve(&self) -> Vec<(f64, f64)> {
        self.cooling
            .samples
            .iter()
            .map(|&(p, d, _)| (self.tau(p), self.thermal(d)))
            .take_while(|&(_, r)| r > 1e-13)
            .collect::<Vec<_>>()
            .thin(1500)
    }
    /// (τ, E/E0), the total energy, centre-of-mass part included.
    fn total_curve(&self) -> Vec<(f64, f64)> {
        self.cooling.samples.iter().map(|&(p, d, _)| (self.tau(p), self.total(d))).collect::<Vec<_>>().thin(1500)
    }
    /// (t, E_th/E_th0), the same samples against time.
    fn thermal_in_time(&self) -> Vec<(f64, f64)> {
        self.cooling
            .samples
            .iter()
            .map(|&(_, d, t)| (t, self.thermal(d)))
            .take_while(|&(_, r)| r > 1e-13)
            .collect::<Vec<_>>()
            .thin(1500)
    }
    /// The initial collision rate per disk ω0, measured over the first τ ≈ 2 (1/s).
    fn initial_rate(&self) -> f64 {
        let &(p, _, t) = self.cooling.samples.iter().find(|s| self.tau(s.0) >= 2.0).unwrap_or(&(0, 0.0, 1.0));
        self.tau(p) / t
    }
    /// The first sample at which E_th/E_th0 differs from Haff's law by more than a factor 2
    /// (either way): (τ, E_th/E_th0, Haff).
    fn departure(&self) -> Option<(f64, f64, f64)> {
        self.cooling.samples.iter().map(|&(p, d, _)| (self.tau(p), self.thermal(d))).find_map(|(tau, r)| {
            let h = self.haff(tau);
            (r > 2.0 * h || r < 0.5 * h).then_some((tau, r, h))
        })
    }
    /// E_th/E_th0 at the first sample with τ ≥ `tau`, if the run got there.
    fn thermal_at(&self, tau: f64) -> Option<f64> {
        self.cooling.samples.iter().find(|s| self.tau(s.0) >= tau).map(|&(_, d, _)| self.thermal(d))
    }
    /// The check from the final state: |V_cm(end) − V_cm(0)| / |V_cm(0)| and E_th/E_th0
    /// computed from the final velocities in their centre-of-mass frame.
    fn final_check(&self, mass: f64) -> (f64, f64) {
        let velocities: Vec<Vec2> = self.report.final_state.iter().map(|s| s.1).collect();
        let (v_cm, thermal) = centre_of_mass(&velocities, mass);
        ((v_cm - self.v_cm).norm() / self.v_cm.norm(), thermal / self.e_th0)
    }
}

/// Keeps at most about `max` evenly spaced points of a curve, and its last point.
trait Thin {
    fn thin(self, max: usize) -> Self;
}

impl<T: Copy + PartialEq> Thin for Vec<T> {
    fn thin(self, max: usize) -> Self {
        let step = self.len().div_ceil(max).max(1);
        let last = self.last().copied();
        let mut out: Vec<T> = self.into_iter().step_by(step).collect();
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

/// The container of a scene in words, from its sides and bottom.
fn box_text(scene: &Scene) -> String {
    let (w, h) = (scene.container.width_d, scene.container.height_d);
    match (scene.container.sides, scene.bottom) {
        (Sides::Periodic, Bottom::Periodic) => {
            format!("{w} d × {h} d fully periodic box (`sides: Periodic`, `bottom: Periodic`: no walls, bottom or lid)")
        }
        (Sides::Periodic, Bottom::Flat) => {
            format!("{w} d × {h} d box, periodic in x (`sides: Periodic`) with a flat bottom and a lid")
        }
        (Sides::Walls, Bottom::Periodic) => {
            format!("{w} d × {h} d box with side walls (`sides: Walls`), periodic in z (`bottom: Periodic`)")
        }
        (Sides::Walls, Bottom::Flat) => {
            format!("{w} d × {h} d box with walls on all four sides (`sides: Walls`, `bottom: Flat`, a lid)")
        }
        (_, Bottom::Structured { .. }) => format!("{w} d × {h} d box with a structured bottom (`bottom: Structured`)"),
    }
}

fn cooling_gas(out: &Path, tables: &mut String) -> Result<()> {
    let base = load("scenarios/collapse-cooling-gas.ron", COOLING_GAS)?;
    let n = base.disks.count;
    let d = base.disks.diameter_m;
    let mass = base.disks.mass_kg;
    let width = base.container.width_d * d;
    let responses = [CollapseResponse::Stop, tc(1e-9)];
    let jobs: Vec<(f64, CollapseResponse)> =
        responses.iter().flat_map(|&r| GAS_ES.iter().map(move |&e| (e, r))).collect();
    let runs = parallel_map(&jobs, |&(e, response)| {
        let mut scene = base.clone();
        scene.restitution = Restitution::Constant(e);
        scene.collapse.response = Some(response);
        let mut cooling = Cooling::new((n / 20) as u64);
        let report = simulate(&scene, &Options::default(), &mut cooling);
        GasRun::new(e, response, report, cooling, mass)
    })
    .into_iter()
    .collect::<Result<Vec<_>>>()?;

    let cell_d = 5.0;
    let first = runs[0].cooling.initial.as_ref().context("a frame at t = 0")?;
    let initial_positions = first.positions.clone();
    let initial_dispersion = cell_count_dispersion(&initial_positions, width, cell_d * d);
    // The initial state is the same in every run (same seed): one V_cm, E_cm/E0.
    let r0 = &runs[0];
    let e0 = r0.report.ledger.initial_j;
    let frame_kinetic = 0.5 * mass * first.velocities.iter().map(|v| v.norm_squared()).sum::<f64>();
    anyhow::ensure!(
        runs.iter().all(|r| r.v_cm == r0.v_cm && r.report.ledger.initial_j == e0),
        "the runs start from different states"
    );

    let mut csv = String::from("response,e,tau,time_s,energy_ratio,thermal_ratio\n");
    for r in &runs {
        for &(p, dis, t) in &r.cooling.samples.clone().thin(1500) {
            writeln!(
                csv,
                "{},{},{:.3},{t:.6e},{:.6e},{:.6e}",
                csv_field(&response_name(r.response)),
                r.e,
                r.tau(p),
                r.total(dis),
                r.thermal(dis)
            )?;
        }
    }
    check_csv("cooling-gas-energy.csv", &csv)?;
    std::fs::write(out.join("cooling-gas-energy.csv"), csv)?;

    writeln!(
        tables,
        "## (c) Freely cooling gas\n\nN = {n}, {}, area fraction {:.3}, budget {} events per run. \
         τ = 2 × (disk–disk collisions) / N. Dispersion = variance / mean of the counts in {cell_d} d × {cell_d} d \
         cells ({:.0} disks per cell on average); initial state: {initial_dispersion:.3}.\n\n\
         Initial state (the same in every run): centre-of-mass velocity V_cm = ({:.4e}, {:.4e}) m/s, \
         |V_cm| = {:.4e} m/s = {:.2} d/s; ½ M V_cm² / E0 = {:.4e}. E0 from the ledger and from the \
         initial frame's velocities agree to {:.1e} (relative). The thermal (peculiar) energy is \
         E_th = E − ½ M V_cm² with E = E0 − (compensated sum of the dissipation of every collision) and V_cm \
         from the initial state; it is checked at the end against the final velocities (table below).\n",
        box_text(&base),
        n as f64 * std::f64::consts::PI / 4.0 / (base.container.width_d * base.container.height_d),
        base.run.max_events.unwrap_or(0),
        n as f64 / (base.container.width_d / cell_d).powi(2),
        r0.v_cm.x,
        r0.v_cm.y,
        r0.v_cm.norm(),
        r0.v_cm.norm() / d,
        r0.e_cm / e0,
        (frame_kinetic - e0).abs() / e0,
    )?;
    writeln!(
        tables,
        "| e | TC off: outcome | τ at stop | t at stop (s) | where (x, z in d) | disks in the episode | E_th/E_th0 at stop | \
         TC on: τ reached | episodes | TC collisions | wall / disk–disk collisions | cell crossings / events | dispersion at end |"
    )?;
    writeln!(tables, "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")?;
    let mut summary = Vec::new();
    for (k, &e) in GAS_ES.iter().enumerate() {
        let (off, on) = (&runs[k], &runs[GAS_ES.len() + k]);
        let on_final: Vec<(f64, f64)> = on.report.final_state.iter().map(|(p, _, _)| (p.x, p.y)).collect();
        let dispersion = cell_count_dispersion(&on_final, width, cell_d * d);
        let tau_on = on.tau(on.cooling.pairs);
        let (where_, members) = match &off.report.stop {
            Stop::Collapse(ep) => (format!("({:.1}, {:.1})", ep.x_d, ep.z_d), ep.disks.len().to_string()),
            _ => ("–".into(), "–".into()),
        };
        writeln!(
            tables,
            "| {e} | {} | {:.1} | {:.4} | {where_} | {members} | {:.3e} | {tau_on:.1} ({}) | {} | {} | {:.4} | {:.3} | {dispersion:.2} |",
            outcome(&off.report.stop),
            off.tau(off.cooling.pairs),
            off.report.simulated_time,
            off.thermal(off.cooling.dissipated),
            outcome(&on.report.stop),
            on.report.collapse.episodes,
            on.report.collapse.tc_collisions,
            on.cooling.walls as f64 / on.cooling.pairs.max(1) as f64,
            on.report.counters.cell_crossing as f64 / on.report.counters.total as f64,
        )?;
        summary.push((e, off.tau(off.cooling.pairs), matches!(off.report.stop, Stop::Collapse(_)), dispersion));
    }
    writeln!(
        tables,
        "\nEnergy at the end of the TC runs, and where E_th/E_th0 first differs from Haff's law \
         exp(−(1−e²)τ/2) by more than a factor 2 (samples every Δτ = {:.1}). ω0: collision rate per disk over the \
         first τ = 2, for Haff's law in time (1 + t/t0)⁻², t0 = 4/((1−e²)ω0).\n",
        2.0 * (n / 20) as f64 / n as f64
    )?;
    writeln!(
        tables,
        "| e | τ at end | E/E0 at end | E_th/E_th0 at end | the same from the final velocities | Haff at that τ | \
         V_cm change, end vs start (relative) | departs from Haff at τ | E_th/E_th0 there | Haff there | ω0 (1/s) |"
    )?;
    writeln!(tables, "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")?;
    for on in &runs[GAS_ES.len()..] {
        let tau = on.tau(on.cooling.pairs);
        let (dv, thermal_final) = on.final_check(mass);
        let dep = on.departure();
        writeln!(
            tables,
            "| {} | {tau:.1} | {:.4e} | {:.3e} | {thermal_final:.3e} | {:.2e} | {dv:.1e} | {} | {} | {} | {:.1} |",
            on.e,
            on.total(on.cooling.dissipated),
            on.thermal(on.cooling.dissipated),
            on.haff(tau),
            dep.map_or("–".into(), |x| format!("{:.1}", x.0)),
            dep.map_or("–".into(), |x| format!("{:.2e}", x.1)),
            dep.map_or("–".into(), |x| format!("{:.2e}", x.2)),
            on.initial_rate(),
        )?;
    }
    let taus = [5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 300.0];
    writeln!(
        tables,
        "\nE_th/E_th0 of the TC runs at given τ (Haff's law in brackets; – where the run did not get there).\n"
    )?;
    writeln!(tables, "| e | {} |", taus.iter().map(|t| format!("τ = {t}")).collect::<Vec<_>>().join(" | "))?;
    writeln!(tables, "|{}", " --- |".repeat(taus.len() + 1))?;
    for on in &runs[GAS_ES.len()..] {
        let cells: Vec<String> = taus
            .iter()
            .map(|&t| on.thermal_at(t).map_or("–".into(), |r| format!("{r:.2e} ({:.1e})", on.haff(t))))
            .collect();
        writeln!(tables, "| {} | {} |", on.e, cells.join(" | "))?;
    }
    writeln!(tables)?;

    // Thermal energy against collisions per disk (two ranges) and against time.
    let colors = [RED, ORANGE, GREEN_DARK, BLUE, PURPLE];
    let tau_max = runs.iter().flat_map(|r| r.thermal_curve().last().map(|p| p.0)).fold(1.0, f64::max);
    let mut tau_series = Vec::new();
    let mut time_series = Vec::new();
    let mut t_max: f64 = 1.0;
    for (k, &e) in GAS_ES.iter().enumerate() {
        let on = &runs[GAS_ES.len() + k];
        tau_series.push(Series::new(&format!("e = {e}, TC on"), colors[k], Style::Line, on.thermal_curve()));
        tau_series.push(Series::new(
            "",
            colors[k],
            Style::Dashed,
            (0..=400).map(|i| tau_max * i as f64 / 400.0).map(|t| (t, on.haff(t))).collect(),
        ));
        let off = &runs[k];
        if matches!(off.report.stop, Stop::Collapse(_)) {
            tau_series.push(Series::new(
                "",
                colors[k],
                Style::Cross,
                vec![(off.tau(off.cooling.pairs), off.thermal(off.cooling.dissipated))],
            ));
        }
        // Haff in time: E_th/E_th0 = (1 + t/t0)^-2 with t0 = 4 / ((1 − e²) ω0), ω0 measured.
        let t0 = 4.0 / ((1.0 - e * e) * on.initial_rate());
        let curve = on.thermal_in_time();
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
        y_label: "E_th / E_th0".into(),
        x: (0.0, x_max),
        y: (1e-13, 1.5),
        log_x: false,
        log_y: true,
        legend: SeriesLabelPosition::UpperRight,
        series,
    };
    let mut whole: Vec<Series> = tau_series.iter().cloned().map(Series::unlabelled).collect();
    let k09 = GAS_ES.iter().position(|&g| g == 0.9).context("e = 0.9")?;
    whole.push(Series::new(
        "total E/E0 (e = 0.9), with ½MV_cm²: not Haff's quantity",
        GREY,
        Style::Line,
        runs[GAS_ES.len() + k09].total_curve(),
    ));
    let panels = [
        energy_panel(
            format!("Freely cooling gas, N = {n}: thermal energy against collisions per disk, τ ≤ 150"),
            150.0,
            tau_series,
        ),
        energy_panel("the same, whole runs".into(), tau_max * 1.02, whole),
        Panel {
            title: "the same against time".into(),
            x_label: "time t (s)".into(),
            y_label: "E_th / E_th0".into(),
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
    let mut panels =
        vec![snapshot(format!("initial state (dispersion {initial_dispersion:.2})"), initial_positions, BLACK)];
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
    Square,
    Diamond,
    Plus,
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

/// The outline of a square, diamond or plus marker centred on the pixel `c`.
fn marker_path(style: Style, c: (i32, i32), color: RGBColor) -> PathElement<(i32, i32)> {
    let (x, y) = c;
    let r = 5;
    let points = match style {
        Style::Square => vec![(x - r, y - r), (x + r, y - r), (x + r, y + r), (x - r, y + r), (x - r, y - r)],
        Style::Diamond => vec![(x, y - r - 1), (x + r + 1, y), (x, y + r + 1), (x - r - 1, y), (x, y - r - 1)],
        // A plus: down the middle, then across (the path retraces to the centre).
        _ => vec![(x, y - r - 1), (x, y + r + 1), (x, y), (x - r - 1, y), (x + r + 1, y)],
    };
    PathElement::new(points, color.stroke_width(2))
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
            Style::Square | Style::Diamond | Style::Plus => {
                chart.draw_series(points.into_iter().map(|q| EmptyElement::at(q) + marker_path(s.style, (0, 0), color)))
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
                    Style::Square | Style::Diamond | Style::Plus => marker_path(style, (lx + 10, ly), color).into_dyn(),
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
