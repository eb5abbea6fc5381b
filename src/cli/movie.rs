//! `vibrobed movie DIR [--out FILE] [--fps N] [--from T] [--to T] [--every K] [--color speed|spin]
//! [--width PX] [--force]`: the frames of DIR/trajectory.xyz as an animated GIF (see `movie`).

use super::CliError;
use crate::movie::color::ColorBy;
use crate::movie::output::{self, Partial};
use crate::movie::select::Window;
use crate::movie::{self as make, MovieError, Options};
use crate::scene::load::read_scene_str;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// Arguments of `vibrobed movie`.
#[derive(Debug, clap::Args)]
pub struct MovieArgs {
    /// A run directory with trajectory.xyz (`vibrobed run --set output.trajectory_every=1`) and
    /// scene.ron.
    #[arg(value_name = "DIR")]
    pub dir: PathBuf,
    /// The GIF written (default DIR/movie.gif); an existing file is replaced only with --force.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Frames per second, 1 to 50: GIF counts in hundredths of a second, so each frame shows
    /// round(100/N) of them (25 → 4, exact; 30 → 3, which plays at 33.3).
    #[arg(long, default_value_t = 25, value_parser = clap::value_parser!(u32).range(1..=50))]
    pub fps: u32,
    /// Earliest frame drawn, by its time in s (inclusive).
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub from: Option<f64>,
    /// Latest frame drawn, by its time in s (inclusive).
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub to: Option<f64>,
    /// Draw every K-th frame of the window.
    #[arg(long, value_name = "K", default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    pub every: u64,
    /// What the disks' colours show: speed |v| or spin ω.
    #[arg(long, value_enum, default_value_t = ColorBy::Speed)]
    pub color: ColorBy,
    /// Image width in px (the height follows from the container, at most 4000 px).
    #[arg(long, value_name = "PX", default_value_t = 800, value_parser = clap::value_parser!(u32).range(200..=4000))]
    pub width: u32,
    /// Replace an existing FILE (and a partial one left by a stopped movie).
    #[arg(long)]
    pub force: bool,
}

impl From<MovieError> for CliError {
    fn from(error: MovieError) -> Self {
        match error {
            MovieError::Input(message) => CliError::Input(message),
            MovieError::Interrupted => CliError::Stopped("interrupted: no movie written".into()),
            MovieError::Other(error) => CliError::Other(error),
        }
    }
}

/// Reads the run's scene.ron (its bottom and drive).
fn scene_of(dir: &Path) -> Result<crate::scene::Scene, CliError> {
    let path = dir.join("scene.ron");
    let text = std::fs::read_to_string(&path)
        .map_err(|e| CliError::Input(format!("{}: {e} (every run directory has one)", path.display())))?;
    Ok(read_scene_str(&path.display().to_string(), &text)?)
}

/// Makes the movie.
pub fn movie(args: &MovieArgs) -> Result<(), CliError> {
    let window = Window::new(args.from, args.to, args.every).map_err(CliError::Input)?;
    let options = Options { window, color: args.color, width_px: args.width, fps: args.fps };
    if !args.dir.is_dir() {
        return Err(CliError::Input(format!("{}: not a run directory", args.dir.display())));
    }
    let trajectory = args.dir.join(crate::trajectory::recorder::XYZ_FILE);
    if !trajectory.exists() {
        return Err(CliError::Input(format!(
            "{} does not exist: make one with `vibrobed run --set output.trajectory_every=1` (every frame)",
            trajectory.display()
        )));
    }
    let scene = scene_of(&args.dir)?;
    let out = args.out.clone().unwrap_or_else(|| args.dir.join("movie.gif"));
    output::check(&out, args.force)?;
    let same = |input: &Path| matches!((input.canonicalize(), out.canonicalize()), (Ok(a), Ok(b)) if a == b);
    if same(&trajectory) || same(&args.dir.join("scene.ron")) {
        return Err(CliError::Input(format!("--out {}: that is an input of the movie", out.display())));
    }
    let started = Instant::now();
    let scan = make::scan(&trajectory, &scene, &options)?;
    // From here on SIGINT and SIGTERM stop the movie at its next frame and remove the partial file.
    let interrupted = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        // Registration fails only for forbidden signals, which these are not.
        let _ = signal_hook::flag::register(signal, Arc::clone(&interrupted));
    }
    let partial = Partial::create(&out, args.force)?;
    let bar = ProgressBar::new(scan.frames);
    bar.set_style(
        ProgressStyle::with_template("{spinner} movie [{bar:40}] {pos}/{len} frames ({elapsed} elapsed, ~{eta} left)")
            .expect("valid template"),
    );
    let mut each = || {
        bar.inc(1);
        if interrupted.load(Ordering::Relaxed) { Err(MovieError::Interrupted) } else { Ok(()) }
    };
    let drawn = make::render(&trajectory, &scene, &scan, &options, partial.path(), &mut each);
    bar.finish_and_clear();
    let drawn = drawn?;
    let bytes = partial.commit()?;
    let seconds = started.elapsed().as_secs_f64();
    let (lo, hi) = scan.scale.range();
    super::say(format!(
        "rendered {drawn} frames in {seconds:.2} s ({:.1} ms/frame) into {} ({})",
        1e3 * seconds / drawn as f64,
        out.display(),
        crate::scene::budget::format_bytes(bytes as f64)
    ));
    super::say(format!(
        "colours: {} from {} to {} (the largest 99th percentile of a frame), {} fps",
        args.color.label(),
        crate::movie::render::short(lo),
        crate::movie::render::short(hi),
        100.0 / f64::from(make::delay_hundredths(args.fps))
    ));
    Ok(())
}
