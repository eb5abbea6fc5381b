//! The time-driven scheme's Verlet neighbour list: every pair closer than d + skin when it was
//! built, kept over many steps and rebuilt (from a [`CellList`]) only once the disks may have
//! moved far enough for a pair outside it to touch within the coming step.
//!
//! # Why it cannot miss a contact
//! Let uᵢ = xᵢ(t) − x⁰ᵢ be disk i's displacement since the build (folds across periodic faces
//! undone: [`NeighbourList::record_fold`]) at the start t of a step of length h. A pair not in
//! the list was at least d + S apart at the build (nearest image), S the list's skin. Each of
//! its separations (one per periodic image) has since changed by the same uⱼ − uᵢ, so the
//! pair is now at least d + S − |uⱼ − uᵢ| apart. Within the step the scheme predicts contacts
//! from the relative motion at t, linear (gravity cancels) with velocity vⱼ − vᵢ, which closes
//! the distance by at most |vⱼ − vᵢ| h. So the pair can neither overlap at t nor touch in
//! [t, t + h) if |uⱼ − uᵢ| + |vⱼ − vᵢ| h ≤ S. No two displacements differ by more than the
//! diagonal D_u of their bounding box, no two velocities by more than D_v of theirs, so
//! [`NeighbourList::update`] rebuilds when
//!
//!   D_u + D_v h > S.
//!
//! Differences, not displacements, are what count: a bed that moves as a block (thrown by the
//! plate, falling back) does not wear the skin out. A build takes S = max(skin, 2 D_v h), so
//! that a fresh list covers the step that follows it (for every h) and lasts beyond it. The
//! cutoff is (d + S)(1 + 10⁻⁹): the margin absorbs the round-off of the distances and of the
//! contact times.
//!
//! The list only decides which pairs are asked; every listed pair (i < j) is asked exactly as
//! before (separation xⱼ − xᵢ by the nearest image), so the contacts found, and hence the run,
//! do not depend on when the list is rebuilt.

use super::ROUND_OFF_MARGIN;
use super::cells::CellList;
use crate::math::{Real, Vec2};
use crate::physics::boundary::{Periodic, Periods};

/// The pairs that can touch before the next rebuild.
#[derive(Debug, Clone)]
pub struct NeighbourList {
    cells: CellList,
    periods: Periods,
    /// The skin asked for, in m.
    skin: Real,
    /// The skin S of the current list.
    built_skin: Real,
    /// Whether the list describes the current positions (false before the first build and
    /// after a restore).
    valid: bool,
    /// Each disk's position at the last build.
    anchor: Vec<Vec2>,
    /// What folds across periodic faces since the last build took off each position.
    folded: Vec<Vec2>,
    /// The pairs [i, j], i < j, in the order the build met them (by cell).
    pairs: Vec<[u32; 2]>,
}

impl NeighbourList {
    /// An empty list for a box of `width` × `height` (axes wrapping as `wraps`) with `skin` (m).
    pub fn new(width: Real, height: Real, wraps: Periodic, skin: Real) -> Self {
        NeighbourList {
            cells: CellList::new(width, height, wraps),
            periods: Periods::new(width, height, wraps),
            skin,
            built_skin: 0.0,
            valid: false,
            anchor: Vec::new(),
            folded: Vec::new(),
            pairs: Vec::new(),
        }
    }

    /// Forgets the list: the positions were replaced (the next update rebuilds it).
    pub fn invalidate(&mut self) {
        self.valid = false;
    }

    /// Records that disk `i` was folded across a periodic face, its position changed by `-shift`.
    #[inline]
    pub fn record_fold(&mut self, i: usize, shift: Vec2) {
        self.folded[i] += shift;
    }

    /// Makes the list cover every pair of disks of diameter `sigma` at `positions` moving at
    /// `velocities` that overlaps now or can touch within `h`, rebuilding it if needed.
    pub fn update(&mut self, positions: &[Vec2], velocities: &[Vec2], sigma: Real, h: Real) {
        let reach = spread(velocities.iter().copied()) * h;
        if self.valid {
            let displacement = |i: usize| positions[i] + self.folded[i] - self.anchor[i];
            if spread((0..positions.len()).map(displacement)) + reach <= self.built_skin {
                return;
            }
        }
        self.build(positions, sigma, self.skin.max(2.0 * reach));
    }

    /// Lists every pair closer than (`sigma` + `skin`)(1 + margin) at `positions`.
    fn build(&mut self, positions: &[Vec2], sigma: Real, skin: Real) {
        let cutoff = (sigma + skin) * (1.0 + ROUND_OFF_MARGIN);
        self.cells.rebuild(positions, cutoff);
        self.pairs.clear();
        // Each pair of cells once: a cell with itself and with the later cells of its block.
        for cell in 0..self.cells.cell_count() {
            let members = self.cells.members(cell);
            if members.is_empty() {
                continue;
            }
            let (block, count) = self.cells.block(cell);
            for (k, &i) in members.iter().enumerate() {
                let later = block[..count].iter().filter(|&&other| other > cell);
                let partners = members[k + 1..].iter().chain(later.flat_map(|&other| self.cells.members(other)));
                for &j in partners {
                    if self.periods.nearest_image(positions[j as usize] - positions[i as usize]).norm_squared()
                        < cutoff * cutoff
                    {
                        self.pairs.push([i.min(j), i.max(j)]);
                    }
                }
            }
        }
        self.anchor.clear();
        self.anchor.extend_from_slice(positions);
        self.folded.clear();
        self.folded.resize(positions.len(), Vec2::zeros());
        (self.built_skin, self.valid) = (skin, true);
    }

    /// The pairs [i, j], i < j, that can touch.
    #[inline]
    pub fn pairs(&self) -> &[[u32; 2]] {
        &self.pairs
    }
}

/// The diagonal of the bounding box of `vectors`: no two of them differ by more (0 for none).
fn spread(vectors: impl Iterator<Item = Vec2>) -> Real {
    let empty = (Vec2::repeat(Real::INFINITY), Vec2::repeat(Real::NEG_INFINITY));
    let (low, high) = vectors.fold(empty, |(low, high), u| (low.inf(&u), high.sup(&u)));
    (high - low).sup(&Vec2::zeros()).norm()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::predict::disk_disk::time_to_contact;
    use rand::{RngExt, SeedableRng};
    use rand_pcg::Pcg64;
    use std::collections::BTreeSet;

    /// Every pair of a random gas that overlaps or can touch within the step, by brute force.
    fn close_pairs(
        positions: &[Vec2],
        velocities: &[Vec2],
        periods: &Periods,
        sigma: Real,
        h: Real,
    ) -> BTreeSet<(u32, u32)> {
        let mut pairs = BTreeSet::new();
        for i in 0..positions.len() {
            for j in i + 1..positions.len() {
                let dr = periods.nearest_image(positions[j] - positions[i]);
                let touches = time_to_contact(dr, velocities[j] - velocities[i], sigma).is_some_and(|tau| tau < h);
                if dr.norm() < sigma || touches {
                    pairs.insert((i as u32, j as u32));
                }
            }
        }
        pairs
    }

    /// Over many steps of a random gas (two streams crossing, so that many neighbours separate
    /// as fast as the bound allows, velocities redrawn now and then as collisions do, folds
    /// across periodic faces), the list holds every pair that overlaps or touches within the
    /// step, also with steps whose reach exceeds the skin; with short steps it is rebuilt only
    /// now and then. (Dropping the step's reach from the rebuild test, or the folds, fails it.)
    #[test]
    fn holds_every_pair_that_can_touch_over_many_steps() {
        let mut rng = Pcg64::seed_from_u64(14);
        let (sigma, steps) = (1.0, 200);
        for &(wraps, width, height, h) in &[
            ((false, false), 30.0, 20.0, 0.01),
            ((true, false), 30.0, 20.0, 0.01),
            ((true, true), 30.0, 20.0, 0.01),
            ((true, true), 3.0, 3.0, 0.01),
            ((true, false), 30.0, 20.0, 0.1),
            ((false, false), 30.0, 20.0, 2.0),
        ] {
            let periodic = Periodic { x: wraps.0, z: wraps.1 };
            let periods = Periods::new(width, height, periodic);
            // Two streams crossing at unit speed, plus a random part spread over two decades.
            let draw = |rng: &mut Pcg64| {
                let speed = 10.0_f64.powf(-2.0 * rng.random::<Real>());
                let angle = rng.random::<Real>() * std::f64::consts::TAU;
                let stream = if rng.random::<bool>() { 1.0 } else { -1.0 };
                Vec2::new(stream + angle.cos() * speed, angle.sin() * speed)
            };
            let mut positions: Vec<Vec2> =
                (0..400).map(|_| Vec2::new(rng.random::<Real>() * width, rng.random::<Real>() * height)).collect();
            let mut velocities: Vec<Vec2> = (0..400).map(|_| draw(&mut rng)).collect();
            let mut list = NeighbourList::new(width, height, periodic, 0.3 * sigma);
            let mut builds = 0;
            for _ in 0..steps {
                list.update(&positions, &velocities, sigma, h);
                builds += usize::from(list.anchor == positions);
                let listed: BTreeSet<(u32, u32)> = list.pairs().iter().map(|&[i, j]| (i, j)).collect();
                let expected = close_pairs(&positions, &velocities, &periods, sigma, h);
                let missing: Vec<_> = expected.difference(&listed).collect();
                assert!(missing.is_empty(), "wraps {wraps:?}, h {h}: pairs {missing:?} missing");
                for (i, (p, v)) in positions.iter_mut().zip(&mut velocities).enumerate() {
                    let moved = *p + *v * h;
                    let fold = |x: Real, length: Real, wraps: bool| if wraps { x.rem_euclid(length) } else { x };
                    *p = Vec2::new(fold(moved.x, width, wraps.0), fold(moved.y, height, wraps.1));
                    list.record_fold(i, moved - *p);
                    if rng.random::<Real>() < 0.01 {
                        *v = draw(&mut rng);
                    }
                }
            }
            assert!(h > 0.05 || builds < steps / 4, "wraps {wraps:?}, h {h}: {builds} builds in {steps} steps");
        }
    }
}
