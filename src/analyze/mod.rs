//! `vibrobed analyze`: the paper's statistics for a trajectory written by any simulator (our
//! extended XYZ, LAMMPS `dump custom`), streamed frame by frame into the same [`Statistics`] a
//! run feeds, so that every table and figure of a run can be made for it.
//!
//! - The container, the drive, the sampling grid and the statistics' options come from the
//!   scene; only the disks come from the file. The plate's height and velocity at a frame are
//!   the drive's at the frame's time, as in a run.
//! - A frame's time is its `Time` (XYZ) or `ITEM: TIME` (LAMMPS), or `TIMESTEP` × `--timestep`,
//!   less `--time-origin`; or, for a LAMMPS dump with neither (vibrobed's own), the end of the
//!   transient plus `TIMESTEP` frame spacings: vibrobed numbers its dumps' frames so.
//! - Frames before the end of the scene's transient are skipped (counted); a frame further off
//!   the sampling grid than `max_phase_offset` frame spacings is refused, the largest offset
//!   is reported either way; frames must come in time order.
//! - Lengths, velocities and spins are scaled by the units; x is wrapped into the container
//!   with periodic sides; what does not fit the scene (a disk outside the container, radii or
//!   a container width not the scene's, a plate height not the drive's) is counted and warned
//!   about, never silently dropped.

pub mod report;
pub mod source;
pub mod units;

use crate::math::Vec2;
use crate::observer::{Frame, Observer};
use crate::physics::effects::{Schedule, plate_at};
use crate::scene::model::{Scene, Sides};
use crate::stats::Statistics;
use crate::trajectory::read::{TrajectoryError, TrajectoryFrame};
use report::Tally;
use source::{FileTime, Reader, Stamp};
use units::Units;

/// How frames are read and checked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// The trajectory's units.
    pub units: Units,
    /// Time per LAMMPS `TIMESTEP`, in the trajectory's unit (None: the file's times).
    pub timestep: Option<f64>,
    /// The trajectory's time (in its unit) at the scene's t = 0.
    pub time_origin: f64,
    /// Largest distance of a frame's time from the sampling grid, in frame spacings.
    pub max_phase_offset: f64,
}

/// Where the frames' times came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TimeSource {
    /// The file's times (XYZ `Time`, LAMMPS `ITEM: TIME`).
    File,
    /// `TIMESTEP` × `--timestep`.
    Timestep,
    /// vibrobed's numbering of its dumps: the end of the transient plus `TIMESTEP` frame spacings.
    FrameIndex,
}

/// A frame's time in s and where it came from.
fn time_of(stamp: &Stamp, options: &Options, schedule: &Schedule) -> (f64, TimeSource) {
    match (options.timestep, stamp.step, stamp.time) {
        (Some(dt), Some(step), _) => {
            ((step as f64 * dt - options.time_origin) * options.units.time_s, TimeSource::Timestep)
        }
        (_, _, FileTime::Time(t)) => ((t - options.time_origin) * options.units.time_s, TimeSource::File),
        (_, _, FileTime::Step(k)) => (schedule.grid_time(k), TimeSource::FrameIndex),
    }
}

/// Feeds every frame of `reader` at or after the end of the transient to statistics of
/// `scene`; `each(frames)` after each frame analysed (for progress, and to stop: an error
/// there ends the analysis). The statistics and what was counted along the way.
pub fn analyze<E: From<TrajectoryError>>(
    reader: &mut Reader,
    scene: &Scene,
    options: &Options,
    each: &mut dyn FnMut(u64) -> Result<(), E>,
) -> Result<(Statistics, Tally), E> {
    let schedule = Schedule::of(scene);
    let mut stats = Statistics::new(crate::plan::statistics_of(scene));
    let mut tally = Tally::default();
    let mut frame = TrajectoryFrame::default();
    let mut previous: Option<f64> = None;
    let spacing = schedule.frame_spacing;
    while let Some(stamp) = reader.next(&mut frame)? {
        let at = |message: String| reader.error_at(stamp.line, message);
        let (t, source) = time_of(&stamp, options, &schedule);
        match tally.time_from {
            None if source == TimeSource::FrameIndex && options.time_origin != 0.0 => {
                return Err(at("--time-origin needs the frames' times (`ITEM: TIME` or --timestep); this dump has \
                               only TIMESTEP, which vibrobed counts from the end of the transient"
                    .into())
                .into());
            }
            None => tally.time_from = Some(source),
            Some(first) if first != source => {
                return Err(
                    at(format!("this frame's time comes from {source:?}, the first frame's from {first:?}")).into()
                );
            }
            Some(_) => {}
        }
        if let Some(before) = previous.filter(|&before| t <= before) {
            return Err(at(format!("t = {t} s is not after the previous frame's t = {before} s")).into());
        }
        previous = Some(t);
        tally.frames_read += 1;
        if t < schedule.first_frame - options.max_phase_offset * spacing {
            tally.frames_before_transient += 1;
            continue;
        }
        let u = t / spacing;
        let offset = (u - u.round()).abs();
        if offset > options.max_phase_offset {
            return Err(at(format!(
                "t = {t} s is {offset:.3e} of a frame spacing ({spacing:e} s) off the sampling grid, more than \
                 --max-phase-offset {} (0.5 bins every frame to its nearest phase)",
                options.max_phase_offset
            ))
            .into());
        }
        tally.max_phase_offset = tally.max_phase_offset.max(offset);
        to_scene(&mut frame, options.units, scene);
        let (plate_height, plate_velocity) = plate_at(scene, t);
        tally.count(scene, &frame, &stamp, options.units, plate_height, t);
        stats.frame(&Frame {
            time: t,
            plate_height,
            plate_velocity,
            positions: &frame.positions,
            velocities: &frame.velocities,
            spins: &frame.spins,
        });
        each(stats.frames())?;
    }
    Ok((stats, tally))
}

/// Scales the frame's disks to SI and wraps x into the container when its sides are periodic.
fn to_scene(frame: &mut TrajectoryFrame, units: Units, scene: &Scene) {
    let (length, velocity) = (units.length_m, units.velocity_m_s());
    if length != 1.0 || velocity != 1.0 {
        frame.positions.iter_mut().for_each(|p| *p *= length);
        frame.velocities.iter_mut().for_each(|v| *v *= velocity);
        frame.radii.iter_mut().for_each(|r| *r *= length);
        frame.spins.iter_mut().for_each(|w| *w /= units.time_s);
    }
    if scene.container.sides == Sides::Periodic {
        let width = scene.container.width_d * scene.disks.diameter_m;
        for p in frame.positions.iter_mut().filter(|p| !(0.0..width).contains(&p.x)) {
            *p = Vec2::new(p.x.rem_euclid(width), p.y);
        }
    }
}
