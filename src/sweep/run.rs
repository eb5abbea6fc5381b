//! Running a sweep's points: the sweep directory (`sweep.ron`, `points.csv`, `points/NNNN/`,
//! `logs/NNNN.log` and `.status`), each point a child `vibrobed run` (or `resume`, when an
//! interrupted run left its checkpoint), several at once; finished points are skipped.

use super::model::{Point, columns};
use crate::checkpoint::FILE_NAME as CHECKPOINT;
use crate::output::tables::csv_cell;
use std::fs::{self, File};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Where a sweep's files are.
#[derive(Debug, Clone)]
pub struct Layout {
    /// The sweep directory.
    pub dir: PathBuf,
    /// Digits of the point numbers in names (at least 4).
    width: usize,
}

impl Layout {
    /// The layout of a sweep of `points` points in `dir`.
    pub fn new(dir: &Path, points: usize) -> Layout {
        Layout { dir: dir.to_path_buf(), width: points.saturating_sub(1).to_string().len().max(4) }
    }

    /// The point's name, its number zero-padded.
    pub fn name(&self, point: usize) -> String {
        format!("{point:0width$}", width = self.width)
    }

    /// The point's run directory, relative to the sweep directory.
    pub fn relative(&self, point: usize) -> String {
        format!("points/{}", self.name(point))
    }

    /// The point's run directory.
    pub fn run_dir(&self, point: usize) -> PathBuf {
        self.dir.join(self.relative(point))
    }

    /// The point's log (stdout and stderr of its run) and its status file.
    fn log(&self, point: usize, extension: &str) -> PathBuf {
        self.dir.join("logs").join(format!("{}.{extension}", self.name(point)))
    }
}

/// Writes `text` to `path` by way of a temporary file beside it (named for this process, so
/// that array tasks writing the same file do not meet); a file that already says `text` is
/// left alone.
pub fn write_atomically(path: &Path, text: &str) -> std::io::Result<()> {
    if fs::read_to_string(path).is_ok_and(|old| old == text) {
        return Ok(());
    }
    let name = path.file_name().map_or_else(Default::default, |n| n.to_string_lossy().into_owned());
    let temporary = path.with_file_name(format!(".{name}.partial-{}", std::process::id()));
    fs::write(&temporary, text)?;
    fs::rename(&temporary, path)
}

/// Makes or reopens the sweep directory: a new or empty directory gets `sweep.ron` (the sweep
/// file's text), `points.csv` and `logs/`; one that holds the same `sweep.ron` is resumed;
/// anything else is refused (nothing in it is touched).
pub fn prepare(layout: &Layout, text: &str, points: &[Point]) -> Result<(), String> {
    let dir = &layout.dir;
    let saved = dir.join("sweep.ron");
    match fs::read_to_string(&saved) {
        Ok(old) if old == text => {}
        Ok(_) => {
            return Err(format!(
                "{}: holds another sweep ({} differs from this sweep file): give another --out",
                dir.display(),
                saved.display()
            ));
        }
        Err(_) if dir.exists() && fs::read_dir(dir).map_or(true, |mut e| e.next().is_some()) => {
            return Err(format!(
                "{}: exists and is not a sweep directory (no sweep.ron): give another --out",
                dir.display()
            ));
        }
        Err(_) => {}
    }
    let io = |what: &str, e: std::io::Error| format!("{}: {what}: {e}", dir.display());
    fs::create_dir_all(dir.join("logs")).map_err(|e| io("cannot create logs/", e))?;
    fs::create_dir_all(dir.join("points")).map_err(|e| io("cannot create points/", e))?;
    write_atomically(&saved, text).map_err(|e| io("cannot write sweep.ron", e))?;
    write_atomically(&dir.join("points.csv"), &points_csv(layout, points)).map_err(|e| io("cannot write points.csv", e))
}

/// The text of points.csv: `point,dir,scene,<axis columns>,overrides`; only the last cell
/// may hold commas (and is then quoted, CSV style).
fn points_csv(layout: &Layout, points: &[Point]) -> String {
    let columns = columns(points);
    let mut out = format!("point,dir,scene,{},overrides\n", columns.join(","));
    for p in points {
        let value = |c: &String| p.coordinates.iter().find(|(k, _)| k == c).map_or("", |(_, v)| v.as_str()).to_string();
        let values: Vec<String> = columns.iter().map(value).collect();
        out += &format!(
            "{},{},{},{},{}\n",
            p.index,
            layout.relative(p.index),
            p.scene_label,
            values.join(","),
            csv_cell(&p.overrides.join(" "))
        );
    }
    out
}

/// How a point's run ended.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Outcome {
    /// Completed (now or before).
    Completed,
    /// Ended early with its files written: the reason.
    Stopped(String),
    /// No results: the exit code (None: a signal) and the last line of its log.
    Failed(Option<i32>, String),
}

impl Outcome {
    /// The line of the status file.
    pub fn status_line(&self) -> String {
        match self {
            Outcome::Completed => "completed".into(),
            Outcome::Stopped(reason) => format!("stopped early: {reason}"),
            Outcome::Failed(Some(code), message) => format!("failed (exit {code}): {message}"),
            Outcome::Failed(None, message) => format!("failed (killed by a signal): {message}"),
        }
    }
}

/// What a point's directory holds: a finished run (its `stopped` reason; one that stopped early
/// keeps its checkpoint for a resume with another scene, which the sweep does not make), an
/// interrupted run to resume (its checkpoint), or nothing usable.
enum Found {
    Finished(String),
    Interrupted,
    Nothing,
}

fn found(run_dir: &Path) -> Found {
    let summary = fs::read_to_string(run_dir.join("summary.json")).ok();
    let stopped = summary
        .and_then(|text| serde_json::from_str::<serde_json::Value>(&text).ok())
        .and_then(|json| json.get("stopped").and_then(|s| s.as_str()).map(str::to_string));
    match stopped {
        Some(stopped) if stopped != "interrupted" => Found::Finished(stopped),
        _ if run_dir.join(CHECKPOINT).is_file() => Found::Interrupted,
        _ => Found::Nothing,
    }
}

/// The outcome of a finished run whose summary says `stopped`.
fn finished(stopped: String) -> Outcome {
    if stopped == "completed" { Outcome::Completed } else { Outcome::Stopped(stopped) }
}

/// Runs point `point` with the program `exe` unless its run finished before (resuming an
/// interrupted one), and writes its status file: the outcome and whether it ran now. Once
/// `stop` is set the run is sent SIGINT: it checkpoints, and the next sweep resumes it.
pub fn run_point(
    exe: &Path,
    layout: &Layout,
    point: &Point,
    limits: &[String],
    stop: &AtomicBool,
) -> Result<(Outcome, bool), String> {
    let run_dir = layout.run_dir(point.index);
    let mut command = Command::new(exe);
    match found(&run_dir) {
        Found::Finished(stopped) => return Ok((finished(stopped), false)),
        Found::Interrupted => {
            command.arg("resume").arg(&run_dir);
        }
        Found::Nothing => {
            command.arg("run");
            if let Some(scene) = &point.scene {
                command.arg(scene);
            }
            for o in &point.overrides {
                command.arg("--set").arg(o);
            }
            command.arg("--out").arg(&run_dir);
            if run_dir.exists() {
                // A run directory without results, from a run that failed: ours to replace.
                command.arg("--force");
            }
        }
    }
    command.args(limits);
    let log_path = layout.log(point.index, "log");
    let log = File::create(&log_path).map_err(|e| format!("{}: {e}", log_path.display()))?;
    let err = log.try_clone().map_err(|e| format!("{}: {e}", log_path.display()))?;
    let mut child = command
        .stdin(Stdio::null())
        .stdout(log)
        .stderr(err)
        .spawn()
        .map_err(|e| format!("cannot start {}: {e}", exe.display()))?;
    let mut forwarded = false;
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status,
            Ok(None) => {}
            Err(e) => return Err(format!("waiting for point {}: {e}", point.index)),
        }
        if stop.load(Ordering::Relaxed) && !forwarded {
            let pid = rustix::process::Pid::from_child(&child);
            // A run that has just ended cannot be signalled: try_wait reports it next.
            let _ = rustix::process::kill_process(pid, rustix::process::Signal::INT);
            forwarded = true;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    };
    let outcome = match (status.code(), found(&run_dir)) {
        (Some(0 | 3), Found::Finished(stopped)) => finished(stopped),
        (Some(3), Found::Interrupted) => {
            Outcome::Stopped("interrupted (its checkpoint is kept: the same sweep command resumes it)".into())
        }
        (code, _) => {
            let text = fs::read_to_string(&log_path).unwrap_or_default();
            Outcome::Failed(code, text.lines().rev().find(|l| !l.trim().is_empty()).unwrap_or("").to_string())
        }
    };
    let status_path = layout.log(point.index, "status");
    write_atomically(&status_path, &(outcome.status_line() + "\n"))
        .map_err(|e| format!("{}: {e}", status_path.display()))?;
    Ok((outcome, true))
}

/// Runs every point with `workers` at a time; `done(point, outcome, ran, seconds)` after each
/// (in the order they end). Stops starting points once `stop` is set. The outcomes, by point
/// (None for a point never started).
pub fn run_all(
    exe: &Path,
    layout: &Layout,
    points: &[Point],
    workers: usize,
    limits: &[String],
    stop: &AtomicBool,
    done: &(dyn Fn(&Point, &Outcome, bool, f64) + Sync),
) -> Result<Vec<Option<Outcome>>, String> {
    let next = AtomicUsize::new(0);
    let outcomes = Mutex::new(vec![None; points.len()]);
    let failure = Mutex::new(None);
    std::thread::scope(|scope| {
        for _ in 0..workers.max(1) {
            scope.spawn(|| {
                while !stop.load(Ordering::Relaxed) {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    let Some(point) = points.get(k) else { break };
                    let started = std::time::Instant::now();
                    match run_point(exe, layout, point, limits, stop) {
                        Ok((outcome, ran)) => {
                            done(point, &outcome, ran, started.elapsed().as_secs_f64());
                            outcomes.lock().expect("no worker panics")[k] = Some(outcome);
                        }
                        Err(message) => {
                            *failure.lock().expect("no worker panics") = Some(message);
                            stop.store(true, Ordering::Relaxed);
                        }
                    }
                }
            });
        }
    });
    match failure.into_inner().expect("no worker panics") {
        Some(message) => Err(message),
        None => Ok(outcomes.into_inner().expect("no worker panics")),
    }
}
