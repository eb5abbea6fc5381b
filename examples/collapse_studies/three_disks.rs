//! (a) Three disks on a line: the engine with and without TC against the f64 one-dimensional
//! collision map, on a grid of e across the three-particle threshold e_c.

use super::{GREEN_DARK, GREY, ORANGE, PURPLE, check_csv, load, outcome, parallel_map, range_text, response_name, tc};
use anyhow::{Context, Result};
use plotters::prelude::{BLACK, BLUE, RED};
use std::fmt::Write as _;
use std::path::Path;
use vibrobed::event::engine::Stop;
use vibrobed::event::{Options, simulate};
use vibrobed::observer::{CollisionEvent, CollisionKind, Observer};
use vibrobed::output::plot::panels::{Axis, Panel, Series, Style, save};
use vibrobed::scene::Scene;
use vibrobed::scene::model::{CollapseResponse, Placement, Restitution};

const THREE_DISKS: &str = include_str!("../../scenarios/collapse-three-disks.ron");

/// The known three-particle threshold of McNamara & Young (1992).
fn e_c() -> f64 {
    7.0 - 4.0 * 3f64.sqrt()
}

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
    let detected = report.scheme.collapse.episodes > 0 || matches!(report.scheme.stop, Stop::Collapse(_));
    let first_episode = match (&report.scheme.stop, &report.scheme.collapse.first) {
        (_, Some(ep)) | (Stop::Collapse(ep), None) => Some((ep.collisions, ep.accumulation_s, ep.regularised)),
        _ => None,
    };
    ThreeDiskRun {
        closing,
        gap_d,
        receding: report.scheme.counters.receding,
        pairs: counter.pairs,
        walls: counter.walls,
        stop: report.scheme.stop,
        separated,
        tc_collisions: report.scheme.collapse.tc_collisions,
        episodes: report.scheme.collapse.episodes,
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

/// Runs the study: `three-disks.csv`, its figure and section (a) of the tables.
pub fn run(out: &Path, tables: &mut String) -> Result<()> {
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
    let panel = |title: &str, x: (f64, f64), series: Vec<Series>| {
        Panel::new(title, Axis::linear("restitution e", x), Axis::log("disk-disk collisions", (1.0, ymax)), series)
    };
    let panels = [
        panel("Three disks on a line: disk-disk collisions until the run ends", (0.0, 0.5), series()),
        panel("the same across e_c", (0.0709, 0.0726), series().into_iter().map(Series::unlabelled).collect()),
    ];
    save(&out.join("three-disks"), (1100, 1100), (2, 1), &panels)?;
    Ok(())
}
