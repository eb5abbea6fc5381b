//! Which statistics frames a trajectory holds (the scene's `output` section): every K-th,
//! those at chosen phases, or all, within an optional window of drive cycles.

use crate::scene::model::Scene;

/// The frames to write, counted from 0 at the end of the transient.
#[derive(Debug, Clone, PartialEq)]
pub struct Selection {
    every: Option<u64>,
    phases: Vec<usize>,
    /// Inclusive window in s of simulated time (widened by a millionth of the frame spacing).
    window: (f64, f64),
    on: bool,
}

impl Selection {
    /// The selection `scene.output` asks for (nothing unless one of its options is given).
    pub fn of(scene: &Scene) -> Selection {
        let output = &scene.output;
        let period = scene.drive.period_s();
        // A frame on a window's edge (up to round-off of its time) is in the window.
        let slack = 1e-6 * crate::physics::effects::Schedule::of(scene).frame_spacing;
        let from = output.trajectory_from_cycle.map_or(f64::NEG_INFINITY, |c| c * period - slack);
        let to = output.trajectory_to_cycle.map_or(f64::INFINITY, |c| c * period + slack);
        let window_given = output.trajectory_from_cycle.is_some() || output.trajectory_to_cycle.is_some();
        Selection {
            every: output.trajectory_every.map(u64::from),
            phases: output.trajectory_phases.iter().map(|&p| p as usize).collect(),
            window: (from, to),
            on: output.trajectory_every.is_some() || !output.trajectory_phases.is_empty() || window_given,
        }
    }

    /// Whether any frame is written.
    pub fn is_on(&self) -> bool {
        self.on
    }

    /// Whether frame `k`, at `time` (s) and phase index `phase`, is written. A window alone
    /// takes every frame in it; a stride or phases take their frames (either) within it.
    pub fn takes(&self, k: u64, time: f64, phase: usize) -> bool {
        if !self.on || time < self.window.0 || time > self.window.1 {
            return false;
        }
        if self.every.is_none() && self.phases.is_empty() {
            return true;
        }
        self.every.is_some_and(|every| k.is_multiple_of(every)) || self.phases.contains(&phase)
    }

    /// An upper bound of the frames written out of `frames` frames `spacing` s apart from
    /// `first` s, `phases` per sampling period.
    pub fn count_bound(&self, frames: u64, first: f64, spacing: f64, phases: usize) -> u64 {
        if !self.on || frames == 0 {
            return 0;
        }
        let index_at = |t: f64| ((t - first) / spacing).clamp(0.0, frames as f64);
        let (lo, hi) =
            (index_at(self.window.0).floor() as u64, (index_at(self.window.1).ceil() as u64 + 1).min(frames));
        let span = hi.saturating_sub(lo);
        if self.every.is_none() && self.phases.is_empty() {
            return span;
        }
        let strided = self.every.map_or(0, |every| span / every + 1);
        let phased = (span / phases.max(1) as u64 + 1) * self.phases.len() as u64;
        (strided + phased).min(span)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::model::Scene;

    fn paper() -> Scene {
        crate::scene::load::load_scene(None, &[]).expect("the built-in scene")
    }

    #[test]
    fn off_by_default_and_a_stride_takes_every_kth() {
        let mut scene = paper();
        assert!(!Selection::of(&scene).is_on());
        scene.output.trajectory_every = Some(3);
        let s = Selection::of(&scene);
        let taken: Vec<u64> = (0..10).filter(|&k| s.takes(k, 1.0 + k as f64, 0)).collect();
        assert_eq!(taken, [0, 3, 6, 9]);
        assert_eq!(s.count_bound(10, 1.0, 1.0, 50), 4);
    }

    #[test]
    fn phases_and_a_window_combine() {
        let mut scene = paper();
        scene.output.trajectory_phases = vec![2];
        scene.output.trajectory_from_cycle = Some(21.0);
        scene.output.trajectory_to_cycle = Some(22.0);
        let s = Selection::of(&scene);
        let period = scene.drive.period_s();
        assert!(s.takes(7, 21.5 * period, 2));
        assert!(!s.takes(7, 21.5 * period, 3));
        assert!(!s.takes(7, 22.5 * period, 2));
        scene.output.trajectory_phases.clear();
        let window_only = Selection::of(&scene);
        assert!(window_only.is_on());
        assert!(window_only.takes(7, 21.0 * period, 3));
        assert!(!window_only.takes(7, 20.9 * period, 3));
    }
}
