//! The files of a run directory, all written here: `summary.json`, the statistics' tables
//! (`tables`), the fields for ParaView (`vtk`) and `scene.ron`, the scene as run.

use super::tables::{write_scene, write_tables};
use crate::scene::model::Scene;
use crate::stats::Statistics;
use anyhow::Context;
use std::path::Path;

/// Writes `summary.json`, the statistics' tables, `fields.pvd` with `fields/` and `scene.ron`
/// of a run (or an analysed trajectory) of `scene` into `dir`, which must exist.
pub fn write_run(dir: &Path, scene: &Scene, summary: &impl serde::Serialize, stats: &Statistics) -> anyhow::Result<()> {
    let json = serde_json::to_string_pretty(summary).context("encoding summary.json")?;
    std::fs::write(dir.join("summary.json"), json + "\n").context("writing summary.json")?;
    write_tables(dir, stats)?;
    super::vtk::write_fields_vtk(dir, scene, stats)?;
    write_scene(&dir.join("scene.ron"), scene)
}
