//! Everything a run writes: the output directory (written atomically), its files (summary.json,
//! the statistics' tables, scene.ron: `run_files`) and the figures drawn from a run directory
//! (`plot`, which reads the tables back with the headers of `tables`).

pub mod directory;
pub mod plot;
pub mod run_files;
pub mod summary;
pub mod tables;
pub mod target;
pub mod vtk;

/// Reads all of `input` if it holds at most `max_bytes` (None if more: a file a hostile or
/// mistaken path could make huge is never read whole).
pub fn read_at_most(input: impl std::io::Read, max_bytes: u64) -> std::io::Result<Option<String>> {
    let mut text = String::new();
    std::io::Read::read_to_string(&mut input.take(max_bytes + 1), &mut text)?;
    Ok((text.len() as u64 <= max_bytes).then_some(text))
}
