//! The `run` command end to end: the paper's scene runs two cycles to completion and writes a
//! summary with the documented keys; the same seed gives the same final state bit for bit; bad
//! input exits with code 2 and writes nothing.

use crate::common;

use common::cli::vibrobed;
use std::path::Path;
use std::process::Output;

fn scratch(name: &str) -> common::cli::Scratch {
    common::cli::scratch("cli-run", name)
}

/// `vibrobed run ARGS` in `dir`.
fn run(dir: &Path, args: &[&str]) -> Output {
    vibrobed(dir, &[&["run"][..], args].concat())
}

fn summary(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("summary.json written")).expect("valid JSON")
}

#[test]
fn paper_scene_runs_two_cycles_to_completion() {
    let dir = scratch("paper");
    let out = run(&dir, &["--out", "two", "--set", "run.transient_cycles=0", "--set", "run.cycles=2"]);
    assert!(out.status.success(), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    let s = summary(&dir.join("two/summary.json"));
    assert_eq!(s["scheme"], "event");
    assert_eq!(s["scene"], "huang-fig1");
    assert_eq!(s["stopped"], "completed");
    assert!((s["simulated_time_s"].as_f64().unwrap() - 0.1).abs() < 1e-12);
    for key in ["disk_disk", "side_wall", "plate", "lid", "cell_crossing", "sample", "total"] {
        assert!(s["events"][key].is_u64(), "events.{key} missing");
    }
    assert!(s["events"]["plate"].as_u64().unwrap() > 2500, "every disk lands on the plate");
    assert!(s["collisions"].as_u64().unwrap() > 100_000);
    assert!(s["events_per_second"].as_f64().unwrap() > 0.0);
    let overlap = s["max_overlap_d"].as_f64().unwrap();
    assert!((0.0..1e-10).contains(&overlap), "deepest overlap {overlap} d");
    let energy = &s["energy"];
    for key in ["initial_j", "final_j", "dissipated_j", "wall_work_j"] {
        assert!(energy[key].is_f64(), "energy.{key} missing");
    }
    assert!(energy["ledger_error_rel"].as_f64().unwrap() < 1e-10);
    assert_eq!(s["state_sha256"].as_str().unwrap().len(), 64);
    assert!(s.get("wavelength_above_d").is_none(), "a flat bottom has no C_xx above the bumps");
    assert!(!dir.join("two/correlation_above.csv").exists());
}

#[test]
fn a_structured_bottom_adds_the_correlation_above_the_bumps() {
    let dir = scratch("structured");
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/huang-fig2-structured.ron");
    let small = ["--set", "disks.count=600", "--set", "run.transient_cycles=0", "--set", "run.cycles=2"];
    let out = run(&dir, &[&[scene, "--out", "s"][..], &small[..]].concat());
    assert!(out.status.success(), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    let s = summary(&dir.join("s/summary.json"));
    assert!(s.as_object().unwrap().contains_key("wavelength_above_d"));
    let text = std::fs::read_to_string(dir.join("s/correlation_above.csv")).expect("correlation_above.csv");
    assert_eq!(text.lines().next(), Some("L_d,C_xx,C_xx_fluct"));
    assert!(text.lines().count() > 100);
}

#[test]
fn same_seed_gives_the_same_bits_and_another_seed_does_not() {
    let dir = scratch("seeds");
    let small = ["--set", "disks.count=300", "--set", "run.transient_cycles=0", "--set", "run.cycles=1"];
    let hash = |out: &str, seed: &str| {
        let mut args = vec!["--out", out, "--set", seed];
        args.extend_from_slice(&small);
        let result = run(&dir, &args);
        assert!(result.status.success(), "{}", String::from_utf8_lossy(&result.stderr));
        summary(&dir.join(out).join("summary.json"))["state_sha256"].as_str().unwrap().to_string()
    };
    let a = hash("a", "seed=5");
    let b = hash("b", "seed=5");
    let c = hash("c", "seed=6");
    assert_eq!(a, b);
    assert_ne!(a, c);
}

#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let dir = scratch("bad");
    std::fs::write(dir.join("bad.ron"), "Scene(\n  name: \"x\",\n  seed: -1,\n)\n").unwrap();
    let out = run(&dir, &["bad.ron", "--out", "result"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("bad.ron:3:"), "{stderr}");
    let out = run(&dir, &["--out", "result", "--set", "disks.count=-5"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("disks.count"));
    let entries: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(entries.len(), 1, "only bad.ron, nothing written: {entries:?}");
    // An existing output directory is not overwritten without --force.
    std::fs::create_dir(dir.join("taken")).unwrap();
    let out = run(&dir, &["--out", "taken", "--set", "run.cycles=0.01", "--set", "disks.count=10"]);
    assert_eq!(out.status.code(), Some(2));
}

/// The step scheme writes the same files as the event scheme, with `scheme: "step"` and its
/// step counts; a step scheme without `--dt` (or `--dt` without it) is bad input.
#[test]
fn step_scheme_writes_the_same_files_and_needs_a_time_step() {
    let dir = scratch("step");
    let small = ["--set", "disks.count=300", "--set", "run.transient_cycles=0", "--set", "run.cycles=2"];
    let with = |extra: &[&str]| {
        let mut args = extra.to_vec();
        args.extend_from_slice(&small);
        run(&dir, &args)
    };
    let out = with(&["--out", "step", "--scheme", "step", "--dt", "1e-5"]);
    assert!(out.status.success(), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    let s = summary(&dir.join("step/summary.json"));
    assert_eq!(s["scheme"], "step");
    assert_eq!(s["step"]["steps"].as_u64(), Some(10_000));
    assert_eq!(s["step"]["dt_s"].as_f64(), Some(1e-5));
    assert!(s["events"].is_null() && s["collapse"].is_null());
    assert_eq!(s["frames"].as_u64(), Some(50));
    for key in ["wavelength_d", "wavelength_fft_d"] {
        assert!(s.get(key).is_some(), "{key} missing");
    }
    for file in ["fields.csv", "correlation.csv"] {
        let text = std::fs::read_to_string(dir.join("step").join(file)).expect("statistics written");
        assert!(text.lines().count() > 10, "{file} is nearly empty");
    }
    for (args, message) in [
        (&["--out", "no-dt", "--scheme", "step"][..], "--dt"),
        (&["--out", "dt-only", "--dt", "1e-5"][..], "--scheme step"),
        (&["--out", "bad-dt", "--scheme", "step", "--dt", "0"][..], "positive"),
    ] {
        let out = with(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(String::from_utf8_lossy(&out.stderr).contains(message), "{args:?}");
        assert!(!dir.join(args[1]).exists(), "{args:?} wrote its directory");
    }
}

/// `validate` runs the event scheme and the step scheme at each `--dt` from the same start
/// and tabulates them: the event row compares with itself (0), and each step row has its dt.
#[test]
fn validate_tabulates_both_schemes() {
    let dir = scratch("validate");
    let args = ["validate", "--dt", "2e-5,1e-5", "--seeds", "7", "--out", "v", "--set", "disks.count=300"];
    let out = vibrobed(&dir, &[&args[..], &["--set", "run.transient_cycles=0", "--set", "run.cycles=2"]].concat());
    assert!(out.status.success(), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    let csv = std::fs::read_to_string(dir.join("v/validate.csv")).expect("validate.csv written");
    let rows: Vec<Vec<&str>> = csv.lines().map(|line| line.split(',').collect()).collect();
    assert_eq!(rows.len(), 5, "{csv}");
    assert_eq!(rows[0][..4], ["scheme", "seed", "dt_s", "wall_time_s"]);
    assert_eq!((rows[1][0], rows[1][1], rows[1][6]), ("event", "1", "0.000000e0"));
    assert_eq!((rows[2][0], rows[2][1]), ("event", "7"));
    assert_eq!((rows[3][0], rows[3][2], rows[4][2]), ("step", "2e-5", "1e-5"));
    for row in &rows[2..] {
        let density: f64 = row[6].parse().expect("a density distance");
        assert!(density > 0.0 && density < 1.0, "{row:?}");
    }
    for run in ["event", "event-seed-7", "step-2e-5", "step-1e-5"] {
        assert!(dir.join("v").join(run).join("summary.json").exists(), "{run}");
    }
}
