//! The cell fields as VTK XML files for ParaView: `DIR/fields.pvd`, a collection with one data
//! set per phase, and `DIR/fields/phase_NN.vti` (or `.vtr`), NN zero-padded to the width of the
//! phase count. Opening `fields.pvd` in ParaView steps through the phases: each data set's
//! `timestep` is its phase in units of π (fields.csv's `phase_pi`).
//!
//! - **XML, not legacy `.vtk`:** ParaView 5.11's PVD reader refuses legacy files ("vtkPVDReader:
//!   Could not determine the data type for the first dataset"), so the collection references
//!   XML files.
//! - **Geometry:** the plate frame in d, as fields.csv's columns and layers: x from the left wall,
//!   y the height above the plate surface; `WholeExtent="0 C 0 L 0 0"` for C columns and the L
//!   layers the fields keep (`Fields::layers`), so there are cells + 1 points per axis. When every
//!   column and kept layer has the cell size it is ImageData (`.vti`, Origin 0 0 0, Spacing = cell
//!   width, cell height, 1), as in the built-in scene and every scene of `scenarios/` but
//!   `collapse-column.ron`. A last column (or kept layer) narrower than the others cannot be drawn by
//!   ImageData: then the file is a RectilinearGrid (`.vtr`) with the exact cell edges, e.g. for
//!   a box 41 d wide with 2 d columns or the 1.5 d wide column of `collapse-column.ron`. Not
//!   always RectilinearGrid: ImageData is the lighter type for ParaView's filters, and ParaView
//!   5.11's `servermanager.Fetch` garbles any RectilinearGrid (its vtkAppendRectilinearGrid;
//!   `Fetch(source, 0)` reads it right), so the common case avoids it.
//! - **Arrays:** CellData, one value per cell in VTK order (x fastest: column + C · layer):
//!   `count`, `nu`, `velocity_m_s` (v_x, v_z, 0, lab frame), `velocity_rel_plate_m_s` (v_x, v_z −
//!   v_p, 0, v_p as the Mach numbers use it: `Statistics::plate_velocity_m_s`), `T_m2_s2`, `T_x_m2_s2`,
//!   `T_z_m2_s2`, `c_m_s`,
//!   `Ma` (Float64) and `jammed` (UInt8 0/1). FieldData: `phase` (Int64), `phase_pi`, `plate_z_d`
//!   (the plate's height above its mean position at the phase, d) and `plate_v_m_s` (v_p). Unknown
//!   values (fields.csv's empty fields) are NaN, which VTK's ascii parser cannot read: every array
//!   is base64 `format="binary"`, `header_type="UInt64"`, `byte_order="LittleEndian"`, compressed.
//! - **Size:** 105 bytes per cell and phase before compression, zlib-compressed (every array,
//!   one block, `compressor="vtkZLibDataCompressor"`: empty cells are NaN runs) and base64;
//!   `estimated_bytes` bounds it by the uncompressed size. `fields/` gets its own marker
//!   (`target::write_marker`), as every folder of a run directory must for `--force`.
//!
//! `tests/readers/check_fields.py` reads a run's files back with ParaView (`pvbatch`) and
//! compares them with fields.csv.

mod piece;

pub use piece::{Geometry, Plate};

use crate::output::target::write_marker;
use crate::physics::effects::plate_at;
use crate::scene::model::Scene;
use crate::stats::Statistics;
use crate::stats::fields::Fields;
use anyhow::Context;
use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::Path;

/// The folder of the per-phase files, inside the run directory.
pub const FOLDER: &str = "fields";

/// The collection's file name, inside the run directory.
pub const COLLECTION: &str = "fields.pvd";

/// Writes `fields.pvd` and `fields/phase_NN.*` of a run of `scene` into `dir`, which must exist.
pub fn write_fields_vtk(dir: &Path, scene: &Scene, stats: &Statistics) -> anyhow::Result<()> {
    let fields = stats.fields();
    let config = stats.config();
    let plates: Vec<Plate> = (0..fields.phases)
        .map(|k| Plate {
            height_d: plate_at(scene, k as f64 * config.frame_spacing_s).0 / config.diameter_m,
            velocity_m_s: stats.plate_velocity_m_s(k),
        })
        .collect();
    write_collection(dir, &fields, &Geometry::of(stats.grid(), fields.columns, fields.layers), &plates)
}

/// Writes the per-phase files of `fields` (cells at `geometry`, the plate at each phase in
/// `plates`, one per phase) into `dir/fields/` with its marker, then `dir/fields.pvd`.
pub fn write_collection(dir: &Path, fields: &Fields, geometry: &Geometry, plates: &[Plate]) -> anyhow::Result<()> {
    assert_eq!(plates.len(), fields.phases, "one plate state per phase");
    let folder = dir.join(FOLDER);
    fs::create_dir_all(&folder).with_context(|| format!("cannot create {}", folder.display()))?;
    let width = fields.phases.to_string().len();
    let mut entries = Vec::with_capacity(fields.phases);
    for (phase, &plate) in plates.iter().enumerate() {
        let name = format!("phase_{phase:0width$}.{}", geometry.extension());
        write_file(&folder.join(&name), |out| piece::write_piece(out, fields, phase, geometry, plate))?;
        let phase_pi = fields.get(phase, 0, 0).expect("a cell of the phase").phase_pi;
        entries.push((phase_pi, format!("{FOLDER}/{name}")));
    }
    write_marker(&folder).with_context(|| format!("cannot write the marker of {}", folder.display()))?;
    write_file(&dir.join(COLLECTION), |out| write_pvd(out, &entries))
}

/// Writes the collection: one data set per (timestep, file) of `entries`.
fn write_pvd(out: &mut impl Write, entries: &[(f64, String)]) -> io::Result<()> {
    writeln!(out, r#"<?xml version="1.0"?>"#)?;
    writeln!(out, r#"<VTKFile type="Collection" version="1.0" byte_order="LittleEndian" header_type="UInt64">"#)?;
    writeln!(out, "  <Collection>")?;
    for (timestep, file) in entries {
        writeln!(out, r#"    <DataSet timestep="{timestep}" group="" part="0" file="{file}"/>"#)?;
    }
    writeln!(out, "  </Collection>")?;
    writeln!(out, "</VTKFile>")
}

/// Creates `path` and writes it through a buffer with `contents`.
fn write_file(path: &Path, contents: impl FnOnce(&mut BufWriter<File>) -> io::Result<()>) -> anyhow::Result<()> {
    let file = File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
    let mut out = BufWriter::new(file);
    contents(&mut out).and_then(|()| out.flush()).with_context(|| format!("cannot write {}", path.display()))
}

/// Bytes of one cell in all cell arrays: seven Float64 scalars, two Float64 3-vectors, one UInt8.
const CELL_BYTES: f64 = 7.0 * 8.0 + 2.0 * 3.0 * 8.0 + 1.0;

/// Most arrays of one file: 10 cell arrays, 4 field data arrays, 3 coordinate arrays.
const ARRAYS: f64 = 17.0;

/// A bound on the XML text of one file around the arrays' payloads.
const FILE_TEXT_BYTES: f64 = 4096.0;

/// A bound on the bytes per phase of the collection's line and the folder marker's line.
const LISTING_BYTES: f64 = 192.0;

/// A bound on the collection's and the marker's fixed lines.
const HEAD_BYTES: f64 = 512.0;

/// An upper bound on the bytes of `fields.pvd` and `fields/` for `phases` phases of `columns` ×
/// `layers` cells (the grid's layers bound the kept ones).
pub fn estimated_bytes(phases: usize, columns: usize, layers: usize) -> f64 {
    let (p, c, l) = (phases as f64, columns as f64, layers as f64);
    // Raw payload: the cells, the coordinates (c + 1, l + 1, 1) and 4 field data values; zlib
    // never grows data by more than 0.1 % + 64 bytes (a stored block's overhead); each array adds
    // its 4 × UInt64 header; base64 takes 4 bytes per 3, plus at most 8 of padding per array.
    let raw = CELL_BYTES * c * l + 8.0 * (c + l + 3.0) + 8.0 * 4.0;
    let compressed = raw * 1.001 + ARRAYS * (64.0 + 32.0);
    let per_file = FILE_TEXT_BYTES + compressed * 4.0 / 3.0 + 8.0 * ARRAYS;
    p * (per_file + LISTING_BYTES) + HEAD_BYTES
}

#[cfg(test)]
mod tests;
