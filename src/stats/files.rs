//! The statistics' files: `fields.csv` (one row per phase, column and layer) and
//! `correlation.csv` (C_xx per bin). Unknown values (an always empty cell) are empty fields.

use super::correlation::Correlation;
use super::fields::Fields;
use anyhow::Context;
use std::fmt::Display;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

/// Header of `fields.csv`; units in the names (SI), ν and Ma dimensionless.
pub const FIELDS_HEADER: &str = "phase,phase_pi,column,layer,count,nu,v_x_m_s,v_z_m_s,T_m2_s2,c_m_s,Ma,jammed";

/// Header of `correlation.csv`.
pub const CORRELATION_HEADER: &str = "L_d,C_xx,C_xx_fluct";

/// Writes `fields.csv`.
pub fn write_fields(path: &Path, fields: &Fields) -> anyhow::Result<()> {
    write_csv(path, FIELDS_HEADER, |out| {
        for c in &fields.cells {
            writeln!(
                out,
                "{},{},{},{},{},{},{},{},{},{},{},{}",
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
                u8::from(c.jammed)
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
