//! Where an output directory may go, checked before anything is simulated: the path is
//! resolved (symlinks of its existing part, then `.` and `..` of the rest), and a target that
//! is `/`, the home directory, the current directory or one of its ancestors is refused, as is
//! one whose last component is not a plain name.
//!
//! A directory that vibrobed wrote holds a marker file, [`MARKER`], listing every entry it
//! wrote; `--force` replaces only such a directory, and only while it holds nothing else.

use std::ffi::OsString;
use std::fs;
use std::path::{Component, Path, PathBuf};

/// The marker file of a directory that vibrobed wrote.
pub const MARKER: &str = ".vibrobed-output";

/// First line of the marker; the entries written follow, one per line.
const MARKER_HEADER: &str = "vibrobed output v1";

/// An output directory that may be written: its absolute, resolved path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Target {
    /// The resolved absolute path.
    pub path: PathBuf,
    /// Its parent (exists or will be created).
    pub parent: PathBuf,
    /// Its last component.
    pub name: OsString,
}

/// Resolves `given` (relative to the current directory) and applies the refusal rules; the
/// reason for a refusal names `given`.
pub fn resolve(given: &Path) -> Result<Target, String> {
    let shown = given.display();
    let cwd = std::env::current_dir().map_err(|e| format!("cannot read the current directory: {e}"))?;
    let absolute = if given.is_absolute() { given.to_path_buf() } else { cwd.join(given) };
    let path = normalise(&absolute);
    let (Some(parent), Some(name)) = (path.parent(), path.file_name()) else {
        return Err(format!("{shown} resolves to the root directory: refused"));
    };
    if let Some(home) = std::env::var_os("HOME").map(PathBuf::from).filter(|h| h.is_absolute())
        && fs::canonicalize(&home).unwrap_or(home) == path
    {
        return Err(format!("{shown} resolves to the home directory: refused"));
    }
    let cwd = fs::canonicalize(&cwd).unwrap_or(cwd);
    if cwd.starts_with(&path) {
        return Err(format!(
            "{shown} resolves to {}, the current directory or one of its ancestors: refused (vibrobed writes \
             only into directories of its own)",
            path.display()
        ));
    }
    Ok(Target { parent: parent.to_path_buf(), name: name.to_os_string(), path })
}

/// The absolute `path` with symlinks resolved in its longest existing prefix and `.` and `..`
/// applied lexically to the rest (which does not exist, so holds no symlinks).
fn normalise(path: &Path) -> PathBuf {
    let components: Vec<Component> = path.components().collect();
    let mut existing = components.len();
    let mut base = loop {
        let prefix: PathBuf = components[..existing].iter().collect();
        if let Ok(resolved) = fs::canonicalize(&prefix) {
            break resolved;
        }
        existing -= 1;
        if existing == 0 {
            break PathBuf::from("/");
        }
    };
    for component in &components[existing..] {
        match component {
            Component::CurDir | Component::RootDir | Component::Prefix(_) => {}
            Component::ParentDir => {
                base.pop();
            }
            Component::Normal(name) => base.push(name),
        }
    }
    base
}

/// What is at a target now.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Occupant {
    /// Nothing.
    Nothing,
    /// A directory that vibrobed wrote, holding nothing else: `--force` may replace it.
    VibrobedOutput,
}

/// Checks what is at `target`: nothing, or (with `force`) a directory that vibrobed wrote and
/// nothing else; anything else is refused with the reason.
pub fn occupant(target: &Target, force: bool) -> Result<Occupant, String> {
    let shown = target.path.display();
    let meta = match fs::symlink_metadata(&target.path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Occupant::Nothing),
        Err(e) => return Err(format!("{shown}: {e}")),
        Ok(meta) => meta,
    };
    if !meta.is_dir() {
        return Err(format!(
            "{shown} exists and is not a directory: refused (--force replaces only a directory that vibrobed wrote)"
        ));
    }
    if !force {
        if target.path.join(crate::checkpoint::FILE_NAME).is_file() {
            return Err(format!(
                "{shown} holds an interrupted run: `vibrobed resume` continues it, --force discards it"
            ));
        }
        return Err(format!("{shown} already exists (use --force to replace it)"));
    }
    vibrobed_output(&target.path).map_err(|why| format!("{shown}: --force refused: {why}"))?;
    Ok(Occupant::VibrobedOutput)
}

/// Checks that `dir` is a directory vibrobed wrote: its marker lists every entry it holds, and
/// every listed subdirectory is one too.
pub fn vibrobed_output(dir: &Path) -> Result<(), String> {
    let marker = fs::read_to_string(dir.join(MARKER))
        .map_err(|_| format!("{} has no {MARKER} marker, so vibrobed did not write it", dir.display()))?;
    let mut lines = marker.lines();
    if lines.next() != Some(MARKER_HEADER) {
        return Err(format!("{}/{MARKER} is not a vibrobed marker", dir.display()));
    }
    let listed: Vec<&str> = lines.collect();
    let entries = fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for entry in entries {
        let entry = entry.map_err(|e| format!("{}: {e}", dir.display()))?;
        let name = entry.file_name();
        let name = name.to_string_lossy();
        if name == MARKER {
            continue;
        }
        if !listed.contains(&name.as_ref()) {
            return Err(format!("{} holds `{name}`, which vibrobed did not write", dir.display()));
        }
        let kind = entry.file_type().map_err(|e| format!("{}: {e}", entry.path().display()))?;
        if kind.is_dir() {
            vibrobed_output(&entry.path())?;
        } else if !kind.is_file() {
            return Err(format!("{} is not a regular file, so vibrobed did not write it", entry.path().display()));
        }
    }
    Ok(())
}

/// Writes the marker of `dir`, listing every entry it holds now.
pub fn write_marker(dir: &Path) -> std::io::Result<()> {
    let mut names: Vec<String> = fs::read_dir(dir)?
        .map(|entry| entry.map(|e| e.file_name().to_string_lossy().into_owned()))
        .collect::<Result<_, _>>()?;
    names.retain(|n| n != MARKER);
    names.sort();
    let mut text = format!("{MARKER_HEADER}\n");
    for name in names {
        text.push_str(&name);
        text.push('\n');
    }
    fs::write(dir.join(MARKER), text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dots_apply_to_the_part_that_does_not_exist() {
        let tmp = std::env::temp_dir().canonicalize().unwrap();
        assert_eq!(normalise(&tmp.join("no-such-dir-x/../y/./z")), tmp.join("y/z"));
        assert_eq!(normalise(&tmp.join("no-such-dir-x/..")), tmp);
    }
}
