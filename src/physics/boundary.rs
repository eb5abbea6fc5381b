//! The container's surfaces as both schemes meet them: which surface a contact is with, where
//! it is (the unit normal towards it and the gap), the surface's velocity, the collision with
//! it and how that is reported. The event engine and the time-driven scheme predict with
//! `predict/` (through `physics::surfaces` for the moving plate) and collide through here.

use super::collide::{Motion, SurfaceOutcome, disk_surface};
use super::drive::Drive;
use super::energy::DiskProperties;
use super::restitution::RestitutionLaw;
use super::tangential::Tangential;
use crate::math::{Real, Vec2};
use crate::observer::{CollisionEvent, CollisionKind};
use crate::predict::profile::{Profile, SquareWave};
use crate::scene::model::{Bottom, Scene, Sides};
use serde::{Deserialize, Serialize};

/// A surface of the container a disk can touch. The order (derived) breaks ties between
/// contacts found at one time in the time-driven scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Surface {
    /// The side wall at x = 0.
    LeftWall,
    /// The side wall at x = width.
    RightWall,
    /// The plate: the flat bottom, or a gap floor of a structured bottom.
    Bottom,
    /// The lid, at the container's height above the plate's mean level.
    Lid,
    /// A bump's top (structured bottom).
    Top,
    /// A vertical face of the structured bottom (index in `Profile::faces`).
    Face(u32),
    /// The convex corner on top of a face (index in `Profile::faces`).
    Corner(u32),
}

/// The scene's structured bottom in metres (None for a flat or periodic bottom).
pub fn structure_of(scene: &Scene) -> Option<SquareWave> {
    let d = scene.disks.diameter_m;
    match scene.bottom {
        Bottom::Structured { period_d, bump_d, height_d, offset_d, .. } => {
            Some(SquareWave { period: period_d * d, bump: bump_d * d, height: height_d * d, offset: offset_d * d })
        }
        Bottom::Flat | Bottom::Periodic => None,
    }
}

/// The container's walls at one instant: its width and height, and the structured bottom if
/// there is one; the plate's height is given with each query.
#[derive(Debug, Clone, Copy)]
pub struct Container<'a> {
    /// Inner width, in m.
    pub width: Real,
    /// Height from the plate's mean level to the lid, in m.
    pub height: Real,
    /// The structured bottom (None: flat).
    pub profile: Option<&'a Profile>,
}

/// Where a disk touches a surface: the unit normal from its centre towards the surface and
/// the gap (negative when it overlaps).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Touch {
    /// Unit normal, from the disk's centre towards the surface.
    pub normal: Vec2,
    /// Distance from the disk's rim to the surface, in m.
    pub gap: Real,
}

/// A disk meeting a surface at one instant, as both schemes collide it: the surface, where
/// the disk touches it and the surface's velocity (the container moves as one, vertically).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceContact {
    /// The surface met.
    pub surface: Surface,
    /// The unit normal towards it and the gap.
    pub touch: Touch,
    /// The surface's velocity, in m/s.
    pub wall_velocity: Vec2,
}

impl SurfaceContact {
    /// The normal speed of a disk moving at `velocity` towards the surface (> 0: approaching).
    #[inline]
    pub fn approach(&self, velocity: Vec2) -> Real {
        (velocity - self.wall_velocity).dot(&self.touch.normal)
    }

    /// The collision of a disk in motion `a` with the surface under `law` and `tangential`; it
    /// is applied only when the disk approaches (`normal_speed > 0`).
    #[inline]
    pub fn collide<R: RestitutionLaw, T: Tangential>(
        &self,
        law: &R,
        tangential: &T,
        disk: &DiskProperties,
        a: Motion,
    ) -> SurfaceOutcome {
        disk_surface(law, tangential, disk, self.touch.normal, self.wall_velocity, a)
    }

    /// Disk `i`'s collision `outcome` at `time`, as observers and the ledger see it.
    #[inline]
    pub fn event(&self, outcome: &SurfaceOutcome, time: Real, i: usize) -> CollisionEvent {
        outcome.event(time, self.surface.collision_kind(i))
    }
}

impl Container<'_> {
    /// The contact at time `t` of a disk of radius `r` centred at `p` with `surface`, the
    /// container moving as `drive` says.
    #[inline]
    pub fn contact<D: Drive>(&self, surface: Surface, p: Vec2, r: Real, drive: &D, t: Real) -> SurfaceContact {
        let touch = self.touch(surface, p, r, drive.height(t));
        SurfaceContact { surface, touch, wall_velocity: Vec2::new(0.0, drive.velocity(t)) }
    }

    /// The contact of a disk of radius `r` centred at `p` with `surface`, the plate's mean
    /// level being at `plate`.
    pub fn touch(&self, surface: Surface, p: Vec2, r: Real, plate: Real) -> Touch {
        let height = self.profile.map_or(0.0, |profile| profile.shape.height);
        let face = |k: u32| self.profile.map_or((0.0, false), |profile| profile.faces[k as usize]);
        let (normal, gap) = match surface {
            Surface::LeftWall => (Vec2::new(-1.0, 0.0), p.x - r),
            Surface::RightWall => (Vec2::new(1.0, 0.0), self.width - p.x - r),
            Surface::Bottom => (Vec2::new(0.0, -1.0), p.y - r - plate),
            Surface::Lid => (Vec2::new(0.0, 1.0), plate + self.height - p.y - r),
            Surface::Top => (Vec2::new(0.0, -1.0), p.y - r - plate - height),
            Surface::Face(k) => match face(k) {
                (x, true) => (Vec2::new(1.0, 0.0), x - p.x - r),
                (x, false) => (Vec2::new(-1.0, 0.0), p.x - x - r),
            },
            Surface::Corner(k) => {
                let dr = Vec2::new(face(k).0, plate + height) - p;
                let distance = dr.norm();
                (dr / distance, distance - r)
            }
        };
        Touch { normal, gap }
    }
}

impl Surface {
    /// How disk `i`'s collision with this surface is reported to observers: the structured
    /// bottom reports as the bottom (the counters tell its pieces apart).
    pub fn collision_kind(self, i: usize) -> CollisionKind {
        match self {
            Surface::LeftWall => CollisionKind::LeftWall(i),
            Surface::RightWall => CollisionKind::RightWall(i),
            Surface::Lid => CollisionKind::Lid(i),
            Surface::Bottom | Surface::Top | Surface::Face(_) | Surface::Corner(_) => CollisionKind::Bottom(i),
        }
    }

    /// A side wall or a vertical piece of the structured bottom (a face or its corner): the
    /// surfaces that push a disk sideways.
    pub fn is_sideways(self) -> bool {
        matches!(self, Surface::LeftWall | Surface::RightWall | Surface::Face(_) | Surface::Corner(_))
    }
}

/// Which axes of the container wrap around: x without side walls, z without bottom and lid.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Periodic {
    /// Periodic sides (`container.sides: Periodic`).
    pub x: bool,
    /// Periodic top and bottom (`bottom: Periodic`).
    pub z: bool,
}

impl Periodic {
    /// The periodic axes of `scene`.
    pub fn of(scene: &Scene) -> Periodic {
        Periodic { x: scene.container.sides == Sides::Periodic, z: scene.bottom == Bottom::Periodic }
    }
}

/// The cells of a block of a grid of `shape` = (columns, rows) cells, row-major: the inclusive
/// ranges `columns` × `rows` (at most three each), each cell once, wrapped on the axes that
/// `wraps` and clipped on the others. Both schemes' cell grids take their 3 × 3 blocks from it.
#[inline(always)]
pub fn cell_block(
    columns: (isize, isize),
    rows: (isize, isize),
    shape: (usize, usize),
    wraps: Periodic,
) -> ([usize; 9], usize) {
    let (column_list, column_count) = axis_cells(columns, shape.0, wraps.x);
    let (row_list, row_count) = axis_cells(rows, shape.1, wraps.z);
    let mut cells = [0; 9];
    let mut count = 0;
    for &row in &row_list[..row_count] {
        for &column in &column_list[..column_count] {
            cells[count] = row * shape.0 + column;
            count += 1;
        }
    }
    (cells, count)
}

/// The cells of `range` on an axis of `n` cells, each once: wrapped on a periodic axis (one of
/// fewer cells than the range is covered once), clipped on a walled one.
#[inline(always)]
fn axis_cells(range: (isize, isize), n: usize, periodic: bool) -> ([usize; 3], usize) {
    if periodic && range.1 - range.0 >= n as isize {
        return ([0, 1, 2], n);
    }
    let (low, high) = if periodic { range } else { (range.0.max(0), range.1.min(n as isize - 1)) };
    let mut list = [0; 3];
    let mut count = 0;
    for k in low..=high {
        list[count] = if periodic { k.rem_euclid(n as isize) as usize } else { k as usize };
        count += 1;
    }
    (list, count)
}

/// The container's periods: the nearest periodic image of a separation, on the axes that wrap
/// (x without side walls, z without bottom and lid).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Periods {
    /// Width and height of the box (one period on a periodic axis).
    pub period: Vec2,
    /// Half a period on a periodic axis, +∞ on a walled one.
    half: Vec2,
}

impl Periods {
    /// The periods of a `width` × `height` box whose axes wrap as `periodic` says.
    pub fn new(width: Real, height: Real, periodic: Periodic) -> Self {
        let half = |wraps: bool, length: Real| if wraps { 0.5 * length } else { Real::INFINITY };
        Periods { period: Vec2::new(width, height), half: Vec2::new(half(periodic.x, width), half(periodic.z, height)) }
    }

    /// The nearest periodic image of a separation shorter than one period (the separation
    /// itself on a walled axis); without branches, so that the compiler can vectorise it.
    #[inline]
    pub fn nearest_image(&self, dr: Vec2) -> Vec2 {
        let fold = |x: Real, period: Real, half: Real| {
            x - period * Real::from(u8::from(x > half)) + period * Real::from(u8::from(x < -half))
        };
        Vec2::new(fold(dr.x, self.period.x, self.half.x), fold(dr.y, self.period.y, self.half.y))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sorted((cells, count): ([usize; 9], usize)) -> Vec<usize> {
        let mut cells = cells[..count].to_vec();
        cells.sort();
        cells
    }

    /// A block is clipped at walls, wrapped across periodic axes, and covers a periodic axis
    /// of fewer cells than the block once (each pair of cells is then scanned once).
    #[test]
    fn cell_blocks_clip_at_walls_wrap_on_periodic_axes_and_repeat_no_cell() {
        let walled = Periodic { x: false, z: false };
        assert_eq!(sorted(cell_block((-1, 1), (-1, 1), (4, 4), walled)), vec![0, 1, 4, 5]);
        let periodic = Periodic { x: true, z: true };
        assert_eq!(sorted(cell_block((-1, 1), (-1, 1), (4, 4), periodic)), vec![0, 1, 3, 4, 5, 7, 12, 13, 15]);
        assert_eq!(sorted(cell_block((0, 2), (-1, 1), (2, 4), periodic)), vec![0, 1, 2, 3, 6, 7]);
        let sides = Periodic { x: true, z: false };
        assert_eq!(sorted(cell_block((3, 5), (2, 4), (5, 4), sides)), vec![10, 13, 14, 15, 18, 19]);
    }
}
