//! Inelastic-collapse bookkeeping: per-disk bursts of rapid collisions, collapse episodes, and
//! the TC rule (Luding & McNamara 1998) that decides which collisions are made elastic.

use crate::math::Real;
use serde::{Deserialize, Serialize};

/// The scene's collapse rules, in SI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CollapseRules {
    /// TC contact duration t_c: a collision of a disk that collided less than this long ago is
    /// elastic and smooth. 0 turns the TC model off.
    pub contact_time: Real,
    /// Longest interval between two collisions of a disk that counts as rapid.
    pub rapid_interval: Real,
    /// Consecutive rapid collisions of one disk that make an episode.
    pub max_rapid: u32,
    /// Stop the run at the first episode (otherwise record it and go on).
    pub stop: bool,
}

/// One collapse episode as summary.json reports it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Episode {
    /// Simulated time of detection, in s.
    pub time_s: Real,
    /// The disk whose burst reached the threshold, then its neighbours in a burst too.
    pub disks: Vec<usize>,
    /// Where: the first disk's centre, in diameters from the bottom-left corner of the
    /// container at rest.
    pub x_d: Real,
    /// Height of that centre, in diameters.
    pub z_d: Real,
    /// Consecutive rapid collisions of the first disk.
    pub collisions: u32,
}

/// A disk's recent collisions.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
struct Burst {
    last: Real,
    rapid: u32,
}

/// Everything the engine tracks about collapse.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CollapseLog {
    rules: CollapseRules,
    bursts: Vec<Burst>,
    /// Episodes detected.
    pub episodes: u64,
    /// The first episode.
    pub first: Option<Episode>,
    /// The most recent episode.
    pub latest: Option<Episode>,
    /// Collisions made elastic and smooth by the TC rule.
    pub tc_collisions: u64,
}

impl CollapseLog {
    /// A log for `disks` disks that have not collided yet.
    pub fn new(rules: CollapseRules, disks: usize) -> Self {
        CollapseLog {
            rules,
            bursts: vec![Burst { last: Real::NEG_INFINITY, rapid: 0 }; disks],
            episodes: 0,
            first: None,
            latest: None,
            tc_collisions: 0,
        }
    }

    /// The rules in force.
    pub fn rules(&self) -> &CollapseRules {
        &self.rules
    }

    /// Whether disk `i` collided less than t_c before `now` (the TC rule).
    #[inline]
    pub fn in_contact(&self, i: usize, now: Real) -> bool {
        now - self.bursts[i].last < self.rules.contact_time
    }

    /// Whether the TC rule applies to a collision of `disks` at `now` (any of them in contact);
    /// counts it in `tc_collisions` if so.
    pub fn tc_applies(&mut self, disks: &[usize], now: Real) -> bool {
        let tc = disks.iter().any(|&i| self.in_contact(i, now));
        self.tc_collisions += u64::from(tc);
        tc
    }

    /// Records a collision of disk `i` at `now`; true when it completes an episode (the
    /// disk's burst then starts again from zero).
    #[inline]
    pub fn record(&mut self, i: usize, now: Real) -> bool {
        let burst = &mut self.bursts[i];
        burst.rapid = if now - burst.last < self.rules.rapid_interval { burst.rapid + 1 } else { 0 };
        burst.last = now;
        if burst.rapid >= self.rules.max_rapid {
            burst.rapid = 0;
            true
        } else {
            false
        }
    }

    /// Consecutive rapid collisions of disk `i` so far.
    pub fn rapid(&self, i: usize) -> u32 {
        self.bursts[i].rapid
    }

    /// Files an episode.
    pub fn file(&mut self, episode: Episode) {
        self.episodes += 1;
        if self.first.is_none() {
            self.first = Some(episode.clone());
        }
        self.latest = Some(episode);
    }
}
