//! `vibrobed movie`: the frames of a run's `trajectory.xyz` drawn into an animated GIF. Two
//! streaming passes over the file: the first checks it, counts the frames drawn and fixes the
//! colour range and the view (the container over its whole excursion); the second draws.

pub mod color;
pub mod encode;
pub mod output;
pub mod render;
pub mod select;

use crate::output::plot::draw::register_font;
use crate::physics::boundary::structure_of;
use crate::predict::profile::Profile;
use crate::scene::model::Scene;
use crate::trajectory::read::{TrajectoryError, TrajectoryFrame, XyzReader};
use color::{ColorBy, ColorScale, RangeScan};
use encode::{GifWriter, Palette};
use plotters::prelude::*;
use render::{Layout, Scenery};
use select::Window;
use std::path::Path;

/// A movie that cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum MovieError {
    /// Bad input (exit code 2).
    #[error("{0}")]
    Input(String),
    /// Stopped by SIGINT or SIGTERM.
    #[error("interrupted")]
    Interrupted,
    /// Anything else.
    #[error(transparent)]
    Other(#[from] anyhow::Error),
}

impl From<TrajectoryError> for MovieError {
    fn from(error: TrajectoryError) -> Self {
        match error {
            TrajectoryError::Format { .. } => MovieError::Input(error.to_string()),
            TrajectoryError::Io { .. } => MovieError::Other(error.into()),
        }
    }
}

/// How a movie is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// The frames drawn.
    pub window: Window,
    /// What the disks' colours show.
    pub color: ColorBy,
    /// Image width in px.
    pub width_px: u32,
    /// Frames per second asked for.
    pub fps: u32,
}

/// How long each frame shows, in hundredths of a second (GIF's unit): round(100 / fps), at
/// least 1; the movie plays at 100 / that frames per second (25 → 4, exact; 30 → 3, 33.3).
pub fn delay_hundredths(fps: u32) -> u32 {
    (100.0 / f64::from(fps.max(1))).round().max(1.0) as u32
}

/// What the first pass found.
#[derive(Debug, Clone, PartialEq)]
pub struct Scan {
    /// Frames drawn.
    pub frames: u64,
    /// The colour scale, fixed over the movie.
    pub scale: ColorScale,
    /// The container's width in m.
    pub width: f64,
    /// Lowest bottom and highest lid over the frames drawn, in m.
    pub ys: (f64, f64),
}

/// Relative difference allowed between the scene's container and the trajectory's.
const SAME: f64 = 1e-9;

/// The first pass over `path`: checks every frame's header (and that its container is
/// `scene`'s), counts the frames `options` select and, reading only their disks, finds their
/// colour range and extent. No frame selected
/// is bad input.
pub fn scan(path: &Path, scene: &Scene, options: &Options) -> Result<Scan, MovieError> {
    let d = scene.disks.diameter_m;
    let (w, h) = (scene.container.width_d * d, scene.container.height_d * d);
    let mut reader = XyzReader::open(path)?;
    let mut frame = TrajectoryFrame::default();
    let mut selector = options.window.selector();
    let mut range = RangeScan::new(options.color);
    let (mut frames, mut all, mut span, mut ys) =
        (0, 0, (f64::INFINITY, f64::NEG_INFINITY), (f64::INFINITY, f64::NEG_INFINITY));
    while let Some(taken) = reader.next_frame_where(&mut frame, &mut |f| selector.takes(f.time))? {
        all += 1;
        span = (span.0.min(frame.time), span.1.max(frame.time));
        if (frame.width - w).abs() > SAME * w || (frame.height - h).abs() > SAME * h {
            return Err(MovieError::Input(format!(
                "{}: frame {} (t = {} s): the container, {} m × {} m, is not the scene's, {w} m × {h} m",
                path.display(),
                frame.frame,
                frame.time,
                frame.width,
                frame.height
            )));
        }
        if taken {
            frames += 1;
            range.add(&frame);
            ys = (ys.0.min(frame.origin_y), ys.1.max(frame.origin_y + frame.height));
        }
    }
    if all == 0 {
        return Err(MovieError::Input(format!("{} holds no frames", path.display())));
    }
    if frames == 0 {
        let Window { from, to, .. } = options.window;
        return Err(MovieError::Input(format!(
            "no frame between --from {from} and --to {to} s: the {all} frames of {} span {} … {} s",
            path.display(),
            span.0,
            span.1
        )));
    }
    if !(ys.1 - ys.0).is_finite() {
        return Err(MovieError::Input(format!("{}: the container's positions are out of range", path.display())));
    }
    Ok(Scan { frames, scale: range.scale(), width: w, ys })
}

/// The second pass: draws the frames `options` select from `path` into the GIF at `out` (an
/// existing file, truncated), calling `each` after every frame (it may stop the movie); returns
/// the frames drawn.
pub fn render(
    path: &Path,
    scene: &Scene,
    scan: &Scan,
    options: &Options,
    out: &Path,
    each: &mut dyn FnMut() -> Result<(), MovieError>,
) -> Result<u64, MovieError> {
    register_font();
    let scenery = Scenery {
        layout: Layout::new(options.width_px, scan.width, scan.ys),
        scale: scan.scale,
        profile: structure_of(scene).map(|shape| Profile::new(shape, scan.width)),
        frequency: 1.0 / scene.drive.period_s(),
    };
    let size = scenery.layout.size;
    let mut gif = GifWriter::create(out, size, delay_hundredths(options.fps), Palette::new(&scan.scale))?;
    let mut rgb = vec![0; 3 * size.0 as usize * size.1 as usize];
    let mut reader = XyzReader::open(path)?;
    let mut frame = TrajectoryFrame::default();
    let mut selector = options.window.selector();
    let mut drawn = 0;
    while let Some(taken) = reader.next_frame_where(&mut frame, &mut |f| selector.takes(f.time))? {
        if taken {
            let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
            scenery.draw(&root, &frame).map_err(|e| MovieError::Other(anyhow::anyhow!(e)))?;
            drop(root);
            gif.push(&rgb).map_err(|e| MovieError::Other(anyhow::anyhow!("writing {}: {e}", out.display())))?;
            drawn += 1;
            each()?;
        }
    }
    gif.finish(out)?;
    Ok(drawn)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delays_are_rounded_hundredths() {
        assert_eq!(delay_hundredths(25), 4);
        assert_eq!(delay_hundredths(30), 3);
        assert_eq!(delay_hundredths(50), 2);
        assert_eq!(delay_hundredths(1), 100);
        assert_eq!(delay_hundredths(0), 100);
    }
}
