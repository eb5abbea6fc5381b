//! Trajectories and VTK fields read back by the tools physicists use: ASE, OVITO and MDAnalysis
//! (tests/readers/check_trajectory.py) and ParaView's pvbatch (tests/readers/check_fields.py),
//! installed by tests/readers/setup.sh. Without them these tests are skipped with a message,
//! unless VIBROBED_REQUIRE_READERS is set (CI), when their absence fails. Also the output
//! section's bad input.

use crate::common;

use common::cli::{scratch, vibrobed};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The readers' interpreters, from the environment tests/readers/setup.sh prints.
struct Readers {
    python: PathBuf,
    pvbatch: PathBuf,
}

/// The readers, or None (skipped, said on stderr) when they are not installed.
fn readers() -> Option<Readers> {
    let python = std::env::var_os("VIBROBED_READERS_PYTHON").map(PathBuf::from);
    let pvbatch = std::env::var_os("VIBROBED_PVBATCH").map(PathBuf::from);
    match (python, pvbatch) {
        (Some(python), Some(pvbatch)) if python.is_file() && pvbatch.is_file() => Some(Readers { python, pvbatch }),
        _ if std::env::var_os("VIBROBED_REQUIRE_READERS").is_some() => {
            panic!("VIBROBED_REQUIRE_READERS is set but the readers are not: eval \"$(bash tests/readers/setup.sh)\"")
        }
        _ => {
            eprintln!(
                "skipped: the file-format readers are not installed; `eval \"$(bash tests/readers/setup.sh)\"` \
                 installs ASE, OVITO, MDAnalysis and ParaView and sets VIBROBED_READERS_PYTHON, VIBROBED_PVBATCH"
            );
            None
        }
    }
}

fn script(name: &str) -> String {
    format!("{}/tests/readers/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// Runs `program script run` and asserts that it passed, showing its output either way.
fn passes(program: &Path, script_name: &str, run: &Path) {
    let out = Command::new(program).arg(script(script_name)).arg(run).output().expect("the reader starts");
    let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    eprintln!("{text}");
    assert!(out.status.success(), "{script_name} failed on {}:\n{text}", run.display());
}

/// A short run of the paper's scene, 300 disks in 40 d, 1 + 4 cycles, with `more` settings.
fn short_run(dir: &Path, out: &str, more: &[&str]) -> PathBuf {
    let mut args = vec![
        "run",
        "--set",
        "disks.count=300",
        "--set",
        "container.width_d=40",
        "--set",
        "run.transient_cycles=1",
        "--set",
        "run.cycles=4",
        "--out",
        out,
    ];
    args.extend(more);
    let done = vibrobed(dir, &args);
    assert_eq!(done.status.code(), Some(0), "{}", String::from_utf8_lossy(&done.stderr));
    dir.join(out)
}

#[test]
fn every_frame_with_walls_reads_back_in_ase_ovito_mdanalysis_and_paraview() {
    let Some(readers) = readers() else { return };
    let dir = scratch("trajectory", "walls");
    let run = short_run(&dir, "walls", &["--set", "output.trajectory_every=1", "--set", "output.lammps_dump=true"]);
    passes(&readers.python, "check_trajectory.py", &run);
    passes(&readers.pvbatch, "check_fields.py", &run);
}

#[test]
fn chosen_phases_with_periodic_sides_read_back() {
    let Some(readers) = readers() else { return };
    let dir = scratch("trajectory", "periodic");
    // Phase 23 (1.84 π) holds snapshot.csv's frame; 4 cycles hold 2 sampling periods.
    let run = short_run(
        &dir,
        "periodic",
        &["--set", "container.sides=Periodic", "--set", "output.trajectory_phases=[23, 0]"],
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["trajectory"]["frames"], 4, "two phases in each of two sampling periods: {summary}");
    passes(&readers.python, "check_trajectory.py", &run);
}

#[test]
fn a_trajectory_window_holds_only_its_frames() {
    let dir = scratch("trajectory", "window");
    // Frames every 2 ms from t = 0.05 s (1 cycle); cycles 2 to 3 are t in [0.1, 0.15] s: 26 frames.
    let run = short_run(
        &dir,
        "window",
        &["--set", "output.trajectory_from_cycle=2", "--set", "output.trajectory_to_cycle=3"],
    );
    let text = std::fs::read_to_string(run.join("trajectory.xyz")).unwrap();
    let times: Vec<f64> = text
        .lines()
        .filter_map(|l| l.split(" Time=").nth(1))
        .map(|t| t.split(' ').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(times.len(), 26, "{times:?}");
    assert!(times.iter().all(|&t| (0.1 - 1e-12..=0.15 + 1e-12).contains(&t)), "{times:?}");
    assert!(!run.join("trajectory.lammpstrj").exists(), "no dump unless asked for");
}

#[test]
fn bad_trajectory_settings_and_an_oversized_trajectory_are_bad_input() {
    let dir = scratch("trajectory", "bad");
    for (set, field) in [
        ("output.trajectory_every=0", "output.trajectory_every"),
        ("output.trajectory_phases=[50]", "output.trajectory_phases[0]"),
        ("output.lammps_dump=true", "output.lammps_dump"),
    ] {
        let out = vibrobed(&dir, &["run", "--set", set, "--out", "x"]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{set}: {stderr}");
        assert!(stderr.contains(field), "{set}: {stderr}");
    }
    // Every frame of the paper's 200 cycles: 5 000 frames of 2 500 disks, over the default 1 GB.
    let out = vibrobed(&dir, &["run", "--set", "output.trajectory_every=1", "--out", "x"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("trajectory.xyz") && stderr.contains("--max-output"), "{stderr}");
    assert!(!dir.join("x").exists() && std::fs::read_dir(&dir).unwrap().next().is_none(), "nothing written");
}
