//! `vibrobed accuracy` end to end: the table (accuracy.csv, one row per run, the contract's
//! columns), the noise floor and the figure; a coarser step is further from the reference than
//! a much finer one; on the closed-form scenes the event scheme is exact to round-off and the
//! step scheme is not; bad input exits with 2 before any work and writes nothing.

use crate::common;

use common::cli::vibrobed;
use std::collections::HashMap;
use std::path::Path;
use vibrobed::cli::accuracy::exact::ClosedForm;

fn scratch(name: &str) -> common::cli::Scratch {
    common::cli::scratch("accuracy", name)
}

fn repo(path: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path).display().to_string()
}

/// The fields of a CSV line (quoted fields may hold commas, `""` is a quote).
fn fields(line: &str) -> Vec<String> {
    let (mut fields, mut field, mut quoted) = (Vec::new(), String::new(), false);
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                field.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            ',' if !quoted => fields.push(std::mem::take(&mut field)),
            c => field.push(c),
        }
    }
    fields.push(field);
    fields
}

/// accuracy.csv as rows of named columns.
fn table(path: &Path) -> (Vec<String>, Vec<HashMap<String, String>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header = fields(lines.next().expect("a header"));
    let rows = lines
        .map(|line| {
            let values = fields(line);
            assert_eq!(values.len(), header.len(), "{line}");
            header.iter().cloned().zip(values).collect()
        })
        .collect();
    (header, rows)
}

fn number(row: &HashMap<String, String>, column: &str) -> f64 {
    row[column].parse().unwrap_or_else(|_| panic!("{column} = `{}` is not a number: {row:?}", row[column]))
}

fn assert_figures(dir: &Path) {
    let png = std::fs::read(dir.join("accuracy.png")).expect("accuracy.png written");
    assert!(png.len() > 1000 && png.starts_with(b"\x89PNG\r\n\x1a\n"), "a PNG");
    let svg = std::fs::read_to_string(dir.join("accuracy.svg")).expect("accuracy.svg written");
    assert!(svg.len() > 1000 && svg.contains("<svg") && svg.trim_end().ends_with("</svg>"), "an SVG");
}

/// A dense little bed (400 disks, 40 d wide, about 10 layers) of the paper's scene: the
/// reference, one other seed, one event setting, and the step scheme at 2e-4 s (250 steps per
/// cycle, where the steps overlap disks by a tenth of d) and at 5e-6 s.
#[test]
fn accuracy_tabulates_every_run_against_the_reference_and_draws_the_frontier() {
    let dir = scratch("frontier");
    let sets = ["disks.count=400", "container.width_d=40", "run.transient_cycles=1", "run.cycles=4"];
    let mut args: Vec<&str> = vec![
        "accuracy",
        "--dt",
        "2e-4,5e-6",
        "--seeds",
        "7",
        "--event-settings",
        "resting.speed_m_s=1e-3",
        "--out",
        "a",
    ];
    for set in &sets {
        args.extend(["--set", set]);
    }
    let out = vibrobed(&dir, &args);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "stdout: {stdout}\nstderr: {}", String::from_utf8_lossy(&out.stderr));
    let (header, rows) = table(&dir.join("a/accuracy.csv"));
    for column in ["scheme", "setting", "wall_time_s", "nu_l2_rel", "T_l2_rel", "Ma_l2_rel", "wavelength_error_d"] {
        assert!(header.iter().any(|h| h == column), "{column} missing from {header:?}");
    }
    assert_eq!(header[..2], ["scheme", "setting"]);
    let labels: Vec<&str> = rows.iter().map(|r| r["label"].as_str()).collect();
    assert_eq!(labels, ["event", "event-seed-7", "event-setting-1", "step-2e-4", "step-5e-6"]);
    let settings: Vec<&str> = rows.iter().map(|r| r["setting"].as_str()).collect();
    assert_eq!(settings, ["scene", "seed=7", "resting.speed_m_s=1e-3", "dt=2e-4", "dt=5e-6"]);
    let reference = &rows[0];
    assert_eq!(reference["scheme"], "event");
    for column in ["nu_l2_rel", "T_l2_rel", "Ma_l2_rel", "shock_front_mismatch_phases"] {
        assert_eq!(number(reference, column), 0.0, "{column} of the reference");
    }
    for column in ["wavelength_error_d", "shock_front_error_d"] {
        assert!(reference[column].is_empty() || number(reference, column) == 0.0, "{column} of the reference");
    }
    for row in &rows {
        assert!(number(row, "wall_time_s") > 0.0, "{row:?}");
        assert_eq!(row["stopped"], "completed");
        let within = row["fields_within_floor"].as_str();
        assert!(within == "true" || within == "false", "{row:?}");
        assert!(dir.join("a").join(&row["label"]).join("summary.json").is_file(), "{}", row["label"]);
    }
    assert_eq!(rows[1]["fields_within_floor"], "true", "the seed run is within the floor it makes");
    let (coarse, fine) = (&rows[3], &rows[4]);
    assert_eq!((coarse["scheme"].as_str(), fine["scheme"].as_str()), ("step", "step"));
    assert!(!coarse["unprocessed_contacts"].is_empty() && reference["unprocessed_contacts"].is_empty());
    for column in ["nu_l2_rel", "T_l2_rel"] {
        assert!(
            number(coarse, column) > number(fine, column),
            "{column}: dt = 2e-4 s is {} from the reference, dt = 5e-6 s {}",
            coarse[column],
            fine[column]
        );
    }
    assert!(number(coarse, "max_overlap_d") > 10.0 * number(fine, "max_overlap_d"));
    let floor = std::fs::read_to_string(dir.join("a/noise_floor.csv")).expect("noise_floor.csv written");
    let floor_nu: f64 = floor.lines().nth(1).unwrap().split(',').nth(1).unwrap().parse().unwrap();
    assert_eq!(floor_nu, number(&rows[1], "nu_l2_rel"), "{floor}");
    assert_eq!(coarse["fields_within_floor"], "false", "dt = 2e-4 s is well above the seed noise");
    assert_figures(&dir.join("a"));
    assert!(stdout.contains("noise floor"), "{stdout}");
}

/// The closed-form scenes. Resting on the plate: the event scheme's disk rides the plate
/// exactly, the step scheme's sinks into it at every step, the more the longer the step. The
/// period-1 orbit has one isolated collision per cycle, which the step scheme, colliding at the
/// predicted contact time, also makes exactly: both follow the orbit to round-off over 20 cycles.
#[test]
fn on_the_closed_form_scenes_the_event_scheme_is_exact_and_the_step_scheme_only_for_isolated_collisions() {
    let exact = |scene: &str| -> Vec<f64> {
        let dir = scratch("exact");
        let out = vibrobed(&dir, &["accuracy", &repo(scene), "--dt", "1e-4,1e-5", "--out", "x"]);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{scene}: {stdout}\n{}", String::from_utf8_lossy(&out.stderr));
        assert!(stdout.contains("closed form"), "{stdout}");
        let (_, rows) = table(&dir.join("x/accuracy.csv"));
        let labels: Vec<&str> = rows.iter().map(|r| r["label"].as_str()).collect();
        assert_eq!(labels, ["event", "step-1e-4", "step-1e-5"]);
        assert_figures(&dir.join("x"));
        let _ = std::fs::remove_dir_all(&dir);
        let errors: Vec<f64> = rows.iter().map(|r| number(r, "exact_height_error_d")).collect();
        eprintln!("{scene}: event {:e} d, step 1e-4 s {:e} d, step 1e-5 s {:e} d", errors[0], errors[1], errors[2]);
        errors
    };
    let resting = exact("scenarios/exact-resting.ron");
    assert!(resting[0] <= 1e-12, "the event scheme's resting disk is {:e} d off", resting[0]);
    assert!(resting[2] > 1e-3 && resting[1] > 3.0 * resting[2], "the step scheme's: {resting:?}");
    let orbit = exact("scenarios/exact-period1.ron");
    assert!(orbit[0] <= 1e-11, "the event scheme is {:e} d off the orbit", orbit[0]);
    assert!(orbit[1] <= 1e-10 && orbit[2] <= 1e-10, "the step scheme: {orbit:?}");
}

/// The period-1 scene starts on the orbit: its disk's initial height and velocity are the
/// closed form's at t = 0 to the digits written (a few ulps).
#[test]
fn the_period_one_scene_starts_on_its_orbit() {
    let scene = vibrobed::scene::load_scene(Some(Path::new(&repo("scenarios/exact-period1.ron"))), &[]).unwrap();
    let form = ClosedForm::of(&scene).expect("a closed form");
    assert_eq!(form.name(), "period-1 orbit");
    let vibrobed::scene::model::Placement::List(disks) = &scene.disks.placement else { panic!("a list") };
    let (z, vz) = form.start();
    assert!((disks[0].z_d * scene.disks.diameter_m - z).abs() <= 1e-14 * z, "{} d vs {z} m", disks[0].z_d);
    assert!((disks[0].vz_m_s - vz).abs() <= 1e-14 * vz.abs(), "{} vs {vz}", disks[0].vz_m_s);
    let resting = vibrobed::scene::load_scene(Some(Path::new(&repo("scenarios/exact-resting.ron"))), &[]).unwrap();
    assert_eq!(ClosedForm::of(&resting).map(|f| f.name()), Some("resting on the plate"));
    // Beyond Γ₂ = 1.527 (e = 0.5) the orbit doubles its period: no closed form.
    let unstable = vibrobed::scene::load_scene(
        Some(Path::new(&repo("scenarios/exact-period1.ron"))),
        &["drive.gamma=1.6".to_string()],
    )
    .unwrap();
    assert_eq!(ClosedForm::of(&unstable), None);
}

/// Bad input: exit 2 with a message naming the flag, before any work, nothing written.
#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let dir = scratch("bad");
    let scene = repo("tests/scenes/good/small.ron");
    let cases: [(&[&str], &str); 9] = [
        (&["--dt", "1e-4,0.0001"], "given twice"),
        (&["--dt", "0"], "--dt"),
        (&["--dt", "10"], "longer than the whole run"),
        (&["--seeds", "5,5"], "given twice"),
        (&["--seeds", "3"], "the scene's own seed"),
        (&["--event-settings", "disks.count=3"], "accuracy knobs"),
        (&["--event-settings", "resting.speed_m_s=-1"], "resting.speed_m_s"),
        (&["--event-settings", "resting.speed_m_s=1e-3,resting.speed_m_s=1e-3"], "given twice"),
        (&["--event-settings", "resting.speed_m_s=1e-4"], "changes nothing"),
    ];
    for (flags, message) in cases {
        let args: Vec<&str> = [&["accuracy", scene.as_str(), "--out", "never"][..], flags].concat();
        let out = vibrobed(&dir, &args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{flags:?}: {stderr}");
        assert!(stderr.contains(message), "{flags:?}: {stderr}");
        assert!(common::cli::entries(&dir).is_empty(), "{flags:?} wrote {:?}", common::cli::entries(&dir));
    }
}

/// A run that stops early (an event budget) makes the command exit 3, after writing everything.
#[test]
fn a_run_stopping_early_exits_3_after_writing() {
    let dir = scratch("early");
    let scene = repo("tests/scenes/good/small.ron");
    let out = vibrobed(&dir, &["accuracy", &scene, "--dt", "1e-4", "--set", "run.max_events=2000", "--out", "e"]);
    assert_eq!(out.status.code(), Some(3), "{}", String::from_utf8_lossy(&out.stderr));
    let (_, rows) = table(&dir.join("e/accuracy.csv"));
    assert_eq!(rows.len(), 2);
    assert_ne!(rows[0]["stopped"], "completed");
    assert_figures(&dir.join("e"));
}
