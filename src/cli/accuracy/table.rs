//! The rows of `vibrobed accuracy`: DIR/accuracy.csv (one row per run), DIR/noise_floor.csv,
//! the terminal table and the frontier's verdict (where the step scheme's fields enter the
//! noise floor and the ratio of wall times there).

use super::errors::{Distances, NoiseFloor};
use crate::cli::compare::scheme_columns;
use crate::output::summary::Summary;
use crate::output::tables::csv_cell;
use std::fmt::Write as _;

/// One run of the comparison.
pub struct Row {
    /// Its directory under DIR (`event`, `event-seed-2`, `event-setting-1`, `step-1e-5`).
    pub label: String,
    /// What distinguishes it: `scene` (the reference), `seed=S`, the setting's overrides, or
    /// `dt=DT` for the step scheme.
    pub setting: String,
    /// Its seed.
    pub seed: u64,
    /// Its summary.
    pub summary: Summary,
    /// Its distances from the reference.
    pub distances: Distances,
    /// Largest deviation from the closed form in d (one-disk scenes with one).
    pub exact_d: Option<f64>,
    /// Whether its field distances are within the noise floor (None without `--seeds`).
    pub within: Option<bool>,
}

impl Row {
    /// Whether this is a step-scheme run.
    pub fn is_step(&self) -> bool {
        self.summary.step.is_some()
    }

    /// The step, for a step-scheme run.
    pub fn dt(&self) -> Option<f64> {
        self.summary.step.as_ref().map(|s| s.dt_s)
    }

    /// Whether this is an event run with another seed (part of the noise floor).
    pub fn is_seed_run(&self) -> bool {
        self.setting.starts_with("seed=")
    }
}

/// The header of accuracy.csv (the first four columns and the error columns are a contract).
pub const HEADER: &str = "scheme,setting,label,seed,dt_s,wall_time_s,steps_or_events,collisions,nu_l2_rel,T_l2_rel,\
                          Ma_l2_rel,wavelength_d,wavelength_error_d,shock_front_error_d,shock_front_mismatch_phases,\
                          max_overlap_d,ledger_error_rel,unprocessed_contacts,exact_height_error_d,fields_within_floor,\
                          stopped";

fn e6(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| format!("{v:.6e}"))
}

/// accuracy.csv.
pub fn csv(rows: &[Row]) -> String {
    let mut out = format!("{HEADER}\n");
    for row in rows {
        let s = &row.summary;
        let d = &row.distances;
        let (dt, work, _, unprocessed) = scheme_columns(s, |dt| format!("{dt:e}"), "");
        let within = row.within.map_or(String::new(), |w| w.to_string());
        let _ = writeln!(
            out,
            "{},{},{},{},{dt},{:.6},{work},{},{},{},{},{},{},{},{},{:.6e},{:.6e},{unprocessed},{},{within},{}",
            s.scheme,
            csv_cell(&row.setting),
            row.label,
            row.seed,
            s.wall_time_s,
            s.collisions,
            e6(d.area_fraction),
            e6(d.temperature),
            e6(d.mach),
            e6(s.statistics.wavelength_d),
            e6(d.wavelength_d),
            e6(d.shock_front_d),
            d.shock_mismatch,
            s.max_overlap_d,
            s.energy.ledger_error_rel,
            e6(row.exact_d),
            csv_cell(&s.stopped),
        );
    }
    out
}

/// noise_floor.csv: one row, empty values without seeds.
pub fn floor_csv(floor: &NoiseFloor) -> String {
    let f = &floor.floor;
    format!(
        "seeds,nu_l2_rel,T_l2_rel,Ma_l2_rel,wavelength_error_d,shock_front_error_d,shock_front_mismatch_phases\n\
         {},{},{},{},{},{},{}\n",
        floor.seeds,
        e6(f.area_fraction),
        e6(f.temperature),
        e6(f.mach),
        e6(f.wavelength_d),
        e6(f.shock_front_d),
        if floor.seeds > 0 { f.shock_mismatch.to_string() } else { String::new() },
    )
}

/// The table for the terminal, with the floor as its last line.
pub fn table(rows: &[Row], floor: &NoiseFloor, exact: bool) -> String {
    let option = |v: Option<f64>, digits: usize| v.map_or("-".to_string(), |v| format!("{v:.digits$e}"));
    let mut out = format!(
        "{:<17} {:>5} {:>8} {:>9} {:>9} {:>9} {:>8} {:>8} {:>4} {:>9} {:>9} {:>7}{} {:>6}  setting\n",
        "run",
        "seed",
        "wall (s)",
        "Δν L2",
        "ΔT L2",
        "ΔMa L2",
        "|Δλ| d",
        "front d",
        "miss",
        "overlap d",
        "ledger",
        "unproc",
        if exact { format!(" {:>9}", "exact d") } else { String::new() },
        "floor",
    );
    for row in rows {
        let s = &row.summary;
        let d = &row.distances;
        let (_, _, _, unprocessed) = scheme_columns(s, |dt| format!("{dt:e}"), "-");
        let _ = writeln!(
            out,
            "{:<17} {:>5} {:>8} {:>9} {:>9} {:>9} {:>8} {:>8} {:>4} {:>9.2e} {:>9.2e} {unprocessed:>7}{} {:>6}  {}",
            row.label,
            row.seed,
            if s.wall_time_s >= 0.01 { format!("{:.2}", s.wall_time_s) } else { format!("{:.1e}", s.wall_time_s) },
            option(d.area_fraction, 2),
            option(d.temperature, 2),
            option(d.mach, 2),
            option(d.wavelength_d, 1),
            option(d.shock_front_d, 1),
            d.shock_mismatch,
            s.max_overlap_d,
            s.energy.ledger_error_rel,
            if exact { format!(" {:>9}", option(row.exact_d, 2)) } else { String::new() },
            row.within.map_or("-", |w| if w { "within" } else { "above" }),
            row.setting,
        );
    }
    if floor.seeds > 0 {
        let f = &floor.floor;
        let _ = writeln!(
            out,
            "{:<17} {:>5} {:>8} {:>9} {:>9} {:>9} {:>8} {:>8} {:>4}",
            format!("noise floor ({})", floor.seeds),
            "",
            "",
            option(f.area_fraction, 2),
            option(f.temperature, 2),
            option(f.mach, 2),
            option(f.wavelength_d, 1),
            option(f.shock_front_d, 1),
            f.shock_mismatch,
        );
    }
    out
}

/// Where the step scheme's fields enter the noise floor: the largest dt from which on every
/// step run (that dt and all smaller ones) is within it, and the ratio of its wall time to the
/// reference event run's; or, when none is, the ratio at the smallest dt (a lower bound of the
/// ratio at equal error, since a smaller dt takes longer).
pub fn verdict(rows: &[Row], floor: &NoiseFloor) -> Option<String> {
    let reference = rows.first()?;
    let mut steps: Vec<&Row> = rows.iter().filter(|r| r.is_step()).collect();
    if steps.is_empty() {
        return None;
    }
    if floor.seeds == 0 {
        return Some("no noise floor (no --seeds): no verdict on where the step scheme's fields enter it".into());
    }
    steps.sort_by(|a, b| a.dt().unwrap_or(0.0).total_cmp(&b.dt().unwrap_or(0.0)));
    let entered = steps.iter().take_while(|r| r.within == Some(true)).last();
    let event_wall = reference.summary.wall_time_s;
    let ratio = |r: &Row| r.summary.wall_time_s / event_wall;
    let goal = |x: f64| if x >= 10.0 { "meets" } else { "misses" };
    Some(match entered {
        Some(row) => format!(
            "the step scheme's fields (ν, T, Ma) are within the noise floor from dt = {:e} s on: {:.2} s of wall \
             time against {:.2} s for the reference event run, a ratio of {:.1} ({} the goal of 10)",
            row.dt().unwrap_or(0.0),
            row.summary.wall_time_s,
            event_wall,
            ratio(row),
            goal(ratio(row)),
        ),
        None => {
            let smallest = steps[0];
            format!(
                "the step scheme's fields are not within the noise floor at the smallest dt, {:e} s, where it took \
                 {:.2} s against {:.2} s for the reference event run, a ratio of {:.1}: a lower bound of the ratio \
                 at equal field error",
                smallest.dt().unwrap_or(0.0),
                smallest.summary.wall_time_s,
                event_wall,
                ratio(smallest),
            )
        }
    })
}
