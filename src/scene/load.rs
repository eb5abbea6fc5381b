//! Reading a scene: RON text → [`Scene`], then `--set` overrides, then validation, with every
//! error placed at file:line:col and named by its field path.
//!
//! Field paths are dotted (`disks.count`, `disks.placement[3].x_d`); enum variants are stepped
//! through transparently (`drive.gamma` is the `gamma` of `Sine(..)`, `restitution.e` the `e` of
//! `Paper(..)`). [`SourceMap`] is a small, lenient scanner of the RON text that finds the position
//! of a path and the path at a position; it knows nothing of the schema.

use super::budget::{Estimate, Limits};
use super::error::SceneError;
use super::model::Scene;
use super::overrides::{self, Applied};
use super::validate::{self, Issue};
use std::ops::Range;
use std::path::Path;

/// The paper's flat-bottom scene (Huang et al., Fig. 1), built into the binary; used when no
/// scene file is given.
pub const PAPER_SCENE: &str = include_str!("../../scenarios/huang-fig1.ron");

/// How errors in [`PAPER_SCENE`] name their origin (there is no file).
pub const BUILTIN_ORIGIN: &str = "<built-in huang-fig1>";

/// How an error about the whole scene (no particular field) names its field.
pub const ROOT_FIELD: &str = "(scene)";

/// Loads a scene file (or, with `None`, the built-in [`PAPER_SCENE`]), applies the `--set
/// path=value` overrides in order and validates the result with the default [`Limits`].
pub fn load_scene(path: Option<&Path>, overrides: &[String]) -> Result<Scene, SceneError> {
    load_scene_with(path, overrides, &Limits::default()).map(|(scene, _)| scene)
}

/// [`load_scene`] with the resource `limits`: the scene and its [`Estimate`]. The checks run in
/// the order of [`validate::validate_with`]: ranges, budget, placement; nothing the scene's
/// numbers size is allocated before the budget has passed.
pub fn load_scene_with(
    path: Option<&Path>,
    overrides: &[String],
    limits: &Limits,
) -> Result<(Scene, Estimate), SceneError> {
    let (origin, text) = read_scene(path)?;
    load_scene_str_with(&origin, &text, overrides, limits)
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
) -> Result<(Scene, Estimate), SceneError> {
    let (scene, map, applied) = parse_and_override(origin, text, overrides)?;
    validate::validate_with(&scene, limits)
        .map(|estimate| (scene, estimate))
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
    let (scene, applied) = overrides::apply_overrides(scene, overrides)?;
    Ok((scene, map, applied))
}

fn first(issues: Vec<Issue>) -> Issue {
    issues.into_iter().next().expect("validation fails with at least one issue")
}

/// The RON options used for scene files: `max_events: 1000` may be written without `Some(..)`.
pub(crate) fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
}

/// Parses RON text into a scene (no validation), mapping ron's errors to field paths.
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

/// `a` + `.b`, or `b` alone at the root.
pub(crate) fn join(path: &str, key: &str) -> String {
    if path.is_empty() { key.to_string() } else { format!("{path}.{key}") }
}

/// The path as shown in messages: the root is [`ROOT_FIELD`].
pub(crate) fn display_path(path: &str) -> String {
    if path.is_empty() { ROOT_FIELD.to_string() } else { path.to_string() }
}

/// The path one level up (`a.b[2]` → `a.b`, `a.b` → `a`, `a` → ``), or None at the root.
fn parent(path: &str) -> Option<&str> {
    if path.is_empty() {
        return None;
    }
    Some(path.rfind(['.', '[']).map_or("", |i| &path[..i]))
}

/// A position in the text: line and column (in characters), both 1-based, as ron reports them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct TextPos {
    /// Line, 1-based.
    pub line: usize,
    /// Column in characters, 1-based.
    pub col: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Ident,
    Open(char),
    Close(char),
    Colon,
    Comma,
    Other,
}

#[derive(Debug, Clone)]
struct Token {
    kind: Kind,
    bytes: Range<usize>,
    start: TextPos,
    /// Position of the token's last character.
    end: TextPos,
}

/// One value found in the text: its field path, where its `key:` (or the value) starts, where
/// the value itself starts and ends.
#[derive(Debug, Clone)]
struct Node {
    path: String,
    start: TextPos,
    value_start: TextPos,
    end: TextPos,
    bytes: Range<usize>,
}

/// Where each field of a RON text is: a map from field paths to positions and back.
///
/// Built by a lenient scanner (strings, chars and comments are skipped, `ident:` starts a field,
/// `[..]` elements are `[i]`, `Variant(..)` and `Some(..)` are transparent); text it cannot make
/// sense of is skipped, so it also works on text ron rejects.
#[derive(Debug, Clone)]
pub struct SourceMap {
    nodes: Vec<Node>,
    text: String,
}

impl SourceMap {
    /// Scans `text`.
    pub fn new(text: &str) -> Self {
        let tokens = tokenize(text);
        let mut parser = Parser { text, tokens: &tokens, i: 0, nodes: Vec::new(), closers: Vec::new() };
        parser.value("", None);
        SourceMap { nodes: parser.nodes, text: text.to_string() }
    }

    fn node(&self, path: &str) -> Option<&Node> {
        // The outermost value with this path (`Hexagonal(0.6)`, not its `0.6`).
        self.nodes.iter().filter(|n| n.path == path).min_by_key(|n| n.value_start)
    }

    /// Where the value of the field at `path` starts, if the text gives that field.
    pub fn locate(&self, path: &str) -> Option<TextPos> {
        self.node(path).map(|n| n.value_start)
    }

    /// [`Self::locate`], or the nearest enclosing field the text does give (defaulted fields are
    /// absent), or 1:1.
    pub fn locate_nearest(&self, path: &str) -> TextPos {
        let mut p = Some(path);
        while let Some(path) = p {
            if let Some(pos) = self.locate(path) {
                return pos;
            }
            p = parent(path);
        }
        TextPos { line: 1, col: 1 }
    }

    /// The path of the innermost field whose `key: value` contains `pos` (empty: the root).
    pub fn path_at(&self, pos: TextPos) -> String {
        self.nodes
            .iter()
            .filter(|n| n.start <= pos && pos <= n.end)
            .max_by_key(|n| (n.start, n.path.len()))
            .map(|n| n.path.clone())
            .unwrap_or_default()
    }

    /// The text of the value at `path`, where it starts and where it ends (its last character),
    /// if the text gives that field.
    pub(crate) fn value_text(&self, path: &str) -> Option<(&str, TextPos, TextPos)> {
        self.node(path).and_then(|n| Some((self.text.get(n.bytes.clone())?, n.value_start, n.end)))
    }

    /// Byte range of the value at `path` (for splicing a new value into the text).
    pub(crate) fn value_bytes(&self, path: &str) -> Option<Range<usize>> {
        self.node(path).map(|n| n.bytes.clone())
    }
}

struct Parser<'a> {
    text: &'a str,
    tokens: &'a [Token],
    i: usize,
    nodes: Vec<Node>,
    /// Closers expected by the groups being scanned, innermost last.
    closers: Vec<char>,
}

impl Parser<'_> {
    fn kind(&self, k: usize) -> Option<Kind> {
        self.tokens.get(self.i + k).map(|t| t.kind)
    }

    /// Scans one value at `path`; records it unless nothing could be read.
    fn value(&mut self, path: &str, key_start: Option<TextPos>) {
        let first = self.i;
        match self.kind(0) {
            None | Some(Kind::Close(_)) | Some(Kind::Colon) | Some(Kind::Comma) => return,
            Some(Kind::Ident) => {
                self.i += 1;
                if self.kind(0) == Some(Kind::Open('(')) {
                    self.group(path);
                }
            }
            Some(Kind::Open(_)) => self.group(path),
            Some(Kind::Other) => self.i += 1,
        }
        let (head, last) = (&self.tokens[first], &self.tokens[self.i - 1]);
        self.nodes.push(Node {
            path: path.to_string(),
            start: key_start.unwrap_or(head.start),
            value_start: head.start,
            end: last.end,
            bytes: head.bytes.start..last.bytes.end,
        });
    }

    /// Scans `( .. )`, `[ .. ]` or `{ .. }` starting at the current opening token.
    fn group(&mut self, path: &str) {
        let Some(Kind::Open(open)) = self.kind(0) else { return };
        let close = match open {
            '(' => ')',
            '[' => ']',
            _ => '}',
        };
        self.i += 1;
        let mut index = 0;
        self.closers.push(close);
        loop {
            match self.kind(0) {
                None => break,
                Some(Kind::Close(c)) if c == close => {
                    self.i += 1;
                    break;
                }
                // A mismatched closer ends this group if an outer group expects it; else it is
                // a stray and skipped.
                Some(Kind::Close(c)) if self.closers.contains(&c) => break,
                Some(Kind::Close(_)) => self.i += 1,
                Some(Kind::Comma) | Some(Kind::Colon) => self.i += 1,
                Some(Kind::Ident) if open == '(' && self.kind(1) == Some(Kind::Colon) => {
                    let key = &self.tokens[self.i];
                    let (name, key_start) = (self.text[key.bytes.clone()].to_string(), key.start);
                    let (key_end, key_bytes) = (key.end, key.bytes.clone());
                    self.i += 2;
                    let field = join(path, &name);
                    let after_colon = self.i;
                    self.value(&field, Some(key_start));
                    if self.i == after_colon {
                        // `key:` without a value: the key stands for the field.
                        self.nodes.push(Node {
                            path: field,
                            start: key_start,
                            value_start: key_start,
                            end: key_end,
                            bytes: key_bytes,
                        });
                    }
                }
                Some(_) => {
                    let before = self.i;
                    if open == '[' {
                        self.value(&format!("{path}[{index}]"), None);
                        index += 1;
                    } else {
                        // Tuple elements (newtype variants, `Some(..)`) and map entries share
                        // the enclosing path.
                        self.value(path, None);
                    }
                    if self.i == before {
                        self.i += 1;
                    }
                }
            }
        }
        self.closers.pop();
    }
}

/// Splits RON text into the few token kinds the scanner needs.
fn tokenize(text: &str) -> Vec<Token> {
    let chars: Vec<(usize, char)> = text.char_indices().collect();
    let mut positions = Vec::with_capacity(chars.len());
    let (mut line, mut col) = (1, 1);
    for &(_, c) in &chars {
        positions.push(TextPos { line, col });
        if c == '\n' {
            line += 1;
            col = 1;
        } else {
            col += 1;
        }
    }
    let byte_at = |k: usize| chars.get(k).map_or(text.len(), |&(b, _)| b);
    let ch = |k: usize| chars.get(k).map(|&(_, c)| c);
    let mut tokens = Vec::new();
    let mut k = 0;
    while k < chars.len() {
        let c = chars[k].1;
        let start = k;
        let kind = match c {
            c if c.is_whitespace() => {
                k += 1;
                continue;
            }
            '/' if ch(k + 1) == Some('/') => {
                while k < chars.len() && chars[k].1 != '\n' {
                    k += 1;
                }
                continue;
            }
            '/' if ch(k + 1) == Some('*') => {
                let mut depth = 0usize;
                while k < chars.len() {
                    if chars[k].1 == '/' && ch(k + 1) == Some('*') {
                        depth += 1;
                        k += 2;
                    } else if chars[k].1 == '*' && ch(k + 1) == Some('/') {
                        depth -= 1;
                        k += 2;
                        if depth == 0 {
                            break;
                        }
                    } else {
                        k += 1;
                    }
                }
                continue;
            }
            '"' | '\'' => {
                k = skip_quoted(&chars, k + 1, c);
                Kind::Other
            }
            'r' if matches!(ch(k + 1), Some('"') | Some('#')) => {
                k = skip_raw_string(&chars, k + 1);
                Kind::Other
            }
            'b' if matches!(ch(k + 1), Some('"') | Some('\'')) => {
                k = skip_quoted(&chars, k + 2, ch(k + 1).unwrap_or('"'));
                Kind::Other
            }
            c if c.is_alphabetic() || c == '_' => {
                while ch(k).is_some_and(|c| c.is_alphanumeric() || c == '_') {
                    k += 1;
                }
                // `r#ident` raw identifiers are rare in scenes; they tokenize as `r`, `#`, ident.
                Kind::Ident
            }
            c if c.is_ascii_digit() || matches!(c, '+' | '-' | '.') => {
                k += 1;
                while let Some(c) = ch(k) {
                    let exponent_sign = matches!(c, '+' | '-')
                        && matches!(chars[k - 1].1, 'e' | 'E')
                        && !text[byte_at(start)..byte_at(k)].starts_with("0x");
                    if c.is_alphanumeric() || c == '_' || c == '.' || exponent_sign {
                        k += 1;
                    } else {
                        break;
                    }
                }
                Kind::Other
            }
            '(' | '[' | '{' => {
                k += 1;
                Kind::Open(c)
            }
            ')' | ']' | '}' => {
                k += 1;
                Kind::Close(c)
            }
            ':' => {
                k += 1;
                Kind::Colon
            }
            ',' => {
                k += 1;
                Kind::Comma
            }
            _ => {
                k += 1;
                Kind::Other
            }
        };
        let last = k.min(chars.len()).max(start + 1) - 1;
        tokens.push(Token {
            kind,
            bytes: byte_at(start)..byte_at(k.min(chars.len())),
            start: positions[start],
            end: positions[last],
        });
    }
    tokens
}

/// Index just past the closing `quote` (escapes skipped), or the end of the text.
fn skip_quoted(chars: &[(usize, char)], mut k: usize, quote: char) -> usize {
    while k < chars.len() {
        match chars[k].1 {
            '\\' => k += 2,
            c if c == quote => return k + 1,
            _ => k += 1,
        }
    }
    chars.len()
}

/// Index just past a raw string `#*"…"#*` whose first `#` or `"` is at `k`.
fn skip_raw_string(chars: &[(usize, char)], mut k: usize) -> usize {
    let mut hashes = 0;
    while k < chars.len() && chars[k].1 == '#' {
        hashes += 1;
        k += 1;
    }
    k += 1; // the opening quote
    while k < chars.len() {
        if chars[k].1 == '"' && (1..=hashes).all(|h| chars.get(k + h).is_some_and(|&(_, c)| c == '#')) {
            return k + 1 + hashes;
        }
        k += 1;
    }
    chars.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pos(line: usize, col: usize) -> TextPos {
        TextPos { line, col }
    }

    const TEXT: &str = "// a comment: with (parens) and \"quotes\"\nScene(\n    name: \"x: (y\",\n    disks: (count: 4, placement: List([(x_d: 1, z_d: 2), (x_d: 3.5e-1, z_d: 4)])),\n    drive: Sine(frequency_hz: 20.0, gamma: 4),\n    /* block: (x */ restitution: Constant(0.9),\n    run: (max_events: Some(3)),\n)\n";

    #[test]
    fn locates_fields() {
        let map = SourceMap::new(TEXT);
        assert_eq!(map.locate("name"), Some(pos(3, 11)));
        assert_eq!(map.locate("disks.count"), Some(pos(4, 20)));
        assert_eq!(map.locate("disks.placement"), Some(pos(4, 34)));
        assert_eq!(map.locate("disks.placement[0].z_d"), Some(pos(4, 54)));
        assert_eq!(map.locate("disks.placement[1]"), Some(pos(4, 58)));
        assert_eq!(map.locate("disks.placement[1].x_d"), Some(pos(4, 64)));
        assert_eq!(map.locate("drive"), Some(pos(5, 12)));
        assert_eq!(map.locate("drive.gamma"), Some(pos(5, 44)));
        assert_eq!(map.locate("restitution"), Some(pos(6, 34)));
        assert_eq!(map.locate("run.max_events"), Some(pos(7, 23)));
        assert_eq!(map.locate("drive.phase"), None);
        assert_eq!(map.locate_nearest("drive.phase"), pos(5, 12));
        assert_eq!(map.locate_nearest("sampling.period_cycles"), pos(2, 1));
    }

    #[test]
    fn paths_at_positions() {
        let map = SourceMap::new(TEXT);
        assert_eq!(map.path_at(pos(4, 14)), "disks.count"); // on the key
        assert_eq!(map.path_at(pos(4, 20)), "disks.count"); // on the value
        assert_eq!(map.path_at(pos(4, 55)), "disks.placement[0]"); // its closing paren
        assert_eq!(map.path_at(pos(5, 44)), "drive.gamma");
        assert_eq!(map.path_at(pos(5, 45)), "drive");
        assert_eq!(map.path_at(pos(8, 1)), "");
        assert_eq!(map.path_at(pos(1, 5)), "");
    }

    #[test]
    fn lenient_on_broken_text() {
        let map = SourceMap::new("Scene(\n  disks: (count: 4 diameter_m: ]\n  drive: Sine(gamma");
        assert_eq!(map.locate("disks.count"), Some(pos(2, 18)));
        assert_eq!(map.path_at(pos(2, 22)), "disks.diameter_m");
        // `disks` is never closed, so `drive` reads as a field of it.
        assert_eq!(map.path_at(pos(3, 15)), "disks.drive");
        let _ = SourceMap::new("r#\"unterminated");
        let _ = SourceMap::new("/* unterminated");
        let _ = SourceMap::new(")))]]]:::,,,");
    }

    #[test]
    fn the_paper_scene_loads() {
        let scene = load_scene(None, &[]).unwrap();
        assert_eq!(scene.name, "huang-fig1");
        assert_eq!(scene.run.transient_cycles, 20.0); // written as the integer 20
        let map = SourceMap::new(PAPER_SCENE);
        assert!(map.locate("drive.gamma").is_some());
        assert!(map.locate("rotation.delta").is_some());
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
