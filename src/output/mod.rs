//! Everything a run writes: the output directory (written atomically), summary.json and the
//! figures drawn from a run directory (`plot`).

pub mod directory;
pub mod plot;
pub mod summary;
pub mod target;
