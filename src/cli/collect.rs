//! `vibrobed collect DIR [--plot RESULT:PATH]...`: the table of a sweep's points
//! (DIR/collected.csv) and figures of a result against an axis (DIR/plots/), see `sweep`.

use super::{CliError, say};
use crate::sweep::collect::{self, CollectError, Status};
use crate::sweep::figure::{self, Request};
use std::path::PathBuf;

/// Arguments of `vibrobed collect`.
#[derive(Debug, clap::Args)]
pub struct CollectArgs {
    /// A sweep directory (`vibrobed sweep SWEEP.ron --out DIR`): points.csv and the points' runs.
    #[arg(value_name = "DIR")]
    pub dir: PathBuf,
    /// Also draw RESULT (a column of collected.csv, e.g. `wavelength_d`) against the axis PATH
    /// (e.g. `drive.frequency_hz`) into DIR/plots/RESULT-vs-PATH.png and .svg.
    #[arg(long = "plot", value_name = "RESULT:PATH")]
    pub plots: Vec<Request>,
}

impl From<CollectError> for CliError {
    fn from(error: CollectError) -> Self {
        match error {
            CollectError::Input(message) => CliError::Input(message),
            CollectError::Other(error) => CliError::Other(error),
        }
    }
}

/// Writes the table and the figures, once every input is read and every `--plot` checked; a
/// point that did not complete makes the exit code 3, each named on stderr.
pub fn collect(args: &CollectArgs) -> Result<(), CliError> {
    let table = collect::read(&args.dir)?;
    let plots = args.plots.iter().map(|r| figure::prepare(&table, r)).collect::<Result<Vec<_>, _>>()?;
    let written = collect::write(&args.dir, &table)?;
    let mut files = std::collections::BTreeSet::new();
    for plot in &plots {
        files.extend(figure::save_plot(&args.dir, plot)?);
    }
    let count = |status: Status| table.rows.iter().filter(|r| r.status == status).count();
    let figures = if plots.is_empty() { String::new() } else { format!("; {} figures in plots/", files.len()) };
    say(format!(
        "{}: {} points: {} completed, {} stopped, {} failed, {} missing{figures}",
        written.display(),
        table.rows.len(),
        count(Status::Completed),
        count(Status::Stopped),
        count(Status::Failed),
        count(Status::Missing)
    ));
    let unfinished: Vec<String> = table
        .rows
        .iter()
        .filter(|r| r.status != Status::Completed)
        .map(|r| match table.label(r) {
            label if label.is_empty() => format!("  point {}: {}", r.point, r.reason),
            label => format!("  point {} ({label}): {}", r.point, r.reason),
        })
        .collect();
    if unfinished.is_empty() {
        return Ok(());
    }
    Err(CliError::Stopped(format!(
        "{} of {} points did not complete:\n{}",
        unfinished.len(),
        table.rows.len(),
        unfinished.join("\n")
    )))
}
