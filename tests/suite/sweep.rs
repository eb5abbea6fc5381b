//! `vibrobed sweep` end to end on tiny scenes: every point runs into its own directory with two
//! workers, a second call skips what finished, a point that stops early is reported (exit 3)
//! and collected; a bad override or a sweep directory of another sweep is bad input (exit 2,
//! nothing run); `--slurm` writes the job scripts and `--point K` runs one point. The real Slurm
//! cluster test is `tests/slurm/test.sh` (run by .ci/run).

use crate::common;

use common::cli::vibrobed;
use std::path::Path;
use std::process::Output;

fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// A sweep of 60 disks in a 20 d × 15 d box over 1.5 cycles: frequency × seed, and a variant
/// grid whose second variant (`extra`) is given `extra` as its overrides.
fn sweep(extra: &str) -> String {
    format!(
        r#"Sweep(
    name: "tiny",
    grids: [
        Grid(
            set: ["disks.count=60", "container.width_d=20", "container.height_d=15", "run.transient_cycles=0.5", "run.cycles=1"],
            axes: [Values(path: "drive.frequency_hz", values: [20, 25.5]), Values(path: "seed", values: [1, 2])],
        ),
        Grid(
            set: ["disks.count=60", "container.width_d=20", "container.height_d=15", "run.cycles=1"],
            axes: [Variants([("base", []), ("extra", [{extra}])])],
        ),
    ],
)
"#
    )
}

fn write_sweep(dir: &Path, extra: &str) {
    std::fs::write(dir.join("tiny.ron"), sweep(extra)).unwrap();
}

#[test]
fn a_sweep_runs_every_point_resumes_and_reports_the_unfinished() {
    let dir = common::cli::scratch("sweep", "local");
    write_sweep(&dir, r#""run.max_events=100""#);
    let first = vibrobed(&dir, &["sweep", "tiny.ron", "--out", "s", "--workers", "2"]);
    assert_eq!(first.status.code(), Some(3), "{}", stderr(&first));
    let text = stdout(&first);
    assert_eq!(text.matches("): completed (").count(), 5, "{text}");
    assert!(stderr(&first).contains("point 5 (variant=extra): stopped early: event budget"), "{}", stderr(&first));
    let points = std::fs::read_to_string(dir.join("s/points.csv")).unwrap();
    assert_eq!(points.lines().next(), Some("point,dir,scene,drive.frequency_hz,seed,variant,overrides"));
    assert!(points.contains("\n2,points/0002,built-in,25.5,1,,"), "{points}");
    for k in 0..6 {
        assert!(dir.join(format!("s/points/000{k}/summary.json")).is_file(), "point {k}");
    }
    // The stopped point keeps its checkpoint (for `vibrobed resume --set`), yet it is done.
    assert!(dir.join("s/points/0005/checkpoint.bin").is_file());
    // Nothing runs again.
    let again = vibrobed(&dir, &["sweep", "tiny.ron", "--out", "s"]);
    assert_eq!(again.status.code(), Some(3));
    assert_eq!(stdout(&again).matches("(done before)").count(), 6, "{}", stdout(&again));
    let collected = vibrobed(&dir, &["collect", "s"]);
    assert_eq!(collected.status.code(), Some(3), "{}", stderr(&collected));
    let table = std::fs::read_to_string(dir.join("s/collected.csv")).unwrap();
    assert_eq!(table.lines().count(), 7, "{table}");
    assert_eq!(table.lines().filter(|l| l.contains(",completed,")).count(), 5, "{table}");
    assert!(table.lines().nth(6).unwrap().starts_with("5,,,extra,stopped,"), "{table}");
    // Another sweep into the same directory is refused, and nothing is touched.
    write_sweep(&dir, r#""seed=9""#);
    let other = vibrobed(&dir, &["sweep", "tiny.ron", "--out", "s"]);
    assert_eq!(other.status.code(), Some(2), "{}", stderr(&other));
    assert!(stderr(&other).contains("holds another sweep"), "{}", stderr(&other));
}

#[test]
fn bad_sweeps_are_refused_before_anything_runs() {
    let dir = common::cli::scratch("sweep", "bad");
    write_sweep(&dir, r#""drive.gamma=-1""#);
    let out = vibrobed(&dir, &["sweep", "tiny.ron", "--out", "s"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("point 5 (variant=extra)") && stderr(&out).contains("drive.gamma"),
        "{}",
        stderr(&out)
    );
    assert!(!dir.join("s").exists());
    std::fs::write(dir.join("broken.ron"), "Sweep(name: \"x\", grids: [Grid(axes: [Values(path: 3)])])").unwrap();
    let out = vibrobed(&dir, &["sweep", "broken.ron"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("broken.ron:1:"), "{}", stderr(&out));
    std::fs::create_dir(dir.join("taken")).unwrap();
    std::fs::write(dir.join("taken/notes.txt"), "mine").unwrap();
    write_sweep(&dir, r#""seed=3""#);
    let out = vibrobed(&dir, &["sweep", "tiny.ron", "--out", "taken"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("not a sweep directory"), "{}", stderr(&out));
    assert_eq!(common::cli::entries(&dir.join("taken")), ["notes.txt"]);
}

#[test]
fn slurm_scripts_name_every_point_and_a_point_runs_alone() {
    let dir = common::cli::scratch("sweep", "slurm");
    write_sweep(&dir, r#""seed=3""#);
    let out = vibrobed(&dir, &["sweep", "tiny.ron", "--out", "s", "--slurm"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let array = std::fs::read_to_string(dir.join("s/slurm/array.sbatch")).unwrap();
    assert!(array.contains("#SBATCH --array=0-5\n") && array.contains("--point \"$SLURM_ARRAY_TASK_ID\""), "{array}");
    let gather = std::fs::read_to_string(dir.join("s/slurm/gather.sbatch")).unwrap();
    assert!(gather.contains(" collect "), "{gather}");
    let submit = std::fs::read_to_string(dir.join("s/slurm/submit.sh")).unwrap();
    assert!(submit.contains("--dependency=afterany:"), "{submit}");
    assert!(!dir.join("s/points/0000").exists(), "--slurm runs nothing");
    let one = vibrobed(&dir, &["sweep", "tiny.ron", "--out", "s", "--point", "3"]);
    assert!(one.status.success(), "{}", stderr(&one));
    assert_eq!(std::fs::read_to_string(dir.join("s/logs/0003.status")).unwrap(), "completed\n");
    assert!(dir.join("s/points/0003/summary.json").is_file() && !dir.join("s/points/0002").exists());
    let beyond = vibrobed(&dir, &["sweep", "tiny.ron", "--out", "s", "--point", "6"]);
    assert_eq!(beyond.status.code(), Some(2));
}

#[test]
fn an_interrupted_sweep_interrupts_its_runs_and_resumes_them() {
    let dir = common::cli::scratch("sweep", "interrupt");
    let sweep = r#"Sweep(name: "long", grids: [Grid(set: ["run.transient_cycles=0", "run.cycles=4"], axes: [Values(path: "seed", values: [1])])])"#;
    std::fs::write(dir.join("long.ron"), sweep).unwrap();
    let child = std::process::Command::new(common::cli::BIN)
        .args(["sweep", "long.ron", "--out", "s"])
        .current_dir(&dir)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // SIGINT to the sweep alone (not its process group): it must pass it on to the run.
    std::thread::sleep(std::time::Duration::from_millis(700));
    let killed = std::process::Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(killed.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    let status = std::fs::read_to_string(dir.join("s/logs/0000.status")).unwrap();
    assert!(status.starts_with("stopped early: interrupted"), "{status}");
    assert!(dir.join("s/points/0000/checkpoint.bin").is_file());
    let resumed = vibrobed(&dir, &["sweep", "long.ron", "--out", "s"]);
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    assert_eq!(std::fs::read_to_string(dir.join("s/logs/0000.status")).unwrap(), "completed\n");
    assert!(std::fs::read_to_string(dir.join("s/logs/0000.log")).unwrap().contains("completed after"));
}
