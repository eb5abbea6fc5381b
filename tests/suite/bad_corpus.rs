//! The corpus of bad scenes, `scenarios/bad/*.ron`: each is refused by `vibrobed check` and by
//! `vibrobed run --out DIR/x` with exit code 2, a message naming `file:line:col` and the field,
//! before anything is simulated or written.
//!
//! Convention: a bad scene starts with comment lines (any order, before the scene):
//! - `// expect: <text>`: the message on stderr contains `<text>` (required, once);
//! - `// expect-at: LINE:COL`: the message contains `<file>:LINE:COL:` (optional; without it the
//!   message must still contain `<file>:<digits>:<digits>:`);
//! - `// set: PATH=VALUE`: passed as `--set PATH=VALUE` (optional, repeatable; the error must
//!   still be placed in the file, e.g. a NaN in the file with an unrelated `--set`);
//! - `// args: ARG...`: further arguments, split at spaces (e.g. `--max-memory 1G`);
//! - other `//` lines describe the case.
//!
//! Every run must also: not panic (no "panicked" on stderr), end by itself within a minute,
//! and leave its scratch directory empty (no `x`, no staging directory).

use crate::common;

use common::cli::{Limited, ron_files, scratch, vibrobed_limited};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// One corpus file and what its header asks for.
struct Case {
    path: PathBuf,
    expect: String,
    at: Option<String>,
    args: Vec<String>,
}

fn corpus() -> Vec<Case> {
    ron_files(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/bad"))
        .into_iter()
        .map(|path| {
            let text = std::fs::read_to_string(&path).unwrap();
            let header = |key: &str| -> Vec<String> {
                text.lines()
                    .take_while(|l| l.starts_with("//"))
                    .filter_map(|l| l.strip_prefix(key))
                    .map(|v| v.trim().to_string())
                    .collect()
            };
            let expect = header("// expect: ");
            assert_eq!(expect.len(), 1, "{}: needs exactly one `// expect: ` line", path.display());
            let mut args = Vec::new();
            for set in header("// set: ") {
                args.push("--set".to_string());
                args.push(set);
            }
            for line in header("// args: ") {
                args.extend(line.split_whitespace().map(String::from));
            }
            Case { expect: expect[0].clone(), at: header("// expect-at: ").into_iter().next(), args, path }
        })
        .collect()
}

/// Whether `text` contains `file:LINE:COL:` with LINE and COL digits.
fn names_a_position(text: &str, file: &str) -> bool {
    text.match_indices(&format!("{file}:")).any(|(i, m)| {
        let rest = &text[i + m.len()..];
        let mut parts = rest.splitn(3, ':');
        let numeric = |s: Option<&str>| s.is_some_and(|s| !s.is_empty() && s.chars().all(|c| c.is_ascii_digit()));
        numeric(parts.next()) && numeric(parts.next()) && parts.next().is_some()
    })
}

#[test]
fn every_bad_scene_is_refused_by_check_and_run_before_any_work() {
    let cases = corpus();
    assert!(cases.len() >= 60, "only {} bad scenes", cases.len());
    let mut failures = Vec::new();
    for case in &cases {
        let file = case.path.display().to_string();
        let name = case.path.file_stem().unwrap().to_string_lossy().into_owned();
        for command in ["check", "run"] {
            let dir = scratch("bad-corpus", &format!("{command}-{name}"));
            let mut args = vec![command.to_string(), file.clone()];
            if command == "run" {
                args.push("--out".into());
                args.push(dir.join("x").display().to_string());
            }
            args.extend(case.args.iter().cloned());
            let Limited { code, stderr, elapsed, killed } = vibrobed_limited(&dir, &args, Duration::from_secs(60));
            let written: Vec<String> = std::fs::read_dir(&dir)
                .unwrap()
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect();
            let _ = std::fs::remove_dir_all(&dir);
            let position = match &case.at {
                Some(at) => stderr.contains(&format!("{file}:{at}:")),
                None => names_a_position(&stderr, &file),
            };
            let problems: Vec<String> = [
                (code != Some(2)).then(|| {
                    let hang =
                        if killed { format!(" (killed at the limit, after {elapsed:.1?})") } else { String::new() };
                    format!("exit code {code:?}, not 2{hang}")
                }),
                stderr.contains("panicked").then(|| "panicked".to_string()),
                (!stderr.contains(&case.expect)).then(|| format!("`{}` not in the message", case.expect)),
                (!position)
                    .then(|| format!("no `{file}:{}:` in the message", case.at.as_deref().unwrap_or("LINE:COL"))),
                (!written.is_empty()).then(|| format!("wrote {written:?}")),
            ]
            .into_iter()
            .flatten()
            .collect();
            if !problems.is_empty() {
                failures.push(format!("{name} ({command}): {}\n  stderr: {}", problems.join("; "), stderr.trim()));
            }
        }
    }
    eprintln!("{} bad scenes, check and run", cases.len());
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn the_corpus_covers_every_stage() {
    // At least one scene per kind of problem: the names are the kinds.
    let names: Vec<String> =
        corpus().iter().map(|c| c.path.file_stem().unwrap().to_string_lossy().into_owned()).collect();
    for prefix in
        ["syntax_", "unknown_", "wrong_type", "nan_", "inf_", "count_", "list_", "structured_", "name_", "budget_"]
    {
        assert!(names.iter().any(|n| n.starts_with(prefix)), "no `{prefix}*` scene in scenarios/bad");
    }
}
