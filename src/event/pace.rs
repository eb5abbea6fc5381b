//! The pace watch: whether simulated time still advances at the run's own pace. A run that goes
//! on making events while time barely moves (a chatter in a gap, a wedge the regularisations do
//! not resolve) never stalls outright, so it is judged against itself: per window of events,
//! the simulated time per event is compared with that of the earlier windows that kept pace. A
//! window [`SLOWDOWN`] times slower is slow, and [`SLOW_WINDOWS`] slow windows in a row are a
//! crawl, reported with the disks that made its events. No seconds or units enter: only the
//! run's own history.
//!
//! [`Progress`] holds both watches of a run's progress: the stall window (events that cover
//! next to no simulated time) and the pace.

use crate::math::Real;
use serde::{Deserialize, Serialize};

/// How many times less simulated time per event than the run's pace makes a window slow.
pub const SLOWDOWN: Real = 50.0;
/// Slow windows in a row that make a crawl.
pub const SLOW_WINDOWS: u32 = 8;
/// Disks named in a crawl's report.
const NAMED: usize = 5;

/// What the pace watch remembers (part of a checkpoint: it decides when a run stops).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Pace {
    /// Simulated time and events of the windows that kept pace.
    reference: (Real, u64),
    /// Slow windows in a row so far.
    slow: u32,
    /// Events of each disk in the current window.
    hits: Vec<u32>,
}

/// A crawl, as the watch saw it.
#[derive(Debug, Clone, PartialEq)]
pub struct Crawl {
    /// Simulated time per event of the windows that kept pace, over that of the last window.
    pub slowdown: Real,
    /// The disks that made most of the last window's events, with their share of them.
    pub disks: Vec<(usize, Real)>,
}

impl Pace {
    /// A watch for `disks` disks with no history.
    pub fn new(disks: usize) -> Pace {
        Pace { reference: (0.0, 0), slow: 0, hits: vec![0; disks] }
    }

    /// Counts an event of `disk`.
    #[inline]
    pub fn hit(&mut self, disk: usize) {
        self.hits[disk] = self.hits[disk].saturating_add(1);
    }

    /// Judges a finished window of `events` events over `span` seconds of simulated time; a
    /// crawl once [`SLOW_WINDOWS`] windows in a row were slow.
    pub fn judge(&mut self, events: u64, span: Real) -> Option<Crawl> {
        let (reference_time, reference_events) = self.reference;
        let slow =
            reference_events > 0 && span * SLOWDOWN * (reference_events as Real) < reference_time * events as Real;
        let crawl = if slow {
            self.slow += 1;
            (self.slow >= SLOW_WINDOWS).then(|| Crawl {
                slowdown: (reference_time / reference_events as Real) / (span / events as Real),
                disks: self.busiest(),
            })
        } else {
            self.slow = 0;
            self.reference = (reference_time + span, reference_events + events);
            None
        };
        self.hits.fill(0);
        crawl
    }

    /// The disks with the most events in the current window, with their share of its disk events.
    fn busiest(&self) -> Vec<(usize, Real)> {
        let total: Real = self.hits.iter().map(|&h| Real::from(h)).sum();
        let mut order: Vec<usize> = (0..self.hits.len()).filter(|&i| self.hits[i] > 0).collect();
        order.sort_by_key(|&i| std::cmp::Reverse(self.hits[i]));
        order.into_iter().take(NAMED).map(|i| (i, Real::from(self.hits[i]) / total.max(1.0))).collect()
    }
}

/// The start of the current window of events: the event count and the simulated time then.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
struct Window {
    events: u64,
    time: Real,
}

/// Why a run makes no progress, as [`Progress::judge`] saw it at the end of a window.
#[derive(Debug, Clone, PartialEq)]
pub enum NoProgress {
    /// The window's `events` covered only `span` seconds, less than the stall span.
    Stalled {
        /// Events in the window.
        events: u64,
        /// Simulated time they covered, in s.
        span: Real,
    },
    /// [`SLOW_WINDOWS`] windows in a row were slow: `events` events in all.
    Crawling {
        /// Events of the slow windows.
        events: u64,
        /// The crawl.
        crawl: Crawl,
    },
}

/// The watches of a run's progress (part of a checkpoint): every `window` events, a window
/// covering less than `stall_span` seconds is a stall, and the window is judged for pace.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Progress {
    window: Window,
    pace: Pace,
}

impl Progress {
    /// The watches for `disks` disks at the start of a run.
    pub fn new(disks: usize) -> Progress {
        Progress { window: Window { events: 0, time: 0.0 }, pace: Pace::new(disks) }
    }

    /// Counts an event of `disk`.
    #[inline]
    pub fn hit(&mut self, disk: usize) {
        self.pace.hit(disk);
    }

    /// Starts loading `disk`'s count (a hint for a coming [`Progress::hit`]).
    #[inline]
    pub fn prefetch(&self, disk: usize) {
        if let Some(count) = self.pace.hits.get(disk) {
            crate::math::prefetch(count);
        }
    }

    /// After `total` events at simulated time `now`: once `window` events have passed since the
    /// window began, judges it (a stall if it covered less than `stall_span` seconds, else its
    /// pace) and begins the next.
    #[inline]
    pub fn judge(&mut self, total: u64, now: Real, window: u64, stall_span: Real) -> Option<NoProgress> {
        let events = total - self.window.events;
        if events < window {
            return None;
        }
        let span = now - self.window.time;
        if span < stall_span {
            return Some(NoProgress::Stalled { events, span });
        }
        if let Some(crawl) = self.pace.judge(events, span) {
            return Some(NoProgress::Crawling { events: u64::from(SLOW_WINDOWS) * events, crawl });
        }
        self.window = Window { events: total, time: now };
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_steady_run_never_crawls_and_a_slowdown_does_after_its_windows() {
        let mut pace = Pace::new(3);
        for _ in 0..100 {
            pace.hit(0);
            assert_eq!(pace.judge(1000, 1.0), None, "steady");
        }
        // Ten times faster events (a denser layer): not slow.
        for _ in 0..100 {
            assert_eq!(pace.judge(1000, 0.1), None);
        }
        for k in 1..=SLOW_WINDOWS {
            pace.hit(2);
            pace.hit(2);
            pace.hit(1);
            let crawl = pace.judge(1000, 1e-4);
            assert_eq!(crawl.is_some(), k == SLOW_WINDOWS, "window {k}");
            if let Some(crawl) = crawl {
                assert_eq!(crawl.disks, vec![(2, 2.0 / 3.0), (1, 1.0 / 3.0)]);
                // Reference: 200 windows of 1000 events over 110 s.
                assert!((crawl.slowdown - (110.0 / 200_000.0) / 1e-7).abs() < 1e-6 * crawl.slowdown);
            }
        }
        // A window back at pace ends the run of slow windows.
        let mut pace = Pace::new(1);
        pace.judge(1000, 1.0);
        for _ in 0..SLOW_WINDOWS - 1 {
            assert_eq!(pace.judge(1000, 1e-4), None);
        }
        assert_eq!(pace.judge(1000, 1.0), None);
        assert_eq!(pace.judge(1000, 1e-4), None, "the count starts again");
    }
}
