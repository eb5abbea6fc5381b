//! The stacks of resting disks as the disk records hold them: every resting disk names its
//! support (the bottom, the lid or a resting disk), and these chains say which disks slide as
//! one body. A view over the records and the cell grid, testable alone.

use super::disk::Disk;
use crate::event::cells::Grid;

/// The support chains of resting disks: the foot of a stack, its members, a disk's dependents.
#[derive(Clone, Copy)]
pub(super) struct SupportChains<'a> {
    /// The disk records (`support` links the chains).
    pub(super) disks: &'a [Disk],
    /// The cell grid the records' `cell` refers to (a disk's dependents touch it, so they are
    /// in its cell block).
    pub(super) grid: &'a Grid,
}

impl SupportChains<'_> {
    /// The disk at the foot of resting disk `i`'s support chain (resting on the bottom or
    /// against the lid).
    pub(super) fn foot_of(&self, i: usize) -> usize {
        let mut foot = i;
        while !self.disks[foot].is_foot() {
            foot = self.disks[foot].support as usize;
        }
        foot
    }

    /// The resting disks that slide as one body with the resting disk `i`: the disk at the foot
    /// of its support chain and every disk resting on it, transitively (foot first, then by
    /// generation).
    pub(super) fn stack_of(&self, i: usize) -> Vec<usize> {
        let mut stack = vec![self.foot_of(i)];
        let mut k = 0;
        while k < stack.len() {
            let dependents = self.dependents_of(stack[k]);
            stack.extend(dependents.iter().map(|&j| j as usize));
            k += 1;
        }
        stack
    }

    /// The disks resting directly on disk `i` (all within its cell block: they touch it).
    pub(super) fn dependents_of(&self, i: usize) -> Vec<u32> {
        let (column, row) = self.grid.coordinates(self.disks[i].cell as usize);
        let (c, r) = (column as isize, row as isize);
        let (cells, count) = self.grid.block((c - 1, c + 1), (r - 1, r + 1));
        let mut dependents = Vec::new();
        for &cell in &cells[..count] {
            dependents.extend(self.grid.members(cell).iter().filter(|&&j| self.disks[j as usize].support == i as u32));
        }
        dependents
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::event::engine::disk::{BOTTOM, FREE, LID};
    use crate::math::Vec2;
    use crate::physics::boundary::Periodic;

    /// Disks of diameter 1 at `sites` (x, z) resting on `supports`, in a 10 × 10 box.
    fn records(sites: &[(f64, f64, u32)]) -> (Vec<Disk>, Grid) {
        let mut grid = Grid::new(10.0, 0.0, 10.0, 1.0, Periodic::default());
        let disks = sites
            .iter()
            .enumerate()
            .map(|(k, &(x, z, support))| {
                let (column, row) = grid.locate(x, z);
                let cell = grid.index(column, row);
                let slot = grid.insert(cell, k as u32).expect("room in the cell");
                let position = Vec2::new(x, z);
                let (velocity, spin, time, stamp) = (Vec2::zeros(), 0.0, 0.0, 0);
                Disk { position, velocity, spin, time, stamp, cell: cell as u32, slot, support }
            })
            .collect();
        (disks, grid)
    }

    /// A tower of three on the bottom, a disk beside it on the bottom with one on top, a pair
    /// hanging from the lid and a free disk: each resting disk's stack is its whole tower, foot
    /// first, and nothing else; the free disk is in none.
    #[test]
    fn a_stack_is_its_foot_and_everything_resting_on_it_transitively() {
        let (disks, grid) = records(&[
            (2.0, 0.5, BOTTOM),
            (2.0, 1.5, 0),
            (2.0, 2.5, 1),
            (3.0, 0.5, BOTTOM),
            (3.0, 1.5, 3),
            (6.0, 9.5, LID),
            (6.0, 8.5, 5),
            (8.0, 5.0, FREE),
        ]);
        let chains = SupportChains { disks: &disks, grid: &grid };
        assert_eq!(chains.foot_of(2), 0);
        assert_eq!(chains.foot_of(4), 3);
        assert_eq!(chains.foot_of(6), 5);
        for member in [0, 1, 2] {
            assert_eq!(chains.stack_of(member), vec![0, 1, 2]);
        }
        assert_eq!(chains.stack_of(4), vec![3, 4]);
        assert_eq!(chains.stack_of(6), vec![5, 6]);
        assert_eq!(chains.dependents_of(0), vec![1]);
        assert_eq!(chains.dependents_of(2), Vec::<u32>::new());
        assert_eq!(chains.dependents_of(3), vec![4]);
    }
}
