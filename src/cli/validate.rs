//! `vibrobed validate`: run a scene with the event scheme and with the time-driven scheme at
//! several steps, from the same initial state, and tabulate how far the step scheme is from
//! the event scheme (terminal + DIR/validate.csv; each run's files in DIR/event, DIR/step-DT).
//! Event runs with other seeds (`--seeds`) give the statistical noise floor of the distances.

use super::compare::{
    ComparisonArgs, refuse_duplicates, refuse_early_stops, reseeded, scheme_columns, simulate_once, write_run_dir,
};
use super::run::{check_dt_for, checked_dt, describe};
use super::session::Scheme;
use super::{CliError, SceneArgs, say};
use crate::output::summary::Summary;
use crate::plan::RunPlan;
use crate::stats::profiles::Profiles;
use anyhow::Context;
use std::fmt::Write as _;

/// Arguments of `vibrobed validate`.
#[derive(Debug, clap::Args)]
pub struct ValidateArgs {
    #[command(flatten)]
    /// The scene and overrides.
    pub scene: SceneArgs,
    /// Time steps of the step scheme in s, comma-separated (e.g. `1e-5,5e-6,2e-6`).
    #[arg(long, value_name = "A,B,C", value_delimiter = ',', required = true)]
    pub dt: Vec<f64>,
    #[command(flatten)]
    /// The seeds of the noise floor and the output directory.
    pub runs: ComparisonArgs,
}

/// One row of the table.
struct Row {
    summary: Summary,
    seed: u64,
    /// Relative L2 distances of the area-fraction and temperature profiles from the event run.
    density_l2: Option<f64>,
    temperature_l2: Option<f64>,
}

const HEADER: &str = "scheme,seed,dt_s,wall_time_s,steps_or_events,collisions,density_l2_rel,temperature_l2_rel,\
                      wavelength_d,wavelength_fft_d,max_overlap_d,overlapping_pairs,unprocessed_contacts,stopped";

impl Row {
    fn csv(&self) -> String {
        let s = &self.summary;
        let option = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.6e}"));
        let (dt, work, overlapping, unprocessed) = scheme_columns(s, |dt| format!("{dt:e}"), "");
        format!(
            "{},{},{dt},{:.3},{work},{},{},{},{},{},{:.3e},{overlapping},{unprocessed},\"{}\"",
            s.scheme,
            self.seed,
            s.wall_time_s,
            s.collisions,
            option(self.density_l2),
            option(self.temperature_l2),
            option(s.statistics.wavelength_d),
            option(s.statistics.wavelength_fft_d),
            s.max_overlap_d,
            s.stopped.replace('"', "'"),
        )
    }
}

/// Runs the comparison and writes its table.
pub fn validate(args: &ValidateArgs) -> Result<(), CliError> {
    let steps = args.dt.iter().map(|&dt| checked_dt(dt)).collect::<Result<Vec<_>, _>>()?;
    refuse_duplicates("--dt", &steps)?;
    refuse_duplicates("--seeds", &args.runs.seeds)?;
    let (scene, valid) = args.scene.load()?;
    let plan = RunPlan::new(&scene, valid.initial);
    // Each seed's scene is checked (its random placement may not fit) and planned once.
    let reseeded = reseeded(&scene, &args.runs.seeds, &args.scene.limits())?;
    for &dt in &steps {
        check_dt_for(dt, &scene)?;
    }
    let directory = args.runs.open("validate", &scene)?;

    let simulate = |scene, plan, scheme, label: &str| simulate_once("validate", scene, plan, scheme, label, None);
    let (event, event_stats) = simulate(&scene, &plan, Scheme::Event { full_checks: false }, "event")?;
    eprintln!("{}", describe(&event));
    write_run_dir(&directory, "event", &scene, &event, &event_stats)?;
    let reference = Profiles::of(&event_stats.fields());
    let mut rows = vec![Row { summary: event, seed: scene.seed, density_l2: Some(0.0), temperature_l2: Some(0.0) }];
    for (reseeded, reseeded_plan) in &reseeded {
        let seed = reseeded.seed;
        let label = format!("event, seed {seed}");
        let (summary, stats) = simulate(reseeded, reseeded_plan, Scheme::Event { full_checks: false }, &label)?;
        eprintln!("{} (seed {seed})", describe(&summary));
        write_run_dir(&directory, &format!("event-seed-{seed}"), reseeded, &summary, &stats)?;
        let profiles = Profiles::of(&stats.fields());
        rows.push(Row {
            summary,
            seed,
            density_l2: profiles.area_fraction_distance(&reference),
            temperature_l2: profiles.temperature_distance(&reference),
        });
    }
    for dt in steps {
        let (summary, stats) = simulate(&scene, &plan, Scheme::Step { dt }, &format!("step dt = {dt:e} s"))?;
        for warning in &summary.warnings {
            eprintln!("warning (dt = {dt:e} s): {warning}");
        }
        eprintln!("{}", describe(&summary));
        write_run_dir(&directory, &format!("step-{dt:e}"), &scene, &summary, &stats)?;
        let profiles = Profiles::of(&stats.fields());
        rows.push(Row {
            summary,
            seed: scene.seed,
            density_l2: profiles.area_fraction_distance(&reference),
            temperature_l2: profiles.temperature_distance(&reference),
        });
    }
    let mut csv = String::from(HEADER);
    csv.push('\n');
    for row in &rows {
        let _ = writeln!(csv, "{}", row.csv());
    }
    std::fs::write(directory.path().join("validate.csv"), &csv).context("writing validate.csv")?;
    let written = directory.commit()?;
    say(table(&rows).trim_end());
    say(format!("wrote {}", written.join("validate.csv").display()));
    refuse_early_stops(rows.iter().map(|row| (format!("{} (seed {})", row.summary.scheme, row.seed), &row.summary)))
}

/// The table for the terminal.
fn table(rows: &[Row]) -> String {
    let option = |v: Option<f64>, digits: usize| v.map_or("-".to_string(), |v| format!("{v:.digits$}"));
    let mut out = format!(
        "{:<6} {:>5} {:>9} {:>9} {:>12} {:>11} {:>9} {:>9} {:>7} {:>7} {:>10} {:>10} {:>11}\n",
        "scheme",
        "seed",
        "dt (s)",
        "wall (s)",
        "steps/events",
        "collisions",
        "Δν L2",
        "ΔT L2",
        "λ (d)",
        "λfft",
        "overlap d",
        "overlaps",
        "unprocessed"
    );
    for row in rows {
        let s = &row.summary;
        let (dt, work, overlapping, unprocessed) = scheme_columns(s, |dt| format!("{dt:.1e}"), "-");
        let _ = writeln!(
            out,
            "{:<6} {:>5} {dt:>9} {:>9.2} {work:>12} {:>11} {:>9} {:>9} {:>7} {:>7} {:>10.2e} {overlapping:>10} {unprocessed:>11}",
            s.scheme,
            row.seed,
            s.wall_time_s,
            s.collisions,
            option(row.density_l2, 4),
            option(row.temperature_l2, 4),
            option(s.statistics.wavelength_d, 1),
            option(s.statistics.wavelength_fft_d, 1),
            s.max_overlap_d,
        );
    }
    out
}
