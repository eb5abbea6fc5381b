//! The cell list of the event engine: a fixed grid in the lab frame, cells at least one
//! diameter wide, so that a disk can only touch disks in its own and the 8 surrounding cells.

use crate::math::{Real, prefetch};
use crate::memory::huge_vec;
use crate::physics::boundary::{Periodic, cell_block};

/// Most slots a cell can have: cells are narrower than two diameters either way (see
/// [`Grid::new`]), so 3 × 3 sub-cells of diagonal below d.
pub const MAX_CAPACITY: usize = 9;

/// Room for the members of a block of 9 cells as [`Grid::gather`] copies them (whole rows of
/// [`MAX_CAPACITY`] slots, the last one starting at most 8 full cells in).
pub const GATHERED: usize = 9 * MAX_CAPACITY + MAX_CAPACITY;

/// The members of every cell of a [`Grid`], as a checkpoint holds them.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct GridMembers {
    slots: Vec<u32>,
    counts: Vec<u32>,
}

/// A rectangular grid of cells over [0, width] × [bottom, top], each holding its disks.
///
/// Members are stored inline, `capacity` slots per cell, so that scanning a row of cells reads
/// contiguous memory. The capacity is the number of sub-cells of diagonal below (1 − 10⁻³) d
/// the cell divides into: each holds at most one centre of disks that overlap by less than
/// 10⁻³ d (0.29 d for cells of about 1 d), so a cell that overflows (`insert` None) means
/// overlaps no round-off makes.
pub struct Grid {
    /// Number of columns.
    pub columns: usize,
    /// Number of rows.
    pub rows: usize,
    /// Cell width in m (≥ one diameter).
    pub cell_width: Real,
    /// Cell height in m (≥ one diameter).
    pub cell_height: Real,
    /// Height of the grid's lower edge in m.
    pub bottom: Real,
    /// Whether columns and rows wrap around (periodic axes).
    wraps: Periodic,
    capacity: usize,
    slots: Vec<u32>,
    /// Members of each cell (at most [`MAX_CAPACITY`]).
    counts: Vec<u8>,
}

impl Grid {
    /// A grid over `[0, width] × [bottom, top]` with cells no smaller than `min_size`;
    /// `wraps` says which of the two axes are periodic.
    pub fn new(width: Real, bottom: Real, top: Real, min_size: Real, wraps: Periodic) -> Self {
        // Slightly larger than d, so that round-off in positions never hides a neighbour.
        let size = min_size * (1.0 + 1e-6);
        let columns = ((width / size).floor() as usize).max(1);
        let rows = (((top - bottom) / size).floor() as usize).max(1);
        let (cell_width, cell_height) = (width / columns as Real, (top - bottom) / rows as Real);
        // Sub-cells of diagonal below (1 − 10⁻³) d: the margin is far above any round-off.
        let per_side =
            |length: Real| (length * std::f64::consts::SQRT_2 / (min_size * (1.0 - 1e-3))).floor() as usize + 1;
        let capacity = per_side(cell_width) * per_side(cell_height);
        assert!(capacity <= MAX_CAPACITY, "cells narrower than 2 d hold at most {MAX_CAPACITY} centres");
        Grid {
            columns,
            rows,
            cell_width,
            cell_height,
            bottom,
            wraps,
            capacity,
            // MAX_CAPACITY slots of slack after the last cell, read (never used) by `gather`.
            slots: huge_vec(columns * rows * capacity + MAX_CAPACITY, u32::MAX),
            counts: huge_vec(columns * rows, 0),
        }
    }

    /// The (column, row) holding the point (x, z), clamped to the grid.
    pub fn locate(&self, x: Real, z: Real) -> (usize, usize) {
        let column = ((x / self.cell_width).floor().max(0.0) as usize).min(self.columns - 1);
        let row = (((z - self.bottom) / self.cell_height).floor().max(0.0) as usize).min(self.rows - 1);
        (column, row)
    }

    /// Who is in which cell and slot, exactly (for a checkpoint).
    pub fn save(&self) -> GridMembers {
        let counts = self.counts.iter().map(|&count| u32::from(count)).collect();
        GridMembers { slots: self.slots[..self.counts.len() * self.capacity].to_vec(), counts }
    }

    /// Puts back the members saved by [`Grid::save`] from a grid of the same shape.
    pub fn restore(&mut self, members: GridMembers) -> Result<(), String> {
        let used = self.counts.len() * self.capacity;
        if members.slots.len() != used
            || members.counts.len() != self.counts.len()
            || members.counts.iter().any(|&count| count as usize > self.capacity)
        {
            return Err(format!(
                "the cell grid has {} cells and {} slots, the checkpoint {} and {}",
                self.counts.len(),
                used,
                members.counts.len(),
                members.slots.len()
            ));
        }
        self.slots[..used].copy_from_slice(&members.slots);
        for (count, &saved) in self.counts.iter_mut().zip(&members.counts) {
            *count = saved as u8;
        }
        Ok(())
    }

    /// Index of the cell (column, row).
    #[inline]
    pub fn index(&self, column: usize, row: usize) -> usize {
        row * self.columns + column
    }

    /// (column, row) of a cell index.
    #[inline]
    pub fn coordinates(&self, cell: usize) -> (usize, usize) {
        (cell % self.columns, cell / self.columns)
    }

    /// The horizontal and vertical extent of a cell.
    #[inline]
    pub fn bounds(&self, cell: usize) -> ((Real, Real), (Real, Real)) {
        let (column, row) = self.coordinates(cell);
        let left = column as Real * self.cell_width;
        let bottom = self.bottom + row as Real * self.cell_height;
        ((left, left + self.cell_width), (bottom, bottom + self.cell_height))
    }

    /// Adds `disk` to `cell`; returns its slot there, or None if the cell is full, which only
    /// disks overlapping by far more than round-off can cause.
    #[inline]
    pub fn insert(&mut self, cell: usize, disk: u32) -> Option<u32> {
        let count = self.counts[cell] as usize;
        if count == self.capacity {
            return None;
        }
        self.slots[cell * self.capacity + count] = disk;
        self.counts[cell] += 1;
        Some(count as u32)
    }

    /// Removes the disk at `slot` of `cell`; returns the disk moved into that slot, if any.
    #[inline]
    pub fn remove(&mut self, cell: usize, slot: u32) -> Option<u32> {
        let base = cell * self.capacity;
        let last = self.counts[cell] as usize - 1;
        self.counts[cell] -= 1;
        self.slots.swap(base + slot as usize, base + last);
        (slot as usize != last).then(|| self.slots[base + slot as usize])
    }

    /// The disks in `cell`.
    #[inline]
    pub fn members(&self, cell: usize) -> &[u32] {
        let base = cell * self.capacity;
        &self.slots[base..base + self.counts[cell] as usize]
    }

    /// The members of `cells`, in order, copied into the front of `into`; returns how many.
    /// Every cell's slots are copied whole (a fixed-size copy) and the end advanced by its count,
    /// so that the copy has no branch on how full the cells are.
    #[inline(always)]
    pub fn gather(&self, cells: &[usize], into: &mut [u32; GATHERED]) -> usize {
        let mut end = 0;
        for &cell in cells {
            let base = cell * self.capacity;
            into[end..end + MAX_CAPACITY].copy_from_slice(&self.slots[base..base + MAX_CAPACITY]);
            end += self.counts[cell] as usize;
        }
        end
    }

    /// Starts loading the counts and slots of `cells` (a hint for a coming [`Grid::gather`]).
    #[inline]
    pub fn prefetch(&self, cells: &[usize]) {
        for &cell in cells {
            prefetch(&self.counts[cell]);
            prefetch(&self.slots[cell * self.capacity]);
        }
    }

    /// Whether no separation between a disk in the block `columns × rows` and one in a cell
    /// next to the block's middle reaches half a period: the block lies inside the grid
    /// (unwrapped), and each periodic axis has at least 4 cells, so such separations, under
    /// two cells, stay below half its length. The nearest image is then the separation itself.
    #[inline]
    pub fn unfolded(&self, columns: (isize, isize), rows: (isize, isize)) -> bool {
        let fits = |range: (isize, isize), n: usize, periodic: bool| {
            range.0 >= 0 && range.1 < n as isize && (!periodic || n >= 4)
        };
        fits(columns, self.columns, self.wraps.x) && fits(rows, self.rows, self.wraps.z)
    }

    /// The cells of the block `columns × rows` (inclusive ranges of at most three, wrapped on
    /// periodic axes and clipped on the others): an array and how many of it are used.
    #[inline(always)]
    pub fn block(&self, columns: (isize, isize), rows: (isize, isize)) -> ([usize; 9], usize) {
        let inside = |range: (isize, isize), n: usize| range.0 >= 0 && range.1 < n as isize;
        if inside(columns, self.columns) && inside(rows, self.rows) {
            // The common case, away from every edge: no wrapping or clipping to do.
            let mut cells = [0; 9];
            let mut count = 0;
            for row in rows.0..=rows.1 {
                for column in columns.0..=columns.1 {
                    cells[count] = row as usize * self.columns + column as usize;
                    count += 1;
                }
            }
            return (cells, count);
        }
        cell_block(columns, rows, (self.columns, self.rows), self.wraps)
    }

    /// The column or row `k` of an axis of `n`, wrapped if the axis is periodic, None if off
    /// the grid otherwise.
    #[inline]
    pub fn wrap(&self, k: isize, n: usize, periodic: bool) -> Option<usize> {
        if periodic {
            Some(k.rem_euclid(n as isize) as usize)
        } else {
            (0..n as isize).contains(&k).then_some(k as usize)
        }
    }
}
