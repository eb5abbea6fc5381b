//! Checkpoints and `vibrobed resume`, end to end: a run killed (SIGKILL) or interrupted (SIGINT)
//! mid-run and resumed, also interrupted and resumed again, ends with every output file
//! identical byte for byte to those of the uninterrupted run, summary.json included but for its
//! wall-clock keys. For the paper's scene (shortened), a structured bottom and the step scheme.
//! A run that stopped early resumes from its last checkpoint with the scene changed.

use crate::common;

use common::cli::{BIN, scratch, vibrobed};
use std::fs;
use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};
use vibrobed::checkpoint::FILE_NAME as CHECKPOINT;

/// Keys of summary.json that measure the wall clock, the only ones a resumed run may change.
const WALL_CLOCK_KEYS: [&str; 4] = ["wall_time_s", "events_per_second", "collisions_per_second", "steps_per_second"];

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The paper's scene, shortened to a few seconds of computing with a checkpoint every cycle.
fn paper(cycles: u32) -> Vec<String> {
    paper_with(cycles, &[])
}

/// [`paper`] with more arguments.
fn paper_with(cycles: u32, more: &[&str]) -> Vec<String> {
    let mut args: Vec<String> =
        ["--set", "run.transient_cycles=1", "--set", "disks.count=1500", "--checkpoint-every", "1"]
            .iter()
            .map(|s| s.to_string())
            .collect();
    args.extend(["--set".into(), format!("run.cycles={cycles}")]);
    args.extend(more.iter().map(|s| s.to_string()));
    args
}

fn start(dir: &Path, args: &[String]) -> Child {
    Command::new(BIN)
        .arg("run")
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("vibrobed starts")
}

/// Waits until the checkpoint of the run into `out` has changed `changes` times after the first
/// one was seen (so the run is past `changes` checkpoints of its cadence).
fn wait_for_checkpoints(dir: &Path, out: &str, changes: usize, child: &mut Child) {
    let path = dir.join(format!(".{out}.partial/checkpoint.bin"));
    let deadline = Instant::now() + Duration::from_secs(300);
    let mut last: Option<Vec<u8>> = None;
    let mut seen = 0;
    while seen <= changes {
        assert!(Instant::now() < deadline, "no checkpoint at {}", path.display());
        assert!(child.try_wait().unwrap().is_none(), "the run ended before it could be interrupted");
        if let Ok(bytes) = fs::read(&path)
            && last.as_ref() != Some(&bytes)
        {
            last = Some(bytes);
            seen += 1;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn signal(child: &Child, name: &str) {
    let status = Command::new("kill").args([&format!("-{name}"), &child.id().to_string()]).status().unwrap();
    assert!(status.success());
}

/// summary.json without its wall-clock keys.
fn summary_without_wall_clock(dir: &Path) -> serde_json::Value {
    let mut value: serde_json::Value = serde_json::from_str(&fs::read_to_string(dir.join("summary.json")).unwrap())
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    fn strip(value: &mut serde_json::Value) {
        if let Some(object) = value.as_object_mut() {
            for key in WALL_CLOCK_KEYS {
                object.remove(key);
            }
            object.values_mut().for_each(strip);
        }
    }
    strip(&mut value);
    value
}

/// Asserts that two run directories hold the same files (and folders, e.g. the VTK fields),
/// byte for byte but summary.json's wall-clock keys.
fn same_results(expected: &Path, actual: &Path) {
    let names = |dir: &Path| {
        let mut names: Vec<String> =
            fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        names.sort();
        names
    };
    assert_eq!(names(expected), names(actual));
    for name in names(expected) {
        if name == "summary.json" {
            assert_eq!(summary_without_wall_clock(expected), summary_without_wall_clock(actual));
        } else if expected.join(&name).is_dir() {
            same_results(&expected.join(&name), &actual.join(&name));
        } else {
            let (a, b) = (fs::read(expected.join(&name)).unwrap(), fs::read(actual.join(&name)).unwrap());
            assert!(a == b, "{name} differs between {} and {}", expected.display(), actual.display());
        }
    }
}

fn resume(dir: &Path, out: &str) -> Output {
    vibrobed(dir, &["resume", out])
}

/// Runs `args` uninterrupted into `reference`, and again into `killed` with a SIGKILL after
/// the first periodic checkpoint, resumes it, and compares.
fn killed_and_resumed_matches(name: &str, args: &[String]) -> common::cli::Scratch {
    let dir = scratch("resume", name);
    let mut reference = start(&dir, &[args, &["--out".into(), "reference".into()]].concat());
    let done = reference.wait().unwrap();
    assert_eq!(done.code(), Some(0));
    let mut run = start(&dir, &[args, &["--out".into(), "killed".into()]].concat());
    wait_for_checkpoints(&dir, "killed", 1, &mut run);
    run.kill().unwrap();
    run.wait().unwrap();
    assert!(!dir.join("killed").exists(), "a killed run leaves no output directory, only its staging");
    let out = resume(&dir, "killed");
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    same_results(&dir.join("reference"), &dir.join("killed"));
    assert!(!dir.join(".killed.partial").exists(), "the staging directory is gone");
    dir
}

/// Resumes the run into `out` and stops it by `signal` after its first checkpoint; returns its
/// exit code.
fn resume_and_stop(dir: &Path, out: &str, signal_name: &str) -> Option<i32> {
    let mut again = Command::new(BIN)
        .args(["resume", out])
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The resumed run checkpoints into its staging directory: wait for its first checkpoint.
    wait_for_checkpoints(dir, out, 0, &mut again);
    signal(&again, signal_name);
    let out = again.wait_with_output().unwrap();
    assert!(!stderr(&out).contains("panicked"), "{}", stderr(&out));
    out.status.code()
}

/// With trajectories in both formats (every 2nd frame): a killed run's files are cut back to its
/// checkpoint, an interrupted run's are copied from its output directory, and each ends
/// byte for byte as the uninterrupted run's.
#[test]
fn the_paper_scene_killed_interrupted_and_resumed_ends_as_if_never_stopped() {
    let args = paper_with(6, &["--set", "output.trajectory_every=2", "--set", "output.lammps_dump=true"]);
    let dir = killed_and_resumed_matches("paper", &args);
    // SIGINT: exit 3, a partial summary; resumed, interrupted again, resumed again.
    let mut run = start(&dir, &[&args[..], &["--out".into(), "int".into()]].concat());
    wait_for_checkpoints(&dir, "int", 1, &mut run);
    signal(&run, "INT");
    let out = run.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    assert!(stderr(&out).contains("stopped early: interrupted at t ="), "{}", stderr(&out));
    let partial = summary_without_wall_clock(&dir.join("int"));
    assert_eq!(partial["stopped"], "interrupted", "{partial}");
    assert!(dir.join("int/checkpoint.bin").is_file() && dir.join("int/fields.csv").is_file());
    // Resumed and killed, resumed and terminated: each leg goes on from the latest checkpoint.
    assert_eq!(resume_and_stop(&dir, "int", "KILL"), None, "killed by the signal");
    assert!(dir.join(".int.partial/checkpoint.bin").is_file(), "the killed leg's checkpoint is kept");
    assert_eq!(resume_and_stop(&dir, "int", "TERM"), Some(3));
    assert!(!dir.join(".int.partial").exists(), "the terminated leg installed its results");
    let out = vibrobed(
        &dir,
        &[&["run"][..], &args.iter().map(String::as_str).collect::<Vec<_>>()[..], &["--out", "int"]].concat(),
    );
    assert_eq!(out.status.code(), Some(2), "a new run refuses to discard it: {}", stderr(&out));
    assert!(stderr(&out).contains("vibrobed resume"), "{}", stderr(&out));
    let out = resume(&dir, "int");
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    same_results(&dir.join("reference"), &dir.join("int"));
    assert!(fs::metadata(dir.join("int/trajectory.xyz")).unwrap().len() > 1_000_000, "the trajectory was written");
}

#[test]
fn a_structured_bottom_killed_and_resumed_ends_as_if_never_stopped() {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/huang-fig2-structured.ron");
    let mut args = vec![scene.to_string()];
    args.extend(paper(3));
    killed_and_resumed_matches("structured", &args);
}

#[test]
fn the_step_scheme_killed_and_resumed_ends_as_if_never_stopped() {
    let mut args = paper(2);
    args.extend(["--scheme", "step", "--dt", "2e-5", "--set", "disks.count=500"].map(String::from));
    killed_and_resumed_matches("step", &args);
}

#[test]
fn a_checkpoint_of_another_format_version_or_damaged_is_refused() {
    let dir = scratch("resume", "version");
    let mut run = start(&dir, &[&paper(2)[..], &["--out".into(), "v".into()]].concat());
    wait_for_checkpoints(&dir, "v", 0, &mut run);
    run.kill().unwrap();
    run.wait().unwrap();
    let path = dir.join(".v.partial/checkpoint.bin");
    let mut bytes = fs::read(&path).unwrap();
    bytes[8..12].copy_from_slice(&99u32.to_le_bytes());
    fs::write(&path, &bytes).unwrap();
    let out = resume(&dir, "v");
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("format version 99"), "{}", stderr(&out));
    bytes[8..12].copy_from_slice(&vibrobed::checkpoint::VERSION.to_le_bytes());
    let last = bytes.len() - 1;
    bytes[last] ^= 0xFF;
    fs::write(&path, &bytes).unwrap();
    let out = resume(&dir, "v");
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("damaged"), "{}", stderr(&out));
    // A new run into the same place refuses to discard the checkpoint without --force.
    let out = vibrobed(&dir, &["run", "--out", "v", "--set", "run.cycles=1", "--set", "disks.count=50"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("vibrobed resume"), "{}", stderr(&out));
    let out = resume(&dir, "nothing-here");
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
}

#[test]
fn validate_interrupted_writes_nothing_and_exits_3() {
    let dir = scratch("resume", "validate");
    let mut run = Command::new(BIN)
        .args(["validate", "--dt", "2e-5", "--out", "v", "--set", "run.transient_cycles=0", "--set", "run.cycles=40"])
        .current_dir(&dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let staging = dir.join(".v.partial");
    let deadline = Instant::now() + Duration::from_secs(60);
    while !staging.exists() {
        assert!(Instant::now() < deadline && run.try_wait().unwrap().is_none(), "validate never started");
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(500));
    signal(&run, "INT");
    let out = run.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    assert!(stderr(&out).contains("validate keeps no checkpoints"), "{}", stderr(&out));
    assert_eq!(fs::read_dir(&dir).unwrap().count(), 0, "nothing written");
}

/// `timeout` sends SIGTERM to the run and again to its process group: the run must still stop
/// with its checkpoint and partial results, and resume to the uninterrupted results.
#[test]
fn a_run_stopped_by_timeout_is_interrupted_not_lost() {
    let dir = scratch("resume", "timeout");
    let args = paper(12);
    let mut reference = start(&dir, &[&args[..], &["--out".into(), "reference".into()]].concat());
    assert_eq!(reference.wait().unwrap().code(), Some(0));
    let out = Command::new("timeout")
        .args(["-s", "TERM", "1", BIN, "run"])
        .args(&args)
        .args(["--out", "t"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(124), "timed out: {}", stderr(&out));
    assert!(stderr(&out).contains("stopped early: interrupted"), "{}", stderr(&out));
    assert_eq!(summary_without_wall_clock(&dir.join("t"))["stopped"], "interrupted");
    let out = resume(&dir, "t");
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    same_results(&dir.join("reference"), &dir.join("t"));
    // The two deliveries, apart (they may merge into one under `timeout`): still a checkpoint.
    let mut run = start(&dir, &[&args[..], &["--out".into(), "twice".into()]].concat());
    wait_for_checkpoints(&dir, "twice", 0, &mut run);
    signal(&run, "TERM");
    std::thread::sleep(Duration::from_millis(30));
    signal(&run, "TERM");
    let out = run.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    let out = resume(&dir, "twice");
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    same_results(&dir.join("reference"), &dir.join("twice"));
}

/// The files of `dir` (names and bytes), to show that a refused command touched nothing.
fn contents(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap())
        .filter(|e| e.path().is_file())
        .map(|e| (e.file_name().to_string_lossy().into_owned(), fs::read(e.path()).unwrap()))
        .collect();
    files.sort();
    files
}

/// A run that stops early keeps its last checkpoint beside its partial results; `resume --set`
/// continues it from there with the event budget lifted (ending bit for bit as the run that
/// never had one, summary.json recording the change) or another collapse response (a collapse
/// that stopped a run is then taken over by the Hertz contact time). Other paths are refused,
/// touching nothing.
#[test]
fn a_run_stopped_early_resumes_from_its_last_checkpoint_with_the_scene_changed() {
    let dir = scratch("resume", "changed");
    let small = ["run.transient_cycles=0", "run.cycles=2", "disks.count=200", "container.width_d=40"];
    let mut args: Vec<String> = small.iter().flat_map(|s| ["--set".to_string(), s.to_string()]).collect();
    args.extend(["--checkpoint-every", "1"].map(String::from));
    let mut reference = start(&dir, &[&args[..], &["--out".into(), "reference".into()]].concat());
    assert_eq!(reference.wait().unwrap().code(), Some(0));
    let budget = [&args[..], &["--set".into(), "run.max_events=20000".into(), "--out".into(), "b".into()]].concat();
    let out = Command::new(BIN).arg("run").args(&budget).current_dir(&dir).output().unwrap();
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    assert!(stderr(&out).contains("the last checkpoint (t = 0.0499"), "{}", stderr(&out));
    let stopped = dir.join("b");
    assert!(stopped.join(CHECKPOINT).is_file());
    assert!(summary_without_wall_clock(&stopped)["stopped"].as_str().unwrap().starts_with("event budget"));

    let before = contents(&stopped);
    for bad in ["disks.count=3", "run.cycles=4", "collapse.responses=Stop", "collapse.response"] {
        let out = vibrobed(&dir, &["resume", "b", "--set", bad]);
        assert_eq!(out.status.code(), Some(2), "{bad}: {}", stderr(&out));
        assert!(stderr(&out).contains(bad), "{bad}: {}", stderr(&out));
    }
    let out = vibrobed(&dir, &["resume", "b", "--set", "collapse.response=Soft"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert_eq!(contents(&stopped), before, "a refused resume touches nothing");
    assert!(!dir.join(".b.partial").exists());

    let out = vibrobed(&dir, &["resume", "b", "--set", "run.max_events=null"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(!stopped.join(CHECKPOINT).exists());
    let mut summary = summary_without_wall_clock(&stopped);
    let changes = summary.as_object_mut().unwrap().remove("scene_changes").expect("the change is recorded");
    assert_eq!(changes[0]["sets"], serde_json::json!(["run.max_events=null"]));
    assert!((changes[0]["time_s"].as_f64().unwrap() - 0.05).abs() < 1e-5, "{changes}");
    assert_eq!(summary, summary_without_wall_clock(&dir.join("reference")));
    for name in ["scene.ron", "fields.csv", "correlation.csv", "onset.csv", "shocks.csv", "snapshot.csv"] {
        assert!(fs::read(stopped.join(name)).unwrap() == fs::read(dir.join("reference").join(name)).unwrap(), "{name}");
    }

    // Three disks on a line below the collapse threshold: `Stop` ends the run at the collapse.
    let three = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/collapse-three-disks.ron");
    let three = three.to_str().unwrap();
    let out = vibrobed(&dir, &["run", three, "--set", "restitution=Constant(0.05)", "--out", "c"]);
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    assert!(stderr(&out).contains("inelastic collapse"), "{}", stderr(&out));
    let hertz = "collapse.response=Hertz(young_pa: 6.3e10, poisson: 0.23)";
    let out = vibrobed(&dir, &["resume", "c", "--set", hertz]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let summary = summary_without_wall_clock(&dir.join("c"));
    assert_eq!(summary["stopped"], "completed");
    assert_eq!(summary["collapse"]["response"], "hertz");
    assert!(summary["collapse"]["tc_collisions"].as_u64().unwrap() > 0, "{summary}");
    assert_eq!(summary["scene_changes"][0]["sets"], serde_json::json!([hertz]));
    assert!(fs::read_to_string(dir.join("c/scene.ron")).unwrap().contains("Hertz("));
}
