//! Output directories written without ever destroying what vibrobed did not write.
//!
//! Files go to a staging sibling `.NAME.partial` (locked while its run lives, so a second run
//! into the same place is refused and a dead run's staging is recognised). When everything is
//! written the staging directory gets its marker and replaces the target: an old target (one
//! that vibrobed wrote, checked again) is renamed aside, the new one renamed in, the old one
//! removed. A run that is interrupted is installed so too, with its partial results and its
//! checkpoint; a run that is killed leaves its staging directory, with its latest checkpoint.
//! `vibrobed resume` continues either.

use super::target::{Occupant, Target, occupant, resolve, vibrobed_output, write_marker};
use crate::checkpoint::FILE_NAME as CHECKPOINT;
use std::fs::{self, File};
use std::path::{Path, PathBuf};

/// The lock file of a staging directory, held by the run that writes it.
const LOCK: &str = ".lock";

/// Why an output directory cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The target or its staging directory is refused (bad input: exit code 2).
    #[error("{0}")]
    Refused(String),
    /// The file system failed (exit code 1).
    #[error("{0}")]
    Io(String),
}

fn io(what: &str, path: &Path, e: std::io::Error) -> OutputError {
    OutputError::Io(format!("{what} {}: {e}", path.display()))
}

/// An output directory being written.
pub struct PendingDirectory {
    target: Target,
    staging: PathBuf,
    force: bool,
    /// Held for the life of the run; the OS releases it if the process dies.
    _lock: File,
    /// Whether the staging directory survives this value (committed, or kept for resume).
    keep: bool,
}

/// The staging directory of `target`.
pub fn staging_of(target: &Target) -> PathBuf {
    target.parent.join(format!(".{}.partial", target.name.to_string_lossy()))
}

/// Locks the staging directory `staging` (which must exist), or says who holds it.
fn lock(staging: &Path) -> Result<File, OutputError> {
    let path = staging.join(LOCK);
    let file =
        File::options().create(true).truncate(false).write(true).open(&path).map_err(|e| io("opening", &path, e))?;
    match file.try_lock() {
        Ok(()) => Ok(file),
        Err(fs::TryLockError::WouldBlock) => Err(OutputError::Refused(format!(
            "another vibrobed run is writing there: its staging directory {} is locked",
            staging.display()
        ))),
        Err(fs::TryLockError::Error(e)) => Err(io("locking", &path, e)),
    }
}

/// Locks an existing staging directory, refusing one that vibrobed did not make (no lock file)
/// or that a live run holds.
fn lock_existing(staging: &Path) -> Result<File, OutputError> {
    if !staging.join(LOCK).is_file() {
        return Err(OutputError::Refused(format!(
            "{} exists but is not a vibrobed staging directory: refused",
            staging.display()
        )));
    }
    lock(staging)
}

impl PendingDirectory {
    /// Starts writing `given`: resolves and checks it (an existing target only with `force`,
    /// and only one that vibrobed wrote), removes the staging directory of a dead run there
    /// (one holding a checkpoint only with `force`), and creates and locks a fresh one.
    pub fn create(given: &Path, force: bool) -> Result<Self, OutputError> {
        let target = resolve(given).map_err(|why| OutputError::Refused(format!("output directory {why}")))?;
        occupant(&target, force).map_err(OutputError::Refused)?;
        let staging = staging_of(&target);
        if fs::symlink_metadata(&staging).is_ok() {
            Self::remove_dead_staging(&staging, force, given)?;
        }
        fs::create_dir_all(&target.parent).map_err(|e| io("creating", &target.parent, e))?;
        fs::create_dir(&staging).map_err(|e| io("creating", &staging, e))?;
        let lock = lock(&staging)?;
        Ok(PendingDirectory { target, staging, force, _lock: lock, keep: false })
    }

    /// Reopens an unfinished run into `given` for `vibrobed resume`: the staging directory of a
    /// run that was killed (its checkpoint is the latest), else the target of a run that was
    /// interrupted (it holds its checkpoint and partial results; a fresh staging directory is
    /// made). Returns the directory and the checkpoint to resume from; the target is checked by
    /// [`PendingDirectory::set_force`] once the checkpoint is read.
    pub fn reopen(given: &Path) -> Result<(Self, PathBuf), OutputError> {
        let target = resolve(given).map_err(|why| OutputError::Refused(format!("output directory {why}")))?;
        let staging = staging_of(&target);
        if fs::symlink_metadata(&staging).is_ok() {
            let lock = lock_existing(&staging)?;
            let checkpoint = staging.join(CHECKPOINT);
            if checkpoint.is_file() {
                // A target holding a checkpoint is this run's own, interrupted before it was killed.
                let force = target.path.join(CHECKPOINT).is_file();
                let directory = PendingDirectory { target, staging, force, _lock: lock, keep: true };
                return Ok((directory, checkpoint));
            }
            drop(lock);
            eprintln!("note: removing {}, left by a run that died before its first checkpoint", staging.display());
            fs::remove_dir_all(&staging).map_err(|e| io("removing", &staging, e))?;
        }
        let checkpoint = target.path.join(CHECKPOINT);
        if !checkpoint.is_file() {
            return Err(OutputError::Refused(format!(
                "{}: no unfinished run to resume (neither it nor {} holds a checkpoint)",
                given.display(),
                staging.display()
            )));
        }
        vibrobed_output(&target.path).map_err(|why| OutputError::Refused(format!("cannot resume: {why}")))?;
        fs::create_dir(&staging).map_err(|e| io("creating", &staging, e))?;
        let lock = lock(&staging)?;
        // The interrupted target is this run's own: the finished run replaces it.
        Ok((PendingDirectory { target, staging, force: true, _lock: lock, keep: false }, checkpoint))
    }

    /// Allows replacing an existing target that vibrobed wrote if `force` (the unfinished run's
    /// `--force`) and checks the target under that rule.
    pub fn set_force(&mut self, force: bool) -> Result<(), OutputError> {
        self.force |= force;
        occupant(&self.target, self.force).map_err(OutputError::Refused)?;
        Ok(())
    }

    /// Removes the staging directory of a run that died (its lock is free), if it is one.
    fn remove_dead_staging(staging: &Path, force: bool, given: &Path) -> Result<(), OutputError> {
        drop(lock_existing(staging)?);
        if staging.join(CHECKPOINT).is_file() && !force {
            return Err(OutputError::Refused(format!(
                "{} holds the checkpoint of an interrupted run into {}: `vibrobed resume {}` continues it, \
                 --force discards it",
                staging.display(),
                given.display(),
                given.display()
            )));
        }
        eprintln!("note: removing {}, left by a run that died", staging.display());
        fs::remove_dir_all(staging).map_err(|e| io("removing", staging, e))
    }

    /// The (staging) directory to write files into.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// The resolved target.
    pub fn target(&self) -> &Path {
        &self.target.path
    }

    /// Leaves the staging directory (with its checkpoint) in place for `vibrobed resume`.
    pub fn keep(mut self) -> PathBuf {
        self.keep = true;
        self.staging.clone()
    }

    /// Marks the finished directory as vibrobed's and moves it into place, replacing an old one
    /// (checked again) without a moment where neither exists. The checkpoint is removed.
    pub fn commit(self) -> Result<PathBuf, OutputError> {
        self.install(false)
    }

    /// As [`PendingDirectory::commit`], for an interrupted run: its partial results and its
    /// checkpoint, from which `vibrobed resume` continues, go into the target.
    pub fn commit_interrupted(self) -> Result<PathBuf, OutputError> {
        self.install(true)
    }

    fn install(mut self, with_checkpoint: bool) -> Result<PathBuf, OutputError> {
        if !with_checkpoint {
            let _ = fs::remove_file(self.staging.join(CHECKPOINT));
        }
        let lock = self.staging.join(LOCK);
        fs::remove_file(&lock).map_err(|e| io("removing", &lock, e))?;
        write_marker(&self.staging).map_err(|e| io("writing the marker of", &self.staging, e))?;
        let old = match occupant(&self.target, self.force).map_err(OutputError::Refused)? {
            Occupant::Nothing => None,
            Occupant::VibrobedOutput => {
                let aside = self.target.parent.join(format!(
                    ".{}.old-{}",
                    self.target.name.to_string_lossy(),
                    std::process::id()
                ));
                fs::rename(&self.target.path, &aside).map_err(|e| io("moving aside", &self.target.path, e))?;
                Some(aside)
            }
        };
        if let Err(e) = fs::rename(&self.staging, &self.target.path) {
            if let Some(aside) = &old {
                let _ = fs::rename(aside, &self.target.path);
            }
            return Err(io("moving the results into", &self.target.path, e));
        }
        self.keep = true;
        if let Some(aside) = old {
            vibrobed_output(&aside).map_err(OutputError::Refused)?;
            fs::remove_dir_all(&aside).map_err(|e| io("removing", &aside, e))?;
        }
        Ok(self.target.path.clone())
    }
}

impl Drop for PendingDirectory {
    fn drop(&mut self) {
        if !self.keep {
            let _ = fs::remove_dir_all(&self.staging);
        }
    }
}
