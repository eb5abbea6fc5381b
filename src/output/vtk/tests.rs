//! Tests of the VTK files: extents, NaN through base64, the cell order, the collection, the
//! geometry and the size bound.

use super::piece::write_piece;
use super::*;
use crate::math::Vec2;
use crate::stats::fields::CellField;
use crate::stats::grid::{CellSize, Grid};
use base64::Engine;
use base64::engine::general_purpose::STANDARD;

/// A table whose cells all differ: count = 100 phase + 10 column + layer; cell (0, 1) of every
/// phase always empty (no velocity, T, c), Ma only in layer 0, column 1 jammed.
fn table(phases: usize, columns: usize, layers: usize) -> Fields {
    let mut cells = Vec::new();
    for phase in 0..phases {
        for column in 0..columns {
            for layer in 0..layers {
                let id = (100 * phase + 10 * column + layer) as f64;
                let seen = !(column == 0 && layer == 1);
                cells.push(CellField {
                    phase,
                    phase_pi: 4.0 * phase as f64 / phases as f64,
                    column,
                    layer,
                    count: id,
                    area_fraction: id / 1000.0,
                    velocity_m_s: seen.then(|| Vec2::new(id + 0.25, -id)),
                    temperature_m2_s2: seen.then_some(id + 0.5),
                    axis_temperature_m2_s2: seen.then(|| Vec2::new(id + 0.25, id + 0.75)),
                    sound_speed_m_s: seen.then_some(id + 0.75),
                    mach: (seen && layer == 0).then_some(id / 7.0),
                    jammed: column == 1,
                });
            }
        }
    }
    Fields { cell: CellSize::PAPER, phases, columns, layers, cells }
}

const PLATE: Plate = Plate { height_d: 1.5, velocity_m_s: 0.125 };

/// The file of `phase` of `fields` as text.
fn piece(fields: &Fields, phase: usize, geometry: &Geometry) -> String {
    let mut out = Vec::new();
    write_piece(&mut out, fields, phase, geometry, PLATE).unwrap();
    String::from_utf8(out).unwrap()
}

/// The payload of the array `name` in `xml`: the base64 of a zlib header of one block (4 UInt64:
/// 44 characters) and of the block, checked against each other.
fn payload(xml: &str, name: &str) -> Vec<u8> {
    let start = xml.find(&format!(r#"Name="{name}""#)).unwrap_or_else(|| panic!("no array {name}"));
    let open = start + xml[start..].find('>').unwrap() + 1;
    let close = open + xml[open..].find("</DataArray>").unwrap();
    let (header, block) = xml[open..close].split_at(44);
    let header: Vec<u64> =
        STANDARD.decode(header).unwrap().chunks(8).map(|b| u64::from_le_bytes(b.try_into().unwrap())).collect();
    let compressed = STANDARD.decode(block).unwrap();
    assert_eq!((header[0], header[2], header[3]), (1, 0, compressed.len() as u64), "{name}: header");
    let mut data = Vec::new();
    std::io::Read::read_to_end(&mut flate2::read::ZlibDecoder::new(compressed.as_slice()), &mut data).unwrap();
    assert_eq!(header[1], data.len() as u64, "{name}: header");
    data
}

/// The Float64 array `name` of `xml`.
fn floats(xml: &str, name: &str) -> Vec<f64> {
    payload(xml, name).chunks(8).map(|b| f64::from_le_bytes(b.try_into().unwrap())).collect()
}

#[test]
fn extents_count_points() {
    let fields = table(1, 3, 2);
    let xml = piece(&fields, 0, &Geometry::Image { width_d: 2.0, height_d: 1.0 });
    assert!(xml.contains(r#"<ImageData WholeExtent="0 3 0 2 0 0" Origin="0 0 0" Spacing="2 1 1">"#), "{xml}");
    assert!(xml.contains(r#"<Piece Extent="0 3 0 2 0 0">"#));
    assert_eq!(floats(&xml, "count").len(), 6, "one value per cell");
    assert_eq!(floats(&xml, "velocity_m_s").len(), 18);
    let geometry = Geometry::Rectilinear { x_d: vec![0.0, 2.0, 4.0, 5.0], z_d: vec![0.0, 1.0, 2.0] };
    let xml = piece(&fields, 0, &geometry);
    assert!(xml.contains(r#"<RectilinearGrid WholeExtent="0 3 0 2 0 0">"#), "{xml}");
    assert_eq!(floats(&xml, "x_d"), [0.0, 2.0, 4.0, 5.0]);
    assert_eq!(floats(&xml, "z_d"), [0.0, 1.0, 2.0]);
    assert_eq!(floats(&xml, "y"), [0.0]);
}

#[test]
fn nan_round_trips_through_base64() {
    let xml = piece(&table(1, 2, 2), 0, &Geometry::Image { width_d: 2.0, height_d: 1.0 });
    let t = floats(&xml, "T_m2_s2");
    // VTK order: (column 0, layer 0), (1, 0), (0, 1), (1, 1); (0, 1) was always empty.
    assert_eq!(t[0], 0.5);
    assert_eq!(t[2].to_bits(), f64::NAN.to_bits());
    let (tx, tz) = (floats(&xml, "T_x_m2_s2"), floats(&xml, "T_z_m2_s2"));
    assert_eq!((tx[1], tz[1]), (10.25, 10.75));
    assert!(tx[2].is_nan() && tz[2].is_nan());
    assert!(floats(&xml, "Ma")[2..].iter().all(|m| m.is_nan()), "no Mach above layer 0");
    let v = floats(&xml, "velocity_rel_plate_m_s");
    assert!(v[6].is_nan() && v[7].is_nan() && v[8] == 0.0);
}

#[test]
fn cells_come_back_x_fastest() {
    let fields = table(2, 3, 2);
    let xml = piece(&fields, 1, &Geometry::Image { width_d: 2.0, height_d: 1.0 });
    let expected = [100.0, 110.0, 120.0, 101.0, 111.0, 121.0];
    assert_eq!(floats(&xml, "count"), expected);
    assert_eq!(floats(&xml, "nu"), expected.map(|c| c / 1000.0));
    assert_eq!(payload(&xml, "jammed"), [0, 1, 0, 0, 1, 0]);
    let (v, rel) = (floats(&xml, "velocity_m_s"), floats(&xml, "velocity_rel_plate_m_s"));
    assert_eq!(v[..6], [100.25, -100.0, 0.0, 110.25, -110.0, 0.0]);
    assert_eq!(rel[..6], [100.25, -100.0 - PLATE.velocity_m_s, 0.0, 110.25, -110.0 - PLATE.velocity_m_s, 0.0]);
    assert_eq!(payload(&xml, "phase"), 1_i64.to_le_bytes());
    assert_eq!(floats(&xml, "phase_pi"), [2.0]);
    assert_eq!((floats(&xml, "plate_z_d"), floats(&xml, "plate_v_m_s")), (vec![1.5], vec![0.125]));
}

#[test]
fn geometry_is_exact() {
    let paper = Grid::new(3e-4, 200.0, 100.0, CellSize::PAPER);
    assert_eq!(Geometry::of(&paper, 100, 37), Geometry::Image { width_d: 2.0, height_d: 1.0 });
    let odd = Grid::new(1.0, 7.0, 3.5, CellSize::PAPER);
    let x_d = vec![0.0, 2.0, 4.0, 6.0, 7.0];
    assert_eq!(Geometry::of(&odd, 4, 2), Geometry::Rectilinear { x_d: x_d.clone(), z_d: vec![0.0, 1.0, 2.0] });
    assert_eq!(Geometry::of(&odd, 4, 4), Geometry::Rectilinear { x_d, z_d: vec![0.0, 1.0, 2.0, 3.0, 3.5] });
    let tall = Grid::new(1.0, 8.0, 3.5, CellSize::PAPER);
    assert_eq!(Geometry::of(&tall, 4, 4).extension(), "vtr", "a last partial layer kept");
    assert_eq!(Geometry::of(&tall, 4, 3).extension(), "vti");
}

/// A fresh scratch directory for `name`.
fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("vibrobed-vtk-test-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

/// Total bytes of the files under `dir`.
fn bytes_under(dir: &Path) -> u64 {
    fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            if e.file_type().unwrap().is_dir() { bytes_under(&e.path()) } else { e.metadata().unwrap().len() }
        })
        .sum()
}

#[test]
fn collection_lists_every_phase() {
    let dir = scratch("collection");
    let fields = table(12, 3, 2);
    let geometry = Geometry::Image { width_d: 2.0, height_d: 1.0 };
    write_collection(&dir, &fields, &geometry, &[PLATE; 12]).unwrap();
    let pvd = fs::read_to_string(dir.join(COLLECTION)).unwrap();
    let sets: Vec<&str> = pvd.lines().filter(|l| l.contains("<DataSet")).collect();
    assert_eq!(sets.len(), 12);
    for (k, line) in sets.iter().enumerate() {
        let expected =
            format!(r#"timestep="{}" group="" part="0" file="fields/phase_{k:02}.vti""#, 4.0 * k as f64 / 12.0);
        assert!(line.contains(&expected), "{line}");
        assert!(dir.join(format!("fields/phase_{k:02}.vti")).is_file());
    }
    crate::output::target::vibrobed_output(&dir.join(FOLDER)).unwrap();
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn estimate_bounds_the_files() {
    for (phases, columns, layers, partial) in
        [(1, 1, 1, false), (12, 3, 2, true), (50, 100, 40, false), (7, 41, 80, true)]
    {
        let dir = scratch("estimate");
        let grid = Grid::new(1.0, 2.0 * columns as f64 - f64::from(u8::from(partial)), 100.0, CellSize::PAPER);
        let geometry = Geometry::of(&grid, columns, layers);
        assert_eq!(geometry.extension() == "vtr", partial);
        write_collection(&dir, &table(phases, columns, layers), &geometry, &vec![PLATE; phases]).unwrap();
        let (actual, bound) = (bytes_under(&dir) as f64, estimated_bytes(phases, columns, layers));
        // A bound (compression only shrinks what it bounds), not an estimate of the compressed size.
        assert!(actual <= bound, "{phases} × {columns} × {layers}: {actual} > {bound}");
        fs::remove_dir_all(&dir).unwrap();
    }
}
