//! Fuzzing the scene loader through the real binary: valid scenes (`scenarios/*.ron` and the
//! built-in scene) with their numbers replaced by values across 1e-300…1e300, 0, negatives,
//! NaN and ±inf, and with random text edits, are given to `vibrobed check`, and a fraction of
//! them to `vibrobed run` (cut short: one cycle, no transient, at most 20 000 events,
//! `--max-memory 1G`). Every case must:
//! - end by itself within 60 s (else it is killed and the test fails),
//! - not panic (no "panicked" on stderr) nor die by a signal (an abort on allocation failure),
//! - exit with 0 (fine), 2 (bad input) or 3 (a run that stopped early); 1 is a failure,
//! - write nothing when it exits with 2 (the scratch directory stays empty).
//!
//! The default is a short run for CI (64 cases, PROPTEST_CASES overrides it). A long run:
//!
//! ```sh
//! PROPTEST_CASES=100000 cargo test --release --test suite fuzz_scenes:: -- --nocapture
//! ```

use crate::common;

use common::cli::{scratch, vibrobed_limited};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError};
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// The valid scenes the mutations start from.
fn seeds() -> Vec<(String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut out: Vec<(String, String)> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .map(|p| (p.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read_to_string(&p).unwrap()))
        .collect();
    out.sort();
    out.push(("built-in.ron".into(), vibrobed::scene::PAPER_SCENE.to_string()));
    out
}

/// Byte ranges of the number literals of a RON text (comments and strings skipped).
fn numbers(text: &str) -> Vec<Range<usize>> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if c == b'/' && bytes.get(i + 1) == Some(&b'/') {
            while i < bytes.len() && bytes[i] != b'\n' {
                i += 1;
            }
        } else if c == b'"' {
            i += 1;
            while i < bytes.len() && bytes[i] != b'"' {
                i += if bytes[i] == b'\\' { 2 } else { 1 };
            }
            i += 1;
        } else if c.is_ascii_alphabetic() || c == b'_' {
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
        } else if c.is_ascii_digit() || (c == b'-' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit)) {
            let start = i;
            i += 1;
            while i < bytes.len()
                && (bytes[i].is_ascii_alphanumeric()
                    || bytes[i] == b'.'
                    || (matches!(bytes[i], b'-' | b'+') && matches!(bytes[i - 1], b'e' | b'E')))
            {
                i += 1;
            }
            out.push(start..i);
        } else {
            i += 1;
        }
    }
    out
}

/// A replacement for a number: special values and random magnitudes across 1e-300…1e300.
fn value() -> impl Strategy<Value = String> {
    let special = prop::sample::select(vec![
        "0",
        "-0.0",
        "1",
        "-1",
        "2",
        "0.5",
        "50.5",
        "1e-300",
        "1e300",
        "-1e300",
        "1e-9",
        "1e9",
        "1e-5",
        "1e5",
        "1e6",
        "1e7",
        "NaN",
        "inf",
        "-inf",
        "4294967295",
        "4294967296",
        "18446744073709551615",
        "1000000000",
        "3.0e-4",
    ])
    .prop_map(String::from);
    let random = (any::<bool>(), -300i32..=300, 1.0f64..10.0).prop_map(|(negative, exponent, mantissa)| {
        format!("{}{mantissa:.3}e{exponent}", if negative { "-" } else { "" })
    });
    let integer = (0u64..100_000_000).prop_map(|n| n.to_string());
    prop_oneof![4 => special, 4 => random, 1 => integer]
}

/// One mutation of a scene text.
#[derive(Debug, Clone)]
enum Edit {
    /// Replace the k-th number (modulo their count) by a value.
    Number(usize, String),
    /// Delete the character at a position (modulo the length).
    Delete(usize),
    /// Insert a character at a position.
    Insert(usize, char),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        8 => (any::<usize>(), value()).prop_map(|(k, v)| Edit::Number(k, v)),
        1 => any::<usize>().prop_map(Edit::Delete),
        1 => (any::<usize>(), prop::sample::select(vec!['(', ')', ',', ':', '[', ']', '"', 'x', '0', '.', '-', 'e']))
            .prop_map(|(k, c)| Edit::Insert(k, c)),
    ]
}

fn apply(text: &str, edit: &Edit) -> String {
    let boundary = |k: usize| {
        let mut k = k % (text.len() + 1);
        while !text.is_char_boundary(k) {
            k -= 1;
        }
        k
    };
    match edit {
        Edit::Number(k, v) => {
            let spans = numbers(text);
            if spans.is_empty() {
                return text.to_string();
            }
            let span = spans[k % spans.len()].clone();
            format!("{}{v}{}", &text[..span.start], &text[span.end..])
        }
        Edit::Delete(k) => {
            let k = boundary(*k);
            let next = text[k..].chars().next().map_or(0, char::len_utf8);
            format!("{}{}", &text[..k], &text[k + next..])
        }
        Edit::Insert(k, c) => {
            let k = boundary(*k);
            format!("{}{c}{}", &text[..k], &text[k..])
        }
    }
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(64)
}

/// Checks one mutated scene with `check` and, if `also_run`, with a short `run`.
fn one_case(seed: &(String, String), edits: &[Edit], also_run: bool) -> Result<(), TestCaseError> {
    let text = edits.iter().fold(seed.1.clone(), |t, e| apply(&t, e));
    let dir = scratch("fuzz", "case");
    let work = dir.join("work");
    std::fs::create_dir(&work).unwrap();
    let file: PathBuf = dir.join(&seed.0);
    std::fs::write(&file, &text).unwrap();
    let mut commands = vec![vec!["check".to_string(), file.display().to_string()]];
    if also_run {
        let mut args = vec!["run".to_string(), file.display().to_string(), "--out".into()];
        args.push(work.join("x").display().to_string());
        for set in ["run.cycles=1", "run.transient_cycles=0", "run.max_events=20000"] {
            args.push("--set".into());
            args.push(set.into());
        }
        args.extend(["--max-memory".to_string(), "1G".to_string()]);
        commands.push(args);
    }
    let mut result = Ok(());
    for args in &commands {
        let limited = vibrobed_limited(&work, args, Duration::from_secs(60));
        let outcome = if limited.killed {
            Err(format!("killed after 60 s: {}", limited.stderr))
        } else {
            Ok((limited.code, limited.stderr))
        };
        let written: Vec<String> =
            std::fs::read_dir(&work).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        let problem = match &outcome {
            Err(killed) => Some(killed.clone()),
            Ok((code, stderr)) => {
                if stderr.contains("panicked") {
                    Some(format!("panicked: {stderr}"))
                } else if !matches!(code, Some(0 | 2 | 3)) {
                    Some(format!("exit code {code:?}: {stderr}"))
                } else if *code == Some(2) && !written.is_empty() {
                    Some(format!("exit code 2 but wrote {written:?}: {stderr}"))
                } else {
                    None
                }
            }
        };
        let _ = std::fs::remove_dir_all(work.join("x"));
        if let Some(problem) = problem {
            result = Err(TestCaseError::fail(format!(
                "`vibrobed {}` on {} edited by {edits:?}: {problem}\n--- scene ---\n{text}",
                args[0], seed.0
            )));
            break;
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    result
}

proptest! {
    #![proptest_config(Config { cases: cases(), max_shrink_iters: 64, failure_persistence: None, ..Config::default() })]

    #[test]
    fn mutated_scenes_never_crash(
        seed in prop::sample::select(seeds()),
        edits in prop::collection::vec(edit(), 1..4),
        also_run in prop::bool::weighted(0.125),
    ) {
        one_case(&seed, &edits, also_run)?;
    }
}

#[test]
fn the_number_scanner_finds_the_numbers() {
    let text = "// 1 comment 2\nScene(name: \"a1 2\", seed: 1, x: (a_d: -3.5e-4, b2: 7), c: Sine(f: 20.0))";
    let found: Vec<&str> = numbers(text).into_iter().map(|r| &text[r]).collect();
    assert_eq!(found, ["1", "-3.5e-4", "7", "20.0"]);
}
