//! The statistics' files: `fields.csv` (one row per phase, column and layer),
//! `correlation.csv` (C_xx per bin), `shocks.csv` (one row per phase), `mach_profile.csv` (one
//! row per phase and layer), `onset.csv` (one row per sampling period), `snapshot.csv` (one row
//! per disk) and `scene.ron`. Unknown values (an always empty cell, no shock) are empty fields.
//! The statistics hand their results over; the headers are shared with the readers of `plot`.

use crate::scene::model::Scene;
use crate::stats::Statistics;
use crate::stats::correlation::Correlation;
use crate::stats::fields::Fields;
use crate::stats::grid::CellSize;
use crate::stats::onset::Onset;
use crate::stats::shocks::{self, Shock};
use crate::stats::snapshot::SnapshotFrame;
use anyhow::Context;
use std::fmt::Display;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

/// Header of `fields.csv`; units in the names (SI), ν and Ma dimensionless.
/// T_x and T_z come last, so that readers of the twelve columns before them still read the file.
pub const FIELDS_HEADER: &str =
    "phase,phase_pi,column,layer,count,nu,v_x_m_s,v_z_m_s,T_m2_s2,c_m_s,Ma,jammed,T_x_m2_s2,T_z_m2_s2";

/// Header of `fields.csv` as versions before T_x and T_z wrote it (`plot` still reads it).
pub const FIELDS_HEADER_WITHOUT_AXES: &str =
    "phase,phase_pi,column,layer,count,nu,v_x_m_s,v_z_m_s,T_m2_s2,c_m_s,Ma,jammed";

/// Header of `correlation.csv`.
pub const CORRELATION_HEADER: &str = "L_d,C_xx,C_xx_fluct";

/// Header of `shocks.csv`: heights in d above the plate surface (see `stats::shocks`).
pub const SHOCKS_HEADER: &str =
    "phase,phase_pi,shock_layer,shock_layer_d,max_mach,max_mach_layer_d,columns_with_shock,column_shock_median_d";

/// Header of `mach_profile.csv`: the column-averaged Ma per layer (centre `z_d`).
pub const MACH_PROFILE_HEADER: &str = "phase,phase_pi,layer,z_d,Ma,count";

/// Header of `onset.csv`.
pub const ONSET_HEADER: &str = "period,cycle,frames,modulation_d,max_modulation_d";

/// Header of `snapshot.csv`: x from the left wall and z above the plate surface, both in d;
/// velocities in the lab frame; the frame's time, phase and plate position on every row.
pub const SNAPSHOT_HEADER: &str = "disk,x_d,z_d,v_x_m_s,v_z_m_s,spin_rad_s,time_s,phase,phase_pi,plate_z_d,plate_v_m_s";

/// Writes the statistics' tables into `dir`, which must exist: `fields.csv`, `correlation.csv`
/// (and `correlation_above.csv` on a structured bottom), `shocks.csv`, `mach_profile.csv`,
/// `onset.csv` and `snapshot.csv`.
pub fn write_tables(dir: &Path, stats: &Statistics) -> anyhow::Result<()> {
    let fields = stats.fields();
    write_fields(&dir.join("fields.csv"), &fields)?;
    write_correlation(&dir.join("correlation.csv"), &stats.correlation())?;
    if let Some(above) = stats.correlation_above() {
        write_correlation(&dir.join("correlation_above.csv"), &above)?;
    }
    let shocks = shocks::shocks(&fields);
    write_shocks(&dir.join("shocks.csv"), &shocks)?;
    write_mach_profiles(&dir.join("mach_profile.csv"), &shocks, fields.cell)?;
    write_onset(&dir.join("onset.csv"), stats.onset())?;
    write_snapshot(&dir.join("snapshot.csv"), stats.snapshot(), stats.config().diameter_m)
}

/// `text` as one CSV cell: quoted, quotes doubled, when it holds a comma, a quote or a line break.
pub fn csv_cell(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) { format!("\"{}\"", text.replace('"', "\"\"")) } else { text.to_string() }
}

/// Writes `fields.csv`.
pub fn write_fields(path: &Path, fields: &Fields) -> anyhow::Result<()> {
    write_csv(path, FIELDS_HEADER, |out| {
        for c in &fields.cells {
            writeln!(
                out,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                c.phase,
                c.phase_pi,
                c.column,
                c.layer,
                c.count,
                c.area_fraction,
                maybe(c.velocity_m_s.map(|v| v.x)),
                maybe(c.velocity_m_s.map(|v| v.y)),
                maybe(c.temperature_m2_s2),
                maybe(c.sound_speed_m_s),
                maybe(c.mach),
                u8::from(c.jammed),
                maybe(c.axis_temperature_m2_s2.map(|t| t.x)),
                maybe(c.axis_temperature_m2_s2.map(|t| t.y))
            )?;
        }
        Ok(())
    })
}

/// Writes `correlation.csv`.
pub fn write_correlation(path: &Path, correlation: &Correlation) -> anyhow::Result<()> {
    write_csv(path, CORRELATION_HEADER, |out| {
        for ((l, c), f) in correlation.lag_d.iter().zip(&correlation.c_xx).zip(&correlation.c_xx_fluct) {
            writeln!(out, "{l},{c},{f}")?;
        }
        Ok(())
    })
}

/// Writes `shocks.csv`.
pub fn write_shocks(path: &Path, shocks: &[Shock]) -> anyhow::Result<()> {
    write_csv(path, SHOCKS_HEADER, |out| {
        for s in shocks {
            writeln!(
                out,
                "{},{},{},{},{},{},{},{}",
                s.phase,
                s.phase_pi,
                maybe(s.front.map(|c| c.layer)),
                maybe(s.front.map(|c| c.height_d)),
                maybe(s.max_mach.map(|m| m.0)),
                maybe(s.max_mach.map(|m| m.1)),
                s.columns_with_shock,
                maybe(s.column_median_d)
            )?;
        }
        Ok(())
    })
}

/// Writes `mach_profile.csv` for layers of `cell`.
pub fn write_mach_profiles(path: &Path, shocks: &[Shock], cell: CellSize) -> anyhow::Result<()> {
    write_csv(path, MACH_PROFILE_HEADER, |out| {
        for s in shocks {
            for (layer, (ma, count)) in s.profile.iter().zip(&s.layer_count).enumerate() {
                writeln!(
                    out,
                    "{},{},{layer},{},{},{count}",
                    s.phase,
                    s.phase_pi,
                    cell.layer_centre_d(layer),
                    maybe(*ma)
                )?;
            }
        }
        Ok(())
    })
}

/// Writes `onset.csv`.
pub fn write_onset(path: &Path, onset: &Onset) -> anyhow::Result<()> {
    write_csv(path, ONSET_HEADER, |out| {
        for p in onset.periods() {
            writeln!(out, "{},{},{},{},{}", p.period, p.cycle, p.frames, p.modulation_d, p.max_d)?;
        }
        Ok(())
    })
}

/// Writes `snapshot.csv` (only the header when no frame came) for disks of diameter `d` (m).
pub fn write_snapshot(path: &Path, snapshot: Option<&SnapshotFrame>, d: f64) -> anyhow::Result<()> {
    write_csv(path, SNAPSHOT_HEADER, |out| {
        let Some(s) = snapshot else { return Ok(()) };
        let disks = s.positions.iter().zip(&s.velocities).zip(&s.spins).enumerate();
        for (i, ((p, v), spin)) in disks {
            writeln!(
                out,
                "{i},{},{},{},{},{spin},{},{},{},{},{}",
                p.x / d,
                (p.y - s.plate_height_m) / d,
                v.x,
                v.y,
                s.time_s,
                s.phase,
                s.phase_pi,
                s.plate_height_m / d,
                s.plate_velocity_m_s
            )?;
        }
        Ok(())
    })
}

/// Writes the scene as RON (`scene.ron`): what was run, after `--set` overrides.
pub fn write_scene(path: &Path, scene: &Scene) -> anyhow::Result<()> {
    std::fs::write(path, scene_text(scene)?).with_context(|| format!("cannot write {}", path.display()))
}

/// The text of scene.ron: `scene` in RON (numbers written so that they read back exactly).
pub fn scene_text(scene: &Scene) -> anyhow::Result<String> {
    let config = ron::ser::PrettyConfig::new().struct_names(true);
    let text = ron::ser::to_string_pretty(scene, config).context("encoding scene.ron")?;
    let header =
        format!("// The scene of this run, after overrides (written by vibrobed {}).\n", env!("CARGO_PKG_VERSION"));
    Ok(header + &text + "\n")
}

fn write_csv(
    path: &Path,
    header: &str,
    rows: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<()>,
) -> anyhow::Result<()> {
    let file = File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
    let mut out = BufWriter::new(file);
    writeln!(out, "{header}")
        .and_then(|()| rows(&mut out))
        .and_then(|()| out.flush())
        .with_context(|| format!("cannot write {}", path.display()))
}

/// A value, or nothing.
fn maybe<T: Display>(x: Option<T>) -> String {
    x.map_or_else(String::new, |x| x.to_string())
}
