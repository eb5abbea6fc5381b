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
