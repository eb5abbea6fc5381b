//! Everything a run writes: the output directory (written atomically) and summary.json.

pub mod directory;
pub mod summary;
