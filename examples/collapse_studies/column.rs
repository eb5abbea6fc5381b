//! (b) A column of disks on a vibrated plate: how far each run gets and how it ends, over Γ, e,
//! the number of disks and five collapse configurations.

use super::{GREEN_DARK, OUTCOMES, check_csv, csv_field, load, outcome, parallel_map, range_text, response_name};
use anyhow::Result;
use plotters::prelude::{BLACK, BLUE, RED, SeriesLabelPosition};
use std::fmt::Write as _;
use std::path::Path;
use vibrobed::event::engine::Stop;
use vibrobed::event::{Options, Report, simulate};
use vibrobed::observer::Silent;
use vibrobed::output::plot::panels::{Axis, Panel, Series, Style, save};
use vibrobed::physics::drive::{Drive as _, SineDrive};
use vibrobed::scene::Scene;
use vibrobed::scene::model::{CollapseResponse, DiskStart, Drive, Placement, Restitution};

const COLUMN: &str = include_str!("../../scenarios/collapse-column.ron");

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
        self.report.scheme.counters.collisions() as f64 / (self.job.n as f64 * self.cycles.max(1e-300))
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
    match &r.report.scheme.stop {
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

/// Runs the study: `column.csv`, its figure and section (b) of the tables.
pub fn run(out: &Path, tables: &mut String) -> Result<()> {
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
        let pinned = match report.scheme.stop {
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
        let ep = r.report.scheme.collapse.first.as_ref();
        let c = &r.report.scheme.counters;
        writeln!(
            csv,
            "{},{},{},{},{},{:.6},{},{},{:.6e},{},{},{},{},{},{},{},{},{},{},{:.3e}",
            csv_field(&r.job.config.name()),
            r.job.n,
            r.job.gamma,
            r.job.e,
            outcome(&r.report.scheme.stop),
            r.cycles,
            c.total,
            c.collisions(),
            r.rate(),
            c.receding,
            c.landing,
            c.takeoff,
            r.report.scheme.collapse.episodes,
            r.report.scheme.collapse.tc_collisions,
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
        OUTCOMES.iter().copied().filter(|&k| runs.iter().any(|r| outcome(&r.report.scheme.stop) == k)).collect();
    let count = |config: Option<ColumnConfig>, kind: &str| {
        runs.iter()
            .filter(|r| config.is_none_or(|c| r.job.config == c) && outcome(&r.report.scheme.stop) == kind)
            .count()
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
            these.iter().filter(|r| r.report.scheme.collapse.episodes > 0).count(),
            these.iter().map(|r| r.report.scheme.collapse.episodes).sum::<u64>(),
            these.iter().map(|r| r.report.scheme.collapse.tc_collisions).sum::<u64>(),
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
        range_text(pinned.iter().map(|r| r.report.scheme.counters.total as f64), |v| format!("{v:.0}")),
        range_text(pinned.iter().map(|r| r.cycles), |v| format!("{v:.4}")),
        range_text(
            pinned.iter().filter(|r| r.job.config.resting).map(|r| r.report.scheme.counters.landing as f64),
            |v| format!("{v:.0}")
        ),
    )?;
    // The runs that used up their budget, and how much of the TC runs the rule made elastic.
    let budget_runs: Vec<&ColumnRun> =
        runs.iter().filter(|r| matches!(r.report.scheme.stop, Stop::EventBudget(_))).collect();
    let tc_share = |r: &ColumnRun| {
        100.0 * r.report.scheme.collapse.tc_collisions as f64 / r.report.scheme.counters.collisions().max(1) as f64
    };
    let tc_completed: Vec<&ColumnRun> = runs
        .iter()
        .filter(|r| {
            matches!(r.job.config.response, CollapseResponse::Tc { .. })
                && outcome(&r.report.scheme.stop) == "completed"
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
                                && outcome(&r.report.scheme.stop) == kind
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
            let (x, y) = (Axis::linear("restitution e", (0.2, 1.0)), Axis::log("cycles simulated", y_range));
            panels.push(
                Panel::new(format!("{}, N = {n}", config.name()), x, y, series).legend(SeriesLabelPosition::LowerRight),
            );
        }
    }
    anyhow::ensure!(drawn == runs.len(), "the column figure shows {drawn} of {} runs", runs.len());
    save(&out.join("column"), (1500, 2000), (COLUMN_CONFIGS.len(), COLUMN_NS.len()), &panels)?;
    Ok(())
}
