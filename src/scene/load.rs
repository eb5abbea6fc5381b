//! Reading a scene: RON text → [`Scene`], then `--set` overrides, then validation, with every
//! error placed at file:line:col and named by its field path.
//!
//! Field paths are dotted (`disks.count`, `disks.placement[3].x_d`); enum variants are stepped
//! through transparently (`drive.gamma` is the `gamma` of `Sine(..)`, `restitution.e` the `e` of
//! `Paper(..)`); [`SourceMap`] (in `source.rs`) finds where a path is written.

use super::budget::Limits;
use super::error::SceneError;
use super::model::Scene;
use super::overrides::{self, Applied};
use super::source::{SourceMap, TextPos, display_path, join, ron_options};
use super::validate::{self, Issue, Valid};
use std::path::Path;

/// The paper's flat-bottom scene (Huang et al., Fig. 1), built into the binary; used when no
/// scene file is given.
pub const PAPER_SCENE: &str = include_str!("../../scenarios/huang-fig1.ron");

/// How errors in [`PAPER_SCENE`] name their origin (there is no file).
pub const BUILTIN_ORIGIN: &str = "<built-in huang-fig1>";

/// Loads a scene file (or, with `None`, the built-in [`PAPER_SCENE`]), applies the `--set
/// path=value` overrides in order and validates the result with the default [`Limits`].
pub fn load_scene(path: Option<&Path>, overrides: &[String]) -> Result<Scene, SceneError> {
    load_scene_with(path, overrides, &Limits::default()).map(|(scene, _)| scene)
}

/// [`load_scene`] with the resource `limits`: the scene, its resource estimate and its placed
/// disks ([`Valid`]). The checks run in the order of [`validate::validate_with`]: ranges,
/// budget, placement; nothing the scene's numbers size is allocated before the budget has passed.
pub fn load_scene_with(
    path: Option<&Path>,
    overrides: &[String],
    limits: &Limits,
) -> Result<(Scene, Valid), SceneError> {
    let (origin, text) = read_scene(path)?;
    load_scene_str_with(&origin, &text, overrides, limits)
}

/// A scene whose disks are not simulated (`vibrobed analyze` reads them from a trajectory):
/// loaded as [`load_scene_with`] does, ranges and budget checked, but not placed.
pub fn load_scene_unplaced(path: Option<&Path>, overrides: &[String], limits: &Limits) -> Result<Scene, SceneError> {
    let (origin, text) = read_scene(path)?;
    let (scene, map, applied) = parse_and_override(&origin, &text, overrides)?;
    let issue = match validate::ranges(&scene).into_iter().next() {
        Some(issue) => issue,
        None => match super::budget::check(&scene, limits) {
            Ok(_) => return Ok(scene),
            Err(issue) => issue,
        },
    };
    Err(issue_error(&origin, &map, &applied, issue))
}

/// The origin (as errors name it) and text of a scene file, or of the built-in scene for None.
fn read_scene(path: Option<&Path>) -> Result<(String, String), SceneError> {
    match path {
        None => Ok((BUILTIN_ORIGIN.to_string(), PAPER_SCENE.to_string())),
        Some(path) => {
            let origin = path.display().to_string();
            let text = std::fs::read_to_string(path)
                .map_err(|e| SceneError::Read { origin: origin.clone(), message: e.to_string() })?;
            Ok((origin, text))
        }
    }
}

/// [`load_scene`] on text already in memory; `origin` names it in errors (a file name).
pub fn load_scene_str(origin: &str, text: &str, overrides: &[String]) -> Result<Scene, SceneError> {
    load_scene_str_with(origin, text, overrides, &Limits::default()).map(|(scene, _)| scene)
}

/// [`load_scene_with`] on text already in memory.
pub fn load_scene_str_with(
    origin: &str,
    text: &str,
    overrides: &[String],
    limits: &Limits,
) -> Result<(Scene, Valid), SceneError> {
    let (scene, map, applied) = parse_and_override(origin, text, overrides)?;
    validate::validate_with(&scene, limits)
        .map(|valid| (scene, valid))
        .map_err(|issues| issue_error(origin, &map, &applied, first(issues)))
}

/// Reads a scene written by a run (e.g. `DIR/scene.ron`) for its numbers: parsed and range
/// checked, but neither budgeted nor placed (the run that wrote it passed both with its own
/// limits, which may be larger than this machine's defaults).
pub fn read_scene_str(origin: &str, text: &str) -> Result<Scene, SceneError> {
    let (scene, map, applied) = parse_and_override(origin, text, &[])?;
    match validate::ranges(&scene).into_iter().next() {
        None => Ok(scene),
        Some(issue) => Err(issue_error(origin, &map, &applied, issue)),
    }
}

/// Parses `text` and applies the overrides. A NaN or infinity in the text is reported at its
/// place before any override (overrides go through JSON, where such numbers would be null).
fn parse_and_override(
    origin: &str,
    text: &str,
    overrides: &[String],
) -> Result<(Scene, SourceMap, Vec<Applied>), SceneError> {
    let map = SourceMap::new(text);
    let scene = parse_scene(origin, text, &map)?;
    if !overrides.is_empty()
        && let Some(issue) = validate::non_finite(&scene)
    {
        return Err(issue_error(origin, &map, &[], issue));
    }
    let (mut scene, applied) = overrides::apply_overrides(scene, overrides)?;
    scene.collapse.response = Some(scene.collapse.response(&scene.restitution));
    Ok((scene, map, applied))
}

fn first(issues: Vec<Issue>) -> Issue {
    issues.into_iter().next().expect("validation fails with at least one issue")
}

fn parse_scene(origin: &str, text: &str, map: &SourceMap) -> Result<Scene, SceneError> {
    ron_options().from_str::<Scene>(text).map_err(|e| ron_error(origin, map, &e))
}

/// Turns ron's spanned error into a [`SceneError::At`] naming the field found at its position.
pub(crate) fn ron_error(origin: &str, map: &SourceMap, e: &ron::error::SpannedError) -> SceneError {
    let pos = TextPos { line: e.span.start.line, col: e.span.start.col };
    let mut field = map.path_at(pos);
    if let ron::Error::MissingStructField { field: missing, .. } = &e.code {
        field = join(&field, missing);
    }
    let mut message = e.code.to_string();
    let mut pos = pos;
    // `count: 50.5`: ron reads the integer 50 and then stumbles on `.5` ("Expected comma").
    if let Some((value, start, end)) = map.value_text(&field).filter(|_| integer_stumble(&e.code))
        && start <= pos
        && pos <= end
        && looks_like_a_fraction(value)
    {
        message = format!("expected an integer (a whole number), not `{value}`");
        pos = start;
    }
    SceneError::At { origin: origin.to_string(), line: pos.line, col: pos.col, field: display_path(&field), message }
}

/// The errors ron gives when an integer field holds a number with a fraction or an exponent.
fn integer_stumble(code: &ron::Error) -> bool {
    matches!(
        code,
        ron::Error::ExpectedComma
            | ron::Error::ExpectedInteger
            | ron::Error::TrailingCharacters
            | ron::Error::ExpectedStructLikeEnd
            | ron::Error::ExpectedArrayEnd
            | ron::Error::ExpectedOptionEnd
            | ron::Error::InvalidIntegerDigit { .. }
            | ron::Error::UnderscoreAtBeginning
    )
}

/// Whether a literal is a decimal number that is not an integer literal (`50.5`, `1e3`, `2.`).
fn looks_like_a_fraction(value: &str) -> bool {
    let v = value.trim_start_matches(['+', '-']);
    v.starts_with(|c: char| c.is_ascii_digit() || c == '.')
        && !v.starts_with("0x")
        && !v.starts_with("0b")
        && !v.starts_with("0o")
        && v.contains(['.', 'e', 'E'])
        && value.parse::<f64>().is_ok()
}

/// Places a validation issue: at the last `--set` that touched one of its fields, else in the text.
fn issue_error(origin: &str, map: &SourceMap, applied: &[Applied], issue: Issue) -> SceneError {
    let touched = applied
        .iter()
        .rev()
        .find(|a| std::iter::once(&issue.path).chain(issue.related.iter()).any(|p| paths_related(&a.path, p)));
    match touched {
        Some(a) => {
            SceneError::Override { arg: a.arg.clone(), field: display_path(&issue.path), message: issue.message }
        }
        None => {
            let pos = map.locate_nearest(&issue.path);
            SceneError::At {
                origin: origin.to_string(),
                line: pos.line,
                col: pos.col,
                field: display_path(&issue.path),
                message: issue.message,
            }
        }
    }
}

/// True when one path is the other or lies inside it (`disks` and `disks.count`).
fn paths_related(a: &str, b: &str) -> bool {
    let inside = |outer: &str, inner: &str| {
        outer.is_empty()
            || inner == outer
            || (inner.starts_with(outer) && matches!(inner.as_bytes().get(outer.len()), Some(b'.') | Some(b'[')))
    };
    inside(a, b) || inside(b, a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_scene_loads() {
        let scene = load_scene(None, &[]).unwrap();
        assert_eq!(scene.name, "huang-fig1");
        assert_eq!(scene.run.transient_cycles, 20.0); // written as the integer 20
        let map = SourceMap::new(PAPER_SCENE);
        assert!(map.locate("drive.gamma").is_some());
        assert!(map.locate("rotation.delta").is_some());
    }

    /// The collapse response a scene does not name is the default for its restitution law, and
    /// the loaded scene names it (so scene.ron does); one it names is kept.
    #[test]
    fn the_default_collapse_response_follows_the_restitution_law() {
        use crate::scene::model::CollapseResponse;
        let response = |sets: &[&str]| {
            let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
            load_scene(None, &sets).unwrap().collapse.response
        };
        assert_eq!(response(&[]), Some(CollapseResponse::UNIT_FREE_TC));
        assert_eq!(response(&["restitution=Constant(0.3)"]), Some(CollapseResponse::GLASS));
        assert_eq!(response(&["restitution=Constant(1.0)"]), Some(CollapseResponse::UNIT_FREE_TC));
        assert_eq!(response(&["restitution=Constant(0.3)", "collapse.response=Stop"]), Some(CollapseResponse::Stop));
    }

    fn error(text: &str, overrides: &[&str]) -> String {
        let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        load_scene_str("s.ron", text, &overrides).unwrap_err().to_string()
    }

    #[test]
    fn errors_are_placed() {
        let good = PAPER_SCENE;
        let bad = good.replace("count: 2500", "count: 2500, colour: 3");
        let e = error(&bad, &[]);
        assert!(e.starts_with("s.ron:8:26: field `disks.colour`: "), "{e}");
        let bad = good.replace("gamma: 4.0", "gamma: -4.0");
        let e = error(&bad, &[]);
        assert!(e.starts_with("s.ron:11:44: field `drive.gamma`: must be >= 0"), "{e}");
        let bad = good.replace("count: 2500, ", "");
        let e = error(&bad, &[]);
        assert!(e.contains("field `disks.count`") && e.contains("missing"), "{e}");
        let bad = good.replace("Sine(", "Sin(");
        let e = error(&bad, &[]);
        assert!(e.starts_with("s.ron:11:12: field `drive`:"), "{e}");
        let bad = good.replace("delta: 0.28", "delta: 0.28, q: 1");
        assert!(error(&bad, &[]).contains("field `rotation.q`"));
        let e = error(good, &["drive.gamma=-1"]);
        assert!(e.starts_with("--set drive.gamma=-1: field `drive.gamma`: must be >= 0"), "{e}");
        let e = error(good, &["disks.count=30000"]);
        assert!(e.starts_with("--set disks.count=30000: field `disks.placement`:"), "{e}");
        let e = load_scene(None, &["drive.gamma=x".into()]).unwrap_err().to_string();
        assert!(e.starts_with("--set drive.gamma=x: field `drive.gamma`:"), "{e}");
        let e = load_scene(Some(Path::new("/nonexistent/x.ron")), &[]).unwrap_err().to_string();
        assert!(e.starts_with("/nonexistent/x.ron: cannot read"), "{e}");
    }

    #[test]
    fn related_paths() {
        assert!(paths_related("disks", "disks.count"));
        assert!(paths_related("disks.placement[3].x_d", "disks.placement"));
        assert!(!paths_related("disks.count", "disks.count_x"));
        assert!(!paths_related("drive.gamma", "drive.frequency_hz"));
    }
}
