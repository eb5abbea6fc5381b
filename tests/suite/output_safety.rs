//! Output safety and honest exit codes, end to end: every case a hostile tester found runs in a
//! scratch directory holding canary files that must survive byte for byte. Refusals are bad
//! input (exit code 2) and come before any simulation; an early stop is exit code 3; a closed
//! stdout is not a crash.

use crate::common;

use common::cli::{BIN, entries, scratch as scratch_in, vibrobed};
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

/// A tiny, quick version of the paper's scene.
const TINY: [&str; 8] = [
    "--set",
    "disks.count=60",
    "--set",
    "run.transient_cycles=0",
    "--set",
    "run.cycles=1",
    "--set",
    "container.width_d=40",
];

/// A scratch directory `work/` with canaries in it and in its parent `root/`, and a nested
/// `work/cdir/`.
struct Canaried {
    root: common::cli::Scratch,
    work: PathBuf,
}

impl Canaried {
    fn new(name: &str) -> Canaried {
        let root = scratch_in("output-safety", name);
        let work = root.join("work");
        fs::create_dir_all(work.join("cdir")).unwrap();
        let canaried = Canaried { root, work };
        for dir in canaried.places() {
            fs::write(dir.join("canary.txt"), format!("canary of {}", dir.display())).unwrap();
        }
        canaried
    }

    /// The directories holding a canary.
    fn places(&self) -> [PathBuf; 3] {
        [self.root.to_path_buf(), self.work.clone(), self.work.join("cdir")]
    }

    /// Asserts that every canary is intact.
    fn canaries_survive(&self) {
        for dir in self.places() {
            let text = fs::read_to_string(dir.join("canary.txt")).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
            assert_eq!(text, format!("canary of {}", dir.display()));
        }
    }

    fn run(&self, args: &[&str]) -> Output {
        vibrobed(&self.work, args)
    }
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Asserts bad input: exit code 2, no panic, a message containing `fragment`.
fn refused(out: &Output, fragment: &str) {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert!(!err.contains("panicked"), "stderr: {err}");
    assert!(err.contains(fragment), "expected `{fragment}` in: {err}");
}

fn run_args<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    [&["run"][..], &TINY[..], extra].concat()
}

#[test]
fn targets_that_are_the_current_directory_or_its_ancestors_are_refused() {
    let s = Canaried::new("ancestors");
    for out in ["..", ".", "./", "cdir/..", "nonexist/..", "../work", "/"] {
        for force in [false, true] {
            let mut args = run_args(&["--out", out]);
            if force {
                args.push("--force");
            }
            refused(&s.run(&args), "refused");
            s.canaries_survive();
        }
    }
    let validate = ["validate", "--dt", "1e-4", "--out", "newdir/..", "--force"];
    refused(&s.run(&[&validate[..], &TINY[..]].concat()), "refused");
    assert_eq!(entries(&s.work), ["canary.txt", "cdir"], "nothing left behind");
    s.canaries_survive();
}

#[test]
fn a_scene_name_is_a_label_never_a_path() {
    let s = Canaried::new("names");
    fs::create_dir_all(s.work.join("out")).unwrap();
    let earlier = s.run(&run_args(&["--set", "name=earlier"]));
    assert!(earlier.status.success(), "{}", stderr(&earlier));
    for name in ["..", ".", "../escape", "/tmp/vibrobed-abs", "foo/..", "x/../../../pdir", "a\\b", "tab\there"] {
        for force in [false, true] {
            let set = format!("name={name}");
            let mut args = run_args(&["--set", &set]);
            if force {
                args.push("--force");
            }
            refused(&s.run(&args), "name");
            let mut validate = vec!["validate", "--dt", "1e-4", "--set", &set];
            validate.extend_from_slice(&TINY);
            if force {
                validate.push("--force");
            }
            refused(&s.run(&validate), "name");
        }
    }
    assert!(!Path::new("/tmp/vibrobed-abs").exists());
    assert!(!s.root.join("escape").exists());
    assert!(s.work.join("out/earlier/summary.json").is_file(), "earlier runs survive");
    assert_eq!(entries(&s.work.join("out")), ["earlier"]);
    s.canaries_survive();
}

#[test]
fn force_replaces_only_a_directory_that_vibrobed_wrote() {
    let s = Canaried::new("force");
    // A directory of the user's own: refused with and without --force.
    fs::create_dir_all(s.work.join("mine")).unwrap();
    fs::write(s.work.join("mine/thesis.tex"), "precious").unwrap();
    refused(&s.run(&run_args(&["--out", "mine"])), "already exists");
    refused(&s.run(&run_args(&["--out", "mine", "--force"])), "vibrobed did not write it");
    assert_eq!(fs::read_to_string(s.work.join("mine/thesis.tex")).unwrap(), "precious");
    // A regular file in the way: refused before the run.
    fs::write(s.work.join("afile"), "data").unwrap();
    refused(&s.run(&run_args(&["--out", "afile", "--force"])), "not a directory");
    assert_eq!(fs::read_to_string(s.work.join("afile")).unwrap(), "data");
    // A vibrobed output is replaced, through `o/.` too, and holds the new run.
    let first = s.run(&run_args(&["--out", "o"]));
    assert!(first.status.success(), "{}", stderr(&first));
    let again = s.run(&run_args(&["--out", "o/.", "--force", "--set", "seed=2"]));
    assert!(again.status.success(), "{}", stderr(&again));
    let summary = fs::read_to_string(s.work.join("o/scene.ron")).unwrap();
    assert!(summary.contains("seed: 2"), "the new run replaced the old one");
    // A file the user added to a vibrobed output makes it theirs: refused.
    fs::write(s.work.join("o/notes.txt"), "my notes").unwrap();
    refused(&s.run(&run_args(&["--out", "o", "--force"])), "notes.txt");
    assert_eq!(fs::read_to_string(s.work.join("o/notes.txt")).unwrap(), "my notes");
    assert_eq!(entries(&s.work).iter().filter(|n| n.starts_with('.')).count(), 0, "no staging left");
    s.canaries_survive();
}

#[test]
fn a_dead_runs_staging_directory_is_removed_by_the_next_run() {
    let s = Canaried::new("staging");
    let staging = s.work.join(".x.partial");
    fs::create_dir_all(&staging).unwrap();
    fs::write(staging.join(".lock"), "").unwrap();
    fs::write(staging.join("fields.csv"), "half").unwrap();
    let out = s.run(&run_args(&["--out", "x"]));
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(!staging.exists());
    assert!(s.work.join("x/summary.json").is_file());
    // A staging directory that vibrobed did not make (no lock file) is left alone.
    fs::create_dir_all(s.work.join(".y.partial")).unwrap();
    refused(&s.run(&run_args(&["--out", "y"])), "not a vibrobed staging directory");
    assert!(s.work.join(".y.partial").is_dir());
    s.canaries_survive();
}

#[test]
fn an_output_that_cannot_be_written_fails_before_the_run() {
    let s = Canaried::new("unwritable");
    fs::write(s.work.join("afile"), "data").unwrap();
    // One more cycle than TINY would take long if simulated: the failure must come first.
    let out = s.run(&[&["run", "--out", "afile/sub"][..], &["--set", "run.cycles=400"][..]].concat());
    assert_ne!(out.status.code(), Some(0));
    assert!(!stderr(&out).contains("panicked"), "{}", stderr(&out));
    assert_eq!(fs::read_to_string(s.work.join("afile")).unwrap(), "data");
}

#[test]
fn a_closed_stdout_is_not_a_crash() {
    let s = Canaried::new("pipe");
    let mut child = Command::new(BIN)
        .args(run_args(&["--out", "p"]))
        .current_dir(&s.work)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert!(!stderr(&out).contains("panicked"), "{}", stderr(&out));
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(s.work.join("p/summary.json").is_file());
}

#[test]
fn an_early_stop_is_exit_code_3_with_the_reason_on_stderr() {
    let s = Canaried::new("early");
    let out = s.run(&run_args(&["--out", "e", "--set", "run.max_events=500"]));
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    assert!(stderr(&out).contains("event budget"), "{}", stderr(&out));
    let summary = fs::read_to_string(s.work.join("e/summary.json")).unwrap();
    assert!(summary.contains("event budget of 500 events used up"));
    refused(&s.run(&run_args(&["--out", "z", "--set", "run.max_events=0"])), "max_events");
}

#[test]
fn step_scheme_time_steps_that_cannot_work_are_refused_and_deep_overlaps_warn() {
    let s = Canaried::new("dt");
    for dt in ["1e-300", "5e-324", "1e-12", "0", "-1e-5", "1e9", "0.06"] {
        let flag = format!("--dt={dt}");
        refused(&s.run(&run_args(&["--out", "d", "--scheme", "step", &flag])), "--dt");
        refused(&s.run(&[&["validate", "--out", "v", &flag][..], &TINY[..]].concat()), "--dt");
    }
    let long = s.run(&run_args(&["--out", "long", "--scheme", "step", "--dt", "2e-3"]));
    assert_eq!(long.status.code(), Some(0), "{}", stderr(&long));
    assert!(stderr(&long).contains("warning: the deepest overlap"), "{}", stderr(&long));
    let summary = fs::read_to_string(s.work.join("long/summary.json")).unwrap();
    assert!(summary.contains("\"warnings\""), "{summary}");
    assert_eq!(entries(&s.work), ["canary.txt", "cdir", "long"]);
}

#[test]
fn validate_refuses_repeated_steps_and_seeds_before_any_work() {
    let s = Canaried::new("repeats");
    for (flag, list) in [("--dt", "1e-4,1e-4"), ("--dt", "1e-4,0.0001"), ("--seeds", "2,2"), ("--seeds", "1")] {
        refused(&s.run(&[&["validate", "--out", "v", flag, list][..], &TINY[..]].concat()), flag);
    }
    assert_eq!(entries(&s.work), ["canary.txt", "cdir"]);
}

#[test]
fn a_one_cycle_run_has_no_onset() {
    let s = Canaried::new("onset");
    let out = s.run(&run_args(&["--out", "one"]));
    assert!(out.status.success(), "{}", stderr(&out));
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(s.work.join("one/summary.json")).unwrap()).unwrap();
    assert!(summary["onset_cycle"].is_null(), "the first period does not count: {}", summary["onset_cycle"]);
}
