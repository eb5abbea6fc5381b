//! `vibrobed accuracy [SCENE] [--dt A,B] [--event-settings S,T] [--seeds S,T] [--out DIR]`: the
//! accuracy–cost frontier of both schemes. Every run starts from the same initial state; each
//! is timed (its simulation loop's wall time) and compared with the reference.
//!
//! - **Runs.** The reference: the event scheme with the scene's own settings (after `--set`),
//!   always run, in DIR/event. Then an event run per `--seeds` seed (DIR/event-seed-S), one per
//!   `--event-settings` setting (DIR/event-setting-K, K from 1 in the order given; see
//!   [`settings`] for the syntax: `+`-joined overrides of the fields under `resting` and
//!   `collapse`, applied after `--set`), and a step-scheme run per `--dt` (DIR/step-DT). Each
//!   run's own files are written as `vibrobed run` writes them.
//! - **Why that reference.** It is always defined, it is what `vibrobed run` and `validate`
//!   compute, and the seeds' noise floor is measured around it with the same settings. The
//!   engine's defaults are its tightest practical settings (a resting-contact threshold of
//!   1e-4 m/s, a bounce 2e-6 d high; the TC rule at 1e-9 of a disk's free time or the Hertz
//!   contact time of glass); a tighter setting given in `--event-settings` is measured against
//!   it like any other, and one within the noise floor says the reference is converged. To
//!   move the reference, `--set` its knobs (all runs then get them).
//! - **Errors against the reference** ([`errors`]): relative L2 distances of the ν, T and Ma
//!   profiles per (phase, layer), |Δλ| (λ from C_xx) in d, the mean distance of the shock
//!   fronts in d over the phases where both runs have one (and the count of phases where only
//!   one has), and per run its deepest overlap, energy-ledger error and (step) unprocessed
//!   contacts.
//! - **Noise floor.** The largest distance of an other-seed event run from the reference, per
//!   column; a run's fields are within it when its ν, T and Ma distances all are. The verdict
//!   printed ([`table::verdict`]): the largest dt from which on every step run is within it,
//!   and the ratio of its wall time to the reference's.
//! - **Closed forms** ([`exact`]): a scene of one disk on a flat sinusoidal plate with constant
//!   e < 1 and no horizontal motion (`scenarios/exact-resting.ron`, Γ < 1: at rest on the plate;
//!   `scenarios/exact-period1.ron`, the stable period-1 orbit) adds the column
//!   `exact_height_error_d`, the largest deviation of the disk's height from the closed form over
//!   the frames, and the figure shows that error instead of the field distances (which are
//!   degenerate for a lone disk: its pooled temperature is 0 up to round-off, so the relative
//!   ΔT and ΔMa compare round-off with round-off). Isolated collisions are exact in the step
//!   scheme too (it collides at the predicted contact time), so the period-1 orbit separates
//!   the schemes only by round-off; the resting disk, which the step scheme lets sink into the
//!   plate every step, is the case where they differ.
//! - **Output.** DIR/accuracy.csv (one row per run, [`table::HEADER`]), DIR/noise_floor.csv,
//!   DIR/accuracy.png and DIR/accuracy.svg ([`figure`]), written through a pending directory:
//!   nothing half-written. Bad input (a dt or seed or setting given twice, a seed equal to the
//!   scene's, a setting of another field, a bad value, a dt out of range) is exit 2 before any
//!   work, nothing written; a run that stops early makes it exit 3 after writing; interrupted,
//!   it writes nothing (it keeps no checkpoints).

mod errors;
pub mod exact;
mod figure;
pub mod settings;
mod table;

use super::compare::{ComparisonArgs, refuse_duplicates, refuse_early_stops, reseeded, simulate_once, write_run_dir};
use super::run::{check_dt_for, checked_dt, describe};
use super::session::Scheme;
use super::{CliError, SceneArgs, say};
use crate::observer::Observer;
use crate::output::plot::draw;
use crate::output::summary::Summary;
use crate::plan::RunPlan;
use crate::scene::model::Scene;
use crate::stats::Statistics;
use anyhow::Context;
use errors::{Distances, Measured, NoiseFloor};
use exact::{ClosedForm, Deviation};
use settings::Setting;
use table::Row;

/// Arguments of `vibrobed accuracy`.
#[derive(Debug, clap::Args)]
pub struct AccuracyArgs {
    #[command(flatten)]
    /// The scene and overrides (applied to every run).
    pub scene: SceneArgs,
    /// Time steps of the step scheme in s, comma-separated (e.g. `1e-5,5e-6,2e-6`).
    #[arg(long, value_name = "A,B,C", value_delimiter = ',')]
    pub dt: Vec<f64>,
    /// Settings of extra event runs, comma-separated; each `+`-joined `PATH=VALUE` overrides of
    /// fields under `resting` or `collapse` (e.g. `resting.speed_m_s=1e-3,resting.speed_m_s=1e-6`).
    #[arg(long = "event-settings", value_name = "SETTING,SETTING")]
    pub event_settings: Vec<String>,
    #[command(flatten)]
    /// The seeds of the noise floor (their distance from the reference) and the output directory.
    pub runs: ComparisonArgs,
}

/// One run to make: its directory name, what distinguishes it, its scene, plan and scheme.
struct Planned {
    label: String,
    setting: String,
    scene: Scene,
    plan: RunPlan,
    scheme: Scheme,
}

/// The scene of each setting (the `--set` overrides, then the setting's), checked like any
/// scene; a setting that leaves the scene as it is would be a second reference, and is refused.
fn setting_scenes(args: &AccuracyArgs, settings: &[Setting], reference: &Scene) -> Result<Vec<Planned>, CliError> {
    let mut planned = Vec::with_capacity(settings.len());
    for (k, setting) in settings.iter().enumerate() {
        let overrides: Vec<String> = args.scene.overrides.iter().chain(&setting.overrides).cloned().collect();
        let (scene, valid) =
            crate::scene::load_scene_with(args.scene.scene.as_deref(), &overrides, &args.scene.limits())
                .map_err(|e| CliError::Input(format!("--event-settings `{}`: {e}", setting.text)))?;
        if scene == *reference {
            return Err(CliError::Input(format!(
                "--event-settings `{}`: changes nothing, it is the scene's own setting (the reference run)",
                setting.text
            )));
        }
        let plan = RunPlan::new(&scene, valid.initial);
        let scheme = Scheme::Event { full_checks: false };
        planned.push(Planned {
            label: format!("event-setting-{}", k + 1),
            setting: setting.text.clone(),
            scene,
            plan,
            scheme,
        });
    }
    Ok(planned)
}

/// Runs the comparison and writes its table and figure.
pub fn accuracy(args: &AccuracyArgs) -> Result<(), CliError> {
    let steps = args.dt.iter().map(|&dt| checked_dt(dt)).collect::<Result<Vec<_>, _>>()?;
    refuse_duplicates("--dt", &steps)?;
    refuse_duplicates("--seeds", &args.runs.seeds)?;
    let settings = settings::parse(&args.event_settings)?;
    let (scene, valid) = args.scene.load()?;
    for &dt in &steps {
        check_dt_for(dt, &scene)?;
    }
    let event = Scheme::Event { full_checks: false };
    let mut runs = vec![Planned {
        label: "event".into(),
        setting: "scene".into(),
        plan: RunPlan::new(&scene, valid.initial.clone()),
        scene: scene.clone(),
        scheme: event,
    }];
    for (scene, plan) in reseeded(&scene, &args.runs.seeds, &args.scene.limits())? {
        let (label, setting) = (format!("event-seed-{}", scene.seed), format!("seed={}", scene.seed));
        runs.push(Planned { label, setting, scene, plan, scheme: event });
    }
    runs.extend(setting_scenes(args, &settings, &scene)?);
    for &dt in &steps {
        let plan = RunPlan::new(&scene, valid.initial.clone());
        runs.push(Planned {
            label: format!("step-{dt:e}"),
            setting: format!("dt={dt:e}"),
            scene: scene.clone(),
            plan,
            scheme: Scheme::Step { dt },
        });
    }
    let form = ClosedForm::of(&scene);
    let directory = args.runs.open("accuracy", &scene)?;

    let mut done: Vec<(Planned, Summary, Measured, Option<f64>)> = Vec::with_capacity(runs.len());
    for run in runs {
        let (summary, statistics, exact_d) = simulate(&run, form)?;
        for warning in &summary.warnings {
            eprintln!("warning ({}): {warning}", run.label);
        }
        eprintln!("{} [{}]", describe(&summary), run.label);
        write_run_dir(&directory, &run.label, &run.scene, &summary, &statistics)?;
        let measured = Measured::of(&summary, &statistics);
        done.push((run, summary, measured, exact_d));
    }
    let distances: Vec<Distances> = done.iter().map(|(_, _, m, _)| Distances::between(m, &done[0].2)).collect();
    let seed_distances: Vec<Distances> =
        done.iter().zip(&distances).filter(|((r, ..), _)| r.setting.starts_with("seed=")).map(|(_, d)| *d).collect();
    let floor = NoiseFloor::of(&seed_distances);
    let rows: Vec<Row> = done
        .into_iter()
        .zip(distances)
        .map(|((run, summary, _, exact_d), distances)| Row {
            label: run.label,
            setting: run.setting,
            seed: run.scene.seed,
            within: floor.fields_within(&distances),
            summary,
            distances,
            exact_d,
        })
        .collect();

    let dir = directory.path();
    std::fs::write(dir.join("accuracy.csv"), table::csv(&rows)).context("writing accuracy.csv")?;
    std::fs::write(dir.join("noise_floor.csv"), table::floor_csv(&floor)).context("writing noise_floor.csv")?;
    let floors = [floor.floor.area_fraction, floor.floor.temperature].map(|f| f.filter(|_| floor.seeds > 0));
    let figure = figure::AccuracyFigure::new(&scene.name, &rows, floors, form.as_ref().map(ClosedForm::name));
    draw::save(&dir.join("accuracy"), &figure).context("drawing accuracy.png and accuracy.svg")?;
    let written = directory.commit()?;

    if let Some(form) = form {
        say(format!("closed form: {} (exact d = largest deviation of the disk's height over the frames)", form.name()));
    }
    say(table::table(&rows, &floor, form.is_some()).trim_end());
    if let Some(verdict) = table::verdict(&rows, &floor) {
        say(verdict);
    }
    say(format!("wrote {} and accuracy.png, accuracy.svg", written.join("accuracy.csv").display()));
    refuse_early_stops(rows.iter().map(|row| (row.label.clone(), &row.summary)))
}

/// Simulates one run (watching its disk against the closed form, if any): its summary,
/// statistics and largest deviation in d.
fn simulate(run: &Planned, form: Option<ClosedForm>) -> Result<(Summary, Statistics, Option<f64>), CliError> {
    let label = match run.scheme {
        Scheme::Step { dt } => format!("step dt = {dt:e} s"),
        Scheme::Event { .. } => format!("event, {}", run.setting),
    };
    let mut deviation = form.map(Deviation::new);
    let watcher = deviation.as_mut().map(|d| d as &mut dyn Observer);
    let (summary, statistics) = simulate_once("accuracy", &run.scene, &run.plan, run.scheme, &label, watcher)?;
    let exact_d = deviation.filter(|d| d.frames > 0).map(|d| d.max_m / run.scene.disks.diameter_m);
    Ok((summary, statistics, exact_d))
}
