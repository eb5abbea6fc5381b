//! The `run` command end to end: the paper's scene runs two cycles to completion and writes a
//! summary with the documented keys; the same seed gives the same final state bit for bit; bad
//! input exits with code 2 and writes nothing.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_vibrobed");

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vibrobed-cli-run-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn run(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN).arg("run").args(args).current_dir(dir).output().expect("vibrobed runs")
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
    let _ = std::fs::remove_dir_all(&dir);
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
    let _ = std::fs::remove_dir_all(&dir);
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
    let _ = std::fs::remove_dir_all(&dir);
}
