//! Time until a disk touches a straight wall: a vertical side wall (linear in time) or a fixed
//! horizontal floor or lid under gravity (a quadratic).

use super::quadratic::{time_down_through, time_up_through};
use crate::math::Real;

/// Time until a disk at `x` moving with `vx` touches a vertical wall at `wall` (its centre is
/// `radius` away), approaching from the side the disk is on; None if it moves away.
///
/// Overlapping by round-off and approaching gives 0.
#[inline]
pub fn time_to_vertical_wall(x: Real, vx: Real, radius: Real, wall: Real, wall_on_left: bool) -> Option<Real> {
    let (gap, closing) = if wall_on_left { (x - radius - wall, -vx) } else { (wall - x - radius, vx) };
    (closing > 0.0).then(|| (gap / closing).max(0.0))
}

/// Time until a disk whose centre is `height_above` above the contact level (floor + r),
/// moving up with `vz` under gravity `g`, lands on a fixed floor; infinite if never.
#[inline]
pub fn time_to_fixed_floor(height_above: Real, vz: Real, g: Real) -> Real {
    time_down_through(height_above, vz, g)
}

/// Time until a disk whose centre is `height_below` below the contact level (lid − r), moving
/// up with `vz`, touches a fixed lid; None if it turns first.
#[inline]
pub fn time_to_fixed_lid(height_below: Real, vz: Real, g: Real) -> Option<Real> {
    if height_below <= 0.0 && vz > 0.0 {
        return Some(0.0);
    }
    time_up_through(height_below.max(0.0), vz, g)
}
