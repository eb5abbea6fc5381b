//! A full disk, on a real small file system (a tmpfs mounted for the test; skipped with a message
//! where mounting is not allowed): a run whose results cannot fit is refused before it simulates
//! and leaves nothing; a disk that fills up during a run stops it at its next checkpoint with
//! exit code 1, keeping the previous checkpoint, and `vibrobed resume` then finishes it with
//! results identical to those of a run that never stopped.

use crate::common;

use common::cli::{BIN, Scratch, entries, scratch, vibrobed};
use std::fs;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// A tmpfs of `size` mounted at a fresh directory, unmounted when dropped (and the directory
/// then removed as any scratch directory).
struct Tmpfs(Scratch);

impl Tmpfs {
    fn mount(name: &str, size: &str) -> Option<Tmpfs> {
        let dir = scratch("full-disk", name);
        let ok = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
            .arg(dir.as_os_str())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success());
        if !ok {
            eprintln!("skipped: cannot mount a tmpfs here (run the tests as root to include this one)");
            return None;
        }
        Some(Tmpfs(dir))
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(self.0.as_os_str()).status();
    }
}

/// A small scene with a checkpoint every cycle.
const SCENE: [&str; 12] = [
    "--set",
    "disks.count=600",
    "--set",
    "container.width_d=60",
    "--set",
    "run.transient_cycles=1",
    "--set",
    "run.cycles=8",
    "--checkpoint-every",
    "1",
    "--set",
    "container.height_d=60",
];

#[test]
fn results_that_cannot_fit_are_refused_before_the_run() {
    let Some(disk) = Tmpfs::mount("small", "256k") else { return };
    let out = vibrobed(&disk.0, &[&["run", "--out", "r"][..], &SCENE[..]].concat());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("nothing was simulated") || err.contains("No space left"), "{err}");
    assert!(entries(&disk.0).is_empty(), "nothing left behind: {:?}", entries(&disk.0));
}

#[test]
fn a_disk_that_fills_up_stops_the_run_at_a_checkpoint_and_resume_finishes_it() {
    fills_up_and_resumes("fills", "48m", &[], "writing the checkpoint");
}

/// With a trajectory the writer thread meets the full disk first: the run pauses, fails with
/// exit 1 naming the trajectory and keeps its previous checkpoint; resumed, its trajectory is
/// cut back to that checkpoint and ends byte for byte as the uninterrupted run's.
#[test]
fn a_disk_that_fills_up_under_a_trajectory_stops_the_run_and_resume_finishes_it() {
    let trajectory = ["--set", "output.trajectory_every=1"];
    fills_up_and_resumes("fills-trajectory", "96m", &trajectory, "writing the trajectory");
}

/// Runs SCENE (with `more`) on a tmpfs of `size`, fills the disk after its second checkpoint,
/// expects exit 1 with `error` in the message and the previous checkpoint kept, then resumes and
/// compares every file with a run that never stopped.
fn fills_up_and_resumes(name: &str, size: &str, more: &[&str], error: &str) {
    let Some(disk) = Tmpfs::mount(name, size) else { return };
    let args = [&["run", "--out", "r"][..], &SCENE[..], more].concat();
    let reference = scratch("full-disk", name);
    let done = vibrobed(&reference, &args);
    assert_eq!(done.status.code(), Some(0), "{}", String::from_utf8_lossy(&done.stderr));

    let mut run = Command::new(BIN)
        .args(&args)
        .current_dir(&disk.0)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for the first checkpoint after the one of t = 0, then freeze the run and fill the disk.
    let checkpoint = disk.0.join(".r.partial/checkpoint.bin");
    let deadline = Instant::now() + Duration::from_secs(120);
    let first = loop {
        assert!(Instant::now() < deadline && run.try_wait().unwrap().is_none(), "no checkpoint");
        if let Ok(bytes) = fs::read(&checkpoint) {
            break bytes;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    loop {
        assert!(Instant::now() < deadline && run.try_wait().unwrap().is_none(), "no second checkpoint");
        if fs::read(&checkpoint).is_ok_and(|bytes| bytes != first) {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let pid = run.id().to_string();
    assert!(Command::new("kill").args(["-STOP", &pid]).status().unwrap().success());
    let saved = fs::read(&checkpoint).unwrap();
    let filler = disk.0.join("filler");
    let _ = Command::new("dd").args(["if=/dev/zero", "bs=64k"]).arg(format!("of={}", filler.display())).output();
    assert!(Command::new("kill").args(["-CONT", &pid]).status().unwrap().success());
    let out = run.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains(error) && err.contains("vibrobed resume"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(fs::read(&checkpoint).unwrap(), saved, "the previous checkpoint is kept, whole");

    fs::remove_file(&filler).unwrap();
    let resumed = vibrobed(&disk.0, &["resume", "r"]);
    assert_eq!(resumed.status.code(), Some(0), "{}", String::from_utf8_lossy(&resumed.stderr));
    let files = ["fields.csv", "correlation.csv", "shocks.csv", "mach_profile.csv", "onset.csv", "snapshot.csv"];
    for file in files.iter().chain(if more.is_empty() { &[][..] } else { &["trajectory.xyz"][..] }) {
        assert!(
            fs::read(reference.join("r").join(file)).unwrap() == fs::read(disk.0.join("r").join(file)).unwrap(),
            "{file} differs"
        );
    }
    let hash = |dir: &Path| {
        let summary: serde_json::Value =
            serde_json::from_str(&fs::read_to_string(dir.join("r/summary.json")).unwrap()).unwrap();
        summary["state_sha256"].as_str().unwrap().to_string()
    };
    assert_eq!(hash(&reference), hash(&disk.0));
    let _ = fs::remove_dir_all(&reference);
}
