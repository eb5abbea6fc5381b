//! `vibrobed analyze` end to end: a run's own trajectory, in either format, analysed again gives
//! its statistics files byte for byte; a LAMMPS dump written here (in d and √(d/g), ids
//! shuffled, `ITEM: TIME`) gives the statistics of the same frames written in SI as XYZ;
//! frames off the sampling grid, out of order or malformed are bad input (exit 2, the line),
//! and nothing is written then.

use crate::common;

use common::cli::{entries, vibrobed};
use std::path::Path;
use std::process::Output;

const TABLES: [&str; 7] = [
    "fields.csv",
    "correlation.csv",
    "correlation_above.csv",
    "shocks.csv",
    "mach_profile.csv",
    "onset.csv",
    "snapshot.csv",
];

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn a_runs_trajectory_analysed_gives_the_runs_statistics_in_both_formats() {
    let dir = common::cli::scratch("analyze", "round-trip");
    // A structured bottom, so that the C_xx above the bumps is compared too.
    let run = vibrobed(
        &dir,
        &[
            "run",
            concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/huang-fig2-structured.ron"),
            "--set",
            "disks.count=150",
            "--set",
            "container.width_d=40",
            "--set",
            "container.height_d=30",
            "--set",
            "run.transient_cycles=1",
            "--set",
            "run.cycles=4",
            "--set",
            "output.trajectory_every=1",
            "--set",
            "output.lammps_dump=true",
            "--out",
            "run",
        ],
    );
    assert!(run.status.success(), "{}", stderr(&run));
    for (file, out) in [("run/trajectory.xyz", "xyz"), ("run/trajectory.lammpstrj", "lammps")] {
        // No --scene: the scene.ron beside the trajectory.
        let analysed = vibrobed(&dir, &["analyze", file, "--out", out]);
        assert!(analysed.status.success(), "{file}: {}", stderr(&analysed));
        for table in TABLES {
            let (a, b) = (std::fs::read(dir.join("run").join(table)), std::fs::read(dir.join(out).join(table)));
            assert!(a.as_ref().unwrap() == b.as_ref().unwrap(), "{file}: {table} differs");
        }
        let (run, analysis) = (summary(&dir.join("run")), summary(&dir.join(out)));
        assert_eq!(analysis["scheme"], "trajectory");
        assert_eq!(analysis["format"], out);
        for key in ["frames", "wavelength_d", "wavelength_fft_d", "wavelength_above_d", "onset_cycle"] {
            assert_eq!(run[key], analysis[key], "{file}: {key}");
        }
        assert_eq!(analysis["frames"], 100);
        assert_eq!(analysis["time_from"], if out == "xyz" { "file" } else { "frame_index" });
        assert!(analysis["max_phase_offset"].as_f64().unwrap() < 1e-9);
        assert!(analysis.get("warnings").is_none(), "{analysis}");
        assert_eq!(
            std::fs::read(dir.join(out).join("scene.ron")).unwrap(),
            std::fs::read(dir.join("run/scene.ron")).unwrap()
        );
    }
    // `vibrobed plot` draws the analysis as it draws the run.
    let plotted = vibrobed(&dir, &["plot", "lammps", "--out", "figures"]);
    assert!(plotted.status.success(), "{}", stderr(&plotted));
    assert!(dir.join("figures/fig3-correlation.png").is_file(), "{:?}", entries(&dir.join("figures")));
}

/// A small scene of 3 disks in a 20 d × 10 d box; the statistics start at 0.5 drive cycles.
const SCENE: &str = "Scene(name: \"peer\", seed: 1, disks: (count: 3, diameter_m: 3.0e-4, placement: Random), \
    container: (width_d: 20.0, height_d: 10.0, sides: Walls), gravity_m_s2: 9.81, \
    drive: Sine(frequency_hz: 20.0, gamma: 4.0), bottom: Flat, restitution: Constant(0.9), rotation: Off, \
    run: (transient_cycles: 0.5, cycles: 2.0), sampling: (frames_per_period: 10, period_cycles: 1))";

/// A disk of a frame: id, x, y, vx, vy, spin (SI).
type Disk = (u32, f64, f64, f64, f64, f64);

/// Frame `k` of the test's made-up motion (SI), 5 ms apart, k = 0 at the end of the transient:
/// its time, the plate's height, then (id, x, y, vx, vy, spin) per disk.
fn disks(k: i32) -> (f64, f64, Vec<Disk>) {
    let t = 0.025 + 0.005 * f64::from(k);
    let plate =
        9.81 * 4.0 / (2.0 * std::f64::consts::PI * 20.0f64).powi(2) * (2.0 * std::f64::consts::PI * 20.0 * t).sin();
    let s = f64::from(k);
    let disks = vec![
        (1, 0.00113 + 1.1e-5 * s, plate + 0.00035 + 2.3e-5 * s, 0.05, 0.1 - 0.01 * s, 3.0),
        (2, 0.00317 - 1.3e-5 * s, plate + 0.00095, -0.02 * s, 0.2, -7.5),
        (3, 0.00523, plate + 0.00022 + 1.7e-6 * s * s, 0.01, -0.03 * s, 0.0),
    ];
    (t, plate, disks)
}

/// Frames `ks` as our extended XYZ (SI).
fn xyz(ks: std::ops::Range<i32>) -> String {
    let mut text = String::new();
    for k in ks {
        let (t, plate, disks) = disks(k);
        text += &format!(
            "3\nLattice=\"0.006 0 0 0 0.003 0 0 0 0.0003\" Properties=species:S:1:pos:R:3:radius:R:1:velo:R:3:omega:R:3:id:I:1 \
             Time={t} frame={} phase=0 phase_pi=0 plate_height={plate} plate_velocity=0\n",
            k + 5
        );
        for (id, x, y, vx, vy, w) in disks {
            text += &format!("X {x} {y} 0 0.00015 {vx} {vy} 0 0 0 {w} {id}\n");
        }
    }
    text
}

/// The same frames as a LAMMPS dump in d and τ = √(d/g), atoms in reverse id order, with
/// `ITEM: UNITS`, `ITEM: TIME` (the scene's time plus `origin` s) and extra columns.
fn dump_from(origin: f64, ks: std::ops::Range<i32>) -> String {
    let (d, tau) = (3.0e-4, (3.0e-4f64 / 9.81).sqrt());
    let mut text = String::new();
    for k in ks {
        let (t, _, disks) = disks(k);
        text += &format!(
            "ITEM: UNITS\nlj\nITEM: TIME\n{:.17e}\nITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n3\n\
             ITEM: BOX BOUNDS ff ff pp\n0 20\n-9 19\n-0.5 0.5\nITEM: ATOMS type vy id x omegaz y vx radius\n",
            (t + origin) / tau,
            1000 * (k + 5)
        );
        for (id, x, y, vx, vy, w) in disks.into_iter().rev() {
            let v = (9.81f64 * d).sqrt();
            text +=
                &format!("1 {:.17e} {id} {:.17e} {:.17e} {:.17e} {:.17e} 0.5\n", vy / v, x / d, w * tau, y / d, vx / v);
        }
    }
    text
}

/// [`dump_from`] with the scene's clock.
fn dump(ks: std::ops::Range<i32>) -> String {
    dump_from(0.0, ks)
}

#[test]
fn a_lammps_dump_in_other_units_gives_the_statistics_of_the_same_frames() {
    let dir = common::cli::scratch("analyze", "units");
    std::fs::write(dir.join("peer.ron"), SCENE).unwrap();
    // The XYZ has two frames in the transient (t < 0.025 s, 0.5 cycles), skipped.
    std::fs::write(dir.join("peer.xyz"), xyz(-2..20)).unwrap();
    std::fs::write(dir.join("peer.lammpstrj"), dump(0..20)).unwrap();
    // LAMMPS's clock a quarter period ahead (as `wiggle` makes it), given back by --time-origin.
    std::fs::write(dir.join("late.lammpstrj"), dump_from(0.0125, 0..20)).unwrap();
    let si = vibrobed(&dir, &["analyze", "peer.xyz", "--scene", "peer.ron", "--out", "si"]);
    assert!(si.status.success(), "{}", stderr(&si));
    let tau = (3.0e-4f64 / 9.81).sqrt();
    let origin = format!("{:e}", 0.0125 / tau);
    let lammps = |out: &str, timestep: Option<String>| {
        let file = if out == "late" { "late.lammpstrj" } else { "peer.lammpstrj" };
        let mut args = vec!["analyze", file, "--scene", "peer.ron", "--length-unit", "d"];
        args.extend(["--time-unit", "tau", "--out", out]);
        if out == "late" {
            args.extend(["--time-origin", origin.as_str()]);
        }
        let timestep = timestep.unwrap_or_default();
        if !timestep.is_empty() {
            args.extend(["--timestep", timestep.as_str()]);
        }
        let out = vibrobed(&dir, &args);
        assert!(out.status.success(), "{}", stderr(&out));
    };
    lammps("lj", None);
    // TIMESTEP is 1000 (k + 5), 5 µs a step: the same times from the steps.
    lammps("steps", Some(format!("{:e}", 5e-6 / tau)));
    lammps("late", None);
    assert_eq!(summary(&dir.join("steps"))["time_from"], "timestep");
    let (a, b) = (summary(&dir.join("si")), summary(&dir.join("lj")));
    assert_eq!(
        (a["frames"].as_u64(), a["frames_read"].as_u64(), a["frames_before_transient"].as_u64()),
        (Some(20), Some(22), Some(2))
    );
    assert_eq!((b["frames"].as_u64(), b["time_from"].as_str()), (Some(20), Some("file")));
    assert_eq!(b["units"]["length_m"].as_f64(), Some(3.0e-4));
    // The same numbers, up to the round-off of the unit conversion.
    for (table, other) in ["fields.csv", "correlation.csv", "snapshot.csv"]
        .into_iter()
        .flat_map(|t| [(t, "lj"), (t, "steps"), (t, "late")])
    {
        let (x, y) = (
            std::fs::read_to_string(dir.join("si").join(table)).unwrap(),
            std::fs::read_to_string(dir.join(other).join(table)).unwrap(),
        );
        assert_eq!(x.lines().count(), y.lines().count(), "{table}");
        for (p, q) in x.lines().zip(y.lines()) {
            for (u, v) in p.split(',').zip(q.split(',')) {
                match (u.parse::<f64>(), v.parse::<f64>()) {
                    (Ok(u), Ok(v)) => {
                        assert!((u - v).abs() <= 1e-9 * u.abs().max(v.abs()).max(1e-12), "{table}: {p} | {q}")
                    }
                    _ => assert_eq!(u, v, "{table}"),
                }
            }
        }
    }
}

/// Runs `analyze` on a dump with `text` and returns its stderr, checking that it failed with
/// exit code 2 and wrote nothing.
fn refused(name: &str, text: &str, extra: &[&str]) -> String {
    let dir = common::cli::scratch("analyze", name);
    std::fs::write(dir.join("peer.ron"), SCENE).unwrap();
    std::fs::write(dir.join("t.dump"), text).unwrap();
    let mut args = vec!["analyze", "t.dump", "--scene", "peer.ron", "--out", "out"];
    args.extend_from_slice(extra);
    let out = vibrobed(&dir, &args);
    assert_eq!(out.status.code(), Some(2), "{name}: {}", stderr(&out));
    assert_eq!(entries(&dir), ["peer.ron", "t.dump"], "{name}: something was written");
    stderr(&out)
}

#[test]
fn bad_trajectories_are_refused_with_their_line() {
    let good = dump(0..3);
    let lines: Vec<&str> = good.lines().collect();
    let with = |k: usize, line: &str| {
        let mut l = lines.clone();
        l[k] = line;
        l.join("\n") + "\n"
    };
    let args = ["--length-unit", "d", "--time-unit", "tau"];
    // A snapshot is 16 lines: UNITS (1–2), TIME (3–4), TIMESTEP, NUMBER OF ATOMS, BOX BOUNDS
    // (9–12), ATOMS (13), three atoms (14–16).
    let e = refused("nan", &with(13, "1 nan 3 1 2 3 4 0.5"), &args);
    assert!(e.contains("t.dump:14:") && e.contains("nan"), "{e}");
    let e = refused("short", &with(13, "1 0 3 1 2 3"), &args);
    assert!(e.contains("t.dump:14:") && e.contains("columns"), "{e}");
    let e = refused("truncated", &lines[..15].join("\n"), &args);
    assert!(e.contains("t.dump:15:") && e.contains("2 of"), "{e}");
    let e = refused("no-vy", &good.replace("ITEM: ATOMS type vy id", "ITEM: ATOMS type vq id"), &args);
    assert!(e.contains("t.dump:13:") && e.contains("vy"), "{e}");
    // The second snapshot (line 17 on) at the first's time: out of order.
    let e = refused("order", &with(19, lines[3]), &args);
    assert!(e.contains("t.dump:17:") && e.contains("not after"), "{e}");
    // A third of a frame spacing late: refused, unless binned.
    let (dt, tau) = (0.005, (3.0e-4f64 / 9.81).sqrt());
    let late = with(19, &format!("{:.17e}", (0.025 + dt * (1.0 + 1.0 / 3.0)) / tau));
    let e = refused("off-grid", &late, &args);
    assert!(e.contains("t.dump:17:") && e.contains("off the sampling grid"), "{e}");
    let dir = common::cli::scratch("analyze", "binned");
    std::fs::write(dir.join("peer.ron"), SCENE).unwrap();
    std::fs::write(dir.join("t.dump"), &late).unwrap();
    let out = vibrobed(
        &dir,
        &[
            "analyze",
            "t.dump",
            "--scene",
            "peer.ron",
            "--max-phase-offset",
            "0.5",
            "--length-unit",
            "d",
            "--time-unit",
            "tau",
        ],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let s = summary(&dir.join("out/analyze-peer"));
    assert!((s["max_phase_offset"].as_f64().unwrap() - 1.0 / 3.0).abs() < 1e-9, "{s}");
    // Options that do not fit.
    let e = refused("xyz-timestep", "", &["--format", "xyz", "--timestep", "1"]);
    assert!(e.contains("--timestep"), "{e}");
    let e = refused("no-format", "hello\n", &[]);
    assert!(e.contains("t.dump:1:") && e.contains("--format"), "{e}");
    let bare = good.replace("ITEM: UNITS\nlj\n", "");
    let bare: String =
        bare.split("ITEM: TIME\n").map(|part| part.split_once('\n').map_or(part, |(_, rest)| rest)).collect();
    let e = refused("origin-without-times", &bare, &["--time-origin", "1"]);
    assert!(e.contains("t.dump:1:") && e.contains("--time-origin"), "{e}");
    let e = refused("no-frames", &dump(-5..0), &args);
    assert!(e.contains("none of its 5 frames") && e.contains("transient"), "{e}");
}
