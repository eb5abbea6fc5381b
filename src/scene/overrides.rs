//! `--set path=value`: change any field of a parsed scene by its dotted path.
//!
//! The scene goes through `serde_json::Value` (enums are externally tagged there:
//! `{"Sine": {"gamma": 4.0, ..}}`). The path is walked key by key; a path that meets an enum
//! steps through its variant, so `drive.gamma`, `restitution.e` and `rotation.delta` work, and
//! `disks.placement[3].x_d` indexes a `List`. The value is read as JSON (`3`, `1e-3`, `null`,
//! `"text"`); text that is not JSON is taken as a string, which covers unit variants
//! (`--set disks.placement=Random`) and names (`--set name=run7`). If that does not fit the
//! field, the text is tried as RON in place of the field's value, which covers variants with
//! data: `--set restitution=Constant(0.9)`, `--set disks.placement=Hexagonal(0.6)`,
//! `--set drive=Fixed(period_s: 0.05)`.

use super::error::SceneError;
use super::model::Scene;
use super::source::{SourceMap, display_path, join, ron_options};
use serde_json::Value;

/// One applied override: the argument as given and the canonical path it changed (variants
/// stepped through), used to place validation errors at the `--set` that caused them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Applied {
    /// The `path=value` text as given.
    pub arg: String,
    /// The field's canonical dotted path, e.g. `drive.gamma`.
    pub path: String,
}

/// Applies `path=value` overrides in order; returns the new scene and what was changed.
pub fn apply_overrides(mut scene: Scene, overrides: &[String]) -> Result<(Scene, Vec<Applied>), SceneError> {
    let mut applied = Vec::with_capacity(overrides.len());
    for arg in overrides {
        let (next, path) = apply_one(&scene, arg)?;
        // A NaN or infinity is refused at the `--set` that brought it (the scene had none
        // before): the next override's JSON form would make it null.
        if let Some(issue) = super::validate::non_finite(&next) {
            return Err(SceneError::Override { arg: arg.clone(), field: issue.path, message: issue.message });
        }
        scene = next;
        applied.push(Applied { arg: arg.clone(), path });
    }
    Ok((scene, applied))
}

#[derive(Debug, Clone, PartialEq, Eq)]
enum Segment {
    Key(String),
    Index(usize),
}

fn apply_one(scene: &Scene, arg: &str) -> Result<(Scene, String), SceneError> {
    let error =
        |field: &str, message: String| SceneError::Override { arg: arg.to_string(), field: field.to_string(), message };
    let Some((path_text, value_text)) = arg.split_once('=') else {
        return Err(error(arg, "expected PATH=VALUE, e.g. `--set drive.gamma=3`".into()));
    };
    let (path_text, value_text) = (path_text.trim(), value_text.trim());
    let segments = parse_path(path_text).map_err(|m| error(path_text, m))?;
    let mut json = serde_json::to_value(scene).map_err(|e| error(path_text, e.to_string()))?;
    let target = resolve(&json, &segments).map_err(|m| error(path_text, m))?;
    let field = display_path(&target.canonical);

    let parsed = serde_json::from_str::<Value>(value_text).ok();
    let is_json = parsed.is_some();
    let leaf = json.pointer_mut(&target.pointer).expect("the pointer was just resolved in this value");
    *leaf = parsed.unwrap_or_else(|| Value::String(value_text.to_string()));
    let json_error = match serde_json::from_value::<Scene>(json) {
        Ok(next) => return Ok((next, target.canonical)),
        Err(e) => e,
    };
    if !is_json && !target.explicit_variant {
        match splice_ron(scene, &target.canonical, value_text) {
            Ok(next) => return Ok((next, target.canonical)),
            Err(ron_message) if value_text.contains(['(', '[']) => {
                return Err(error(&field, format!("bad value `{value_text}`: {ron_message}")));
            }
            Err(_) => {}
        }
    }
    Err(error(&field, format!("bad value `{value_text}`: {json_error}")))
}

/// Splits `a.b[3].c` into keys and indices.
fn parse_path(text: &str) -> Result<Vec<Segment>, String> {
    if text.is_empty() {
        return Err("empty field path".into());
    }
    let mut segments = Vec::new();
    for part in text.split('.') {
        let (name, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
        if name.is_empty() || !name.chars().all(|c| c.is_alphanumeric() || c == '_') {
            return Err(format!("`{part}` is not a field name (paths look like `disks.count`)"));
        }
        segments.push(Segment::Key(name.to_string()));
        while !rest.is_empty() {
            let index = rest
                .strip_prefix('[')
                .and_then(|r| r.split_once(']'))
                .and_then(|(digits, tail)| digits.parse::<usize>().ok().map(|i| (i, tail)));
            let Some((i, tail)) = index else {
                return Err(format!("`{part}`: an index is written `[3]`"));
            };
            segments.push(Segment::Index(i));
            rest = tail;
        }
    }
    Ok(segments)
}

/// Where a path leads in the JSON form of a scene.
struct Target {
    pointer: String,
    canonical: String,
    explicit_variant: bool,
}

fn is_variant(key: &str) -> bool {
    key.chars().next().is_some_and(char::is_uppercase)
}

/// Walks the path through `root`, stepping through single-variant enum objects.
fn resolve(root: &Value, segments: &[Segment]) -> Result<Target, String> {
    let mut value = root;
    let mut target = Target { pointer: String::new(), canonical: String::new(), explicit_variant: false };
    for segment in segments {
        loop {
            match (segment, value) {
                (Segment::Key(key), Value::Object(map)) if map.contains_key(key) => {
                    target.pointer.push('/');
                    target.pointer.push_str(key);
                    if is_variant(key) {
                        target.explicit_variant = true;
                    } else {
                        target.canonical = join(&target.canonical, key);
                    }
                    value = &map[key];
                    break;
                }
                (Segment::Index(i), Value::Array(items)) => {
                    let Some(item) = items.get(*i) else {
                        return Err(format!(
                            "index {i} is out of range: `{}` has {} entries",
                            display_path(&target.canonical),
                            items.len()
                        ));
                    };
                    target.pointer.push_str(&format!("/{i}"));
                    target.canonical.push_str(&format!("[{i}]"));
                    value = item;
                    break;
                }
                _ => {}
            }
            // An externally tagged enum variant: step through it.
            if let Value::Object(map) = value
                && map.len() == 1
                && let Some((name, inner)) = map.iter().next()
                && is_variant(name)
            {
                target.pointer.push('/');
                target.pointer.push_str(name);
                value = inner;
                continue;
            }
            let here = display_path(&target.canonical);
            return Err(match (segment, value) {
                (Segment::Key(key), Value::Object(map)) => {
                    let known: Vec<&str> = map.keys().map(String::as_str).collect();
                    format!("`{here}` has no field `{key}`; its fields are: {}", known.join(", "))
                }
                (Segment::Key(key), other) => format!(
                    "`{here}` is {}, which has no field `{key}` (set the whole field to change its kind)",
                    short(other)
                ),
                (Segment::Index(i), other) => {
                    format!("`{here}` is {}, not a list: it has no entry [{i}]", short(other))
                }
            });
        }
    }
    Ok(target)
}

fn short(value: &Value) -> String {
    match value {
        Value::String(s) => format!("`{s}`"),
        Value::Null => "empty (None)".into(),
        Value::Object(map) if map.len() == 1 => {
            format!("`{}(..)`", map.keys().next().map_or("", String::as_str))
        }
        other => format!("`{other}`"),
    }
}

/// Writes the scene as RON, replaces the value at `path` by `value_text` and parses it back.
fn splice_ron(scene: &Scene, path: &str, value_text: &str) -> Result<Scene, String> {
    let text = ron::ser::to_string(scene).map_err(|e| e.to_string())?;
    let map = SourceMap::new(&text);
    let range = map.value_bytes(path).ok_or_else(|| format!("`{path}` not found in the written scene"))?;
    let spliced = format!("{}{}{}", &text[..range.start], value_text, &text[range.end..]);
    ron_options().from_str::<Scene>(&spliced).map_err(|e| e.code.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::load::PAPER_SCENE;
    use crate::scene::model::{Drive, Placement, Restitution, Rotation};

    fn paper() -> Scene {
        ron_options().from_str(PAPER_SCENE).unwrap()
    }

    fn set(args: &[&str]) -> Result<Scene, SceneError> {
        let args: Vec<String> = args.iter().map(|s| s.to_string()).collect();
        apply_overrides(paper(), &args).map(|(s, _)| s)
    }

    #[test]
    fn numbers_through_variants_and_options() {
        let s = set(&[
            "seed=7",
            "disks.count=500",
            "drive.gamma=3",
            "drive.frequency_hz=25.5",
            "run.transient_cycles=5",
            "run.cycles=10",
            "run.max_events=1000",
            "restitution.e=0.8",
            "rotation.delta=0.3",
        ])
        .unwrap();
        assert_eq!(s.seed, 7);
        assert_eq!(s.disks.count, 500);
        assert_eq!(s.drive, Drive::Sine { frequency_hz: 25.5, gamma: 3.0 });
        assert_eq!((s.run.transient_cycles, s.run.cycles), (5.0, 10.0));
        assert_eq!(s.run.max_events, Some(1000));
        assert!(matches!(s.restitution, Restitution::Paper { e, .. } if e == 0.8));
        assert!(matches!(s.rotation, Rotation::Rough { delta, .. } if delta == 0.3));
        assert_eq!(set(&["run.max_events=null"]).unwrap().run.max_events, None);
    }

    #[test]
    fn variants_by_name_and_as_ron() {
        assert_eq!(set(&["rotation=Off"]).unwrap().rotation, Rotation::Off);
        assert_eq!(set(&["restitution=Constant(0.9)"]).unwrap().restitution, Restitution::Constant(0.9));
        assert_eq!(set(&["disks.placement=Hexagonal(0.6)"]).unwrap().disks.placement, Placement::Hexagonal(0.6));
        assert_eq!(set(&["drive=Fixed(period_s: 0.05)"]).unwrap().drive, Drive::Fixed { period_s: 0.05 });
        assert_eq!(set(&["drive.Sine.gamma=2"]).unwrap().drive, Drive::Sine { frequency_hz: 20.0, gamma: 2.0 });
        assert_eq!(set(&["name=other run"]).unwrap().name, "other run");
        let list =
            set(&["disks.placement=List([(x_d: 1, z_d: 1), (x_d: 3, z_d: 1)])", "disks.placement[1].z_d=2"]).unwrap();
        assert!(matches!(&list.disks.placement, Placement::List(v) if v[1].z_d == 2.0 && v[0].x_d == 1.0));
    }

    #[test]
    fn canonical_paths() {
        let args = vec!["drive.Sine.gamma=2".to_string(), "disks.count=3".to_string()];
        let (_, applied) = apply_overrides(paper(), &args).unwrap();
        assert_eq!(applied[0].path, "drive.gamma");
        assert_eq!(applied[1].path, "disks.count");
    }

    #[test]
    fn errors_name_the_argument_and_field() {
        let e = set(&["disks.colour=3"]).unwrap_err().to_string();
        assert!(e.starts_with("--set disks.colour=3: field `disks.colour`:"), "{e}");
        assert!(e.contains("diameter_m"), "{e}");
        let e = set(&["disks.count=many"]).unwrap_err().to_string();
        assert!(e.starts_with("--set disks.count=many: field `disks.count`: bad value"), "{e}");
        let e = set(&["rotation=Off", "rotation.delta=0.2"]).unwrap_err().to_string();
        assert!(e.contains("field `rotation.delta`") && e.contains("`Off`"), "{e}");
        let e = set(&["restitution=Constant(x)"]).unwrap_err().to_string();
        assert!(e.contains("field `restitution`"), "{e}");
        let e = set(&["seed"]).unwrap_err().to_string();
        assert!(e.contains("PATH=VALUE"), "{e}");
        let e = set(&["disks.placement[0].x_d=1"]).unwrap_err().to_string();
        assert!(e.contains("not a list"), "{e}");
        let e = set(&["seed=-1"]).unwrap_err().to_string();
        assert!(e.contains("field `seed`"), "{e}");
    }

    #[test]
    fn path_syntax() {
        assert_eq!(
            parse_path("a.b[2][3].c").unwrap(),
            vec![
                Segment::Key("a".into()),
                Segment::Key("b".into()),
                Segment::Index(2),
                Segment::Index(3),
                Segment::Key("c".into())
            ]
        );
        assert!(parse_path("a..b").is_err());
        assert!(parse_path("a[x]").is_err());
        assert!(parse_path("").is_err());
    }
}
