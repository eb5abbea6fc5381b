//! Inelastic-collapse studies: three disks on a line, a vibrated column, a freely cooling gas.
//!
//! `cargo run --release --example collapse_studies` regenerates everything in
//! `validation/collapse/` (figures as PNG and SVG, CSV data and `tables.md`); the README there
//! says what each study shows. The scenes are `scenarios/collapse-*.ron`, loaded and varied
//! field by field. Runs are spread over two threads. Each study is a module of its own; the
//! figures are drawn with the library's panel plotter (`vibrobed::output::plot::panels`).

mod column;
mod cooling_gas;
mod three_disks;

use anyhow::{Context, Result, anyhow};
use plotters::style::RGBColor;
use std::fmt::Write as _;
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;
use vibrobed::event::engine::Stop;
use vibrobed::scene::Scene;
use vibrobed::scene::load::load_scene_str;
use vibrobed::scene::model::CollapseResponse;

/// A study: writes its CSV and figures into the folder and appends its section to the tables.
type Study = fn(&Path, &mut String) -> Result<()>;

fn main() -> Result<()> {
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("validation/collapse");
    std::fs::create_dir_all(&out)?;
    let started = Instant::now();
    let mut tables =
        String::from("<!-- Written by `cargo run --release --example collapse_studies`; do not edit. -->\n\n");
    let studies: [(&str, Study); 3] =
        [("(a) three disks", three_disks::run), ("(b) column", column::run), ("(c) cooling gas", cooling_gas::run)];
    for (name, study) in studies {
        let t = Instant::now();
        study(&out, &mut tables)?;
        eprintln!("{name}: {:.1} s", t.elapsed().as_secs_f64());
    }
    let total = started.elapsed().as_secs_f64();
    writeln!(tables, "Total wall time of the example: {total:.0} s (2 threads).")?;
    std::fs::write(out.join("tables.md"), &tables)?;
    eprintln!("total: {total:.1} s; wrote {}", out.display());
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Running

fn load(origin: &str, text: &str) -> Result<Scene> {
    load_scene_str(origin, text, &[]).map_err(|e| anyhow!("{e}"))
}

/// Runs `f` on every item on two threads; results in item order.
fn parallel_map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<R>>> = Mutex::new((0..items.len()).map(|_| None).collect());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= items.len() {
                        break;
                    }
                    let r = f(&items[i]);
                    results.lock().unwrap()[i] = Some(r);
                }
            });
        }
    });
    results.into_inner().unwrap().into_iter().map(|r| r.expect("every item ran")).collect()
}

/// How a run ended, in one word, and the text of the engine.
fn outcome(stop: &Stop) -> &'static str {
    match stop {
        Stop::Completed => "completed",
        Stop::EventBudget(_) => "budget",
        Stop::Collapse(_) => "collapse",
        Stop::Pinned { .. } => "pinned",
        Stop::Stalled { .. } => "stalled",
        Stop::Crowded { .. } => "crowded",
        Stop::Escaped { .. } => "escaped",
        Stop::Crawling { .. } => "crawling",
        Stop::Interrupted { .. } => "interrupted",
    }
}

/// Every word `outcome` can return, in the order the column tables and figure list them.
const OUTCOMES: [&str; 9] =
    ["completed", "collapse", "pinned", "budget", "stalled", "crawling", "crowded", "escaped", "interrupted"];

/// A CSV field: quoted (with inner quotes doubled) when it holds a comma, a quote or a newline.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_string() }
}

/// Checks that every row of `csv` has as many fields as its header (quotes respected).
fn check_csv(name: &str, csv: &str) -> Result<()> {
    let fields = |line: &str| {
        let (mut n, mut quoted) = (1, false);
        for c in line.chars() {
            match c {
                '"' => quoted = !quoted,
                ',' if !quoted => n += 1,
                _ => {}
            }
        }
        n
    };
    let mut lines = csv.lines();
    let header = fields(lines.next().context("a header")?);
    for (i, line) in lines.enumerate() {
        anyhow::ensure!(
            fields(line) == header,
            "{name}: row {} has {} fields, the header {header}",
            i + 1,
            fields(line)
        );
    }
    Ok(())
}

fn tc(contact_fraction: f64) -> CollapseResponse {
    CollapseResponse::Tc { contact_fraction }
}

fn response_name(r: CollapseResponse) -> String {
    match r {
        CollapseResponse::Stop => "TC off (Stop)".into(),
        CollapseResponse::Tc { contact_fraction } => format!("TC contact fraction {contact_fraction:.0e}"),
        CollapseResponse::Hertz { young_pa, poisson } => format!("TC Hertz time, E = {young_pa:.2e} Pa, ν = {poisson}"),
    }
}

/// "a–b" of the smallest and largest value (one value when they agree at this precision).
fn range_text(values: impl IntoIterator<Item = f64>, fmt: impl Fn(f64) -> String) -> String {
    let (lo, hi) = values.into_iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if lo > hi {
        return "–".into();
    }
    let (a, b) = (fmt(lo), fmt(hi));
    if a == b { a } else { format!("{a} to {b}") }
}

// ---------------------------------------------------------------------------------------------
// Colours of the figures besides plotters' RED, BLUE and BLACK

const GREEN_DARK: RGBColor = RGBColor(0, 140, 0);
const ORANGE: RGBColor = RGBColor(230, 130, 0);
const GREY: RGBColor = RGBColor(120, 120, 120);
const PURPLE: RGBColor = RGBColor(140, 40, 180);
