//! What an analysis counted besides the statistics, the warnings it gives, and its
//! summary.json (the statistics' keys of a run's, `scheme: "trajectory"`).

use super::TimeSource;
use super::source::Stamp;
use super::units::Units;
use crate::output::summary::StatisticsSummary;
use crate::scene::model::{Bottom, Scene};
use crate::trajectory::read::TrajectoryFrame;
use serde::Serialize;

/// Relative deviation from the scene (radius, width) or plate height in d above which a warning is given.
const MISMATCH: f64 = 1e-6;

/// Counts over the frames of a trajectory (summary.json keys).
#[derive(Debug, Clone, Default, Serialize)]
pub struct Tally {
    /// Frames in the file.
    pub frames_read: u64,
    /// Frames before the end of the scene's transient, skipped.
    pub frames_before_transient: u64,
    /// Where the frames' times came from.
    pub time_from: Option<TimeSource>,
    /// Time of the first and of the last frame analysed, in s.
    pub first_time_s: Option<f64>,
    /// Time of the last frame analysed, in s.
    pub last_time_s: Option<f64>,
    /// Fewest and most disks in a frame analysed.
    pub disks_min: usize,
    /// Most disks in a frame analysed.
    pub disks_max: usize,
    /// Largest distance of a frame's time from the sampling grid, in frame spacings.
    pub max_phase_offset: f64,
    /// Disk positions (over all frames analysed) outside the container by more than a radius.
    pub disks_outside: u64,
    /// Frames analysed without spins (0 in snapshot.csv), and without radii.
    pub frames_without_spins: u64,
    /// Frames analysed without radii.
    pub frames_without_radii: u64,
    /// Largest |r − d/2| / (d/2) of a disk's radius in the file against the scene's.
    pub max_radius_deviation: f64,
    /// Largest |W_file − W| / W of the file's container width against the scene's.
    pub max_width_deviation: f64,
    /// Largest difference between the plate height a file states (XYZ) and the drive's, in d.
    pub max_plate_deviation_d: Option<f64>,
}

impl Tally {
    /// Counts frame `frame` (already in SI, at time `t` with the plate at `plate_height`).
    pub fn count(
        &mut self,
        scene: &Scene,
        frame: &TrajectoryFrame,
        stamp: &Stamp,
        units: Units,
        plate_height: f64,
        t: f64,
    ) {
        let d = scene.disks.diameter_m;
        let (width, height, r) = (scene.container.width_d * d, scene.container.height_d * d, d / 2.0);
        let n = frame.positions.len();
        let first = self.first_time_s.is_none();
        self.first_time_s.get_or_insert(t);
        self.last_time_s = Some(t);
        (self.disks_min, self.disks_max) = if first { (n, n) } else { (self.disks_min.min(n), self.disks_max.max(n)) };
        let bottomless = scene.bottom == Bottom::Periodic;
        let outside = |x: f64, y: f64| {
            x < -r || x > width + r || (!bottomless && (y < plate_height - r || y > plate_height + height + r))
        };
        self.disks_outside += frame.positions.iter().filter(|p| outside(p.x, p.y)).count() as u64;
        self.frames_without_spins += u64::from(!stamp.spins);
        self.frames_without_radii += u64::from(!stamp.radii);
        let radius = frame.radii.iter().map(|&radius| (radius - r).abs() / r).fold(0.0, f64::max);
        self.max_radius_deviation = self.max_radius_deviation.max(radius);
        self.max_width_deviation = self.max_width_deviation.max((frame.width * units.length_m - width).abs() / width);
        if let Some(stated) = stamp.plate_height {
            let deviation = (stated * units.length_m - plate_height).abs() / d;
            self.max_plate_deviation_d = Some(self.max_plate_deviation_d.map_or(deviation, |m| m.max(deviation)));
        }
    }

    /// What a user should know about how well the trajectory fits the scene.
    pub fn warnings(&self, scene: &Scene) -> Vec<String> {
        let mut out = Vec::new();
        if self.disks_min != self.disks_max {
            out.push(format!("the frames hold from {} to {} disks", self.disks_min, self.disks_max));
        }
        if self.disks_outside > 0 {
            out.push(format!(
                "{} disk positions lay outside the scene's container by more than a radius (counted in the nearest cell)",
                self.disks_outside
            ));
        }
        if self.max_radius_deviation > MISMATCH {
            out.push(format!(
                "the disks' radii differ from the scene's d/2 by up to {:.3e} of it (the statistics use the scene's d)",
                self.max_radius_deviation
            ));
        }
        if self.max_width_deviation > MISMATCH {
            let w = scene.container.width_d * scene.disks.diameter_m;
            out.push(format!(
                "the trajectory's box width differs from the scene's container ({w} m) by up to {:.3e} of it",
                self.max_width_deviation
            ));
        }
        if let Some(plate) = self.max_plate_deviation_d.filter(|&p| p > MISMATCH) {
            out.push(format!(
                "the file's plate heights differ from the scene's drive by up to {plate:.3e} d: is it this scene's trajectory?"
            ));
        }
        if self.frames_without_spins > 0 {
            out.push(format!("{} frames have no spins (snapshot.csv shows 0)", self.frames_without_spins));
        }
        out
    }
}

/// summary.json of an analysed trajectory.
#[derive(Debug, Serialize)]
pub struct AnalysisSummary {
    /// Always "trajectory".
    pub scheme: &'static str,
    /// The scene's name.
    pub scene: String,
    /// The trajectory file, as given.
    pub trajectory: String,
    /// "xyz" or "lammps".
    pub format: &'static str,
    /// The trajectory's units in SI.
    pub units: Units,
    /// Wall-clock time of the analysis, in s.
    pub wall_time_s: f64,
    /// The counts.
    #[serde(flatten)]
    pub tally: Tally,
    /// What the statistics found.
    #[serde(flatten)]
    pub statistics: StatisticsSummary,
    /// What a user should know about the fit of trajectory and scene (absent when nothing).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
}
