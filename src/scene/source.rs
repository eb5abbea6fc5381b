//! The scene's RON text as a map of field paths and positions: [`SourceMap`], a small, lenient
//! scanner that finds where a path is written and which path a position is in (it knows nothing
//! of the schema), the RON options scene files are read with, and how paths are joined and shown.

use std::ops::Range;

/// How an error about the whole scene (no particular field) names its field.
pub const ROOT_FIELD: &str = "(scene)";

/// The RON options used for scene files: `max_events: 1000` may be written without `Some(..)`.
pub(crate) fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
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
}
