//! The event calendar: one entry per key (a disk, the sampler, the end of the run), updated in
//! place, so no stale entries pile up. Behind a small trait so that a plain reference calendar
//! can check the fast one.

use crate::math::Real;
use crate::memory::huge_vec;
use nohash_hasher::BuildNoHashHasher;
use priority_queue::PriorityQueue;
use std::cmp::{Ordering, Reverse};

/// A calendar holding exactly one time per key in `0..keys`; +∞ means "nothing scheduled".
pub trait Calendar: 'static {
    /// A calendar with `keys` keys, all at +∞.
    fn with_keys(keys: usize) -> Self;
    /// Sets the time of `key`'s next event.
    fn set(&mut self, key: usize, time: Real);
    /// The earliest (key, time); ties go to the lower key, so runs are deterministic.
    fn first(&self) -> (usize, Real);
    /// The time set for `key`. The order of `first` depends on these times only, so a
    /// calendar rebuilt from them (a checkpoint) continues exactly.
    fn time_of(&self, key: usize) -> Real;
    /// Starts loading what a coming [`Calendar::set`] of `key` will touch (a hint; by default
    /// nothing).
    #[inline]
    fn prefetch(&self, _key: usize) {}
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

    fn time_of(&self, key: usize) -> Real {
        self.queue.get_priority(&key).map_or(Real::INFINITY, |Reverse((time, _))| time.0)
    }
}

/// A tournament tree: a complete binary tree over the keys whose every node holds the earliest
/// entry below it. An update rewrites one leaf-to-root path over a contiguous array, stopping as
/// soon as a node comes out unchanged; no hashing, no allocation, no data-dependent branches.
///
/// An entry packs (time, key) into one `u128` whose integer order is the calendar's order: the
/// bits of a non-negative f64 order as the number does (+∞ last), and the key breaks ties.
pub struct TreeCalendar {
    /// Node 1 is the root, node k has children 2k and 2k + 1; leaf `key` is node `leaves + key`
    /// (`leaves` is the number of keys, at least 2).
    nodes: Vec<u128>,
    leaves: usize,
}

/// The packed entry of `key` at `time` ≥ 0.
#[inline]
fn pack(time: Real, key: usize) -> u128 {
    // Adding 0.0 turns −0.0 into +0.0, whose bits order correctly.
    (u128::from((time + 0.0).to_bits()) << 32) | key as u128
}

impl Calendar for TreeCalendar {
    fn with_keys(keys: usize) -> Self {
        // Any number of leaves makes a tournament: every node below the root has its parent
        // above it, and the packed order decides every match, whatever the tree's shape.
        let leaves = keys.max(2);
        let mut nodes = huge_vec(2 * leaves, 0);
        for key in 0..leaves {
            nodes[leaves + key] = pack(Real::INFINITY, key);
        }
        for node in (1..leaves).rev() {
            nodes[node] = nodes[2 * node].min(nodes[2 * node + 1]);
        }
        TreeCalendar { nodes, leaves }
    }

    #[inline]
    fn set(&mut self, key: usize, time: Real) {
        debug_assert!(time >= 0.0, "event time {time} for key {key} is negative or NaN");
        assert!(key < self.leaves, "calendar key {key} out of range");
        let mut node = self.leaves + key;
        let nodes = self.nodes.as_mut_slice();
        nodes[node] = pack(time, key);
        while node > 1 {
            // SAFETY: node < 2 · leaves = nodes.len() (it starts at a leaf and only halves), so
            // node | 1, node & !1 and node / 2 are in bounds too.
            let winner = unsafe { (*nodes.get_unchecked(node & !1)).min(*nodes.get_unchecked(node | 1)) };
            node /= 2;
            let parent = unsafe { nodes.get_unchecked_mut(node) };
            if *parent == winner {
                break;
            }
            *parent = winner;
        }
    }

    #[inline]
    fn first(&self) -> (usize, Real) {
        let root = self.nodes[1];
        ((root & 0xFFFF_FFFF) as usize, Real::from_bits((root >> 32) as u64))
    }

    fn time_of(&self, key: usize) -> Real {
        Real::from_bits((self.nodes[self.leaves + key] >> 32) as u64)
    }

    #[inline]
    fn prefetch(&self, key: usize) {
        // The leaf and its parent: the levels above are shared by many keys and stay cached.
        if let Some(leaf) = self.nodes.get(self.leaves + key) {
            crate::math::prefetch(leaf);
            crate::math::prefetch(&self.nodes[(self.leaves + key) / 2]);
        }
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

    fn time_of(&self, key: usize) -> Real {
        self.times[key]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heap_tree_and_scan_agree_on_a_sequence_of_updates() {
        for keys in [1, 2, 3, 50, 64, 65] {
            agree::<HeapCalendar>(keys);
            agree::<TreeCalendar>(keys);
        }
    }

    fn agree<C: Calendar>(keys: usize) {
        let mut fast = C::with_keys(keys);
        let mut scan = ScanCalendar::with_keys(keys);
        assert_eq!(fast.first().1, Real::INFINITY);
        let mut x: u64 = 12345;
        for step in 0..5000 {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let key = (x >> 33) as usize % keys;
            let time = if step % 7 == 0 { Real::INFINITY } else { ((x >> 11) % 1000) as Real };
            fast.set(key, time);
            scan.set(key, time);
            if scan.first().1.is_finite() {
                assert_eq!(fast.first(), scan.first());
            }
            assert_eq!(fast.time_of(key).to_bits(), scan.time_of(key).to_bits());
        }
    }
}
