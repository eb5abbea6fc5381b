//! The snapshot of the paper's Fig. 2: every disk in the last frame taken at the phase nearest
//! [`SNAPSHOT_PHASE_PI`] (1.84π, the layer hitting the plate, the surface wave at its highest).
//!
//! A run shorter than one sampling period may never reach that phase; then the last frame of any
//! phase is kept (its phase is written beside it).

use super::phase::Phases;
use crate::math::{Real, Vec2};
use crate::observer::Frame;

/// Phase of the snapshot in units of π (the paper's Fig. 2).
pub const SNAPSHOT_PHASE_PI: f64 = 1.84;

/// One frame, copied.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SnapshotFrame {
    /// Simulated time in s.
    pub time_s: f64,
    /// Phase index k.
    pub phase: usize,
    /// Phase in units of π.
    pub phase_pi: f64,
    /// Plate height above its mean position, in m.
    pub plate_height_m: f64,
    /// Plate velocity, in m/s.
    pub plate_velocity_m_s: f64,
    /// Disk centres (lab frame), in m.
    pub positions: Vec<Vec2>,
    /// Disk velocities (lab frame), in m/s.
    pub velocities: Vec<Vec2>,
    /// Spins, in rad/s.
    pub spins: Vec<Real>,
}

/// Keeps the latest frame at the snapshot phase.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Snapshot {
    target: usize,
    target_pi: f64,
    frame: Option<SnapshotFrame>,
    at_target: bool,
}

/// The phase index nearest `phase_pi` (in units of π, taken modulo the sampling period).
pub fn nearest_phase(phases: &Phases, phase_pi: f64) -> usize {
    let span = phases.phase_pi(phases.count().max(1)).max(f64::MIN_POSITIVE);
    let distance = |k: usize| {
        let d = (phases.phase_pi(k) - phase_pi).rem_euclid(span);
        d.min(span - d)
    };
    (0..phases.count()).min_by(|&a, &b| distance(a).total_cmp(&distance(b))).unwrap_or(0)
}

impl Snapshot {
    /// Waits for frames at the phase of `phases` nearest [`SNAPSHOT_PHASE_PI`].
    pub fn new(phases: &Phases) -> Snapshot {
        let target = nearest_phase(phases, SNAPSHOT_PHASE_PI);
        Snapshot { target, target_pi: phases.phase_pi(target), frame: None, at_target: false }
    }

    /// The phase index the snapshot waits for.
    pub fn target(&self) -> usize {
        self.target
    }

    /// Sees a frame of phase index `phase`.
    pub fn add_frame(&mut self, phase: usize, phase_pi: f64, frame: &Frame<'_>) {
        let hit = phase == self.target;
        if !hit && self.at_target {
            return;
        }
        self.at_target |= hit;
        let keep = self.frame.get_or_insert_with(|| SnapshotFrame {
            time_s: 0.0,
            phase: 0,
            phase_pi: 0.0,
            plate_height_m: 0.0,
            plate_velocity_m_s: 0.0,
            positions: Vec::new(),
            velocities: Vec::new(),
            spins: Vec::new(),
        });
        keep.time_s = frame.time;
        keep.phase = phase;
        keep.phase_pi = if hit { self.target_pi } else { phase_pi };
        keep.plate_height_m = frame.plate_height;
        keep.plate_velocity_m_s = frame.plate_velocity;
        frame.copy_disks_into(&mut keep.positions, &mut keep.velocities, &mut keep.spins);
    }

    /// The frame kept, if any frame came.
    pub fn frame(&self) -> Option<&SnapshotFrame> {
        self.frame.as_ref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_phase_and_fallback() {
        let phases = Phases::new(0.002, 50, 2);
        assert_eq!(nearest_phase(&phases, 1.84), 23);
        assert_eq!(nearest_phase(&phases, 3.99), 0);
        assert_eq!(nearest_phase(&Phases::new(0.01, 5, 1), 1.84), 0);
        let mut s = Snapshot::new(&phases);
        let p = [Vec2::new(1.0, 2.0)];
        let frame =
            |time| Frame { time, plate_height: 0.5, plate_velocity: 0.1, positions: &p, velocities: &p, spins: &[3.0] };
        s.add_frame(5, 0.2, &frame(0.01));
        assert_eq!(s.frame().unwrap().phase, 5);
        s.add_frame(23, 1.84, &frame(0.046));
        s.add_frame(24, 1.92, &frame(0.048));
        let kept = s.frame().unwrap();
        assert_eq!((kept.phase, kept.time_s, kept.spins.as_slice()), (23, 0.046, &[3.0][..]));
    }
}
