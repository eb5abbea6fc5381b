//! Scene files: the RON format (plain serde data), loading with file:line:col errors,
//! `--set path=value` overrides and validation. Nothing outside this module sees RON.

pub mod model;

pub use model::Scene;
