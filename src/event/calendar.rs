//! The event calendar: one entry per key (a disk, the sampler, the end of the run), updated in
//! place, so no stale entries pile up. Behind a small trait so that a plain reference calendar
//! can check the fast one.

use crate::math::Real;
use nohash_hasher::BuildNoHashHasher;
use priority_queue::PriorityQueue;
use std::cmp::{Ordering, Reverse};

/// A calendar holding exactly one time per key in `0..keys`; +∞ means "nothing scheduled".
pub trait Calendar {
    /// A calendar with `keys` keys, all at +∞.
    fn with_keys(keys: usize) -> Self;
    /// Sets the time of `key`'s next event.
    fn set(&mut self, key: usize, time: Real);
    /// The earliest (key, time); ties go to the lower key, so runs are deterministic.
    fn first(&self) -> (usize, Real);
}

/// An event time with a total order (times are never NaN; the order is `f64::total_cmp`).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Time(Real);

impl Eq for Time {}
impl PartialOrd for Time {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Time {
    fn cmp(&self, other: &Self) -> Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// The production calendar: an indexed binary heap from the priority-queue crate.
pub struct HeapCalendar {
    queue: PriorityQueue<usize, Reverse<(Time, usize)>, BuildNoHashHasher<usize>>,
}

impl Calendar for HeapCalendar {
    fn with_keys(keys: usize) -> Self {
        let mut queue = PriorityQueue::with_capacity_and_hasher(keys, BuildNoHashHasher::default());
        for key in 0..keys {
            queue.push(key, Reverse((Time(Real::INFINITY), key)));
        }
        HeapCalendar { queue }
    }

    #[inline]
    fn set(&mut self, key: usize, time: Real) {
        debug_assert!(!time.is_nan(), "NaN event time for key {key}");
        self.queue.change_priority(&key, Reverse((Time(time), key)));
    }

    #[inline]
    fn first(&self) -> (usize, Real) {
        let (&key, Reverse((time, _))) = self.queue.peek().expect("calendar has keys");
        (key, time.0)
    }
}

/// The reference calendar: a plain array scanned in full, obviously right and slow.
pub struct ScanCalendar {
    times: Vec<Real>,
}

impl Calendar for ScanCalendar {
    fn with_keys(keys: usize) -> Self {
        ScanCalendar { times: vec![Real::INFINITY; keys] }
    }

    fn set(&mut self, key: usize, time: Real) {
        self.times[key] = time;
    }

    fn first(&self) -> (usize, Real) {
        let mut best = (0, self.times[0]);
        for (key, &time) in self.times.iter().enumerate().skip(1) {
            if time < best.1 {
                best = (key, time);
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heap_and_scan_agree_on_a_sequence_of_updates() {
        let mut heap = HeapCalendar::with_keys(50);
        let mut scan = ScanCalendar::with_keys(50);
        let mut x: u64 = 12345;
        for step in 0..5000 {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let key = (x >> 33) as usize % 50;
            let time = if step % 7 == 0 { Real::INFINITY } else { ((x >> 11) % 1000) as Real };
            heap.set(key, time);
            scan.set(key, time);
            assert_eq!(heap.first(), scan.first());
        }
    }
}
