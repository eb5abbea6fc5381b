//! `vibrobed analyze TRAJ [--scene SCENE] [--set PATH=VALUE] [--out DIR] [--format xyz|lammps]
//! [--vertical y|z] [--length-unit m|d|X] [--time-unit s|tau|X] [--timestep DT]
//! [--time-origin T0] [--max-phase-offset F]`: the paper's statistics of any simulator's
//! trajectory (see `crate::analyze`), written as a run writes them, so that `vibrobed plot`
//! draws it.

use super::{CliError, ResourceArgs, say};
use crate::analyze::report::AnalysisSummary;
use crate::analyze::source::{Format, Reader};
use crate::analyze::units::{LengthUnit, TimeUnit, Units};
use crate::analyze::{self, Options};
use crate::output::directory::PendingDirectory;
use crate::output::run_files::write_run;
use crate::output::summary::StatisticsSummary;
use crate::physics::effects::disk_properties;
use crate::trajectory::read::TrajectoryError;
use crate::trajectory::read::lammps::{LammpsOptions, VerticalAxis};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// Arguments of `vibrobed analyze`.
#[derive(Debug, clap::Args)]
pub struct AnalyzeArgs {
    /// The trajectory: vibrobed's trajectory.xyz or trajectory.lammpstrj, or a LAMMPS `dump
    /// custom` (id, x, y or z, vx, vy or vz; optionally omega or angmom, radius or diameter, mass).
    #[arg(value_name = "TRAJ")]
    pub trajectory: PathBuf,
    /// The scene whose container, drive, sampling and statistics options apply (default: the
    /// scene.ron beside TRAJ, as a run writes it).
    #[arg(long, value_name = "SCENE")]
    pub scene: Option<PathBuf>,
    /// Override a field of the scene by its path, e.g. `--set run.transient_cycles=10`.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub overrides: Vec<String>,
    /// The resource limits.
    #[command(flatten)]
    pub resources: ResourceArgs,
    /// Output directory (default: out/analyze-SCENE-NAME).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace an existing output directory.
    #[arg(long)]
    pub force: bool,
    /// The file's format (default: from its first line).
    #[arg(long, value_enum)]
    pub format: Option<Format>,
    /// The vertical axis of a LAMMPS dump: y (a 2D run) or z (disks moving in x–z).
    #[arg(long, value_enum)]
    pub vertical: Option<VerticalAxis>,
    /// The trajectory's unit of length: m, d (the scene's diameter) or a number of metres.
    #[arg(long, value_name = "UNIT", default_value = "m")]
    pub length_unit: LengthUnit,
    /// The trajectory's unit of time: s, tau (√(d/g) of the scene) or a number of seconds.
    #[arg(long, value_name = "UNIT", default_value = "s")]
    pub time_unit: TimeUnit,
    /// Time per LAMMPS TIMESTEP in the trajectory's unit (frame time = TIMESTEP × DT); without
    /// it a dump's `ITEM: TIME`, or vibrobed's own frame numbering.
    #[arg(long, value_name = "DT")]
    pub timestep: Option<f64>,
    /// The trajectory's time at the scene's t = 0 (its plate at z_p = 0 moving up), in the
    /// trajectory's unit: the scene's time is the file's less this (e.g. T/4 for LAMMPS's
    /// `wiggle`, which moves a wall as A − A cos 2πt/T).
    #[arg(long, value_name = "T0", default_value_t = 0.0, allow_negative_numbers = true)]
    pub time_origin: f64,
    /// Largest distance of a frame's time from the scene's sampling grid, in frame spacings;
    /// a frame further off is refused (0.5 bins every frame to its nearest phase).
    #[arg(long, value_name = "F", default_value_t = 1e-3)]
    pub max_phase_offset: f64,
}

impl From<TrajectoryError> for CliError {
    fn from(error: TrajectoryError) -> Self {
        match error {
            TrajectoryError::Format { .. } => CliError::Input(error.to_string()),
            TrajectoryError::Io { .. } => CliError::Other(error.into()),
        }
    }
}

/// The scene file: `--scene`, or the scene.ron beside the trajectory.
fn scene_path(args: &AnalyzeArgs) -> Result<PathBuf, CliError> {
    if let Some(scene) = &args.scene {
        return Ok(scene.clone());
    }
    let beside = args.trajectory.parent().unwrap_or(Path::new(".")).join("scene.ron");
    if beside.is_file() {
        Ok(beside)
    } else {
        Err(CliError::Input(format!(
            "--scene: no scene given and no {} beside the trajectory (the scene says which container, drive and \
             sampling the statistics use)",
            beside.display()
        )))
    }
}

/// The checked options of the command line.
fn options_of(args: &AnalyzeArgs, scene: &crate::scene::Scene, format: Format) -> Result<Options, CliError> {
    if format == Format::Xyz && (args.timestep.is_some() || args.vertical.is_some()) {
        return Err(CliError::Input("--timestep and --vertical are for LAMMPS dumps".into()));
    }
    if let Some(dt) = args.timestep.filter(|dt| !(dt.is_finite() && *dt > 0.0)) {
        return Err(CliError::Input(format!("--timestep: a positive number of time units, not {dt}")));
    }
    if !args.time_origin.is_finite() {
        return Err(CliError::Input(format!("--time-origin: a finite time, not {}", args.time_origin)));
    }
    if !(0.0..=0.5).contains(&args.max_phase_offset) {
        return Err(CliError::Input(format!(
            "--max-phase-offset: a fraction of the frame spacing from 0 to 0.5, not {}",
            args.max_phase_offset
        )));
    }
    let units = Units::new(args.length_unit, args.time_unit, scene.disks.diameter_m, scene.gravity_m_s2)
        .map_err(CliError::Input)?;
    Ok(Options {
        units,
        timestep: args.timestep,
        time_origin: args.time_origin,
        max_phase_offset: args.max_phase_offset,
    })
}

/// Analyses the trajectory and writes the run files.
pub fn analyze(args: &AnalyzeArgs) -> Result<(), CliError> {
    let path = scene_path(args)?;
    let scene = crate::scene::load::load_scene_unplaced(Some(&path), &args.overrides, &args.resources.limits())?;
    let format = match args.format {
        Some(format) => format,
        None => Format::detect(&args.trajectory)?,
    };
    let options = options_of(args, &scene, format)?;
    let properties = disk_properties(&scene);
    // A disk's I = q m r²; without rotation in the scene, that of a uniform disk.
    let inertia_factor = if properties.inertia > 0.0 {
        properties.inertia / (properties.mass * properties.radius * properties.radius)
    } else {
        0.5
    };
    let lammps = LammpsOptions { vertical: args.vertical.unwrap_or(VerticalAxis::Y), inertia_factor };
    let mut reader = Reader::open(&args.trajectory, format, lammps)?;
    let target = args.out.clone().unwrap_or_else(|| PathBuf::from("out").join(format!("analyze-{}", scene.name)));
    let directory = PendingDirectory::create(&target, args.force)?;
    let interrupted = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        // Registration fails only for forbidden signals, which these are not.
        let _ = signal_hook::flag::register(signal, Arc::clone(&interrupted));
    }
    let bar = ProgressBar::new_spinner();
    bar.set_style(ProgressStyle::with_template("{spinner} analyze: {pos} frames ({elapsed})").expect("valid template"));
    let started = Instant::now();
    let mut each = |frames: u64| {
        bar.set_position(frames);
        if interrupted.load(Ordering::Relaxed) {
            Err(CliError::Stopped("interrupted: nothing written".into()))
        } else {
            Ok(())
        }
    };
    let analysed = analyze::analyze(&mut reader, &scene, &options, &mut each);
    bar.finish_and_clear();
    let (stats, tally) = analysed?;
    let wall_time_s = started.elapsed().as_secs_f64();
    if stats.frames() == 0 {
        return Err(CliError::Input(format!(
            "{}: none of its {} frames is at or after the end of the scene's transient (t = {} s): nothing to analyse",
            args.trajectory.display(),
            tally.frames_read,
            crate::physics::effects::Schedule::of(&scene).first_frame
        )));
    }
    let summary = AnalysisSummary {
        scheme: "trajectory",
        scene: scene.name.clone(),
        trajectory: args.trajectory.display().to_string(),
        format: format.name(),
        units: options.units,
        wall_time_s,
        warnings: tally.warnings(&scene),
        tally,
        statistics: StatisticsSummary::of(&stats),
    };
    for warning in &summary.warnings {
        eprintln!("warning: {warning}");
    }
    write_run(directory.path(), &scene, &summary, &stats)?;
    say(describe(&summary));
    let written = directory.commit()?;
    say(format!("wrote {}", written.display()));
    Ok(())
}

/// One line saying what the analysis found.
fn describe(summary: &AnalysisSummary) -> String {
    let wavelength = |w: Option<f64>| w.map_or("none".to_string(), |w| format!("{w:.1} d"));
    let s = &summary.statistics;
    let t = &summary.tally;
    format!(
        "{}: {} of {} frames analysed ({} before the transient) in {:.2} s ({:.0} frames/s), t = {} to {} s, \
         largest phase offset {:.2e} of a frame spacing: λ {} (C_xx) / {} (spectrum){}",
        summary.trajectory,
        s.frames,
        t.frames_read,
        t.frames_before_transient,
        summary.wall_time_s,
        s.frames as f64 / summary.wall_time_s.max(1e-9),
        t.first_time_s.unwrap_or(f64::NAN),
        t.last_time_s.unwrap_or(f64::NAN),
        t.max_phase_offset,
        wavelength(s.wavelength_d),
        wavelength(s.wavelength_fft_d),
        s.wavelength_above_d.map_or(String::new(), |w| format!(" / {} (C_xx above the bumps)", wavelength(w))),
    )
}
