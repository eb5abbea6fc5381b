//! The movie file, written safely: drawn into a hidden sibling `.NAME.partial` that this run
//! creates (never one it finds), moved into place at the end, removed on any failure. An existing
//! target is replaced only with `--force`; without it the move cannot overwrite one that appeared
//! meanwhile (a hard link, then the partial name removed).

use super::MovieError;
use std::fs;
use std::io::ErrorKind;
use std::path::{Path, PathBuf};

/// The partial file beside `target`.
fn partial_of(target: &Path) -> Result<PathBuf, MovieError> {
    let name = target.file_name().ok_or_else(|| MovieError::Input(format!("{}: not a file name", target.display())))?;
    Ok(target.with_file_name(format!(".{}.partial", name.to_string_lossy())))
}

/// Checks that a movie may be written to `target`: it is not a directory, and it and its partial
/// file do not exist (or `force`). Writes nothing.
pub fn check(target: &Path, force: bool) -> Result<(), MovieError> {
    for (path, what) in [(target.to_path_buf(), "the movie"), (partial_of(target)?, "a partial movie")] {
        let Ok(meta) = fs::symlink_metadata(&path) else { continue };
        let shown = path.display();
        if meta.is_dir() {
            return Err(MovieError::Input(format!("{shown} is a directory")));
        }
        if !force {
            let hint = if what == "a partial movie" { " (left by a movie that was stopped?)" } else { "" };
            return Err(MovieError::Input(format!("{shown} exists{hint}: --force replaces it")));
        }
        if what == "a partial movie" && !meta.is_file() {
            return Err(MovieError::Input(format!("{shown} is not a regular file: not replaced")));
        }
    }
    Ok(())
}

/// A movie being written; the partial file is removed when this is dropped uncommitted.
#[derive(Debug)]
pub struct Partial {
    path: PathBuf,
    target: PathBuf,
    force: bool,
    committed: bool,
}

impl Partial {
    /// Creates the (empty) partial file of `target`, after [`check`] (with `force`, a stale
    /// partial file is removed first).
    pub fn create(target: &Path, force: bool) -> Result<Partial, MovieError> {
        check(target, force)?;
        let path = partial_of(target)?;
        let cannot = |e: std::io::Error| MovieError::Input(format!("cannot write {}: {e}", path.display()));
        if force && fs::symlink_metadata(&path).is_ok() {
            fs::remove_file(&path).map_err(cannot)?;
        }
        fs::OpenOptions::new().write(true).create_new(true).open(&path).map_err(cannot)?;
        Ok(Partial { path, target: target.to_path_buf(), force, committed: false })
    }

    /// The partial file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Syncs the partial file and moves it into place; returns its size in bytes.
    pub fn commit(mut self) -> Result<u64, MovieError> {
        let io =
            |what: &str, e: std::io::Error| MovieError::Other(anyhow::anyhow!("{what} {}: {e}", self.path.display()));
        let file = fs::File::open(&self.path).map_err(|e| io("opening", e))?;
        file.sync_all().map_err(|e| io("syncing", e))?;
        let bytes = file.metadata().map_err(|e| io("reading", e))?.len();
        if self.force {
            fs::rename(&self.path, &self.target).map_err(|e| io("renaming", e))?;
        } else {
            match fs::hard_link(&self.path, &self.target) {
                Err(e) if e.kind() == ErrorKind::AlreadyExists => {
                    let shown = self.target.display();
                    return Err(MovieError::Input(format!("{shown} appeared while drawing: not replaced")));
                }
                other => other.map_err(|e| io("linking", e))?,
            }
            fs::remove_file(&self.path).map_err(|e| io("removing", e))?;
        }
        self.committed = true;
        Ok(bytes)
    }
}

impl Drop for Partial {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_file(&self.path);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("vibrobed-movie-output-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn a_movie_replaces_only_with_force() {
        let dir = scratch("force");
        let target = dir.join("movie.gif");
        let partial = Partial::create(&target, false).unwrap();
        assert_eq!(partial.path(), dir.join(".movie.gif.partial"));
        fs::write(partial.path(), b"GIF89a").unwrap();
        assert_eq!(partial.commit().unwrap(), 6);
        assert!(!dir.join(".movie.gif.partial").exists());
        assert!(Partial::create(&target, false).unwrap_err().to_string().contains("--force"));
        let partial = Partial::create(&target, true).unwrap();
        fs::write(partial.path(), b"GIF89a!").unwrap();
        assert_eq!(partial.commit().unwrap(), 7);
        assert_eq!(fs::read(&target).unwrap(), b"GIF89a!");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_failed_movie_leaves_nothing() {
        let dir = scratch("drop");
        let target = dir.join("m.gif");
        drop(Partial::create(&target, false).unwrap());
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 0);
        // A target that appears while drawing is kept.
        let partial = Partial::create(&target, false).unwrap();
        fs::write(&target, b"mine").unwrap();
        assert!(partial.commit().unwrap_err().to_string().contains("appeared"));
        assert_eq!(fs::read(&target).unwrap(), b"mine");
        assert!(!dir.join(".m.gif.partial").exists());
        // A stale partial file is refused, and replaced with --force.
        fs::write(dir.join(".x.gif.partial"), b"old").unwrap();
        assert!(check(&dir.join("x.gif"), false).unwrap_err().to_string().contains("stopped"));
        drop(Partial::create(&dir.join("x.gif"), true).unwrap());
        assert!(check(&dir, true).unwrap_err().to_string().contains("directory"));
        fs::remove_dir_all(&dir).unwrap();
    }
}
