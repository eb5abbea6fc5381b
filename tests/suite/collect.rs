//! `vibrobed collect` end to end, on a sweep directory written by hand as `vibrobed sweep` leaves
//! one: 5 points over `drive.frequency_hz` × `seed`, three with a summary.json and shocks.csv
//! (one without a status file), one failed (its status file only), one not run. The table has
//! every point in order, the exit code is 3 naming the unfinished points, `--plot` draws PNG and
//! SVG, and bad input (an unknown column, a malformed points.csv or summary.json) exits 2
//! writing nothing.

use crate::common::cli::{Scratch, entries, scratch, vibrobed};
use std::path::{Path, PathBuf};
use std::process::Output;

const POINTS: &str = "point,dir,scene,drive.frequency_hz,seed,overrides\n\
                      0,points/0000,scenes/bed.ron,20,1,drive.frequency_hz=20 seed=1\n\
                      1,points/0001,scenes/bed.ron,20,2,drive.frequency_hz=20 seed=2\n\
                      2,points/0002,scenes/bed.ron,25,1,drive.frequency_hz=25 seed=1\n\
                      3,points/0003,scenes/bed.ron,25,2,drive.frequency_hz=25 seed=2\n\
                      4,points/0004,scenes/bed.ron,30,1,drive.frequency_hz=30 seed=1\n";

/// A minimal summary.json: λ (JSON text), the first collapse episode (JSON text) and warnings.
fn summary(wavelength: &str, first: &str, warnings: &str) -> String {
    format!(
        "{{\n  \"scheme\": \"event\",\n  \"scene\": \"bed\",\n  \"events\": {{ \"disk_disk\": 120, \"total\": 200 }},\n  \
         \"energy\": {{ \"ledger_error_rel\": 1e-16 }},\n  \"collapse\": {{ \"detected\": false, \"first\": {first} }},\n  \
         \"wavelength_d\": {wavelength},\n  \"stopped\": \"completed\"{warnings}\n}}\n"
    )
}

/// shocks.csv of three phases, fronts at `fronts` (empty: none).
fn shocks(fronts: [&str; 3]) -> String {
    let mut text = "phase,phase_pi,shock_layer,shock_layer_d,max_mach,max_mach_layer_d,columns_with_shock,\
                    column_shock_median_d\n"
        .to_string();
    for (k, front) in fronts.iter().enumerate() {
        let layer = if front.is_empty() { "" } else { "3" };
        text += &format!("{k},{},{layer},{front},{},2.5,0,\n", 0.04 * k as f64, 1.5 + k as f64);
    }
    text
}

/// The sweep directory (in its scratch directory): points 0–2 ran (2 without a status file), 3
/// failed, 4 did not run.
fn sweep(name: &str) -> (Scratch, PathBuf) {
    let scratch = scratch("collect", name);
    let dir = scratch.join("sweep");
    std::fs::create_dir_all(dir.join("logs")).unwrap();
    std::fs::write(dir.join("points.csv"), POINTS).unwrap();
    let runs = [
        ("0000", summary("44.5", "{ \"time_s\": 0.5, \"disks\": 3 }", ""), ["12.0", "", "14.0"]),
        (
            "0001",
            summary("46.5", "null", ",\n  \"warnings\": [\"overlap 0.02 d, above 0.01 d\", \"slow\"]"),
            ["", "", ""],
        ),
        ("0002", summary("null", "null", ""), ["10.0", "", ""]),
    ];
    for (k, (point, summary, fronts)) in runs.into_iter().enumerate() {
        let run = dir.join("points").join(point);
        std::fs::create_dir_all(&run).unwrap();
        std::fs::write(run.join("summary.json"), summary).unwrap();
        std::fs::write(run.join("shocks.csv"), shocks(fronts)).unwrap();
        if k < 2 {
            std::fs::write(dir.join("logs").join(format!("{point}.status")), "completed\n").unwrap();
        }
    }
    std::fs::write(dir.join("logs/0003.status"), "failed (exit 1): cannot place 2500 disks\n").unwrap();
    (scratch, dir)
}

fn collect(dir: &Path, args: &[&str]) -> Output {
    let dir = dir.to_str().unwrap();
    vibrobed(Path::new("/"), &[&["collect", dir], args].concat())
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The cells of a CSV line (quoted cells unquoted).
fn cells(line: &str) -> Vec<String> {
    let (mut cells, mut cell, mut quoted) = (Vec::new(), String::new(), false);
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => cell.push(chars.next().unwrap()),
            '"' => quoted = !quoted,
            ',' if !quoted => cells.push(std::mem::take(&mut cell)),
            _ => cell.push(c),
        }
    }
    cells.push(cell);
    cells
}

#[test]
fn every_point_is_a_row_and_the_unfinished_are_named() {
    let (_scratch, dir) = sweep("table");
    let out = collect(&dir, &[]);
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    let err = stderr(&out);
    assert!(err.contains("2 of 5 points did not complete"), "{err}");
    assert!(err.contains("point 3 (drive.frequency_hz=25 seed=2): failed (exit 1): cannot place 2500 disks"), "{err}");
    assert!(err.contains("point 4 (drive.frequency_hz=30 seed=1): missing"), "{err}");
    assert!(!err.contains("point 2"), "{err}");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("5 points: 3 completed, 0 stopped, 1 failed, 1 missing"), "{stdout}");

    let text = std::fs::read_to_string(dir.join("collected.csv")).unwrap();
    let lines: Vec<Vec<String>> = text.lines().map(cells).collect();
    let header: Vec<&str> = lines[0].iter().map(String::as_str).collect();
    assert_eq!(
        header,
        [
            "point",
            "drive.frequency_hz",
            "seed",
            "status",
            "scheme",
            "scene",
            "events.disk_disk",
            "events.total",
            "energy.ledger_error_rel",
            "collapse.detected",
            "collapse.first.time_s",
            "collapse.first.disks",
            "wavelength_d",
            "stopped",
            "warnings",
            "front_phases",
            "front_mean_d",
            "max_mach"
        ]
    );
    assert_eq!(lines.len(), 6);
    let column = |name: &str| -> Vec<&str> {
        let k = header.iter().position(|h| *h == name).unwrap();
        lines[1..].iter().map(|row| row[k].as_str()).collect()
    };
    assert_eq!(column("point"), ["0", "1", "2", "3", "4"]);
    assert_eq!(column("drive.frequency_hz"), ["20", "20", "25", "25", "30"]);
    assert_eq!(column("status"), ["completed", "completed", "completed", "failed", "missing"]);
    assert_eq!(column("events.disk_disk"), ["120", "120", "120", "", ""]);
    assert_eq!(column("energy.ledger_error_rel"), ["1e-16", "1e-16", "1e-16", "", ""]);
    assert_eq!(column("collapse.first.time_s"), ["0.5", "", "", "", ""]);
    assert_eq!(column("wavelength_d"), ["44.5", "46.5", "", "", ""]);
    assert_eq!(column("warnings"), ["", "overlap 0.02 d, above 0.01 d | slow", "", "", ""]);
    assert!(text.contains(",\"overlap 0.02 d, above 0.01 d | slow\","), "{text}");
    assert_eq!(column("front_phases"), ["2", "0", "1", "", ""]);
    assert_eq!(column("front_mean_d"), ["13.0", "", "10.0", "", ""]);
    assert_eq!(column("max_mach"), ["3.5", "3.5", "3.5", "", ""]);

    // All points completed: exit 0, and collected.csv replaced.
    std::fs::write(dir.join("points.csv"), POINTS.lines().take(3).collect::<Vec<_>>().join("\n") + "\n").unwrap();
    let out = collect(&dir, &[]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_eq!(std::fs::read_to_string(dir.join("collected.csv")).unwrap().lines().count(), 3);
    assert_eq!(entries(&dir), ["collected.csv", "logs", "points", "points.csv"]);
}

#[test]
fn a_result_is_drawn_against_an_axis() {
    let (_scratch, dir) = sweep("plot");
    let out = collect(&dir, &["--plot", "wavelength_d:drive.frequency_hz"]);
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    let plots = dir.join("plots");
    assert_eq!(entries(&plots), ["wavelength_d-vs-drive.frequency_hz.png", "wavelength_d-vs-drive.frequency_hz.svg"]);
    let png = std::fs::read(plots.join("wavelength_d-vs-drive.frequency_hz.png")).unwrap();
    assert!(png.starts_with(b"\x89PNG"));
    let svg = std::fs::read_to_string(plots.join("wavelength_d-vs-drive.frequency_hz.svg")).unwrap();
    assert!(svg.contains("3 points without a value"), "the title counts the null λ, failed and missing points");
    assert!(svg.contains("(2 seeds)"), "the legend gives the seeds averaged");
    // Drawn again, the figures are replaced.
    assert_eq!(collect(&dir, &["--plot", "wavelength_d:drive.frequency_hz"]).status.code(), Some(3));
    assert_eq!(entries(&plots).len(), 2);
}

#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let (_scratch, dir) = sweep("bad");
    let refused = |args: &[&str], expected: &str| {
        let before = entries(&dir);
        let out = collect(&dir, args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(expected), "{args:?}: {}", stderr(&out));
        assert_eq!(entries(&dir), before, "{args:?} wrote something");
    };
    refused(
        &["--plot", "lambda:drive.frequency_hz"],
        "no column \"lambda\"; the columns are point, drive.frequency_hz",
    );
    refused(&["--plot", "wavelength_d:drive.gamma"], "the axes are drive.frequency_hz, seed");
    refused(&["--plot", "wavelength_d"], "not RESULT:PATH");

    let points = dir.join("points.csv");
    // A line short of a field (the last, the overrides, may hold commas: a long line is not an error).
    std::fs::write(&points, POINTS.replace("2,points/0002,", "2,")).unwrap();
    refused(&[], &format!("{}:4: 5 fields, not the header's 6 fields", points.display()));
    std::fs::write(&points, POINTS.replace("3,points/0003", "x,points/0003")).unwrap();
    refused(&[], &format!("{}:5: point \"x\"", points.display()));
    std::fs::write(&points, POINTS.replace("4,points/0004", "4,../elsewhere")).unwrap();
    refused(&[], &format!("{}:6: dir \"../elsewhere\"", points.display()));
    std::fs::write(&points, POINTS).unwrap();

    let summary = dir.join("points/0001/summary.json");
    std::fs::write(&summary, "{\n  \"scheme\": \"event\",\n  \"disks\": 25 00\n}\n").unwrap();
    refused(&[], &format!("{}:3:", summary.display()));
    std::fs::remove_file(&points).unwrap();
    refused(&[], &format!("{} is not a sweep directory (no points.csv)", dir.display()));
}
