//! Bad input is exit code 2 with file:line:col and the field: every scene in
//! `tests/scenes/bad/` starts with `// expect: <substring of the message>`, and `vibrobed check`
//! must reject it with that message and write nothing. Also `--set` overrides, good and bad.

use crate::common;

use common::cli::{ron_files, vibrobed};
use std::path::{Path, PathBuf};
use std::process::Output;

fn scenes(kind: &str) -> Vec<PathBuf> {
    ron_files(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes").join(kind))
}

fn work_dir(name: &str) -> common::cli::Scratch {
    common::cli::scratch("bad-input", name)
}

fn check(args: &[&str]) -> Output {
    let dir = work_dir("check");
    let out = vibrobed(&dir, args);
    let _ = std::fs::remove_dir_all(&dir);
    out
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn every_bad_scene_is_rejected_with_its_message() {
    let files = scenes("bad");
    assert!(files.len() >= 12, "only {} bad scenes", files.len());
    let mut failures = Vec::new();
    for file in &files {
        let source = std::fs::read_to_string(file).unwrap();
        let expect = source
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("// expect: "))
            .unwrap_or_else(|| panic!("{}: first line must be `// expect: ...`", file.display()))
            .trim()
            .to_string();
        let name = file.file_name().unwrap().to_string_lossy().into_owned();
        let dir = work_dir(&name);
        let out = vibrobed(&dir, &["check", file.to_str().unwrap()]);
        let stderr = text(&out.stderr);
        let written: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
        let _ = std::fs::remove_dir_all(&dir);
        let problems: Vec<String> = [
            (out.status.code() != Some(2)).then(|| format!("exit code {:?}, not 2", out.status.code())),
            (!stderr.contains(&format!("{}:", file.display()))).then(|| "the file is not named".to_string()),
            (!stderr.contains(&expect)).then(|| format!("`{expect}` not in the message")),
            (!written.is_empty()).then(|| format!("{} entries written", written.len())),
        ]
        .into_iter()
        .flatten()
        .collect();
        if !problems.is_empty() {
            failures.push(format!("{name}: {}\n  stderr: {stderr}", problems.join("; ")));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn good_scenes_and_the_built_in_scene_pass() {
    let files = scenes("good");
    assert!(!files.is_empty());
    for file in &files {
        let out = check(&["check", file.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(0), "{}: {}", file.display(), text(&out.stderr));
    }
    let out = check(&["check"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(stdout.contains("huang-fig1") && stdout.contains("N = 2500"), "{stdout}");
    // The paper's drive, Γ = 4 at 20 Hz: A = Γ g / ω² in diameters of 0.3 mm, as `check` prints it.
    let omega = 2.0 * std::f64::consts::PI * 20.0;
    let amplitude_d = 4.0 * 9.81 / (omega * omega) / 3e-4;
    assert!(stdout.contains(&format!("{amplitude_d:.4} d")), "amplitude {amplitude_d:.4} d: {stdout}");
}

fn small() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/good/small.ron").display().to_string()
}

#[test]
fn overrides_change_the_scene() {
    let file = small();
    let out = check(&[
        "check",
        &file,
        "--set",
        "seed=9",
        "--set",
        "disks.count=70",
        "--set",
        "drive.gamma=2.5",
        "--set",
        "drive.frequency_hz=10",
        "--set",
        "run.transient_cycles=3",
        "--set",
        "run.cycles=8",
        "--set",
        "run.max_events=5",
        "--set",
        "restitution=Constant(0.5)",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    for expected in [
        "(seed 9)",
        "N = 70,",
        "f = 10 Hz, Γ = 2.5",
        "3 transient + 8 sampled cycles, at most 5 events",
        "constant e = 0.5",
    ] {
        assert!(stdout.contains(expected), "`{expected}` not in\n{stdout}");
    }
    let value = |label: &str| {
        let line = stdout.lines().find(|l| l.trim_start().starts_with(label));
        line.unwrap_or_else(|| panic!("no `{label}` in\n{stdout}"))[label.len() + 2..].trim().to_string()
    };
    assert_eq!(value("total time"), "1.1 s");
    assert_eq!(value("transient"), "0.3 s");
    assert_eq!(value("frames"), "200");
    let out = check(&["check", "--set", "restitution.e=0.6", "--set", "disks.placement=Hexagonal(0.5)"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(stdout.contains("0.6 above") && stdout.contains("hexagonal lattice at area fraction 0.5"), "{stdout}");
}

#[test]
fn bad_overrides_are_exit_code_2_with_the_argument() {
    let file = small();
    for (arg, expected) in [
        ("disks.colour=1", "--set disks.colour=1: field `disks.colour`: "),
        ("disks.count=abc", "--set disks.count=abc: field `disks.count`: bad value"),
        ("drive.gamma=-1", "--set drive.gamma=-1: field `drive.gamma`: must be >= 0"),
        ("disks.count=100000", "--set disks.count=100000: field `disks.placement`: Random placement"),
        ("rotation.delta=0.5", "--set rotation.delta=0.5: field `rotation.delta`: "),
        ("restitution=Constant(2)", "--set restitution=Constant(2): field `restitution`: a restitution"),
        ("seed", "--set seed: field `seed`: expected PATH=VALUE"),
    ] {
        let out = check(&["check", &file, "--set", arg]);
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{arg}: {stderr}");
        assert!(stderr.contains(expected), "{arg}: `{expected}` not in {stderr}");
    }
}

#[test]
fn a_missing_file_is_bad_input() {
    let out = check(&["check", "no/such/scene.ron"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("no/such/scene.ron"));
}
