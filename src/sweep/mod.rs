//! Sweeps: runs of a scene over a grid of `--set` overrides, each point a `vibrobed run` in a
//! directory of its own; local workers or a Slurm job array; resumable; collected into one
//! table (see README, "Sweeps").

pub mod collect;
pub mod figure;
pub mod model;
pub mod run;
pub mod slurm;
