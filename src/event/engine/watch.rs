//! The watch on contacts that do not resolve: receding and pinned contacts, collapse episodes,
//! null pairs (touching at no approach to working precision), and the stop for a run that
//! makes no progress.

use super::{Engine, Stop, positions_round_off};
use crate::event::calendar::Calendar;
use crate::event::collapse::{Episode, Impact, Recorded, Side};
use crate::event::pace::NoProgress;
use crate::event::settle::grazing_depth;
use crate::math::{Real, Vec2};
use crate::physics::restitution::RestitutionLaw;
use crate::physics::surfaces::SurfacePredictor;
use crate::physics::tangential::Tangential;
use serde::{Deserialize, Serialize};

/// Non-approaching contacts of one disk in a row at one instant that count as pinned.
const PINNED_STREAK: u32 = 1000;

/// Two disks found touching at one instant with an approach too slow for an impulse to change
/// either stored motion, filed with their collision stamps (`i` < `j`): while neither changes,
/// their contact is not searched again at that instant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub(super) struct NullPair {
    pub(super) i: u32,
    pub(super) stamp_i: u32,
    pub(super) j: u32,
    pub(super) stamp_j: u32,
}

/// The latest run of non-approaching contacts of one disk at one instant.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
pub(super) struct Streak {
    pub(super) disk: usize,
    pub(super) time: Real,
    pub(super) count: u32,
}

impl<R: RestitutionLaw, T: Tangential, D: SurfacePredictor, C: Calendar> Engine<R, T, D, C> {
    /// The stop for a run that makes no progress (`verdict`), naming the disks and the place.
    pub(super) fn no_progress(&self, verdict: NoProgress) -> Stop {
        match verdict {
            NoProgress::Stalled { events, span } => {
                Stop::Stalled { time: self.now, events, span, disk: self.last_disk }
            }
            NoProgress::Crawling { events, crawl } => {
                let d = 2.0 * self.setup.world.disk.radius;
                let first = crawl.disks.first().map_or(self.last_disk, |&(i, _)| i);
                let at = self.position_of(&self.disks[first], self.now) / d;
                Stop::Crawling {
                    time: self.now,
                    events,
                    slowdown: crawl.slowdown,
                    disks: crawl.disks,
                    x_d: at.x,
                    z_d: at.y,
                }
            }
        }
    }

    /// Counts a predicted contact of disk `i` found not approaching when it came up. Many in a
    /// row at one instant mean the disk is pinned: touching with zero normal speed while pushed
    /// in (a disk resting on another), which impulses cannot resolve; the run stops then.
    pub(super) fn note_receding(&mut self, i: usize) -> Result<(), Stop> {
        self.counters.receding += 1;
        let Streak { disk, time, count } = self.receding_streak;
        let count = if disk == i && time == self.now { count + 1 } else { 1 };
        self.receding_streak = Streak { disk: i, time: self.now, count };
        if count >= PINNED_STREAK {
            return Err(Stop::Pinned { disk: i, time: self.now, events: PINNED_STREAK });
        }
        Ok(())
    }

    /// Books `impact`, a collision of the given disks (one: with the container), for collapse
    /// detection; an episode is filed, and stops the run if the scene says so.
    pub(super) fn watch_collapse(&mut self, disks: &[usize], impact: Impact) -> Result<(), Stop> {
        let now = self.now;
        for (k, &i) in disks.iter().enumerate() {
            let partner = (disks.len() == 2).then(|| disks[1 - k]);
            let touching_previous = self
                .collapse
                .previous_partner(i)
                .is_some_and(|previous| Some(previous) != partner && self.touching(i, previous));
            let side = Side { disk: i, partner, touching_previous };
            if let Some(recorded) = self.collapse.record(side, now, impact) {
                let episode = self.episode(i, recorded, impact.regularised);
                self.collapse.file(episode.clone());
                if self.collapse.rules().stop {
                    return Err(Stop::Collapse(episode));
                }
            }
        }
        Ok(())
    }

    /// Whether free disks `i` and `j` (brought to now, touching along `n`) close so nearly
    /// tangentially that, left alone, they would overlap by less than `depth` (the round-off of
    /// their positions) before they separate: to working precision they do not approach (a
    /// null contact, exact while neither changes: their relative motion is straight).
    pub(super) fn grazes(&self, i: usize, j: usize, n: Vec2, a: Vec2, b: Vec2, depth: Real) -> bool {
        let approach = (a - b).dot(&n);
        if self.disks[i].riding() || self.disks[j].riding() || approach <= 0.0 {
            return false;
        }
        grazing_depth(approach, b - a, 2.0 * self.setup.world.disk.radius) <= depth
    }

    /// Pair (i, j), touching at no approach to working precision, is not searched again at this
    /// instant unless one of them changes (see `null_pairs`); both are predicted again, and the
    /// non-event of disk `noted` counts as `receding`.
    pub(super) fn null_contact(&mut self, (i, j): (usize, usize), noted: usize) -> Result<(), Stop> {
        self.note_null_pair(i, j);
        self.note_receding(noted)?;
        self.predict(i);
        self.predict(j);
        Ok(())
    }

    /// Whether disks `i` and `j` touch now to the round-off of their positions.
    #[inline(never)]
    pub(super) fn touching(&self, i: usize, j: usize) -> bool {
        let (p, q) = (self.position_of(&self.disks[i], self.now), self.position_of(&self.disks[j], self.now));
        let gap = self.nearest_image(q - p).norm() - 2.0 * self.setup.world.disk.radius;
        gap <= positions_round_off([p, q])
    }

    /// The episode completed by disk `i` now: it and its neighbours in an accumulating run too.
    fn episode(&self, i: usize, recorded: Recorded, regularised: bool) -> Episode {
        let d = 2.0 * self.setup.world.disk.radius;
        let position = self.position_of(&self.disks[i], self.now);
        let (column, row) = self.grid.coordinates(self.disks[i].cell as usize);
        let (c, r) = (column as isize, row as isize);
        let mut disks = vec![i];
        let (cells, count) = self.grid.block((c - 1, c + 1), (r - 1, r + 1));
        for &cell in &cells[..count] {
            for &j in self.grid.members(cell) {
                if j as usize != i && self.collapse.run(j as usize) > 0 {
                    disks.push(j as usize);
                }
            }
        }
        Episode {
            time_s: self.now,
            disks,
            x_d: position.x / d,
            z_d: position.y / d,
            collisions: recorded.run,
            accumulation_s: recorded.accumulation,
            regularised,
        }
    }

    /// Files disks `i` and `j` as a null pair now (see `null_pairs`).
    pub(super) fn note_null_pair(&mut self, i: usize, j: usize) {
        let (i, j) = (i.min(j), i.max(j));
        let entry = NullPair { i: i as u32, stamp_i: self.disks[i].stamp, j: j as u32, stamp_j: self.disks[j].stamp };
        self.null_pairs.at(self.now).push(entry);
    }

    /// Whether disks `i` and `j`, unchanged since, were filed as a null pair now.
    #[inline(never)]
    pub(super) fn is_null_pair(&self, i: usize, j: usize) -> bool {
        let (i, j) = (i.min(j), i.max(j));
        self.null_pairs.get(self.now).iter().any(|pair| {
            (pair.i as usize, pair.j as usize) == (i, j)
                && pair.stamp_i == self.disks[i].stamp
                && pair.stamp_j == self.disks[j].stamp
        })
    }
}
