//! One phase of the fields as one VTK XML file: the geometry (ImageData or RectilinearGrid), the
//! plate state as FieldData and the cell arrays, every array zlib-compressed, base64 `binary` with a UInt64 header.

use crate::stats::fields::{CellField, Fields};
use crate::stats::grid::Grid;
use base64::engine::general_purpose::STANDARD;
use base64::write::EncoderWriter;
use flate2::Compression;
use flate2::write::ZlibEncoder;
use std::io::{self, Write};

/// Where the cells' corners lie, in d, in the plate frame (x from the left wall, z from the plate
/// surface).
#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    /// Every cell `width_d` × `height_d`: ImageData (`.vti`).
    Image {
        /// Cell width in d.
        width_d: f64,
        /// Cell height in d.
        height_d: f64,
    },
    /// A last column or kept layer narrower than the others: RectilinearGrid (`.vtr`) with the
    /// exact cell edges.
    Rectilinear {
        /// Column edges in d, columns + 1 of them.
        x_d: Vec<f64>,
        /// Layer edges in d, kept layers + 1 of them.
        z_d: Vec<f64>,
    },
}

impl Geometry {
    /// The geometry of the first `columns` × `layers` cells of `grid`.
    pub fn of(grid: &Grid, columns: usize, layers: usize) -> Geometry {
        let cell = grid.cell_size();
        let (last_width, last_height) = (grid.column_width_d(columns - 1), grid.layer_height_d(layers - 1));
        if last_width == cell.width_d && last_height == cell.height_d {
            return Geometry::Image { width_d: cell.width_d, height_d: cell.height_d };
        }
        let edges = |n: usize, size: f64, last: f64| {
            let mut edges: Vec<f64> = (0..n).map(|i| i as f64 * size).collect();
            edges.push((n - 1) as f64 * size + last);
            edges
        };
        Geometry::Rectilinear {
            x_d: edges(columns, cell.width_d, last_width),
            z_d: edges(layers, cell.height_d, last_height),
        }
    }

    /// The VTK data set type, also the XML element's name.
    pub fn kind(&self) -> &'static str {
        match self {
            Geometry::Image { .. } => "ImageData",
            Geometry::Rectilinear { .. } => "RectilinearGrid",
        }
    }

    /// The file name extension.
    pub fn extension(&self) -> &'static str {
        match self {
            Geometry::Image { .. } => "vti",
            Geometry::Rectilinear { .. } => "vtr",
        }
    }
}

/// The plate at one phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plate {
    /// Height of the plate above its mean position, in d.
    pub height_d: f64,
    /// Plate velocity v_p in m/s, the one the Mach numbers use.
    pub velocity_m_s: f64,
}

/// The values of one array.
enum Data {
    Float64(Vec<f64>),
    UInt8(Vec<u8>),
    Int64(Vec<i64>),
}

impl Data {
    /// The VTK type name.
    fn vtk_type(&self) -> &'static str {
        match self {
            Data::Float64(_) => "Float64",
            Data::UInt8(_) => "UInt8",
            Data::Int64(_) => "Int64",
        }
    }

    /// The values as little-endian bytes.
    fn le_bytes(&self) -> Vec<u8> {
        match self {
            Data::Float64(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Data::UInt8(v) => v.clone(),
            Data::Int64(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
        }
    }
}

/// Writes a `DataArray` element: `attributes` (each with a leading space) and the values,
/// zlib-compressed as one block (the file's `vtkZLibDataCompressor`): the base64 of the UInt64
/// header (1 block, its size, 0 for no partial block, the compressed size), then the base64 of
/// the compressed little-endian values (VTK encodes the two separately).
fn data_array(out: &mut impl Write, indent: &str, name: &str, attributes: &str, data: &Data) -> io::Result<()> {
    let kind = data.vtk_type();
    write!(out, r#"{indent}<DataArray type="{kind}" Name="{name}"{attributes} format="binary">"#)?;
    let bytes = data.le_bytes();
    let mut zlib = ZlibEncoder::new(Vec::with_capacity(bytes.len() / 4), Compression::default());
    zlib.write_all(&bytes)?;
    let compressed = zlib.finish()?;
    for chunk in [[1, bytes.len() as u64, 0, compressed.len() as u64].map(u64::to_le_bytes).concat(), compressed] {
        let mut encoder = EncoderWriter::new(&mut *out, &STANDARD);
        encoder.write_all(&chunk)?;
        encoder.finish()?;
    }
    writeln!(out, "</DataArray>")
}

/// The value of a known quantity, NaN for an unknown one.
fn known(x: Option<f64>) -> f64 {
    x.unwrap_or(f64::NAN)
}

/// The cell arrays of `phase` (name, components, values), each in VTK order: x fastest, index =
/// column + columns · layer. Vectors are (x, z, 0); velocities relative to a plate moving at
/// `plate_velocity_m_s`.
fn cell_arrays(fields: &Fields, phase: usize, plate_velocity_m_s: f64) -> Vec<(&'static str, usize, Data)> {
    let cells = || {
        (0..fields.layers).flat_map(move |layer| {
            (0..fields.columns).map(move |column| fields.get(phase, column, layer).expect("a cell of the table"))
        })
    };
    let scalar = |value: fn(&CellField) -> f64| Data::Float64(cells().map(value).collect());
    let vector = |value: &dyn Fn(&CellField) -> Option<[f64; 2]>| {
        Data::Float64(cells().flat_map(|c| value(c).map_or([f64::NAN, f64::NAN, 0.0], |[x, z]| [x, z, 0.0])).collect())
    };
    vec![
        ("count", 1, scalar(|c| c.count)),
        ("nu", 1, scalar(|c| c.area_fraction)),
        ("velocity_m_s", 3, vector(&|c| c.velocity_m_s.map(|v| [v.x, v.y]))),
        ("velocity_rel_plate_m_s", 3, vector(&|c| c.velocity_m_s.map(|v| [v.x, v.y - plate_velocity_m_s]))),
        ("T_m2_s2", 1, scalar(|c| known(c.temperature_m2_s2))),
        ("T_x_m2_s2", 1, scalar(|c| known(c.axis_temperature_m2_s2.map(|t| t.x)))),
        ("T_z_m2_s2", 1, scalar(|c| known(c.axis_temperature_m2_s2.map(|t| t.y)))),
        ("c_m_s", 1, scalar(|c| known(c.sound_speed_m_s))),
        ("Ma", 1, scalar(|c| known(c.mach))),
        ("jammed", 1, Data::UInt8(cells().map(|c| u8::from(c.jammed)).collect())),
    ]
}

/// Writes the file of `phase`: `geometry`, the phase and `plate` as FieldData, the cell arrays.
pub fn write_piece(
    out: &mut impl Write,
    fields: &Fields,
    phase: usize,
    geometry: &Geometry,
    plate: Plate,
) -> io::Result<()> {
    let kind = geometry.kind();
    let extent = format!("0 {} 0 {} 0 0", fields.columns, fields.layers);
    writeln!(out, r#"<?xml version="1.0"?>"#)?;
    writeln!(
        out,
        r#"<VTKFile type="{kind}" version="1.0" byte_order="LittleEndian" header_type="UInt64" compressor="vtkZLibDataCompressor">"#
    )?;
    match geometry {
        Geometry::Image { width_d, height_d } => {
            writeln!(out, r#"  <{kind} WholeExtent="{extent}" Origin="0 0 0" Spacing="{width_d} {height_d} 1">"#)?
        }
        Geometry::Rectilinear { .. } => writeln!(out, r#"  <{kind} WholeExtent="{extent}">"#)?,
    }
    writeln!(out, "    <FieldData>")?;
    let phase_pi = fields.get(phase, 0, 0).expect("a cell of the phase").phase_pi;
    let one = r#" NumberOfTuples="1""#;
    data_array(out, "      ", "phase", one, &Data::Int64(vec![phase as i64]))?;
    data_array(out, "      ", "phase_pi", one, &Data::Float64(vec![phase_pi]))?;
    data_array(out, "      ", "plate_z_d", one, &Data::Float64(vec![plate.height_d]))?;
    data_array(out, "      ", "plate_v_m_s", one, &Data::Float64(vec![plate.velocity_m_s]))?;
    writeln!(out, "    </FieldData>")?;
    writeln!(out, r#"    <Piece Extent="{extent}">"#)?;
    writeln!(out, r#"      <CellData Scalars="nu" Vectors="velocity_rel_plate_m_s">"#)?;
    for (name, components, data) in cell_arrays(fields, phase, plate.velocity_m_s) {
        let attributes = if components == 1 { String::new() } else { format!(r#" NumberOfComponents="{components}""#) };
        data_array(out, "        ", name, &attributes, &data)?;
    }
    writeln!(out, "      </CellData>")?;
    if let Geometry::Rectilinear { x_d, z_d } = geometry {
        writeln!(out, "      <Coordinates>")?;
        data_array(out, "        ", "x_d", "", &Data::Float64(x_d.clone()))?;
        data_array(out, "        ", "z_d", "", &Data::Float64(z_d.clone()))?;
        data_array(out, "        ", "y", "", &Data::Float64(vec![0.0]))?;
        writeln!(out, "      </Coordinates>")?;
    }
    writeln!(out, "    </Piece>")?;
    writeln!(out, "  </{kind}>")?;
    writeln!(out, "</VTKFile>")
}
