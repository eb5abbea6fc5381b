//! The cell list the time-driven scheme's neighbour list is built from: rebuilt from scratch
//! at each build by a counting sort, with cells at least as large as the list's cutoff, so
//! that every pair within the cutoff sits in neighbouring cells.
//!
//! Unlike the event engine's grid it has no per-cell capacity: a step may leave disks
//! overlapping, and any number of centres may share a cell.

use crate::math::{Real, Vec2};
use crate::physics::boundary::{Periodic, cell_block};

/// Disks binned into a rectangular grid: over the whole box on a periodic axis, over the span
/// of the disks' centres otherwise.
#[derive(Debug, Clone)]
pub struct CellList {
    /// The box's periods (used on periodic axes only).
    box_size: Vec2,
    wraps: Periodic,
    columns: usize,
    rows: usize,
    cell_width: Real,
    cell_height: Real,
    /// `start[c]..start[c + 1]` indexes `members` for cell c.
    start: Vec<u32>,
    members: Vec<u32>,
    cell_of: Vec<u32>,
    /// Scratch: the next free slot of each cell while filling.
    fill: Vec<u32>,
}

impl CellList {
    /// An empty list for a box of `width` × `height`; `wraps` says which axes are periodic.
    pub fn new(width: Real, height: Real, wraps: Periodic) -> Self {
        CellList {
            box_size: Vec2::new(width, height),
            wraps,
            columns: 1,
            rows: 1,
            cell_width: width,
            cell_height: height,
            start: Vec::new(),
            members: Vec::new(),
            cell_of: Vec::new(),
            fill: Vec::new(),
        }
    }

    /// Bins `positions` (inside the box on periodic axes) into cells no smaller than
    /// `min_size` in either direction.
    pub fn rebuild(&mut self, positions: &[Vec2], min_size: Real) {
        // Slightly larger than asked, so that round-off never hides a neighbour.
        let size = min_size * (1.0 + 1e-9);
        let (mut low, mut high) = (Vec2::repeat(Real::INFINITY), Vec2::repeat(Real::NEG_INFINITY));
        for p in positions {
            low = low.inf(p);
            high = high.sup(p);
        }
        // One axis: its origin, cell count and cell length.
        let axis = |wraps: bool, length: Real, low: Real, high: Real| {
            let (origin, span) = if wraps { (0.0, length) } else { (low, (high - low).max(0.0)) };
            let count = ((span / size) as usize).max(1);
            (origin, count, if wraps { span / count as Real } else { size })
        };
        let (x0, columns, cell_width) = axis(self.wraps.x, self.box_size.x, low.x, high.x);
        let (z0, rows, cell_height) = axis(self.wraps.z, self.box_size.y, low.y, high.y);
        (self.columns, self.rows, self.cell_width, self.cell_height) = (columns, rows, cell_width, cell_height);
        let cells = columns * rows;
        self.start.clear();
        self.start.resize(cells + 1, 0);
        self.cell_of.clear();
        for p in positions {
            // Truncation is the floor here: the offsets are never negative (up to round-off).
            let column = ((((p.x - x0) / cell_width).max(0.0)) as usize).min(columns - 1);
            let row = ((((p.y - z0) / cell_height).max(0.0)) as usize).min(rows - 1);
            let cell = row * columns + column;
            self.cell_of.push(cell as u32);
            self.start[cell + 1] += 1;
        }
        let mut total = 0;
        for slot in &mut self.start[1..] {
            total += *slot;
            *slot = total;
        }
        self.members.clear();
        self.members.resize(positions.len(), 0);
        self.fill.clear();
        self.fill.extend_from_slice(&self.start[..cells]);
        for (i, &cell) in self.cell_of.iter().enumerate() {
            let slot = &mut self.fill[cell as usize];
            self.members[*slot as usize] = i as u32;
            *slot += 1;
        }
    }

    /// Number of cells.
    pub fn cell_count(&self) -> usize {
        self.columns * self.rows
    }

    /// The disks in cell `cell`.
    #[inline]
    pub fn members(&self, cell: usize) -> &[u32] {
        &self.members[self.start[cell] as usize..self.start[cell + 1] as usize]
    }

    /// The cells around `cell` (itself included), each once, wrapping on periodic axes.
    #[inline]
    pub fn block(&self, cell: usize) -> ([usize; 9], usize) {
        let (column, row) = ((cell % self.columns) as isize, (cell / self.columns) as isize);
        cell_block((column - 1, column + 1), (row - 1, row + 1), (self.columns, self.rows), self.wraps)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_pcg::Pcg64;

    /// Every pair closer than `reach` is found in neighbouring cells, exactly once per
    /// unordered pair, on walled and periodic axes (brute force as the oracle).
    #[test]
    fn finds_every_close_pair_once() {
        let mut rng = Pcg64::seed_from_u64(11);
        for &(wraps, width, height, reach) in &[
            ((false, false), 10.0, 6.0, 1.0),
            ((true, false), 10.0, 6.0, 1.3),
            ((true, true), 10.0, 6.0, 1.0),
            ((true, true), 2.5, 2.5, 1.0),
            ((false, false), 2.5, 0.5, 1.0),
        ] {
            let points: Vec<Vec2> =
                (0..300).map(|_| Vec2::new(rng.random::<Real>() * width, rng.random::<Real>() * height)).collect();
            let mut list = CellList::new(width, height, Periodic { x: wraps.0, z: wraps.1 });
            list.rebuild(&points, reach);
            let image = |mut d: Vec2| {
                if wraps.0 {
                    d.x -= width * (d.x / width).round();
                }
                if wraps.1 {
                    d.y -= height * (d.y / height).round();
                }
                d
            };
            let mut found = std::collections::BTreeSet::new();
            for cell in 0..list.cell_count() {
                let (block, count) = list.block(cell);
                for &i in list.members(cell) {
                    for &other in &block[..count] {
                        for &j in list.members(other) {
                            if j > i && image(points[j as usize] - points[i as usize]).norm() < reach {
                                assert!(found.insert((i, j)), "pair ({i}, {j}) found twice");
                            }
                        }
                    }
                }
            }
            let mut expected = std::collections::BTreeSet::new();
            for i in 0..points.len() {
                for j in i + 1..points.len() {
                    if image(points[j] - points[i]).norm() < reach {
                        expected.insert((i as u32, j as u32));
                    }
                }
            }
            assert_eq!(found, expected, "wraps {wraps:?}, {width} × {height}");
        }
    }
}
