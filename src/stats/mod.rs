//! Statistics of section 2.2 (MODEL.md, "Statistics"), fed with frames by either scheme; they
//! only read the frames.
//!
//! - Frames come N_p per sampling period; a frame's phase is k = round(t / Δt) mod N_p (see
//!   [`phase`]).
//! - Cells are 2d × d (scene options `statistics.cell_width_d`, `cell_height_d`), columns from
//!   the left wall, layers from the plate surface, moving with it (see [`grid`]).
//! - Per (cell, phase), Σ1, Σv and Σ|v|² are pooled over all frames of that phase: density (mean
//!   count per frame), area fraction, mean velocity v_b and T = (Σ|v|²/n − |v_b|²)/2 (eqs. 7–8), or
//!   the per-frame eq. 7 averaged over frames (scene option `statistics.temperature`); then the
//!   sound speed (eq. 10, [`sound`]) and Ma = |v_bz − v_p| / c (eq. 9) with v_p the plate velocity
//!   at that phase, averaged over the phase's frames; only in cells holding on average at least
//!   `statistics.mach_min_count` disks per frame (default 0).
//! - C_xx (eq. 11) uses all disks of every frame (as eq. 11 reads; separations are plain |x_i −
//!   x_j|, also with periodic sides), and the per-frame correlations are averaged (see
//!   [`correlation`]); λ from the first peak of its fluctuation part. On a structured bottom a
//!   second C_xx counts only the disks wholly above the bumps' tops (centre ≥ height + d/2): the
//!   disks in the gaps repeat with the bump period and can hide the wave in the first. A second λ comes from the
//!   power spectrum of the surface height profile, averaged over frames (see [`surface`]).
//! - Shock fronts per phase from the fields ([`shocks`]); the onset of the surface waves from the
//!   per-frame spread of the surface height ([`onset`]); the snapshot of Fig. 2, the last frame
//!   at 1.84π ([`snapshot`]).
//! - Cost per frame: O(N) for the cells and the surface, O(M log M) for C_xx (M = 5 W/Δ fine
//!   bins); about 0.13 ms for 2500 disks in the paper's box.

pub mod correlation;
pub mod fields;
pub mod grid;
pub mod moments;
pub mod onset;
pub mod peak;
pub mod phase;
pub mod profiles;
pub mod shocks;
pub mod snapshot;
pub mod sound;
pub mod surface;

use crate::math::Vec2;
use crate::observer::{Frame, Observer};
use crate::scene::model::TemperatureEstimate;
use correlation::{Correlation, PairCorrelation};
use fields::{FieldOptions, Fields};
use grid::{CellSize, Grid};
use moments::Moments;
use onset::Onset;
use phase::Phases;
use snapshot::Snapshot;
use sound::SoundModel;
use surface::SurfaceSpectrum;

/// Everything the statistics need to know about a run (SI unless the name says `_d`), from the
/// run plan (`crate::plan::RunPlan::statistics`).
#[derive(Debug, Clone, PartialEq)]
pub struct StatsConfig {
    /// Disk diameter d in m.
    pub diameter_m: f64,
    /// Container width W in d.
    pub width_d: f64,
    /// Container height in d (the number of layers).
    pub height_d: f64,
    /// Frames per sampling period N_p (the phases).
    pub frames_per_period: usize,
    /// Drive cycles per sampling period.
    pub period_cycles: u32,
    /// Time between frames in s: one drive cycle × `period_cycles` / `frames_per_period`.
    pub frame_spacing_s: f64,
    /// Restitution e in χ of eq. 10.
    pub restitution: f64,
    /// Close-packed area fraction ν_m of eq. 10.
    pub close_packing_fraction: f64,
    /// Bin width of C_xx in d.
    pub correlation_bin_d: f64,
    /// Pooled or per-frame temperature.
    pub temperature: TemperatureEstimate,
    /// Surface modulation (σ of the surface height, d) that marks the onset of the waves.
    pub onset_threshold_d: f64,
    /// Size of the cells.
    pub cell: CellSize,
    /// Least mean count per frame of a cell with a Mach number.
    pub mach_min_count: f64,
    /// Least centre height above the plate surface (d) of the disks in the second C_xx (None:
    /// no second C_xx; a structured bottom's height + ½).
    pub correlation_above_d: Option<f64>,
}

/// What the statistics have accumulated, exactly (a checkpoint holds it): with the scene it
/// continues the statistics bit for bit.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct SavedStatistics {
    moments: moments::SavedMoments,
    correlation: correlation::SavedCorrelation,
    correlation_above: Option<correlation::SavedCorrelation>,
    surface: (Vec<f64>, u64),
    snapshot: Snapshot,
    onset: Onset,
}

/// Replaces `target` by `saved`, which must have the same length (`what` names it otherwise).
fn replace<T>(target: &mut Vec<T>, saved: Vec<T>, what: &str) -> Result<(), String> {
    if saved.len() != target.len() {
        return Err(format!("{what}: {} entries for the scene, {} in the checkpoint", target.len(), saved.len()));
    }
    *target = saved;
    Ok(())
}

/// The statistics observer: feed it frames, then read the fields, C_xx and the wavelengths.
pub struct Statistics {
    config: StatsConfig,
    grid: Grid,
    phases: Phases,
    sound: SoundModel,
    moments: Moments,
    correlation: PairCorrelation,
    /// The second C_xx and its least centre height in d (from `correlation_above_d`), and the
    /// frame's disks above it.
    correlation_above: Option<(f64, PairCorrelation)>,
    above: Vec<Vec2>,
    surface: SurfaceSpectrum,
    snapshot: Snapshot,
    onset: Onset,
    cells: Vec<usize>,
    profile_d: Vec<f64>,
}

impl Statistics {
    /// Empty statistics for `config`.
    pub fn new(config: StatsConfig) -> Statistics {
        let grid = Grid::new(config.diameter_m, config.width_d, config.height_d, config.cell);
        let phases = Phases::new(config.frame_spacing_s, config.frames_per_period, config.period_cycles);
        Statistics {
            sound: SoundModel::new(config.restitution, config.close_packing_fraction),
            moments: Moments::new(phases.count(), grid.cells()),
            correlation: PairCorrelation::new(config.width_d, config.correlation_bin_d),
            correlation_above: config
                .correlation_above_d
                .map(|above_d| (above_d, PairCorrelation::new(config.width_d, config.correlation_bin_d))),
            above: Vec::new(),
            surface: SurfaceSpectrum::new(&grid),
            snapshot: Snapshot::new(&phases),
            onset: Onset::new(
                config.frame_spacing_s,
                config.frames_per_period,
                config.period_cycles,
                config.onset_threshold_d,
            ),
            cells: Vec::new(),
            profile_d: Vec::new(),
            grid,
            phases,
            config,
        }
    }

    /// Everything accumulated so far, exactly.
    pub fn save(&self) -> SavedStatistics {
        SavedStatistics {
            moments: self.moments.save(),
            correlation: self.correlation.save(),
            correlation_above: self.correlation_above.as_ref().map(|(_, c)| c.save()),
            surface: self.surface.save(),
            snapshot: self.snapshot.clone(),
            onset: self.onset.clone(),
        }
    }

    /// Puts back what statistics of the same scene had accumulated.
    pub fn restore(&mut self, saved: SavedStatistics) -> Result<(), String> {
        self.moments.restore(saved.moments)?;
        self.correlation.restore(saved.correlation)?;
        match (&mut self.correlation_above, saved.correlation_above) {
            (Some((_, mine)), Some(theirs)) => mine.restore(theirs)?,
            (None, None) => {}
            _ => return Err("the correlation above the bumps: the scene and the checkpoint disagree".into()),
        }
        self.surface.restore(saved.surface)?;
        self.snapshot = saved.snapshot;
        self.onset = saved.onset;
        Ok(())
    }

    /// The configuration.
    pub fn config(&self) -> &StatsConfig {
        &self.config
    }

    /// Frames seen so far.
    pub fn frames(&self) -> u64 {
        (0..self.phases.count()).map(|k| self.moments.frames(k)).sum()
    }

    /// The cell grid of the fields.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The plate velocity v_p (m/s) at `phase` that the Mach numbers use: the mean over the
    /// phase's frames (0 before any).
    pub fn plate_velocity_m_s(&self, phase: usize) -> f64 {
        self.moments.plate_velocity(phase)
    }

    /// The phase-resolved fields.
    pub fn fields(&self) -> Fields {
        let options = FieldOptions { temperature: self.config.temperature, mach_min_count: self.config.mach_min_count };
        Fields::build(&self.grid, &self.phases, &self.moments, &self.sound, options)
    }

    /// C_xx averaged over the frames.
    pub fn correlation(&self) -> Correlation {
        self.correlation.result()
    }

    /// λ in d from the first peak of C_xx (None without a peak).
    pub fn wavelength_d(&self) -> Option<f64> {
        self.correlation().wavelength_d()
    }

    /// C_xx of the disks above a structured bottom's bumps (None on other bottoms).
    pub fn correlation_above(&self) -> Option<Correlation> {
        self.correlation_above.as_ref().map(|(_, correlation)| correlation.result())
    }

    /// λ in d from the first peak of the C_xx above the bumps (None without it or a peak).
    pub fn wavelength_above_d(&self) -> Option<f64> {
        self.correlation_above().and_then(|c| c.wavelength_d())
    }

    /// λ in d from the surface height spectrum (None without a clear peak).
    pub fn wavelength_fft_d(&self) -> Option<f64> {
        self.surface.wavelength_d()
    }

    /// The snapshot of Fig. 2 (None before the first frame).
    pub fn snapshot(&self) -> Option<&snapshot::SnapshotFrame> {
        self.snapshot.frame()
    }

    /// The surface modulation per sampling period and the onset.
    pub fn onset(&self) -> &Onset {
        &self.onset
    }
}

impl Observer for Statistics {
    fn frame(&mut self, frame: &Frame<'_>) {
        let phase = self.phases.index(frame.time);
        let grid = &self.grid;
        self.cells.clear();
        self.cells.extend(frame.positions.iter().map(|p| grid.cell(p.x, p.y, frame.plate_height)));
        self.moments.add_frame(
            phase,
            frame.plate_velocity,
            self.cells.iter().copied().zip(frame.velocities.iter().copied()),
        );
        self.correlation.add_frame(frame.positions, self.config.diameter_m);
        if let Some((above_d, correlation)) = &mut self.correlation_above {
            let floor = frame.plate_height + *above_d * self.config.diameter_m;
            self.above.clear();
            self.above.extend(frame.positions.iter().filter(|p| p.y >= floor));
            correlation.add_frame(&self.above, self.config.diameter_m);
        }
        self.surface.add_frame(&self.grid, frame.positions, frame.plate_height);
        let d = self.config.diameter_m;
        self.profile_d.clear();
        self.profile_d.extend(self.surface.last_profile().iter().map(|h| h / d));
        self.onset.add_frame(frame.time, &self.profile_d);
        self.snapshot.add_frame(phase, self.phases.phase_pi(phase), frame);
    }
}
