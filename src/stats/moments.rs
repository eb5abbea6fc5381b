//! Velocity moments per (phase, cell), pooled over the ensemble of frames (eqs. 7–8).
//!
//! Velocities are summed relative to a reference (the first velocity the cell ever saw at that
//! phase), so that a uniform flow gives Σ|u|² = 0 exactly and a fast mean flow does not cancel
//! away a small temperature. The squares are kept per axis, so that the horizontal and vertical
//! temperatures T_x, T_z (the variances of v_x and v_z) come from the same sums as T = (T_x + T_z)/2.

use crate::math::Vec2;

/// Σ1, Σu and Σ(u_x², u_z²) of velocities u = v − reference.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
struct Sums {
    n: f64,
    u: Vec2,
    u2: Vec2,
}

impl Sums {
    fn add(&mut self, u: Vec2) {
        self.n += 1.0;
        self.u += u;
        self.u2 += u.component_mul(&u);
    }

    /// (T_x, T_z) = Σ(u_x², u_z²)/n − (Σu/n)², each never negative.
    fn axis_temperature(&self) -> Vec2 {
        let mean = self.u / self.n;
        (self.u2 / self.n - mean.component_mul(&mean)).map(|t| t.max(0.0))
    }
}

/// What the moments say about one (phase, cell).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellMoments {
    /// Mean number of disks per frame.
    pub count: f64,
    /// Pooled mean velocity v_b in m/s (None if the cell was always empty).
    pub mean_velocity: Option<Vec2>,
    /// (T_x, T_z) from the pooled moments, in m²/s²; eq. 7's T is their mean.
    pub pooled_axis_temperature: Option<Vec2>,
    /// (T_x, T_z) per frame (0 for a lone disk), averaged over the frames where the cell held a
    /// disk; their mean is eq. 7 per frame.
    pub per_frame_axis_temperature: Option<Vec2>,
}

/// Accumulated moments of every (phase, cell), plus the plate velocity per phase.
#[derive(Debug, Clone)]
pub struct Moments {
    cells: usize,
    frames: Vec<u64>,
    plate_velocity: Vec<f64>,
    reference: Vec<Vec2>,
    pooled: Vec<Sums>,
    per_frame: Vec<(Vec2, u64)>,
    scratch: Vec<Sums>,
    touched: Vec<usize>,
}

/// The accumulated part of [`Moments`], as a checkpoint holds it: only the (phase, cell)
/// entries that ever held a disk (the others are exactly their initial zeros), so that the
/// checkpoint of a layer in a tall box stays small.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct SavedMoments {
    frames: Vec<u64>,
    plate_velocity: Vec<f64>,
    /// Entries: (index, reference, pooled sums, per-frame sums).
    visited: Vec<(u64, Vec2, Sums, (Vec2, u64))>,
}

impl Moments {
    /// The accumulated sums, exactly.
    pub fn save(&self) -> SavedMoments {
        let visited = (0..self.pooled.len())
            .filter(|&k| self.pooled[k].n != 0.0)
            .map(|k| (k as u64, self.reference[k], self.pooled[k], self.per_frame[k]))
            .collect();
        SavedMoments { frames: self.frames.clone(), plate_velocity: self.plate_velocity.clone(), visited }
    }

    /// Puts back sums saved from fresh moments of the same shape.
    pub fn restore(&mut self, saved: SavedMoments) -> Result<(), String> {
        super::replace(&mut self.frames, saved.frames, "moments.frames")?;
        super::replace(&mut self.plate_velocity, saved.plate_velocity, "moments.plate_velocity")?;
        for (k, reference, pooled, per_frame) in saved.visited {
            let k = usize::try_from(k)
                .ok()
                .filter(|&k| k < self.pooled.len())
                .ok_or_else(|| format!("moments: entry {k} in the checkpoint, {} for the scene", self.pooled.len()))?;
            (self.reference[k], self.pooled[k], self.per_frame[k]) = (reference, pooled, per_frame);
        }
        Ok(())
    }

    /// Empty moments for `phases` × `cells`.
    pub fn new(phases: usize, cells: usize) -> Moments {
        Moments {
            cells,
            frames: vec![0; phases],
            plate_velocity: vec![0.0; phases],
            reference: vec![Vec2::zeros(); phases * cells],
            pooled: vec![Sums::default(); phases * cells],
            per_frame: vec![(Vec2::zeros(), 0); phases * cells],
            scratch: vec![Sums::default(); cells],
            touched: Vec::new(),
        }
    }

    /// Adds one frame at phase `phase`: each disk given by its cell and velocity (m/s).
    pub fn add_frame(&mut self, phase: usize, plate_velocity: f64, disks: impl Iterator<Item = (usize, Vec2)>) {
        let base = phase * self.cells;
        for (cell, v) in disks {
            let at = base + cell;
            if self.scratch[cell].n == 0.0 {
                if self.pooled[at].n == 0.0 {
                    self.reference[at] = v;
                }
                self.touched.push(cell);
            }
            self.scratch[cell].add(v - self.reference[at]);
        }
        for &cell in &self.touched {
            let s = std::mem::take(&mut self.scratch[cell]);
            let (pooled, per_frame) = (&mut self.pooled[base + cell], &mut self.per_frame[base + cell]);
            pooled.n += s.n;
            pooled.u += s.u;
            pooled.u2 += s.u2;
            per_frame.0 += s.axis_temperature();
            per_frame.1 += 1;
        }
        self.touched.clear();
        self.frames[phase] += 1;
        self.plate_velocity[phase] += plate_velocity;
    }

    /// Frames seen at `phase`.
    pub fn frames(&self, phase: usize) -> u64 {
        self.frames[phase]
    }

    /// Mean plate velocity (m/s) over the frames of `phase` (0 if there were none).
    pub fn plate_velocity(&self, phase: usize) -> f64 {
        let n = self.frames[phase];
        if n == 0 { 0.0 } else { self.plate_velocity[phase] / n as f64 }
    }

    /// The moments of `cell` at `phase`.
    pub fn cell(&self, phase: usize, cell: usize) -> CellMoments {
        let at = phase * self.cells + cell;
        let s = &self.pooled[at];
        let frames = self.frames[phase];
        let count = if frames == 0 { 0.0 } else { s.n / frames as f64 };
        if s.n == 0.0 {
            return CellMoments {
                count,
                mean_velocity: None,
                pooled_axis_temperature: None,
                per_frame_axis_temperature: None,
            };
        }
        let (sum, occupied) = self.per_frame[at];
        CellMoments {
            count,
            mean_velocity: Some(self.reference[at] + s.u / s.n),
            pooled_axis_temperature: Some(s.axis_temperature()),
            per_frame_axis_temperature: Some(sum / occupied as f64),
        }
    }

    /// True if `cell` ever held a disk at any phase.
    pub fn ever_occupied(&self, cell: usize) -> bool {
        self.pooled.iter().skip(cell).step_by(self.cells).any(|s| s.n > 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_frames_by_hand() {
        let mut m = Moments::new(2, 3);
        // Phase 1: frame A has disks (1, 0) and (3, 0) in cell 2; frame B has (2, 2) there.
        m.add_frame(1, 0.5, [(2, Vec2::new(1.0, 0.0)), (2, Vec2::new(3.0, 0.0))].into_iter());
        m.add_frame(1, 0.25, [(2, Vec2::new(2.0, 2.0))].into_iter());
        let c = m.cell(1, 2);
        assert_eq!(c.count, 1.5);
        let vb = c.mean_velocity.unwrap();
        assert!((vb - Vec2::new(2.0, 2.0 / 3.0)).norm() < 1e-15);
        // Σv_x²/n = (1 + 9 + 4)/3 = 14/3, v_bx² = 4: T_x = 2/3; Σv_z²/n = 4/3, v_bz² = 4/9: T_z = 8/9
        // (eq. 7's T = (6 − 40/9)/2 = 7/9 is their mean).
        let t = c.pooled_axis_temperature.unwrap();
        assert!((t - Vec2::new(2.0 / 3.0, 8.0 / 9.0)).norm() < 1e-14, "{t}");
        // Per frame: A has T_x = 1, T_z = 0 (eq. 7: 0.5), B (one disk) 0: means (0.5, 0).
        assert!((c.per_frame_axis_temperature.unwrap() - Vec2::new(0.5, 0.0)).norm() < 1e-15);
        assert_eq!(m.plate_velocity(1), 0.375);
        assert_eq!(m.cell(0, 2).mean_velocity, None);
        assert_eq!(m.cell(1, 0).count, 0.0);
        assert!(m.ever_occupied(2) && !m.ever_occupied(1));
    }
}
