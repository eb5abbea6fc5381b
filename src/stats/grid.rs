//! The paper's cells: columns 2d wide from the left wall, layers d high from the plate surface.
//!
//! The grid moves with the plate: layer k holds disks whose centre height above the plate surface,
//! z − plate_height, lies in [k d, (k+1) d). Disks outside the grid (round-off at the edges) are
//! put in the nearest cell.

/// Column width in diameters (the paper's 2d).
pub const COLUMN_WIDTH_D: f64 = 2.0;

/// Cell geometry of a container `width_d` × `height_d` (in d) with disks of diameter `d` (m).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    diameter_m: f64,
    width_d: f64,
    columns: usize,
    layers: usize,
}

impl Grid {
    /// The grid of a container; a last column narrower than 2d is kept (its area is its own).
    pub fn new(diameter_m: f64, width_d: f64, height_d: f64) -> Grid {
        let count = |span: f64| ((span - 1e-9).ceil() as usize).max(1);
        Grid { diameter_m, width_d, columns: count(width_d / COLUMN_WIDTH_D), layers: count(height_d) }
    }

    /// Number of columns.
    pub fn columns(&self) -> usize {
        self.columns
    }

    /// Number of layers.
    pub fn layers(&self) -> usize {
        self.layers
    }

    /// Number of cells, columns × layers.
    pub fn cells(&self) -> usize {
        self.columns * self.layers
    }

    /// Columns that are a full 2d wide (the surface profile uses only these).
    pub fn full_columns(&self) -> usize {
        ((self.width_d / COLUMN_WIDTH_D + 1e-9).floor() as usize).max(1).min(self.columns)
    }

    /// Container width in d.
    pub fn width_d(&self) -> f64 {
        self.width_d
    }

    /// Column of a disk whose centre is `x` metres from the left wall.
    pub fn column(&self, x: f64) -> usize {
        clamp_index(x / self.diameter_m / COLUMN_WIDTH_D, self.columns)
    }

    /// Layer of a disk whose centre is `height` metres above the plate surface.
    pub fn layer(&self, height: f64) -> usize {
        clamp_index(height / self.diameter_m, self.layers)
    }

    /// Cell index (column-major: `column * layers + layer`) of a centre at (x, z) in the lab
    /// frame, with the plate surface at `plate_height` (m).
    pub fn cell(&self, x: f64, z: f64, plate_height: f64) -> usize {
        self.column(x) * self.layers + self.layer(z - plate_height)
    }

    /// Width of column `i` in d (2, or less for a last partial column).
    pub fn column_width_d(&self, i: usize) -> f64 {
        (self.width_d - COLUMN_WIDTH_D * i as f64).min(COLUMN_WIDTH_D)
    }
}

/// floor(u) clamped into 0..n.
fn clamp_index(u: f64, n: usize) -> usize {
    if u > 0.0 { (u.floor() as usize).min(n - 1) } else { 0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_grid() {
        let g = Grid::new(3e-4, 200.0, 100.0);
        assert_eq!((g.columns(), g.layers(), g.full_columns()), (100, 100, 100));
        assert_eq!(g.column(3.9 * 3e-4), 1);
        assert_eq!(g.column(4.1 * 3e-4), 2);
        assert_eq!(g.column(-1e-18), 0);
        assert_eq!(g.column(200.0 * 3e-4), 99);
        assert_eq!(g.layer(0.5 * 3e-4), 0);
        assert_eq!(g.layer(1.01 * 3e-4), 1);
        assert_eq!(g.cell(4.1 * 3e-4, 7.5 * 3e-4, 2.0 * 3e-4), 2 * 100 + 5);
    }

    #[test]
    fn partial_column() {
        let g = Grid::new(1.0, 7.0, 3.5);
        assert_eq!((g.columns(), g.layers(), g.full_columns()), (4, 4, 3));
        assert_eq!(g.column_width_d(3), 1.0);
        assert_eq!(g.column_width_d(2), 2.0);
    }
}
