//! The scene file's plain data: what a RON scene says, field by field, with units in the names.
//!
//! Nothing here runs physics; `scene::load` parses and validates it and `event::build` turns it
//! into runtime state. Lengths ending in `_d` are in disk diameters.

use serde::{Deserialize, Serialize};

/// A whole scene: the disks, the container, the drive, the collision model and the run length.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// A short name, copied into every output.
    pub name: String,
    /// Seed of the explicit random generator (PCG64) used for the initial state.
    pub seed: u64,
    /// The disks and how they start.
    pub disks: Disks,
    /// The box the disks live in; it moves rigidly with the plate.
    pub container: Container,
    /// Gravitational acceleration in m/s², pointing down (0 for a gravity-free gas).
    #[serde(default = "default_gravity")]
    pub gravity_m_s2: f64,
    /// How the container moves.
    pub drive: Drive,
    /// The shape of the container's bottom.
    #[serde(default)]
    pub bottom: Bottom,
    /// The restitution law e(v) used for normal (and, with rotation, tangential) parts.
    pub restitution: Restitution,
    /// Whether disks spin, and how walls treat the tangential velocity.
    pub rotation: Rotation,
    /// How long to run.
    pub run: Run,
    /// When frames are taken.
    #[serde(default)]
    pub sampling: Sampling,
    /// How inelastic collapse is detected and what is done about it.
    #[serde(default)]
    pub collapse: Collapse,
    /// Resting contact on the bottom.
    #[serde(default)]
    pub resting: Resting,
    /// How the statistics measure fields, correlation and wavelength.
    #[serde(default)]
    pub statistics: Statistics,
    /// What a run writes beyond its statistics: trajectories (off by default).
    #[serde(default)]
    pub output: Output,
}

impl Scene {
    /// Whether a collision can lose energy: not for elastic smooth disks without resting
    /// contact (whose landings stop the normal motion). A lossless scene cannot collapse, so
    /// the event engine does not watch it for collapse.
    pub fn dissipative(&self) -> bool {
        self.restitution != Restitution::Constant(1.0) || self.rotation != Rotation::Off || self.resting.speed_m_s > 0.0
    }
}

/// Trajectory files (`trajectory.xyz`, optionally `trajectory.lammpstrj`), drawn from the
/// statistics frames. Off unless one of `trajectory_every`, `trajectory_phases` or a window is
/// given; frames are counted from 0 at the end of the transient.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// Write every K-th frame (frame k with k mod K = 0).
    #[serde(default)]
    pub trajectory_every: Option<u32>,
    /// Write the frames at these phases (indices 0 … frames_per_period − 1, as in fields.csv).
    #[serde(default)]
    pub trajectory_phases: Vec<u32>,
    /// Write only frames at or after this many drive cycles of simulated time (t·f).
    #[serde(default)]
    pub trajectory_from_cycle: Option<f64>,
    /// Write only frames at or before this many drive cycles of simulated time.
    #[serde(default)]
    pub trajectory_to_cycle: Option<f64>,
    /// Also write the frames as a LAMMPS `dump custom` file, `trajectory.lammpstrj`.
    #[serde(default)]
    pub lammps_dump: bool,
}

/// Options of the statistics (MODEL.md, "Statistics"); every field has a default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Statistics {
    /// Bin width of the correlation C_xx(L) of eq. 11, in d (default 1).
    #[serde(default = "default_correlation_bin_d")]
    pub correlation_bin_d: f64,
    /// Close-packed area fraction ν_m in the sound speed of eq. 10 (default 0.82, 2D random close
    /// packing); cells at or above it are reported as jammed.
    #[serde(default = "default_close_packing_fraction")]
    pub close_packing_fraction: f64,
    /// How a cell's temperature is formed from its velocities (default `Pooled`).
    #[serde(default)]
    pub temperature: TemperatureEstimate,
    /// Onset of the surface waves: the sampling period from which on the mean standard deviation
    /// of the surface height over the columns exceeds this, in d (default 2.5; see `stats::onset`).
    #[serde(default = "default_onset_threshold_d")]
    pub onset_threshold_d: f64,
    /// Width of a cell (a column) in d (default 2, the paper's).
    #[serde(default = "default_cell_width_d")]
    pub cell_width_d: f64,
    /// Height of a cell (a layer) in d (default 1, the paper's).
    #[serde(default = "default_cell_height_d")]
    pub cell_height_d: f64,
    /// A cell gets a Mach number only where its mean count per frame (the paper's D) is at least
    /// this (default 0: wherever a disk ever was). The paper says nothing; a cell that a disk
    /// visits in few frames has a pooled T from few samples and c → 0 there.
    #[serde(default)]
    pub mach_min_count: f64,
}

impl Default for Statistics {
    fn default() -> Self {
        Statistics {
            correlation_bin_d: default_correlation_bin_d(),
            close_packing_fraction: default_close_packing_fraction(),
            temperature: TemperatureEstimate::default(),
            onset_threshold_d: default_onset_threshold_d(),
            cell_width_d: default_cell_width_d(),
            cell_height_d: default_cell_height_d(),
            mach_min_count: 0.0,
        }
    }
}

/// The temperature of a (cell, phase), eqs. 7–8.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum TemperatureEstimate {
    /// From Σ1, Σv, Σ|v|² pooled over every frame of the phase (a lone disk still counts).
    #[default]
    Pooled,
    /// Eq. 7 in each frame (0 for a lone disk), averaged over the frames where the cell is occupied.
    PerFrame,
}

/// Resting contact: a disk that lands on the bottom with a normal speed (relative to it) below
/// `speed_m_s`, while the bottom accelerates upward faster than −g, stops bouncing and rides the
/// bottom until its acceleration falls below −g (takeoff) or another disk or a wall hits it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Resting {
    /// Landing speed threshold in m/s; 0 turns resting contact off.
    pub speed_m_s: f64,
}

impl Default for Resting {
    fn default() -> Self {
        // A bounce at 1e-4 m/s rises 5e-10 m (2e-6 d) and lasts ~2e-5 s.
        Resting { speed_m_s: 1e-4 }
    }
}

/// What the engine does about inelastic collapse. Detection has no parameters and no units
/// (`event::collapse`): an episode is an accumulating run of eight or more collisions of one
/// disk, each with a normal speed below that of its collision two before or at the same instant
/// as the previous one, ending in one double precision cannot follow (at the same instant, with
/// a normal speed at the round-off of the velocities, or still touching the previous partner to
/// the round-off of the positions) or one the TC rule took over.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Collapse {
    /// What the engine does about collapse; None: the default for the restitution law,
    /// [`Collapse::response`] (a loaded scene has it filled in, so scene.ron names it).
    #[serde(default)]
    pub response: Option<CollapseResponse>,
}

impl Collapse {
    /// The response that runs: the scene's, or the default for `restitution`. The paper's law,
    /// whose coefficient rises to 1 at low speeds (itself a model of the soft contact), gets the
    /// TC rule in each disk's own time scale, which leaves a finite collision sequence alone; a
    /// constant coefficient below 1 gets the Hertz contact time of glass: without a contact
    /// duration its dense layers collapse cluster by cluster and crawl (README, "Inelastic
    /// collapse and the TC model").
    pub fn response(&self, restitution: &Restitution) -> CollapseResponse {
        self.response.unwrap_or(match restitution {
            Restitution::Constant(e) if *e < 1.0 => CollapseResponse::GLASS,
            _ => CollapseResponse::UNIT_FREE_TC,
        })
    }
}

/// The response to inelastic collapse.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum CollapseResponse {
    /// Stop the run at the first episode and report it.
    Stop,
    /// The TC model (Luding & McNamara 1998) in each disk's own time scale, for collapse in
    /// progress: a collision is elastic and leaves the tangential motion alone when either disk
    /// is in an accumulating run (see `Collapse`) and collided less than `contact_fraction` of
    /// its free time ago (the interval its run started from), a collision at the same instant
    /// included. Episodes are still detected and reported, and the run goes on.
    Tc {
        /// The contact duration as a fraction of the disk's free time.
        contact_fraction: f64,
    },
    /// The TC model with the Hertz contact time of the disks' material (spheres of the scene's
    /// diameter and mass; the container of the same material) at each collision's normal
    /// speed, for every collision: one that comes while either disk is still in contact from
    /// its previous one (not at the same instant) is elastic and leaves the tangential motion
    /// alone. Collapse is still detected and reported, and clusters whose collapse reaches one
    /// instant are settled at once, as with `Tc`.
    Hertz {
        /// Young's modulus in Pa (glass: 6.3e10).
        young_pa: f64,
        /// Poisson's ratio (glass: 0.23).
        poisson: f64,
    },
}

impl CollapseResponse {
    /// The TC rule for collapse in progress, with a contact fraction far below the factor (about
    /// 1e-6) by which a finite collision sequence near the collapse threshold shrinks a disk's
    /// intervals: the rule leaves those alone.
    pub const UNIT_FREE_TC: CollapseResponse = CollapseResponse::Tc { contact_fraction: 1e-9 };
    /// The TC rule with the Hertz contact time of glass (E = 63 GPa, ν = 0.23), the material of
    /// the disks' default mass.
    pub const GLASS: CollapseResponse = CollapseResponse::Hertz { young_pa: 6.3e10, poisson: 0.23 };
}

/// Number, size and initial state of the (identical) disks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Disks {
    /// Number of disks (ignored by `placement: List`, which gives them one by one).
    pub count: usize,
    /// Diameter d in metres.
    pub diameter_m: f64,
    /// Mass of one disk in kg; results other than energies do not depend on it.
    #[serde(default = "default_mass")]
    pub mass_kg: f64,
    /// Where the disks start.
    pub placement: Placement,
    /// How the disks start moving (ignored by `placement: List`).
    #[serde(default)]
    pub velocities: InitialVelocities,
}

/// Initial positions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Placement {
    /// Uniformly random, without overlap, over the whole container (random sequential addition).
    Random,
    /// A hexagonal lattice filled row by row from the bottom-left, at the given area fraction
    /// (0.9069 is close packing).
    Hexagonal(f64),
    /// Explicit disks; `count` is ignored.
    List(Vec<DiskStart>),
}

/// One explicitly placed disk. Positions are in diameters from the container's bottom-left
/// corner at t = 0; velocities in m/s; spin in rad/s, counter-clockwise.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DiskStart {
    /// Horizontal position of the centre, in d.
    pub x_d: f64,
    /// Vertical position of the centre above the plate at t = 0, in d.
    pub z_d: f64,
    /// Horizontal velocity in m/s.
    #[serde(default)]
    pub vx_m_s: f64,
    /// Vertical velocity in m/s.
    #[serde(default)]
    pub vz_m_s: f64,
    /// Angular velocity in rad/s, counter-clockwise.
    #[serde(default)]
    pub spin_rad_s: f64,
}

/// Initial velocities of generated placements.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub enum InitialVelocities {
    /// All disks at rest.
    #[default]
    Rest,
    /// Each disk moves with this speed (m/s) in a uniformly random direction; no spin.
    RandomDirection(f64),
}

/// The container, in diameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Container {
    /// Inner width W in d.
    pub width_d: f64,
    /// Inner height from the bottom to the lid, in d.
    pub height_d: f64,
    /// What bounds the container left and right.
    #[serde(default)]
    pub sides: Sides,
}

/// Left and right boundaries.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub enum Sides {
    /// Hard vertical walls at x = 0 and x = W.
    #[default]
    Walls,
    /// Periodic in x: a disk leaving through x = W comes back at x = 0 (needs W ≥ 3 d).
    Periodic,
}

/// Motion of the container (bottom, walls and lid together).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Drive {
    /// z_p(t) = A sin(2π f t) with A = Γ g / (2π f)².
    Sine {
        /// Frequency f in Hz.
        frequency_hz: f64,
        /// Dimensionless peak acceleration Γ = A ω² / g.
        gamma: f64,
    },
    /// The container does not move; `period_s` is the time unit in which `run` and `sampling`
    /// count cycles.
    Fixed {
        /// Length of one "cycle" in seconds.
        period_s: f64,
    },
}

/// Shape of the bottom.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub enum Bottom {
    /// A flat plate.
    #[default]
    Flat,
    /// No bottom and no lid: periodic in z (needs gravity 0, a Fixed drive and height ≥ 3 d);
    /// with periodic sides, a fully periodic box for freely cooling gases.
    Periodic,
    /// The structured bottom of the paper's section 3.2: a square-wave profile on the plate,
    /// moving rigidly with it. Bumps `bump_d` wide and `height_d` high alternate with gaps
    /// `gap_d` wide (their floors are the plate); the left edge of a bump is at `offset_d`
    /// (modulo the period) from the left wall; bumps are cut off by the side walls. Disks meet
    /// the bumps' horizontal tops, their vertical faces and their convex corners (points).
    /// Needs side walls (`sides: Walls`).
    Structured {
        /// Period of the profile in d, one bump plus one gap (default 20, the paper).
        #[serde(default = "default_structure_period_d")]
        period_d: f64,
        /// Width of a bump in d (default 10, the paper's x1).
        #[serde(default = "default_structure_bump_d")]
        bump_d: f64,
        /// Width of a gap in d (default 10, the paper's x2); at least 1, so that a disk fits in.
        #[serde(default = "default_structure_gap_d")]
        gap_d: f64,
        /// Height of a bump above the plate in d (default 8, the paper's Δh); at least 0.5.
        #[serde(default = "default_structure_height_d")]
        height_d: f64,
        /// Distance in d from the left wall to the left edge of a bump, modulo the period
        /// (default 0: a bump starts at the left wall).
        #[serde(default)]
        offset_d: f64,
    },
}

impl Bottom {
    /// The paper's structured bottom (period 20 d, bumps and gaps 10 d wide, 8 d high).
    pub fn paper_structured() -> Bottom {
        Bottom::Structured {
            period_d: default_structure_period_d(),
            bump_d: default_structure_bump_d(),
            gap_d: default_structure_gap_d(),
            height_d: default_structure_height_d(),
            offset_d: 0.0,
        }
    }
}

/// The restitution law of MODEL.md, eq. 2.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Restitution {
    /// e(v) = 1 − b v^alpha below v0 (sqrt(g d) unless given), e above (SI units).
    Paper {
        /// Coefficient B (SI).
        #[serde(default = "default_b")]
        b: f64,
        /// Exponent α.
        #[serde(default = "default_alpha")]
        alpha: f64,
        /// Restitution above v0.
        #[serde(default = "default_e")]
        e: f64,
        /// The cutoff speed v0 in m/s; None: sqrt(g d), MODEL.md's reading of the paper.
        #[serde(default)]
        v0_m_s: Option<f64>,
    },
    /// The same coefficient at every speed.
    Constant(f64),
}

/// Rotation and the tangential part of collisions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Rotation {
    /// Disks do not spin; collisions change only the normal velocity (smooth disks).
    Off,
    /// Disks spin; the tangential surface velocity follows eqs. 3–6 with this δ.
    Rough {
        /// Fraction of the surface-velocity change that goes into translation (I = δ/(1−δ) m r²).
        #[serde(default = "default_delta")]
        delta: f64,
        /// Tangential rule at walls, plate and lid.
        #[serde(default)]
        walls: WallTangential,
    },
}

/// Tangential rule at the container's surfaces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum WallTangential {
    /// e_w = 1: the surface velocity reverses, nothing is lost tangentially (the paper, read literally).
    #[default]
    Reverse,
    /// The tangential velocity and spin are untouched.
    Smooth,
}

/// Run length in drive cycles (1/f, or `period_s` of a fixed drive).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Run {
    /// Cycles simulated before sampling starts.
    pub transient_cycles: f64,
    /// Cycles simulated after the transient.
    pub cycles: f64,
    /// Stop early after this many events (none by default).
    #[serde(default)]
    pub max_events: Option<u64>,
    /// Save a checkpoint every this many drive cycles of simulated time (none by default: every
    /// 5 minutes of wall time); `run --checkpoint-every` overrides it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub checkpoint_every_cycles: Option<u32>,
}

/// Frame sampling: `frames_per_period` frames per sampling period of `period_cycles` drive cycles.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sampling {
    /// Frames per sampling period (the paper's N_p = 50).
    pub frames_per_period: u32,
    /// Drive cycles per sampling period (2: the paper's f_s = f/2).
    pub period_cycles: u32,
}

impl Default for Sampling {
    fn default() -> Self {
        Sampling { frames_per_period: 50, period_cycles: 2 }
    }
}

fn default_gravity() -> f64 {
    9.81
}
fn default_mass() -> f64 {
    // A glass sphere (2500 kg/m³) of 300 µm: only energies in joules depend on this.
    3.534e-8
}
impl Restitution {
    /// The paper's law's cutoff speed v0 in m/s for gravity `g` and disk diameter `d`.
    pub fn cutoff(v0_m_s: Option<f64>, g: f64, d: f64) -> f64 {
        v0_m_s.unwrap_or_else(|| (g * d).sqrt())
    }
}

fn default_b() -> f64 {
    2.2
}
fn default_alpha() -> f64 {
    0.75
}
fn default_e() -> f64 {
    0.75
}
fn default_delta() -> f64 {
    0.28
}
fn default_correlation_bin_d() -> f64 {
    1.0
}
fn default_close_packing_fraction() -> f64 {
    0.82
}
fn default_cell_width_d() -> f64 {
    2.0
}
fn default_cell_height_d() -> f64 {
    1.0
}
fn default_structure_period_d() -> f64 {
    20.0
}
fn default_structure_bump_d() -> f64 {
    10.0
}
fn default_structure_gap_d() -> f64 {
    10.0
}
fn default_structure_height_d() -> f64 {
    8.0
}
fn default_onset_threshold_d() -> f64 {
    2.5
}

impl Drive {
    /// Length of one drive cycle in seconds: 1/f, or `period_s` for a fixed container.
    pub fn period_s(&self) -> f64 {
        match *self {
            Drive::Sine { frequency_hz, .. } => 1.0 / frequency_hz,
            Drive::Fixed { period_s } => period_s,
        }
    }
}
