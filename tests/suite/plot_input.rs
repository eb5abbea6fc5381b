//! `vibrobed plot` never destroys data and never crashes: a real (tiny) run directory is copied
//! and each copy damaged one way; `plot` must then exit 2 naming the file (and line), without a
//! panic and without creating the figure folder. Pre-planted symbolic links in the figure folder
//! are replaced, never written through; two runs of one label get distinct files; a figure folder
//! that is a file, a link, `/`, the home directory or the current directory (or an ancestor) is
//! refused; a tall legitimate box gives images of bounded size.

use crate::common;

use common::cli::{BIN, vibrobed};
use std::path::Path;
use std::process::{Command, Output};

/// 60 disks in a 40 d × 30 d box for 0.3 cycles: 5 frames, fields.csv of 30 000 rows.
const TINY: [&str; 10] = [
    "--set",
    "disks.count=60",
    "--set",
    "container.width_d=40",
    "--set",
    "container.height_d=30",
    "--set",
    "run.transient_cycles=0",
    "--set",
    "run.cycles=0.3",
];

fn scratch(name: &str) -> common::cli::Scratch {
    common::cli::scratch("plot_input", name)
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn ok(out: &Output) {
    assert!(out.status.success(), "stderr: {}", stderr(out));
}

/// A scratch directory holding the run directory `run` of the tiny scene.
fn with_run(name: &str) -> common::cli::Scratch {
    let dir = scratch(name);
    let mut args = vec!["run", "--out", "run"];
    args.extend_from_slice(&TINY);
    ok(&vibrobed(&dir, &args));
    dir
}

/// Copies the files of run directory `from` into a new directory `to`.
fn copy_run(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        if entry.file_type().unwrap().is_file() {
            std::fs::copy(entry.path(), to.join(entry.file_name())).unwrap();
        }
    }
}

/// Replaces the first `from` in `file` by `to` (which must be there).
fn edit(file: &Path, from: &str, to: &str) {
    let text = std::fs::read_to_string(file).unwrap();
    assert!(text.contains(from), "{} has no {from:?}", file.display());
    std::fs::write(file, text.replacen(from, to, 1)).unwrap();
}

/// Replaces line `n` (1-based) of `file` by `f(line)`.
fn edit_line(file: &Path, n: usize, f: impl FnOnce(&str) -> String) {
    let text = std::fs::read_to_string(file).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    lines[n - 1] = f(&lines[n - 1]);
    std::fs::write(file, lines.join("\n") + "\n").unwrap();
}

/// Sets field `k` (0-based) of line `n` of a CSV file to `value`.
fn set_field(file: &Path, n: usize, k: usize, value: &str) {
    edit_line(file, n, |line| {
        let mut fields: Vec<&str> = line.split(',').collect();
        fields[k] = value;
        fields.join(",")
    });
}

/// `plot` of a damaged copy of the run: exit code 2, every one of `needles` in the message, no
/// panic, no figure folder.
fn refused(dir: &Path, case: &str, damage: impl FnOnce(&Path), needles: &[&str]) {
    let run = dir.join(case);
    copy_run(&dir.join("run"), &run);
    damage(&run);
    let out = vibrobed(dir, &["plot", case]);
    let message = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{case}: {message}");
    assert!(!message.contains("panicked"), "{case}: {message}");
    for needle in needles {
        assert!(message.contains(needle), "{case}: {needle:?} not in {message}");
    }
    assert!(!run.join("figures").exists(), "{case}: a figure folder was created");
}

#[test]
fn damaged_csv_files_are_bad_input_at_their_line() {
    let dir = with_run("csv");
    let rows = std::fs::read_to_string(dir.join("run/fields.csv")).unwrap().lines().count();

    // Cut mid-value: the last line (no end of line) and a line in the middle.
    refused(
        &dir,
        "cut-end",
        |r| {
            let text = std::fs::read_to_string(r.join("fields.csv")).unwrap();
            std::fs::write(r.join("fields.csv"), &text[..text.len() - 4]).unwrap();
        },
        &[&format!("fields.csv:{rows}:")],
    );
    refused(&dir, "cut-middle", |r| edit_line(&r.join("fields.csv"), 7, |l| l[..5].to_string()), &["fields.csv:7:"]);
    refused(
        &dir,
        "cut-snapshot",
        |r| {
            let text = std::fs::read_to_string(r.join("snapshot.csv")).unwrap();
            std::fs::write(r.join("snapshot.csv"), &text[..text.len() / 2]).unwrap();
        },
        &["snapshot.csv:"],
    );
    // No rows.
    refused(&dir, "empty-snapshot", |r| truncate_to_header(&r.join("snapshot.csv")), &["snapshot.csv", "no rows"]);
    refused(
        &dir,
        "empty-correlation",
        |r| truncate_to_header(&r.join("correlation.csv")),
        &["correlation.csv", "no rows"],
    );
    refused(&dir, "empty-fields", |r| truncate_to_header(&r.join("fields.csv")), &["fields.csv", "cut short"]);
    // A duplicated cell standing in for a missing one.
    refused(
        &dir,
        "duplicate",
        |r| {
            let text = std::fs::read_to_string(r.join("fields.csv")).unwrap();
            let line9 = text.lines().nth(8).unwrap().to_string();
            edit_line(&r.join("fields.csv"), 10, |_| line9);
        },
        &["fields.csv:10:", "(phase 0, column 0, layer 7)"],
    );
    refused(
        &dir,
        "missing",
        |r| {
            let text = std::fs::read_to_string(r.join("fields.csv")).unwrap();
            let mut lines: Vec<&str> = text.lines().collect();
            lines.remove(100);
            std::fs::write(r.join("fields.csv"), lines.join("\n") + "\n").unwrap();
        },
        &["fields.csv:101:"],
    );
    // NaN, inf, negative counts.
    refused(&dir, "nan", |r| set_field(&r.join("fields.csv"), 5, 4, "NaN"), &["fields.csv:5:", "column count"]);
    refused(&dir, "inf", |r| set_field(&r.join("correlation.csv"), 3, 1, "inf"), &["correlation.csv:3:", "C_xx"]);
    refused(&dir, "negative", |r| set_field(&r.join("fields.csv"), 6, 4, "-1"), &["fields.csv:6:", "negative"]);
    refused(&dir, "nan-snapshot", |r| set_field(&r.join("snapshot.csv"), 4, 2, "NaN"), &["snapshot.csv:4:", "z_d"]);
    // A huge cell index (it overflowed the table's index computation).
    refused(
        &dir,
        "huge-index",
        |r| set_field(&r.join("fields.csv"), 8, 2, "18446744073709551615"),
        &["fields.csv:8:", "column 18446744073709551615"],
    );
    refused(
        &dir,
        "overflow-index",
        |r| set_field(&r.join("fields.csv"), 8, 3, "99999999999999999999999"),
        &["fields.csv:8:", "column layer"],
    );
    // Fields left empty where README does not allow it, a wrong header, an extra column.
    refused(&dir, "empty-count", |r| set_field(&r.join("fields.csv"), 5, 4, ""), &["fields.csv:5:", "column count"]);
    refused(&dir, "header", |r| edit(&r.join("fields.csv"), "count,nu", "nu,count"), &["fields.csv:1:", "header"]);
    refused(&dir, "extra", |r| edit_line(&r.join("correlation.csv"), 4, |l| format!("{l},1")), &["correlation.csv:4:"]);
    refused(
        &dir,
        "long-line",
        |r| {
            let mut text = std::fs::read_to_string(r.join("fields.csv")).unwrap();
            text.truncate(text.len() - 1);
            text.push_str(&"9".repeat(100_000));
            std::fs::write(r.join("fields.csv"), text).unwrap();
        },
        &[&format!("fields.csv:{rows}:"), "longer than"],
    );
    refused(&dir, "snapshot-row", |r| truncate_lines(&r.join("snapshot.csv"), 30), &["snapshot.csv", "one per disk"]);
    // T_x and T_z: missing where disks were, one of the two only, negative, not averaging to T.
    let busy = occupied_line(&dir.join("run/fields.csv"));
    let at = format!("fields.csv:{busy}:");
    refused(&dir, "empty-axes", |r| blank_axes(&r.join("fields.csv"), busy), &[&at, "T_x_m2_s2 or T_z_m2_s2"]);
    refused(&dir, "one-axis", |r| set_field(&r.join("fields.csv"), busy, 13, ""), &[&at, "one is empty"]);
    refused(&dir, "negative-axis", |r| set_field(&r.join("fields.csv"), busy, 12, "-1e-9"), &[&at, "negative"]);
    refused(&dir, "axes-mean", |r| set_field(&r.join("fields.csv"), busy, 12, "7"), &[&at, "is not the mean"]);
}

/// The line number (1-based) of the first `fields.csv` row of a cell that held disks.
fn occupied_line(file: &Path) -> usize {
    let text = std::fs::read_to_string(file).unwrap();
    1 + text.lines().position(|l| l.split(',').nth(4).is_some_and(|c| c.parse::<f64>().is_ok_and(|c| c > 0.0))).unwrap()
}

/// Empties T_x and T_z of line `n` of `fields.csv`.
fn blank_axes(file: &Path, n: usize) {
    set_field(file, n, 12, "");
    set_field(file, n, 13, "");
}

#[test]
fn fields_of_earlier_versions_without_t_x_and_t_z_are_read() {
    // The twelve columns `run` wrote before T_x and T_z were added.
    let dir = with_run("twelve-columns");
    let file = dir.join("run/fields.csv");
    let text = std::fs::read_to_string(&file).unwrap();
    let old: Vec<String> = text.lines().map(|l| l.split(',').take(12).collect::<Vec<_>>().join(",")).collect();
    assert_eq!(old[0], vibrobed::output::tables::FIELDS_HEADER_WITHOUT_AXES);
    std::fs::write(&file, old.join("\n") + "\n").unwrap();
    ok(&vibrobed(&dir, &["plot", "run"]));
    assert!(dir.join("run/figures/fig1-mach.png").is_file());
    assert!(!dir.join("run/figures/fig4-temperatures.png").exists(), "no Fig. 4 without T_x, T_z");
    let out = vibrobed(&dir, &["plot", "run", "--figure", "4", "--out", "only4"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("--figure 4") && !dir.join("only4").exists(), "{}", stderr(&out));
    // A thirteen-column header is neither.
    let cut: Vec<String> = text.lines().map(|l| l.split(',').take(13).collect::<Vec<_>>().join(",")).collect();
    std::fs::write(&file, cut.join("\n") + "\n").unwrap();
    let out = vibrobed(&dir, &["plot", "run"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("fields.csv:1:"), "{}", stderr(&out));
}

/// Keeps only the header of a CSV file.
fn truncate_to_header(file: &Path) {
    truncate_lines(file, 1);
}

/// Keeps the first `n` lines of a file.
fn truncate_lines(file: &Path, n: usize) {
    let text = std::fs::read_to_string(file).unwrap();
    let kept: Vec<&str> = text.lines().take(n).collect();
    std::fs::write(file, kept.join("\n") + "\n").unwrap();
}

#[test]
fn a_damaged_summary_is_bad_input() {
    let dir = with_run("summary");
    refused(
        &dir,
        "array",
        |r| std::fs::write(r.join("summary.json"), "[1,2,3]\n").unwrap(),
        &["summary.json", "object"],
    );
    refused(
        &dir,
        "object",
        |r| std::fs::write(r.join("summary.json"), "{}\n").unwrap(),
        &["summary.json", "wavelength_d"],
    );
    refused(
        &dir,
        "cut",
        |r| std::fs::write(r.join("summary.json"), "{\"wavelength_d\": 4").unwrap(),
        &["summary.json:1:"],
    );
    refused(
        &dir,
        "type",
        |r| {
            let file = r.join("summary.json");
            let mut summary: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
            summary["wavelength_d"] = serde_json::json!("46");
            std::fs::write(&file, serde_json::to_string_pretty(&summary).unwrap()).unwrap();
        },
        &["summary.json:", "wavelength_d"],
    );
    refused(
        &dir,
        "negative",
        |r| {
            let file = r.join("summary.json");
            let mut summary: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
            summary["wavelength_d"] = serde_json::json!(-3.0);
            std::fs::write(&file, serde_json::to_string_pretty(&summary).unwrap()).unwrap();
        },
        &["summary.json:", "wavelength_d"],
    );
}

#[test]
fn a_scene_that_disagrees_with_the_files_is_bad_input() {
    let dir = with_run("scene");
    let scene = |from: &'static str, to: &'static str| move |r: &Path| edit(&r.join("scene.ron"), from, to);
    // Sizes that used to abort (hundreds of GB), panic inside plotters or hang.
    refused(&dir, "width", scene("width_d: 40.0", "width_d: 1e9"), &["scene.ron"]);
    refused(&dir, "cell-width", scene("cell_width_d: 2.0", "cell_width_d: 1e-4"), &["scene.ron"]);
    refused(&dir, "thin-cells", scene("cell_width_d: 2.0", "cell_width_d: 0.05"), &["fields.csv", "scene.ron"]);
    refused(&dir, "narrow-cells", scene("cell_width_d: 2.0", "cell_width_d: 0.1"), &["fields.csv:"]);
    refused(&dir, "cell-height", scene("cell_height_d: 1.0", "cell_height_d: 10000"), &["scene.ron"]);
    refused(&dir, "tall-cells", scene("cell_height_d: 1.0", "cell_height_d: 30"), &["fields.csv:3:", "layer 1"]);
    refused(
        &dir,
        "frames",
        scene("frames_per_period: 50", "frames_per_period: 4294967295"),
        &["scene.ron", "frames_per_period"],
    );
    // Plausible edits: another cell size, another phase count, fewer columns than the file has.
    refused(&dir, "cell-size", scene("cell_height_d: 1.0", "cell_height_d: 0.9"), &["fields.csv:", "column nu"]);
    refused(
        &dir,
        "fewer-frames",
        scene("frames_per_period: 50", "frames_per_period: 40"),
        &["fields.csv:", "phase_pi"],
    );
    refused(&dir, "more-frames", scene("frames_per_period: 50", "frames_per_period: 60"), &["fields.csv:", "phase_pi"]);
    refused(&dir, "narrower", scene("width_d: 40.0", "width_d: 30.0"), &["fields.csv:", "column 15"]);
    refused(&dir, "disks", scene("count: 60", "count: 61"), &["snapshot.csv", "61"]);
    refused(&dir, "broken", scene("width_d: 40.0", "width_d: forty"), &["scene.ron:"]);

    // A taller box is consistent with the files (no disk ever got that high): it is drawn, at
    // bounded size.
    let run = dir.join("tall");
    copy_run(&dir.join("run"), &run);
    edit(&run.join("scene.ron"), "        height_d: 30.0", "        height_d: 1e6");
    let out = vibrobed(&dir, &["plot", "tall"]);
    assert!(!stderr(&out).contains("panicked"), "{}", stderr(&out));
    if out.status.success() {
        assert_bounded(&run.join("figures"));
    } else {
        assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
        assert!(stderr(&out).contains("scene.ron"), "{}", stderr(&out));
    }
}

/// Width and height of a PNG.
fn png_size(file: &Path) -> (u32, u32) {
    let bytes = std::fs::read(file).unwrap();
    assert!(bytes.starts_with(b"\x89PNG"), "{}", file.display());
    let word = |k: usize| u32::from_be_bytes(bytes[k..k + 4].try_into().unwrap());
    (word(16), word(20))
}

/// Every PNG in `dir` within the documented bounds (2000 × 6000 px).
fn assert_bounded(dir: &Path) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "png") {
            let (w, h) = png_size(&path);
            assert!(w <= 2000 && h <= 6000, "{}: {w} × {h} px", path.display());
        }
    }
}

#[test]
fn a_tall_box_gives_bounded_images() {
    // 30 disks spread over a box 30 d wide and 1000 d high, one cycle: the disks never settle,
    // fields.csv has 50 × 15 × ~1000 rows. Unbounded, Fig. 2 was about 46 000 px high.
    let dir = scratch("tall");
    let args = [
        "run",
        "--out",
        "run",
        "--set",
        "disks.count=30",
        "--set",
        "container.width_d=30",
        "--set",
        "container.height_d=1000",
        "--set",
        "run.transient_cycles=0",
        "--set",
        "run.cycles=1",
    ];
    ok(&vibrobed(&dir, &args));
    ok(&vibrobed(&dir, &["plot", "run"]));
    let figures = dir.join("run/figures");
    assert_bounded(&figures);
    let (w, h) = png_size(&figures.join("fig2-snapshot.png"));
    assert!(h > 3000 && w >= 400, "Fig. 2 is scaled down to the largest height: {w} × {h} px");
}

#[cfg(unix)]
#[test]
fn planted_symbolic_links_are_replaced_not_written_through() {
    use std::os::unix::fs::symlink;
    let dir = with_run("symlink");
    let figures = dir.join("run/figures");
    std::fs::create_dir(&figures).unwrap();
    let canary = dir.join("canary.txt");
    let canary_svg = dir.join("canary.svg");
    std::fs::write(&canary, b"precious data\n").unwrap();
    std::fs::write(&canary_svg, b"<svg>precious</svg>\n").unwrap();
    symlink(&canary, figures.join("fig1-mach.png")).unwrap();
    symlink(&canary_svg, figures.join("fig3-correlation.svg")).unwrap();
    symlink(dir.join("nowhere"), figures.join("fig2-snapshot.png")).unwrap();
    ok(&vibrobed(&dir, &["plot", "run"]));
    assert_eq!(std::fs::read(&canary).unwrap(), b"precious data\n");
    assert_eq!(std::fs::read(&canary_svg).unwrap(), b"<svg>precious</svg>\n");
    assert!(!dir.join("nowhere").exists(), "a dangling link was not followed");
    for name in ["fig1-mach.png", "fig3-correlation.svg", "fig2-snapshot.png"] {
        let meta = std::fs::symlink_metadata(figures.join(name)).unwrap();
        assert!(meta.file_type().is_file(), "{name} is now the figure itself");
    }
    assert_eq!(png_size(&figures.join("fig1-mach.png")).0, 1810);
    let left: Vec<String> = std::fs::read_dir(&figures)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with("fig"))
        .collect();
    assert!(left.is_empty(), "no staging folder is left: {left:?}");

    // A directory where a figure goes: refused before any figure is moved.
    std::fs::remove_file(figures.join("fig1-mach.png")).unwrap();
    std::fs::write(figures.join("fig1-mach.png"), b"old figure").unwrap();
    std::fs::remove_file(figures.join("fig3-correlation.png")).unwrap();
    std::fs::create_dir(figures.join("fig3-correlation.png")).unwrap();
    std::fs::write(figures.join("fig3-correlation.png/inside"), b"inside").unwrap();
    let result = vibrobed(&dir, &["plot", "run"]);
    assert_eq!(result.status.code(), Some(2), "{}", stderr(&result));
    assert!(stderr(&result).contains("fig3-correlation.png: is a directory"), "{}", stderr(&result));
    assert_eq!(std::fs::read(figures.join("fig1-mach.png")).unwrap(), b"old figure");
    assert_eq!(std::fs::read(figures.join("fig3-correlation.png/inside")).unwrap(), b"inside");
    std::fs::remove_dir_all(figures.join("fig3-correlation.png")).unwrap();

    // A figure folder that is itself a link is refused; its target is untouched.
    let target = dir.join("elsewhere");
    std::fs::create_dir(&target).unwrap();
    std::fs::write(target.join("fig1-mach.png"), b"not a figure").unwrap();
    symlink(&target, dir.join("linked")).unwrap();
    for out in ["linked", "linked/"] {
        let result = vibrobed(&dir, &["plot", "run", "--out", out]);
        assert_eq!(result.status.code(), Some(2), "{}", stderr(&result));
        assert!(stderr(&result).contains("symbolic link"), "{}", stderr(&result));
    }
    assert_eq!(std::fs::read(target.join("fig1-mach.png")).unwrap(), b"not a figure");
    assert_eq!(std::fs::read_dir(&target).unwrap().count(), 1);
}

#[test]
fn two_runs_of_one_label_get_distinct_files() {
    let dir = with_run("labels");
    for copy in ["a/run", "b/run", "c/x"] {
        copy_run(&dir.join("run"), &dir.join(copy));
    }
    let figs = dir.join("figs");
    std::fs::create_dir(&figs).unwrap();
    std::fs::write(figs.join("notes.txt"), b"keep me\n").unwrap();
    std::fs::write(figs.join("fig1-mach-other.png"), b"keep me too\n").unwrap();
    let out = vibrobed(&dir, &["plot", "a/run", "b/run", "--out", "figs"]);
    ok(&out);
    let figures = |figs: &Path| -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(figs)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with("fig") && n != "fig1-mach-other.png")
            .collect();
        names.sort();
        names
    };
    let names = figures(&figs);
    assert_eq!(names.len(), 14, "{names:?}");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("wrote 14 files"), "{stdout}");
    assert_eq!(std::fs::read(figs.join("notes.txt")).unwrap(), b"keep me\n");
    assert_eq!(std::fs::read(figs.join("fig1-mach-other.png")).unwrap(), b"keep me too\n");
    // Each run's Fig. 1 names its own directory.
    let mach: Vec<&String> = names.iter().filter(|n| n.starts_with("fig1-mach") && n.ends_with(".svg")).collect();
    assert_eq!(mach.len(), 2, "{names:?}");
    let texts: Vec<String> = mach.iter().map(|n| std::fs::read_to_string(figs.join(n)).unwrap()).collect();
    assert!(texts.iter().any(|t| t.contains("a/run")) && texts.iter().any(|t| t.contains("b/run")));

    // The same directory twice, and a third run of the label: every file its own.
    let out = vibrobed(&dir, &["plot", "a/run", "a/run", "c/x", "--out", "figs3"]);
    ok(&out);
    assert_eq!(figures(&dir.join("figs3")).len(), 18);
    assert!(String::from_utf8_lossy(&out.stdout).contains("wrote 18 files"));
}

#[test]
fn bad_input_in_one_of_several_runs_writes_nothing() {
    let dir = with_run("several");
    copy_run(&dir.join("run"), &dir.join("bad"));
    set_field(&dir.join("bad/fields.csv"), 3, 5, "0.5");
    let out = vibrobed(&dir, &["plot", "run", "bad", "--out", "figs"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("bad/fields.csv:3:"), "{}", stderr(&out));
    assert!(!dir.join("figs").exists());
}

#[test]
fn a_figure_folder_that_is_a_file_root_home_or_an_ancestor_is_refused() {
    let dir = with_run("out");
    let file = dir.join("file.png");
    std::fs::write(&file, b"a file").unwrap();
    let home = dir.join("home");
    std::fs::create_dir(&home).unwrap();
    let here = dir.join("run");
    let plot = |cwd: &Path, out: &str| -> Output {
        Command::new(BIN)
            .args(["plot", here.to_str().unwrap(), "--out", out])
            .current_dir(cwd)
            .env("HOME", &home)
            .output()
            .unwrap()
    };
    let deep = dir.join("deep/er");
    std::fs::create_dir_all(&deep).unwrap();
    let cases = [
        (&*dir, "file.png", "not a directory"),
        (&*dir, "/", "root"),
        (&*dir, home.to_str().unwrap(), "home"),
        (&*dir, ".", "current directory"),
        (deep.as_path(), "..", "current directory"),
        (deep.as_path(), "../..", "current directory"),
        (deep.as_path(), "new/../..", "current directory"),
        (&*dir, dir.to_str().unwrap(), "current directory"),
    ];
    for (cwd, out, why) in cases {
        let result = plot(cwd, out);
        assert_eq!(result.status.code(), Some(2), "{out}: {}", stderr(&result));
        assert!(stderr(&result).contains(why), "{out}: {}", stderr(&result));
        assert!(!stderr(&result).contains("panicked"));
    }
    assert_eq!(std::fs::read(&file).unwrap(), b"a file");
    assert_eq!(std::fs::read_dir(&home).unwrap().count(), 0);
    assert!(!deep.join("new").exists(), "nothing was created");
    // A folder below the current directory is fine.
    ok(&plot(&dir, "figs/new"));
}
