//! Statistics of section 2.2 (MODEL.md, "Statistics"), fed with frames by either scheme; they
//! only read the frames.
//!
//! - Frames come N_p per sampling period; a frame's phase is k = round(t / Δt) mod N_p (see
//!   [`phase`]).
//! - Cells are 2d × d, columns from the left wall, layers from the plate surface, moving with it
//!   (see [`grid`]).
//! - Per (cell, phase), Σ1, Σv and Σ|v|² are pooled over all frames of that phase: density (mean
//!   count per frame), area fraction, mean velocity v_b and T = (Σ|v|²/n − |v_b|²)/2 (eqs. 7–8), or
//!   the per-frame eq. 7 averaged over frames (scene option `statistics.temperature`); then the
//!   sound speed (eq. 10, [`sound`]) and Ma = |v_bz − v_p| / c (eq. 9) with v_p the plate velocity
//!   at that phase, averaged over the phase's frames.
//! - C_xx (eq. 11) uses all disks of every frame (as eq. 11 reads; separations are plain |x_i −
//!   x_j|, also with periodic sides), and the per-frame correlations are averaged (see
//!   [`correlation`]); λ from the first peak of its fluctuation part. A second λ comes from the
//!   power spectrum of the surface height profile, averaged over frames (see [`surface`]).
//! - Cost per frame: O(N) for the cells and the surface, O(M log M) for C_xx (M = 5 W/Δ fine
//!   bins); about 0.13 ms for 2500 disks in the paper's box.

pub mod correlation;
pub mod fields;
pub mod files;
pub mod grid;
pub mod moments;
pub mod peak;
pub mod phase;
pub mod profiles;
pub mod sound;
pub mod surface;

use crate::observer::{Frame, Observer};
use crate::scene::model::{Restitution, Scene, TemperatureEstimate};
use correlation::{Correlation, PairCorrelation};
use fields::Fields;
use grid::Grid;
use moments::Moments;
use phase::Phases;
use sound::SoundModel;
use std::path::Path;
use surface::SurfaceSpectrum;

/// Everything the statistics need to know about a run (SI unless the name says `_d`).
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
}

impl StatsConfig {
    /// The configuration a (validated) scene asks for.
    pub fn for_scene(scene: &Scene) -> StatsConfig {
        let sampling = &scene.sampling;
        StatsConfig {
            diameter_m: scene.disks.diameter_m,
            width_d: scene.container.width_d,
            height_d: scene.container.height_d,
            frames_per_period: sampling.frames_per_period as usize,
            period_cycles: sampling.period_cycles,
            frame_spacing_s: scene.drive.period_s() * f64::from(sampling.period_cycles)
                / f64::from(sampling.frames_per_period),
            restitution: match scene.restitution {
                Restitution::Paper { e, .. } => e,
                Restitution::Constant(e) => e,
            },
            close_packing_fraction: scene.statistics.close_packing_fraction,
            correlation_bin_d: scene.statistics.correlation_bin_d,
            temperature: scene.statistics.temperature,
        }
    }
}

/// The statistics observer: feed it frames, then read the fields, C_xx and the wavelengths.
pub struct Statistics {
    config: StatsConfig,
    grid: Grid,
    phases: Phases,
    sound: SoundModel,
    moments: Moments,
    correlation: PairCorrelation,
    surface: SurfaceSpectrum,
    cells: Vec<usize>,
}

impl Statistics {
    /// Empty statistics for `config`.
    pub fn new(config: StatsConfig) -> Statistics {
        let grid = Grid::new(config.diameter_m, config.width_d, config.height_d);
        let phases = Phases::new(config.frame_spacing_s, config.frames_per_period, config.period_cycles);
        Statistics {
            sound: SoundModel::new(config.restitution, config.close_packing_fraction),
            moments: Moments::new(phases.count(), grid.cells()),
            correlation: PairCorrelation::new(config.width_d, config.correlation_bin_d),
            surface: SurfaceSpectrum::new(&grid),
            cells: Vec::new(),
            grid,
            phases,
            config,
        }
    }

    /// Empty statistics for a (validated) scene.
    pub fn for_scene(scene: &Scene) -> Statistics {
        Statistics::new(StatsConfig::for_scene(scene))
    }

    /// The configuration.
    pub fn config(&self) -> &StatsConfig {
        &self.config
    }

    /// Frames seen so far.
    pub fn frames(&self) -> u64 {
        (0..self.phases.count()).map(|k| self.moments.frames(k)).sum()
    }

    /// The phase-resolved fields.
    pub fn fields(&self) -> Fields {
        Fields::build(&self.grid, &self.phases, &self.moments, &self.sound, self.config.temperature)
    }

    /// C_xx averaged over the frames.
    pub fn correlation(&self) -> Correlation {
        self.correlation.result()
    }

    /// λ in d from the first peak of C_xx (None without a peak).
    pub fn wavelength_d(&self) -> Option<f64> {
        self.correlation().wavelength_d()
    }

    /// λ in d from the surface height spectrum (None without a clear peak).
    pub fn wavelength_fft_d(&self) -> Option<f64> {
        self.surface.wavelength_d()
    }

    /// Writes `dir/fields.csv` and `dir/correlation.csv` (the directory must exist).
    pub fn write_files(&self, dir: &Path) -> anyhow::Result<()> {
        files::write_fields(&dir.join("fields.csv"), &self.fields())?;
        files::write_correlation(&dir.join("correlation.csv"), &self.correlation())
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
        self.surface.add_frame(&self.grid, frame.positions, frame.plate_height);
    }
}
