//! The cells: columns from the left wall, layers from the plate surface (the paper's are 2d × d).
//!
//! The grid moves with the plate: layer k holds disks whose centre height above the plate surface,
//! z − plate_height, lies in [k h, (k+1) h) for layers h high. Disks outside the grid (round-off
//! at the edges) are put in the nearest cell.

/// Size of a cell in d.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellSize {
    /// Column width in d.
    pub width_d: f64,
    /// Layer height in d.
    pub height_d: f64,
}

impl CellSize {
    /// The paper's cells, 2d wide and d high.
    pub const PAPER: CellSize = CellSize { width_d: 2.0, height_d: 1.0 };

    /// Height in d of the centre of `layer` above the plate surface.
    pub fn layer_centre_d(&self, layer: usize) -> f64 {
        (layer as f64 + 0.5) * self.height_d
    }
}

/// Cell geometry of a container `width_d` × `height_d` (in d) with disks of diameter `d` (m).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    diameter_m: f64,
    width_d: f64,
    height_d: f64,
    cell: CellSize,
    columns: usize,
    layers: usize,
}

impl Grid {
    /// The grid of a container; a last column narrower than the others is kept (its area is its
    /// own), and so is a last partial layer.
    pub fn new(diameter_m: f64, width_d: f64, height_d: f64, cell: CellSize) -> Grid {
        let count = |span: f64| ((span - 1e-9).ceil() as usize).max(1);
        Grid {
            diameter_m,
            width_d,
            height_d,
            cell,
            columns: count(width_d / cell.width_d),
            layers: count(height_d / cell.height_d),
        }
    }

    /// The size of the cells.
    pub fn cell_size(&self) -> CellSize {
        self.cell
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

    /// Columns that are full width (the surface profile uses only these).
    pub fn full_columns(&self) -> usize {
        ((self.width_d / self.cell.width_d + 1e-9).floor() as usize).max(1).min(self.columns)
    }

    /// Container width in d.
    pub fn width_d(&self) -> f64 {
        self.width_d
    }

    /// Column of a disk whose centre is `x` metres from the left wall.
    pub fn column(&self, x: f64) -> usize {
        clamp_index(x / self.diameter_m / self.cell.width_d, self.columns)
    }

    /// Layer of a disk whose centre is `height` metres above the plate surface.
    pub fn layer(&self, height: f64) -> usize {
        clamp_index(height / self.diameter_m / self.cell.height_d, self.layers)
    }

    /// Cell index (column-major: `column * layers + layer`) of a centre at (x, z) in the lab
    /// frame, with the plate surface at `plate_height` (m).
    pub fn cell(&self, x: f64, z: f64, plate_height: f64) -> usize {
        self.column(x) * self.layers + self.layer(z - plate_height)
    }

    /// Width of column `i` in d (the cell width, or less for a last partial column).
    pub fn column_width_d(&self, i: usize) -> f64 {
        (self.width_d - self.cell.width_d * i as f64).min(self.cell.width_d)
    }

    /// Height of layer `j` in d (the cell height, or less for a last partial layer).
    pub fn layer_height_d(&self, j: usize) -> f64 {
        (self.height_d - self.cell.height_d * j as f64).min(self.cell.height_d)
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
        let g = Grid::new(3e-4, 200.0, 100.0, CellSize::PAPER);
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
        let g = Grid::new(1.0, 7.0, 3.5, CellSize::PAPER);
        assert_eq!((g.columns(), g.layers(), g.full_columns()), (4, 4, 3));
        assert_eq!(g.column_width_d(3), 1.0);
        assert_eq!(g.column_width_d(2), 2.0);
    }

    #[test]
    fn other_cell_sizes() {
        let g = Grid::new(1.0, 10.0, 6.0, CellSize { width_d: 4.0, height_d: 0.5 });
        assert_eq!((g.columns(), g.layers(), g.full_columns()), (3, 12, 2));
        assert_eq!(g.column_width_d(2), 2.0);
        assert_eq!(g.cell(8.5, 1.0 + 0.74, 1.0), 2 * 12 + 1);
        assert_eq!(g.cell_size().layer_centre_d(3), 1.75);
        let g = Grid::new(1.0, 10.0, 5.5, CellSize { width_d: 2.0, height_d: 2.0 });
        assert_eq!((g.layers(), g.layer_height_d(1), g.layer_height_d(2)), (3, 2.0, 1.5));
    }
}
