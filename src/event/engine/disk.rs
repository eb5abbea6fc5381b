//! The disk record as the engine stores it, its free flight, and the grid on which resting
//! disks keep their horizontal references.

use crate::math::{Real, Vec2};
use serde::{Deserialize, Serialize};

/// One disk as the engine stores it: its state at its own last update time, in one cache line
/// (64 bytes: a scan of the neighbours reads one line per candidate). A resting disk's booked
/// time, which no scan reads, is kept beside it (`Engine::booked`).
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[repr(C, align(64))]
pub(super) struct Disk {
    pub(super) position: Vec2,
    pub(super) velocity: Vec2,
    pub(super) spin: Real,
    /// When `position` and `velocity` were stored; of a resting disk, when its horizontal
    /// reference was set (kept while its horizontal velocity is, so that disks sliding together
    /// stay apart to the bit).
    pub(super) time: Real,
    /// Bumped at every collision; predictions that named an older stamp are stale.
    pub(super) stamp: u32,
    pub(super) cell: u32,
    pub(super) slot: u32,
    /// What the disk rests on: `FREE` (in flight), `BOTTOM`, `LID` (pressed against it while
    /// the container pulls down faster than gravity), or the index of a resting disk. A resting
    /// disk moves with the container vertically: its stored `position.y` is its centre's height
    /// above the bottom's surface, and its stored `velocity.y` is unused.
    pub(super) support: u32,
}

/// `Disk::support` of a disk in free flight.
pub(super) const FREE: u32 = u32::MAX;
/// `Disk::support` of a disk resting on the bottom.
pub(super) const BOTTOM: u32 = u32::MAX - 1;
/// `Disk::support` of a disk resting against the lid (the container's acceleration below −g).
pub(super) const LID: u32 = u32::MAX - 2;

impl Disk {
    /// Whether the disk rests on the bottom, against the lid or on a resting disk.
    #[inline]
    pub(super) fn riding(&self) -> bool {
        self.support != FREE
    }

    /// Whether the disk rests on the container itself (the bottom or the lid): the foot of
    /// its stack.
    #[inline]
    pub(super) fn is_foot(&self) -> bool {
        self.support == BOTTOM || self.support == LID
    }

    /// Position at `t` in free flight.
    #[inline]
    pub(super) fn position_at(&self, t: Real, g: Real) -> Vec2 {
        let dt = t - self.time;
        Vec2::new(self.position.x + self.velocity.x * dt, self.position.y + (self.velocity.y - 0.5 * g * dt) * dt)
    }

    /// Velocity at `t` in free flight.
    #[inline]
    pub(super) fn velocity_at(&self, t: Real, g: Real) -> Vec2 {
        Vec2::new(self.velocity.x, self.velocity.y - g * (t - self.time))
    }
}

/// The spacing of the grid on which resting disks keep their horizontal references: the ulp
/// of twice the width, a power of two at least the ulp of any x in the container, so that
/// every multiple of it there is exact and so is every sum of two. A stack of resting disks
/// moves as one (one displacement for all); rounded in each disk's own binade of x, that
/// displacement moved disks at x either side of 2⁻⁵ m by different amounts, over and over
/// (the paper scene at Γ = 0.9: a stack's disks 5.8e-11 d into each other after 20 cycles).
pub(super) fn x_spacing(width: Real) -> Real {
    let binade = Real::from_bits((2.0 * width).to_bits() & 0x7ff0_0000_0000_0000);
    binade * Real::EPSILON
}

/// `x` rounded to the nearest multiple of `spacing` (a power of two: exact but for the rounding).
#[inline]
pub(super) fn on_x_grid(x: Real, spacing: Real) -> Real {
    (x / spacing).round() * spacing
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn displacements_on_the_x_grid_keep_a_stack_rigid_across_a_binade() {
        // Two disks of a stack one diameter apart either side of x = 2⁻⁵ m, in a 0.06 m box,
        // moved 100 000 times by the same small displacements.
        let spacing = x_spacing(0.06);
        assert_eq!(spacing, 2f64.powi(-4 - 52));
        let (x, d) = (0.0312, 3e-4);
        let (mut a, mut b) = (on_x_grid(x, spacing), on_x_grid(x + d, spacing));
        let (mut plain_a, mut plain_b) = (x, x + d);
        let (gap, plain_gap) = (b - a, plain_b - plain_a);
        for k in 0..100_000 {
            let step = 1e-10 * (0.618 * Real::from(k)).sin().abs();
            let snapped = on_x_grid(step, spacing);
            (a, b) = (on_x_grid(a + snapped, spacing), on_x_grid(b + snapped, spacing));
            (plain_a, plain_b) = (plain_a + step, plain_b + step);
        }
        assert!(a > 2f64.powi(-5) - d && a < 2f64.powi(-5) && b > 2f64.powi(-5), "{a} {b}");
        assert_eq!(b - a, gap, "on the grid the stack stays rigid");
        // Rounded in each disk's own binade, the same displacements move them apart: the drift
        // the grid removes.
        assert!(((plain_b - plain_a) - plain_gap).abs() > 1e-17, "{}", (plain_b - plain_a) - plain_gap);
    }
}
