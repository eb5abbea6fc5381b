//! `vibrobed movie` end to end, on a trajectory written by hand (2 frames, 3 disks) beside a
//! minimal scene.ron, as a run directory holds them: the GIF has one frame per frame drawn, an
//! existing movie is kept without --force, and bad input (no trajectory, no frame in the window,
//! a malformed line) exits 2 and writes nothing.

use crate::common;

use common::cli::vibrobed;
use std::path::{Path, PathBuf};
use std::process::Output;

/// A 20 d × 10 d box of 300 µm disks; `bottom` is the scene's bottom.
fn scene(bottom: &str) -> String {
    format!(
        "Scene(\n    name: \"movie\",\n    seed: 1,\n    disks: (count: 3, diameter_m: 3.0e-4, placement: Random),\n    \
         container: (width_d: 20.0, height_d: 10.0, sides: Walls),\n    gravity_m_s2: 9.81,\n    \
         drive: Sine(frequency_hz: 20.0, gamma: 4.0),\n    bottom: {bottom},\n    \
         restitution: Paper(b: 2.2, alpha: 0.75, e: 0.75),\n    rotation: Rough(delta: 0.28, walls: Reverse),\n    \
         run: (transient_cycles: 0.0, cycles: 1.0),\n    sampling: (frames_per_period: 50, period_cycles: 2),\n)\n"
    )
}

/// One frame at `time` with the plate at `plate` m: three disks, one spinning each way.
fn frame(k: u32, time: f64, plate: f64) -> String {
    let mut text = format!(
        "3\nLattice=\"0.006 0 0 0 0.003 0 0 0 0.0003\" Origin=\"0 {plate} 0\" \
         Properties=species:S:1:pos:R:3:radius:R:1:velo:R:3:omega:R:3:id:I:1 Time={time} pbc=\"F F F\" \
         frame={k} phase={k} phase_pi={} plate_height={plate} plate_velocity=0.1 units=\"SI: m s m/s rad/s\"\n",
        f64::from(k) * 0.04
    );
    for (i, (x, y, vy, w)) in
        [(0.001, 0.0003, 0.2, 5.0), (0.003, 0.0009, -0.1, -20.0), (0.005, 0.0002, 0.0, 0.0)].into_iter().enumerate()
    {
        text += &format!("X {x} {} 0 0.00015 0.05 {vy} 0 0 0 {w} {}\n", y + plate, i + 1);
    }
    text
}

/// A run directory with scene.ron (of `bottom`) and, if given, trajectory.xyz.
fn run_dir(name: &str, bottom: &str, trajectory: Option<&str>) -> (common::cli::Scratch, PathBuf) {
    let dir = common::cli::scratch("movie", name);
    let run = dir.join("run");
    std::fs::create_dir(&run).unwrap();
    std::fs::write(run.join("scene.ron"), scene(bottom)).unwrap();
    if let Some(text) = trajectory {
        std::fs::write(run.join("trajectory.xyz"), text).unwrap();
    }
    (dir, run)
}

fn two_frames() -> String {
    frame(0, 0.0, 0.0) + &frame(1, 0.001, 1.2e-4)
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The frames of a GIF, decoded.
fn gif_frames(path: &Path) -> usize {
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options.read_info(std::fs::File::open(path).unwrap()).unwrap();
    let mut frames = 0;
    while decoder.read_next_frame().unwrap().is_some() {
        frames += 1;
    }
    frames
}

fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
}

#[test]
fn a_trajectory_becomes_a_gif_and_is_kept() {
    let (dir, run) = run_dir("flat", "Flat", Some(&two_frames()));
    let out = vibrobed(&dir, &["movie", "run"]);
    assert_eq!(out.status.code(), Some(0), "stderr: {}", stderr(&out));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.starts_with("rendered 2 frames in "), "{stdout}");
    assert!(stdout.contains("ms/frame) into run/movie.gif ("), "{stdout}");
    let movie = run.join("movie.gif");
    let bytes = std::fs::read(&movie).unwrap();
    assert!(bytes.starts_with(b"GIF89a"));
    assert_eq!(gif_frames(&movie), 2);
    assert_eq!(entries(&run), ["movie.gif", "scene.ron", "trajectory.xyz"]);

    let again = vibrobed(&dir, &["movie", "run"]);
    assert_eq!(again.status.code(), Some(2));
    assert!(stderr(&again).contains("--force"), "{}", stderr(&again));
    assert_eq!(std::fs::read(&movie).unwrap(), bytes);
    assert_eq!(entries(&run), ["movie.gif", "scene.ron", "trajectory.xyz"]);

    let forced = vibrobed(&dir, &["movie", "run", "--force", "--fps", "10"]);
    assert_eq!(forced.status.code(), Some(0), "stderr: {}", stderr(&forced));
    assert_eq!(gif_frames(&movie), 2);
}

#[test]
fn a_structured_bottom_by_spin_in_a_window() {
    let three = two_frames() + &frame(2, 0.002, 2e-4);
    let bottom = "Structured(period_d: 10.0, bump_d: 5.0, gap_d: 5.0, height_d: 2.0)";
    let (dir, run) = run_dir("structured", bottom, Some(&three));
    let args = ["movie", "run", "--color", "spin", "--from", "0.0005", "--to", "0.002", "--out", "spin.gif"];
    let out = vibrobed(&dir, &args);
    assert_eq!(out.status.code(), Some(0), "stderr: {}", stderr(&out));
    assert_eq!(gif_frames(&dir.join("spin.gif")), 2);
    let thinned = vibrobed(&dir, &["movie", "run", "--every", "2", "--width", "300"]);
    assert_eq!(thinned.status.code(), Some(0), "stderr: {}", stderr(&thinned));
    assert_eq!(gif_frames(&run.join("movie.gif")), 2);
}

#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let (dir, run) = run_dir("missing", "Flat", None);
    let out = vibrobed(&dir, &["movie", "run"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("vibrobed run --set output.trajectory_every=1"), "{}", stderr(&out));

    std::fs::write(run.join("trajectory.xyz"), two_frames()).unwrap();
    let out = vibrobed(&dir, &["movie", "run", "--from", "5", "--to", "6"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("no frame between --from 5 and --to 6 s"), "{}", stderr(&out));

    let broken = two_frames().replacen("X 0.003 0.0009", "X 0.003 zero", 1);
    std::fs::write(run.join("trajectory.xyz"), broken).unwrap();
    let out = vibrobed(&dir, &["movie", "run"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("trajectory.xyz:4: disk 2: bad number `zero`"), "{}", stderr(&out));

    let out = vibrobed(&dir, &["movie", "run", "--force", "--out", "run/trajectory.xyz"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("an input of the movie"), "{}", stderr(&out));
    let out = vibrobed(&dir, &["movie", "run", "--from", "1", "--to", "0"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(entries(&run), ["scene.ron", "trajectory.xyz"]);
}
