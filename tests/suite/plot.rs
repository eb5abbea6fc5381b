//! `vibrobed plot` end to end: a tiny run (300 disks, 2 cycles from rest) writes the snapshot
//! (one row per disk), the shocks, the onset table and its resolved scene; `plot` draws Figs. 1–3
//! from it as non-trivial PNG and SVG files, also for two runs together; a directory without the
//! files is bad input (exit 2) naming the missing file.

use crate::common;

use common::cli::vibrobed;
use std::path::Path;
use std::process::Output;
use vibrobed::scene::load::{load_scene, load_scene_str};

const TINY: [&str; 6] = ["--set", "disks.count=300", "--set", "run.transient_cycles=0", "--set", "run.cycles=2"];

fn scratch(name: &str) -> common::cli::Scratch {
    common::cli::scratch("plot", name)
}

fn ok(out: &Output) {
    assert!(out.status.success(), "stderr: {}", String::from_utf8_lossy(&out.stderr));
}

fn figures_exist(dir: &Path, stems: &[&str]) {
    for stem in stems {
        let png = std::fs::read(dir.join(format!("{stem}.png"))).unwrap_or_else(|_| panic!("{stem}.png"));
        assert!(png.starts_with(b"\x89PNG") && png.len() > 20_000, "{stem}.png: {} bytes", png.len());
        let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap_or_else(|_| panic!("{stem}.svg"));
        assert!(svg.contains("<svg") && svg.len() > 10_000, "{stem}.svg: {} bytes", svg.len());
    }
}

#[test]
fn a_tiny_run_is_plotted() {
    let dir = scratch("tiny");
    let mut args = vec!["run", "--out", "run"];
    args.extend_from_slice(&TINY);
    ok(&vibrobed(&dir, &args));
    let run = dir.join("run");

    let snapshot = std::fs::read_to_string(run.join("snapshot.csv")).unwrap();
    assert_eq!(snapshot.lines().count(), 1 + 300);
    let row: Vec<&str> = snapshot.lines().nth(1).unwrap().split(',').collect();
    assert_eq!((row[7], row[8]), ("23", "1.84"), "the snapshot's phase is 1.84π");
    assert_eq!(std::fs::read_to_string(run.join("shocks.csv")).unwrap().lines().count(), 1 + 50);
    assert_eq!(std::fs::read_to_string(run.join("onset.csv")).unwrap().lines().count(), 1 + 1);
    assert!(std::fs::read_to_string(run.join("mach_profile.csv")).unwrap().lines().count() > 50);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap()).unwrap();
    assert!(summary["onset_cycle"].is_null() || summary["onset_cycle"].is_f64());
    assert_eq!(summary["onset_threshold_d"], 2.5);
    // scene.ron is the resolved scene, overrides included.
    let text = std::fs::read_to_string(run.join("scene.ron")).unwrap();
    let written = load_scene_str("scene.ron", &text, &[]).unwrap();
    let overrides: Vec<String> = TINY.iter().skip(1).step_by(2).map(|s| s.to_string()).collect();
    assert_eq!(written, load_scene(None, &overrides).unwrap());

    ok(&vibrobed(&dir, &["plot", "run"]));
    let stems = ["fig1-density-velocity", "fig1-mach", "fig2-snapshot", "fig3-correlation", "fig4-temperatures"];
    figures_exist(&run.join("figures"), &stems);
    let svg = std::fs::read_to_string(run.join("figures/fig4-temperatures.svg")).unwrap();
    assert!(svg.contains("T_x / T_z") && svg.contains("bottom third"), "Fig. 4's panels");
    // Only the figures asked for; a figure number out of range is a usage error.
    ok(&vibrobed(&dir, &["plot", "run", "--figure", "4", "--figure", "2", "--out", "some"]));
    let mut some: Vec<String> =
        std::fs::read_dir(dir.join("some")).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    some.sort();
    assert_eq!(some, ["fig2-snapshot.png", "fig2-snapshot.svg", "fig4-temperatures.png", "fig4-temperatures.svg"]);
    assert_eq!(vibrobed(&dir, &["plot", "run", "--figure", "5"]).status.code(), Some(2));

    // Two runs: overlaid C_xx, both snapshots, Fig. 1 per run (labels made unique by directory).
    std::fs::create_dir(dir.join("again")).unwrap();
    for entry in std::fs::read_dir(&run).unwrap() {
        let entry = entry.unwrap();
        if entry.file_type().unwrap().is_file() {
            std::fs::copy(entry.path(), dir.join("again").join(entry.file_name())).unwrap();
        }
    }
    let out = vibrobed(&dir, &["plot", "run", "again"]);
    assert_eq!(out.status.code(), Some(2), "several runs need --out");
    ok(&vibrobed(&dir, &["plot", "run", "again", "--out", "both", "--column", "5", "--wavelength-d", "40"]));
    let out = vibrobed(&dir, &["plot", "run", "--wavelength-d", "-3"]);
    assert_eq!(out.status.code(), Some(2));
    figures_exist(
        &dir.join("both"),
        &[
            "fig1-mach-huang-fig1__run_",
            "fig1-density-velocity-huang-fig1__again_",
            "fig2-snapshot",
            "fig3-correlation",
            "fig4-temperatures",
        ],
    );
}

#[test]
fn cells_of_another_size_are_plotted_in_d() {
    // 4 d × 0.5 d cells: 50 columns of 4 d, layers of half a diameter; the figures follow.
    let dir = scratch("cells");
    let mut args =
        vec!["run", "--out", "run", "--set", "statistics.cell_width_d=4", "--set", "statistics.cell_height_d=0.5"];
    args.extend_from_slice(&TINY);
    ok(&vibrobed(&dir, &args));
    let fields = std::fs::read_to_string(dir.join("run/fields.csv")).unwrap();
    let last: Vec<&str> = fields.lines().last().unwrap().split(',').collect();
    assert_eq!(last[2], "49", "50 columns of 4 d in 200 d");
    let profile = std::fs::read_to_string(dir.join("run/mach_profile.csv")).unwrap();
    assert_eq!(profile.lines().nth(2).unwrap().split(',').nth(3), Some("0.75"), "layer 1's centre");
    ok(&vibrobed(&dir, &["plot", "run"]));
    figures_exist(&dir.join("run/figures"), &["fig1-density-velocity", "fig1-mach"]);
}

#[test]
fn a_structured_run_adds_the_correlation_above_the_bumps_to_fig3() {
    let dir = scratch("structured");
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/huang-fig2-structured.ron");
    let mut args = vec!["run", scene, "--out", "run"];
    args.extend_from_slice(&TINY);
    ok(&vibrobed(&dir, &args));
    ok(&vibrobed(&dir, &["plot", "run"]));
    figures_exist(&dir.join("run/figures"), &["fig3-correlation", "fig2-snapshot"]);
    let svg = std::fs::read_to_string(dir.join("run/figures/fig3-correlation.svg")).unwrap();
    assert!(svg.contains("disks above the bumps"), "the second curve is in the legend");
}

#[test]
fn missing_or_bad_files_are_bad_input_naming_the_file() {
    let dir = scratch("bad");
    std::fs::create_dir(dir.join("empty")).unwrap();
    let out = vibrobed(&dir, &["plot", "empty"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("summary.json"), "{}", String::from_utf8_lossy(&out.stderr));

    let out = vibrobed(&dir, &["plot", "nowhere"]);
    assert_eq!(out.status.code(), Some(2));

    let short = ["--set", "disks.count=300", "--set", "run.transient_cycles=0", "--set", "run.cycles=0.2"];
    let mut args = vec!["run", "--out", "run"];
    args.extend_from_slice(&short);
    ok(&vibrobed(&dir, &args));
    std::fs::remove_file(dir.join("run/snapshot.csv")).unwrap();
    let out = vibrobed(&dir, &["plot", "run"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("snapshot.csv"), "{}", String::from_utf8_lossy(&out.stderr));

    let fields = dir.join("run/fields.csv");
    let mut text = std::fs::read_to_string(&fields).unwrap();
    text = text.replacen("\n0,0,", "\n0,zero,", 1);
    std::fs::write(&fields, text).unwrap();
    let out = vibrobed(&dir, &["plot", "run"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("fields.csv:2: column phase_pi"), "{stderr}");
}
